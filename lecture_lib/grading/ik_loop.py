"""Exercise 05_ik_loop: the lecture's basic Jacobian IK loop, Δe = β (g − e), ΔΦ = J⁻¹ Δe."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..chain import PlanarArm, planar_arm
from ..ik import solve_ik
from .compare import history_hint
from .formatting import fmt
from .tasks import Case, FloatArray, Task, case_label

EXERCISE = "05_ik_loop"
#: The library clamps |Δe| to keep far goals safe, and restarts a stalled descent; the
#: lecture's plain loop does neither.
NO_CLAMP = 1e9


def _lib_step(arm: PlanarArm, phi: FloatArray, goal: FloatArray,
              beta: float) -> FloatArray | None:
    r = solve_ik(arm, goal, phi0=phi, method="inverse", beta=beta, tol=1e-300, max_iter=1,
                 max_step=NO_CLAMP, restarts=0)
    return r.phis[1] if len(r.phis) > 1 else None


def _step_mistakes(arm: PlanarArm, phi: FloatArray, goal: FloatArray,
                   beta: float) -> dict[str, Any]:
    """Hint -> the new pose that a typical wrong step gives."""
    J, e = arm.jacobian(phi), arm.end_effector(phi)
    de = beta * (np.asarray(goal) - e)
    return {
        "wrong sign: Δe = β (g - e) points from e toward the goal.":
            phi + np.linalg.solve(J, -de),
        "you left out β: Δe = β (g - e).": phi + np.linalg.solve(J, de / beta),
        "that is the transpose step Jᵀ Δe; this exercise uses ΔΦ = J⁻¹ Δe "
        "(np.linalg.solve(J, de)).": phi + J.T @ de,
        "solve J ΔΦ = Δe with J itself, not with Jᵀ.": phi + np.linalg.solve(J.T, de),
        "you returned ΔΦ; return the new pose Φ + ΔΦ.": np.linalg.solve(J, de),
    }


def _arm_show(lengths: list[float], **rest: Any) -> str:
    parts = [f"arm = ll.planar_arm({list(lengths)})"]
    parts += [f"{k} = {fmt(v)}" for k, v in rest.items()]
    return ", ".join(parts)


def _draw(rng: np.random.Generator) -> tuple[list[float], PlanarArm, FloatArray, FloatArray]:
    """A two-link arm, a start pose away from the stretched (singular) poses, a reachable goal."""
    lengths = np.round(rng.uniform(0.6, 1.4, 2), 2).tolist()
    arm = planar_arm(lengths)
    phi = np.round([rng.uniform(-np.pi, np.pi), rng.choice([-1, 1]) * rng.uniform(0.5, 2.5)], 3)
    target = np.array([rng.uniform(-np.pi, np.pi), np.sign(phi[1]) * rng.uniform(0.4, 2.6)])
    goal = np.round(arm.end_effector(target), 3)
    return lengths, arm, phi, goal


def step_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[list[float], list[float], list[float], float, str]] = [
        ([1.0, 1.0], [0.3, 0.9], [1.0, 1.0], 1.0, ""),
        ([1.0, 1.0], [0.3, 0.9], [1.0, 1.0], 0.5, "the same with β = 0.5"),
        ([1.5, 0.7], [2.0, -1.2], [0.5, 1.2], 0.2, "")]
    cases: list[Case] = []
    for i, (lengths, phi_list, goal_list, beta, about) in enumerate(fixed):
        arm = planar_arm(lengths)
        phi, goal = np.array(phi_list), np.array(goal_list)
        inputs = {"arm": arm, "phi": phi, "goal": goal, "beta": beta}
        cases.append(Case(f"fixed case {i + 1}", inputs,
                          _lib_step(arm, phi, goal, beta), _step_mistakes(arm, phi, goal, beta),
                          about, shown=_arm_show(lengths, phi=phi, goal=goal, beta=beta)))
    k = 0
    while k < (10 if hidden else 4):
        lengths, arm, phi, goal = _draw(rng)
        beta = round(float(rng.uniform(0.2, 1.0)), 2)
        nxt = _lib_step(arm, phi, goal, beta)
        if nxt is None:
            continue
        k += 1
        cases.append(Case(f"random case {k}", {"arm": arm, "phi": phi, "goal": goal, "beta": beta},
                          nxt, _step_mistakes(arm, phi, goal, beta), "",
                          shown=_arm_show(lengths, phi=phi, goal=goal, beta=beta)))
    return cases


def loop_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[list[float], list[float], list[float], float, float, int, str]] = [
        ([1.0, 1.0], [0.3, 0.9], [1.0, 1.0], 1.0, 1e-6, 100, ""),
        ([1.0, 1.0], [0.3, 0.9], [1.0, 1.0], 0.5, 1e-6, 100, "the same with β = 0.5"),
        ([1.0, 1.0], [0.3, 0.9], [0.2, 1.6], 0.3, 1e-6, 4, "max_iter = 4 stops it first")]
    draws = [(lengths, np.array(phi), np.array(goal), beta, tol, max_iter, about)
             for lengths, phi, goal, beta, tol, max_iter, about in fixed]
    n_random = 10 if hidden else 4
    while len(draws) < len(fixed) + n_random:
        lengths, arm, phi, goal = _draw(rng)
        draws.append((lengths, phi, goal, round(float(rng.uniform(0.4, 1.0)), 2), 1e-6,
                      int(rng.choice([5, 100])), ""))
    cases: list[Case] = []
    for lengths, phi, goal, beta, tol, max_iter, about in draws:
        arm = planar_arm(lengths)
        r = solve_ik(arm, goal, phi0=phi, method="inverse", beta=beta, tol=tol,
                     max_iter=max_iter, max_step=NO_CLAMP, restarts=0)  # the plain loop
        if r.status not in ("converged", "max_iter"):  # a singular J: not the plain loop
            continue
        cases.append(Case(
            case_label(len(cases), len(fixed)),
            {"arm": arm, "goal": goal, "phi0": phi, "beta": beta, "tol": tol,
             "max_iter": max_iter},
            r.phis, {}, about,
            shown=_arm_show(lengths, goal=goal, phi0=phi, beta=beta, tol=tol, max_iter=max_iter),
            extra={"step_mistakes": _step_mistakes(arm, phi, goal, beta)}))
    return cases


def _loop_compare(got: FloatArray, case: Case) -> str | None:
    return history_hint(got, case, LOOP, "||g - e||")


STEP = Task(
    name="ik_step", exercise=EXERCISE,
    title="one step Φ + J⁻¹ β (g - e)",
    weight=1.0, timeout=2.0, make_cases=step_cases, rtol=1e-7, atol=1e-9,
    hint="e = arm.end_effector(phi), J = arm.jacobian(phi), Δe = β (g - e), "
         "ΔΦ = np.linalg.solve(J, Δe), return phi + ΔΦ.",
    returns="an ndarray of shape (M,)")

LOOP = Task(
    name="solve_ik_loop", exercise=EXERCISE,
    title="the basic Jacobian IK loop, with β and a stopping rule",
    weight=2.0, timeout=5.0, make_cases=loop_cases, rtol=1e-6, atol=1e-8,
    hint="each pass: e = FK(Φ); stop if ||g - e|| <= tol; else Φ += J⁻¹ β (g - e) and "
         "append Φ.",
    compare=_loop_compare, returns="an ndarray of shape (iterations + 1, M)")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (STEP, LOOP)

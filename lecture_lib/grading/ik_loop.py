"""Exercise 04_ik_loop: the lecture's basic Jacobian IK loop, Δe = β (g − e), ΔΦ = J⁻¹ Δe, and
the start poses from which it reaches the goal."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..chain import PlanarArm, planar_arm
from ..ik import solve_ik
from .compare import history_hint
from .formatting import fmt
from .tasks import Case, FloatArray, Task, case_label

EXERCISE = "04_ik_loop"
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
        "wrong sign: Δe must point from the end effector toward the goal, so that each step "
        "brings e closer (notebook 06, 'Choosing Δe').": phi + np.linalg.solve(J, -de),
        "you left out β: each step asks for only the fraction β of the way to the goal "
        "(notebook 06, 'Choosing Δe').": phi + np.linalg.solve(J, de / beta),
        "that is the transpose step Jᵀ Δe (notebook 10); this exercise takes the lecture's "
        "step, the ΔΦ whose predicted effect J ΔΦ is exactly Δe.": phi + J.T @ de,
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
    hint="Δe is the fraction β of the way from e to the goal; ΔΦ is the joint change whose "
         "predicted effect J ΔΦ equals Δe: solve that linear system, with J at the current "
         "pose, rather than forming J⁻¹ (notebook 06, 'Choosing Δe' and 'Basic Jacobian IK "
         "Technique'). The step returns the new pose, not ΔΦ.",
    returns="an ndarray of shape (M,)")

LOOP = Task(
    name="solve_ik_loop", exercise=EXERCISE,
    title="the basic Jacobian IK loop, with β and a stopping rule",
    weight=2.0, timeout=5.0, make_cases=loop_cases, rtol=1e-6, atol=1e-8,
    hint="follow the lecture's loop (notebook 06, 'Basic Jacobian IK Technique' and 'When do "
         "we stop?'): before each step, test whether e is within tol of the goal; take the "
         "step of task 1 from the current pose; keep every pose, the start first; stop after "
         "max_iter steps at the latest.",
    compare=_loop_compare, returns="an ndarray of shape (iterations + 1, M)")



# --- task 3: from which starts the loop reaches the goal ------------------------------------

def _reaches(arm: PlanarArm, goal: FloatArray, phi0: FloatArray, beta: float, tol: float,
             max_iter: int) -> bool:
    """Whether the lecture's plain loop (the library's, with no clamp, no restart and no
    early give-up) ends within ``tol`` of the goal."""
    r = solve_ik(arm, goal, phi0=phi0, method="inverse", beta=beta, tol=tol,
                 max_iter=max_iter, max_step=NO_CLAMP, restarts=0, patience=max_iter + 1)
    return r.status == "converged"


def _raises(arm: PlanarArm, phi: FloatArray) -> bool:
    """Whether J ΔΦ = Δe cannot be solved at all at ``phi`` (J singular to the last bit)."""
    try:
        np.linalg.solve(arm.jacobian(phi), np.ones(2))
    except np.linalg.LinAlgError:
        return True
    return False


def _steady(arm: PlanarArm, goal: FloatArray, phi0: FloatArray, beta: float, tol: float,
            max_iter: int) -> bool | None:
    """The outcome from ``phi0``, or ``None`` if it is not clear-cut: a start whose J is
    singular without ``np.linalg.solve`` failing on it, or one where moving the start by
    1e-9 or the tolerance by a millionth changes the outcome."""
    if _raises(arm, phi0):
        return False
    if np.linalg.cond(arm.jacobian(phi0)) > 1e8:
        return None
    nudges = [(np.zeros(2), tol), (np.array([1e-9, -1e-9]), tol),
              (np.array([-1e-9, 1e-9]), tol), (np.zeros(2), tol * (1 - 1e-6)),
              (np.zeros(2), tol * (1 + 1e-6))]
    runs = {_reaches(arm, goal, phi0 + d, beta, t, max_iter) for d, t in nudges}
    return runs.pop() if len(runs) == 1 else None


def reach_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[list[float], list[float], list[list[float]], float, float, int, str]] = [
        ([1.0, 1.0], [1.0, 1.0], [[0.3, 0.9], [0.0, 0.0], [1.0, 0.5]], 0.5, 1e-6, 100,
         "the start [0, 0] is the arm stretched along x"),
        ([1.0, 1.0], [2.5, 0.5], [[0.3, 0.9], [-1.0, 2.0]], 0.5, 1e-6, 100,
         "the goal is out of reach"),
        ([1.0, 0.8], [1.0, 1.0], [[-0.3, 1.2], [0.0, 0.0]], 0.1, 1e-6, 20,
         "β = 0.1 with only max_iter = 20 steps"),
        ([1.0, 0.8], [1.0, 1.0], [[-0.3, 1.2], [2.0, -1.0], [0.0, 0.0]], 1.0, 1e-6, 20,
         "the same with β = 1")]
    draws = [(lengths, np.array(goal), [np.array(p) for p in starts], beta, tol, max_iter, about)
             for lengths, goal, starts, beta, tol, max_iter, about in fixed]
    n_fixed = len(draws)
    while len(draws) < n_fixed + (8 if hidden else 4):
        lengths, arm, phi, goal = _draw(rng)
        if rng.random() < 0.25:  # a goal beyond the reach
            goal = np.round(goal / np.linalg.norm(goal) * (sum(lengths) + rng.uniform(0.1, 0.5)),
                            3)
        starts = [phi] + [np.round(rng.uniform(-np.pi, np.pi, 2), 3) for _ in range(2)]
        if rng.random() < 0.5:
            starts.insert(int(rng.integers(len(starts) + 1)), np.array([0.0, 0.0]))
        draws.append((lengths, goal, starts, round(float(rng.uniform(0.4, 1.0)), 2), 1e-6,
                      int(rng.choice([10, 100])), ""))
    cases: list[Case] = []
    for n, (lengths, goal, starts, beta, tol, max_iter, about) in enumerate(draws):
        arm = planar_arm(lengths)
        outcomes = [_steady(arm, goal, p, beta, tol, max_iter) for p in starts]
        if n >= n_fixed:  # keep the clear-cut starts of a random draw
            starts = [p for p, o in zip(starts, outcomes, strict=True) if o is not None]
            outcomes = [o for o in outcomes if o is not None]
            if not starts:
                continue
        expected = np.array(outcomes, dtype=float)
        singular = np.array([_raises(arm, p) for p in starts])
        mistakes = {
            "1 means your loop reaches the goal (||g - e|| <= tol when it stops), 0 that it "
            "does not: yours are the other way round.": 1.0 - expected,
            "from a singular start (J not invertible) the loop cannot take a single step, so "
            "it does not reach the goal: that start is a 0.": np.where(singular, 1.0, expected),
        }
        label = case_label(n, n_fixed) if n < n_fixed else f"random case {len(cases) - n_fixed + 1}"
        cases.append(Case(
            label, {"arm": arm, "goal": goal, "starts": np.array(starts), "beta": beta,
                    "tol": tol, "max_iter": max_iter}, expected, mistakes, about,
            shown=_arm_show(lengths, goal=goal, starts=np.array(starts), beta=beta, tol=tol,
                            max_iter=max_iter)))
    return cases


REACHES = Task(
    name="reaches_goal", exercise=EXERCISE,
    title="from which start poses your loop reaches the goal",
    weight=1.0, timeout=5.0, make_cases=reach_cases, rtol=0.0, atol=1e-9,
    hint="run your solve_ik_loop once per start; 1 if the end effector of its last pose is "
         "within tol of the goal, else 0 (also when the loop cannot even start).",
    returns="an ndarray of one 0 or 1 per start",
    error_hints={"LinAlgError": "from a singular start (J singular, e.g. the arm stretched) "
                                "J ΔΦ = Δe has no solution and np.linalg raises LinAlgError: "
                                "the loop cannot start, so that start does not reach the goal. "
                                "Catch the error and count it as a 0."})

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (STEP, LOOP, REACHES)

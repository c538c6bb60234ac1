"""Exercise 03_arm_2d: the lecture's 2-D arm with two 1-DOF rotational joints, and the direction
its tip moves slowest in."""

from __future__ import annotations

import numpy as np

from ..chain import planar_arm
from .formatting import fmt
from .tasks import Case, FloatArray, Task, case_label

EXERCISE = "03_arm_2d"


def _fk(phi: FloatArray, lengths: list[float]) -> FloatArray:
    """e for the mistakes, written out: angles add along the chain."""
    (l1, l2), (p1, p2) = lengths, phi
    return np.array([l1 * np.cos(p1) + l2 * np.cos(p1 + p2),
                     l1 * np.sin(p1) + l2 * np.sin(p1 + p2)])


def _poses(rng: np.random.Generator,
           hidden: bool) -> list[tuple[str, FloatArray, list[float], str]]:
    fixed: list[tuple[list[float], list[float], str]] = [
        ([0.0, 0.0], [1.0, 1.0], "the arm stretched along x"),
        ([0.0, np.pi / 2], [1.0, 1.0], "the elbow bent 90°"),
        ([0.3, 0.9], [1.0, 1.0], ""),
        ([2.0, -1.2], [1.5, 0.7], "")]
    for _ in range(12 if hidden else 4):
        fixed.append((np.round(rng.uniform(-np.pi, np.pi, 2), 3).tolist(),
                      np.round(rng.uniform(0.5, 2.0, 2), 2).tolist(), ""))
    return [(case_label(i, 4), np.array(phi),
             list(lengths), about) for i, (phi, lengths, about) in enumerate(fixed)]


def fk_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for label, phi, lengths, about in _poses(rng, hidden):
        (l1, l2), (p1, p2) = lengths, phi
        mistakes = {
            "the second link's angle is φ1 + φ2 (angles add along the chain), not φ2 alone.":
                np.array([l1 * np.cos(p1) + l2 * np.cos(p2), l1 * np.sin(p1) + l2 * np.sin(p2)]),
            "degrees vs radians: phi is already in radians, and np.cos/np.sin take radians; "
            "do not convert with np.radians or np.deg2rad.": _fk(np.radians(phi), lengths),
            "degrees vs radians: phi is in radians and np.cos/np.sin take radians; do not "
            "convert with np.degrees.": _fk(np.degrees(phi), lengths),
            "e_x uses cos and e_y uses sin: you swapped them.": _fk(phi, lengths)[::-1],
            "the lengths are swapped: l1 = lengths[0] belongs to the first link (angle φ1).":
                _fk(phi, lengths[::-1]),
        }
        cases.append(Case(label, {"phi": phi, "lengths": lengths},
                          planar_arm(lengths).end_effector(phi), mistakes, about))
    return cases


def jacobian_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for label, phi, lengths, about in _poses(rng, hidden):
        J = planar_arm(lengths).jacobian(phi)
        (l1, l2), (p1, p2) = lengths, phi
        s1, c1, s12, c12 = np.sin(p1), np.cos(p1), np.sin(p1 + p2), np.cos(p1 + p2)
        s2, c2 = np.sin(p2), np.cos(p2)
        mistakes = {
            "wrong sign: d/dφ cos φ = -sin φ, but d/dφ sin φ = +cos φ. Check the sign of each "
            "entry: turning φ1 up moves the tip counter-clockwise about the base.": -J,
            "your columns are swapped: column i must be ∂e/∂φ_i, so column 1 belongs to φ1.":
                J[:, ::-1],
            "rows and columns are swapped (J transposed): J[i, j] = ∂e_i/∂φ_j, so row 0 is "
            "e_x and column 0 is φ1.": J.T,
            "the second link's angle is φ1 + φ2, not φ2 alone: differentiate "
            "l2 cos(φ1 + φ2), not l2 cos φ2.":
                np.array([[-l1 * s1 - l2 * s2, -l2 * s2], [l1 * c1 + l2 * c2, l2 * c2]]),
            "column 1 must include the second link too: turning φ1 swings the whole arm, "
            "both links, so both terms of e_x and of e_y change with φ1.":
                np.array([[-l1 * s1, -l2 * s12], [l1 * c1, l2 * c12]]),
            "degrees vs radians: phi is already in radians; do not convert it.":
                planar_arm(lengths).jacobian(np.radians(phi)),
            "d/dφ sin φ = cos φ and d/dφ cos φ = -sin φ: your sin and cos are swapped.":
                np.array([[-l1 * c1 - l2 * c12, -l2 * c12], [l1 * s1 + l2 * s12, l2 * s12]]),
        }
        cases.append(Case(label, {"phi": phi, "lengths": lengths}, J, mistakes, about))
    return cases


FK = Task(
    name="fk_2d", exercise=EXERCISE,
    title="e = f(Φ) for the two-link arm",
    weight=1.0, timeout=2.0, make_cases=fk_cases, rtol=1e-7, atol=1e-9,
    hint="the end effector is the two links added as vectors, each of its length and "
         "pointing at its angle in the world; link 2's world angle adds up the angles along "
         "the chain (notebook 05, 'Jacobians: a simple 2D robot arm'). Angles are in radians.",
    returns="an ndarray of shape (2,)")

JACOBIAN = Task(
    name="jacobian_2d", exercise=EXERCISE,
    title="J(e, Φ) for the two-link arm",
    weight=2.0, timeout=2.0, make_cases=jacobian_cases, rtol=1e-7, atol=1e-9,
    hint="column i is ∂e/∂φᵢ, how the tip moves when only φᵢ turns (notebook 05, "
         "'Jacobians: ∂e/∂φ1'): differentiate both formulas of task 1 by each angle in turn, "
         "minding that φ1 sits inside both terms (the chain rule).",
    returns="an ndarray of shape (2, 2)")



# --- task 3: the direction the tip moves slowest --------------------------------------------

#: |sin| of the angle between the answer and the slowest direction, and | |u| - 1 |.
DIRECTION_TOL = 1e-6


def _unit(v: FloatArray) -> FloatArray:
    n = float(np.linalg.norm(v))
    out: FloatArray = v / n if n > 0 else v
    return out


def _sine(a: FloatArray, b: FloatArray) -> float:
    """|sin| of the angle between two non-zero 2-vectors, whichever their signs."""
    return abs(float(a[0] * b[1] - a[1] * b[0])) / float(np.linalg.norm(a) * np.linalg.norm(b))


def _signed(u: FloatArray) -> FloatArray:
    """``u`` or ``-u``, the one whose largest entry is positive (either is right)."""
    out: FloatArray = u if u[int(np.argmax(np.abs(u)))] > 0 else -u
    return out + 0.0


def direction_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[list[float], list[float], str]] = [
        ([0.3, 0.9], [1.0, 1.0], ""),
        ([0.4, 0.0], [1.0, 1.0], "the arm stretched: the tip cannot move along it at all"),
        ([0.5, 1.6], [1.0, 1.0], "the lecture notebook's pose, the elbow near a right angle"),
        ([2.0, -1.2], [1.5, 0.7], ""),
        ([0.3, np.pi], [1.5, 0.7], "folded back on itself")]
    draws = [(np.array(phi), lengths, about) for phi, lengths, about in fixed]
    n_fixed = len(draws)
    while len(draws) < n_fixed + (12 if hidden else 4):
        phi = np.round(rng.uniform(-np.pi, np.pi, 2), 3)
        lengths = np.round(rng.uniform(0.5, 2.0, 2), 2).tolist()
        sigma = np.linalg.svd(planar_arm(lengths).jacobian(phi), compute_uv=False)
        if sigma[0] > 1.3 * sigma[1]:  # else the ellipse is nearly a circle: no clear axis
            draws.append((phi, lengths, ""))
    cases: list[Case] = []
    for i, (phi, lengths, about) in enumerate(draws):
        J = planar_arm(lengths).jacobian(phi)
        U, sigma, Vt = np.linalg.svd(J)
        e = planar_arm(lengths).end_effector(phi)
        column = ("a column of J is how the tip moves when one joint turns alone; the "
                  "slowest direction mixes both joints.")
        wrong = [
            ("that is a joint motion (a direction in Φ, a row of Vᵀ): turning the joints "
             "that way moves the tip least. The question asks for a direction in the plane "
             "the tip moves in, a column of U.", Vt[-1]),
            ("that is the direction the tip moves fastest, the ellipse's long axis; the "
             "slowest is the short one, at right angles to it.", U[:, 0]),
            *[(column, c) for c in J.T if np.any(c) and _sine(c, U[:, 0]) > DIRECTION_TOL],
            ("along the arm, toward the base, is the slowest direction only when the arm is "
             "stretched or folded; at a bent pose take the short axis of the ellipse.", e)]
        cases.append(Case(case_label(i, n_fixed), {"phi": phi, "lengths": lengths},
                          _signed(U[:, -1]), {}, about,
                          extra={"wrong": wrong, "sigma": sigma}))
    return cases


def _direction_accept(got: FloatArray, case: Case) -> str | None:
    u = np.asarray(case.expected)
    length = float(np.linalg.norm(got))
    lines = [f"expected: ±{fmt(u)} (either sign)", f"got:      {fmt(got)}"]
    if abs(length - 1.0) > DIRECTION_TOL:
        return "\n".join([*lines, f"|u| = {length:.6g}: return a unit vector (tolerance "
                                   f"{DIRECTION_TOL:g} on |u| - 1)."])
    sine = _sine(got, u)
    if sine > DIRECTION_TOL:
        angle = np.degrees(np.arcsin(min(sine, 1.0)))
        return "\n".join([*lines, f"your direction is {angle:.3g}° away from the slowest one "
                                   f"(tolerance: |sin| of the angle <= {DIRECTION_TOL:g})."])
    return None


def _direction_compare(got: FloatArray, case: Case) -> str | None:
    if got.shape != (2,) or not np.all(np.isfinite(got)) or not np.any(got):
        return None
    if _sine(got, np.asarray(case.expected)) <= DIRECTION_TOL:
        return ("your direction is right, but return it as a unit vector (length 1), not "
                "scaled by a singular value.")
    wrong: list[tuple[str, FloatArray]] = case.extra["wrong"]
    for hint, v in wrong:
        if np.any(v) and _sine(got, np.asarray(v)) <= DIRECTION_TOL:
            return hint
    return None


DIRECTION = Task(
    name="slowest_direction", exercise=EXERCISE,
    title="the unit direction the tip moves slowest in (the short axis of J's ellipse)",
    weight=1.0, timeout=3.0, make_cases=direction_cases,
    hint="the ellipse {J u : |u| = 1} of notebook 05 has its axes along J's left singular "
         "vectors; the short one is the direction the tip moves slowest.",
    compare=_direction_compare, accept=_direction_accept,
    returns="an ndarray of shape (2,), a unit vector")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (FK, JACOBIAN, DIRECTION)

"""Exercise 03_arm_2d: the lecture's 2-D arm with two 1-DOF rotational joints."""

from __future__ import annotations

import numpy as np

from ..chain import planar_arm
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
            "wrong sign: ∂e_x/∂φ = -(...) sin(...) and ∂e_y/∂φ = +(...) cos(...), since "
            "d/dφ cos φ = -sin φ.": -J,
            "your columns are swapped: column i must be ∂e/∂φ_i, so column 1 belongs to φ1.":
                J[:, ::-1],
            "rows and columns are swapped (J transposed): J[i, j] = ∂e_i/∂φ_j, so row 0 is "
            "e_x and column 0 is φ1.": J.T,
            "the second link's angle is φ1 + φ2, not φ2 alone: differentiate "
            "l2 cos(φ1 + φ2), not l2 cos φ2.":
                np.array([[-l1 * s1 - l2 * s2, -l2 * s2], [l1 * c1 + l2 * c2, l2 * c2]]),
            "column 1 must include the second link too: turning φ1 swings the whole arm, "
            "so ∂e_x/∂φ1 = -l1 sin φ1 - l2 sin(φ1 + φ2).":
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
    hint="e_x = l1 cos φ1 + l2 cos(φ1 + φ2), e_y = l1 sin φ1 + l2 sin(φ1 + φ2).",
    returns="an ndarray of shape (2,)")

JACOBIAN = Task(
    name="jacobian_2d", exercise=EXERCISE,
    title="J(e, Φ) for the two-link arm",
    weight=2.0, timeout=2.0, make_cases=jacobian_cases, rtol=1e-7, atol=1e-9,
    hint="differentiate e_x and e_y by φ1 (column 0) and by φ2 (column 1); "
         "d/dφ1 of cos(φ1 + φ2) is -sin(φ1 + φ2).",
    returns="an ndarray of shape (2, 2)")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (FK, JACOBIAN)

"""Exercise 08_null_space: the null-space projector I − J⁺J, and a joint motion that moves
the joints without moving the end effector."""

from __future__ import annotations

import numpy as np

from ..chain import planar_arm
from ..robots import panda
from .formatting import fmt
from .tasks import Case, FloatArray, Task, case_label

EXERCISE = "08_null_space"

#: Singular values below this (relative to the largest) count as zero, for every J drawn.
_RCOND = 1e-10


def _settled(J: FloatArray) -> bool:
    """Whether np.linalg.pinv's default cut-off and a looser one agree on J's rank: then any
    reasonable J⁺ (SVD with a threshold, lstsq) gives the same projector."""
    return bool(np.allclose(np.linalg.pinv(J), np.linalg.pinv(J, rcond=_RCOND), atol=1e-9))


def _random_J(rng: np.random.Generator, N: int, M: int, rank: int) -> FloatArray:
    while True:
        J = np.round(rng.normal(size=(N, rank)) @ rng.normal(size=(rank, M)), 3)
        if rank < min(N, M):  # keep it exactly rank-deficient: repeat a row, zero a column
            J = np.round(rng.normal(size=(N, M)), 3)
            J[-1] = 2.0 * J[0]
            J[:, int(rng.integers(M))] = 0.0
        if _settled(J):
            return J


def _jacobians(rng: np.random.Generator, hidden: bool) -> list[tuple[FloatArray, str]]:
    arm2, arm3 = planar_arm([1.0, 1.0]), planar_arm([1.0, 0.8, 0.5])
    out = [(arm3.jacobian([0.2, 0.5, -0.4]), "3 joints in the plane, J is 2×3"),
           (arm2.jacobian([0.4, 0.0]), "the 2-link arm stretched: square and singular"),
           (arm2.jacobian([0.3, 0.9]), "square and invertible: no null space"),
           (panda().jacobian(np.array([0.0, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8]), orientation=True),
            "the Panda, full pose: J is 6×7"),
           (_random_J(rng, 3, 4, 2), "3×4 of rank 2")]
    for _ in range(10 if hidden else 4):
        N = int(rng.integers(2, 5))
        M = int(rng.integers(N, N + 4))
        rank = min(N, M) - int(rng.random() < 0.4)
        out.append((_random_J(rng, N, M, rank), ""))
    return [(np.round(J, 6), about) for J, about in out if _settled(np.round(J, 6))]


def _projector(J: FloatArray) -> FloatArray:
    P: FloatArray = np.eye(J.shape[1]) - np.linalg.pinv(J) @ J
    return P


def projector_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (J, about) in enumerate(_jacobians(rng, hidden)):
        Jp = np.linalg.pinv(J)
        N, M = J.shape
        P = _projector(J)
        mistakes = {
            "J J⁺ instead of J⁺ J: J J⁺ works on end-effector changes (N×N); the null space "
            "is a set of joint motions, so its projector is M×M.": np.eye(N) - J @ Jp,
            "that is J J⁺: the wrong order (it acts on end-effector changes, N×N), and it "
            "projects onto what J can reach, not onto the motions J does not see.": J @ Jp,
            "that is J⁺ J, the projector onto the motions that do move e; the null space is "
            "what is left, the identity minus it.": Jp @ J,
            "Jᵀ is not J⁺: JᵀJ is no projector (apply it twice and it changes); use the "
            "pseudo-inverse.": np.eye(M) - J.T @ J,
            "wrong sign: a projector leaves a motion that is already in the null space as it "
            "is; yours turns it around.": -P,
        }
        cases.append(Case(case_label(i, 5), {"J": J}, P, mistakes, about))
    return cases


def _projector_compare(got: FloatArray, case: Case) -> str | None:
    N, M = case.inputs["J"].shape
    if N != M and got.shape == (N, N):
        return (f"your matrix is {N}×{N}, the size of J J⁺; the projector acts on joint "
                f"motions ΔΦ, so it is M×M = {M}×{M}.")
    return None


def motion_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (J, about) in enumerate(_jacobians(rng, hidden)):
        M = J.shape[1]
        z = np.round(rng.normal(size=M), 3)
        P = _projector(J)
        Jp = np.linalg.pinv(J)
        mistakes = {
            "that is z itself: most of z moves the end effector; keep only the part that "
            "does not (the projector applied to z).": z,
            "that is J⁺J z, the part of z that moves the end effector: the null motion is "
            "the rest of z.": Jp @ J @ z,
            "wrong sign: the closest null motion points along z's own null-space part, not "
            "against it.": -P @ z,
        }
        cases.append(Case(case_label(i, 5), {"J": J, "z": z}, P @ z, mistakes, about))
    return cases


def _motion_compare(got: FloatArray, case: Case) -> str | None:
    J, z = case.inputs["J"], case.inputs["z"]
    if got.shape != z.shape:
        return None
    moved = J @ got
    if not np.allclose(moved, 0.0, atol=1e-7):
        return (f"your ΔΦ moves the end effector: J·ΔΦ = {fmt(moved)}, not 0. A null motion "
                f"must leave e where it is.")
    if float(np.linalg.norm(got)) > float(np.linalg.norm(z)) + 1e-9:
        return (f"J·ΔΦ = 0 holds, but ‖ΔΦ‖ = {np.linalg.norm(got):.4g} > ‖z‖ = "
                f"{np.linalg.norm(z):.4g}: the closest null motion to z is never longer "
                f"than z.")
    return ("J·ΔΦ = 0 holds, but ΔΦ is not the null motion closest to z (e.g. 0 never moves "
            "the hand either): project z onto the null space.")


PROJECTOR = Task(
    name="null_space_projector", exercise=EXERCISE,
    title="the null-space projector I − J⁺J (M×M)",
    weight=2.0, timeout=3.0, make_cases=projector_cases, rtol=1e-7, atol=1e-8,
    hint="the projector keeps what J does not see: the identity (one row per joint) minus "
         "the projector onto the row space of J.",
    compare=_projector_compare, returns="an ndarray of shape (M, M)")

MOTION = Task(
    name="null_motion", exercise=EXERCISE,
    title="the part of z that leaves e where it is: J·ΔΦ = 0, as close to z as possible",
    weight=1.0, timeout=3.0, make_cases=motion_cases, rtol=1e-7, atol=1e-8,
    hint="ΔΦ must satisfy J·ΔΦ = 0 and be the closest such motion to z.",
    compare=_motion_compare, returns="an ndarray of shape (M,)")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (PROJECTOR, MOTION)

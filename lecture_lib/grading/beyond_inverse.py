"""Exercise 07_beyond_inverse: when J⁻¹ does not exist: the transpose step and damped least
squares, and how far one DLS step can go where J⁻¹'s would explode."""

from __future__ import annotations

import numpy as np

from ..chain import Chain, Hinge, Slider, planar_arm
from ..ik import step_dls, step_transpose
from .tasks import Case, FloatArray, Task, case_label

#: (J, Δe, λ, about): one linear system for a step rule.
System = tuple[FloatArray, FloatArray, float, str]

EXERCISE = "07_beyond_inverse"


def _reference(J: FloatArray, de: FloatArray, damping: float) -> FloatArray:
    """The library's step rule: ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe."""
    dphi: FloatArray = step_dls(J[None], de[None], np.array([float(damping)]))[0]
    return dphi


def _transpose_reference(J: FloatArray, de: FloatArray) -> FloatArray:
    """The library's step rule: ΔΦ = α Jᵀ Δe with the best α (0 when J Jᵀ Δe = 0)."""
    dphi: FloatArray = step_transpose(J[None], de[None])[0]
    return dphi


def _systems(rng: np.random.Generator, hidden: bool) -> list[System]:
    arm2, arm3 = planar_arm([1.0, 1.0]), planar_arm([1.0, 0.8, 0.5])
    spatial = Chain([Hinge(axis=(0, 0, 1)), Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
                     Hinge(offset=(1, 0, 0), axis=(0, 1, 0)),
                     Slider(offset=(0.5, 0, 0), axis=(1, 0, 0))],
                    tip=(0.2, 0, 0))
    out: list[System] = [
        (arm2.jacobian([0.3, 0.9]), np.array([0.1, -0.2]), 0.1, "the 2-link arm, square J"),
        (arm2.jacobian([0.4, 0.0]), np.array([0.0, 0.3]), 0.1,
         "the arm stretched: J is singular, J⁻¹ does not exist"),
        (arm3.jacobian([0.2, 0.5, -0.4]), np.array([0.2, 0.1]), 0.05,
         "3 joints, 2 DOFs: J is 2×3"),
        (spatial.jacobian([0.1, 0.4, -0.3, 0.2]), np.array([0.05, -0.1, 0.2]), 0.2,
         "a 3-D chain, J is 3×4")]
    for _ in range(10 if hidden else 4):
        chain: Chain = arm3 if rng.random() < 0.5 else spatial
        phi = np.round(chain.sample_phi(rng), 3)
        out.append((chain.jacobian(phi), np.round(rng.normal(scale=0.3, size=chain.e_size), 3),
                    round(float(10 ** rng.uniform(-2, 0)), 3), ""))
    return out


def dls_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (J, de, damping, about) in enumerate(_systems(rng, hidden)):
        J, de = np.round(np.asarray(J, dtype=float), 6), np.asarray(de, dtype=float)
        N = J.shape[0]
        JJt = J @ J.T
        mistakes = {
            "the damping enters squared: J Jᵀ + λ² I, not J Jᵀ + λ I.":
                J.T @ np.linalg.solve(JJt + damping * np.eye(N), de),
            "that is the undamped step J⁺ Δe (the pseudo-inverse): the damping λ is "
            "missing, and it is what keeps the step bounded near a singular pose.":
                np.linalg.pinv(J) @ de,
            "add λ² I, do not subtract it: the damping makes J Jᵀ + λ² I safely invertible.":
                J.T @ np.linalg.solve(JJt - damping**2 * np.eye(N), de),
            "you forgot the Jᵀ in front: the solve gives one entry per end-effector DOF, "
            "like Δe; ΔΦ needs one entry per joint.":
                np.linalg.solve(JJt + damping**2 * np.eye(N), de),
            "that is the plain transpose step Jᵀ Δe.": J.T @ de,
            "wrong sign: ΔΦ should move e along Δe, toward the goal, not away from it.":
                -_reference(J, de, damping),
        }
        cases.append(Case(case_label(i, 4), {"J": J, "de": de, "damping": damping},
                          _reference(J, de, damping), mistakes, about))
    return cases


def transpose_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    systems = _systems(rng, hidden)
    arm2 = planar_arm([1.0, 1.0])
    systems.insert(2, (arm2.jacobian([0.0, 0.0]), np.array([0.3, 0.0]), 0.0,
                       "stretched along x, Δe along the arm: Jᵀ Δe = 0"))
    cases: list[Case] = []
    for i, (J, de, _, about) in enumerate(systems):
        J, de = np.round(np.asarray(J, dtype=float), 6), np.round(np.asarray(de, dtype=float), 6)
        g = J.T @ de
        jjt = J @ g
        alpha = float(de @ jjt / (jjt @ jjt)) if jjt @ jjt > 1e-300 else 0.0
        mistakes = {
            "that is Jᵀ Δe with α = 1: the direction is right, its length is not. α is the "
            "step length that brings the predicted change of e closest to Δe (notebook 10, "
            "'The Jacobian transpose').": g,
            "α is upside down: numerator and denominator are swapped. α grows with how much "
            "of Δe lies along J Jᵀ Δe, and shrinks as J Jᵀ Δe gets longer.":
                (float(jjt @ jjt / (de @ jjt)) if abs(de @ jjt) > 1e-300 else 0.0) * g,
            "wrong sign: ΔΦ should move e toward the goal, along +Jᵀ Δe.": -alpha * g,
            "that is the pseudo-inverse step J⁺ Δe; this task asks for the transpose step.":
                np.linalg.pinv(J) @ de,
        }
        cases.append(Case(case_label(i, 5), {"J": J, "de": de}, _transpose_reference(J, de),
                          mistakes, about))
    return cases


TRANSPOSE = Task(
    name="transpose_step", exercise=EXERCISE,
    title="the transpose step ΔΦ = α Jᵀ Δe, no inverse at all",
    weight=1.0, timeout=2.0, make_cases=transpose_cases, rtol=1e-7, atol=1e-9,
    hint="Jᵀ Δe is the direction in which the error falls fastest; α is the step length "
         "along it whose predicted effect, α J Jᵀ Δe, comes closest to Δe (notebook 10, 'The "
         "Jacobian transpose'). Check the case J Jᵀ Δe = 0 (no step, not 0 / 0) and the sign.",
    returns="an ndarray of shape (M,)")

DLS = Task(
    name="dls_step", exercise=EXERCISE,
    title="the damped least squares step ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe",
    weight=2.0, timeout=2.0, make_cases=dls_cases, rtol=1e-7, atol=1e-9,
    hint="DLS asks for the ΔΦ that best achieves J ΔΦ ≈ Δe while keeping λ ΔΦ small; the "
         "damping makes its N×N system solvable for every λ > 0 (notebook 10, 'Damped least "
         "squares'). Solve that system rather than forming an inverse, and check the shape: "
         "one entry per joint.",
    returns="an ndarray of shape (M,)")



# --- task 3: how far one DLS step can go ----------------------------------------------------

def _dls_matrix(J: FloatArray, damping: float) -> FloatArray:
    """The library's DLS step as a matrix: column k is the step for Δe = the k-th unit vector."""
    N = J.shape[0]
    D: FloatArray = step_dls(np.repeat(J[None], N, axis=0), np.eye(N),
                             np.full(N, float(damping))).T
    return D


def gain_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    arm2 = planar_arm([1.0, 1.0])
    systems = _systems(rng, hidden)
    systems.insert(2, (arm2.jacobian([0.0, 0.1]), np.zeros(2), 0.1,
                       "next to the stretched arm: σ₂ ≈ 0.045, J⁻¹ would multiply by 22"))
    systems.insert(3, (arm2.jacobian([0.3, 0.9]), np.zeros(2), 0.5, "λ = 0.5, between the σᵢ"))
    cases: list[Case] = []
    for i, (J, _, damping, about) in enumerate(systems):
        J = np.round(np.asarray(J, dtype=float), 6)
        sigma = np.linalg.svd(J, compute_uv=False)
        lam = float(damping)
        D = _dls_matrix(J, lam)
        mistakes = {
            "1/(2λ) is only a bound: a DLS step reaches it only if some σᵢ equals λ exactly. "
            "Which of J's singular directions gets the largest factor here?": 1.0 / (2.0 * lam),
            "the biggest σ does not give the biggest step: σ/(σ² + λ²) peaks at σ = λ, so "
            "look at every singular value.": sigma[0] / (sigma[0] ** 2 + lam**2),
            "the damping enters squared: σ/(σ² + λ²), not σ/(σ² + λ).":
                float(np.max(sigma / (sigma**2 + lam))),
            "that adds up every direction (the Frobenius norm); one step goes one way: the "
            "largest |ΔΦ| for |Δe| = 1 is the largest singular value of the step's matrix.":
                float(np.linalg.norm(D)),
        }
        if sigma[-1] > 1e-9:
            mistakes["that is 1/σ_min, the undamped gain of J⁻¹ or J⁺; DLS divides by "
                     "σ² + λ², never by σ alone."] = 1.0 / sigma[-1]
        cases.append(Case(case_label(i, 6), {"J": J, "damping": lam},
                          float(np.linalg.norm(D, 2)), mistakes, about))
    return cases


GAIN = Task(
    name="dls_gain", exercise=EXERCISE,
    title="the largest |ΔΦ| one DLS step can take for |Δe| = 1",
    weight=1.0, timeout=3.0, make_cases=gain_cases, rtol=1e-4, atol=1e-9,
    hint="one DLS step treats each singular direction of J on its own, stretching or "
         "shrinking Δe's part along it (notebook 10, 'One filter per singular direction, "
         "computed'): which way of Δe gets stretched most? Or measure it: send many unit Δe "
         "through your dls_step and keep the longest ΔΦ.",
    returns="a float")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (TRANSPOSE, DLS, GAIN)

"""Exercise 06_full_pose: the orientation rows of the full-pose Jacobian (a'_i for a hinge,
0 for a slider) and the orientation error, the rotation vector of R_g R_eᵀ."""

from __future__ import annotations

import numpy as np

from ..chain import Chain, Hinge, Slider
from ..transforms import rotation_from_vector, rotation_vector
from .formatting import show_chain
from .tasks import Case, FloatArray, Task, case_label

EXERCISE = "06_full_pose"


def _unit(rng: np.random.Generator) -> FloatArray:
    v = rng.normal(size=3)
    unit: FloatArray = v / np.linalg.norm(v)
    return unit


def _vec3(v: FloatArray) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return x, y, z


def _chains(rng: np.random.Generator, hidden: bool) -> list[tuple[Chain, FloatArray, str]]:
    zyz = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)), Hinge(offset=(1, 0, 0), axis=(0, 1, 0)),
                 Hinge(offset=(1, 0, 0), axis=(0, 0, 1))], tip=(0.5, 0, 0))
    with_slider = Chain([Hinge(axis=(0, 0, 1)), Slider(offset=(0, 0, 0.5), axis=(1, 0, 0)),
                         Hinge(offset=(0.5, 0, 0), axis=(0, 1, 0))], tip=(0.3, 0, 0))
    fixed = [(zyz, np.array([0.1, 0.2, 0.3]), "three hinges, axes z, y, z"),
             (with_slider, np.array([0.4, 0.3, -0.5]), "hinge, slider, hinge")]
    for k in range(10 if hidden else 4):
        M = int(rng.integers(2, 7))
        sliders = rng.random(M) < 0.3
        if k % 2 == 0:
            sliders[int(rng.integers(1, M))] = True  # every other chain has a slider
        joints = [(Slider if s else Hinge)(
            offset=_vec3(np.round(rng.uniform(-1, 1, 3), 2)) if i else (0, 0, 0),
            axis=_vec3(np.round(_unit(rng), 3))) for i, s in enumerate(sliders)]
        fixed.append((Chain(joints, tip=np.round(rng.uniform(-1, 1, 3), 2)),
                      np.round(rng.uniform(-np.pi, np.pi, M), 3), ""))
    return fixed


def _world_axes(chain: Chain, phi: FloatArray) -> FloatArray:
    """(3, M): a'_i = W_parent a_i for every joint, hinge or slider (for the mistakes)."""
    W = chain.world_matrices(phi)
    cols = [(np.eye(3) if i == 0 else W[i - 1][:3, :3]) @ np.asarray(j.axis, dtype=float)
            for i, j in enumerate(chain.joints)]
    axes: FloatArray = np.array(cols).T
    return axes


def rows_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (chain, phi, about) in enumerate(_chains(rng, hidden)):
        full = chain.jacobian(phi, orientation=True)
        rows, position = full[3:], full[:3]
        hinge = chain.is_hinge
        local = np.array([j.axis for j in chain.joints], dtype=float).T * hinge
        crossed = position * hinge  # a'_i × (e − r'_i) for a hinge, 0 for a slider
        mistakes = {
            "those are the position rows a'ᵢ × (e − r'ᵢ): a turn about a'ᵢ turns the end "
            "effector about a'ᵢ itself, so orientation row entries are just a'ᵢ.": position,
            "a'ᵢ × (e − r'ᵢ) is how fast e moves; the angular velocity per unit φᵢ is the "
            "world axis a'ᵢ alone (no lever arm).": crossed,
            "use the world axis a'ᵢ = W_parent · aᵢ (a direction, w = 0), not the local "
            "joint.axis aᵢ, which is in the parent's frame.": local,
            "a slider turns nothing: its orientation column is 0, not a'ᵢ.": _world_axes(chain,
                                                                                      phi),
            "wrong sign: turning by +φᵢ about a'ᵢ gives the angular velocity +a'ᵢ.": -rows,
            "your matrix is transposed: 3 rows (x, y, z of the turn), one column per joint, "
            "shape (3, M).": rows.T,
        }
        kinds = ", ".join("hinge" if h else "slider" for h in hinge)
        shown = show_chain(chain, phi, f"joints ({kinds})")
        cases.append(Case(case_label(i, 2), {"chain": chain, "phi": phi}, rows, mistakes, about,
                          shown=shown))
    return cases


def _rotation(rng: np.random.Generator, angle: float | None = None) -> FloatArray:
    theta = float(rng.uniform(0.1, 3.0)) if angle is None else angle
    R: FloatArray = rotation_from_vector(theta * _unit(rng))
    return R


def error_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    Rz = rotation_from_vector((0.0, 0.0, 0.5))
    tilt = rotation_from_vector((0.3, -0.2, 0.1))
    pairs: list[tuple[FloatArray, FloatArray, str]] = [
        (Rz, np.eye(3), "R_e = I, the goal turned 0.5 about z"),
        (tilt @ Rz, Rz, "the goal is R_e turned by a small tilt"),
        (tilt, tilt, "R_g = R_e: no error"),
        (rotation_from_vector((np.pi - 1e-3) * np.array([0.0, 0.6, 0.8])) @ tilt, tilt,
         "a turn of almost π"),
    ]
    near_pi = (np.pi - 1e-3, np.pi - 1e-5, np.pi - 1e-6) if hidden else ()
    for angle in near_pi:  # sin θ ≈ 0: the skew part alone cannot give the axis
        R_e = _rotation(rng)
        pairs.append((_rotation(rng, angle) @ R_e, R_e, "a turn of almost π"))
    for _ in range(10 if hidden else 4):
        R_e = _rotation(rng)
        pairs.append((_rotation(rng) @ R_e, R_e, ""))
    cases: list[Case] = []
    for i, (R_goal, R_e, about) in enumerate(pairs):
        v = rotation_vector(R_goal @ R_e.T)
        theta = float(np.linalg.norm(v))
        mistakes = {
            "R_eᵀ R_g is the turn in the end effector's own frame; the error (like e and a'ᵢ "
            "in J) is the turn in world space: undo R_e, then do R_g.":
                rotation_vector(R_e.T @ R_goal),
            "wrong sign: that turns R_g into R_e; the error turns R_e toward the goal.":
                rotation_vector(R_e @ R_goal.T),
            "degrees vs radians: the rotation vector's length is the angle θ in radians "
            "(θ·a), like every φ in J.": np.degrees(v),
            "return the rotation vector θ·a (3 numbers), not only the angle θ.": theta,
            "return θ·a: the unit axis a alone loses how far to turn.":
                v / theta if theta > 0 else v,
        }
        cases.append(Case(case_label(i, 4), {"R_goal": R_goal, "R_e": R_e}, v, mistakes, about,
                          extra={"theta": theta}))
    return cases


def _error_compare(got: FloatArray, case: Case) -> str | None:
    if got.shape == (3, 3):
        return "return the rotation vector (3,), not the rotation matrix R_g R_eᵀ itself."
    if got.shape == (1,):
        return "return the rotation vector θ·a (3 numbers), not only the angle θ."
    known = any(np.shape(m) == got.shape and np.allclose(got, m) for m in case.mistakes.values())
    if case.extra["theta"] > np.pi - 0.01 and got.shape == (3,) and not known:
        return ("near θ = π, sin θ ≈ 0 and the skew part of R is ≈ 0: take the axis from the "
                "symmetric part (the task's last bullet), and only its sign from the skew part.")
    return None


ROWS = Task(
    name="orientation_rows", exercise=EXERCISE,
    title="the orientation rows of the full-pose J: a'ᵢ per hinge, 0 per slider",
    weight=1.0, timeout=3.0, make_cases=rows_cases, rtol=1e-7, atol=1e-9,
    hint="column i is how fast the end effector turns per unit φᵢ: a hinge turns everything "
         "after it about its world axis (a direction, from its parent's world matrix), a "
         "slider turns nothing (notebook 08, 'The orientation rows of the Jacobian' and 'A "
         "slider's column').",
    returns="an ndarray of shape (3, M)")

ERROR = Task(
    name="orientation_error", exercise=EXERCISE,
    title="the orientation error: the rotation vector of R_g R_eᵀ",
    weight=2.0, timeout=3.0, make_cases=error_cases, rtol=1e-7, atol=1e-8,
    hint="the error is the turn that takes R_e to R_g in world space (undo R_e, then do R_g), "
         "written as its rotation vector θ·a, the log map (notebook 08, 'How far apart are two "
         "orientations?'). Check a turn you know, and one of almost π, where the skew part "
         "says little about the axis.",
    compare=_error_compare, returns="an ndarray of shape (3,)")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (ROWS, ERROR)

"""Exercise 04_jacobian_3d: the geometric Jacobian, one column a'_i x (e - r'_i) per hinge."""

from __future__ import annotations

import numpy as np

from ..chain import Chain, Hinge
from ..transforms import rotation, transform_direction, transform_point, translation
from .core import Case, Task, fmt, register

EXERCISE = "04_jacobian_3d"


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _world(rng):
    """A random rigid world matrix W_parent."""
    shift = translation(np.round(rng.uniform(-2, 2, 3), 2))
    return shift @ rotation(_unit(rng), rng.uniform(-np.pi, np.pi))


def pivot_cases(rng, hidden):
    fixed = [(np.eye(4), [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], "W_parent = I: nothing moves"),
             (translation((1.0, 2.0, 3.0)), [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
              "a pure translation moves r but not a"),
             (translation((0.5, 0.0, 0.0)) @ rotation((0, 0, 1), np.pi / 2), [1.0, 0.0, 0.0],
              [1.0, 0.0, 0.0], "a quarter turn about z, then a shift")]
    for _ in range(12 if hidden else 4):
        fixed.append((_world(rng), np.round(rng.uniform(-1, 1, 3), 2).tolist(),
                      np.round(_unit(rng), 3).tolist(), ""))
    cases = []
    for i, (W, r, a, about) in enumerate(fixed):
        a = (np.asarray(a) / np.linalg.norm(a)).tolist()
        R, t = W[:3, :3], W[:3, 3]
        r_w, a_w = transform_point(W, r), transform_direction(W, a)
        mistakes = {
            "a'ᵢ is a direction: w = 0, so the translation must not apply to the axis "
            "(use W[:3, :3] @ a).": np.array([r_w, R @ a + t]),
            "r'ᵢ is a position: w = 1, so the translation W[:3, 3] applies to the pivot.":
                np.array([R @ r, a_w]),
            "return (r', a') in this order: the pivot first, then the axis.": np.array([a_w, r_w]),
            "use W_parent · v, not its transpose.": np.array([R.T @ r + t, R.T @ a]),
            "transform both by W_parent: the results are in world space.": np.array([r, a]),
        }
        label = f"fixed case {i + 1}" if i < 3 else f"random case {i - 2}"
        cases.append(Case(label, {"W_parent": W, "offset": r, "axis": a},
                          np.array([r_w, a_w]), mistakes, about,
                          shown=f"W_parent = {fmt(np.round(W, 4))}, "
                                f"offset = {fmt(np.array(r))}, axis = {fmt(np.array(a))}"))
    return cases


def _pivot_compare(got, case):
    if got.shape == (2, 4):
        return "return 3-vectors: drop the homogeneous w component, v[:3]."
    return None


def _chains(rng, hidden):
    zyz = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)), Hinge(offset=(1, 0, 0), axis=(0, 1, 0)),
                 Hinge(offset=(1, 0, 0), axis=(0, 0, 1))], tip=(0.5, 0, 0))
    flat = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)), Hinge(offset=(1, 0, 0), axis=(0, 0, 1))],
                 tip=(1, 0, 0))
    fixed = [(zyz, np.array([0.1, 0.2, 0.3]), "three hinges, axes z, y, z"),
             (flat, np.array([0.0, 0.0]), "the planar arm in 3-D, stretched")]
    for _ in range(10 if hidden else 4):
        M = int(rng.integers(2, 6))
        joints = [Hinge(offset=np.round(rng.uniform(-1, 1, 3), 2) if i else (0, 0, 0),
                        axis=np.round(_unit(rng), 3)) for i in range(M)]
        fixed.append((Chain(joints, tip=np.round(rng.uniform(-1, 1, 3), 2)),
                      np.round(rng.uniform(-np.pi, np.pi, M), 3), ""))
    return fixed


def _columns(chain, phi, parent_of, point_w=1.0, axis_w=0.0, sign=1.0, lever=True):
    """Jacobian columns built with a possibly wrong choice of frame, for the mistakes."""
    W = chain.world_matrices(phi)
    e = chain.end_effector(phi)
    cols = []
    for i, joint in enumerate(chain.joints):
        P = parent_of(W, i)
        r_w = P[:3, :3] @ np.asarray(joint.offset) + point_w * P[:3, 3]
        a_w = P[:3, :3] @ np.asarray(joint.axis) + axis_w * P[:3, 3]
        arm = e - r_w if lever else e
        cols.append(sign * np.cross(a_w, arm))
    return np.array(cols).T


def _parent(W, i):
    return np.eye(4) if i == 0 else W[i - 1]


def jacobian_cases(rng, hidden):
    cases = []
    for i, (chain, phi, about) in enumerate(_chains(rng, hidden)):
        J = chain.jacobian(phi)
        mistakes = {
            "forgot the parent transform: a'ᵢ = W_parent · aᵢ and r'ᵢ = W_parent · rᵢ are in "
            "world space, while joint.axis and joint.offset are in the parent's frame.":
                _columns(chain, phi, lambda W, k: np.eye(4)),
            "off by one in the loop: joint i's pivot and axis come from its parent's world "
            "matrix W[i - 1] (the identity for i = 0), not from its own W[i].":
                _columns(chain, phi, lambda W, k: W[k]),
            "off by one in the loop: W[i - 1] with i = 0 is W[-1], the last joint's matrix; "
            "the base's parent is the identity.":
                _columns(chain, phi, lambda W, k: W[k - 1]),
            "wrong sign: the column is a'ᵢ × (e - r'ᵢ), and a × b = -(b × a).":
                _columns(chain, phi, _parent, sign=-1.0),
            "r'ᵢ is a position: transform the offset with w = 1 (the translation applies).":
                _columns(chain, phi, _parent, point_w=0.0),
            "a'ᵢ is a direction: transform the axis with w = 0 (no translation).":
                _columns(chain, phi, _parent, axis_w=1.0),
            "the lever arm is e - r'ᵢ, from the pivot to the end effector, not e alone.":
                _columns(chain, phi, _parent, lever=False),
            "your J is transposed: it has one column per joint, shape (3, M).": J.T,
        }
        shown = (f"chain with {chain.dof} hinges: offsets = "
                 f"{fmt(np.array([j.offset for j in chain.joints]))}, axes = "
                 f"{fmt(np.array([j.axis for j in chain.joints]))}, tip = {fmt(chain.tip)}; "
                 f"phi = {fmt(phi)}")
        label = f"fixed case {i + 1}" if i < 2 else f"random case {i - 1}"
        cases.append(Case(label, {"chain": chain, "phi": phi}, J, mistakes, about, shown=shown))
    return cases


PIVOT = register(Task(
    name="pivot_and_axis", exercise=EXERCISE,
    title="r'ᵢ = W_parent · rᵢ (w = 1) and a'ᵢ = W_parent · aᵢ (w = 0)",
    weight=1.0, timeout=2.0, make_cases=pivot_cases, rtol=1e-7, atol=1e-9,
    hint="append w = 1 to the offset and w = 0 to the axis, multiply by W_parent, keep [:3].",
    compare=_pivot_compare, returns="a tuple (r', a') of two 3-vectors"))

JACOBIAN = register(Task(
    name="jacobian_3d", exercise=EXERCISE,
    title="J, one column a'ᵢ × (e - r'ᵢ) per hinge",
    weight=2.0, timeout=3.0, make_cases=jacobian_cases, rtol=1e-7, atol=1e-9,
    hint="for each joint i: W_parent = I (i = 0) or W[i - 1]; r' and a' from it; "
         "column i = np.cross(a', e - r').",
    returns="an ndarray of shape (3, M)"))

"""Exercise 05_jacobian_3d: the geometric Jacobian, one column a'_i x (e - r'_i) per hinge, and
the angle at which a square one becomes singular."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..chain import Chain, Hinge
from ..transforms import rotation, transform_direction, transform_point, translation
from .formatting import fmt, show_chain
from .tasks import Case, FloatArray, Task, case_label

#: ``parent_of(W, i)``: the world matrix a joint's offset and axis are taken in.
ParentOf = Callable[[FloatArray, int], FloatArray]

EXERCISE = "05_jacobian_3d"


def _unit(rng: np.random.Generator) -> FloatArray:
    v = rng.normal(size=3)
    unit: FloatArray = v / np.linalg.norm(v)
    return unit


def _world(rng: np.random.Generator) -> FloatArray:
    """A random rigid world matrix W_parent."""
    shift = translation(np.round(rng.uniform(-2, 2, 3), 2))
    W: FloatArray = shift @ rotation(_unit(rng), rng.uniform(-np.pi, np.pi))
    return W


def _vec3(v: FloatArray) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return x, y, z


def pivot_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    fixed: list[tuple[FloatArray, list[float], list[float], str]] = [
        (np.eye(4), [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], "W_parent = I: nothing moves"),
        (translation((1.0, 2.0, 3.0)), [1.0, 0.0, 0.0], [0.0, 1.0, 0.0],
         "a pure translation moves r but not a"),
        (translation((0.5, 0.0, 0.0)) @ rotation((0, 0, 1), np.pi / 2), [1.0, 0.0, 0.0],
         [1.0, 0.0, 0.0], "a quarter turn about z, then a shift")]
    for _ in range(12 if hidden else 4):
        fixed.append((_world(rng), np.round(rng.uniform(-1, 1, 3), 2).tolist(),
                      np.round(_unit(rng), 3).tolist(), ""))
    cases: list[Case] = []
    for i, (W, r, unscaled, about) in enumerate(fixed):
        a = (np.asarray(unscaled) / np.linalg.norm(unscaled)).tolist()
        R, t = W[:3, :3], W[:3, 3]
        r_w, a_w = transform_point(W, r), transform_direction(W, a)
        mistakes = {
            "a'ᵢ is a direction: w = 0, so only the rotation part of W_parent acts on the "
            "axis; the translation must not (notebook 07, 'Why w matters').":
                np.array([r_w, R @ a + t]),
            "r'ᵢ is a position: w = 1, so W_parent's translation applies to the pivot, as well "
            "as its rotation.": np.array([R @ r, a_w]),
            "return (r', a') in this order: the pivot first, then the axis.": np.array([a_w, r_w]),
            "use W_parent · v, not its transpose.": np.array([R.T @ r + t, R.T @ a]),
            "transform both by W_parent: the results are in world space.": np.array([r, a]),
        }
        cases.append(Case(case_label(i, 3), {"W_parent": W, "offset": r, "axis": a},
                          np.array([r_w, a_w]), mistakes, about,
                          shown=f"W_parent = {fmt(np.round(W, 4))}, "
                                f"offset = {fmt(np.array(r))}, axis = {fmt(np.array(a))}"))
    return cases


def _pivot_compare(got: FloatArray, case: Case) -> str | None:
    if got.shape == (2, 4):
        return ("return 3-vectors: the homogeneous w is only there for the 4×4 "
                "multiplication; the pivot and the axis have three coordinates each.")
    return None


def _chains(rng: np.random.Generator, hidden: bool) -> list[tuple[Chain, FloatArray, str]]:
    zyz = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)), Hinge(offset=(1, 0, 0), axis=(0, 1, 0)),
                 Hinge(offset=(1, 0, 0), axis=(0, 0, 1))], tip=(0.5, 0, 0))
    flat = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)), Hinge(offset=(1, 0, 0), axis=(0, 0, 1))],
                 tip=(1, 0, 0))
    fixed = [(zyz, np.array([0.1, 0.2, 0.3]), "three hinges, axes z, y, z"),
             (flat, np.array([0.0, 0.0]), "the planar arm in 3-D, stretched")]
    for _ in range(10 if hidden else 4):
        M = int(rng.integers(2, 6))
        joints = [Hinge(offset=_vec3(np.round(rng.uniform(-1, 1, 3), 2)) if i else (0, 0, 0),
                        axis=_vec3(np.round(_unit(rng), 3))) for i in range(M)]
        fixed.append((Chain(joints, tip=np.round(rng.uniform(-1, 1, 3), 2)),
                      np.round(rng.uniform(-np.pi, np.pi, M), 3), ""))
    return fixed


def _columns(chain: Chain, phi: FloatArray, parent_of: ParentOf, point_w: float = 1.0,
             axis_w: float = 0.0, sign: float = 1.0, lever: bool = True) -> FloatArray:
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
    J: FloatArray = np.array(cols).T
    return J


def _parent(W: FloatArray, i: int) -> FloatArray:
    P: FloatArray = np.eye(4) if i == 0 else W[i - 1]
    return P


def jacobian_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    cases: list[Case] = []
    for i, (chain, phi, about) in enumerate(_chains(rng, hidden)):
        J = chain.jacobian(phi)
        mistakes = {
            "forgot the parent transform: joint.axis and joint.offset are in the parent's "
            "frame, and the column needs the axis and the pivot in world space (task 1).":
                _columns(chain, phi, lambda W, k: np.eye(4)),
            "off by one in the loop: joint i's pivot and axis come from its parent's world "
            "matrix, the joint before it (the identity for the base), not from its own.":
                _columns(chain, phi, lambda W, k: W[k]),
            "off by one in the loop: W[i - 1] with i = 0 is W[-1], the last joint's matrix; "
            "the base's parent is the identity.":
                _columns(chain, phi, lambda W, k: W[k - 1]),
            "wrong sign: the order of a cross product matters, a × b = -(b × a); the "
            "lecture's column crosses the axis with the lever arm, in that order.":
                _columns(chain, phi, _parent, sign=-1.0),
            "r'ᵢ is a position: transform the offset with w = 1 (the translation applies).":
                _columns(chain, phi, _parent, point_w=0.0),
            "a'ᵢ is a direction: transform the axis with w = 0 (no translation).":
                _columns(chain, phi, _parent, axis_w=1.0),
            "the lever arm is e - r'ᵢ, from the pivot to the end effector, not e alone.":
                _columns(chain, phi, _parent, lever=False),
            "your J is transposed: it has one column per joint, shape (3, M).": J.T,
        }
        shown = show_chain(chain, phi, "hinges")
        cases.append(Case(case_label(i, 2), {"chain": chain, "phi": phi}, J, mistakes, about,
                          shown=shown))
    return cases


PIVOT = Task(
    name="pivot_and_axis", exercise=EXERCISE,
    title="r'ᵢ = W_parent · rᵢ (w = 1) and a'ᵢ = W_parent · aᵢ (w = 0)",
    weight=1.0, timeout=2.0, make_cases=pivot_cases, rtol=1e-7, atol=1e-9,
    hint="r'ᵢ and a'ᵢ are the joint's offset and axis seen in world space: a position moves "
         "with the parent's rotation and its translation, w = 1; a direction only turns, "
         "w = 0 (notebook 07, 'Pivot and axis in world space' and 'Why w matters'). Return "
         "two 3-vectors, the pivot first.",
    compare=_pivot_compare, returns="a tuple (r', a') of two 3-vectors")

JACOBIAN = Task(
    name="jacobian_3d", exercise=EXERCISE,
    title="J, one column a'ᵢ × (e - r'ᵢ) per hinge",
    weight=2.0, timeout=3.0, make_cases=jacobian_cases, rtol=1e-7, atol=1e-9,
    hint="column i is how e moves when only φᵢ turns: it swings about the joint's world "
         "axis through its world pivot, both from the joint's parent's world matrix (task 1). "
         "Check the order of the cross product and the lever arm, from the pivot to e "
         "(notebook 07, 'Rotational DOFs' and 'Building the Jacobian').",
    returns="an ndarray of shape (3, M)")



# --- task 3: where a square J becomes singular ----------------------------------------------

#: The notebook's arm without its wrist: J is 3×3.
ARM3 = Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)), Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
              Hinge(offset=(1.0, 0, 0), axis=(0, 1, 0))], tip=(0.8, 0, 0))
#: How close to the angle where det J = 0 an answer must be (radians).
ANGLE_TOL = 1e-6


def _det(chain: Chain, phi: FloatArray, i: int, t: float) -> float:
    """det J with joint i turned to angle t, the others as in phi."""
    pose = np.array(phi, dtype=float)
    pose[i] = t
    return float(np.linalg.det(chain.jacobian(pose)))


def _root(chain: Chain, phi: FloatArray, i: int, lo: float, hi: float) -> float:
    """The angle in [lo, hi] where det J changes sign, by bisection (det(lo), det(hi) of
    opposite signs)."""
    d_lo = _det(chain, phi, i, lo)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        d_mid = _det(chain, phi, i, mid)
        if d_mid == 0.0:
            return mid
        if (d_mid > 0) == (d_lo > 0):
            lo, d_lo = mid, d_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _one_crossing(chain: Chain, phi: FloatArray, i: int, lo: float, hi: float) -> bool:
    """Whether det J changes sign exactly once in [lo, hi], clearly, away from the ends."""
    ts = np.linspace(lo, hi, 201)
    d = np.array([_det(chain, phi, i, t) for t in ts])
    scale = float(np.abs(d).max())
    crossings = int(np.sum(np.sign(d[:-1]) != np.sign(d[1:])))
    return bool(crossings == 1 and scale > 1e-3 and min(abs(d[0]), abs(d[-1])) > 0.05 * scale)


def _random_bracket(rng: np.random.Generator) -> tuple[Chain, FloatArray, int, float, float] | None:
    joints = [Hinge(offset=_vec3(np.round(rng.uniform(-1, 1, 3), 2)) if k else (0, 0, 0),
                    axis=_vec3(np.round(_unit(rng), 3))) for k in range(3)]
    chain = Chain(joints, tip=np.round(rng.uniform(-1, 1, 3), 2))
    phi = np.round(rng.uniform(-np.pi, np.pi, 3), 3)
    i = int(rng.integers(3))
    ts = np.linspace(-np.pi, np.pi, 361)
    d = np.array([_det(chain, phi, i, t) for t in ts])
    signs = np.flatnonzero(np.sign(d[:-1]) != np.sign(d[1:]))
    if len(signs) == 0:
        return None
    k = int(signs[int(rng.integers(len(signs)))])
    lo = round(float(ts[k] - rng.uniform(0.1, 0.6)), 3)
    hi = round(float(ts[k + 1] + rng.uniform(0.1, 0.6)), 3)
    if not _one_crossing(chain, phi, i, lo, hi):
        return None
    return chain, phi, i, lo, hi


def singular_cases(rng: np.random.Generator, hidden: bool) -> list[Case]:
    phi = np.array([0.6, -0.5, 0.9])
    draws: list[tuple[Chain, FloatArray, int, float, float, str]] = [
        (ARM3, phi, 2, -0.5, 0.7, "the notebook's arm: straighten the elbow"),
        (ARM3, phi, 2, 2.6, 3.6, "the same arm: fold the elbow back"),
        (ARM3, phi, 1, 0.8, 1.5, "the same arm, the shoulder: the tip crosses the base's axis")]
    n_fixed = len(draws)
    while len(draws) < n_fixed + (10 if hidden else 4):
        drawn = _random_bracket(rng)
        if drawn is not None:
            draws.append((*drawn, ""))
    cases: list[Case] = []
    for n, (chain, pose, i, lo, hi, about) in enumerate(draws):
        root = float(np.round(_root(chain, pose, i, lo, hi), 12)) + 0.0  # no -0, no 1e-17
        mistakes = {
            "return the angle φᵢ itself, not how far it is from phi[i].": root - pose[i],
            "degrees vs radians: the angle is in radians, like phi.": np.degrees(root),
        }
        if i > 0 and _one_crossing(chain, pose, i - 1, lo, hi):
            mistakes["i counts from 0, like chain.joints and phi: you turned joint i - 1."] = \
                _root(chain, pose, i - 1, lo, hi)
        shown = (show_chain(chain, pose, "hinges") + f", i = {i}, lo = {lo:g}, hi = {hi:g}")
        cases.append(Case(case_label(n, n_fixed),
                          {"chain": chain, "phi": pose, "i": i, "lo": lo, "hi": hi},
                          root, mistakes, about, shown=shown))
    return cases


def _singular_compare(got: FloatArray, case: Case) -> str | None:
    inputs = case.inputs
    if got.ndim == 1 and len(got) == len(inputs["phi"]):
        return "return the angle φᵢ alone, one number, not the whole pose."
    if got.shape != ():
        return None
    t, lo, hi = float(got), inputs["lo"], inputs["hi"]
    if t in (lo, hi):
        return ("you returned an end of the interval: det J changes sign inside it; search "
                "there (halve the interval, keep the half where the sign changes).")
    if any(abs(t - float(m)) < ANGLE_TOL for m in case.mistakes.values()):
        return None  # a known mistake names it
    if abs(t - case.expected) < 0.2:
        return (f"det J changes sign {abs(t - case.expected):.2g} from your angle: the place "
                f"is right; narrow the bracket (halve it, again and again) until it is "
                f"shorter than the tolerance {ANGLE_TOL:g}.")
    if not lo <= t <= hi:
        return (f"your angle is outside [lo, hi] = [{lo:g}, {hi:g}]: J is singular at other "
                f"angles too; the check asks for the one inside.")
    det = _det(inputs["chain"], inputs["phi"], inputs["i"], t)
    return f"at your angle det J = {det:.3g}, not 0: J is invertible there."


SINGULAR = Task(
    name="singular_angle", exercise=EXERCISE,
    title="the angle of joint i in [lo, hi] at which the square J is singular (det J = 0)",
    weight=1.0, timeout=5.0, make_cases=singular_cases, rtol=0.0, atol=ANGLE_TOL,
    hint="J is singular where det J = 0: it changes sign once in [lo, hi]; narrow the "
         "interval around that change.",
    compare=_singular_compare, returns="a float, the angle in radians")

#: The tasks of this exercise, in the order the notebook asks for them.
TASKS = (PIVOT, JACOBIAN, SINGULAR)

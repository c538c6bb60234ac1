"""Fuzzing the public API: random valid and invalid calls, and the rules every one obeys.

The rules (DESIGN.md, "Behaviour that every caller may rely on"):

- a call given a bad argument raises ValueError or TypeError, and the message names it;
- a call given only valid arguments, however extreme (1e-300, 1e300, limits of ±1e308,
  goals at 1e200), either returns a finite result (no inf or NaN anywhere, histories
  included) with a status from the documented list, or raises ValueError/TypeError naming
  the extreme argument; never a raw numpy error or a RuntimeWarning (overflow, invalid
  value), never a complex number silently truncated;
- joint limits hold for every pose in every history.

Each test counts its calls and asserts its share, so one run makes at least 10,000 calls.
Hypothesis runs derandomized (the same examples in every run, in CI too).

``KNOWN_BUGS`` lists failures already reported (each with a minimal reproduction kept
as a regression test at the end of this file); a call that fails in exactly that way is
counted, not failed. Remove an entry when its reproduction starts to pass.
"""

from __future__ import annotations

import re
import warnings
from collections import Counter
from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lecture_lib as ll

CALLS: Counter[str] = Counter()
KNOWN: Counter[str] = Counter()
METHODS = getattr(ll.ik, "ALL_METHODS", ll.ik.METHODS)
DESCENT_STATUSES = ("converged", "max_iter", "stalled")
FUZZ = settings(deadline=None, derandomize=True, database=None,
                suppress_health_check=list(HealthCheck))
ComplexWarning = getattr(np, "exceptions", np).ComplexWarning

# --- values ----------------------------------------------------------------------------------
BAD_SCALARS = [np.nan, np.inf, -np.inf, 1j, np.complex128(1 + 1j), "1.0", None, 10**400,
               [1.0], (), object(), b"1"]
EXTREME_SCALARS = [1e-300, 5e-324, 1e300, -1e300, 1e200, 1e308, -1e308]
BAD_VECTORS = [[np.nan, 0, 0], [np.inf, 0, 0], [1j, 0, 0], "abc", None, [1, 2], [[1, 2, 3]],
               [1, [2], 3], [10**400, 0, 0], [object(), 0, 0], 5.0, [1, 2, 3, 4]]
EXTREME_VECTORS = [[1e308, 1e308, 1e308], [1e200, -1e200, 1e200], [1e-300, 0, 0],
                   [-1e308, 0, 1e308]]
BAD_LIMITS = [(-np.inf, -np.inf), (np.inf, np.inf), (2.0, 1.0), (np.nan, 1.0), (1, 2, 3),
              [[1, 2]], [1, [2]], "ab", 5, {1: 2}, {1, 2}, (1j, 2), (0, 10**400), ("a", "b"),
              (None, 1.0), ()]
EXTREME_LIMITS = [(-1e308, 1e308), (-np.inf, 1e308), (1e300, 1e300), (-1e-300, 1e-300),
                  (-1e200, -1e199)]
NOT_NONE = [v for v in BAD_VECTORS if v is not None]
ROTATIONS_BAD = [np.ones((3, 3)), np.eye(4), -np.eye(3), "abc", np.eye(3) * 1j,
                 np.full((3, 3), np.nan), np.full((3, 3), 1e300), [[1, 0, 0], [0, 1], [0, 0, 1]]]


def floats(lo=-3.0, hi=3.0):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def vectors(n=3, lo=-3.0, hi=3.0):
    return st.lists(floats(lo, hi), min_size=n, max_size=n)


@st.composite
def argument(draw, name, valid, bad=(), extreme=()):
    """(value, how) with how in {"ok", "bad", "extreme"}; valid values most of the time."""
    options = ["ok"] * 3 + (["bad"] if bad else []) + (["extreme"] if extreme else [])
    how = draw(st.sampled_from(options))
    if how == "ok":
        return draw(valid), "ok"
    return draw(st.sampled_from(list(bad if how == "bad" else extreme))), how


# --- the rules -------------------------------------------------------------------------------
@dataclass(frozen=True)
class KnownBug:
    """A failure already reported: where (function names), what (exception type, or None for
    a non-finite result) and the message it carries, and when (only with extreme values)."""

    label: str
    functions: frozenset
    error: type | None
    message: str
    needs_extreme: bool = False


_CHAIN_IK = frozenset({"Hinge", "Slider", "Chain", "planar_arm", "from_dh", "end_effector",
                       "jacobian", "end_frame", "kinematics", "joint_positions",
                       "frame_and_jacobian", "fk_and_jacobian", "numerical_jacobian_chain",
                       "clamp", "within_limits", "sample_phi", "solve_ik", "solve_ik_batch",
                       "reach"})
KNOWN_BUGS: list[KnownBug] = [
    # none open: each bug found here was fixed, and its reproduction below stays as a
    # regression test (test_known_bug_is_fixed). A new one goes here with its reproduction.
]


def known(function, error, extreme):
    for bug in KNOWN_BUGS:
        if function not in bug.functions or (bug.needs_extreme and not extreme):
            continue
        if bug.error is None and error is None:
            return bug.label
        if (bug.error is not None and isinstance(error, bug.error)
                and re.search(bug.message, str(error))):
            return bug.label
    return None


def walk(value, path="result"):
    """Every float array reachable from a result, with its path."""
    if isinstance(value, (ll.IKResult, ll.DescentResult)):
        for field in value.__dataclass_fields__:
            yield from walk(getattr(value, field), f"{path}.{field}")
    elif isinstance(value, ll.IKBatchResult):
        for field in ("phi", "error", "e", "goals", "iterations", "angle_error", "restarts"):
            yield from walk(getattr(value, field), f"{path}.{field}")
        for b, r in enumerate(value):
            yield from walk(r, f"{path}[{b}]")
    elif isinstance(value, (tuple, list)) and not isinstance(value, str):
        for i, v in enumerate(value):
            yield from walk(v, f"{path}[{i}]")
    elif isinstance(value, (np.ndarray, np.generic, float, int)) and not isinstance(value, bool):
        arr = np.asarray(value)
        if arr.dtype.kind in "fciu":
            yield path, arr


def check_result(out, chain=None):
    for path, arr in walk(out):
        assert arr.dtype.kind != "c", f"{path} is complex"
        assert np.all(np.isfinite(arr)), f"{path} is not finite: {arr}"
    results = list(out) if isinstance(out, ll.IKBatchResult) else [out]
    for r in results:
        if isinstance(r, ll.IKResult):
            assert r.status in ll.ik.STATUSES
            if chain is None:  # a reproduction: the finite-values rule above is what it checks
                continue
            assert r.phis.shape == (r.iterations + 1, chain.dof)
            assert np.all(r.phis >= chain.lower) and np.all(r.phis <= chain.upper), \
                "a pose in the history leaves the joint limits"
            assert np.all(r.phi >= chain.lower) and np.all(r.phi <= chain.upper)
        elif isinstance(r, ll.DescentResult):
            assert r.status in DESCENT_STATUSES
            assert len(r.xs) == len(r.fs) == r.iterations + 1


def call(group, function, fn, *args, bad=(), extreme=(), chain=None, check=None, **kwargs):
    """Call ``fn`` and apply the rules. ``bad``: the names of arguments given a bad value (the
    call must fail naming one); ``extreme``: names given extreme valid values (fail naming
    one, or succeed with a finite result)."""
    CALLS[group] += 1
    is_extreme = bool(extreme)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        warnings.simplefilter("error", ComplexWarning)
        try:
            out = fn(*args, **kwargs)
        except (ValueError, TypeError) as error:
            label = known(function, error, is_extreme)
            if label:
                KNOWN[label] += 1
                return None
            names = tuple(bad) + tuple(extreme)
            assert names, f"{function}: a valid call raised {error!r}"
            message = str(error)
            assert any(names_in(n, message) for n in names), (
                f"{function}: {type(error).__name__} {message!r} names none of {names}")
            return None
        except AssertionError:
            raise
        except Exception as error:
            label = known(function, error, is_extreme)
            if label:
                KNOWN[label] += 1
                return None
            raise AssertionError(f"{function} raised {type(error).__name__}: {error} "
                                 f"(bad={bad}, extreme={extreme})") from error
    assert not bad, f"{function} accepted a bad {bad}: returned {out!r}"[:400]
    try:
        check_result(out, chain)
        if check is not None:
            check(out)
    except AssertionError as error:
        label = known(function, None if "finite" in str(error) else error, is_extreme)
        if label:
            KNOWN[label] += 1
            return None
        raise
    return out


def names_in(name, message):
    """Whether ``message`` names the argument ``name`` as a word (not as part of another)."""
    return re.search(rf"(?<![A-Za-z0-9_]){re.escape(name)}(?![A-Za-z0-9_])", message) is not None


#: How many calls each fuzz test makes at least: together, 10,000 per run.
SHARES = {"constructors": 2000, "kinematics": 5000, "transforms": 1400, "calculus": 1000,
          "solvers": 600}
assert sum(SHARES.values()) >= 10_000


def run_counted(group, fuzz):
    CALLS[group] = 0
    fuzz()
    print(f"{group}: {CALLS[group]} calls, known bugs met so far: {dict(KNOWN)}")
    assert CALLS[group] >= SHARES[group], f"only {CALLS[group]} calls"


# --- joints, chains, planar arms, DH tables --------------------------------------------------
NONZERO_AXES = vectors(3).filter(lambda v: max(map(abs, v)) > 0.1)
LIMITS_OK = st.one_of(st.none(), st.tuples(floats(-3, 0), floats(0, 3)),
                      st.just((-np.inf, np.inf)), st.tuples(st.just(-np.inf), floats(0, 3)))


@st.composite
def joint_args(draw):
    offset = draw(argument("offset", vectors(3), BAD_VECTORS, EXTREME_VECTORS))
    axis = draw(argument("axis", NONZERO_AXES, [*BAD_VECTORS, [0, 0, 0], [1e-320, 0, 0]],
                         [[1e200, 1e200, 0], [1e-200, 0, 0], [1e308, 1e308, 1e308]]))
    limits = draw(argument("limits", LIMITS_OK, BAD_LIMITS, EXTREME_LIMITS))
    return {"offset": offset, "axis": axis, "limits": limits}


def split(args):
    values = {k: v for k, (v, _) in args.items()}
    bad = tuple(k for k, (_, how) in args.items() if how == "bad")
    extreme = tuple(k for k, (_, how) in args.items() if how == "extreme")
    return values, bad, extreme


def valid_joint(rng, slider=None):
    kind = (ll.Slider if rng.random() < 0.3 else ll.Hinge) if slider is None else (
        ll.Slider if slider else ll.Hinge)
    limits = None if rng.random() < 0.4 else (float(rng.uniform(-2, 0)), float(rng.uniform(0, 2)))
    return kind(offset=rng.normal(size=3), axis=rng.normal(size=3), limits=limits)


@settings(FUZZ, max_examples=1300)
@given(st.data())
def fuzz_constructors(data):
    group = "constructors"
    what = data.draw(st.sampled_from(["Hinge", "Slider", "Chain", "planar_arm", "from_dh"]))
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    if what in ("Hinge", "Slider"):
        values, bad, extreme = split(data.draw(joint_args()))
        kind = ll.Hinge if what == "Hinge" else ll.Slider
        joint = call(group, what, kind, bad=bad, extreme=extreme, **values)
        if joint is not None and not bad:
            chain = call(group, "Chain", ll.Chain, [joint, valid_joint(rng)],
                         tip=rng.normal(size=3), extreme=extreme)
            if chain is not None:
                call(group, "end_effector", chain.end_effector, np.zeros(2), extreme=extreme,
                     chain=chain)
                call(group, "sample_phi", chain.sample_phi, np.random.default_rng(0), 3,
                     extreme=extreme, check=lambda p, c=chain: check_within(c, p))
    elif what == "Chain":
        joints = data.draw(st.sampled_from(
            ["ok", None, 5, "ab", [], "bad-item", "generator", "one"]))
        if joints == "ok":
            joints, bad_joints = [valid_joint(rng) for _ in range(int(rng.integers(1, 5)))], ()
        elif joints == "one":
            joints, bad_joints = valid_joint(rng), ()
        elif joints == "generator":
            joints, bad_joints = (valid_joint(rng) for _ in range(2)), ()
        elif joints == "bad-item":
            joints, bad_joints = [valid_joint(rng), data.draw(st.sampled_from(
                [5, None, "h", (0, 0, 1), ll.Hinge]))], ("joints",)
        else:
            bad_joints = ("joints",)
        tip = data.draw(argument("tip", vectors(3), BAD_VECTORS, EXTREME_VECTORS))
        turn = data.draw(argument("tip_rotation", st.just(None), ROTATIONS_BAD))
        values, bad, extreme = split({"tip": tip, "tip_rotation": turn})
        chain = call(group, "Chain", ll.Chain, joints, bad=bad + bad_joints, extreme=extreme,
                     **values)
        if chain is not None:
            call(group, "end_frame", chain.end_frame, np.zeros(chain.dof), extreme=extreme,
                 chain=chain)
    elif what == "planar_arm":
        lengths = data.draw(argument("lengths", st.lists(floats(0.1, 2), min_size=1,
                                                         max_size=5),
                                     [None, "abc", [0.0], [-1.0], [], [np.nan], [1j, 1],
                                      [10**400], [[1, 2]], [1, [2]]],
                                     [[1e308, 1e308], [1e-300], [1e200] * 3]))
        n = len(lengths[0]) if lengths[1] in ("ok", "extreme") else 2
        limits = data.draw(argument("limits", st.one_of(
            LIMITS_OK, st.lists(st.tuples(floats(-3, 0), floats(0, 3)), min_size=n,
                                max_size=n)),
            [*(v for v in BAD_LIMITS if n != 1 or v != [[1, 2]]),  # one pair per link: ok
             [(0, 1)] * (n + 1), [(0, 1), 5], [[(0, 1)]] * n],
            [(-1e308, 1e308)]))
        values, bad, extreme = split({"lengths": lengths, "limits": limits})
        arm = call(group, "planar_arm", ll.planar_arm, bad=bad, extreme=extreme, **values)
        if arm is not None:
            call(group, "end_effector", arm.end_effector, np.ones(arm.dof), extreme=extreme,
                 chain=arm)
    else:
        rows = []
        for _ in range(int(rng.integers(1, 5))):
            row = {"d": float(rng.normal()), "a": float(rng.normal()),
                   "alpha": float(rng.uniform(-3, 3))}
            if rng.random() < 0.3:  # a slider: its d is the joint variable, its constant "offset"
                row.update(kind="P", limits=(0.0, 0.5), offset=row.pop("d"))
            rows.append(row)
        bad: tuple = ()
        corrupt = data.draw(st.sampled_from(["none", "none", "value", "key", "kind", "row",
                                             "table", "convention", "limits", "tip"]))
        kwargs: dict = {}
        if corrupt == "value":
            rows[0]["a"] = data.draw(st.sampled_from(BAD_SCALARS))
            bad = ("table[0]['a']",)
        elif corrupt == "key":
            rows[0]["lenght"], bad = 1.0, ("lenght",)
        elif corrupt == "kind":
            rows[0]["kind"], bad = data.draw(st.sampled_from(["X", "r", 1, None])), ("kind",)
        elif corrupt == "row":
            rows.append(data.draw(st.sampled_from([5, None, "d=1", (1, 2)])))
            bad = (f"table[{len(rows) - 1}]",)
        elif corrupt == "table":
            rows, bad = data.draw(st.sampled_from([[], "a=1", {"a": 1.0}, 5, None])), ("table",)
        elif corrupt == "convention":
            kwargs["convention"], bad = data.draw(st.sampled_from(["craig", None, 1])), (
                "convention",)
        elif corrupt == "limits":
            kwargs["limits"], bad = data.draw(st.sampled_from(
                [[(0, 1)] * (len(rows) + 1), 5, "ab", [(2, 1)] * len(rows)])), ("limits",)
        elif corrupt == "tip":
            kwargs["tip"], bad = data.draw(st.sampled_from(
                [np.ones((4, 4)), np.eye(3), (1, 2), "abc", (np.nan, 0, 0)])), ("tip",)
        else:
            kwargs["convention"] = data.draw(st.sampled_from(["standard", "modified"]))
            if rng.random() < 0.5:
                kwargs["tip"] = ll.translation(rng.normal(size=3)) if rng.random() < 0.5 \
                    else rng.normal(size=3)
        chain = call(group, "from_dh", ll.Chain.from_dh, rows, bad=bad, **kwargs)
        if chain is not None:
            call(group, "end_frame", chain.end_frame, chain.sample_phi(rng, 2), chain=chain)


def valid_phi(value, M):
    """Whether ``value`` happens to be a valid pose (M,) or batch (B, M) after all."""
    try:
        arr = np.asarray(value)
        good = arr.dtype.kind in "fiu" and arr.shape[-1:] == (M,) and arr.ndim in (1, 2)
        return bool(good and np.all(np.isfinite(arr.astype(float))))
    except (TypeError, ValueError, OverflowError):
        return False


def valid_x(value):
    """Whether ``value`` is a valid point for numerical_jacobian: a number or a vector."""
    try:
        arr = np.asarray(value)
        return bool(arr.dtype.kind in "fiu" and arr.ndim <= 1
                    and np.all(np.isfinite(arr.astype(float))))
    except (TypeError, ValueError, OverflowError):
        return False


def check_within(chain, phis):
    assert np.all(phis >= chain.lower) and np.all(phis <= chain.upper), "sample outside"


def test_fuzz_constructors():
    run_counted("constructors", fuzz_constructors)


# --- kinematics and the limit helpers --------------------------------------------------------
@st.composite
def some_chains(draw, kinds, lengths, links, limit, robots, joints_range, wide_joint):
    """(chain, wide): a planar arm, a reference robot or a random hinge/slider chain; "wide"
    gives one hinge limits so wide that sampling a pose (a restart) could overflow (a
    slider's travel beyond LARGEST is refused by Chain: see test_huge_slider_limits)."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(kinds))
    if kind == "planar":
        return ll.planar_arm(list(rng.uniform(*lengths, size=int(rng.integers(*links)))),
                             limits=None if rng.random() < 0.5 else (-limit, limit)), False
    if kind == "robot":
        return ll.robots.ROBOTS[draw(st.sampled_from(robots))](), False
    joints = [valid_joint(rng) for _ in range(int(rng.integers(*joints_range)))]
    if kind == "wide":
        joint = joints[wide_joint]
        joints[wide_joint] = ll.Hinge(offset=joint.offset, axis=joint.axis,
                                      limits=draw(st.sampled_from(EXTREME_LIMITS)))
    return ll.Chain(joints, tip=rng.normal(size=3)), kind == "wide"


def chains():
    return some_chains(["random", "random", "planar", "robot", "wide"], (0.2, 1.5), (1, 5),
                       2.0, sorted(ll.robots.ROBOTS), (1, 6), 0)


@settings(FUZZ, max_examples=1700)
@given(chains(), st.data())
def fuzz_kinematics(case, data):
    group = "kinematics"
    chain, wide = case
    M = chain.dof
    wide_names = ("limits", "phi") if wide else ()
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    shape = data.draw(st.sampled_from([(M,), (1, M), (4, M), (0, M)]))
    phi, how = data.draw(argument("phi", st.just(None),
                                  [v for v in BAD_VECTORS if not valid_phi(v, M)]
                                  + [np.zeros(M + 1), np.zeros((2, 2, M)),
                                     np.full(M, np.nan), np.full(M, 1j),
                                     [10**400] * M, ["a"] * M],
                                  [np.full(shape, 1e200), np.full(shape, -1e308),
                                   np.full(shape, 1e-300)]))
    if how == "ok":
        phi = rng.uniform(-3, 3, size=shape)
    bad = ("phi",) if how == "bad" else ()
    extreme = (("phi",) if how == "extreme" else ()) + wide_names
    name = data.draw(st.sampled_from(["end_effector", "jacobian", "jacobian6", "end_frame",
                                      "kinematics", "joint_positions", "frame_and_jacobian",
                                      "fk_and_jacobian", "numerical_jacobian_chain"]))
    if name == "numerical_jacobian_chain" and isinstance(phi, np.ndarray) and phi.ndim == 2:
        phi = phi[0] if len(phi) else np.zeros(M)
    fn = {"jacobian6": lambda p: chain.jacobian(p, orientation=True),
          "numerical_jacobian_chain": chain.numerical_jacobian}.get(name) or getattr(chain, name)
    call(group, name if name != "jacobian6" else "jacobian", fn, phi, bad=bad,
         extreme=extreme, chain=chain)
    # the limit helpers
    call(group, "clamp", chain.clamp, phi, bad=bad, extreme=extreme,
         check=lambda p: check_within(chain, p))
    atol, atol_how = data.draw(argument("atol", floats(0, 1), [*BAD_SCALARS, -1.0]))
    call(group, "within_limits", chain.within_limits, phi, atol,
         bad=bad + (("atol",) if atol_how == "bad" else ()), extreme=extreme)
    n, n_how = data.draw(argument("n", st.one_of(st.none(), st.integers(0, 5)),
                                  [-1, 1.5, "3", np.nan, 10**400, True]))
    generator = data.draw(st.sampled_from(["ok", "ok", "ok", 5, None, "rng"]))
    rng_arg = np.random.default_rng(0) if generator == "ok" else generator
    call(group, "sample_phi", chain.sample_phi, rng_arg, n,
         bad=(("n",) if n_how == "bad" else ()) + (() if generator == "ok" else ("rng",)),
         extreme=wide_names, check=lambda p: check_within(chain, p))


def test_fuzz_kinematics_and_limit_helpers():
    run_counted("kinematics", fuzz_kinematics)


# --- transforms -------------------------------------------------------------------------------
@settings(FUZZ, max_examples=1400)
@given(st.data())
def fuzz_transforms(data):
    group = "transforms"
    what = data.draw(st.sampled_from(["rotation", "translation", "transform_point",
                                      "transform_direction", "goal_frame", "rotation_vector",
                                      "rotation_from_vector", "rpy_rotation"]))
    if what == "rotation":
        values, bad, extreme = split({
            "axis": data.draw(argument("axis", NONZERO_AXES, [*BAD_VECTORS, [0, 0, 0]],
                                       EXTREME_VECTORS)),
            "angle": data.draw(argument("angle", floats(-10, 10), BAD_SCALARS,
                                        EXTREME_SCALARS))})
        call(group, what, ll.rotation, values["axis"], values["angle"], bad=bad,
             extreme=extreme)
    elif what == "translation":
        values, bad, extreme = split({"v": data.draw(argument("v", vectors(3), BAD_VECTORS,
                                                              EXTREME_VECTORS))})
        call(group, what, ll.translation, values["v"], bad=bad, extreme=extreme)
    elif what in ("transform_point", "transform_direction"):
        vec = "p" if what == "transform_point" else "a"
        W_ok = st.builds(lambda axis, angle, v: ll.translation(v) @ ll.rotation(axis, angle),
                         NONZERO_AXES, floats(), vectors(3))
        values, bad, extreme = split({
            "W": data.draw(argument("W", W_ok, [np.eye(3), np.ones((4, 4)), "abc",
                                                np.full((4, 4), np.nan), np.eye(4) * 1j],
                                    [np.diag([1e308, 1e308, 1e308, 1.0]),
                                     ll.translation([1e308, 0, 0])])),
            vec: data.draw(argument(vec, vectors(3), BAD_VECTORS, EXTREME_VECTORS))})
        fn = ll.transform_point if what == "transform_point" else ll.transform_direction
        call(group, what, fn, values["W"], values[vec], bad=bad, extreme=extreme)
    elif what == "goal_frame":
        orient = data.draw(st.sampled_from(["none", "rpy", "axis_angle", "rotation", "two"]))
        kwargs: dict = {}
        position = data.draw(argument("position", vectors(3), BAD_VECTORS, EXTREME_VECTORS))
        args = {"position": position}
        if orient == "rpy":  # (None is "not given", so valid)
            args["rpy"] = data.draw(argument("rpy", vectors(3, -4, 4), NOT_NONE,
                                             [[1e308, 0, 0], [1e-300] * 3]))
        elif orient == "axis_angle":
            pair = data.draw(argument("axis_angle", st.tuples(NONZERO_AXES, floats()),
                                      [(0, 0, 1), 1.0, "ab", ((0, 0, 0), 1.0),
                                       ((0, 0, 1), np.nan), ((0, 0, 1), 1j), ((0, 0, 1),)],
                                      [((1e200, 1e200, 0), 1.0), ((0, 0, 1), 1e308)]))
            args["axis_angle"] = pair
        elif orient == "rotation":
            args["rotation"] = data.draw(argument(
                "rotation", st.builds(lambda a, t: ll.rotation(a, t)[:3, :3], NONZERO_AXES,
                                      floats()), ROTATIONS_BAD))
        elif orient == "two":
            kwargs = {"rpy": [0, 0, 0], "rotation": np.eye(3)}
        values, bad, extreme = split(args)
        if orient == "two":
            bad = (*bad, "at most one")
        call(group, what, ll.goal_frame, **values, **kwargs, bad=bad, extreme=extreme,
             check=lambda T: np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3),
                                                        atol=1e-9))
    elif what == "rotation_vector":
        R_ok = st.builds(lambda a, t: ll.rotation(a, t)[:3, :3], NONZERO_AXES,
                         st.sampled_from([0.0, 1e-12, 1e-6, 1.0, 3.0, np.pi - 1e-9, np.pi]))
        values, bad, extreme = split({"R": data.draw(argument(
            "R", st.one_of(R_ok, st.lists(R_ok, min_size=0, max_size=3).map(
                lambda Rs: np.array(Rs).reshape(-1, 3, 3))),
            [np.eye(4), "abc", np.eye(3) * 1j, np.full((3, 3), np.nan), np.full((3, 3), 1e300),
             [[1, 0, 0], [0, 1], [0, 0, 1]], np.zeros(3), np.eye(2), np.zeros((2, 3, 4)),
             np.full((2, 3, 3), 2.0)],
            # finite and within [-1, 1] but not rotations: a finite answer, or an error
            [np.ones((3, 3)), -np.eye(3), np.zeros((3, 3)), np.full((4, 3, 3), -1.0)]))})
        call(group, what, ll.rotation_vector, values["R"], bad=bad, extreme=extreme,
             check=None if extreme else check_angles)
    elif what == "rotation_from_vector":
        values, bad, extreme = split({"v": data.draw(argument(
            "v", vectors(3, -10, 10), BAD_VECTORS, [*EXTREME_VECTORS, [1e-320, 0, 0]]))})
        call(group, what, ll.rotation_from_vector, values["v"], bad=bad, extreme=extreme,
             check=lambda R: np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12))
    else:
        values, bad, extreme = split({"rpy": data.draw(argument(
            "rpy", vectors(3, -4, 4), BAD_VECTORS, [[1e308, 1e308, 1e308]]))})
        call(group, what, ll.rpy_rotation, values["rpy"], bad=bad, extreme=extreme)


def check_angles(w):
    assert np.all(np.linalg.norm(w, axis=-1) <= np.pi + 1e-9), "a rotation angle beyond pi"


def test_fuzz_transforms():
    run_counted("transforms", fuzz_transforms)


# --- derivatives and the scalar descent -------------------------------------------------------
FUNCTIONS = {
    "square": (lambda x: x * x, "ok"), "sin": (np.sin, "ok"), "cubic": (lambda x: x**3 - x, "ok"),
    "text": (lambda x: "abc", "bad"), "numeric text": (lambda x: "1.5", "bad"),
    "complex": (lambda x: 1j * x, "bad"), "numpy complex": (lambda x: np.complex128(x + 1j), "bad"),
    "vector": (lambda x: np.ones(3), "bad"), "none": (lambda x: None, "bad"),
    "huge int": (lambda x: 10**400, "bad"), "object": (lambda x: object(), "bad"),
    "list": (lambda x: [x], "bad"), "nan": (lambda x: np.nan, "bad"),
    "inf": (lambda x: np.inf, "bad"), "overflowing": (lambda x: 1e308 * np.exp(x), "extreme"),
    "flat": (lambda x: 1.0, "extreme"), "tiny slope": (lambda x: 1e-320 * x, "extreme"),
}
VECTOR_FUNCTIONS = {
    "linear": (lambda x: np.array([x[0] * x[-1], x[0] + 3 * x[-1]]), "ok"),
    "text": (lambda x: ["a", "b"], "bad"), "complex": (lambda x: x * 1j, "bad"),
    "matrix": (lambda x: np.ones((2, 2)), "bad"),
    "changing shape": (lambda x, calls=[]: calls.append(0) or np.ones(len(calls) % 3 + 1),
                       "bad"),  # a new length at every call
    "huge int": (lambda x: [10**400, 1], "bad"), "nan": (lambda x: np.full(2, np.nan), "bad"),
    "object": (lambda x: [object()], "bad"),
}


@settings(FUZZ, max_examples=1000)
@given(st.data())
def fuzz_derivatives_and_descent(data):
    group = "calculus"
    what = data.draw(st.sampled_from(["derivative", "numerical_jacobian", "gradient_descent",
                                      "default_step"]))
    method = data.draw(argument("method", st.sampled_from(["forward", "backward", "central"]),
                                ["centre", None, 1, "Central"]))
    h = data.draw(argument("h", st.one_of(st.none(), floats(1e-8, 1e-2)),
                           [0.0, -1e-3, *BAD_SCALARS], [1e-300, 1e300]))
    if what == "derivative":
        fname = data.draw(st.sampled_from(sorted(FUNCTIONS)))
        f, f_how = FUNCTIONS[fname]
        x = data.draw(argument("x", floats(-3, 3), BAD_SCALARS, EXTREME_SCALARS))
        values, bad, extreme = split({"method": method, "h": h, "x": x,
                                      "f": (f, f_how if f_how != "extreme" else "extreme")})
        call(group, what, ll.derivative, values["f"], values["x"], h=values["h"],
             method=values["method"], bad=bad, extreme=extreme)
    elif what == "numerical_jacobian":
        fname = data.draw(st.sampled_from(sorted(VECTOR_FUNCTIONS)))
        f, f_how = VECTOR_FUNCTIONS[fname]
        x = data.draw(argument("x", vectors(2), [v for v in BAD_VECTORS if not valid_x(v)],
                               EXTREME_VECTORS))
        values, bad, extreme = split({"method": method, "h": h, "x": x, "f": (f, f_how)})
        call(group, what, ll.numerical_jacobian, values["f"], values["x"], h=values["h"],
             method=values["method"], bad=bad, extreme=extreme)
    elif what == "default_step":
        x = data.draw(argument("x", st.one_of(floats(), vectors(3)),
                               [v for v in BAD_SCALARS if not isinstance(v, (list, tuple))],
                               EXTREME_SCALARS))
        values, bad, extreme = split({"x": x, "method": method})
        call(group, what, ll.default_step, values["x"], values["method"], bad=bad,
             extreme=extreme)
    else:
        fname = data.draw(st.sampled_from(sorted(FUNCTIONS)))
        f, f_how = FUNCTIONS[fname]
        dname = data.draw(st.sampled_from([None, *sorted(FUNCTIONS)]))
        dfdx, d_how = (None, "ok") if dname is None else FUNCTIONS[dname]
        if d_how == "bad" and dname in ("nan", "inf"):
            d_how = "extreme"  # a non-finite slope ends the descent as "stalled"
        args = {
            "f": (f, f_how), "dfdx": (dfdx, d_how),
            "x0": data.draw(argument("x0", floats(-3, 3), BAD_SCALARS, EXTREME_SCALARS)),
            "goal": data.draw(argument("goal", floats(-5, 5), BAD_SCALARS, EXTREME_SCALARS)),
            "beta": data.draw(argument("beta", floats(0.01, 1.0), [0.0, -0.5, 1.5, *BAD_SCALARS],
                                       [1e-300])),
            "tol": data.draw(argument("tol", floats(1e-12, 1e-3), [0.0, -1.0, *BAD_SCALARS],
                                      [1e-300, 1e300])),
            "max_iter": data.draw(argument("max_iter", st.integers(1, 40),
                                           [0, -1, 2.5, "10", None, True])),
            "patience": data.draw(argument("patience", st.integers(1, 10),
                                           [0, -3, 1.5, None])),
        }
        values, bad, extreme = split(args)
        check = None
        if "dfdx" in bad:
            # dfdx is only asked when a step is taken (not at a goal met at x0): once asked,
            # its bad answer must be an error
            asked: list = []
            values["dfdx"] = lambda x, d=dfdx: asked.append(x) or d(x)
            bad, extreme = tuple(n for n in bad if n != "dfdx"), (*extreme, "dfdx")

            def check(result):
                assert not asked, f"dfdx answered {dfdx(asked[0])!r} and the descent went on"
        call(group, what, ll.gradient_descent, bad=bad, extreme=extreme, check=check, **values)


def test_fuzz_derivatives_and_descent():
    run_counted("calculus", fuzz_derivatives_and_descent)


# --- the solvers ------------------------------------------------------------------------------
def solver_chains():
    return some_chains(["planar", "random", "random", "robot", "wide"], (0.3, 1.2), (2, 4),
                       2.5, ["puma560", "stanford", "cobra600", "ur5"], (2, 5), -1)


def default_start(chain):
    """Zeros, or a limit's middle where 0 is outside it (a start that is within limits)."""
    with np.errstate(all="ignore"):
        middle = np.where(np.isfinite(chain.lower) & np.isfinite(chain.upper),
                          0.5 * chain.lower + 0.5 * chain.upper, np.clip(0.0, chain.lower,
                                                                           chain.upper))
    return np.where((chain.lower <= 0) & (chain.upper >= 0), 0.0, middle)


def goal_for(chain, rng, frame, far=False):
    with np.errstate(all="ignore"):
        span = chain.upper - chain.lower
        phi = chain.sample_phi(rng) if np.all(np.isfinite(span) & (span < 1e100)) else \
            rng.uniform(-1, 1, chain.dof)
        T = chain.end_frame(np.clip(phi, chain.lower, chain.upper))
    if not np.all(np.isfinite(T)):
        T = np.eye(4)
    if far:
        T[: chain.e_size, 3] = 1e200
    return T if frame else T[: chain.e_size, 3]


@settings(FUZZ, max_examples=600)
@given(solver_chains(), st.data())
def fuzz_solvers(case, data):
    group = "solvers"
    chain, wide = case
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    batch = data.draw(st.booleans())
    frame = data.draw(st.booleans())
    B = data.draw(st.integers(1, 3))
    far = data.draw(st.integers(0, 5)) == 0
    goals = [goal_for(chain, rng, frame, far) for _ in range(B)]
    goal_value = np.array(goals) if batch else goals[0]
    gname = "goals" if batch else "goal"
    goal = data.draw(argument(gname, st.just(goal_value),
                              ["abc", None, np.full(np.shape(goal_value), np.nan),
                               np.zeros((2, 2, 2, 2)), np.ones((4, 4)) * (1 + 1j),
                               [[1, 2], [3]], np.ones((*np.shape(goal_value)[:-1], 7)),
                               np.diag([2.0, 1.0, 1.0, 1.0]), np.ones((4, 4))]))
    args = {
        gname: goal,
        "method": data.draw(argument("method", st.sampled_from(METHODS),
                                     ["newton", None, 3, "DLS"])),
        "beta": data.draw(argument("beta", floats(0.05, 1.0), [0.0, 2.0, -1.0, *BAD_SCALARS],
                                   [1e-300])),
        "tol": data.draw(argument("tol", floats(1e-9, 1e-3), [0.0, -1e-6, *BAD_SCALARS],
                                  [1e-300, 1e300])),
        "angle_tol": data.draw(argument("angle_tol", floats(1e-9, 1e-3),
                                        [0.0, -1.0, *BAD_SCALARS], [1e-300, 1e300])),
        "max_iter": data.draw(argument("max_iter", st.integers(1, 15),
                                       [0, -1, 2.5, "10", None, True], [10**400])),
        "damping": data.draw(argument("damping", st.one_of(st.none(), floats(1e-4, 1.0)),
                                      [0.0, -1.0, np.nan, "0.1", 1j],
                                      [1e-300, 1e300, 1e-150, 1e150])),
        "max_step": data.draw(argument("max_step", st.one_of(st.none(), floats(0.01, 5.0)),
                                       [0.0, -1.0, np.inf, "1", 1j], [1e-300, 1e300])),
        "patience": data.draw(argument("patience", st.integers(1, 10), [0, -1, 1.5, None])),
        "restarts": data.draw(argument("restarts", st.integers(0, 2), [-1, 1.5, "2", None])),
        "seed": data.draw(argument("seed", st.integers(0, 2**40), [-1, 1.5, "0", None],
                                   [2**64 + 5])),
    }
    phi0 = data.draw(st.sampled_from(["default", "ok", "outside", "bad"]))
    phi0_value, phi0_how = None, "ok"
    if phi0 == "ok":
        phi0_value = chain.clamp(rng.uniform(-1, 1, chain.dof))
    elif phi0 == "outside" and np.any(np.abs(chain.upper) < 1e100):
        i = int(np.flatnonzero(np.abs(chain.upper) < 1e100)[0])
        phi0_value = np.array(default_start(chain))
        phi0_value[i] = chain.upper[i] + 1.0
        phi0_how = "bad"
    elif phi0 == "bad":
        phi0_value, phi0_how = data.draw(st.sampled_from(
            [np.zeros(chain.dof + 1), "abc", np.full(chain.dof, np.nan), [1j] * chain.dof])), "bad"
    args["phi0"] = (phi0_value, phi0_how)
    values, bad, extreme = split(args)
    if far:
        extreme = (*extreme, gname)
    if wide:
        extreme = (*extreme, "limits")
    method = values["method"]
    # the documented refusals: a valid value that this chain or goal cannot use
    pose = frame and gname not in bad
    if method == "inverse" and "method" not in bad:
        N = chain.e_size + (chain.angle_size if pose else 0)
        if N != chain.dof:
            bad = (*bad, "method")
    if method in ("ccd", "fabrik") and pose:
        bad = (*bad, "method")
    if method == "fabrik" and not isinstance(chain, ll.PlanarArm):
        bad = (*bad, "method")
    solve = ll.solve_ik_batch if batch else ll.solve_ik
    name = "solve_ik_batch" if batch else "solve_ik"
    kwargs = {k: v for k, v in values.items() if k != gname}
    call(group, name, solve, chain, values[gname], bad=bad, extreme=extreme, chain=chain,
         **kwargs)
    if data.draw(st.integers(0, 9)) == 0:  # not a chain
        call(group, name, solve, data.draw(st.sampled_from([None, 5, "arm", np.eye(3)])),
             goal_value, bad=("chain",))


def test_fuzz_solvers():
    run_counted("solvers", fuzz_solvers)


# --- the known bugs, each reproduced ----------------------------------------------------------
#: label: (function, the call, names a fix may raise naming ("bad" ones must), bad?)
REPRODUCTIONS = {
    "overflow: a goal at 1e200 (solve_ik; solve_ik_batch is fine)": (
        "solve_ik", lambda: ll.solve_ik(ll.planar_arm([1.0, 1.0]), [1e200, 1e200], max_iter=10),
        ("goal",), False),
    "overflow: damping=1e300 (lambda squared is inf)": (
        "solve_ik", lambda: ll.solve_ik(ll.planar_arm([1.0, 1.0]), [1.0, 1.0], damping=1e300,
                                        max_iter=10), ("damping",), False),
    "overflow: limits (-1e308, 1e308) make sample_phi's range inf": (
        "sample_phi", lambda: ll.Chain([ll.Hinge(limits=(-1e308, 1e308))], tip=(1, 0, 0))
        .sample_phi(np.random.default_rng(0), 3), ("limits",), False),
    "overflow: a chain whose lengths sum past the largest float": (
        "Chain", lambda: ll.Chain([ll.Hinge(), ll.Hinge(offset=(1e308, 0, 0))],
                                  tip=(1e308, 0, 0)).reach, ("offset", "tip", "joints"), False),
    "singular-solve: inverse with a joint pinned at its limit": (
        "solve_ik", lambda: ll.solve_ik(ll.planar_arm([1.0, 1.0], limits=[(0.0, 0.5),
                                                                          (-3.0, 3.0)]),
                                        [0.0, 1.5], phi0=[0.5, 0.5], method="inverse",
                                        restarts=0), (), False),
    "singular-solve: dls with damping=1e-300 at a singular pose": (
        "solve_ik", lambda: ll.solve_ik(ll.planar_arm([1.0, 1.0]), [1.0, 1.0], damping=1e-300,
                                        max_iter=10), ("damping",), False),
    "ragged: Hinge(limits=[1, [2]])": ("Hinge", lambda: ll.Hinge(limits=[1, [2]]),
                                       ("limits",), True),
    "ragged: solve_ik(goal=[[1, 2], [3]])": (
        "solve_ik", lambda: ll.solve_ik(ll.planar_arm([1.0, 1.0]), [[1, 2], [3]]), ("goal",),
        True),
    "planar-limits: planar_arm([1, 1], limits=5)": (
        "planar_arm", lambda: ll.planar_arm([1, 1], limits=5), ("limits",), True),
    "huge-n: sample_phi(rng, 10**400)": (
        "sample_phi", lambda: ll.planar_arm([1.0]).sample_phi(np.random.default_rng(0), 10**400),
        ("n",), True),
    "numjac-names: Chain.numerical_jacobian at a pose whose FK overflows": (
        "numerical_jacobian_chain",
        lambda: ll.Chain([ll.Slider(axis=(1, 0, 0)), ll.Slider(axis=(1, 0, 0))])
        .numerical_jacobian([1e308, 1e308]), ("phi",), False),
    "negative-atol: within_limits(phi, atol=-1)": (
        "within_limits", lambda: ll.planar_arm([1.0, 1.0]).within_limits([0.0, 0.0], atol=-1.0),
        ("atol",), True),
}


@pytest.mark.parametrize("label", sorted(REPRODUCTIONS))
def test_known_bug_is_fixed(label):
    """Each bug the fuzzing found, reduced to one call: it now follows the rules."""
    function, fn, names, is_bad = REPRODUCTIONS[label]
    before = KNOWN.copy()
    call("reproductions", function, fn, bad=names if is_bad else (),
         extreme=() if is_bad else names)
    assert KNOWN == before, f"still fails as {label.split(':')[0]}"


def test_huge_slider_limits_are_refused_naming_the_limits():
    """A slider travelling 1e308 would overflow every sum of lengths: Chain refuses it."""
    with pytest.raises(ValueError, match="limits"):
        ll.Chain([ll.Slider(limits=(-1e308, 1e308)), ll.Hinge()], tip=(1, 0, 0))

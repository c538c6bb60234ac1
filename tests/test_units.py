"""Units do not matter: a robot given in millimetres is solved as it is in metres.

Scaling every length (joint offsets, the tip, a slider's travel and limits, the goal and
``tol``) by a factor s must give the same statuses, the same success rate (measured by FK)
and the same iteration counts to within one, on chains WITH sliders, whose columns of J are
lengths while a hinge's are lengths per radian. The comparisons run the lecture's plain loop
(``restarts=0``), so each goal's descent can be compared step for step.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture_lib as ll

N_GOALS = 25


def scaled(chain, s):
    """The same chain with every length times s (angles, axes and hinge limits unchanged)."""
    joints = []
    for joint, hinge in zip(chain.joints, chain.is_hinge, strict=True):
        limits = joint.limits
        if not hinge and limits is not None:
            limits = (limits[0] * s, limits[1] * s)
        joints.append(type(joint)(offset=np.multiply(joint.offset, s), axis=joint.axis,
                                  limits=limits))
    return ll.Chain(joints, tip=chain.tip * s, tip_rotation=chain.tip_rotation)


def random_slider_chain(seed):
    """2 to 6 joints, at least one slider; some limits; lengths around 1."""
    rng = np.random.default_rng(seed)
    M = int(rng.integers(2, 7))
    kinds = rng.random(M) < 0.6
    kinds[rng.integers(M)] = False  # at least one slider
    joints = []
    for hinge in kinds:
        offset, axis = rng.normal(size=3), rng.normal(size=3)
        if hinge:
            limits = (-2.5, 2.5) if rng.random() < 0.5 else None
            joints.append(ll.Hinge(offset=offset, axis=axis, limits=limits))
        else:
            lo = rng.uniform(-1.0, 0.0)
            joints.append(ll.Slider(offset=offset, axis=axis,
                                    limits=(lo, lo + rng.uniform(0.2, 2.0))))
    return ll.Chain(joints, tip=rng.normal(size=3))


@st.composite
def slider_chains(draw):
    kind = draw(st.sampled_from(["stanford", "cobra600", "random", "random"]))
    chain = (random_slider_chain(draw(st.integers(0, 2**32 - 1))) if kind == "random"
             else ll.robots.ROBOTS[kind]())
    assert not chain.is_hinge.all()
    return chain, draw(st.sampled_from([1000.0, 0.001])), draw(st.integers(0, 2**16))


def reached(chain, phis, goals, tol):
    """Measured by FK: position within tol (and, for frames, the turn within 1e-6 rad)."""
    if goals.ndim == 2:
        return np.linalg.norm(chain.end_effector(phis) - goals, axis=1) <= tol
    F = chain.end_frame(phis)
    position = np.linalg.norm(F[:, :3, 3] - goals[:, :3, 3], axis=1) <= tol
    turn = np.linalg.norm(ll.rotation_vector(goals[:, :3, :3] @ np.swapaxes(F[:, :3, :3], 1, 2)),
                          axis=1)
    return position & (turn <= 1e-6)


def compare(chain, big, s, goals, big_goals, **options):
    tol = 1e-6
    a = ll.solve_ik_batch(chain, goals, tol=tol, **options)
    b = ll.solve_ik_batch(big, big_goals, tol=tol * s, **options)
    ok_a, ok_b = reached(chain, a.phi, goals, tol), reached(big, b.phi, big_goals, tol * s)
    assert ok_a.mean() == ok_b.mean()
    np.testing.assert_array_equal(ok_a, ok_b)
    np.testing.assert_array_equal(a.status, b.status)
    np.testing.assert_array_equal(a.converged, ok_a)
    both = a.converged & b.converged
    diff = np.abs(a.iterations - b.iterations)
    assert np.all(diff[both] <= 1), (a.iterations[both], b.iterations[both])
    # the same poses: hinges alike, sliders scaled
    unit = np.where(chain.is_hinge, 1.0, s)
    same = both & (diff == 0)
    np.testing.assert_allclose(b.phi[same] / unit, a.phi[same], rtol=0, atol=1e-4)
    assert big.within_limits(b.phi) and chain.within_limits(a.phi)
    return a, b


@settings(max_examples=100, deadline=None, derandomize=True)
@given(slider_chains())
def test_position_goals_in_other_units_take_the_same_steps(case):
    chain, s, seed = case
    big = scaled(chain, s)
    assert big.reach == pytest.approx(s * chain.reach, rel=1e-12)
    goals = ll.robots.reachable_goals(chain, N_GOALS, seed)
    compare(chain, big, s, goals, goals * s, restarts=0)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(slider_chains())
def test_full_pose_goals_in_other_units_take_the_same_steps(case):
    chain, s, seed = case
    big = scaled(chain, s)
    frames = chain.end_frame(chain.sample_phi(np.random.default_rng(seed), N_GOALS))
    big_frames = frames.copy()
    big_frames[:, :3, 3] *= s
    compare(chain, big, s, frames, big_frames, restarts=0)


@pytest.mark.parametrize("name", ["stanford", "cobra600"])
def test_default_options_reach_the_same_goals_in_millimetres(name):
    """With the default restarts too, the reference slider robots reach the same goals."""
    chain = ll.robots.ROBOTS[name]()
    big = scaled(chain, 1000.0)
    goals = ll.robots.reachable_goals(chain, 300, seed=3)
    a, b = ll.solve_ik_batch(chain, goals), ll.solve_ik_batch(big, goals * 1000, tol=1e-3)
    ok_a = reached(chain, a.phi, goals, 1e-6)
    ok_b = reached(big, b.phi, goals * 1000, 1e-3)
    assert ok_a.mean() >= 0.995 and ok_b.mean() == ok_a.mean()


def test_default_restarts_do_not_depend_on_the_units():
    chain = ll.robots.stanford()
    big = scaled(chain, 1000.0)
    frames = chain.end_frame(chain.sample_phi(np.random.default_rng(4), 200))
    big_frames = frames.copy()
    big_frames[:, :3, 3] *= 1000
    a, b = ll.solve_ik_batch(chain, frames), ll.solve_ik_batch(big, big_frames, tol=1e-3)
    assert np.all(np.abs(a.iterations - b.iterations) <= 1)


def test_a_stalled_descent_stops_at_the_same_step_in_millimetres():
    chain = random_slider_chain(24)
    big = scaled(chain, 1000.0)
    goals = ll.robots.reachable_goals(chain, 50, seed=24)
    a = ll.solve_ik_batch(chain, goals, restarts=0)
    b = ll.solve_ik_batch(big, goals * 1000, tol=1e-3, restarts=0)
    np.testing.assert_array_equal(a.status, b.status)
    assert np.all(np.abs(a.iterations - b.iterations) <= 1)

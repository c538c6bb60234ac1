"""The 3-D follow-the-goal demo, driven without a browser."""

import numpy as np
import pytest

import lecture_lib as ll


@pytest.fixture
def demo():
    return ll.widgets.follow_demo()


def test_the_arm_reaches_each_new_goal_from_its_last_pose(demo):
    chain = ll.robots.panda(limits=True)
    previous = demo.state["phi"]
    goal = np.array([demo.controls[f"goal_{a}"].value for a in "xyz"])
    for axis, value in [("x", 0.45), ("y", 0.1), ("z", 0.45), ("x", 0.4)]:
        demo.set(**{f"goal_{axis}": value})  # one slider move, one solve
        goal["xyz".index(axis)] = value
        r = demo.state["result"]
        assert r.status == "converged"
        np.testing.assert_allclose(r.phis[0], previous)  # warm start
        np.testing.assert_allclose(chain.end_effector(r.phi), goal, atol=1e-6)
        assert chain.within_limits(r.phi)
        previous = r.phi
        # what is drawn: the arm at the solution, the goal where the sliders say
        x, y, z = demo.artists["chain"]["links"].get_data_3d()
        np.testing.assert_allclose(np.column_stack([x, y, z]), chain.joint_positions(r.phi))
        gx, gy, gz = demo.artists["goal"].get_data_3d()
        np.testing.assert_allclose([gx[0], gy[0], gz[0]], goal)
    assert "converged" in demo.readout.value


def test_small_moves_take_few_iterations(demo):
    x0 = demo.controls["goal_x"].value
    iterations = []
    for k in range(1, 6):
        demo.set(goal_x=x0 + 0.01 * k)
        iterations.append(demo.state["result"].iterations)
    assert max(iterations) <= 5


def test_an_unreachable_goal_leaves_the_arm_stretched_toward_it(demo):
    demo.set(goal_x=demo.controls["goal_x"].max, goal_y=demo.controls["goal_y"].max)
    r = demo.state["result"]
    assert r.status in ("unreachable", "stalled", "max_iter")
    assert np.all(np.isfinite(r.phi))


def test_the_demo_refuses_a_planar_arm():
    with pytest.raises(ValueError, match="spatial"):
        ll.widgets.follow_demo(ll.planar_arm([1.0, 1.0]))

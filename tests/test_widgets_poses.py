"""The full-pose demo and frame drawing, checked against the kinematics they show."""

import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib.plotting.common import line_points


@pytest.fixture(scope="module")
def demo():
    return ll.widgets.pose_demo()


def test_draw_frame_draws_the_columns_of_R_from_the_origin():
    _fig, ax = ll.plotting.new_figure(subplot_kw={"projection": "3d"})
    T = ll.goal_frame([0.1, 0.2, 0.3], rpy=[0.3, -0.4, 1.1])
    frame = ll.plotting.draw_frame(ax, T, length=0.5, label="g")
    for k, line in enumerate(frame["axes"]):
        np.testing.assert_allclose(line_points(line), [T[:3, 3], T[:3, 3] + 0.5 * T[:3, k]],
                                   atol=1e-12)
    moved = ll.goal_frame([0.0, 0.0, 1.0], rpy=[0.0, 0.0, np.pi / 2])
    ll.plotting.update_frame(frame, moved)
    np.testing.assert_allclose(line_points(frame["axes"][0])[1], [0.0, 0.5, 1.0], atol=1e-12)
    with pytest.raises(ValueError, match="T"):
        ll.plotting.update_frame(frame, np.eye(3))


@pytest.mark.parametrize("values", [{"yaw": 0.5}, {"goal_z": 0.3, "pitch": -0.4},
                                    {"goal_x": -0.3, "roll": 2.0}])
def test_pose_demo_solves_the_position_on_the_left_and_the_frame_on_the_right(demo, values):
    arm = ll.robots.ur5()
    demo.set(**values)
    v = demo.values()
    goal = ll.goal_frame([v["goal_x"], v["goal_y"], v["goal_z"]],
                         rpy=[v["roll"], v["pitch"], v["yaw"]])
    np.testing.assert_allclose(demo.state["goal"], goal, atol=1e-12)
    position, full = demo.state["position"], demo.state["pose"]
    assert position.status == "converged" and full.status == "converged"
    np.testing.assert_allclose(arm.end_effector(position.phi), goal[:3, 3], atol=1e-6)
    T = arm.end_frame(full.phi)
    np.testing.assert_allclose(T[:3, 3], goal[:3, 3], atol=1e-6)
    assert np.linalg.norm(ll.rotation_vector(goal[:3, :3] @ T[:3, :3].T)) <= 1e-6
    # the drawn hand frames are the solutions' end frames, the drawn goals the goal frame
    for k, r in enumerate((position, full)):
        hand = arm.end_frame(r.phi)
        first = line_points(demo.artists["frames"][k]["axes"][2])
        np.testing.assert_allclose(first[0], hand[:3, 3], atol=1e-12)
        goal_line = line_points(demo.artists["goals"][k]["axes"][0])
        np.testing.assert_allclose(goal_line[0], goal[:3, 3], atol=1e-12)
    assert "converged" in demo.readout.value and "angle to turn" in demo.readout.value


def test_pose_demo_rejects_a_planar_arm():
    with pytest.raises(ValueError, match="spatial"):
        ll.widgets.pose_demo(ll.planar_arm([1.0, 1.0]))

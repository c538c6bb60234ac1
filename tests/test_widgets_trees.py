"""The tree and null-space demos, and the tree drawers, checked against FK and solve_ik."""

import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib.plotting.common import line_points
from lecture_lib.plotting.trees import (
    draw_fabrik_passes,
    draw_tree,
    fabrik_stages,
    update_tree,
    update_tree_goals,
)
from lecture_lib.widgets.trees import null_motion, nullspace_demo, y_tree_demo


@pytest.fixture(scope="module")
def tree_demo():
    return y_tree_demo()


def _goals(demo):
    v = demo.values()
    return np.array([[v[f"goal{k}_{a}"] for a in "xyz"] for k in (1, 2)])


def test_draw_tree_draws_each_branch_through_its_joints_to_its_tip():
    tree = ll.robots.y_tree()
    phi = np.array([0.3, -0.2, 0.4, 0.5, -0.3, 0.2, 0.1])
    _fig, ax = ll.plotting.new_figure(subplot_kw={"projection": "3d"})
    art = draw_tree(ax, tree, phi)
    points = tree.joint_positions(phi)
    e = tree.end_effectors(phi)
    for k, line in enumerate(art["branches"]):
        drawn = line_points(line)
        np.testing.assert_allclose(drawn[:-1], points[list(tree.branch_joints(k))], atol=1e-12)
        np.testing.assert_allclose(drawn[-1], e[k], atol=1e-12)
        np.testing.assert_allclose(line_points(art["tips"][k])[0], e[k], atol=1e-12)
    np.testing.assert_allclose(line_points(art["joints"]), points[:tree.dof], atol=1e-12)
    update_tree(art, tree, np.zeros(7))
    np.testing.assert_allclose(line_points(art["tips"][1])[0], [-0.8, 1.9, 0.0], atol=1e-12)
    with pytest.raises(ValueError, match="styles"):
        draw_tree(ax, tree, phi, styles=[{"color": "k"}])


def test_update_tree_goals_names_a_wrong_number_of_goals():
    _fig, ax = ll.plotting.new_figure(subplot_kw={"projection": "3d"})
    from lecture_lib.plotting.trees import draw_tree_goals

    stars = draw_tree_goals(ax, np.zeros((2, 3)))
    with pytest.raises(ValueError, match="goals"):
        update_tree_goals(stars, np.zeros((3, 3)))


@pytest.mark.parametrize("values", [{"goal1_x": 0.5, "goal2_y": 1.5},
                                    {"goal1_x": 1.5, "weight1": 5.0},
                                    {"goal2_x": -1.6, "goal2_z": 0.8, "weight1": 0.5}])
def test_y_tree_demo_solves_both_goals_warm_started_and_draws_the_answer(tree_demo, values):
    tree = ll.robots.y_tree()
    before = tree_demo.state["result"].phi
    tree_demo.set(**values)
    goals = _goals(tree_demo)
    np.testing.assert_allclose(tree_demo.state["goals"], goals, atol=1e-12)
    w = tree_demo.values()["weight1"]
    np.testing.assert_allclose(tree_demo.state["weights"], [w, 1.0])
    r = tree_demo.state["result"]
    # the same solve, from the last answer, as the library gives it
    again = ll.solve_ik(tree, goals, phi0=before, weights=[w, 1.0], restarts=0)
    np.testing.assert_allclose(r.phi, again.phi, atol=1e-12)
    e = tree.end_effectors(r.phi)
    errors = np.linalg.norm(e - goals, axis=1)
    np.testing.assert_allclose(tree_demo.state["errors"], errors, atol=1e-12)
    for k in range(2):
        np.testing.assert_allclose(line_points(tree_demo.artists["tree"]["tips"][k])[0], e[k],
                                   atol=1e-12)
        np.testing.assert_allclose(line_points(tree_demo.artists["goals"][k])[0], goals[k],
                                   atol=1e-12)
        assert f"|g{k + 1} - e{k + 1}| = {errors[k]:.1e}" in tree_demo.readout.value
    assert r.status in tree_demo.readout.value


def test_y_tree_demo_reaches_goals_that_the_tree_can_reach():
    tree = ll.robots.y_tree()
    demo = y_tree_demo()
    phi_star = np.array([0.15, 0.25, -0.1, 0.35, 0.25, 0.3, 0.1])
    g = np.round(tree.end_effectors(phi_star), 2)
    demo.set(**{f"goal{k + 1}_{a}": float(g[k, j]) for k in range(2) for j, a in enumerate("xyz")})
    assert demo.state["result"].status == "converged"
    assert demo.state["errors"].max() <= 1e-6


def test_y_tree_demo_rejects_a_tree_with_one_end_effector():
    tree = ll.Tree([ll.Hinge(), ll.Hinge(offset=(1, 0, 0))], parents=[-1, 0],
                   tips=[(1, (1, 0, 0))])
    with pytest.raises(ValueError, match="two end effectors"):
        y_tree_demo(tree)


@pytest.mark.parametrize("amount", [-3.0, -0.7, 1.2, 3.0])
def test_null_motion_keeps_the_hand_and_moves_the_joints(amount):
    arm = ll.planar_arm([1 / 3] * 3)
    phi = np.array([0.9, 1.2, 1.2])
    path = null_motion(arm, phi, amount, [1.0, 0.0, 0.0])
    e0 = arm.end_effector(phi)
    assert np.abs(arm.end_effector(path) - e0).max() <= 1e-9
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    # each step is 0.02 along the null space (plus a tiny correction), adding up to |amount|
    assert len(path) - 1 == int(np.ceil(abs(amount) / 0.02 - 1e-9))
    assert abs(steps.sum() - abs(amount)) <= 0.01 * abs(amount)
    # the first step goes the way the slider says: along ±(I − J⁺J)(1, 0, 0)
    J = arm.jacobian(phi)
    n = (np.eye(3) - np.linalg.pinv(J) @ J) @ [1.0, 0.0, 0.0]
    assert np.sign(amount) * (path[1] - path[0]) @ n > 0


def test_null_motion_without_corrections_drifts_to_second_order():
    arm = ll.planar_arm([1 / 3] * 3)
    phi = np.array([0.9, 1.2, 1.2])
    e0 = arm.end_effector(phi)
    drift = np.linalg.norm(arm.end_effector(null_motion(arm, phi, 3.0, [1, 0, 0],
                                                        corrections=0)[-1]) - e0)
    finer = np.linalg.norm(arm.end_effector(null_motion(arm, phi, 3.0, [1, 0, 0], step=0.01,
                                                        corrections=0)[-1]) - e0)
    assert drift > 1e-4  # the projector holds e only to first order
    assert finer < 0.7 * drift  # halving the step shrinks the drift


def test_nullspace_demo_moves_the_elbow_and_not_the_hand():
    demo = nullspace_demo()
    arm = ll.planar_arm([1 / 3] * 3)
    e0 = demo.state["e0"]
    elbow0 = arm.joint_positions(demo.state["phi"])[1]
    demo.set(null=2.5)
    phi = demo.state["phi"]
    np.testing.assert_allclose(phi, null_motion(arm, demo.state["phis"][0], 2.5, [1, 0, 0])[-1],
                               atol=1e-12)
    np.testing.assert_allclose(line_points(demo.artists["arm"]["links"]),
                               arm.joint_positions(phi), atol=1e-12)
    assert demo.state["hand_error"] == pytest.approx(np.linalg.norm(arm.end_effector(phi) - e0))
    assert demo.state["hand_error"] <= 1e-9
    assert demo.state["null_residual"] <= 1e-12
    assert np.linalg.norm(arm.joint_positions(phi)[1] - elbow0) > 0.1  # the elbow moved
    trace = line_points(demo.artists["traces"][0])
    np.testing.assert_allclose(trace, arm.joint_positions(demo.state["phis"])[:, 1], atol=1e-12)
    assert f"|e - e0| = {demo.state['hand_error']:.1e}" in demo.readout.value


def test_nullspace_demo_refuses_an_arm_without_a_null_space():
    with pytest.raises(ValueError, match="more than 2 joints"):
        nullspace_demo(ll.planar_arm([1.0, 1.0]))
    with pytest.raises(ValueError, match="direction"):
        nullspace_demo(direction=[0.0, 0.0, 0.0])


def test_fabrik_stages_match_the_library_pass_and_keep_the_link_lengths():
    arm = ll.planar_arm([0.5, 0.4, 0.3, 0.2])
    phi, goal = np.array([0.1, 0.2, 0.2, 0.2]), np.array([0.2, 1.1])
    stages = fabrik_stages(arm.lengths, arm.joint_positions(phi), goal, arm.base)
    np.testing.assert_allclose(stages[1][-1], goal, atol=1e-12)  # backward: hand on g
    np.testing.assert_allclose(stages[2][0], arm.base[:2], atol=1e-12)  # forward: base back
    for p in stages:
        np.testing.assert_allclose(np.linalg.norm(np.diff(p, axis=0), axis=1), arm.lengths,
                                   atol=1e-12)
    np.testing.assert_allclose(arm.joint_positions(ll.ik.fabrik_pass(arm, phi, goal, 1.0)),
                               stages[2], atol=1e-12)
    _fig, axes = ll.plotting.new_figure(1, 3)
    art = draw_fabrik_passes(axes, stages, goal)
    np.testing.assert_allclose(art["chains"][1].get_xydata(), stages[1], atol=1e-12)
    with pytest.raises(ValueError, match="points"):
        fabrik_stages(arm.lengths, np.zeros((3, 2)), goal, arm.base)

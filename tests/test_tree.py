"""Trees: FK and Jacobian against finite differences and against the chain of each branch;
IK on several end effectors by round trip; the arguments checked."""

import numpy as np
import pytest

import lecture_lib as ll

H, S = ll.Hinge, ll.Slider


def mixed_tree():
    """Hinges and sliders, a tip on a joint that has children, a branch with two tips."""
    joints = [H(offset=(0.1, 0, 0), axis=(0, 0, 1), limits=(-2, 2)),
              H(offset=(0, 0.5, 0), axis=(1, 0, 0)),
              S(offset=(0, 0.5, 0.1), axis=(0, 1, 1), limits=(-0.3, 0.4)),
              H(offset=(0.3, 0.2, 0), axis=(0, 1, 0)),
              H(offset=(-0.2, 0.4, 0.1), axis=(1, 1, 0)),
              H(offset=(0.0, 0.3, 0.0), axis=(0, 0, 1))]
    tips = [(1, (0, 0.5, 0.1)), (3, (0.2, 0.3, 0.4)), (0, (0.4, 0, 0)), (5, (0.25, 0, 0)),
            (5, (0, 0, 0.2))]
    return ll.Tree(joints, [-1, 0, 0, 2, 2, 4], tips)


TREES = {"y_tree": ll.robots.y_tree, "mixed": mixed_tree}


@pytest.fixture(params=list(TREES))
def tree(request):
    return TREES[request.param]()


def test_jacobian_matches_finite_differences(tree):
    rng = np.random.default_rng(0)
    for phi in tree.sample_phi(rng, 5):
        J = tree.jacobian(phi)
        assert J.shape == (3 * tree.tip_count, tree.dof)
        np.testing.assert_allclose(J, tree.numerical_jacobian(phi), atol=1e-8)


def test_each_branch_is_the_chain_from_the_base_to_its_tip(tree):
    """e_k and e_k's rows of J are those of the chain of joints on its path; the other
    columns are zero: those joints do not move e_k."""
    rng = np.random.default_rng(1)
    for phi in tree.sample_phi(rng, 4):
        e, J = tree.end_effectors(phi), tree.jacobian(phi)
        for k, branch in enumerate(tree.branches):
            path = list(tree.branch_joints(k))
            np.testing.assert_allclose(e[k], branch.end_effector(phi[path]), atol=1e-12)
            rows = J[3 * k:3 * k + 3]
            np.testing.assert_allclose(rows[:, path], branch.jacobian(phi[path]), atol=1e-12)
            others = np.setdiff1d(np.arange(tree.dof), path)
            assert np.all(rows[:, others] == 0.0)
            assert tree.moves[path, k].all() and not tree.moves[others, k].any()


def test_a_tree_with_one_branch_is_a_chain():
    chain = ll.robots.panda(limits=False)
    tree = ll.Tree(chain.joints, list(range(-1, chain.dof - 1)), [(chain.dof - 1, chain.tip)])
    rng = np.random.default_rng(2)
    for phi in chain.sample_phi(rng, 5):
        np.testing.assert_allclose(tree.end_effectors(phi)[0], chain.end_effector(phi),
                                   atol=1e-12)
        np.testing.assert_allclose(tree.jacobian(phi), chain.jacobian(phi), atol=1e-12)
        np.testing.assert_allclose(tree.joint_positions(phi), chain.joint_positions(phi),
                                   atol=1e-12)


def test_batches_give_each_pose_its_own_answer(tree):
    phis = tree.sample_phi(np.random.default_rng(3), 6)
    e, J = tree.fk_and_jacobian(phis)
    assert e.shape == (6, tree.tip_count, 3) and J.shape == (6, 3 * tree.tip_count, tree.dof)
    for b, phi in enumerate(phis):
        np.testing.assert_allclose(e[b], tree.end_effectors(phi), atol=1e-14)
        np.testing.assert_allclose(J[b], tree.jacobian(phi), atol=1e-14)


def test_joint_positions_and_links_draw_the_skeleton(tree):
    phi = tree.sample_phi(np.random.default_rng(4))
    points = tree.joint_positions(phi)
    M, K = tree.dof, tree.tip_count
    assert points.shape == (M + K, 3)
    np.testing.assert_allclose(points[M:], tree.end_effectors(phi))
    np.testing.assert_allclose(points[:M], tree.kinematics(phi).pivots)
    links = tree.links
    assert len(links) == sum(p >= 0 for p in tree.parents) + K
    # a hinge's child is rigidly attached: the link keeps its length in every pose
    other = tree.joint_positions(tree.sample_phi(np.random.default_rng(5)))
    for a, b in links:
        if b < M and not tree.is_hinge[tree.parents[b]]:
            continue
        assert np.linalg.norm(points[a] - points[b]) == pytest.approx(
            np.linalg.norm(other[a] - other[b]), abs=1e-12)


def test_y_tree_is_buss_y_shape():
    tree = ll.robots.y_tree()
    k = tree.kinematics(np.zeros(7))
    rest = [(0, -0.5, 0), (0, 0.4, 0), (0, 0.4, 0), (0.5, 1.0, 0), (-0.5, 1.0, 0),
            (0.7, 1.3, 0), (-0.8, 1.5, 0)]
    np.testing.assert_allclose(k.pivots, rest, atol=1e-12)
    unit1 = np.array([np.sqrt(14.0), 1.0, 7.0]) / 8.0
    np.testing.assert_allclose(k.axes, [(0, 0, 1)] * 3 + [(1, 0, 0)] * 2 + [unit1] * 2,
                               atol=1e-12)
    np.testing.assert_allclose(k.e, [(0.7, 2.0, 0), (-0.8, 1.9, 0)], atol=1e-12)
    assert tree.branch_joints(0) == (0, 1, 3, 5) and tree.branch_joints(1) == (0, 2, 4, 6)
    assert not tree.has_limits  # as in Buss's demo
    np.testing.assert_allclose(ll.robots.y_tree(limits=True).upper, np.pi)
    np.testing.assert_allclose(ll.robots.y_tree(limits=True).lower, -np.pi)


@pytest.mark.parametrize("method", ["dls", "sdls", "pinv", "ccd"])
def test_ik_reaches_both_goals_of_the_y_tree(method):
    tree = ll.robots.y_tree()
    goals = ll.robots.reachable_goals(tree, 40, seed=6)
    assert goals.shape == (40, 2, 3)
    rs = ll.solve_ik_batch(tree, goals, method=method, max_iter=300 if method == "ccd" else 200)
    errors = np.linalg.norm((tree.end_effectors(rs.phi) - goals).reshape(40, -1), axis=1)
    assert np.mean(errors <= 1e-6) >= (0.8 if method == "ccd" else 0.95)
    np.testing.assert_allclose(rs.error, errors, atol=1e-12)
    assert rs.e.shape == (40, 2, 3) and rs.goals.shape == (40, 2, 3)
    r = rs[0]
    assert r.e.shape == (2, 3) and r.goal.shape == (2, 3)
    assert r.errors[-1] == pytest.approx(
        np.linalg.norm(goals[0] - tree.end_effectors(r.phis[-1])))


def test_one_goal_solve_of_a_tree():
    tree = mixed_tree()
    goal = tree.end_effectors(tree.sample_phi(np.random.default_rng(7)))
    r = ll.solve_ik(tree, goal)
    assert r.status == "converged"
    np.testing.assert_allclose(tree.end_effectors(r.phi), goal, atol=1e-6)
    assert tree.within_limits(r.phi) and all(tree.within_limits(p) for p in r.phis)


@pytest.mark.parametrize("method", ["dls", "sdls", "pinv", "ccd"])
def test_tree_single_and_batched_solves_agree(method):
    """With limits, a slider and five end effectors on six joints (J is 15 x 6). (Not
    "transpose": its 60-step crawls on this overdetermined J magnify round-off.)"""
    tree = mixed_tree()
    goals = ll.robots.reachable_goals(tree, 12, seed=8)
    phi0s = tree.sample_phi(np.random.default_rng(9), 12)
    batch = ll.solve_ik_batch(tree, goals, phi0=phi0s, method=method, max_iter=60,
                              weights=[1, 2, 1, 0.5, 1])
    for b in range(12):
        one = ll.solve_ik(tree, goals[b], phi0=phi0s[b], method=method, max_iter=60,
                          weights=[1, 2, 1, 0.5, 1])
        assert (one.status, one.iterations) == (batch[b].status, batch[b].iterations)
        np.testing.assert_allclose(one.phis, batch[b].phis, atol=1e-9)


@pytest.mark.parametrize("method", ["dls", "ccd"])
def test_weights_decide_which_end_effector_wins_when_both_cannot(method):
    """Both goals beyond reach, on opposite sides, pull the trunk opposite ways: the end
    effector with the larger weight comes closer to its goal."""
    tree = ll.robots.y_tree()
    goals = np.array([[3.0, 0.8, 0.0], [-3.0, 0.8, 0.0]])  # both beyond reach
    near = {}
    for w in ([10.0, 1.0], [1.0, 10.0]):
        r = ll.solve_ik(tree, goals, method=method, weights=w, restarts=0)
        near[w[0] > w[1]] = np.linalg.norm(tree.end_effectors(r.phi) - goals, axis=1)
        assert r.status == "unreachable"
    assert near[True][0] < near[False][0] and near[False][1] < near[True][1]


def test_unreachable_tree_goal_ends_with_a_status_and_finite_history():
    tree = ll.robots.y_tree(limits=True)
    r = ll.solve_ik(tree, [[5.0, 0.0, 0.0], [-0.8, 1.9, 0.0]])
    assert r.status == "unreachable" and not r.converged
    assert np.all(np.isfinite(r.phis)) and np.all(np.isfinite(r.errors))
    # no pose is closer than the right branch's reach allows
    branch = tree.branches[0]
    assert r.error >= np.linalg.norm([5.0, 0.0, 0.0] - branch.base) - branch.reach - 1e-9


@pytest.mark.parametrize(("make", "error", "match"), [
    (lambda: ll.Tree("joints", [-1], [(0, (0, 0, 0))]), TypeError, "joints"),
    (lambda: ll.Tree([], [], [(0, (0, 0, 0))]), ValueError, "joints"),
    (lambda: ll.Tree([H(), "hinge"], [-1, 0], [(0, (0, 0, 0))]), TypeError, r"joints\[1\]"),
    (lambda: ll.Tree([H(), H()], [-1], [(0, (0, 0, 0))]), ValueError, "parents"),
    (lambda: ll.Tree([H(), H()], [-1, 1], [(0, (0, 0, 0))]), ValueError, r"parents\[1\]"),
    (lambda: ll.Tree([H(), H()], [0, -1], [(0, (0, 0, 0))]), ValueError, r"parents\[0\]"),
    (lambda: ll.Tree([H(), H()], [-1, 0.5], [(0, (0, 0, 0))]), TypeError, r"parents\[1\]"),
    (lambda: ll.Tree([H()], [-1], []), ValueError, "tips"),
    (lambda: ll.Tree([H()], [-1], [(1, (0, 0, 0))]), ValueError, r"tips\[0\]"),
    (lambda: ll.Tree([H()], [-1], [(0, (0, 0))]), ValueError, r"tips\[0\] point"),
    (lambda: ll.Tree([H()], [-1], [(0, (0, np.nan, 0))]), ValueError, r"tips\[0\] point"),
    (lambda: ll.Tree([H()], [-1], [0]), TypeError, r"tips\[0\]"),
])
def test_bad_trees_are_refused_naming_the_argument(make, error, match):
    with pytest.raises(error, match=match):
        make()


@pytest.mark.parametrize(("call", "error", "match"), [
    (lambda t: t.end_effectors(np.zeros(6)), ValueError, "phi"),
    (lambda t: ll.solve_ik(t, [[0.7, 2.0, 0.0]]), ValueError, r"goal.*\(2, 3\)"),
    (lambda t: ll.solve_ik(t, np.eye(4)), ValueError, "goal"),
    (lambda t: ll.solve_ik_batch(t, np.zeros((3, 3, 3))), ValueError, "goals"),
    (lambda t: ll.solve_ik(t, np.zeros((2, 3)), weights=[1.0]), ValueError, "weights"),
    (lambda t: ll.solve_ik(t, np.zeros((2, 3)), weights=[1.0, 0.0]), ValueError, "weights"),
    (lambda t: ll.solve_ik(t, np.zeros((2, 3)), weights=[1.0, np.inf]), ValueError, "weights"),
    (lambda t: ll.solve_ik(t, np.zeros((2, 3)), method="fabrik"), ValueError, "fabrik"),
    (lambda t: ll.solve_ik(t, np.zeros((2, 3)), method="inverse"), ValueError, "square"),
    (lambda t: ll.solve_ik(ll.planar_arm([1.0]), [1.0, 0.0], weights=[1.0]), ValueError,
     "weights"),
])
def test_bad_tree_solves_are_refused_naming_the_argument(call, error, match):
    with pytest.raises(error, match=match):
        call(ll.robots.y_tree())

"""The null space: I − J⁺J against its defining properties, a second task that leaves the
first alone, and the arguments checked."""

import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib.ik import center_objective, null_step, nullspace_projector, step_dls, step_pinv


def limited_arm():
    """A redundant planar arm (6 joints, 2 numbers in e) with limits, so "center" has a
    middle to keep to."""
    return ll.planar_arm([1 / 6] * 6, limits=(-2.0, 2.0))


@pytest.mark.parametrize("shape", [(2, 6), (3, 7), (6, 7), (2, 3)])
def test_projector_is_the_orthogonal_projector_onto_the_null_space(shape):
    rng = np.random.default_rng(0)
    J = rng.normal(size=shape)
    P = nullspace_projector(J)
    np.testing.assert_allclose(J @ P, 0.0, atol=1e-12)      # J (I − J⁺J) = 0
    np.testing.assert_allclose(P @ P, P, atol=1e-12)        # a projector
    np.testing.assert_allclose(P, P.T, atol=1e-12)          # orthogonal
    # its rank is the null space's dimension, M − N; it keeps what J cannot see
    assert np.linalg.matrix_rank(P) == shape[1] - shape[0]
    z = rng.normal(size=shape[1])
    null = np.linalg.svd(J)[2][shape[0]:]                   # a basis of the null space
    np.testing.assert_allclose(P @ z, null.T @ (null @ z), atol=1e-12)


def test_damped_projector_matches_its_closed_form():
    """J (I − J_λ⁺J) = λ² (J Jᵀ + λ² I)⁻¹ J: small, not zero."""
    rng = np.random.default_rng(1)
    J, lam = rng.normal(size=(2, 5)), 0.3
    P = nullspace_projector(J, damping=lam)
    np.testing.assert_allclose(J @ P, lam**2 * np.linalg.solve(J @ J.T + lam**2 * np.eye(2), J),
                               atol=1e-12)


@pytest.mark.parametrize(("step", "damping"), [(step_pinv, 0.0), (step_dls, 0.2)])
def test_null_step_is_the_projector_applied_to_z(step, damping):
    rng = np.random.default_rng(2)
    J, z = rng.normal(size=(3, 7)), rng.normal(size=7)
    P = nullspace_projector(J, None if step is step_pinv else damping)
    np.testing.assert_allclose(null_step(step, J, z, damping), P @ z, atol=1e-12)
    # and for a batch, goal by goal
    Js, zs = rng.normal(size=(4, 3, 7)), rng.normal(size=(4, 7))
    batch = null_step(step, Js, zs, np.full(4, damping))
    for b in range(4):
        P = nullspace_projector(Js[b], None if step is step_pinv else damping)
        np.testing.assert_allclose(batch[b], P @ zs[b], atol=1e-12)


def test_a_null_space_motion_moves_e_to_second_order_only():
    arm = limited_arm()
    phi = arm.sample_phi(np.random.default_rng(3))
    J = arm.jacobian(phi)
    z = np.random.default_rng(4).normal(size=6)
    dz = nullspace_projector(J) @ z
    assert np.linalg.norm(J @ dz) <= 1e-12 * np.linalg.norm(z)
    moved = [np.linalg.norm(arm.end_effector(phi + h * dz) - arm.end_effector(phi))
             for h in (1e-2, 1e-3)]
    assert moved[1] < moved[0] / 50  # ~h², where a first-order motion would give ~h
    assert np.linalg.norm(arm.end_effector(phi + 1e-2 * z) - arm.end_effector(phi)) > 10 * moved[0]


@pytest.mark.parametrize("method", ["pinv", "dls"])
def test_the_primary_task_converges_as_without_a_secondary(method):
    """Same success, measured by FK. With restarts=0 a start near the limits can stall
    (against a limit) with or without the second task, goal by goal either way, so the
    rates agree to a few goals in 200; with the default restarts both reach every goal."""
    arm = limited_arm()
    goals = ll.robots.reachable_goals(arm, 200, seed=5)
    phi0 = arm.sample_phi(np.random.default_rng(6), 200)
    for restarts in (0, 20):
        plain = ll.solve_ik_batch(arm, goals, phi0=phi0, method=method, restarts=restarts)
        second = ll.solve_ik_batch(arm, goals, phi0=phi0, method=method, restarts=restarts,
                                   secondary="center", gain=2.0)
        assert abs(second.success_rate - plain.success_rate) <= 0.04
        errors = np.linalg.norm(arm.end_effector(second.phi) - goals, axis=1)
        np.testing.assert_array_equal(second.converged, errors <= 1e-6)
        if restarts == 0:  # and as fast: the null-space motion does not slow it down
            both = plain.converged & second.converged
            assert np.median(second.iterations[both]) <= np.median(plain.iterations[both]) + 1
    assert second.success_rate >= 0.99 and plain.success_rate >= 0.99


@pytest.mark.parametrize("method", ["pinv", "dls"])
def test_center_keeps_the_joints_nearer_the_middle_of_their_limits(method):
    arm = limited_arm()
    goals = ll.robots.reachable_goals(arm, 100, seed=7)
    phi0 = arm.sample_phi(np.random.default_rng(8), 100)
    plain = ll.solve_ik_batch(arm, goals, phi0=phi0, method=method, restarts=0)
    second = ll.solve_ik_batch(arm, goals, phi0=phi0, method=method, restarts=0,
                               secondary="center")
    both = plain.converged & second.converged
    H0, H1 = center_objective(arm, plain.phi[both]), center_objective(arm, second.phi[both])
    assert both.mean() >= 0.85
    assert np.mean(H1 < H0) >= 0.8
    assert H1.mean() < 0.95 * H0.mean()


def test_a_gradient_callable_is_the_same_task_as_center():
    arm = limited_arm()
    goal = ll.robots.reachable_goals(arm, 1, seed=9)[0]
    phi0 = arm.sample_phi(np.random.default_rng(10))
    calls = []

    def grad_H(phi):  # H = Σ ((φ − 0) / 4)², the middle of (−2, 2) is 0
        calls.append(phi.shape)
        return 2.0 * phi / 16.0

    a = ll.solve_ik(arm, goal, phi0=phi0, method="dls", secondary="center", restarts=0)
    b = ll.solve_ik(arm, goal, phi0=phi0, method="dls", secondary=grad_H, restarts=0)
    np.testing.assert_allclose(a.phis, b.phis, atol=1e-12)
    assert calls and set(calls) == {(6,)}


def test_a_callable_pulls_one_joint_toward_its_own_target():
    """H = (φ₃ − 1)²: the third joint ends nearer 1 rad than without the second task, while
    the hand reaches its goal."""
    arm = ll.planar_arm([1 / 6] * 6)
    goals = ll.robots.reachable_goals(arm, 40, seed=11)

    def grad_H(phi):
        g = np.zeros(6)
        g[2] = 2.0 * (phi[2] - 1.0)
        return g

    plain = ll.solve_ik_batch(arm, goals, method="pinv", restarts=0)
    second = ll.solve_ik_batch(arm, goals, method="pinv", restarts=0, secondary=grad_H, gain=5.0)
    assert second.success_rate >= plain.success_rate - 0.05
    both = plain.converged & second.converged
    assert np.mean(np.abs(second.phi[both, 2] - 1.0)) < np.mean(np.abs(plain.phi[both, 2] - 1.0))


def test_limits_hold_and_batches_agree_with_a_secondary():
    arm = limited_arm()
    goals = ll.robots.reachable_goals(arm, 20, seed=12)
    phi0 = arm.sample_phi(np.random.default_rng(13), 20)
    for method in ("pinv", "dls"):
        batch = ll.solve_ik_batch(arm, goals, phi0=phi0, method=method, secondary="center",
                                  max_iter=60)
        for b in range(20):
            one = ll.solve_ik(arm, goals[b], phi0=phi0[b], method=method, secondary="center",
                              max_iter=60)
            assert (one.status, one.iterations) == (batch[b].status, batch[b].iterations)
            np.testing.assert_allclose(one.phis, batch[b].phis, atol=1e-9)
            assert all(arm.within_limits(p) for p in one.phis)


def test_a_tree_takes_a_secondary_task_too():
    tree = ll.robots.y_tree(limits=True)
    goals = ll.robots.reachable_goals(tree, 30, seed=14)
    plain = ll.solve_ik_batch(tree, goals, method="dls", restarts=0)
    second = ll.solve_ik_batch(tree, goals, method="dls", restarts=0, secondary="center")
    both = plain.converged & second.converged
    assert both.sum() >= 15
    assert (center_objective(tree, second.phi[both]).mean()
            < center_objective(tree, plain.phi[both]).mean())


ARM = limited_arm()


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"secondary": "middle"}, ValueError, "secondary"),
    ({"secondary": 3.0}, TypeError, "secondary"),
    ({"secondary": lambda phi: np.zeros(5)}, ValueError, r"secondary.*\(6,\)"),
    ({"secondary": lambda phi: np.full(6, np.nan)}, ValueError, "secondary.*finite"),
    ({"secondary": lambda phi: "up"}, ValueError, "secondary"),
    ({"secondary": "center", "gain": 0.0}, ValueError, "gain"),
    ({"secondary": "center", "gain": -1.0}, ValueError, "gain"),
    ({"secondary": "center", "gain": np.inf}, ValueError, "gain"),
    ({"secondary": "center", "gain": "high"}, TypeError, "gain"),
    ({"secondary": "center", "method": "transpose"}, ValueError, "secondary.*pinv.*dls"),
    ({"secondary": "center", "method": "ccd"}, ValueError, "secondary"),
    ({"secondary": "center", "method": "sdls"}, ValueError, "secondary"),
])
def test_bad_secondary_arguments_are_refused_naming_them(kwargs, error, match):
    with pytest.raises(error, match=match):
        ll.solve_ik(ARM, [0.5, 0.5], **{"method": "pinv", **kwargs})


def test_center_needs_limits():
    with pytest.raises(ValueError, match=r"center.*limits"):
        ll.solve_ik(ll.planar_arm([1.0] * 3), [1.0, 1.0], secondary="center")


def test_projector_refuses_a_bad_matrix():
    with pytest.raises(ValueError, match="J"):
        nullspace_projector(np.ones(3))
    with pytest.raises(ValueError, match="damping"):
        nullspace_projector(np.ones((2, 3)), damping=0.0)

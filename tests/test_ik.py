"""Jacobian IK by round trip: goal = FK(phi*), solve, check FK(phi) against the goal."""

import numpy as np
import pytest
from chains import CHAINS, reachable_goals, seven_joint_arm

import lecture_lib as ll


def measured_success(chain, result, goals, tol=1e-6):
    """Success measured by FK, not by the solver's flag."""
    errors = np.linalg.norm([chain.end_effector(p) - g
                             for p, g in zip(result.phi, goals, strict=True)], axis=1)
    return np.mean(errors <= tol)


@pytest.mark.parametrize("name", CHAINS)
def test_dls_from_zero_reaches_99_percent_of_reachable_goals(name):
    chain = CHAINS[name]()
    goals = reachable_goals(chain, 200, seed=1)
    rs = ll.solve_ik_batch(chain, goals, method="dls", tol=1e-6)
    assert measured_success(chain, rs, goals) >= 0.99
    assert np.all(rs.converged == (rs.error <= 1e-6))


@pytest.mark.parametrize(("name", "method", "rate", "max_iter"), [
    ("planar-6", "pinv", 0.99, 200),      # redundant, far from singular: least-norm steps
    ("spatial-7", "pinv", 0.99, 200),
    ("planar-6", "transpose", 0.97, 500),  # cheap steps; slow but steady on a redundant arm
    ("planar-6", "ccd", 0.99, 200),       # one joint at a time: planar chains are its home
    ("planar-2", "ccd", 0.85, 500),
])
def test_other_methods_on_what_they_are_good_at(name, method, rate, max_iter):
    chain = CHAINS[name]()
    goals = reachable_goals(chain, 200, seed=2)
    rs = ll.solve_ik_batch(chain, goals, method=method, max_iter=max_iter, restarts=0)
    assert measured_success(chain, rs, goals) >= rate


def test_inverse_converges_on_the_square_arm_away_from_singularities():
    arm = ll.planar_arm([1.0, 1.0])
    goals = reachable_goals(arm, 200, seed=3)
    rs = ll.solve_ik_batch(arm, goals, phi0=[0.3, 1.2], method="inverse", beta=0.5)
    assert measured_success(arm, rs, goals) >= 0.9


def test_inverse_follows_the_lecture_loop_step_by_step():
    arm = ll.planar_arm([1.0, 1.0])
    goal, beta = np.array([0.8, 1.1]), 0.5
    r = ll.solve_ik(arm, goal, phi0=[0.3, 1.2], method="inverse", beta=beta, max_step=10.0)
    phi = np.array([0.3, 1.2])
    for k in range(1, 4):
        e = arm.end_effector(phi)
        phi = phi + np.linalg.inv(arm.jacobian(phi)) @ (beta * (goal - e))
        np.testing.assert_allclose(r.phis[k], phi, atol=1e-12)


@pytest.mark.parametrize("method", ll.ik.METHODS)
def test_history_is_consistent(method):
    arm = ll.planar_arm([1.0, 0.7])
    r = ll.solve_ik(arm, [0.9, 0.8], phi0=[0.2, 0.9], method=method)
    assert r.phis.shape == (r.iterations + 1, 2)
    assert r.errors.shape == (r.iterations + 1,)
    np.testing.assert_allclose(r.phis[0], [0.2, 0.9])
    for phi, err in zip(r.phis, r.errors, strict=True):
        assert err == pytest.approx(np.linalg.norm([0.9, 0.8] - arm.end_effector(phi)))
    assert r.error == pytest.approx(r.errors.min())
    assert r.error <= r.errors[0]
    np.testing.assert_allclose(r.e, arm.end_effector(r.phi))


AGREE_CASES = [(name, method) for name in CHAINS for method in ll.ik.ALL_METHODS
               if (method != "inverse" or name == "planar-2")
               and (method != "fabrik" or name.startswith("planar"))]


@pytest.mark.parametrize(("name", "method"), AGREE_CASES)
def test_batch_and_single_solves_agree(name, method):
    """The one-goal loop and the batched loop are built from the same parts: same status
    and iteration count on every goal, poses equal to round-off."""
    chain = CHAINS[name]()
    goals = reachable_goals(chain, 30, seed=4)
    phi0s = chain.sample_phi(np.random.default_rng(5), 30)
    batch = ll.solve_ik_batch(chain, goals, phi0=phi0s, method=method, max_iter=60)
    assert len(batch) == 30
    for b in range(30):
        single = ll.solve_ik(chain, goals[b], phi0=phi0s[b], method=method, max_iter=60)
        assert (single.status, single.iterations) == (batch[b].status, batch[b].iterations)
        np.testing.assert_allclose(single.phi, batch[b].phi, atol=1e-9)
        np.testing.assert_allclose(single.phis, batch[b].phis, atol=1e-9)
        np.testing.assert_allclose(single.errors, batch[b].errors, atol=1e-9)


def test_ccd_leaves_a_joint_whose_axis_passes_through_the_tip():
    """The Panda's last axis runs through its flange: turning it cannot move e, so CCD
    must not turn it by an angle that round-off picks."""
    chain = seven_joint_arm()
    phi0 = chain.sample_phi(np.random.default_rng(3))
    r = ll.solve_ik(chain, reachable_goals(chain, 1, seed=8)[0], phi0=phi0, method="ccd")
    np.testing.assert_allclose(r.phis[:, 6], phi0[6], atol=0)


@pytest.mark.parametrize("method", ["dls", "pinv", "transpose", "ccd"])
def test_joint_limits_hold_at_every_step(method):
    chain = seven_joint_arm(limits=True)
    goals = reachable_goals(chain, 40, seed=6)
    start = chain.sample_phi(np.random.default_rng(7))
    rs = ll.solve_ik_batch(chain, goals, phi0=start, method=method, max_iter=100)
    for r in rs:
        assert all(chain.within_limits(p) for p in r.phis)
    assert all(chain.within_limits(p) for p in rs.phi)


def test_limits_that_forbid_the_goal_end_without_leaving_them():
    arm = ll.planar_arm([1.0, 1.0], limits=(-0.5, 0.5))
    r = ll.solve_ik(arm, [-1.0, 0.5])  # behind the arm: out of the limited workspace
    assert r.status in ("stalled", "unreachable")
    assert np.all(np.abs(r.phis) <= 0.5)


@pytest.mark.parametrize("method", ll.ik.METHODS)
@pytest.mark.parametrize("goal", [[3.0, 0.0], [0.0, -2.5], [10.0, 10.0], [1e6, 0.0]])
def test_unreachable_goals_end_with_a_status_and_the_closest_pose(method, goal):
    arm = ll.planar_arm([1.0, 1.0])
    r = ll.solve_ik(arm, goal, phi0=[0.3, 0.3], method=method, max_iter=200)
    assert r.iterations <= 200
    assert np.all(np.isfinite(r.phis)) and np.all(np.isfinite(r.errors))
    assert not r.converged
    if method in ("dls", "ccd", "transpose"):
        assert r.status == "unreachable"
        # the closest pose is (nearly) stretched toward the goal: no pose is closer than
        # |g| - 2; without a line search the end can oscillate a little around it
        assert np.linalg.norm(goal) - 2.0 <= r.error <= (np.linalg.norm(goal) - 2.0) * 1.01


def test_unreachable_inside_the_inner_radius():
    arm = ll.planar_arm([1.0, 0.4])  # can't come closer than 0.6 to its base
    r = ll.solve_ik(arm, [0.1, 0.0], phi0=[0.2, 0.5])
    assert r.status == "unreachable"
    assert 0.5 <= r.error <= 0.51


@pytest.mark.parametrize("method", ll.ik.METHODS)
def test_stretched_singular_arm_gives_no_nan(method):
    arm = ll.planar_arm([1.0, 1.0])
    for goal in ([2.0, 0.0], [1.0, 0.0], [1.5, 1e-9], [0.0, 0.0]):
        r = ll.solve_ik(arm, goal, phi0=[0.0, 0.0], method=method)
        assert np.all(np.isfinite(r.phis)) and np.all(np.isfinite(r.errors))
        assert r.status in ll.ik.STATUSES


def test_inverse_reports_a_singular_jacobian():
    r = ll.solve_ik(ll.planar_arm([1.0, 1.0]), [1.0, 1.0], phi0=[0.0, 0.0], method="inverse")
    assert r.status == "singular" and r.iterations == 0


def test_inverse_refuses_a_non_square_jacobian():
    with pytest.raises(ValueError, match=r"inverse.*pinv.*dls"):
        ll.solve_ik(seven_joint_arm(), [0.3, 0.2, 0.5], method="inverse")


def test_goal_already_reached_takes_no_step():
    arm = ll.planar_arm([1.0, 1.0])
    r = ll.solve_ik(arm, arm.end_effector([0.4, 0.4]), phi0=[0.4, 0.4])
    assert r.status == "converged" and r.iterations == 0


def test_max_iter_bounds_the_loop():
    arm = ll.planar_arm([1.0] * 6)
    r = ll.solve_ik(arm, [2.0, 3.0], method="transpose", max_iter=3, restarts=0)
    assert r.iterations <= 3 and r.status in ("max_iter", "converged")
    # with restarts, each descent has max_iter steps, plus one jump per restart
    r = ll.solve_ik(arm, [2.0, 3.0], method="transpose", max_iter=3, restarts=4)
    assert r.iterations <= 3 + r.restarts * (3 + 1) and r.restarts == 4


def test_slider_chain_reaches_along_its_axis():
    chain = ll.Chain([ll.Hinge(axis=(0, 0, 1)), ll.Slider(offset=(0.5, 0, 0), axis=(1, 0, 0)),
                      ll.Hinge(offset=(0, 0, 0), axis=(0, 1, 0))], tip=(0.3, 0, 0))
    r = ll.solve_ik(chain, [0.0, 2.0, 0.1])
    assert r.converged
    np.testing.assert_allclose(chain.end_effector(r.phi), [0.0, 2.0, 0.1], atol=1e-6)


def test_results_read_well():
    r = ll.solve_ik(ll.planar_arm([1.0, 1.0]), [1.0, 1.0], phi0=[0.3, 0.3])
    assert repr(r).startswith("IKResult(method='dls', status='converged'")
    rs = ll.solve_ik_batch(ll.planar_arm([1.0, 1.0]), [[1.0, 1.0], [5.0, 0.0]], phi0=[0.3, 0.3])
    assert repr(rs) == ("IKBatchResult(method='dls', goals=2, "
                        "status={'converged': 1, 'unreachable': 1})")
    assert rs[-1].status == "unreachable" and len(rs[0:2]) == 2


def test_restarts_rescue_a_stalled_start():
    arm = ll.planar_arm([1.0, 1.0])
    # stretched along x with the goal on x: J^T (g - e) = 0, no first-order step helps
    stuck = ll.solve_ik(arm, [1.2, 0.0], phi0=[0.0, 0.0], restarts=0)  # the lecture's loop
    assert stuck.status == "stalled" and stuck.restarts == 0
    default = ll.solve_ik(arm, [1.2, 0.0], phi0=[0.0, 0.0])  # restarts by default
    assert default.status == "converged" and default.restarts >= 1
    r = ll.solve_ik(arm, [1.2, 0.0], phi0=[0.0, 0.0], restarts=3)
    assert r.status == "converged" and r.restarts >= 1
    np.testing.assert_allclose(arm.end_effector(r.phi), [1.2, 0.0], atol=1e-6)
    assert r.phis.shape == (r.iterations + 1, 2) and r.errors.shape == (r.iterations + 1,)
    np.testing.assert_allclose(r.phis[0], [0.0, 0.0])
    assert "restarts=" in repr(r)


def test_restarts_give_the_same_answers_alone_and_in_a_batch():
    chain = seven_joint_arm(limits=True)
    goals = reachable_goals(chain, 30, seed=8)
    rng = np.random.default_rng(9)
    starts = chain.sample_phi(rng, 30)
    batch = ll.solve_ik_batch(chain, goals, phi0=starts, max_iter=8, restarts=4, seed=3)
    assert batch.restarts.max() >= 1  # the budget is tight enough that some goals restart
    for b in range(30):
        single = ll.solve_ik(chain, goals[b], phi0=starts[b], max_iter=8, restarts=4, seed=3)
        assert (single.status, single.restarts) == (batch[b].status, batch[b].restarts)
        np.testing.assert_allclose(single.phis, batch[b].phis, atol=1e-9)
        assert all(chain.within_limits(p) for p in single.phis)


def test_restarts_reach_every_reachable_goal_of_the_limited_arm_from_random_starts():
    chain = seven_joint_arm(limits=True)
    goals = reachable_goals(chain, 200, seed=10)
    starts = chain.sample_phi(np.random.default_rng(11), 200)
    rs = ll.solve_ik_batch(chain, goals, phi0=starts, restarts=5)
    assert measured_success(chain, rs, goals) == 1.0
    assert all(chain.within_limits(p) for p in rs.phi)


@pytest.mark.parametrize("n", [2, 3])
def test_solve_spd_agrees_with_numpy_over_wide_scales(n):
    """The closed-form Cholesky of a small J Jᵀ + λ² I against np.linalg.solve: the same x to
    round-off, over lengths from 10⁻⁵ to 10⁵ and λ from 10⁻⁹ to 10."""
    from lecture_lib.ik.steps import solve_spd
    rng = np.random.default_rng(n)
    for _ in range(500):
        J = rng.normal(size=(n, 6)) * 10.0 ** rng.uniform(-5, 5)
        A = J @ J.T + (10.0 ** rng.uniform(-9, 1)) ** 2 * np.eye(n)
        b = rng.normal(size=n)
        x, ref = solve_spd(A, b), np.linalg.solve(A, b)
        assert np.linalg.norm(A @ x - b) <= 1e-12 * (np.linalg.norm(A) * np.linalg.norm(x)
                                                      + np.linalg.norm(b))
        assert np.allclose(x, ref, rtol=1e-6 * np.linalg.cond(A), atol=0)


@pytest.mark.parametrize("per_goal", [False, True])
def test_dls_step_of_a_batch_is_the_singular_value_formula(per_goal):
    """ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe for a batch (λ one number, or one per goal) against its
    SVD form Σ σᵢ/(σᵢ² + λ²) vᵢ uᵢᵀ Δe, goal by goal, for position and full-pose J."""
    from lecture_lib.ik.steps import step_dls
    rng = np.random.default_rng(7)
    for n in (2, 3, 6):
        J, de = rng.normal(size=(20, n, 7)), rng.normal(size=(20, n))
        lam = rng.uniform(1e-3, 1.0, 20) if per_goal else 0.3
        dphi = step_dls(J, de, lam)
        for b in range(20):
            U, sigma, Vt = np.linalg.svd(J[b], full_matrices=False)
            lb = lam[b] if per_goal else lam
            expected = Vt.T @ (sigma / (sigma**2 + lb**2) * (U.T @ de[b]))
            np.testing.assert_allclose(dphi[b], expected, rtol=1e-10, atol=1e-12)
            np.testing.assert_allclose(step_dls(J[b], de[b], lb), expected, rtol=1e-10,
                                       atol=1e-12)  # one goal's path, too


def test_solve_spd_falls_back_to_numpy_where_cholesky_cannot_go():
    from lecture_lib.ik.steps import solve_spd
    huge = np.diag([1e300, 1e300]) + 9e299 * (1 - np.eye(2))  # entries near the float limit
    assert np.allclose(solve_spd(huge, np.ones(2)), np.linalg.solve(huge, np.ones(2)))
    indefinite = np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]])  # a pivot < 0
    assert np.allclose(solve_spd(indefinite, np.ones(3)), np.linalg.solve(indefinite, np.ones(3)))
    with pytest.raises(np.linalg.LinAlgError):
        solve_spd(np.ones((3, 3)), np.ones(3))  # singular: numpy's own error


def test_a_descent_creeping_on_a_plateau_is_stalled_soon():
    """Full-pose goals for the Panda from the default start, restarts=0: the descents that
    end stalled stop within a few patience windows of their plateau (when any gain of
    round-off size counted as progress, these 8 crept on for 74 iterations on average; with
    a gain of 0.001 % counted, 42; with 0.1 %, 33)."""
    panda = ll.robots.panda()
    frames = panda.end_frame(panda.sample_phi(np.random.default_rng(5), 60))
    stalled = [r for r in ll.solve_ik_batch(panda, frames, restarts=0) if r.status == "stalled"]
    assert len(stalled) >= 5
    assert np.mean([r.iterations for r in stalled]) <= 38
    for r in stalled:  # and none ended while its error still fell
        cost = np.hypot(r.errors, 0.5 * ll.ik.settings.length_scale(panda) * r.angle_errors)
        assert cost[-10:].min() >= cost[:-10].min() * (1 - 1e-3)


def test_a_position_still_converging_beside_an_angle_no_pose_can_turn_is_progress():
    """A SCARA cannot tilt its hand: for a tilted goal frame the angle stays, but the position
    must still converge before the descent stops (the angle's plateau is not the position's)."""
    scara = ll.robots.cobra600()
    tilted = scara.end_frame([0.2, 0.3, 0.1, 0.5])
    tilted[:3, :3] = tilted[:3, :3] @ ll.rotation((1, 0, 0), 0.3)[:3, :3]
    r = ll.solve_ik(scara, tilted)
    assert r.status == "stalled"
    assert r.error <= 1e-6
    assert r.angle_error == pytest.approx(0.3, abs=1e-6)

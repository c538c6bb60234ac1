"""SDLS and FABRIK: each step against an independent computation, success by round trip,
joint steps bounded, limits held, and the cases they refuse."""

import numpy as np
import pytest
from chains import CHAINS, reachable_goals

import lecture_lib as ll
from lecture_lib.ik import SDLS_MAX_ANGLE, fabrik_pass, step_sdls
from lecture_lib.ik.sdls import block_norms


def measured_success(chain, result, goals, tol=1e-6):
    errors = np.linalg.norm(chain.end_effector(result.phi) - goals, axis=-1)
    return np.mean(errors <= tol)


def spatial_copy(arm):
    """The planar arm as a 3-D chain of z hinges: the same motion, J with a zero third row."""
    L = arm.lengths
    joints = [ll.Hinge(offset=(0.0 if i == 0 else L[i - 1], 0, 0), axis=(0, 0, 1))
              for i in range(len(L))]
    return ll.Chain(joints, tip=(L[-1], 0, 0))


# --- SDLS ----------------------------------------------------------------------------------
def test_sdls_is_the_pseudo_inverse_step_for_a_small_step():
    """Far from singular and asked for little, no clamp acts: ΔΦ = J⁺ Δe."""
    rng = np.random.default_rng(0)
    for shape, blocks in [((2, 6), (2,)), ((3, 7), (3,)), ((6, 7), (3, 3))]:
        J, de = rng.normal(size=shape), 1e-4 * rng.normal(size=shape[0])
        np.testing.assert_allclose(step_sdls(J, de, blocks=blocks), np.linalg.pinv(J) @ de,
                                   rtol=1e-9, atol=1e-15)


def test_sdls_bounds_every_joint_step_by_gamma_max():
    rng = np.random.default_rng(1)
    for _ in range(50):
        J = rng.normal(size=(3, 7)) * rng.uniform(1e-6, 1.0, size=(1, 7))
        dphi = step_sdls(J, 100.0 * rng.normal(size=3), blocks=(3,))
        assert np.abs(dphi).max() <= SDLS_MAX_ANGLE * (1 + 1e-12)
    # near a singularity, the pseudo-inverse step explodes while SDLS's stays bounded
    arm = ll.planar_arm([1.0, 1.0])
    J = arm.jacobian([0.3, 1e-6])
    de = np.array([-0.05, 0.05])
    assert np.abs(np.linalg.pinv(J) @ de).max() > 100
    assert np.abs(step_sdls(J, de, blocks=(2,))).max() <= SDLS_MAX_ANGLE


def test_sdls_handles_the_planar_two_row_jacobian():
    """The planar arm's 2-row J and the same arm's 3-row J (zero z row) describe one motion:
    SDLS must take the same step from both. (Reading the 2-row J in blocks of 3, as code
    written for 3-D end effectors does, is refused.)"""
    arm = ll.planar_arm([0.5, 0.4, 0.3, 0.2])
    spatial = spatial_copy(arm)
    rng = np.random.default_rng(2)
    for phi in arm.sample_phi(rng, 10):
        J2, J3 = arm.jacobian(phi), spatial.jacobian(phi)
        np.testing.assert_allclose(J3[:2], J2, atol=1e-12)
        de = rng.normal(size=2)
        np.testing.assert_allclose(step_sdls(J2, de, blocks=(2,)),
                                   step_sdls(J3, np.append(de, 0.0), blocks=(3,)), atol=1e-12)
    with pytest.raises(ValueError, match="blocks"):
        step_sdls(J2, de, blocks=(3,))


def test_block_norms_sum_each_end_effectors_norm():
    A = np.arange(12.0).reshape(6, 2)
    expected = [np.linalg.norm(A[:3, j]) + np.linalg.norm(A[3:, j]) for j in range(2)]
    np.testing.assert_allclose(block_norms(A, (3, 3)), expected)
    np.testing.assert_allclose(block_norms(A, (6,)), np.linalg.norm(A, axis=0))


def test_sdls_batches_take_each_goals_own_step():
    rng = np.random.default_rng(3)
    J, de = rng.normal(size=(5, 6, 7)), rng.normal(size=(5, 6))
    batch = step_sdls(J, de, blocks=(3, 3))
    for b in range(5):
        np.testing.assert_allclose(batch[b], step_sdls(J[b], de[b], blocks=(3, 3)), atol=1e-14)


@pytest.mark.parametrize(("name", "rate"), [("planar-6", 0.99), ("planar-2", 0.9),
                                            ("spatial-7", 0.95)])
def test_sdls_reaches_reachable_goals(name, rate):
    chain = CHAINS[name]()
    goals = reachable_goals(chain, 200, seed=4)
    rs = ll.solve_ik_batch(chain, goals, method="sdls", restarts=0)
    assert measured_success(chain, rs, goals) >= rate
    rs = ll.solve_ik_batch(chain, goals, method="sdls")
    assert measured_success(chain, rs, goals) >= 0.99


def test_sdls_joint_steps_are_bounded_in_a_solve():
    chain = CHAINS["spatial-7"]()
    goals = reachable_goals(chain, 50, seed=5)
    for r in ll.solve_ik_batch(chain, goals, method="sdls", restarts=0):
        assert np.abs(np.diff(r.phis, axis=0)).max(initial=0.0) <= SDLS_MAX_ANGLE + 1e-12


def test_sdls_reaches_full_poses():
    arm = ll.robots.ur5()
    T = ll.goal_frame([0.4, 0.2, 0.3], rpy=[np.pi, 0.0, 0.0])
    r = ll.solve_ik(arm, T, method="sdls")
    assert r.status == "converged" and r.error < 1e-6 and r.angle_error < 1e-6


# --- FABRIK --------------------------------------------------------------------------------
def reference_fabrik(points, lengths, goal):
    """One FABRIK iteration on positions, as Aristidou & Lasenby's algorithm 1 states it."""
    p = [np.array(q, dtype=float) for q in points]
    base = p[0].copy()
    p[-1] = np.array(goal, dtype=float)
    for i in range(len(lengths) - 1, -1, -1):  # backward
        r = np.linalg.norm(p[i + 1] - p[i])
        lam = lengths[i] / r
        p[i] = (1 - lam) * p[i + 1] + lam * p[i]
    p[0] = base
    for i in range(len(lengths)):  # forward
        r = np.linalg.norm(p[i + 1] - p[i])
        lam = lengths[i] / r
        p[i + 1] = (1 - lam) * p[i] + lam * p[i + 1]
    return np.array(p)


def test_fabrik_pass_matches_the_published_algorithm():
    arm = ll.planar_arm([0.3, 0.25, 0.2, 0.15, 0.1])
    rng = np.random.default_rng(6)
    for phi, goal in zip(arm.sample_phi(rng, 10), rng.uniform(-0.8, 0.8, size=(10, 2)),
                         strict=True):
        new = fabrik_pass(arm, phi, goal, beta=1.0)
        expected = reference_fabrik(arm.joint_positions(phi), arm.lengths, goal)
        np.testing.assert_allclose(arm.joint_positions(new), expected, atol=1e-12)
        # batched, the same
        np.testing.assert_allclose(fabrik_pass(arm, phi[None], goal[None], 1.0)[0], new,
                                   atol=1e-15)


@pytest.mark.parametrize(("name", "rate"), [("planar-6", 0.99), ("planar-2", 0.85)])
def test_fabrik_reaches_reachable_goals(name, rate):
    """On the 2-link arm FABRIK converges only linearly for goals near full stretch or near
    the base (|g| close to 2 or 0): some of those use up max_iter from the zero pose."""
    arm = CHAINS[name]()
    goals = reachable_goals(arm, 200, seed=7)
    rs = ll.solve_ik_batch(arm, goals, method="fabrik", restarts=0)
    plain = measured_success(arm, rs, goals)
    assert plain >= rate
    rs = ll.solve_ik_batch(arm, goals, method="fabrik")
    assert measured_success(arm, rs, goals) >= max(plain, rate)


def test_fabrik_history_is_like_every_other_method():
    arm = ll.planar_arm([1.0, 0.7, 0.4])
    goal = np.array([0.9, 0.8])
    r = ll.solve_ik(arm, goal, phi0=[0.2, 0.9, 0.1], method="fabrik", beta=0.5)
    assert r.status == "converged" and r.method == "fabrik"
    assert r.phis.shape == (r.iterations + 1, 3) and r.errors.shape == (r.iterations + 1,)
    np.testing.assert_allclose(r.phis[0], [0.2, 0.9, 0.1])
    for phi, err in zip(r.phis, r.errors, strict=True):
        assert err == pytest.approx(np.linalg.norm(goal - arm.end_effector(phi)))
    assert r.error == pytest.approx(r.errors.min())


def test_fabrik_honours_joint_limits_at_every_step():
    arm = ll.planar_arm([1 / 6] * 6, limits=(-1.2, 1.2))
    goals = reachable_goals(arm, 100, seed=8)  # reachable within the limits
    rs = ll.solve_ik_batch(arm, goals, method="fabrik")
    for r in rs:
        assert all(arm.within_limits(p, atol=0.0) for p in r.phis)
    assert measured_success(arm, rs, goals) >= 0.9
    # a pass's clamped angles are what its positions show: FK of the angles
    phi = arm.sample_phi(np.random.default_rng(9))
    new = fabrik_pass(arm, phi, np.array([-0.2, 0.1]), 1.0)
    assert arm.within_limits(new, atol=0.0)


@pytest.mark.parametrize("method", ["sdls", "fabrik"])
@pytest.mark.parametrize("goal", [[3.0, 0.0], [0.0, -2.5], [1e6, 0.0]])
def test_unreachable_goals_end_stretched_toward_them(method, goal):
    arm = ll.planar_arm([1.0, 1.0])
    r = ll.solve_ik(arm, goal, phi0=[0.3, 0.3], method=method)
    assert r.status == "unreachable" and np.all(np.isfinite(r.phis))
    assert np.linalg.norm(goal) - 2.0 <= r.error <= (np.linalg.norm(goal) - 2.0) * 1.01


def test_fabrik_refuses_what_it_cannot_move():
    with pytest.raises(ValueError, match=r"fabrik.*planar"):
        ll.solve_ik(ll.robots.panda(), [0.3, 0.2, 0.5], method="fabrik")
    with pytest.raises(ValueError, match=r"fabrik.*planar"):
        ll.solve_ik(spatial_copy(ll.planar_arm([1.0, 1.0])), [1.0, 1.0, 0.0], method="fabrik")
    with pytest.raises(ValueError, match=r"fabrik.*positions"):
        ll.solve_ik(ll.planar_arm([1.0, 1.0]), ll.goal_frame([1.0, 1.0, 0.0]),
                    method="fabrik")
    with pytest.raises(ValueError, match="method"):
        ll.solve_ik(ll.planar_arm([1.0, 1.0]), [1.0, 1.0], method="FABRIK")

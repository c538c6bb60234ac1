"""The full pose, the lecture's 6-DOF e: goal frames, the log map, end frames, and full-pose IK.

Rotations are built here independently of the library (elementwise R_x, R_y, R_z; the
cos/sin/aaᵀ form of Rodrigues; QR for a random rotation), and every success is measured by
forward kinematics, not by the solver's flag.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture_lib as ll

PI = np.pi


# --- rotations, built without the library --------------------------------------------------
def Rx(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Ry(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def Rz(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def axis_angle_matrix(axis, angle):
    """R = cos θ I + sin θ [a]ₓ + (1 − cos θ) a aᵀ."""
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    cross = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.cos(angle) * np.eye(3) + np.sin(angle) * cross + (1 - np.cos(angle)) * np.outer(a, a)


def random_rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    return Q if np.linalg.det(Q) > 0 else -Q


def angle_between(Ra, Rb):
    """The angle of the turn Ra Rbᵀ, robust at 0 and π."""
    M = Ra @ Rb.T
    w = 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    return float(np.arctan2(np.linalg.norm(w), 0.5 * (np.trace(M) - 1.0)))


def unit(rng):
    a = rng.normal(size=3)
    return a / np.linalg.norm(a)


# --- goal frames -----------------------------------------------------------------------------
def test_goal_frame_from_rpy_is_yaw_pitch_roll_about_world_axes(rng):
    for _ in range(50):
        p, (roll, pitch, yaw) = rng.normal(size=3), rng.uniform(-PI, PI, size=3)
        T = ll.goal_frame(p, rpy=[roll, pitch, yaw])
        assert T.shape == (4, 4)
        np.testing.assert_allclose(T[:3, :3], Rz(yaw) @ Ry(pitch) @ Rx(roll), atol=1e-14)
        np.testing.assert_allclose(T[:3, 3], p, atol=0)
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
        np.testing.assert_allclose(ll.rpy_rotation([roll, pitch, yaw]), T[:3, :3], atol=0)


def test_goal_frame_rpy_agrees_with_scipy(rng):
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    for rpy in rng.uniform(-PI, PI, size=(20, 3)):
        expected = Rotation.from_euler("xyz", rpy).as_matrix()  # extrinsic x, then y, then z
        np.testing.assert_allclose(ll.goal_frame([0, 0, 0], rpy=rpy)[:3, :3], expected,
                                   atol=1e-14)


def test_goal_frame_from_axis_angle_and_from_a_rotation(rng):
    for _ in range(50):
        p, axis, angle = rng.normal(size=3), rng.normal(size=3) * 5, rng.uniform(-4, 4)
        T = ll.goal_frame(p, axis_angle=(axis, angle))
        np.testing.assert_allclose(T[:3, :3], axis_angle_matrix(axis, angle), atol=1e-14)
        np.testing.assert_allclose(T[:3, 3], p, atol=0)
        R = random_rotation(rng)
        np.testing.assert_allclose(ll.goal_frame(p, rotation=R)[:3, :3], R, atol=1e-14)
        np.testing.assert_allclose(ll.goal_frame(p, axis_angle=[list(axis), angle])[:3, :3],
                                   T[:3, :3], atol=0)
    np.testing.assert_array_equal(ll.goal_frame([1, 2, 3]), ll.translation([1, 2, 3]))


def test_goal_frame_rotation_is_made_exactly_orthonormal(rng):
    R = random_rotation(rng) + 1e-8 * rng.normal(size=(3, 3))
    T = ll.goal_frame([0, 0, 0], rotation=R)
    np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-15)
    np.testing.assert_allclose(T[:3, :3], R, atol=1e-7)


@pytest.mark.parametrize("kwargs, error, words", [
    ({"rpy": [0, 0, 0], "rotation": np.eye(3)}, ValueError, "at most one"),
    ({"rpy": [0, 0, 0], "axis_angle": ((0, 0, 1), 1.0)}, ValueError, "at most one"),
    ({"rpy": [0, 0]}, ValueError, "rpy"),
    ({"rpy": [0, np.nan, 0]}, ValueError, "rpy"),
    ({"rpy": "xyz"}, TypeError, "rpy"),
    ({"axis_angle": (0, 0, 1)}, TypeError, "axis_angle"),
    ({"axis_angle": 1.0}, TypeError, "axis_angle"),
    ({"axis_angle": ((0, 0, 0), 1.0)}, ValueError, "axis"),
    ({"axis_angle": ((0, 0, 1), np.inf)}, ValueError, "angle"),
    ({"axis_angle": ((0, 0, 1), 1j)}, TypeError, "angle"),
    ({"rotation": np.ones((3, 3))}, ValueError, "rotation"),
    ({"rotation": -np.eye(3)}, ValueError, "rotation"),
    ({"rotation": np.eye(4)}, ValueError, "rotation"),
    ({"rotation": np.eye(3) * 1j}, TypeError, "rotation"),
])
def test_goal_frame_rejects_bad_orientations_naming_them(kwargs, error, words):
    with pytest.raises(error) as info:
        ll.goal_frame([0.1, 0.2, 0.3], **kwargs)
    assert words in str(info.value)


@pytest.mark.parametrize("position", [[0, 0], [0, 0, np.inf], "abc", [1, 2, 10**400]])
def test_goal_frame_rejects_a_bad_position(position):
    with pytest.raises((ValueError, TypeError), match="position"):
        ll.goal_frame(position)


# --- the log and exp maps --------------------------------------------------------------------
ANGLES = [0.0, 1e-300, 1e-15, 1e-10, 1e-8, 1e-6, 1e-4, 0.1, 1.0, PI / 2 - 1e-9, PI / 2,
          PI / 2 + 1e-9, 2.0, 3.0, PI - 1e-4, PI - 1e-6, PI - 1e-9]


@pytest.mark.parametrize("angle", ANGLES)
def test_rotation_vector_inverts_rodrigues_at_every_angle(angle, rng):
    for _ in range(50):
        a = unit(rng)
        v = angle * a
        R = axis_angle_matrix(a, angle)
        np.testing.assert_allclose(ll.rotation_from_vector(v), R, rtol=0, atol=1e-15)
        w = ll.rotation_vector(R)
        assert w.shape == (3,)
        np.testing.assert_allclose(w, v, rtol=0, atol=1e-14)
        np.testing.assert_allclose(ll.rotation_from_vector(w), R, rtol=0, atol=1e-15)


def test_rotation_vector_at_a_half_turn_has_the_right_axis_either_sign(rng):
    for _ in range(200):
        a = unit(rng)
        R = axis_angle_matrix(a, PI)
        w = ll.rotation_vector(R)
        assert np.linalg.norm(w) == pytest.approx(PI, abs=1e-14)
        assert min(np.abs(w - PI * a).max(), np.abs(w + PI * a).max()) < 1e-14
        np.testing.assert_allclose(ll.rotation_from_vector(w), R, rtol=0, atol=1e-14)
    for axis in np.eye(3):  # the coordinate axes, where two diagonal entries tie
        np.testing.assert_allclose(np.abs(ll.rotation_vector(axis_angle_matrix(axis, PI))),
                                   PI * axis, atol=1e-15)


def test_rotation_vector_of_random_rotations_round_trips(rng):
    Rs = np.array([random_rotation(rng) for _ in range(500)])
    ws = ll.rotation_vector(Rs)  # a batch
    assert ws.shape == (500, 3)
    assert np.all(np.linalg.norm(ws, axis=1) <= PI + 1e-12)
    for R, w in zip(Rs, ws, strict=True):
        np.testing.assert_allclose(ll.rotation_vector(R), w, rtol=0, atol=1e-15)
        np.testing.assert_allclose(ll.rotation_from_vector(w), R, rtol=0, atol=1e-14)
        assert np.linalg.norm(w) == pytest.approx(angle_between(R, np.eye(3)), abs=1e-14)
    nested = ll.rotation_vector(Rs.reshape(5, 100, 3, 3))
    np.testing.assert_allclose(nested, ws.reshape(5, 100, 3), atol=0)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3))
def test_exp_then_log_is_the_identity_inside_the_ball_of_radius_pi(v):
    v = np.array(v)
    theta = np.linalg.norm(v)
    R = ll.rotation_from_vector(v)
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)
    w = ll.rotation_vector(R)
    np.testing.assert_allclose(ll.rotation_from_vector(w), R, atol=1e-13)
    if theta < PI - 1e-6:
        np.testing.assert_allclose(w, v, atol=1e-12)
    else:  # the same turn, the angle brought into [0, π]
        assert np.linalg.norm(w) <= PI + 1e-12


@pytest.mark.parametrize("R, error", [
    (np.eye(2), ValueError), (np.eye(4), ValueError), (np.zeros(3), ValueError),
    ("abc", TypeError), (np.eye(3) * 1j, TypeError), (np.full((3, 3), np.nan), ValueError),
    ([[1, 0, 0], [0, 1, 0], [0, 0, 10**400]], ValueError),
])
def test_rotation_vector_rejects_what_is_not_a_3x3_array(R, error):
    with pytest.raises(error, match="R"):
        ll.rotation_vector(R)


@pytest.mark.parametrize("v, error", [
    ([0, 0], ValueError), ([0, 0, np.inf], ValueError), ([1j, 0, 0], TypeError),
    ("abc", TypeError)])
def test_rotation_from_vector_rejects_bad_vectors(v, error):
    with pytest.raises(error, match="v"):
        ll.rotation_from_vector(v)


# --- end frames --------------------------------------------------------------------------------
@pytest.mark.parametrize("make", [ll.robots.puma560, ll.robots.stanford, ll.robots.panda,
                                  lambda: ll.planar_arm([1.0, 0.5, 0.25])])
def test_end_frame_shapes_for_one_pose_and_batches(make, rng):
    chain = make()
    phis = chain.sample_phi(rng, 7)
    assert chain.end_frame(phis[0]).shape == (4, 4)
    assert chain.end_frame(list(phis[0])).shape == (4, 4)
    frames = chain.end_frame(phis)
    assert frames.shape == (7, 4, 4)
    for phi, T in zip(phis, frames, strict=True):
        np.testing.assert_allclose(chain.end_frame(phi), T, rtol=0, atol=1e-14)
        np.testing.assert_allclose(T[: chain.e_size, 3], chain.end_effector(phi), atol=1e-14)
        np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-13)
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
    assert chain.end_frame(phis[:1]).shape == (1, 4, 4)
    with pytest.raises(ValueError, match="phi"):
        chain.end_frame(phis[0][:-1])
    with pytest.raises(ValueError, match="phi"):
        chain.end_frame(np.zeros((2, 3, chain.dof)))


def test_planar_end_frame_turns_about_z_by_the_sum_of_the_angles(rng):
    arm = ll.planar_arm([1.0, 0.5, 0.25])
    for phi in rng.uniform(-PI, PI, size=(20, 3)):
        T = arm.end_frame(phi)
        np.testing.assert_allclose(T[:3, :3], Rz(phi.sum()), atol=1e-14)
        J = arm.jacobian(phi, orientation=True)
        assert J.shape == (3, 3)
        np.testing.assert_array_equal(J[2], [1.0, 1.0, 1.0])
        np.testing.assert_allclose(J[:2], arm.jacobian(phi), atol=0)


# --- full-pose IK ----------------------------------------------------------------------------
def pose_goals(chain, n, seed):
    return chain.end_frame(chain.sample_phi(np.random.default_rng(seed), n))


def check_history(chain, r, T):
    """errors[k] and angle_errors[k] recomputed from phis[k] with an independent log."""
    assert r.angle_errors is not None and r.angle_error is not None
    assert r.angle_errors.shape == r.errors.shape == (len(r.phis),)
    n = chain.e_size
    for phi, err, angle in zip(r.phis, r.errors, r.angle_errors, strict=True):
        F = chain.end_frame(phi)
        assert err == pytest.approx(np.linalg.norm(T[:n, 3] - F[:n, 3]), abs=1e-12)
        assert angle == pytest.approx(angle_between(T[:3, :3], F[:3, :3]), abs=1e-9)
    F = chain.end_frame(r.phi)
    assert r.error == pytest.approx(np.linalg.norm(T[:n, 3] - F[:n, 3]), abs=1e-12)
    assert r.angle_error == pytest.approx(angle_between(T[:3, :3], F[:3, :3]), abs=1e-9)
    np.testing.assert_allclose(r.e, F[:n, 3], atol=1e-12)
    assert r.goal.shape == (4, 4)
    assert chain.within_limits(r.phis)


def test_angle_errors_are_the_log_of_rg_re_transpose_along_the_whole_history():
    chain = ll.robots.ur5()
    for T in pose_goals(chain, 10, seed=1):
        r = ll.solve_ik(chain, T)
        check_history(chain, r, T)
        assert r.converged == (r.error <= 1e-6 and r.angle_error <= 1e-6)
    rs = ll.solve_ik_batch(chain, pose_goals(chain, 10, seed=1))
    for r, T in zip(rs, pose_goals(chain, 10, seed=1), strict=True):
        check_history(chain, r, T)
    assert rs.angle_error.shape == (10,)
    np.testing.assert_array_equal(rs.angle_error, [r.angle_error for r in rs])


def test_angle_error_is_measured_r_g_r_e_transposed_not_r_e_transposed_r_g():
    """The turn still to make, in world axes: log(R_g R_eᵀ); its angle equals that of
    R_eᵀ R_g, but its axis does not: the step must follow the world-frame rows a'ᵢ."""
    chain = ll.robots.puma560()
    phi = np.array([0.3, 0.2, -0.5, 0.4, 0.6, -0.2])
    T = ll.goal_frame(chain.end_effector(phi),
                      rotation=chain.end_frame(phi)[:3, :3] @ Rx(0.3) @ Rz(0.2))
    r = ll.solve_ik(chain, T, phi0=phi, restarts=0, max_iter=1)
    expected = angle_between(T[:3, :3], chain.end_frame(phi)[:3, :3])
    assert r.angle_errors[0] == pytest.approx(expected, abs=1e-12)
    # one DLS step from phi moves the frame toward the goal about the world axis
    assert r.angle_errors[1] < r.angle_errors[0]


@pytest.mark.parametrize("method, make, max_iter, rate", [
    ("inverse", ll.robots.puma560, 200, 0.9),  # a joint pinned at a limit: clamped only
    # square: 6 joints, 6-DOF e
    ("inverse", ll.robots.ur5, 200, 0.9),
    ("pinv", ll.robots.puma560, 200, 0.9),
    ("pinv", ll.robots.panda, 200, 0.9),
    ("dls", ll.robots.panda, 200, 0.99),
    ("dls", ll.robots.stanford, 200, 0.99),
    ("transpose", ll.robots.iiwa14, 2000, 0.5),  # slow but steady
])
def test_every_jacobian_method_accepts_frames_near_the_goal(method, make, max_iter, rate):
    """From a start near the answer (phi* + a small turn) each method's plain loop reaches the
    full pose, measured by FK."""
    chain = make()
    rng = np.random.default_rng(2)
    targets = chain.sample_phi(rng, 40)
    frames = chain.end_frame(targets)
    starts = chain.clamp(targets + rng.normal(scale=0.1, size=targets.shape))
    rs = ll.solve_ik_batch(chain, frames, phi0=starts, method=method, max_iter=max_iter,
                           restarts=0)
    F = chain.end_frame(rs.phi)
    pos = np.linalg.norm(F[:, :3, 3] - frames[:, :3, 3], axis=1)
    ang = np.array([angle_between(G[:3, :3], E[:3, :3])
                    for G, E in zip(frames, F, strict=True)])
    reached = (pos <= 1e-6) & (ang <= 1e-6)
    assert reached.mean() >= rate, f"{method}: {reached.mean():.0%}"
    np.testing.assert_array_equal(rs.converged, reached)
    assert chain.within_limits(rs.phi)
    assert set(rs.status) <= set(ll.ik.STATUSES)
    r = ll.solve_ik(chain, frames[0], phi0=starts[0], method=method, max_iter=max_iter,
                    restarts=0)
    check_history(chain, r, frames[0])
    assert (r.status, r.iterations) == (rs.status[0], rs.iterations[0])


def test_ccd_refuses_a_frame_with_a_clear_error():
    chain = ll.robots.ur5()
    T = pose_goals(chain, 2, seed=3)
    for solve, goal in ((ll.solve_ik, T[0]), (ll.solve_ik_batch, T)):
        with pytest.raises(ValueError, match="ccd") as info:
            solve(chain, goal, method="ccd")
        assert "method" in str(info.value)
    assert ll.solve_ik(chain, T[0][:3, 3], method="ccd").angle_error is None  # positions: fine


@pytest.mark.parametrize("chain, goal", [
    (ll.robots.panda(), ll.goal_frame([0.3, 0.2, 0.5])),  # 7 joints, 6-DOF e
    (ll.robots.cobra600(), ll.goal_frame([0.3, 0.2, 0.2])),  # 4 joints, 6-DOF e
    (ll.robots.puma560(), [0.3, 0.2, 0.5]),  # 6 joints, 3-DOF e
])
def test_inverse_needs_a_square_jacobian(chain, goal):
    with pytest.raises(ValueError, match="square"):
        ll.solve_ik(chain, goal, method="inverse")


def test_a_planar_arms_pose_is_x_y_and_the_angle_about_z(rng):
    arm = ll.planar_arm([1.0, 0.8, 0.5])
    for _ in range(30):
        target = rng.uniform(-2.5, 2.5, size=3)
        x, y, _ = arm.end_frame(target)[:3, 3]
        angle = target.sum()
        T = ll.goal_frame([x, y, 0.0], axis_angle=((0, 0, 1), angle))
        r = ll.solve_ik(arm, T)
        assert r.converged
        np.testing.assert_allclose(arm.end_effector(r.phi), [x, y], atol=1e-6)
        turn = np.angle(np.exp(1j * (r.phi.sum() - angle)))  # wrapped to (−π, π]
        assert abs(turn) <= 1e-6
        assert r.angle_error <= 1e-6
        check_history(arm, r, T)
    with pytest.raises(ValueError, match="plane"):
        ll.solve_ik(arm, ll.goal_frame([1.0, 0.5, 0.2]))
    with pytest.raises(ValueError, match="plane"):
        ll.solve_ik(arm, ll.goal_frame([1.0, 0.5, 0.0], rpy=[0.3, 0.0, 0.0]))


def test_a_two_link_arm_cannot_choose_its_pose_but_ends_with_a_status():
    arm = ll.planar_arm([1.0, 1.0])
    T = ll.goal_frame([1.0, 1.0, 0.0], axis_angle=((0, 0, 1), 3.0))  # 3 DOFs, 2 joints
    r = ll.solve_ik(arm, T)
    assert not r.converged and r.status in ll.ik.STATUSES
    assert np.all(np.isfinite(r.phis)) and np.all(np.isfinite(r.angle_errors))


@pytest.mark.parametrize("make", [ll.robots.puma560, ll.robots.iiwa14, ll.robots.stanford])
def test_solve_ik_and_solve_ik_batch_agree_on_frames(make):
    chain = make()
    frames = pose_goals(chain, 12, seed=4)
    rs = ll.solve_ik_batch(chain, frames)
    for b, T in enumerate(frames):
        r = ll.solve_ik(chain, T)
        assert (r.status, r.restarts) == (rs.status[b], rs.restarts[b])
        # a stall decided by a round-off tie may come one step apart per descent (see below)
        assert abs(r.iterations - rs.iterations[b]) <= r.restarts
        np.testing.assert_allclose(r.phi, rs.phi[b], rtol=0, atol=1e-9)
        assert r.angle_error == pytest.approx(rs.angle_error[b], abs=1e-12)
        np.testing.assert_allclose(rs.goals[b], T, rtol=0, atol=1e-12)  # as given
        np.testing.assert_allclose(rs[b].goal, r.goal, rtol=0, atol=1e-12)
        if r.iterations == rs.iterations[b]:
            np.testing.assert_allclose(r.angle_errors, rs[b].angle_errors, rtol=0, atol=1e-9)
            np.testing.assert_allclose(r.phis, rs[b].phis, rtol=0, atol=1e-9)


def test_solve_ik_and_solve_ik_batch_count_the_same_iterations_on_a_plateau():
    chain = ll.robots.puma560()
    T = pose_goals(chain, 12, seed=4)[10]
    assert ll.solve_ik(chain, T).iterations == ll.solve_ik_batch(chain, T[None]).iterations[0]


def test_position_only_and_full_pose_solutions_differ_in_orientation():
    chain = ll.robots.panda()
    frames = pose_goals(chain, 40, seed=5)
    full = ll.solve_ik_batch(chain, frames)
    position = ll.solve_ik_batch(chain, frames[:, :3, 3])
    assert full.converged.mean() >= 0.95 and position.converged.mean() >= 0.95
    both = full.converged & position.converged
    F_full, F_pos = chain.end_frame(full.phi), chain.end_frame(position.phi)
    np.testing.assert_allclose(F_full[both, :3, 3], frames[both, :3, 3], atol=1e-6)
    np.testing.assert_allclose(F_pos[both, :3, 3], frames[both, :3, 3], atol=1e-6)
    full_angles = [angle_between(G[:3, :3], F[:3, :3])
                   for G, F in zip(frames[both], F_full[both], strict=True)]
    pos_angles = [angle_between(G[:3, :3], F[:3, :3])
                  for G, F in zip(frames[both], F_pos[both], strict=True)]
    assert max(full_angles) <= 1e-6
    assert np.median(pos_angles) > 0.1  # the position-only answer ignores the orientation
    assert position.angle_error is None and position[0].angle_errors is None


def test_angle_tol_stops_the_orientation_separately_from_tol():
    chain = ll.robots.iiwa14()
    frames = pose_goals(chain, 30, seed=6)
    loose = ll.solve_ik_batch(chain, frames, angle_tol=0.05, restarts=0)
    tight = ll.solve_ik_batch(chain, frames, angle_tol=1e-9, restarts=0)
    done = loose.converged & tight.converged
    assert done.mean() > 0.8
    assert np.all(loose.error[done] <= 1e-6) and np.all(loose.angle_error[done] <= 0.05)
    assert np.all(tight.angle_error[done] <= 1e-9)
    assert np.all(loose.iterations[done] <= tight.iterations[done])
    assert np.any(loose.angle_error[done] > 1e-6)  # the loose run stopped earlier
    for bad in (0.0, -1.0, np.nan, "1e-6", 1j):
        with pytest.raises((ValueError, TypeError), match="angle_tol"):
            ll.solve_ik(chain, frames[0], angle_tol=bad)


@pytest.mark.parametrize("goal, words", [
    (np.ones((4, 4)), "goal"),  # last row not [0, 0, 0, 1]
    (np.diag([2.0, 1.0, 1.0, 1.0]), "rotation"),  # not orthonormal
    (np.diag([-1.0, 1.0, 1.0, 1.0]), "rotation"),  # a reflection
    (np.eye(3), "goal"),
    (np.full((4, 4), np.nan), "goal"),
])
def test_bad_goal_frames_are_rejected_naming_the_goal(goal, words):
    with pytest.raises(ValueError, match=words):
        ll.solve_ik(ll.robots.ur5(), goal)


def test_bad_batch_frames_name_the_goal_that_is_wrong():
    frames = pose_goals(ll.robots.ur5(), 3, seed=7)
    frames[2, :3, :3] *= 2.0
    with pytest.raises(ValueError, match=r"goals\[2\]"):
        ll.solve_ik_batch(ll.robots.ur5(), frames)

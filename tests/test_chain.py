"""Forward kinematics and the geometric Jacobian, checked against independent computations."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lecture_lib as ll


@st.composite
def chains_and_poses(draw):
    """Random chains of 2 to 8 joints: random offsets, random unit axes, hinges and sliders."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    M = draw(st.integers(2, 8))
    joints = []
    for _ in range(M):
        kind = ll.Hinge if rng.random() < 0.7 else ll.Slider
        joints.append(kind(offset=rng.normal(size=3), axis=rng.normal(size=3)))
    chain = ll.Chain(joints, tip=rng.normal(size=3))
    return chain, rng.uniform(-np.pi, np.pi, size=M)


@settings(max_examples=200, deadline=None)
@given(chains_and_poses())
def test_geometric_jacobian_matches_finite_differences(case):
    chain, phi = case
    J = chain.jacobian(phi)
    J_num = chain.numerical_jacobian(phi)
    assert J.shape == (3, chain.dof)
    scale = max(1.0, np.abs(J).max())
    np.testing.assert_allclose(J, J_num, rtol=0, atol=1e-6 * scale)


@settings(max_examples=100, deadline=None)
@given(chains_and_poses())
def test_world_matrices_are_rigid(case):
    chain, phi = case
    W = chain.world_matrices(phi)
    assert W.shape == (chain.dof, 4, 4)
    R = W[:, :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    np.testing.assert_allclose(W[:, 3], np.broadcast_to([0, 0, 0, 1], (chain.dof, 4)))


@settings(max_examples=100, deadline=None)
@given(chains_and_poses())
def test_world_matrices_are_the_product_of_local_matrices(case):
    chain, phi = case
    W = np.eye(4)
    for i, (joint, L) in enumerate(zip(chain.joints, chain.local_matrices(phi), strict=True)):
        if isinstance(joint, ll.Hinge):
            expected = ll.translation(joint.offset) @ ll.rotation(joint.axis, phi[i])
        else:
            expected = ll.translation(np.add(joint.offset, phi[i] * np.array(joint.axis)))
        np.testing.assert_allclose(L, expected, atol=1e-12)
        W = W @ L
        np.testing.assert_allclose(chain.world_matrices(phi)[i], W, atol=1e-12)
    np.testing.assert_allclose(chain.end_effector(phi), ll.transform_point(W, chain.tip),
                               atol=1e-12)


def test_jacobian_columns_follow_the_lecture_formula(rng):
    chain = ll.Chain([ll.Hinge(axis=rng.normal(size=3)),
                      ll.Hinge(offset=rng.normal(size=3), axis=rng.normal(size=3)),
                      ll.Slider(offset=rng.normal(size=3), axis=rng.normal(size=3))],
                     tip=(0.3, 0.1, 0.0))
    phi = rng.normal(size=3)
    W = chain.world_matrices(phi)
    e = chain.end_effector(phi)
    J = chain.jacobian(phi)
    parent = np.eye(4)
    for i, joint in enumerate(chain.joints):
        a_world = ll.transform_direction(parent, joint.axis)  # a'_i = W_parent a_i (w = 0)
        r_world = ll.transform_point(parent, joint.offset)  # r'_i = W_parent r_i (w = 1)
        col = np.cross(a_world, e - r_world) if isinstance(joint, ll.Hinge) else a_world
        np.testing.assert_allclose(J[:, i], col, atol=1e-12)
        np.testing.assert_allclose(chain.joint_positions(phi)[i], r_world, atol=1e-12)
        np.testing.assert_allclose(chain.joint_axes(phi)[i], a_world, atol=1e-12)
        parent = W[i]


@pytest.mark.parametrize("seed", range(5))
def test_hinge_chains_keep_their_link_lengths(seed):
    rng = np.random.default_rng(seed)
    M = 6
    chain = ll.Chain([ll.Hinge(offset=rng.normal(size=3), axis=rng.normal(size=3))
                      for _ in range(M)], tip=rng.normal(size=3))
    lengths = [np.linalg.norm(np.diff(chain.joint_positions(p), axis=0), axis=1)
               for p in chain.sample_phi(rng, 20)]
    np.testing.assert_allclose(lengths, np.broadcast_to(lengths[0], (20, M)), atol=1e-12)
    expected = np.linalg.norm([j.offset for j in chain.joints[1:]] + [chain.tip], axis=1)
    np.testing.assert_allclose(lengths[0], expected, atol=1e-12)


@given(l1=st.floats(0.1, 3), l2=st.floats(0.1, 3), p1=st.floats(-7, 7), p2=st.floats(-7, 7))
def test_planar_arm_matches_the_lecture_closed_form(l1, l2, p1, p2):
    arm = ll.planar_arm([l1, l2])
    e = [l1 * np.cos(p1) + l2 * np.cos(p1 + p2), l1 * np.sin(p1) + l2 * np.sin(p1 + p2)]
    J = [[-l1 * np.sin(p1) - l2 * np.sin(p1 + p2), -l2 * np.sin(p1 + p2)],
         [l1 * np.cos(p1) + l2 * np.cos(p1 + p2), l2 * np.cos(p1 + p2)]]
    np.testing.assert_allclose(arm.end_effector([p1, p2]), e, atol=1e-12)
    np.testing.assert_allclose(arm.jacobian([p1, p2]), J, atol=1e-12)
    assert arm.joint_positions([p1, p2]).shape == (3, 2)


def test_planar_arm_jacobian_matches_finite_differences_for_many_links(rng):
    arm = ll.planar_arm(rng.uniform(0.2, 1.0, size=6))
    for phi in arm.sample_phi(rng, 10):
        np.testing.assert_allclose(arm.jacobian(phi), arm.numerical_jacobian(phi), atol=1e-8)
        assert arm.jacobian(phi).shape == (2, 6)


def test_design_example_chain():
    chain = ll.Chain([ll.Hinge(offset=(0, 0, 0), axis=(0, 0, 1)),
                      ll.Hinge(offset=(1, 0, 0), axis=(0, 1, 0), limits=(-2.0, 2.0)),
                      ll.Slider(offset=(1, 0, 0), axis=(1, 0, 0))],
                     tip=(0.5, 0, 0))
    phi = np.zeros(3)
    assert chain.dof == 3
    assert chain.local_matrices(phi).shape == (3, 4, 4)
    np.testing.assert_allclose(chain.end_effector(phi), [2.5, 0, 0])
    np.testing.assert_allclose(chain.joint_positions(phi), [[0, 0, 0], [1, 0, 0], [2, 0, 0],
                                                            [2.5, 0, 0]])
    np.testing.assert_allclose(chain.jacobian(phi), [[0, 0, 1], [2.5, 0, 0], [0, -1.5, 0]])
    np.testing.assert_allclose(chain.lower, [-np.inf, -2.0, -np.inf])


def test_axes_are_normalised_and_joints_are_immutable():
    h = ll.Hinge(axis=(0, 0, 2))
    assert h.axis == (0.0, 0.0, 1.0)
    with pytest.raises(AttributeError):
        h.axis = (1, 0, 0)


def test_sample_phi_respects_limits(rng):
    arm = ll.planar_arm([1, 1, 1], limits=[(-1, 1), (0, 2), (-0.5, -0.1)])
    phis = arm.sample_phi(rng, 500)
    assert phis.shape == (500, 3)
    assert all(arm.within_limits(p) for p in phis)


def test_planar_closed_form_matches_the_generic_chain(rng):
    arm = ll.planar_arm(rng.uniform(0.2, 1.5, size=5))
    generic = ll.Chain(arm.joints, tip=arm.tip)
    for phi in arm.sample_phi(rng, 20):
        np.testing.assert_allclose(arm.joint_positions(phi), generic.joint_positions(phi)[:, :2],
                                   atol=1e-12)
        np.testing.assert_allclose(arm.jacobian(phi), generic.jacobian(phi)[:2], atol=1e-12)
        np.testing.assert_allclose(arm.joint_axes(phi), generic.joint_axes(phi), atol=1e-12)
        W = arm.world_matrices(phi)
        np.testing.assert_allclose(ll.transform_point(W[-1], arm.tip)[:2], arm.end_effector(phi),
                                   atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(chains_and_poses())
def test_kinematics_is_the_lecture_world_matrix_construction(case):
    """r'ᵢ = W_parent·rᵢ (w = 1), a'ᵢ = W_parent·aᵢ (w = 0), e = W_M·tip, for one pose."""
    chain, phi = case
    W = chain.world_matrices(phi)
    parents = np.concatenate([np.eye(4)[None], W[:-1]])
    k = chain.kinematics(phi)
    for i, joint in enumerate(chain.joints):
        np.testing.assert_allclose(k.pivots[i], ll.transform_point(parents[i], joint.offset),
                                   atol=1e-12)
        np.testing.assert_allclose(k.axes[i], ll.transform_direction(parents[i], joint.axis),
                                   atol=1e-12)
    np.testing.assert_allclose(k.e, ll.transform_point(W[-1], chain.tip), atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(chains_and_poses(), st.integers(1, 5))
def test_batched_kinematics_agree_with_one_pose_at_a_time(case, B):
    chain, phi = case
    phis = phi + np.random.default_rng(B).normal(size=(B, chain.dof))
    e, J = chain.fk_and_jacobian(phis)
    assert e.shape == (B, 3) and J.shape == (B, 3, chain.dof)
    for b in range(B):
        e1, J1 = chain.fk_and_jacobian(phis[b])
        np.testing.assert_allclose(e[b], e1, atol=1e-12)
        np.testing.assert_allclose(J[b], J1, atol=1e-12)
        np.testing.assert_allclose(chain.joint_positions(phis)[b], chain.joint_positions(phis[b]),
                                   atol=1e-12)


def test_planar_arm_batches_follow_its_closed_form():
    arm = ll.planar_arm([1.0, 0.5, 0.25])
    phis = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(6, 3))
    theta = np.cumsum(phis, axis=1)
    expected = np.stack([(arm.lengths * np.cos(theta)).sum(1),
                         (arm.lengths * np.sin(theta)).sum(1)], axis=1)
    np.testing.assert_allclose(arm.end_effector(phis), expected, atol=1e-12)
    assert arm.jacobian(phis).shape == (6, 2, 3)
    assert arm.joint_positions(phis).shape == (6, 4, 2)


@pytest.mark.parametrize(("lengths", "inner", "outer"), [
    ([1.0, 1.0], 0.0, 2.0), ([1.0, 0.5], 0.5, 1.5), ([3.0, 1.0, 1.0], 1.0, 5.0)])
def test_shell_bounds_every_pose_and_is_attained(lengths, inner, outer):
    arm = ll.planar_arm(lengths)
    assert arm.shell == pytest.approx((inner, outer))
    assert arm.reach == pytest.approx(outer)
    phis = arm.sample_phi(np.random.default_rng(1), 2000)
    dist = np.linalg.norm(arm.end_effector(phis), axis=1)
    assert dist.min() >= inner - 1e-12 and dist.max() <= outer + 1e-12
    folded = np.zeros(arm.dof)
    folded[1:] = np.pi  # every link after the first folded back
    assert np.linalg.norm(arm.end_effector(np.zeros(arm.dof))) == pytest.approx(outer)
    if len(lengths) == 2:
        assert np.linalg.norm(arm.end_effector(folded)) == pytest.approx(inner)


def test_slider_chains_have_no_inner_shell_and_read_only_structure():
    chain = ll.Chain([ll.Hinge(), ll.Slider(offset=(1, 0, 0), axis=(1, 0, 0), limits=(0, 0.5))],
                     tip=(0.2, 0, 0))
    assert chain.shell == (0.0, pytest.approx(1.7))
    assert chain.is_hinge.tolist() == [True, False]
    for arr in (chain.is_hinge, chain.lower, chain.upper, chain.segments, chain.tip):
        with pytest.raises(ValueError):
            arr[0] = 0

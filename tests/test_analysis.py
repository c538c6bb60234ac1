"""The figures' own math, checked against independent computations."""

import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import analysis


def spatial_chain():
    return ll.Chain([ll.Hinge(offset=(0, 0, 0), axis=(0, 0, 1)),
                     ll.Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
                     ll.Slider(offset=(1, 0, 0), axis=(1, 0, 0), limits=(-0.3, 0.3)),
                     ll.Hinge(offset=(0.8, 0, 0), axis=(1, 1, 0))], tip=(0.5, 0, 0.2))


@pytest.mark.parametrize("lengths", [[1.0, 1.0], [1.0, 0.8, 0.6], [0.5, 0.4, 0.3, 0.2]])
def test_manipulability_ellipse_is_the_quadratic_form(lengths, rng):
    arm = ll.planar_arm(lengths)
    for _ in range(5):
        phi = arm.sample_phi(rng)
        e, J = arm.end_effector(phi), arm.jacobian(phi)
        points = analysis.manipulability_ellipse(J, e, n=200)
        assert points.shape == (200, 2)
        np.testing.assert_allclose(points[0], points[-1], atol=1e-12)
        x = points - e
        # the boundary of {J u : |u| = 1}: (p - c)^T (J J^T)^-1 (p - c) = 1
        quad = np.einsum("ki,ij,kj->k", x, np.linalg.inv(J @ J.T), x)
        np.testing.assert_allclose(quad, 1.0, atol=1e-9)
        # and it reaches out along its longest axis
        assert np.max(np.linalg.norm(x, axis=1)) == pytest.approx(
            np.linalg.svd(J, compute_uv=False)[0], rel=1e-3)


def test_manipulability_ellipse_of_a_square_J_is_J_times_the_circle():
    J = np.array([[1.0, -0.5], [0.3, 2.0]])
    t = np.linspace(0.0, 2.0 * np.pi, 9)
    np.testing.assert_allclose(analysis.manipulability_ellipse(J, [1.0, 2.0], n=9),
                               np.array([1.0, 2.0]) + (J @ np.vstack([np.cos(t), np.sin(t)])).T)


@pytest.mark.parametrize("shape", [(2, 2), (2, 3), (3, 4), (3, 2), (6, 7)])
def test_ellipse_axes_are_the_singular_values_and_vectors(shape, rng):
    J = rng.normal(size=shape)
    axes = analysis.ellipse_axes(J)
    sigma = np.linalg.svd(J, compute_uv=False)
    assert axes.shape == (shape[0], min(shape))
    np.testing.assert_allclose(np.linalg.norm(axes, axis=0), sigma)
    # each axis is an image J v of a unit v: it lies on the ellipse, x^T (J J^T)^+ x = 1
    quad = np.einsum("ik,ij,jk->k", axes, np.linalg.pinv(J @ J.T), axes)
    np.testing.assert_allclose(quad[sigma > 1e-9], 1.0)
    # the axes are orthogonal
    gram = axes.T @ axes
    np.testing.assert_allclose(gram - np.diag(np.diag(gram)), 0.0, atol=1e-12)


def test_ellipse_axes_of_a_singular_J():
    arm = ll.planar_arm([1.0, 1.0])
    axes = analysis.ellipse_axes(arm.jacobian([0.4, 0.0]))  # stretched: rank 1
    assert np.linalg.norm(axes[:, 1]) < 1e-12
    assert analysis.smallest_singular_value(arm.jacobian([0.4, 0.0])) < 1e-12


@pytest.mark.parametrize("chain", [ll.planar_arm([1.0, 0.8, 0.6]), spatial_chain(),
                                   ll.robots.panda(limits=True)], ids=["planar", "slider", "panda"])
def test_reach_bounds_every_pose_and_base_is_fixed(chain, rng):
    """The figures frame a chain by its reach about its base: both must hold for every pose."""
    reach, base = chain.reach, chain.base[: chain.e_size]
    phis = chain.sample_phi(rng, 500)
    for phi in phis:
        points = chain.joint_positions(phi)
        np.testing.assert_allclose(points[0], base, atol=1e-12)
        assert np.linalg.norm(chain.end_effector(phi) - base) <= reach + 1e-12
    if all(isinstance(j, ll.Hinge) for j in chain.joints):  # hinges: the sum of the links
        lengths = np.linalg.norm(np.diff(chain.joint_positions(phis[0]), axis=0), axis=1)
        assert reach == pytest.approx(lengths.sum())


def test_reach_of_a_slider_is_at_the_end_of_its_travel():
    chain = ll.Chain([ll.Slider(offset=(0, 0, 0), axis=(1, 0, 0), limits=(-0.5, 2.0))],
                     tip=(1.0, 0, 0))
    assert chain.reach == pytest.approx(3.0)  # |1 + 2|
    free = ll.Chain([ll.Hinge(), ll.Slider(offset=(1, 0, 0), axis=(0, 1, 0))], tip=(0, 0, 0))
    assert free.reach == np.inf


def test_basin_labels_classes():
    labels = analysis.basin_labels(
        ["converged", "converged", "stalled", "singular", "max_iter", "unreachable"],
        [[0, -0.5], [0, 0.5], [0, 0], [0, 0], [0, 0], [0, 0]])
    np.testing.assert_array_equal(labels, [0, 1, 2, 3, 4, 5])
    for k, name in enumerate(analysis.BASIN_NAMES[2:], start=2):
        assert name == ["stalled", "singular", "max_iter", "unreachable"][k - 2]


def test_basin_labels_match_each_solve():
    arm = ll.planar_arm([1.0, 1.0])
    goal = np.array([1.2, 0.8])
    starts = np.array([[0.3, 0.4], [0.3, -0.4], [2.5, 2.8], [-1.0, 3.0]])
    rs = ll.solve_ik_batch(arm, np.tile(goal, (len(starts), 1)), phi0=starts)
    labels = analysis.basin_labels(rs.status, rs.phi)
    for label, start in zip(labels, starts, strict=True):
        r = ll.solve_ik(arm, goal, phi0=start)
        if r.status == "converged":  # elbow down: the elbow bends counterclockwise
            assert label == (1 if np.sin(r.phi[1]) > 0 else 0)
        else:
            assert analysis.BASIN_NAMES[label] == r.status


@pytest.mark.parametrize("t", [0.0, 0.7, 2.0, 5.5])
def test_path_derivatives_of_a_helix(t):
    def r(s):
        s = s[0]
        return np.array([np.cos(2 * s), np.sin(2 * s), 0.5 * s**2])

    v, a = analysis.path_derivatives(r, t)
    np.testing.assert_allclose(v, [-2 * np.sin(2 * t), 2 * np.cos(2 * t), t], atol=1e-8)
    np.testing.assert_allclose(a, [-4 * np.cos(2 * t), -4 * np.sin(2 * t), 1.0], atol=1e-5)

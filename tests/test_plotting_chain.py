"""The chain drawing functions: what each artist holds equals the kinematics it shows."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import analysis, plotting


def spatial_chain():
    return ll.Chain([ll.Hinge(offset=(0, 0, 0), axis=(0, 0, 1)),
                     ll.Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
                     ll.Slider(offset=(1, 0, 0), axis=(1, 0, 0), limits=(-0.3, 0.3)),
                     ll.Hinge(offset=(0.8, 0, 0), axis=(1, 1, 0))], tip=(0.5, 0, 0.2))


@pytest.fixture
def ax2d():
    fig, ax = plt.subplots()
    yield ax
    plt.close(fig)


@pytest.fixture
def ax3d():
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    yield ax
    plt.close(fig)


def line_points(line):
    """A Line2D's or a Line3D's vertices, shape (K, 2) or (K, 3)."""
    if hasattr(line, "get_data_3d"):
        return np.column_stack(line.get_data_3d())
    return np.column_stack(line.get_data())


def assert_chain_drawn(artists, points):
    np.testing.assert_allclose(line_points(artists["links"]), points, atol=1e-12)
    np.testing.assert_allclose(line_points(artists["joints"]), points[:-1], atol=1e-12)
    np.testing.assert_allclose(line_points(artists["base"]), points[:1], atol=1e-12)
    np.testing.assert_allclose(line_points(artists["tip"]), points[-1:], atol=1e-12)


@pytest.mark.parametrize("lengths", [[1.0], [1.0, 1.0], [1.0, 0.8, 0.6]])
def test_draw_and_update_chain_2d(ax2d, rng, lengths):
    arm = ll.planar_arm(lengths)
    phi = arm.sample_phi(rng)
    artists = plotting.draw_chain(ax2d, arm, phi)
    assert set(artists) == {"links", "joints", "base", "tip"}
    assert_chain_drawn(artists, arm.joint_positions(phi))
    for _ in range(3):
        phi = arm.sample_phi(rng)
        returned = plotting.update_chain(artists, arm, phi)
        assert_chain_drawn(artists, arm.joint_positions(phi))
        np.testing.assert_allclose(returned, arm.joint_positions(phi))
        np.testing.assert_allclose(line_points(artists["tip"])[0], arm.end_effector(phi),
                                   atol=1e-12)


def test_draw_chain_3d(ax3d, rng):
    chain = spatial_chain()
    phi = chain.sample_phi(rng)
    artists = plotting.draw_chain(ax3d, chain, phi)
    assert_chain_drawn(artists, chain.joint_positions(phi))
    phi = chain.sample_phi(rng)
    plotting.update_chain(artists, chain, phi)
    assert_chain_drawn(artists, chain.joint_positions(phi))
    np.testing.assert_allclose(line_points(artists["tip"])[0], chain.end_effector(phi),
                               atol=1e-12)


def test_planar_arm_on_3d_axes_lies_in_z0(ax3d):
    arm = ll.planar_arm([1.0, 1.0])
    artists = plotting.draw_chain(ax3d, arm, [0.3, 0.4])
    points = line_points(artists["links"])
    np.testing.assert_allclose(points[:, :2], arm.joint_positions([0.3, 0.4]))
    np.testing.assert_allclose(points[:, 2], 0.0)


def test_spatial_chain_on_2d_axes_is_seen_from_above(ax2d, rng):
    chain = spatial_chain()
    phi = chain.sample_phi(rng)
    artists = plotting.draw_chain(ax2d, chain, phi)
    np.testing.assert_allclose(line_points(artists["links"]), chain.joint_positions(phi)[:, :2])


def test_draw_chain_options(ax2d):
    arm = ll.planar_arm([1.0, 1.0])
    artists = plotting.draw_chain(ax2d, arm, [0.0, 0.0], base=False, tip=False, color="C5",
                                  alpha=0.4, label="start")
    assert set(artists) == {"links", "joints"}
    assert artists["links"].get_label() == "start"
    assert artists["links"].get_alpha() == pytest.approx(0.4)
    assert artists["links"].get_color() == "C5"  # a colour given is kept as given
    plotting.update_chain(artists, arm, [0.5, 0.5])  # works without base and tip
    np.testing.assert_allclose(line_points(artists["links"]), arm.joint_positions([0.5, 0.5]))


def test_frame_chain_fits_every_pose(ax2d, ax3d, rng):
    arm, chain = ll.planar_arm([1.0, 0.8, 0.6]), spatial_chain()
    plotting.frame_chain(ax2d, arm)
    plotting.frame_chain(ax3d, chain)
    for ax, c in [(ax2d, arm), (ax3d, chain)]:
        points = c.joint_positions(c.sample_phi(rng))
        lims = [ax.get_xlim(), ax.get_ylim()] + ([ax.get_zlim()] if c.e_size == 3 else [])
        for k, (lo, hi) in enumerate(lims):
            assert np.all((lo <= points[:, k]) & (points[:, k] <= hi))


@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_jacobian_columns_2d(ax2d, rng, scale):
    arm = ll.planar_arm([1.0, 1.0])
    phi = arm.sample_phi(rng)
    artists = plotting.draw_jacobian_columns(ax2d, arm, phi, scale=scale)
    quiver = artists["arrows"]
    e, J = arm.end_effector(phi), arm.jacobian(phi)
    np.testing.assert_allclose(quiver.get_offsets(), [e, e])
    np.testing.assert_allclose(np.vstack([quiver.U, quiver.V]), scale * J)
    assert [t.get_text() for t in artists["labels"]] == [
        r"$\partial e/\partial\phi_1$", r"$\partial e/\partial\phi_2$"]
    phi = arm.sample_phi(rng)
    returned = plotting.update_jacobian_columns(artists, arm, phi, scale=scale)
    e, J = arm.end_effector(phi), arm.jacobian(phi)
    np.testing.assert_allclose(returned, J)
    np.testing.assert_allclose(quiver.get_offsets(), [e, e])
    np.testing.assert_allclose(np.vstack([quiver.U, quiver.V]), scale * J)
    for text, column in zip(artists["labels"], J.T, strict=True):  # labels just past the heads
        direction = np.asarray(text.get_position()) - e
        assert np.dot(direction, column) > 0.99 * np.linalg.norm(direction) * np.linalg.norm(column)


def test_jacobian_columns_3d(ax3d, rng):
    chain = spatial_chain()
    phi = chain.sample_phi(rng)
    artists = plotting.draw_jacobian_columns(ax3d, chain, phi, labels=False)
    assert artists["labels"] == []
    for _ in range(2):
        e, J = chain.end_effector(phi), chain.jacobian(phi)
        assert len(artists["arrows"]) == chain.dof
        for line, column in zip(artists["arrows"], J.T, strict=True):
            points = line_points(line)
            np.testing.assert_allclose(points[0], e, atol=1e-12)
            np.testing.assert_allclose(points[1] - points[0], column, atol=1e-12)
        phi = chain.sample_phi(rng)
        plotting.update_jacobian_columns(artists, chain, phi)


def test_draw_vectors_3d_zero_vector(ax3d):
    artists = plotting.draw_vectors(ax3d, [[0, 0, 0]], [[0, 0, 0]])
    points = line_points(artists["arrows"][0])
    assert np.all(np.isfinite(points[[0, 1, 3, 4, 5]]))


def test_manipulability_ellipse(ax2d, rng):
    arm = ll.planar_arm([1.0, 1.0])
    phi = arm.sample_phi(rng)
    e, J = arm.end_effector(phi), arm.jacobian(phi)
    line = plotting.draw_manipulability(ax2d, J, e, n=50)
    t = np.linspace(0.0, 2.0 * np.pi, 50)
    np.testing.assert_allclose(line_points(line), e + (J @ np.vstack([np.cos(t), np.sin(t)])).T)
    # a stretched arm: J is singular and the ellipse flattens to a segment through e
    e, J = arm.end_effector([0.4, 0.0]), arm.jacobian([0.4, 0.0])
    points = plotting.update_manipulability(line, J, e)
    np.testing.assert_allclose(line_points(line), points)
    # both columns are perpendicular to e, so every point lies on one segment through e, ⟂ e
    np.testing.assert_allclose((points - e) @ e, 0.0, atol=1e-12)


def test_ellipse_points_for_more_joints_is_the_same_ellipse():
    arm = ll.planar_arm([1.0, 0.8, 0.6])
    J = arm.jacobian([0.3, 0.5, 0.7])
    points = analysis.manipulability_ellipse(J, [0.0, 0.0], n=400)
    # the boundary of {J u : |u| = 1} satisfies x^T (J J^T)^-1 x = 1
    quad = np.einsum("ki,ij,kj->k", points, np.linalg.inv(J @ J.T), points)
    np.testing.assert_allclose(quad, 1.0, atol=1e-10)


def test_ik_path_goal_and_errors(ax2d, rng):
    arm = ll.planar_arm([1.0, 0.8])
    r = ll.solve_ik(arm, [0.5, 1.2], phi0=[0.3, 0.3])
    path = np.array([arm.end_effector(p) for p in r.phis])
    line = plotting.draw_points(ax2d, path[:2], connect=True, marker=".")
    assert line.get_linestyle() == "-"
    plotting.update_points(line, path)
    np.testing.assert_allclose(line_points(line), path)
    goal = plotting.draw_goal_marker(ax2d, [0.5, 1.2])
    np.testing.assert_allclose(line_points(goal), [[0.5, 1.2]])
    assert goal.get_linestyle() == "None" and goal.get_marker() == "*"
    errors = plotting.draw_convergence(ax2d, r.errors[:1])
    plotting.update_convergence(errors, r.errors)
    np.testing.assert_allclose(line_points(errors["errors"]),
                               np.column_stack([np.arange(len(r.errors)), r.errors]))
    assert ax2d.get_yscale() == "log"


def test_points_and_paths_in_3d(ax3d):
    trail = plotting.draw_points(ax3d, [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]], connect=True)
    np.testing.assert_allclose(line_points(trail), [[0, 0, 0], [1, 2, 3]])
    plotting.update_points(trail, [0.5, 0.5, 0.5])
    np.testing.assert_allclose(line_points(trail), [[0.5, 0.5, 0.5]])
    planar = plotting.draw_points(ax3d, [[1.0, 2.0]])  # a planar point lies in z = 0
    np.testing.assert_allclose(line_points(planar), [[1.0, 2.0, 0.0]])


def test_workspace_circles(ax2d):
    arm = ll.planar_arm([1.0, 0.4])
    outer, inner = plotting.draw_workspace(ax2d, arm)
    np.testing.assert_allclose(np.linalg.norm(line_points(outer), axis=1), 1.4)
    np.testing.assert_allclose(np.linalg.norm(line_points(inner), axis=1), 0.6)
    assert len(plotting.draw_workspace(ax2d, ll.planar_arm([1.0, 1.0]))) == 1  # inner = 0


def test_shadow_lies_on_the_floor(ax3d, rng):
    chain = spatial_chain()
    plotting.frame_chain(ax3d, chain)
    floor = ax3d.get_zlim()[0]
    phi = chain.sample_phi(rng)
    line = plotting.draw_shadow(ax3d, chain, phi)
    for _ in range(2):
        points = line_points(line)
        np.testing.assert_allclose(points[:, :2], chain.joint_positions(phi)[:, :2])
        np.testing.assert_allclose(points[:, 2], floor)
        phi = chain.sample_phi(rng)
        plotting.update_shadow(line, chain, phi)

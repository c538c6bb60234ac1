"""The arm demos, driven like a student would: set controls, then read the figure."""

import re

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.colors import to_hex

import lecture_lib as ll
from lecture_lib import widgets


def line_points(line):
    if hasattr(line, "get_data_3d"):
        return np.column_stack(line.get_data_3d())
    return np.column_stack(line.get_data())


def readout_vector(demo, name):
    """The numbers printed after ``name = [`` in the readout."""
    match = re.search(re.escape(name) + r" = \[([^\]]*)\]", demo.readout.value)
    assert match, f"{name} not in readout: {demo.readout.value}"
    return np.array([float(x) for x in match.group(1).split(",")])


def spatial_chain():
    return ll.Chain([ll.Hinge(offset=(0, 0, 0), axis=(0, 0, 1)),
                     ll.Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
                     ll.Hinge(offset=(1, 0, 0), axis=(1, 0, 1)),
                     ll.Hinge(offset=(0.8, 0, 0), axis=(0, 1, 0))], tip=(0.5, 0, 0))


def joint_values(chain, rng):
    phi = np.round(chain.sample_phi(rng), 2)
    return phi, {f"phi{i + 1}": float(v) for i, v in enumerate(phi)}


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def assert_controls_in_range(demo):
    for name, control in demo.controls.items():
        if hasattr(control, "min"):
            assert control.min <= control.value <= control.max, name
        assert ll.widgets.css_class(name) in control._dom_classes


@pytest.mark.parametrize("chain", [ll.planar_arm([1.0, 0.8, 0.6]), spatial_chain()],
                         ids=["planar", "spatial"])
def test_fk_demo(chain, rng):
    demo = widgets.fk_demo(chain)
    assert_controls_in_range(demo)
    assert sorted(demo.controls) == [f"phi{i + 1}" for i in range(chain.dof)]
    for _ in range(3):
        phi, values = joint_values(chain, rng)
        demo.set(**values)
        np.testing.assert_allclose(line_points(demo.artists["chain"]["links"]),
                                   chain.joint_positions(phi), atol=1e-12)
        np.testing.assert_allclose(demo.state["e"], chain.end_effector(phi))
        np.testing.assert_allclose(readout_vector(demo, "e = f(Φ)"), chain.end_effector(phi),
                                   atol=5e-4)
        np.testing.assert_allclose(readout_vector(demo, "Φ"), phi, atol=5e-4)
        if chain.e_size == 3:  # the shadow follows, on the floor
            shadow = line_points(demo.artists["shadow"])
            np.testing.assert_allclose(shadow[:, :2], chain.joint_positions(phi)[:, :2])
            np.testing.assert_allclose(shadow[:, 2], demo.fig.axes[0].get_zlim()[0])


def test_fk_demo_default_is_planar_and_png():
    demo = widgets.fk_demo()
    assert demo.png()[:8] == b"\x89PNG\r\n\x1a\n"
    bundle, metadata = demo._repr_mimebundle_()
    assert bundle["text/plain"] == "<forward kinematics: phi1, phi2, phi3>"
    alt = metadata["image/png"]["alt"]
    assert alt.startswith("Interactive demo: forward kinematics. A 3-link planar arm")
    assert "<" not in alt
    assert "Now: Φ = [+0.400, +0.400, +0.400] → e = f(Φ) = [" in alt


@pytest.mark.parametrize("lengths", [[1.0, 1.0], [1.0, 0.8, 0.6]])
def test_jacobian_demo(lengths, rng):
    arm = ll.planar_arm(lengths)
    demo = widgets.jacobian_demo(arm, scale=0.5)
    assert_controls_in_range(demo)
    for _ in range(3):
        phi, values = joint_values(arm, rng)
        demo.set(**values)
        e, J = arm.end_effector(phi), arm.jacobian(phi)
        np.testing.assert_allclose(line_points(demo.artists["chain"]["links"]),
                                   arm.joint_positions(phi), atol=1e-12)
        quiver = demo.artists["columns"]["arrows"]
        np.testing.assert_allclose(quiver.get_offsets(), np.tile(e, (arm.dof, 1)))
        np.testing.assert_allclose(np.vstack([quiver.U, quiver.V]), 0.5 * J)
        np.testing.assert_allclose(demo.state["J"], J)
        ellipse = line_points(demo.artists["ellipse"])
        if arm.dof == 2:
            t = np.linspace(0.0, 2.0 * np.pi, len(ellipse))
            np.testing.assert_allclose(ellipse, e + 0.5 * (J @ [np.cos(t), np.sin(t)]).T)
            assert f"det J = {np.linalg.det(J):+.3f}" in demo.readout.value
        else:  # the same ellipse, traced by unit vectors in J's leading right singular plane
            x = (ellipse - e) / 0.5
            quad = np.einsum("ki,ij,kj->k", x, np.linalg.inv(J @ J.T), x)
            np.testing.assert_allclose(quad, 1.0, atol=1e-9)
        np.testing.assert_allclose(readout_vector(demo, "e"), e, atol=5e-4)


def test_jacobian_demo_flags_the_stretched_arm():
    demo = widgets.jacobian_demo()
    assert not demo.state["singular"]
    assert "J is invertible" in demo.readout.value
    demo.set(phi2=0.0)
    assert demo.state["singular"]
    assert abs(demo.state["det"]) < 1e-12
    assert "singular" in demo.readout.value
    ellipse = line_points(demo.artists["ellipse"]) - demo.state["e"]
    assert np.linalg.matrix_rank(ellipse, tol=1e-9) == 1  # flattened to a segment


METHODS = ["inverse", "dls", "pinv", "transpose", "ccd"]


@pytest.mark.parametrize("method", METHODS)
def test_ik_demo_path_is_the_solver_history(method):
    arm = ll.planar_arm([1.0, 0.8])
    phi0 = np.array([-0.3, 1.2])
    demo = widgets.ik_demo(arm, phi0=phi0, max_iter=60)
    assert_controls_in_range(demo)
    demo.set(goal_x=0.6, goal_y=1.3, beta=0.4, method=method)
    r = ll.solve_ik(arm, [0.6, 1.3], phi0=phi0, method=method, beta=0.4, tol=1e-6, max_iter=60,
                    restarts=0)
    step = demo.controls["step"]
    assert step.max == r.iterations and step.value == r.iterations  # follows the last step
    for k in sorted({0, 1, r.iterations // 2, r.iterations}):
        demo.set(step=k)
        path = np.array([arm.end_effector(p) for p in r.phis[: k + 1]])
        np.testing.assert_allclose(line_points(demo.artists["path"]), path, atol=1e-12)
        np.testing.assert_allclose(line_points(demo.artists["chain"]["links"]),
                                   arm.joint_positions(r.phis[k]), atol=1e-12)
        np.testing.assert_allclose(line_points(demo.artists["current"]),
                                   [[k, max(r.errors[k], 1e-16)]])
        assert demo.state["k"] == k
        assert f"iteration k = {k}:" in demo.readout.value
        np.testing.assert_allclose(readout_vector(demo, "e"), path[-1], atol=5e-4)
    np.testing.assert_allclose(line_points(demo.artists["errors"]),
                               np.column_stack([np.arange(r.iterations + 1),
                                                np.maximum(r.errors, 1e-16)]))
    np.testing.assert_allclose(line_points(demo.artists["goal"]), [[0.6, 1.3]])
    np.testing.assert_allclose(line_points(demo.artists["start"]["links"]),
                               arm.joint_positions(phi0))
    assert f"status = {r.status}, iterations = {r.iterations}" in demo.readout.value


def test_ik_demo_scrubber_position_is_kept_unless_at_the_end():
    demo = widgets.ik_demo()
    n = demo.controls["step"].max
    demo.set(step=2)
    demo.set(beta=1.0)  # fewer iterations: k stays at 2
    assert demo.state["k"] == 2 and demo.controls["step"].max == demo.state["result"].iterations
    demo.set(beta=0.2)  # more iterations
    assert demo.state["k"] == 2
    demo.set(step=demo.controls["step"].max)
    demo.set(beta=0.5)
    assert demo.state["k"] == demo.state["result"].iterations == n


def test_ik_demo_unreachable_goal_reports_status():
    demo = widgets.ik_demo(method="dls")
    demo.set(goal_x=2.0, goal_y=0.0)  # beyond the reach 1.8
    assert demo.state["result"].status == "unreachable"
    assert "status = unreachable" in demo.readout.value


def test_ik_demo_without_inverse_for_a_redundant_arm():
    demo = widgets.ik_demo(ll.planar_arm([1.0, 0.8, 0.6]), method="dls")
    assert "inverse" not in demo.controls["method"].options
    with pytest.raises(ValueError, match="method"):
        widgets.ik_demo(ll.planar_arm([1.0, 0.8, 0.6]), method="inverse")


def test_jacobian3d_demo(rng):
    chain = spatial_chain()
    demo = widgets.jacobian3d_demo(chain, axis_length=0.4, scale=0.5)
    assert_controls_in_range(demo)
    for _ in range(3):
        phi, values = joint_values(chain, rng)
        demo.set(**values)
        e, J = chain.end_effector(phi), chain.jacobian(phi)
        pivots = chain.joint_positions(phi)[:-1]
        np.testing.assert_allclose(line_points(demo.artists["chain"]["links"]),
                                   chain.joint_positions(phi), atol=1e-12)
        W = np.vstack([np.eye(4)[None], chain.world_matrices(phi)[:-1]])
        for i, (line, column) in enumerate(zip(demo.artists["columns"]["arrows"], J.T,
                                               strict=True)):
            points = line_points(line)
            np.testing.assert_allclose(points[0], e, atol=1e-12)
            np.testing.assert_allclose(points[1] - points[0], 0.5 * column, atol=1e-12)
            axis_line = line_points(demo.artists["axes"]["arrows"][i])
            a_world = ll.transform_direction(W[i], chain.joints[i].axis)  # a' = W_parent a
            # the axis is drawn centred on its pivot: the base's shows beside the first link
            np.testing.assert_allclose(0.5 * (axis_line[0] + axis_line[1]), pivots[i],
                                       atol=1e-12)
            np.testing.assert_allclose(axis_line[1] - axis_line[0], 0.4 * a_world, atol=1e-12)
        np.testing.assert_allclose(readout_vector(demo, "e"), e, atol=5e-4)


def test_jacobian3d_demo_default():
    demo = widgets.jacobian3d_demo()
    assert demo.fig.axes[0].name == "3d"
    assert len(demo.artists["columns"]["arrows"]) == 4


def test_jacobian3d_demo_tells_the_joints_apart_and_shows_the_base_axis():
    demo = widgets.jacobian3d_demo()
    axes, columns = demo.artists["axes"]["arrows"], demo.artists["columns"]["arrows"]
    colors = [to_hex(line.get_color()) for line in axes]
    assert colors == [to_hex(line.get_color()) for line in columns]  # paired by colour
    assert len(set(colors)) == 4 and set(colors) <= {c.lower() for c in ll.plotting.PALETTE}
    chain = demo.artists["chain"]
    assert to_hex(chain["links"].get_color()) not in colors  # none is the links' blue
    assert to_hex(chain["tip"].get_color()) not in colors    # nor the tip's vermillion
    # joint 1's axis lies along the first link (z, from the base up 0.5): it is drawn over
    # the link, thinner than it, and reaches below the base, where no link hides it
    base_axis = line_points(axes[0])[:2]
    assert axes[0].get_zorder() > chain["links"].get_zorder()
    assert axes[0].get_linewidth() < chain["links"].get_linewidth()
    assert base_axis[0, 2] < 0.0 < base_axis[1, 2]
    legend = demo.fig.axes[0].get_legend()
    assert min(text.get_fontsize() for text in legend.get_texts()) >= 10

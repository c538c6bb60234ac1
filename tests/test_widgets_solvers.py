"""The multi-method IK demo: after ``demo.set(goal_x=..., goal_y=...)`` every method's arm
sits at ``ll.solve_ik``'s answer and its curve holds that answer's errors."""

import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import plotting


@pytest.fixture(scope="module")
def demo():
    d = ll.widgets.ik_methods_demo()
    yield d
    import matplotlib.pyplot as plt

    plt.close(d.fig)


def test_sliders_have_css_classes_and_defaults_in_range(demo):
    for name, css in [("goal_x", "ik-goal-x"), ("goal_y", "ik-goal-y")]:
        s = demo.controls[name]
        assert css in s._dom_classes
        assert s.min <= s.value <= s.max


@pytest.mark.parametrize("goal", [(1.2, 1.0), (-0.7, 1.5), (0.3, -0.4), (2.5, 0.8), (0.0, -2.2)])
def test_each_method_draws_solve_ik_arm_and_errors(demo, goal):
    demo.set(goal_x=goal[0], goal_y=goal[1])
    arm = ll.planar_arm([1.0, 0.8, 0.6])
    phi0 = np.full(3, 0.4)
    assert list(demo.artists["arms"]) == ["transpose", "pinv", "dls", "ccd"]
    np.testing.assert_allclose(np.column_stack(demo.artists["goal"].get_data()), [goal])
    for method, artists in demo.artists["arms"].items():
        r = ll.solve_ik(arm, goal, phi0=phi0, method=method, restarts=0)
        drawn = np.column_stack(artists["links"].get_data())
        np.testing.assert_allclose(drawn, arm.joint_positions(r.phi), atol=1e-12)
        x, y = demo.artists["curves"][method].get_data()
        np.testing.assert_array_equal(y, r.errors)
        np.testing.assert_array_equal(x, np.arange(r.iterations + 1))
        assert demo.state["results"][method].status == r.status
        assert f"<b>{method}</b></td><td>{r.status}</td><td>{r.iterations}</td>" in \
            demo.readout.value
        assert artists["links"].get_color() == plotting.METHOD_COLORS[method]


def test_square_arm_includes_inverse_and_custom_methods():
    arm = ll.planar_arm([1.0, 1.0])
    d = ll.widgets.ik_methods_demo(arm, goal_x=1.0, goal_y=1.0)
    assert list(d.artists["arms"]) == ["inverse", "transpose", "pinv", "dls", "ccd"]
    d.set(goal_x=0.5, goal_y=1.2)
    r = ll.solve_ik(arm, [0.5, 1.2], phi0=[0.4, 0.4], method="inverse", restarts=0)
    np.testing.assert_allclose(np.column_stack(d.artists["arms"]["inverse"]["links"].get_data()),
                               arm.joint_positions(r.phi))
    d2 = ll.widgets.ik_methods_demo(arm, methods=["dls"])
    assert list(d2.artists["curves"]) == ["dls", "tol"]


def test_rejects_a_spatial_chain():
    chain = ll.Chain([ll.Hinge(), ll.Hinge(offset=(1, 0, 0), axis=(0, 1, 0))], tip=(1, 0, 0))
    with pytest.raises(ValueError, match="planar"):
        ll.widgets.ik_methods_demo(chain)


def test_png_renders(demo):
    assert demo.png()[:8] == b"\x89PNG\r\n\x1a\n"


def test_update_moves_artists_and_adds_none(demo):
    before = [list(ax.get_children()) for ax in demo.fig.axes]
    link = demo.artists["arms"]["dls"]["links"]
    demo.set(goal_x=-1.0, goal_y=0.5)
    demo.set(goal_y=1.5)
    assert [list(ax.get_children()) for ax in demo.fig.axes] == before
    assert demo.artists["arms"]["dls"]["links"] is link
    np.testing.assert_allclose(demo.state["goal"], [-1.0, 1.5])

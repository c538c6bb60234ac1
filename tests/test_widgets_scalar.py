"""The scalar demos, driven like a student would: move a control, read the figure."""

import re

import matplotlib.pyplot as plt
import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import widgets


def numbers(html):
    """Every number in a readout, in order."""
    return [float(s) for s in re.findall(r"-?\d+\.\d+(?:e[+-]\d+)?", html)]


@pytest.fixture
def secant():
    demo = widgets.secant_demo()
    yield demo
    plt.close(demo.fig)


@pytest.mark.parametrize("x, dx", [(1.0, 1.0), (0.5, 0.1), (-0.8, 0.01), (1.5, 1.5)])
def test_secant_demo_draws_the_two_points_and_the_tangent(secant, x, dx):
    secant.set(x=x, dx=dx)
    x, dx = secant.controls["x"].value, secant.controls["dx"].value
    np.testing.assert_allclose(secant.artists["secant"].get_xydata(),
                               [[x, x**2], [x + dx, (x + dx) ** 2]])
    (xa, ya), (xb, yb) = secant.artists["tangent"].get_xydata()
    assert (yb - ya) / (xb - xa) == pytest.approx(2 * x)
    quotient = ((x + dx) ** 2 - x**2) / dx
    assert secant.state["quotient"] == pytest.approx(quotient)
    assert secant.state["error"] == pytest.approx(dx)  # (x + Δx)² : 2x + Δx
    assert numbers(secant.readout.value) == pytest.approx(
        [round(dx, 3), round(quotient, 4), round(2 * x, 4), round(dx, 4)], abs=1e-4)


def test_secant_demo_defaults_lie_in_the_slider_ranges():
    with pytest.raises(ValueError, match="must lie in"):
        widgets.secant_demo(dx=0.0)


def test_secant_demo_without_an_exact_derivative_uses_a_numerical_one():
    demo = widgets.secant_demo(f=np.sin, x=0.5, dx=0.2)
    assert demo.state["exact"] == pytest.approx(np.cos(0.5), abs=1e-9)
    assert "numerical" in demo.readout.value
    plt.close(demo.fig)


def cube(x):
    return x**3 - 2.0 * x + 2.0


def cube_slope(x):
    return 3.0 * x**2 - 2.0


@pytest.fixture
def descent():
    demo = widgets.descent_demo()
    yield demo
    plt.close(demo.fig)


@pytest.mark.parametrize("x0, goal, beta", [(2.0, 0.0, 1.0), (0.0, 0.0, 1.0), (-1.0, 3.0, 0.5),
                                            (1.2, 5.0, 0.8)])
def test_descent_demo_path_is_gradient_descent(descent, x0, goal, beta):
    descent.set(x0=x0, goal=goal, beta=beta)
    r = ll.gradient_descent(cube, x0, goal, cube_slope, beta, max_iter=50)
    np.testing.assert_array_equal(descent.artists["points"].get_xdata(), r.xs)
    np.testing.assert_array_equal(descent.artists["points"].get_ydata(), r.fs)
    assert len(descent.artists["tangents"].get_segments()) == r.iterations
    assert list(descent.artists["goal"].get_ydata()) == [goal, goal]
    errors = descent.artists["errors"].get_ydata()
    np.testing.assert_allclose(errors, np.maximum(np.abs(goal - r.fs), 1e-17))
    assert f"status: <b>{r.status}</b> after {r.iterations} iterations" in descent.readout.value
    assert f"x = {r.x:.6f}" in descent.readout.value


def test_descent_demo_newton_two_cycle_is_stuck(descent):
    descent.set(x0=0.0, goal=0.0, beta=1.0)
    assert descent.state["result"].status == "stalled"
    np.testing.assert_array_equal(descent.artists["points"].get_xdata()[:4], [0, 1, 0, 1])
    descent.set(beta=0.5)  # safer steps break the cycle
    assert descent.state["result"].x == pytest.approx(-1.769292354, abs=1e-6)


@pytest.mark.parametrize("k", [0, 1, 2, 5])
def test_descent_demo_step_scrubber_shows_the_first_k_steps(descent, k):
    descent.set(x0=2.0, goal=0.0, beta=1.0, step=k)
    r = descent.state["result"]
    assert descent.state["k"] == k
    np.testing.assert_array_equal(descent.artists["points"].get_xdata(), r.xs[: k + 1])
    np.testing.assert_array_equal(descent.artists["points"].get_ydata(), r.fs[: k + 1])
    assert len(descent.artists["tangents"].get_segments()) == k
    assert descent.artists["current"].get_xydata().tolist() == [[r.xs[k], r.fs[k]]]
    assert len(descent.artists["errors"].get_xdata()) == k + 1
    assert list(descent.artists["error_now"].get_xdata()) == [k]
    assert f"step {k} of {r.iterations}: x<sub>{k}</sub> = {r.xs[k]:.6f}" in descent.readout.value


def test_descent_demo_step_beyond_the_end_shows_everything(descent):
    descent.set(step=50)
    r = descent.state["result"]
    assert descent.state["k"] == r.iterations < 50
    assert "ik-step" in descent.controls["step"]._dom_classes


def test_int_slider_checks_its_default():
    s = widgets.int_slider("step", 3, 0, 10)
    assert s.value == 3 and "ik-step" in s._dom_classes
    with pytest.raises(ValueError, match="must lie in"):
        widgets.int_slider("step", 11, 0, 10)


@pytest.fixture
def velocity():
    demo = widgets.velocity_demo()
    yield demo
    plt.close(demo.fig)


@pytest.mark.parametrize("t", [0.0, 1.0, 2.5, 4.0, 7.3, 12.5])
def test_velocity_demo_arrows_are_the_exact_derivatives(velocity, t):
    velocity.set(t=t)
    t = velocity.controls["t"].value
    r = np.array([np.cos(t / 2), np.sin(t)])
    v = np.array([-0.5 * np.sin(t / 2), np.cos(t)])
    a = np.array([-0.25 * np.cos(t / 2), -np.sin(t)])
    np.testing.assert_allclose(velocity.artists["point"].get_xydata(), [r], atol=1e-12)
    for name, exact in (("velocity", v), ("acceleration", a)):
        q = velocity.artists[name]["arrows"]
        np.testing.assert_allclose(q.get_offsets(), [r], atol=1e-12)
        np.testing.assert_allclose([q.U[0], q.V[0]], exact, atol=1e-6)
    np.testing.assert_allclose(velocity.state["v_exact"], v)
    assert numbers(velocity.readout.value)[:3] == pytest.approx([t, *np.round(r, 3)], abs=1e-3)


def test_velocity_demo_on_a_circle():
    def circle(t):
        return np.array([np.cos(t[0]), np.sin(t[0])])

    demo = widgets.velocity_demo(circle, t=1.0, t_range=(0.0, 6.0))
    q = demo.artists["acceleration"]["arrows"]
    np.testing.assert_allclose([q.U[0], q.V[0]], -circle([1.0]), atol=1e-6)  # a = -r
    assert "numerical − exact" not in demo.readout.value
    plt.close(demo.fig)


@pytest.mark.parametrize("dx", [1.0, 0.2, 0.01])
def test_secant_demo_extended_secant_passes_through_both_points(secant, dx):
    secant.set(x=0.5, dx=dx)
    dx = secant.controls["dx"].value
    (xa, ya), (xb, yb) = secant.artists["secant_line"].get_xydata()
    slope = (yb - ya) / (xb - xa)
    assert slope == pytest.approx(secant.state["quotient"])
    assert ya + slope * (0.5 - xa) == pytest.approx(0.25)
    assert ya + slope * (0.5 + dx - xa) == pytest.approx((0.5 + dx) ** 2)
    assert xa < 0.5 and xb > 0.5 + dx

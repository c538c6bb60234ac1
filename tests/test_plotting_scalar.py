"""The scalar-function drawings hold exactly the numbers they claim to show."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import lecture_lib as ll
from lecture_lib import plotting


@pytest.fixture
def ax():
    fig, ax = plt.subplots()
    yield ax
    plt.close(fig)


def cube(x):
    return x**3 - 2.0 * x + 2.0


def cube_slope(x):
    return 3.0 * x**2 - 2.0


def test_draw_function_samples_the_curve(ax):
    line = plotting.draw_function(ax, np.sin, -1.0, 2.0, n=50)
    xs, ys = line.get_data()
    np.testing.assert_allclose(xs, np.linspace(-1.0, 2.0, 50))
    np.testing.assert_allclose(ys, np.sin(xs))


@pytest.mark.parametrize("x, dx", [(1.0, 0.5), (-0.7, 1.3), (2.0, 1e-3), (0.3, -0.4)])
def test_secant_holds_the_two_points(ax, x, dx):
    line = plotting.draw_secant(ax, cube, x, dx)
    np.testing.assert_array_equal(line.get_xydata(), [[x, cube(x)], [x + dx, cube(x + dx)]])
    plotting.update_secant(line, cube, 0.2, 0.1)
    expected = [[0.2, cube(0.2)], [0.2 + 0.1, cube(0.2 + 0.1)]]
    np.testing.assert_array_equal(line.get_xydata(), expected)


def test_rise_run_legs_are_dx_and_df(ax):
    line = plotting.draw_rise_run(ax, cube, 1.0, 0.5)
    (x0, y0), (x1, y1), (x2, y2) = line.get_xydata()
    assert (x1 - x0, y1 - y0) == (0.5, 0.0)
    assert x2 == x1 and y2 - y1 == pytest.approx(cube(1.5) - cube(1.0))


@pytest.mark.parametrize("x", [-1.5, 0.0, 0.8, 2.2])
def test_tangent_has_slope_df_dx_and_touches_the_curve(ax, x):
    line = plotting.draw_tangent(ax, x, cube(x), cube_slope(x), half_width=0.7)
    (xa, ya), (xb, yb) = line.get_xydata()
    assert (ya - yb) / (xa - xb) == pytest.approx(cube_slope(x))
    assert (xa + xb) / 2 == pytest.approx(x)
    assert (ya + yb) / 2 == pytest.approx(cube(x))  # through (x, f(x))
    assert xb - xa == pytest.approx(1.4)


@pytest.mark.parametrize("method", ["forward", "central"])
def test_error_study_line_holds_the_study(ax, method):
    study = ll.finite_difference_error(np.sin, 1.0, np.cos(1.0), method=method)
    artists = plotting.draw_error_study(ax, study)
    keep = study.errors > 0
    np.testing.assert_array_equal(artists["line"].get_xdata(), study.hs[keep])
    np.testing.assert_array_equal(artists["line"].get_ydata(), study.errors[keep])
    assert artists["best"].get_xydata().tolist() == [[study.best_step(), study.errors.min()]]
    assert ax.get_xscale() == ax.get_yscale() == "log"


def test_error_study_leaves_out_exact_zeros(ax):
    # (x + h)² for h a power of two: the forward quotient at x = 1 is exact for some h
    study = ll.finite_difference_error(lambda x: x**2, 1.0, 2.0, hs=2.0 ** -np.arange(20, 60))
    assert np.any(study.errors == 0)
    line = plotting.draw_error_study(ax, study, mark_best=False)["line"]
    assert np.all(line.get_ydata() > 0)


def test_power_law_and_step_marks(ax):
    hs = np.logspace(-8, -1, 5)
    line = plotting.draw_power_law(ax, hs, 3.0, 2.0)
    np.testing.assert_allclose(line.get_ydata(), 3.0 * hs**2)
    lines = plotting.mark_steps(ax, {"√ε": 1.5e-8, "∛ε": 6e-6})
    assert [ln.get_xdata()[0] for ln in lines] == [1.5e-8, 6e-6]
    assert lines[0].get_label() == "√ε = 1.5e-08"


@pytest.mark.parametrize("x0, goal, beta", [(2.0, 0.0, 1.0), (0.0, 0.0, 1.0), (0.5, 3.0, 0.5)])
def test_descent_path_is_the_result(ax, x0, goal, beta):
    r = ll.gradient_descent(cube, x0, goal, cube_slope, beta, max_iter=30)
    artists = plotting.draw_descent_path(ax, r)
    np.testing.assert_array_equal(artists["points"].get_xdata(), r.xs)
    np.testing.assert_array_equal(artists["points"].get_ydata(), r.fs)
    segments = artists["tangents"].get_segments()
    assert len(segments) == r.iterations
    for i, seg in enumerate(segments):
        (xa, ya), (xb, yb) = seg
        assert (xa, ya) == (r.xs[i], r.fs[i])
        assert xb == r.xs[i + 1]
        assert (yb - ya) / (xb - xa) == pytest.approx(r.slopes[i])  # along the tangent
        assert yb == pytest.approx(r.fs[i] + beta * (goal - r.fs[i]))  # β of the way to g
    drops = artists["drops"].get_segments()
    for i, seg in enumerate(drops):
        assert seg[1].tolist() == [r.xs[i + 1], r.fs[i + 1]]


@pytest.mark.parametrize("k", [0, 1, 3, 1000])
def test_descent_path_shows_the_first_k_steps(ax, k):
    r = ll.gradient_descent(cube, 2.0, 0.0, cube_slope)
    artists = plotting.draw_descent_path(ax, r, k=k)
    shown = min(k, r.iterations)
    np.testing.assert_array_equal(artists["points"].get_xdata(), r.xs[: shown + 1])
    assert len(artists["tangents"].get_segments()) == shown
    assert artists["current"].get_xydata().tolist() == [[r.xs[shown], r.fs[shown]]]


def test_error_history_floors_exact_zeros(ax):
    line = plotting.draw_convergence(ax, [2.0, 0.5, 0.0], floor=1e-16)["errors"]
    assert line.get_xydata().tolist() == [[0, 2.0], [1, 0.5], [2, 1e-16]]
    assert ax.get_yscale() == "log"
    plotting.update_convergence({"errors": line}, [0.0, 3.0], floor=1e-16)
    assert line.get_xydata().tolist() == [[0, 1e-16], [1, 3.0]]


def test_arrows_hold_origins_and_vectors(ax):
    artists = plotting.draw_vectors(ax, [[0.0, 1.0], [2.0, 3.0]], [[0.5, -0.5], [1.0, 0.0]],
                                    colors="C0", label="v")
    q = artists["arrows"]
    np.testing.assert_array_equal(q.get_offsets(), [[0.0, 1.0], [2.0, 3.0]])
    np.testing.assert_array_equal(q.U, [0.5, 1.0])
    np.testing.assert_array_equal(q.V, [-0.5, 0.0])
    assert q.get_label() == "v"
    plotting.update_vectors(artists, [[1.0, 1.0], [0.0, 0.0]], [[0.0, 2.0], [3.0, 4.0]])
    np.testing.assert_array_equal(q.get_offsets(), [[1.0, 1.0], [0.0, 0.0]])
    np.testing.assert_array_equal(q.V, [2.0, 4.0])


def _inside_view(ax, xs, ys):
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return x0 <= np.min(xs) and np.max(xs) <= x1 and y0 <= np.min(ys) and np.max(ys) <= y1


def test_drawings_make_room_for_themselves():
    # alone on fresh axes, each drawing must lie inside the view
    r = ll.gradient_descent(cube, 2.0, 0.0, cube_slope)
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3)
    plotting.draw_convergence(ax1, [1.0, 1e-3, 1e-9])
    plotting.draw_descent_path(ax2, r)
    plotting.draw_vectors(ax3, [0.0, 0.0], [3.0, 4.0])
    assert _inside_view(ax1, [0, 2], [1e-9, 1.0])
    assert _inside_view(ax2, r.xs, r.fs)
    assert _inside_view(ax3, [0.0, 3.0], [0.0, 4.0])
    plt.close(fig)

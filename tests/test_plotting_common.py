"""Figures, still pictures and point sets: the pieces every subject's figures use."""

import base64

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

from lecture_lib import plotting


@pytest.fixture
def ax():
    fig, ax = plt.subplots()
    yield ax
    plt.close(fig)


def test_picture_is_a_png_with_a_fixed_text():
    fig, ax = plotting.new_figure(figsize=(3, 2))
    ax.plot([0, 1], [1, 0])
    bundle = plotting.picture(fig)._repr_mimebundle_()
    assert bundle["text/plain"] == "<Figure size 300x200 with 1 Axes>"
    assert base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")
    # a still is never pyplot's (no ipympl widget to close: no "No such comm" in the kernel)
    assert all(plt.figure(n) is not fig for n in plt.get_fignums())


def test_still_figures_have_an_agg_canvas_and_live_ones_the_backends(monkeypatch):
    monkeypatch.setattr(matplotlib, "get_backend", lambda: "agg")
    fig, axes = plotting.new_figure(1, 2, figsize=(4, 2), width_ratios=(2, 1))
    assert type(fig.canvas).__name__ == "FigureCanvasAgg" and len(axes) == 2
    widths = [ax.get_position().width for ax in axes]
    assert widths[0] > 1.5 * widths[1]  # width_ratios reached the grid, not the Figure
    live, _ = plotting.new_figure(live=True)  # the tests' backend is Agg: stays a still
    assert plotting.live_figure(live) is live and type(live.canvas).__name__ == "FigureCanvasAgg"


def test_points_are_dots_unless_connected(ax):
    dots = plotting.draw_points(ax, [[0.0, 1.0], [2.0, 3.0]], color="k")
    assert dots.get_linestyle() == "None" and dots.get_marker() == "o"
    np.testing.assert_array_equal(dots.get_xydata(), [[0.0, 1.0], [2.0, 3.0]])
    path = plotting.draw_points(ax, [[0.0, 0.0], [1.0, 1.0]], connect=True)
    assert path.get_linestyle() == "-" and path.get_marker() == "None"
    plotting.update_points(dots, [4.0, 5.0])  # one point
    np.testing.assert_array_equal(dots.get_xydata(), [[4.0, 5.0]])


def test_points_make_room_for_themselves(ax):
    plotting.draw_points(ax, [[-3.0, 7.0], [2.0, -1.0]])
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    assert x0 <= -3.0 and x1 >= 2.0 and y0 <= -1.0 and y1 >= 7.0

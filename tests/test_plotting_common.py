"""Figures, still pictures and point sets: the pieces every subject's figures use."""

import base64

import matplotlib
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


def test_picture_is_a_png_with_a_fixed_text_and_its_alt_text():
    fig, ax = plotting.new_figure(figsize=(3, 2))
    ax.plot([0, 1], [1, 0])
    bundle, metadata = plotting.picture(fig, alt="a falling line")._repr_mimebundle_()
    assert bundle["text/plain"] == "<Figure size 300x200 with 1 Axes>"
    png = base64.b64decode(bundle["image/png"])
    assert png.startswith(b"\x89PNG")
    assert int.from_bytes(png[16:20], "big") == 3 * plotting.STILL_DPI  # 150 dpi: 450 px
    assert metadata == {"image/png": {"alt": "a falling line"}}
    # a still is never pyplot's (no ipympl widget to close: no "No such comm" in the kernel)
    assert all(plt.figure(n) is not fig for n in plt.get_fignums())


@pytest.mark.parametrize("alt", ["", "   ", 3])
def test_an_alt_text_says_something(alt):
    fig, _ = plotting.new_figure(figsize=(3, 2))
    with pytest.raises(ValueError, match="alt must be a non-empty description"):
        plotting.picture(fig, alt=alt)
    with pytest.raises(ValueError, match="alt must be a non-empty description"):
        plotting.show(fig, alt)


def test_show_displays_the_picture_with_its_alt_text(monkeypatch):
    shown = []
    monkeypatch.setattr("IPython.display.display", shown.append)
    fig, _ = plotting.new_figure(figsize=(2, 2))
    plotting.show(fig, "an empty square")
    (pic,) = shown
    assert pic.alt == "an empty square" and pic.data.startswith(b"\x89PNG")


def test_the_course_style_makes_the_palette_the_colour_cycle():
    with matplotlib.rc_context():
        plotting.use_course_style()
        _, ax = plotting.new_figure()
        lines = [ax.plot([0, 1])[0] for _ in plotting.PALETTE]
        assert [line.get_color() for line in lines] == list(plotting.PALETTE)
    assert plotting.METHOD_COLORS["dls"] == plotting.PALETTE[0]  # not the rc's "C0"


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


def test_the_library_draws_in_the_palette_whatever_the_colour_cycle():
    # "C0" would be resolved against the rc's cycle when drawn: the library names its colours
    with matplotlib.rc_context({"axes.prop_cycle": matplotlib.rcParamsDefault["axes.prop_cycle"]}):
        fig, ax = plotting.new_figure()
        arm = ll.planar_arm([1.0, 1.0])
        chain = plotting.draw_chain(ax, arm, [0.3, 0.4])
        fig.canvas.draw()
        assert matplotlib.colors.to_hex(chain["links"].get_color()) == plotting.PALETTE[0].lower()
        assert matplotlib.colors.to_hex(chain["tip"].get_color()) == plotting.PALETTE[3].lower()

"""The pieces every demo is built from: sliders, the Demo object, still pictures."""

import base64

import ipywidgets
import numpy as np
import pytest

from lecture_lib import widgets


@pytest.mark.parametrize(("value", "lo", "hi"), [(0.6, -np.pi, np.pi), (-0.5, -3.0718, -0.0698),
                                                 (0.123, 0.0, 1.0), (2.0, -2.07, 2.07)])
def test_slider_ranges_and_values_lie_on_the_step_grid(value, lo, hi):
    s = widgets.slider("phi1", value, lo, hi)
    for x in (s.min, s.max, s.value):
        assert abs(x / s.step - round(x / s.step)) < 1e-9
    assert lo <= s.min <= s.value <= s.max <= hi
    assert abs(s.value - value) <= s.step / 2


def test_slider_refuses_a_default_outside_its_range():
    with pytest.raises(ValueError, match="phi1"):
        widgets.slider("phi1", 4.0, -np.pi, np.pi)


def test_css_classes_use_hyphens():
    assert widgets.css_class("goal_x") == "ik-goal-x"
    assert "ik-goal-x" in widgets.slider("goal_x", 0.0, -1.0, 1.0)._dom_classes


def make_demo():
    fig, ax = widgets.new_figure()
    (line,) = ax.plot([0, 1], [0, 0])
    readout = ipywidgets.HTML()

    def update(a):
        line.set_data([0, 1], [0, a])
        readout.value = f"a = {a:.2f}"
        return {"a": a}

    return widgets.Demo(fig, {"line": line}, {"a": widgets.slider("a", 0.5, 0.0, 1.0)},
                        readout, update, title="test")


def test_demo_follows_its_controls_and_shows_a_still_image():
    demo = make_demo()
    assert demo.state == {"a": 0.5}
    demo.set(a=0.8)
    assert demo.state == {"a": 0.8} and demo.readout.value == "a = 0.80"
    assert list(demo.artists["line"].get_ydata()) == [0, 0.8]
    bundle = demo._repr_mimebundle_()
    assert bundle["text/plain"] == "<test: a>"
    assert base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert "ik-readout" in demo.readout._dom_classes
    with pytest.raises(KeyError, match="b"):
        demo.set(b=1.0)


def test_picture_is_a_png_with_a_fixed_text():
    fig, ax = widgets.new_figure(figsize=(3, 2))
    ax.plot([0, 1], [1, 0])
    bundle = widgets.picture(fig)._repr_mimebundle_()
    assert bundle["text/plain"] == "<Figure size 300x200 with 1 Axes>"
    assert base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")

"""The pieces every demo is built from: sliders, the Demo object, still pictures."""

import base64

import numpy as np
import pytest

from lecture_lib import plotting, widgets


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
    fig, ax = plotting.new_figure()
    (line,) = ax.plot([0, 1], [0, 0])

    def update(a):
        line.set_data([0, 1], [0, a])
        return f"a = {a:.2f}", {"a": a}

    return widgets.Demo(fig, {"line": line}, {"a": widgets.slider("a", 0.5, 0.0, 1.0)},
                        update, title="test")


def test_demo_follows_its_controls_and_shows_a_still_image():
    demo = make_demo()
    assert demo.state == {"a": 0.5}
    demo.set(a=0.8)
    assert demo.state == {"a": 0.8} and demo.readout.value == "a = 0.80"
    assert list(demo.artists["line"].get_ydata()) == [0, 0.8]
    bundle, metadata = demo._repr_mimebundle_()
    assert bundle["text/plain"] == "<test: a>"
    # the still that stands for the demo says its state in words
    assert metadata == {"image/png": {"alt": "Interactive demo, test. a = 0.80"}}
    assert base64.b64decode(bundle["image/png"]).startswith(b"\x89PNG")
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert "ik-readout" in demo.readout._dom_classes
    with pytest.raises(KeyError, match="b"):
        demo.set(b=1.0)


def test_an_update_that_moves_a_control_is_not_reentered():
    # update keeps b = round(a, 1): setting b fires the observer while update runs
    fig, _ = plotting.new_figure()
    controls = {"a": widgets.slider("a", 0.5, 0.0, 1.0), "b": widgets.slider("b", 0.5, 0.0, 1.0)}
    calls, depth = [], [0]

    def update(a, b):
        depth[0] += 1
        assert depth[0] == 1, "update re-entered"
        calls.append((a, b))
        controls["b"].value = round(a, 1)
        depth[0] -= 1
        return f"{a} {b}", {"a": a, "b": b}

    demo = widgets.Demo(fig, {}, controls, update)
    assert calls == [(0.5, 0.5)]
    calls.clear()
    demo.set(a=0.83)
    assert calls == [(0.83, 0.5), (0.83, 0.8)]  # one more pass with the moved control
    assert demo.state == {"a": 0.83, "b": 0.8} and demo.readout.value == "0.83 0.8"
    calls.clear()
    controls["a"].value = 0.2  # as a student moves the slider
    assert calls == [(0.2, 0.8), (0.2, 0.2)]


def test_set_moves_several_controls_in_one_update():
    fig, _ = plotting.new_figure()
    calls = []

    def update(a, b):
        calls.append((a, b))
        return "", {}

    demo = widgets.Demo(fig, {}, {"a": widgets.slider("a", 0.5, 0.0, 1.0),
                                  "b": widgets.slider("b", 0.5, 0.0, 1.0)}, update)
    demo.set(a=0.1, b=0.9)
    assert calls == [(0.5, 0.5), (0.1, 0.9)]


def test_toggle_checks_its_default():
    t = widgets.toggle("method", ["dls", "pinv"], "pinv")
    assert t.value == "pinv" and "ik-method" in t._dom_classes
    with pytest.raises(ValueError, match="method"):
        widgets.toggle("method", ["dls", "pinv"], "ccd")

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
                        update, title="test", description="A line whose end the slider a raises.")


def test_demo_follows_its_controls_and_shows_a_still_image():
    demo = make_demo()
    assert demo.state == {"a": 0.5}
    demo.set(a=0.8)
    assert demo.state == {"a": 0.8} and demo.readout.value == "a = 0.80"
    assert list(demo.artists["line"].get_ydata()) == [0, 0.8]
    bundle, metadata = demo._repr_mimebundle_()
    assert bundle["text/plain"] == "<test: a>"
    # the still that stands for the demo says what it shows, then its state, in words
    shown = round(demo.fig.get_figwidth() * widgets.base.DEMO_SHOWN_DPI)  # its slide's size
    assert metadata == {"image/png": {"alt": "Interactive demo: test. A line whose end the "
                                             "slider a raises. Now: a = 0.80", "width": shown}}
    png = base64.b64decode(bundle["image/png"])
    assert png.startswith(b"\x89PNG")
    width = int.from_bytes(png[16:20], "big")  # the still is saved at DEMO_STILL_DPI
    assert width == round(demo.fig.get_figwidth() * widgets.base.DEMO_STILL_DPI)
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

    demo = widgets.Demo(fig, {}, controls, update, description="Nothing drawn.")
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
                                  "b": widgets.slider("b", 0.5, 0.0, 1.0)}, update,
                        description="Nothing drawn.")
    demo.set(a=0.1, b=0.9)
    assert calls == [(0.5, 0.5), (0.1, 0.9)]


def test_toggle_checks_its_default():
    t = widgets.toggle("method", ["dls", "pinv"], "pinv")
    assert t.value == "pinv" and "ik-method" in t._dom_classes
    with pytest.raises(ValueError, match="method"):
        widgets.toggle("method", ["dls", "pinv"], "ccd")


def readout_demo(html):
    fig, _ = plotting.new_figure()
    return widgets.Demo(fig, {}, {"a": widgets.slider("a", 0.5, 0.0, 1.0)},
                        lambda a: (html, {}), title="a readout",
                        description="Numbers only.")


def test_the_alt_text_reads_subscripts_superscripts_and_tables():
    html = ("step 8 of 8: x<sub>8</sub> = -1.77, f(x<sub>8</sub>) = 0.00, "
            "|g − f| = 9.4e-11, σ<sup>2</sup> + λ<sup>2</sup>"
            "<br>status: <b>converged</b> after 8 &amp; more"
            "<table><tr><th>method</th><th>iterations</th></tr>"
            "<tr><td style='color:#0072b2'><b>dls</b></td><td>4</td></tr>"
            "<tr><td>pinv</td><td>5</td></tr></table>"
            "<pre>J = [+1.000, +0.000]\n    [+0.000, +1.000]</pre>"
            "Δx = 1.000 &nbsp; error = 0.1"
            "<br><b aria-hidden='true' style='color:#e69f00'>■</b> elbow down")
    alt = readout_demo(html).alt_text()
    assert alt == ("Interactive demo: a readout. Numbers only. Now: step 8 of 8: x_8 = -1.77, "
                   "f(x_8) = 0.00, |g − f| = 9.4e-11, σ^2 + λ^2; status: converged after 8 "
                   "& more. method, iterations. dls, 4. pinv, 5. "
                   "J = [+1.000, +0.000]; [+0.000, +1.000]. Δx = 1.000, error = 0.1; "
                   "elbow down")
    assert "<" not in alt and "  " not in alt


@pytest.mark.parametrize("html, text", [
    ("a = 1", "a = 1"),
    ("<br>a = 1<br><br>", "a = 1"),  # no separator at either end, two are one
    ("status:<br>done", "status: done"),  # after a colon, no second mark
    ("<code>a</code><code>b</code>", "ab"),
    ("x<sub>10</sub><sup>2</sup>", "x_10^2"),
])
def test_readout_text(html, text):
    assert widgets.base.readout_text(html) == text


@pytest.mark.parametrize("field, value", [("description", ""), ("description", "  "),
                                          ("description", "a <b>bold</b> claim"),
                                          ("title", "")])
def test_a_demo_says_what_it_shows_in_words(field, value):
    fig, _ = plotting.new_figure()
    kwargs = {"title": "t", "description": "Words.", field: value}
    with pytest.raises(ValueError, match=field):
        widgets.Demo(fig, {}, {}, lambda: ("", {}), **kwargs)


def test_a_demo_needs_a_description():
    fig, _ = plotting.new_figure()
    with pytest.raises(TypeError, match="description"):
        widgets.Demo(fig, {}, {}, lambda: ("", {}), title="t")


def test_the_browsers_rounding_of_a_value_set_by_the_kernel_is_not_a_move():
    # the page sends back -0.85 as -0.8499999999999999: solving again for it would be a
    # second update per drag step (and an old value arriving late would step the goal back)
    demo = make_demo()
    calls = []
    update = demo.update
    demo.update = lambda **v: calls.append(v) or update(**v)
    demo.controls["a"].value = 0.8
    assert len(calls) == 1 and demo.state == {"a": 0.8}
    demo.controls["a"].value = float(np.nextafter(0.8, 1.0))  # the next float up
    assert len(calls) == 1
    demo.controls["a"].value = 0.81  # a real move
    assert len(calls) == 2 and demo.state == {"a": 0.81}

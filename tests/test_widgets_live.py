"""Live feel without a browser: blitted redraws, Play controls, GIF export, dragging the goal.

The blitting tests give a demo's figure a real ipympl canvas (the widget the browser shows)
with the front end simulated: a full draw first (what the browser asks for), then every
slider move must send a new image without a full draw, and that image must be the one a
full draw would give.
"""

import io

import ipywidgets
import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from PIL import Image

import lecture_lib as ll
from lecture_lib import widgets
from lecture_lib.widgets.live import Blitter, artists_in

# importing ipympl's backend makes it matplotlib's backend: demos built under it are live,
# as in a notebook with %matplotlib widget; the other test modules keep Agg
with matplotlib.rc_context():
    from ipympl.backend_nbagg import Canvas
matplotlib.use("Agg")


@pytest.fixture
def ipympl_backend():
    matplotlib.use("module://ipympl.backend_nbagg")
    yield
    matplotlib.use("Agg")


DEMOS = ["fk_demo", "jacobian_demo", "jacobian3d_demo", "ik_demo", "ik_methods_demo",
         "follow_demo", "secant_demo", "descent_demo", "velocity_demo", "dls_demo",
         "ccd_demo", "basins_demo"]
#: Every demo the package exports: the live ones above, and the still-canvas 3-D ones.
ALL_DEMOS = sorted(name for name in widgets.__all__ if name.endswith("_demo"))


def test_every_demo_is_listed():
    assert set(DEMOS) < set(ALL_DEMOS)
    assert set(ALL_DEMOS) - set(DEMOS) == {"pose_demo", "y_tree_demo", "nullspace_demo"}


@pytest.mark.parametrize("name", ALL_DEMOS)
def test_every_demo_says_what_its_still_shows(name):
    """The alt text of the still a notebook keeps: words for the title, a description of
    what is drawn, then the readout as clean text (no tags, no doubled spaces)."""
    demo = getattr(widgets, name)()
    assert "_" not in demo.title and demo.title != name  # words, not a function's name
    assert len(demo.description.split()) >= 12 and demo.description.endswith(".")
    alt = demo.alt_text()
    assert alt.startswith(f"Interactive demo: {demo.title}. {demo.description} Now: ")
    now = alt.split(" Now: ", 1)[1]
    assert len(now) > 10, alt
    assert "<" not in alt and "  " not in alt, alt
    assert "&" not in alt and "\xa0" not in alt and "\n" not in alt, alt
    plt.close(demo.fig)


def with_ipympl_canvas(demo):
    """``demo``'s ipympl canvas, set up as a browser would see it; returns the sent images."""
    canvas = demo.fig.canvas
    assert isinstance(canvas, Canvas) and demo.blitter is not None
    canvas.syncing_data_url = False  # the front end is "there" ...
    canvas._image_mode = "diff"      # ... and asked for diff images
    sent = []
    canvas.send_binary = lambda data: sent.append(bytes(data))
    # the front end answers a "draw" event at once with a draw request
    canvas.draw_idle = lambda: canvas.handle_event({"type": "draw"})
    canvas.handle_event({"type": "draw"})  # its first request (the demo asked for it)
    return canvas, sent


def rgba(canvas):
    return np.asarray(canvas.get_renderer().buffer_rgba()).copy()


def first_slider(demo):
    return next((k, c) for k, c in demo.controls.items()
                if isinstance(c, (ipywidgets.FloatSlider, ipywidgets.FloatLogSlider)))


def small_move(control):
    """A few steps of a float slider (of its exponent, for a log slider), inside its range."""
    if isinstance(control, ipywidgets.FloatLogSlider):
        return control.value * control.base ** (2 * control.step)
    return control.value + 10 * control.step


@pytest.mark.parametrize("name", DEMOS)
def test_a_slider_move_is_blitted_and_shows_what_a_full_draw_shows(name, ipympl_backend):
    demo = getattr(widgets, name)()
    canvas, sent = with_ipympl_canvas(demo)
    if "step" in demo.controls:  # a new solve may need a longer error axis: scrub instead
        move = {"step": demo.controls["step"].value - 1}
    else:
        key, control = first_slider(demo)
        move = {key: small_move(control)}
    n_sent, draws = len(sent), demo.blitter.full_draws
    demo.set(**move)
    assert demo.blitter.blits == 1 and demo.blitter.full_draws == draws, (
        "a small slider move needed a full draw")
    assert len(sent) == n_sent + 1, "no image went to the browser"
    blitted = rgba(canvas)
    canvas.draw()  # the same state drawn in full
    np.testing.assert_array_equal(blitted, rgba(canvas))


def test_changed_limits_fall_back_to_one_full_draw():
    fig, ax = ll.plotting.new_figure()  # an Agg canvas: blits at once
    (line,) = ax.plot([0, 1], [0, 1])
    blitter = Blitter(fig, [line])
    assert blitter.refresh() == "draw"  # no background yet
    fig.canvas.draw()
    line.set_ydata([1, 0])
    assert blitter.refresh() == "blit"
    ax.set_xlim(0, 5)  # what a much longer solve does to an error axis
    assert blitter.refresh() == "draw"
    fig.canvas.draw()
    assert blitter.refresh() == "blit" and (blitter.blits, blitter.full_draws) == (2, 2)


def fk_on_a_web_canvas(record_events=True, image="image"):
    """fk_demo on an ipympl canvas with the browser stubbed out, its first request answered:
    (demo, canvas, blitter, sent), ``sent`` listing what the kernel sends: each event's
    kind (if ``record_events``), and per image "image" (``image="mode"``: its image mode)."""
    demo = widgets.fk_demo()
    canvas, sent = demo.fig.canvas, []
    canvas.send_event = lambda kind, **kw: sent.append(kind) if record_events else None
    canvas.send_binary = lambda data: sent.append(
        canvas._current_image_mode if image == "mode" else "image")
    canvas.syncing_data_url = False
    canvas.handle_event({"type": "draw"})  # the browser's first request: a full draw
    return demo, canvas, demo.blitter, sent


def test_a_lone_move_on_an_idle_web_canvas_is_sent_at_once(ipympl_backend):
    demo, _, blitter, events = fk_on_a_web_canvas()
    blitter.direct_gap = 0.0  # as if the last frame went out long ago
    demo.set(phi1=0.1)
    assert events[-1] == "image" and "draw" not in events and blitter.blits == 1
    blitter.direct_gap = float("inf")  # right after a frame: ask the browser first
    demo.set(phi1=0.2)
    assert events[-1] == "draw" and blitter.blits == 1


def test_a_web_canvas_draws_when_the_browser_asks_and_only_then(ipympl_backend):
    demo, canvas, blitter, events = fk_on_a_web_canvas()
    assert isinstance(canvas, Canvas) and blitter is not None
    blitter.direct_gap = float("inf")  # moves in quick succession: the browser asks
    assert blitter.full_draws == 1 and events[-1] == "image"  # the first request's draw
    n = len(events)
    demo.set(phi1=0.1)
    demo.set(phi1=0.2)  # two moves before the browser asks: it is asked once ...
    assert blitter.blits == 0 and events[n:] == ["draw"]
    canvas.handle_event({"type": "draw"})  # ... and gets one frame, of the last
    assert blitter.blits == 1 and events[-1] == "image"
    blitted = rgba(canvas)
    canvas.draw()
    np.testing.assert_array_equal(blitted, rgba(canvas))


def test_blitting_can_be_turned_off(monkeypatch):
    monkeypatch.setenv("LECTURE_LIB_BLIT", "0")
    assert widgets.live.blit_default() is False
    monkeypatch.setenv("LECTURE_LIB_BLIT", "1")
    assert widgets.live.blit_default() is True


def test_still_image_includes_the_animated_artists(ipympl_backend):
    demo = widgets.fk_demo(ll.planar_arm([1.0, 1.0]), phi=[0.0, 0.0])
    with_ipympl_canvas(demo)
    assert demo.artists["chain"]["links"].get_animated()
    png = Image.open(io.BytesIO(demo.png())).convert("L")
    bare = widgets.fk_demo(ll.planar_arm([1.0, 1.0]), phi=[0.0, 0.0])
    for artist in artists_in(bare.artists):
        artist.set_visible(False)
    without = Image.open(io.BytesIO(bare.png())).convert("L")
    assert np.sum(np.asarray(png) != np.asarray(without)) > 100  # the arm is in the PNG


def test_artists_in_finds_every_artist_once():
    demo = widgets.ik_methods_demo()
    found = artists_in(demo.artists)
    assert len(found) == len({id(a) for a in found})
    assert demo.artists["goal"] in found
    assert all(a in found for a in demo.artists["curves"].values() if hasattr(a, "draw"))


@pytest.mark.parametrize("name", ["ik_demo", "descent_demo"])
def test_every_iteration_scrubber_has_a_linked_play(name):
    demo = getattr(widgets, name)()
    play, step = demo.plays["step"], demo.controls["step"]
    assert isinstance(play, ipywidgets.Play) and "ik-play" in play._dom_classes
    assert (play.min, play.max, play.value) == (step.min, step.max, step.value)
    links = [w for w in ipywidgets.Widget.widgets.values()
             if isinstance(w, ipywidgets.jslink.__globals__["Link"])
             and w.source[0] is play and w.target[0] is step]
    assert links, "Play not linked to the scrubber"
    assert "play" not in demo.controls  # the saved text/plain names the controls only
    row = demo.widget.children[0].children[list(demo.controls).index("step")]
    assert play in row.children and step in row.children


def test_demos_without_a_scrubber_have_no_play():
    assert widgets.fk_demo().plays == {}


def test_play_rejects_a_bad_interval():
    with pytest.raises(ValueError, match="interval"):
        widgets.live.play_control(widgets.int_slider("step", 0, 0, 3), interval=0)


def test_save_gif_writes_every_iteration_and_restores_the_scrubber(tmp_path):
    demo = widgets.ik_demo()
    k = demo.controls["step"].value
    path = demo.save_gif(tmp_path / "path.gif", fps=5)
    gif = Image.open(path)
    assert gif.format == "GIF" and gif.n_frames == demo.state["result"].iterations + 1
    assert demo.controls["step"].value == k and demo.state["k"] == k
    frames = []
    for i in (0, gif.n_frames - 1):
        gif.seek(i)
        frames.append(np.asarray(gif.convert("L")))
    assert np.sum(frames[0] != frames[1]) > 100  # the arm moved between first and last


def test_save_gif_names_a_bad_control(tmp_path):
    with pytest.raises(KeyError, match="control"):
        widgets.ik_demo().save_gif(tmp_path / "x.gif", control="nope")
    with pytest.raises(ValueError, match="fps"):
        widgets.ik_demo().save_gif(tmp_path / "x.gif", fps=0)


def test_pressing_and_dragging_moves_the_goal_and_the_arm_follows():
    demo = widgets.ik_demo()
    drag = demo.goal_drag
    drag.press(0.3, 1.2)
    assert np.allclose(demo.state["goal"], [0.3, 1.2])
    assert demo.controls["goal_x"].value == pytest.approx(0.3)
    for x in np.linspace(0.3, 1.0, 8):
        drag.drag(x, 1.2)
    drag.release()
    r = demo.state["result"]
    assert np.allclose(demo.state["goal"], [1.0, 1.2]) and r.status == "converged"
    assert np.linalg.norm(demo.state["e"] - [1.0, 1.2]) < 1e-6  # the arm is at the goal
    drag.drag(5.0, -5.0)  # not dragging any more: a move without the button still sets it
    lo = demo.controls["goal_y"].min
    assert demo.state["goal"][1] == pytest.approx(lo)  # clipped to the slider's range


def test_mouse_events_on_the_canvas_drive_the_drag():
    from matplotlib.backend_bases import MouseEvent

    demo = widgets.ik_demo()
    ax = demo.fig.axes[0]
    demo.fig.canvas.draw()
    x, y = ax.transData.transform((0.4, 0.9))
    MouseEvent("button_press_event", demo.fig.canvas, x, y, button=1)._process()
    assert np.allclose(demo.state["goal"], [0.4, 0.9], atol=0.011)
    x, y = ax.transData.transform((0.6, 0.9))
    MouseEvent("motion_notify_event", demo.fig.canvas, x, y, button=1)._process()
    MouseEvent("button_release_event", demo.fig.canvas, x, y, button=1)._process()
    assert np.allclose(demo.state["goal"], [0.6, 0.9], atol=0.011)
    assert not demo.goal_drag.dragging
    x, y = demo.fig.axes[1].transData.transform((3, 1e-3))  # on the error panel: ignored
    MouseEvent("button_press_event", demo.fig.canvas, x, y, button=1)._process()
    assert np.allclose(demo.state["goal"], [0.6, 0.9], atol=0.011)


def test_methods_demo_warm_starts_while_dragging_only():
    demo = widgets.ik_methods_demo()
    demo.goal_drag.press(1.0, 1.0)
    cold = {m: r.iterations for m, r in demo.state["results"].items()}
    assert demo.state["warm"] is False
    demo.goal_drag.drag(1.02, 1.0)
    assert demo.state["warm"] is True and "dragging" in demo.readout.value
    warm = {m: r.iterations for m, r in demo.state["results"].items()}
    assert sum(warm.values()) < sum(cold.values())  # a small move from the last answer
    demo.goal_drag.release()
    demo.set(goal_x=1.02)
    assert demo.state["warm"] is False and "dragging" not in demo.readout.value


class ManualTimer:
    """A canvas timer that fires when the test says (as the kernel's loop would)."""

    def __init__(self):
        self.callbacks, self.started, self.single_shot = [], 0, False

    def add_callback(self, fn):
        self.callbacks.append(fn)

    def start(self):
        self.started += 1

    def fire(self):
        for fn in self.callbacks:
            fn()


def test_a_backlog_of_mouse_moves_collapses_into_one_update():
    timer = ManualTimer()

    class Canvas_:
        def new_timer(self, interval):
            return timer

    seen = []
    latest = widgets.live.LatestOnly(Canvas_(), lambda x, y: seen.append((x, y)))
    for i in range(5):  # five moves arrive while the kernel is busy
        latest(float(i), 0.0)
    assert seen == [] and timer.started == 1 and timer.single_shot
    timer.fire()
    assert seen == [(4.0, 0.0)] and (latest.calls, latest.runs) == (5, 1)
    timer.fire()  # nothing new: nothing runs
    latest(9.0, 1.0)
    timer.fire()
    assert seen == [(4.0, 0.0), (9.0, 1.0)] and timer.started == 2


def test_release_applies_the_last_position(ipympl_backend):
    from matplotlib.backend_bases import MouseEvent

    demo = widgets.ik_demo()
    assert "ik-draggable" in demo.fig.canvas._dom_classes
    ax = demo.fig.axes[0]
    demo.fig.canvas.draw()
    press = ax.transData.transform((0.4, 0.9))
    MouseEvent("button_press_event", demo.fig.canvas, *press, button=1)._process()
    end = ax.transData.transform((0.7, 0.8))
    # the move is deferred (no kernel loop here to fire the timer) ...
    MouseEvent("motion_notify_event", demo.fig.canvas, *end, button=1)._process()
    assert np.allclose(demo.state["goal"], [0.4, 0.9], atol=0.011)
    # ... and the release puts the goal where the mouse let go
    MouseEvent("button_release_event", demo.fig.canvas, *end, button=1)._process()
    assert np.allclose(demo.state["goal"], [0.7, 0.8], atol=0.011)


def test_the_descent_scrubber_spans_the_iterations_so_play_has_no_dead_frames():
    demo = widgets.descent_demo()
    r = demo.state["result"]
    assert demo.controls["step"].max == r.iterations == demo.state["k"]
    demo.set(x0=0.0)  # the lecture's stuck start: it runs to max_iter
    assert demo.controls["step"].max == demo.state["result"].iterations
    assert demo.controls["step"].value == demo.state["k"]  # was at the end: follows


def test_a_full_frame_follows_a_burst(ipympl_backend):
    demo, canvas, blitter, modes = fk_on_a_web_canvas(record_events=False, image="mode")
    canvas.draw_idle = lambda: canvas.handle_event({"type": "draw"})  # the browser asks
    canvas._image_mode = "diff"
    demo.set(phi1=0.1)
    demo.set(phi1=0.2)  # a frame right after another: it may replace it in the browser
    assert modes[-2:] == ["diff", "diff"]
    blitter._last_frame -= 1.0  # the burst is over ...
    blitter._on_heal()  # ... when the heal timer fires: one full frame
    assert modes[-1] == "full" and blitter.blits == 3 and blitter.heals == 1
    blitter._last_frame -= 1.0
    blitter._on_heal()  # the full frame starts no burst: no second one
    assert len(modes) == 4 and blitter.heals == 1


def test_a_lone_frame_is_not_followed_by_a_full_frame(ipympl_backend):
    # single key presses, each after the last frame has been shown: one frame each
    demo, canvas, blitter, modes = fk_on_a_web_canvas(record_events=False, image="mode")
    canvas._image_mode = "diff"
    for phi in (0.1, 0.2, 0.3):
        blitter._last_frame -= 1.0
        blitter._last_sent -= 1.0
        demo.set(phi1=phi)
        blitter._on_heal()
    assert modes[1:] == ["diff"] * 3 and blitter.heals == 0


def test_a_move_while_the_browser_is_asked_goes_out_once(ipympl_backend):
    # the browser has been asked for a frame (here by the full frame after a burst): a
    # move now is not sent at once, where the answer would follow it at once and could
    # replace it (an empty difference) before it loaded; the answer has the move, in full
    demo, canvas, blitter, events = fk_on_a_web_canvas(image="mode")
    canvas._image_mode = "diff"
    blitter._burst, blitter._last_frame = True, blitter._last_frame - 1.0
    blitter._last_sent -= 1.0
    blitter._on_heal()
    assert events[-1] == "draw"
    n = len(events)
    demo.set(phi1=0.1)  # idle long enough for a direct frame, but the browser is asked
    assert events[n:] == [] and blitter.blits == 0
    canvas.handle_event({"type": "draw"})
    assert events[n:] == ["image_mode", "full"] or events[n:] == ["full"], events[n:]
    blitted = rgba(canvas)
    canvas.draw()
    np.testing.assert_array_equal(blitted, rgba(canvas))

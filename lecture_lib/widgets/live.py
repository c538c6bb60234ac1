"""What makes a demo feel live: blitted redraws, Play controls, GIF export, a draggable goal.

- :class:`Blitter`: after one full draw, the figure's static part (axes, ticks, legend,
  workspace) is kept as a background; a slider move restores it and draws only the
  demo's own artists over it, so the kernel renders a few lines instead of the figure.
  A change of axis limits, size or dpi falls back to one full draw, which renews the
  background.
- :func:`play_control`: an ``ipywidgets.Play`` linked (in the browser) to an iteration
  scrubber, which animates the solver's path.
- :func:`save_gif`: the same animation written to a GIF by matplotlib's Pillow writer.
- :class:`GoalDrag`: mouse press and drag on the canvas move a goal's sliders.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import ipywidgets as widgets  # type: ignore[import-untyped]
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure

#: ``LECTURE_LIB_BLIT=0`` turns blitting off (every move redraws the whole figure): for
#: measuring the difference, never needed otherwise.
BLIT_ENV = "LECTURE_LIB_BLIT"


def blit_default() -> bool:
    """True unless the environment sets ``LECTURE_LIB_BLIT=0``."""
    return os.environ.get(BLIT_ENV, "1") != "0"


def artists_in(tree: Any) -> list[Artist]:
    """Every matplotlib Artist in a nest of dicts, lists, tuples and dataclasses, once each,
    in the order found."""
    found: dict[int, Artist] = {}

    def walk(node: Any) -> None:
        if isinstance(node, Artist):
            found.setdefault(id(node), node)
        elif isinstance(node, Mapping):
            for value in node.values():
                walk(value)
        elif isinstance(node, (list, tuple)):
            for value in node:
                walk(value)
        elif dataclasses.is_dataclass(node) and not isinstance(node, type):
            for f in dataclasses.fields(node):
                walk(getattr(node, f.name))

    walk(tree)
    return list(found.values())


class Blitter:
    """Redraw only ``artists`` over a cached background of ``fig``.

    The artists are marked animated: a full draw (``fig.canvas.draw``) leaves them out,
    this class copies the result as the background and then draws them on top. Still
    images (``savefig``) include animated artists, so a demo's PNG is unchanged.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A figure with an Agg-based canvas (ipympl's is one).
    artists : iterable of Artist
        What the demo moves; drawn in their z-order.

    Attributes
    ----------
    full_draws, blits : int
        How many refreshes needed a full draw and how many were blitted (a web canvas's
        full frames after a burst are blits too).
    heals : int
        How many full frames followed a burst (web canvas).
    direct_gap : float
        On a web canvas, a frame goes out at once when nothing was sent for this many
        seconds and the browser has not been asked to request one (it has shown the last
        frame: a single key press is not kept waiting for a round trip); sooner, the
        browser asks for it when it is ready, and once asked it gets the newest state in
        one frame.
    heal_after : float
        On a web canvas, this many seconds after the last frame of a burst, one full
        frame follows. The browser paints each frame as a difference over the last one
        and drops a frame that arrives before the previous one has loaded; a full frame
        repairs what a dropped one would leave behind. A burst is a frame sent within
        ``direct_gap`` of the one before (the only frames that can overtake one still
        loading); frames further apart, as single key presses, are not followed by one,
        and the full frame itself starts no burst.
    """

    direct_gap = 0.25
    heal_after = 0.5
    #: a request asked of the browser (a "draw" sent) and not answered within this many
    #: seconds is taken as lost (e.g. the page was closed): frames go out directly again
    request_timeout = 2.0

    def __init__(self, fig: Figure, artists: Iterable[Artist]) -> None:
        self.fig = fig
        self.artists = sorted(artists, key=lambda a: a.get_zorder())
        for artist in self.artists:
            artist.set_animated(True)
        self.background: Any = None
        self._key: tuple[Any, ...] | None = None
        self.full_draws = 0
        self.blits = 0
        self.heals = 0
        self._last_sent = -float("inf")  # time.monotonic() of the last frame or request
        self._last_frame = -float("inf")  # ... of the last frame
        self._asked: float | None = None  # ... of a "draw" sent, until the browser asks
        self._burst = False  # a frame followed another within direct_gap: heal after it
        canvas = fig.canvas
        canvas.mpl_connect("draw_event", self._on_draw)
        # a web canvas (ipympl, webagg): the browser asks for each frame when it has shown
        # the last one, so frames never queue up (and none is dropped, which would leave
        # ghosts: the browser adds each frame to the last as a difference image)
        self._web = callable(getattr(canvas, "handle_draw", None))
        self._heal: Any = None
        if self._web:
            canvas.handle_draw = self._on_draw_request  # type: ignore[attr-defined]
            self._heal = canvas.new_timer(interval=int(1000 * self.heal_after))
            self._heal.single_shot = True
            self._heal.add_callback(self._on_heal)

    def _layout_key(self) -> tuple[Any, ...]:
        """What the background depends on: size, dpi, every axes' limits and 3-D view."""
        views = tuple((tuple(ax.viewLim.bounds), getattr(ax, "elev", None),
                       getattr(ax, "azim", None)) for ax in self.fig.axes)
        return (tuple(self.fig.bbox.bounds), self.fig.dpi, views)

    def _on_draw(self, event: Any) -> None:
        canvas = self.fig.canvas
        if canvas.is_saving():  # a savefig at another dpi: not the live background
            return
        self.background = canvas.copy_from_bbox(self.fig.bbox)  # type: ignore[attr-defined]
        self._key = self._layout_key()
        self._draw_artists()

    def _draw_artists(self) -> None:
        for artist in self.artists:
            if not artist.get_visible():
                continue
            if hasattr(artist, "do_3d_projection"):  # 3-D collections project first
                artist.do_3d_projection()
            axes = artist.axes
            if axes is not None:
                axes.draw_artist(artist)
            else:
                self.fig.draw_artist(artist)

    def _can_blit(self) -> bool:
        return self.background is not None and self._key == self._layout_key()

    def _blit(self) -> None:
        canvas = self.fig.canvas
        canvas.restore_region(self.background)  # type: ignore[attr-defined]
        self._draw_artists()
        canvas.blit(self.fig.bbox)
        self.blits += 1
        self._sent()

    def _sent(self) -> None:
        now = time.monotonic()
        if now - self._last_frame < self.direct_gap:
            self._burst = True  # this frame may overtake the last one in the browser
        self._last_frame = self._last_sent = now
        if self._heal is not None and self._burst:
            self._heal.stop()
            self._heal.start()  # a full frame once the burst is over

    def _asked_browser(self) -> bool:
        """True while a "draw" sent to the browser has not been answered by a request."""
        return (self._asked is not None
                and time.monotonic() - self._asked < self.request_timeout)

    def _on_heal(self) -> None:
        if not self._burst:
            return
        if time.monotonic() - self._last_frame < 0.9 * self.heal_after:
            return  # a frame went out since (the timer was started again)
        self._burst = False
        self.heals += 1
        self._asked = time.monotonic()
        # webagg's "refresh": the next frame is a full one (requested as usual)
        self.fig.canvas.handle_event({"type": "refresh"})  # type: ignore[attr-defined]

    def _on_draw_request(self, event: Any) -> None:
        """The browser asks for a frame: blit if the background still holds, else draw."""
        self._asked = None
        if self._can_blit():
            self._blit()
        else:
            self.full_draws += 1
            self.fig.canvas.draw()
            self._sent()

    def refresh(self) -> str:
        """Show the artists as they are now.

        Returns ``"blit"`` (sent at once), ``"requested"`` on a web canvas (the browser
        asks for the frame when it has shown the last one, or has been asked already;
        then it is blitted or drawn), or
        ``"draw"`` (a full draw is requested: no background yet, or the limits, size or
        dpi changed).
        """
        canvas = self.fig.canvas
        if self._web:
            if self._asked_browser():
                # a request is on its way: it gets this state, in one frame (a frame sent
                # now would be followed at once by the answer to it, which could replace
                # it in the browser before it loaded: an empty difference shown instead)
                return "requested"
            if self._can_blit() and time.monotonic() - self._last_sent >= self.direct_gap:
                self._blit()  # the browser is idle: no round trip
                return "blit"
            self._asked = self._last_sent = time.monotonic()
            canvas.draw_idle()  # sends "draw": the browser answers with a request
            return "requested"
        if not self._can_blit():
            self.full_draws += 1
            canvas.draw_idle()
            return "draw"
        self._blit()
        return "blit"


def play_control(scrubber: Any, interval: int = 250, name: str = "play") -> Any:
    """An ``ipywidgets.Play`` that moves ``scrubber`` (an IntSlider) from its min to its max.

    The two are linked in the browser (``jslink``), so the animation runs at ``interval``
    ms per frame without a round trip per frame; the range follows the scrubber's. CSS
    class ``ik-play``.

    Returns
    -------
    ipywidgets.Play
    """
    if interval < 1:
        raise ValueError(f"interval must be a positive number of ms, got {interval!r}")
    play = widgets.Play(value=scrubber.value, min=scrubber.min, max=scrubber.max, step=1,
                        interval=interval, description="play")
    play.add_class("ik-" + name.replace("_", "-"))
    widgets.jslink((play, "value"), (scrubber, "value"))
    widgets.jslink((scrubber, "min"), (play, "min"))
    widgets.jslink((scrubber, "max"), (play, "max"))
    return play


def save_gif(demo: Any, path: str | os.PathLike[str], control: str = "step",
             fps: int = 4, dpi: int = 80, values: Iterable[Any] | None = None) -> Path:
    """Write the animation of ``demo`` over ``control`` (default: every iteration) to a GIF.

    Uses matplotlib's :class:`~matplotlib.animation.PillowWriter` (no ffmpeg needed). The
    control is left where it was.

    Parameters
    ----------
    demo : Demo
        A :class:`~lecture_lib.widgets.Demo` (anything with ``controls``, ``fig``, ``set``).
    path : str or path-like
        Where to write, e.g. ``"ik_path.gif"``.
    control : str
        The control to sweep, by name (``demo.controls[control]``).
    fps : int
        Frames per second.
    dpi : int
    values : iterable, optional
        The control values, one per frame. Default: the control's min to max, step 1
        (an iteration scrubber's every iteration).

    Returns
    -------
    pathlib.Path
    """
    if control not in demo.controls:
        raise KeyError(f"control must be one of {sorted(demo.controls)}, got {control!r}")
    if not fps >= 1:
        raise ValueError(f"fps must be at least 1 frame per second, got {fps!r}")
    slider = demo.controls[control]
    frames = list(range(slider.min, slider.max + 1) if values is None else values)
    if not frames:
        raise ValueError("values must hold at least one frame")
    before = slider.value
    path = Path(path)

    def frame(value: Any) -> list[Artist]:
        demo.set(**{control: value})
        return []

    animation = FuncAnimation(demo.fig, frame, frames=frames, repeat=False, blit=False,
                              cache_frame_data=False)
    try:
        animation.save(path, writer=PillowWriter(fps=fps), dpi=dpi)
    finally:
        demo.set(**{control: before})
    return path


class LatestOnly:
    """Call ``fn`` with the latest arguments only, once the kernel is free.

    On a web canvas (ipympl) mouse events can arrive faster than a demo solves and draws;
    handled one by one they queue up and the arm trails behind the hand. Each call here
    only stores its arguments and starts a one-shot timer of the canvas (it fires when
    the kernel's event loop is free): the timer calls ``fn`` once, with the last
    arguments, so a backlog collapses into one update.
    """

    def __init__(self, canvas: Any, fn: Callable[..., Any]) -> None:
        self._fn = fn
        self._pending: tuple[Any, ...] | None = None
        self._timer = canvas.new_timer(interval=1)
        self._timer.single_shot = True
        self._timer.add_callback(self._fire)
        self.calls = 0
        self.runs = 0

    def __call__(self, *args: Any) -> None:
        self.calls += 1
        scheduled = self._pending is not None
        self._pending = args
        if not scheduled:
            self._timer.start()

    def _fire(self) -> None:
        args, self._pending = self._pending, None
        if args is not None:
            self.runs += 1
            self._fn(*args)


class GoalDrag:
    """Mouse press and drag on ``ax`` set the goal sliders ``x`` and ``y``.

    A press inside ``ax`` moves the goal there; moving with the button held drags it.
    Values are clipped to the sliders' ranges; the sliders then drive the demo as if moved
    by hand (a warm start, where the demo solves from its last pose). ``press`` and
    ``drag`` take data coordinates, for tests without a mouse. An ipympl canvas gets the
    CSS class ``ik-draggable``.

    Parameters
    ----------
    ax : Axes
    x, y : ipywidgets.FloatSlider
    set_values : callable
        ``set_values(x=..., y=...)``: moves both sliders in one update (``Demo.set``).
    """

    def __init__(self, ax: Axes, x: Any, y: Any, set_values: Callable[[float, float], Any]
                 ) -> None:
        self.ax, self.x, self.y, self._set = ax, x, y, set_values
        self.dragging = False
        self.warm = False  # True while the mouse drags (not on the press itself)
        self.moves = 0
        canvas = ax.figure.canvas
        if hasattr(canvas, "add_class"):  # an ipympl widget: a browser test can find it
            canvas.add_class("ik-draggable")
        # on a web canvas, a drag keeps only the newest mouse position while the kernel works
        self._motion: Callable[[float, float], Any] = (
            LatestOnly(canvas, self._drag_if_dragging) if hasattr(canvas, "add_class")
            else self._drag_if_dragging)
        canvas.mpl_connect("button_press_event", self._on_press)
        canvas.mpl_connect("motion_notify_event", self._on_motion)
        canvas.mpl_connect("button_release_event", self._on_release)

    def _clip(self, slider: Any, v: float) -> float:
        return float(min(max(round(v / slider.step) * slider.step, slider.min), slider.max))

    def press(self, x: float, y: float) -> None:
        """Move the goal to (x, y) and start dragging."""
        self.dragging, self.warm = True, False
        self._move(x, y)

    def drag(self, x: float, y: float) -> None:
        """Move the goal to (x, y) while dragging (``warm`` is True during the move)."""
        self.warm = self.dragging
        try:
            self._move(x, y)
        finally:
            self.warm = False

    def release(self) -> None:
        """Stop dragging."""
        self.dragging = self.warm = False

    def _move(self, x: float, y: float) -> None:
        self.moves += 1
        self._set(self._clip(self.x, x), self._clip(self.y, y))

    def _on_press(self, event: Any) -> None:
        if event.inaxes is self.ax and event.button == 1 and event.xdata is not None:
            self.press(event.xdata, event.ydata)

    def _drag_if_dragging(self, x: float, y: float) -> None:
        if self.dragging:
            self.drag(x, y)

    def _on_motion(self, event: Any) -> None:
        if self.dragging and event.inaxes is self.ax and event.xdata is not None:
            self._motion(event.xdata, event.ydata)

    def _on_release(self, event: Any) -> None:
        if self.dragging and event.inaxes is self.ax and event.xdata is not None:
            self.drag(event.xdata, event.ydata)  # the last position, even if a move was dropped
        self.release()

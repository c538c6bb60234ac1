"""What every demo is built from: sliders with CSS classes, the Demo object, readouts.

Every demo has one skeleton: validate its input, pick a default pose, make a figure and
its artists, make the controls, then hand :class:`Demo` an ``update`` callable that moves
the artists for the controls' values and returns the readout text and the state. The Demo
wires the controls to ``update``, shows the readout, and guards against re-entry: an
``update`` that moves a control (e.g. the iteration scrubber's range) is run once more
with the new values, never inside itself.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from html.parser import HTMLParser
from typing import Any, TypeVar

import ipywidgets as widgets  # type: ignore[import-untyped]
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike, NDArray

from ..chain import Chain
from ..plotting import PALETTE, image_bundle, live_figure, png_bytes
from .live import Blitter, GoalDrag, artists_in, blit_default, play_control, save_gif

AnyChain = TypeVar("AnyChain", bound=Chain)

#: What a demo's ``update(**values)`` returns: the readout's HTML and the state.
View = tuple[str, dict[str, Any]]

#: The resolution of a demo's still, the PNG the notebook keeps for readers without a
#: kernel: at 110 dpi a point is 1.5 px, so a legend's 9-point text is 14 px high and its
#: x-small 6 points 9 px (at 72 dpi: 9 and 6 px). Static pictures have 150 dpi
#: (:data:`~lecture_lib.plotting.STILL_DPI`); a demo's still stays smaller, as every demo
#: adds one to its notebook. The live canvas keeps the figure's own dpi: its redraws are
#: what a slider move waits for.
DEMO_STILL_DPI = 110

#: A demo's still is shown at this many CSS pixels per inch of its figure: the size its
#: slide was laid out for (1280 x 720), sharper on a high-density screen or zoomed in.
DEMO_SHOWN_DPI = 72


#: The names of the course's colours (:data:`~lecture_lib.plotting.PALETTE`, C0, C1, ...),
#: for the descriptions of the demos.
COLOR_NAMES = ("blue", "orange", "green", "vermillion", "purple", "sky blue", "yellow",
               "black", "grey", "wine")


def color_name(color: str) -> str:
    """The name of a palette colour, by its hex code or as ``"C3"``: ``"vermillion"``.

    Examples
    --------
    >>> color_name("#D55E00"), color_name("C0")
    ('vermillion', 'blue')
    """
    if re.fullmatch(r"C\d", color):
        return COLOR_NAMES[int(color[1:])]
    codes = [c.lower() for c in PALETTE]
    if color.lower() not in codes:
        raise ValueError(f"{color!r} is not a colour of the course palette")
    return COLOR_NAMES[codes.index(color.lower())]


def css_class(name: str) -> str:
    """The CSS class that marks control ``name`` for a browser test: ``goal_x`` -> ``ik-goal-x``."""
    return "ik-" + name.replace("_", "-")


def _check_default(name: str, value: float, lo: float, hi: float) -> None:
    if not lo <= value <= hi:
        raise ValueError(f"slider {name!r}: value {value} must lie in [{lo}, {hi}]")


def _marked(control: Any, name: str) -> Any:
    control.add_class(css_class(name))
    return control


def slider(name: str, value: float, lo: float, hi: float, step: float = 0.01,
           description: str | None = None, readout_format: str = ".2f") -> Any:
    """A FloatSlider whose default lies inside its range, with the CSS class ``ik-<name>``.

    The class (underscores become hyphens: :func:`css_class`) lets a browser test find the
    slider, e.g. ``.ik-goal-x [role='slider']``. The range is rounded inward to multiples of
    ``step`` and the value to the nearest multiple: a browser slider snaps to the grid
    ``min + k step``, so this way what Python computes is what the slider shows.

    Returns
    -------
    ipywidgets.FloatSlider
    """
    _check_default(name, value, lo, hi)
    lo = round(float(np.ceil(lo / step - 1e-9)) * step, 10) + 0.0
    hi = round(float(np.floor(hi / step + 1e-9)) * step, 10) + 0.0
    value = min(max(round(round(value / step) * step, 10), lo), hi) + 0.0
    return _marked(widgets.FloatSlider(
        value=value, min=lo, max=hi, step=step,
        description=description if description is not None else name,
        readout_format=readout_format, continuous_update=True,
        layout=widgets.Layout(width="420px")), name)


def log_slider(name: str, value: float, lo: float, hi: float, step: float = 0.05,
               description: str | None = None, readout_format: str = ".3g") -> Any:
    """A FloatLogSlider (e.g. the damping λ, over decades) with the CSS class ``ik-<name>``.

    The slider moves the exponent: ``value = 10**x`` with x in [log₁₀ lo, log₁₀ hi] on a
    grid of ``step`` (0.05: 20 steps a decade, so 0.01, 0.1 and 1 lie on it). As for
    :func:`slider`, the range is rounded inward to the grid and the value to its nearest
    point, so what Python computes is what the slider shows.

    Returns
    -------
    ipywidgets.FloatLogSlider

    Examples
    --------
    >>> s = log_slider("lam", 0.1, 1e-3, 1.0)
    >>> s.value, s.min, s.max, s.step
    (0.1, -3.0, 0.0, 0.05)
    """
    if not lo > 0:
        raise ValueError(f"slider {name!r}: the range [{lo}, {hi}] must be positive")
    _check_default(name, value, lo, hi)
    lo_x = round(float(np.ceil(np.log10(lo) / step - 1e-9)) * step, 10) + 0.0
    hi_x = round(float(np.floor(np.log10(hi) / step + 1e-9)) * step, 10) + 0.0
    x = min(max(round(round(float(np.log10(value)) / step) * step, 10), lo_x), hi_x)
    return _marked(widgets.FloatLogSlider(
        value=float(10.0 ** x), base=10.0, min=lo_x, max=hi_x, step=step,
        description=description if description is not None else name,
        readout_format=readout_format, continuous_update=True,
        layout=widgets.Layout(width="420px")), name)


def int_slider(name: str, value: int, lo: int, hi: int, description: str | None = None) -> Any:
    """An IntSlider (e.g. the iteration ``step`` to show) with the CSS class ``ik-<name>``.

    The integer twin of :func:`slider`: the default must lie inside the range.

    Returns
    -------
    ipywidgets.IntSlider
    """
    _check_default(name, value, lo, hi)
    return _marked(widgets.IntSlider(
        value=value, min=lo, max=hi, step=1,
        description=description if description is not None else name,
        continuous_update=True, layout=widgets.Layout(width="420px")), name)


def toggle(name: str, options: Sequence[str], value: str, description: str | None = None
           ) -> Any:
    """ToggleButtons over ``options`` (e.g. the IK ``method``) with the CSS class ``ik-<name>``.

    Returns
    -------
    ipywidgets.ToggleButtons
    """
    if value not in options:
        raise ValueError(f"{name} must be one of {list(options)}, got {value!r}")
    return _marked(widgets.ToggleButtons(
        options=list(options), value=value,
        description=description if description is not None else name), name)


# --- readouts -------------------------------------------------------------------------------
def vector_text(v: ArrayLike, digits: int = 3) -> str:
    """A vector for a readout: ``[+1.234, -0.500]``."""
    return "[" + ", ".join(f"{x:+.{digits}f}" for x in np.ravel(np.asarray(v, dtype=float))) + "]"


def matrix_html(name: str, A: ArrayLike, digits: int = 3) -> str:
    """A small matrix for a readout, one row per line, in a ``<pre>`` block."""
    rows = [vector_text(row, digits) for row in np.atleast_2d(np.asarray(A, dtype=float))]
    pad = " " * (len(name) + 3)
    return f"<pre>{name} = " + f"\n{pad}".join(rows) + "</pre>"


def iteration_axis_end(iterations: int, current: float | None = None, step: int = 10
                       ) -> float:
    """The right end of an error-per-iteration axis that shows ``iterations``: the next
    multiple of ``step`` (of 50 past 100), plus half an iteration of margin.

    With ``current`` (the axis' right end now), the axis is kept while it shows
    ``iterations`` and is less than five times as long: then most moves of a goal
    keep the axis as it is, and only the curves are redrawn (blitted), not the figure.

    Examples
    --------
    >>> iteration_axis_end(4), iteration_axis_end(25), iteration_axis_end(130)
    (10.5, 30.5, 150.5)
    >>> iteration_axis_end(12, current=30.5), iteration_axis_end(5, current=30.5)
    (30.5, 10.5)
    """
    if current is not None and iterations <= current < 5 * max(iterations, 1) + 0.5:
        return float(current)
    step = step if iterations <= 100 else max(step, 50)
    return float(max(step, -(-int(iterations) // step) * step)) + 0.5


class _PlainText(HTMLParser):
    """The words of a readout's HTML, for :func:`readout_text`."""

    #: Elements that stand on their own line: a text before and after them ends there.
    BLOCKS = frozenset({"div", "p", "pre", "table", "ul", "ol", "li", "h1", "h2", "h3", "h4"})
    #: Separators, weakest first: two that meet keep the stronger.
    SEPARATORS = (", ", "; ", ". ")
    #: Elements without an end tag.
    VOID = frozenset({"br", "hr", "img", "wbr"})

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.parts: list[str | int] = []  # text, or the index of a separator
        self.pre = 0      # inside <pre>: a line break separates rows
        self.hidden = 0   # inside an element with aria-hidden="true"
        self.cells: list[int] = []  # cells so far in each open table row
        self.rows: list[int] = []   # rows so far in each open table

    def separate(self, strength: int) -> None:
        self.parts.append(strength)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if self.hidden or ("aria-hidden", "true") in attrs:
            self.hidden += tag not in self.VOID  # a void element has nothing inside
            return
        if tag == "sub":
            self.parts.append("_")
        elif tag == "sup":
            self.parts.append("^")
        elif tag == "br":
            self.separate(1)
        elif tag == "tr" and self.rows:
            if self.rows[-1]:
                self.separate(2)
            self.rows[-1] += 1
            self.cells.append(0)
        elif tag in ("td", "th") and self.cells:
            if self.cells[-1]:
                self.separate(0)
            self.cells[-1] += 1
        elif tag in self.BLOCKS:
            self.separate(2)
            self.pre += tag == "pre"
            if tag == "table":
                self.rows.append(0)

    def handle_endtag(self, tag: str) -> None:
        if tag in self.VOID:  # <br/>: handle_starttag has seen it
            return
        if self.hidden:
            self.hidden -= 1
            return
        if tag == "tr" and self.cells:
            self.cells.pop()
        elif tag in self.BLOCKS:
            self.separate(2)
            self.pre -= tag == "pre" and self.pre > 0
            if tag == "table" and self.rows:
                self.rows.pop()

    def handle_data(self, data: str) -> None:
        if self.hidden:
            return
        if self.pre:  # a matrix printed one row a line
            data = re.sub(r"\s*\n\s*", "\x00", data.strip("\n"))
        # a gap made with &nbsp; spaces out quantities on one line: a comma in words
        data = re.sub(r"\s*\xa0[\s\xa0]*", "\x01", data)
        for k, piece in enumerate(re.split(r"([\x00\x01])", data)):
            if k % 2:
                self.separate(1 if piece == "\x00" else 0)
            else:
                self.parts.append(piece)

    def text(self) -> str:
        """The words, each run of separators as the strongest of them (none at the ends,
        only a space after a text that ends in punctuation already)."""
        raw = "".join(part if isinstance(part, str) else f"\x00{part}\x00"
                      for part in self.parts)

        def join(match: re.Match[str]) -> str:
            if match.start() == 0 or match.end() == len(raw):
                return ""
            strength = max(int(k) for k in re.findall(r"\x00(\d)\x00", match.group()))
            before = raw[match.start() - 1]
            return " " if before in ".;:," else self.SEPARATORS[strength]

        raw = re.sub(r"\s*(?:\x00\d\x00\s*)+", join, raw)
        return " ".join(raw.split())


def readout_text(markup: str) -> str:
    """A readout's HTML as plain words, for a screen reader: the alt text of a demo's still.

    Tags go, their meaning stays: ``x<sub>k</sub>`` is ``x_k`` and ``x<sup>2</sup>``
    ``x^2``; table cells are separated by ", " and rows by ". "; a ``<br>``, a line of a
    ``<pre>`` block (a matrix row) and a gap of ``&nbsp;`` spaces by "; ", "; " and ", ";
    a block (``<pre>``, ``<table>``, ``<p>``, ...) ends a sentence. An element marked
    ``aria-hidden="true"`` (a colour swatch) is left out; entities are decoded.

    Examples
    --------
    >>> readout_text("x<sub>8</sub> = 1.5, f(x<sub>8</sub>) = 2<br>status: <b>done</b>")
    'x_8 = 1.5, f(x_8) = 2; status: done'
    >>> readout_text("g = (1, 2)<table><tr><th>method</th><th>steps</th></tr>"
    ...              "<tr><td>dls</td><td>4</td></tr></table>")
    'g = (1, 2). method, steps. dls, 4'
    >>> readout_text("<code>e = [1, 2]</code><pre>J = [1, 0]\\n    [0, 1]</pre>")
    'e = [1, 2]. J = [1, 0]; [0, 1]'
    """
    parser = _PlainText()
    parser.feed(markup)
    parser.close()
    return parser.text()


# --- input checks shared by the chain demos -----------------------------------------------
def check_chain(chain: AnyChain, e_size: int) -> AnyChain:
    """``chain`` if its e has ``e_size`` components (2: a planar arm, 3: spatial)."""
    if chain.e_size != e_size:
        kind = "a planar arm" if e_size == 2 else "a spatial chain"
        raise ValueError(f"chain must be {kind} (e of size {e_size}), got e of size "
                         f"{chain.e_size}")
    return chain


def pose(chain: Chain, phi: ArrayLike | None, default: Sequence[float] = (),
         name: str = "phi") -> NDArray[np.float64]:
    """``phi`` checked as a finite pose of shape (M,), or the default pose.

    The default is ``default`` for the first joints, then 0.4 rad (a bent arm, not a
    singular one) for the rest.
    """
    if phi is None:
        return np.array((list(default) + [0.4] * chain.dof)[: chain.dof], dtype=float)
    try:
        arr = np.asarray(phi, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of {chain.dof} numbers, got {phi!r}") from None
    if arr.shape != (chain.dof,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be {chain.dof} finite numbers (shape ({chain.dof},)), "
                         f"got {phi!r}")
    return arr


#: A float control's change smaller than this fraction of its range is the browser's
#: rounding of a value the kernel set (-0.85 comes back as -0.8499999999999999), not a move.
ECHO = 1e-9


def _echo(change: Mapping[str, Any]) -> bool:
    """Whether ``change`` only rounds a float control's value (nothing to redraw)."""
    old, new, owner = change.get("old"), change.get("new"), change.get("owner")
    if not (isinstance(old, float) and isinstance(new, float)):
        return False
    span = abs(float(getattr(owner, "max", 1.0)) - float(getattr(owner, "min", 0.0))) or 1.0
    return abs(new - old) <= ECHO * span


# --- the demo ---------------------------------------------------------------------------------
@dataclass(eq=False)
class Demo:
    """An interactive figure: controls, a figure, its artists and a text readout.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    artists : dict
        The artists ``update`` changes, by name (a test reads their data).
    controls : dict
        The widgets a student moves, by name (``demo.controls["phi1"].value``).
    update : callable
        ``update(**values) -> (html, state)``: moves the artists for the given control
        values, returns the readout's HTML and what it computed (e.g. ``phi``, ``e``,
        ``J``). Wired to every control; never re-entered.
    title : str
        What the demo is, in words (``"forward kinematics"``): the still's alt text and its
        ``text/plain`` start with it.
    description : str
        One sentence or two, keyword only: what the figure draws (its panels, what each
        line, marker and colour is) and what the controls move. The still's alt text is
        the title, this, then the readout (:meth:`alt_text`).
    blit : bool, optional
        Redraw only the artists over a cached background (:class:`~lecture_lib.widgets.
        live.Blitter`). Default: True, unless the environment sets ``LECTURE_LIB_BLIT=0``.

    Attributes
    ----------
    readout : ipywidgets.HTML
        Numbers for the current state (e.g. ``e = [1.23, 0.45]``); CSS class ``ik-readout``.
    state : dict
        What ``update`` computed last, for tests.
    plays : dict
        An ``ipywidgets.Play`` per iteration scrubber (a control named ``step``), shown
        beside it (CSS class ``ik-play``); not in ``controls``.
    goal_drag : GoalDrag or None
        Set by :meth:`enable_goal_drag`: mouse press and drag on an axes move the goal.
    blitter : Blitter or None
        On a live (ipympl) canvas with blitting on.
    """

    fig: Figure
    artists: dict[str, Any]
    controls: dict[str, Any]
    update: Callable[..., View]
    title: str = "demo"
    blit: bool | None = None
    description: str = field(kw_only=True)
    readout: Any = field(init=False, repr=False)
    state: dict[str, Any] = field(init=False, default_factory=dict)
    plays: dict[str, Any] = field(init=False, default_factory=dict, repr=False)
    goal_drag: GoalDrag | None = field(init=False, default=None, repr=False)
    blitter: Blitter | None = field(init=False, default=None, repr=False)
    _busy: bool = field(init=False, default=False, repr=False)
    _moved: bool = field(init=False, default=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("title", "description"):
            text = getattr(self, name)
            if not isinstance(text, str) or not text.strip() or "<" in text:
                raise ValueError(f"a demo's {name} must be words (plain text, not empty), "
                                 f"got {text!r}")
        self.fig = live_figure(self.fig)  # a still figure becomes live under ipympl
        if self.blit is None:
            self.blit = blit_default()
        if self.blit and self.live:
            self.blitter = Blitter(self.fig, artists_in(self.artists))
        self.readout = widgets.HTML()
        self.readout.add_class("ik-readout")
        for control in self.controls.values():
            control.observe(self._on_change, names="value")
        self._refresh()
        step = self.controls.get("step")
        if isinstance(step, widgets.IntSlider):  # an iteration scrubber: give it a Play
            self.plays["step"] = play_control(step)  # after the first update: its range

    @property
    def live(self) -> bool:
        """True when the figure's canvas is a widget (ipympl), i.e. shown live."""
        return isinstance(self.fig.canvas, widgets.DOMWidget)

    def enable_goal_drag(self, ax: Any, x: str = "goal_x", y: str = "goal_y") -> GoalDrag:
        """Let a mouse press or drag on ``ax`` set the sliders ``x`` and ``y`` (the goal).

        Keyboard and sliders keep working; ``demo.goal_drag.press(x, y)`` and ``.drag(x, y)``
        do what the mouse does, for tests.
        """
        def move(gx: float, gy: float) -> None:
            self.set(**{x: gx, y: gy})

        self.goal_drag = GoalDrag(ax, self.controls[x], self.controls[y], move)
        return self.goal_drag

    def save_gif(self, path: Any, control: str = "step", fps: int = 4, dpi: int = 80,
                 values: Any = None) -> Any:
        """The animation over ``control`` (default: the iterations) as a GIF file; see
        :func:`~lecture_lib.widgets.live.save_gif`. Returns the path."""
        return save_gif(self, path, control=control, fps=fps, dpi=dpi, values=values)

    def values(self) -> dict[str, Any]:
        """The current value of every control."""
        return {name: c.value for name, c in self.controls.items()}

    def set(self, **values: Any) -> Demo:
        """Move controls as a student would; the figure follows, in one update."""
        unknown = set(values) - set(self.controls)
        if unknown:
            raise KeyError(f"no control named {sorted(unknown)}; controls: {sorted(self.controls)}")
        self._busy = True
        try:
            for name, v in values.items():
                self.controls[name].value = v
        finally:
            self._busy = False
        self._refresh()
        return self

    def _on_change(self, change: Mapping[str, Any]) -> None:
        if self._busy:  # moved by update itself (or by set): picked up by that pass
            self._moved = True
        elif not _echo(change):
            self._refresh()

    def _refresh(self, passes: int = 3) -> None:
        """Run ``update`` for the controls' values; again if it moved a control itself."""
        self._busy = True
        try:
            for _ in range(passes):
                self._moved = False
                text, state = self.update(**self.values())
                if not self._moved:
                    break
        finally:
            self._busy = False
        self.readout.value = text
        self.state = dict(state)
        if self.blitter is not None:  # a live canvas: only the artists, over the background
            self.blitter.refresh()
        elif self.live:
            self.fig.canvas.draw_idle()  # a non-interactive canvas renders on savefig

    @cached_property
    def widget(self) -> Any:
        """The whole demo as one widget: controls, then the figure, then the readout."""
        canvas = self.fig.canvas
        figure = canvas if isinstance(canvas, widgets.DOMWidget) else widgets.Output()
        rows = [widgets.HBox([c, self.plays[name]]) if name in self.plays else c
                for name, c in self.controls.items()]
        return widgets.VBox([widgets.VBox(rows), figure, self.readout])

    def png(self, dpi: int = DEMO_STILL_DPI) -> bytes:
        """The figure as it is now, as PNG bytes (by default at :data:`DEMO_STILL_DPI`)."""
        return png_bytes(self.fig, dpi)

    def alt_text(self) -> str:
        """The still image in words, for a reader of the notebook without a kernel: the
        title, what the figure shows (the description), then the readout as plain text
        (:func:`readout_text`).

        Examples
        --------
        >>> from lecture_lib import plotting
        >>> fig, ax = plotting.new_figure()
        >>> demo = Demo(fig, {}, {"a": slider("a", 0.5, 0.0, 1.0)},
        ...             lambda a: (f"x<sub>1</sub> = {a:.2f}", {}), title="a test",
        ...             description="A line whose slope the slider a sets.")
        >>> demo.alt_text()
        'Interactive demo: a test. A line whose slope the slider a sets. Now: x_1 = 0.50'
        """
        text = (f"Interactive demo: {self.title.strip()}. {self.description.strip()} "
                f"Now: {readout_text(self.readout.value)}")
        return " ".join(text.split())

    def _repr_mimebundle_(self, include: object = None, exclude: object = None
                          ) -> tuple[dict[str, Any], dict[str, Any]]:
        bundle = dict(self.widget._repr_mimebundle_(include=include, exclude=exclude) or {})
        width = round(self.fig.get_figwidth() * DEMO_SHOWN_DPI)
        image, metadata = image_bundle(self.png(), f"<{self.title}: {', '.join(self.controls)}>",
                                       self.alt_text(), width=width)
        return {**bundle, **image}, metadata

"""What every subject's figures use: new figures, still pictures, points and paths.

A point set is drawn by :func:`draw_points` (dots, or a path when ``connect=True``) on a
plain axes or an ``Axes3D`` alike, and moved by :func:`update_points`.
"""

from __future__ import annotations

import base64
import io
from typing import Any

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from cycler import cycler
from matplotlib.axes import Axes
from matplotlib.backend_bases import FigureCanvasBase
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.registry import backend_registry
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


# --- figures and stills ---------------------------------------------------------------------
#: Keywords of ``plt.subplots`` that shape the grid of axes (the rest shape the figure).
_SUBPLOTS_KEYWORDS = frozenset({"sharex", "sharey", "squeeze", "width_ratios", "height_ratios",
                                "subplot_kw", "gridspec_kw"})


def new_figure(*args: Any, live: bool = False, **kwargs: Any) -> tuple[Figure, Any]:
    """A figure and its axes, as ``plt.subplots`` makes them, without showing the figure.

    By default the figure is a still: it has a plain Agg canvas and is not known to pyplot,
    so under ipympl (``%matplotlib widget``) it opens no widget, and closing or dropping it
    leaves no message in flight (an ipympl canvas made and closed at once is what logs
    "No such comm" in the kernel). End a still cell with :func:`picture`.

    With ``live=True`` (what the demos use) the figure gets the backend's interactive
    canvas (:func:`live_figure`): under ipympl a widget, with its header, footer and toolbar
    hidden and its size fixed.

    Parameters
    ----------
    *args, **kwargs
        As for ``plt.subplots``: ``nrows``, ``ncols``, ``figsize``, ``layout``,
        ``gridspec_kw``, ...
    live : bool
        False: a still figure (Agg canvas); True: the backend's interactive canvas.

    Returns
    -------
    (Figure, Axes or ndarray of Axes)

    Examples
    --------
    >>> fig, ax = new_figure(figsize=(3, 2))
    >>> type(fig.canvas).__name__, fig.get_size_inches().tolist()
    ('FigureCanvasAgg', [3.0, 2.0])
    """
    grid = {k: kwargs.pop(k) for k in list(kwargs) if k in _SUBPLOTS_KEYWORDS}
    fig = Figure(**kwargs)
    FigureCanvasAgg(fig)
    ax = fig.subplots(*args, **grid)
    return (live_figure(fig) if live else fig), ax


def live_figure(fig: Figure) -> Figure:
    """``fig`` with the current backend's interactive canvas, if it has only a still one.

    Under ipympl (``%matplotlib widget``) the figure gets an ipympl canvas widget, with its
    header, footer and toolbar hidden and its size fixed; pyplot does not track it (it lives
    as long as its demo). With a non-interactive backend (Agg, inline) the figure is
    returned as it is. A figure that already has an interactive canvas is left alone.
    """
    if type(fig.canvas) not in (FigureCanvasAgg, FigureCanvasBase):
        return fig  # already interactive (e.g. made by plt.subplots)
    module = backend_registry.load_backend_module(  # type: ignore[no-untyped-call]
        matplotlib.get_backend())
    canvas_class = getattr(module, "FigureCanvas", FigureCanvasAgg)
    if issubclass(FigureCanvasAgg, canvas_class):  # Agg itself, or the inline backend
        return fig
    with plt.ioff():
        module.new_figure_manager_given_figure(max(plt.get_fignums(), default=0) + 1, fig)
    canvas = fig.canvas
    if type(canvas).__module__.startswith("ipympl"):  # a clean, fixed-size canvas
        for name in ("header_visible", "footer_visible", "toolbar_visible", "resizable"):
            setattr(canvas, name, False)
    return fig


#: The course's colours, C0, C1, ... in order: Okabe and Ito's colour-blind-safe set (blue,
#: orange, bluish green, vermillion, reddish purple, sky blue, yellow, black), then grey and
#: wine. Lines that must be told apart in greyscale differ in style or marker as well.
PALETTE = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442",
           "#000000", "#999999", "#882255")

#: Stills are saved at this resolution: a 6 x 4 in figure is 900 px wide.
STILL_DPI = 150


def use_course_style() -> None:
    """Make :data:`PALETTE` matplotlib's colour cycle (``"C0"``, ``"C1"``, ...).

    Call it once, in a notebook's setup cell; every figure made after it uses the palette.
    """
    matplotlib.rcParams["axes.prop_cycle"] = cycler(color=list(PALETTE))


def png_bytes(fig: Figure, dpi: int = 72) -> bytes:
    """The figure as it is now, as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def image_bundle(png: bytes, text: str, alt: str | None, width: int | None = None
                 ) -> tuple[dict[str, str], dict[str, Any]]:
    """A notebook output of a PNG: its data (``image/png``, ``text/plain``) and metadata.

    ``alt`` is the image's text alternative, for screen readers (JupyterLab writes it into
    the ``<img>``'s ``alt``); ``width``, if given, the width it is shown at, in CSS pixels
    (a PNG with more pixels than that stays sharp on a high-density screen).
    """
    data = {"image/png": base64.b64encode(png).decode("ascii"), "text/plain": text}
    shown = {k: v for k, v in (("alt", alt), ("width", width)) if v}
    return data, ({"image/png": shown} if shown else {})


def _checked_alt(alt: object) -> str:
    """``alt``, an image's text alternative: a non-empty string."""
    if not isinstance(alt, str) or not alt.strip():
        raise ValueError(f"alt must be a non-empty description of the figure, got {alt!r}")
    return alt


class Picture:
    """A still image of a figure for a notebook cell: PNG, a fixed text and an alt text.

    Under ``%matplotlib widget`` a plain figure would show as a live canvas whose saved
    output embeds its PNG in HTML (which nbval compares byte for byte). A Picture saves the
    PNG as ``image/png`` (which nbval skips and every page renders), a short, deterministic
    ``text/plain`` and the alt text as the image's metadata. The figure is closed.
    """

    def __init__(self, fig: Figure, dpi: int = STILL_DPI, alt: str | None = None) -> None:
        self.alt = None if alt is None else _checked_alt(alt)
        self.data = png_bytes(fig, dpi)
        self.text = repr(fig)
        plt.close(fig)

    def _repr_mimebundle_(self, include: object = None, exclude: object = None
                          ) -> tuple[dict[str, str], dict[str, Any]]:
        return image_bundle(self.data, self.text, self.alt)


def picture(fig: Figure, alt: str | None = None, dpi: int = STILL_DPI) -> Picture:
    """``fig`` as a still image, at :data:`STILL_DPI`: end a static plotting cell with
    ``ll.plotting.picture(fig, alt="what the figure shows")``."""
    return Picture(fig, dpi=dpi, alt=alt)


def show(fig: Figure, alt: str, dpi: int = STILL_DPI) -> None:
    """Display ``fig`` as a still image with its alt text, here in the cell's output.

    For a figure shown in the middle of a cell; at a cell's end :func:`picture` does the same.
    """
    from IPython.display import display

    display(picture(fig, alt=_checked_alt(alt), dpi=dpi))  # type: ignore[no-untyped-call]


# --- 2-D or 3-D lines -----------------------------------------------------------------------
def is_3d(ax: Axes) -> bool:
    """True for an ``Axes3D`` (made with ``projection="3d"``)."""
    return getattr(ax, "name", "") == "3d"


def as_points(points: ArrayLike) -> FloatArray:
    """Points as a float array (K, D); a single point (D,) becomes (1, D)."""
    return np.atleast_2d(np.asarray(points, dtype=float))


def as_xyz(points: ArrayLike) -> FloatArray:
    """Points (K, 2) or (K, 3) as (K, 3), a planar point lying in z = 0."""
    points = as_points(points)
    if points.shape[1] == 3:
        return points
    return np.column_stack([points, np.zeros(len(points))])


def in_axes_dim(ax: Axes, points: ArrayLike) -> FloatArray:
    """Points in the axes' dimension: (K, 3) on an Axes3D, else their x and y, (K, 2)."""
    return as_xyz(points) if is_3d(ax) else as_points(points)[:, :2]


def line_points(line: Line2D) -> FloatArray:
    """The vertices of a Line2D, (K, 2), or of a 3-D Line3D, (K, 3)."""
    if hasattr(line, "get_data_3d"):
        return np.column_stack(line.get_data_3d()).astype(float)
    return np.asarray(line.get_xydata(), dtype=float)


def set_line(line: Line2D, points: ArrayLike) -> None:
    """Move a Line2D (x, y) or a 3-D Line3D (x, y, z) to ``points`` (K, 2) or (K, 3)."""
    if hasattr(line, "set_data_3d"):
        xyz = as_xyz(points)
        line.set_data_3d(xyz[:, 0], xyz[:, 1], xyz[:, 2])
    else:
        xy = as_points(points)
        line.set_data(xy[:, 0], xy[:, 1])


def new_line(ax: Axes, **options: Any) -> Line2D:
    """An empty line on ``ax`` (a Line3D on an Axes3D), to be filled by :func:`set_line`."""
    empty: list[float] = []
    if is_3d(ax):
        (line,) = ax.plot(empty, empty, empty, **options)
    else:
        (line,) = ax.plot(empty, empty, **options)
    return line


def include_in_view(ax: Axes, points: ArrayLike) -> None:
    """Grow the axes' data limits to hold ``points`` (as ``ax.plot`` does for its data).

    Limits set by hand (``set_xlim``, :func:`~lecture_lib.plotting.frame_chain`) stay.
    """
    points = as_points(points)
    points = points[np.all(np.isfinite(points), axis=1)]
    if len(points) == 0:
        return
    if is_3d(ax):
        xyz = as_xyz(points)
        ax.auto_scale_xyz(xyz[:, 0], xyz[:, 1], xyz[:, 2], True)  # type: ignore[attr-defined]
    else:
        ax.update_datalim(points[:, :2])
        ax.autoscale_view()


def draw_points(ax: Axes, points: ArrayLike, *, connect: bool = False, **options: Any
                ) -> Line2D:
    """Mark ``points`` (K, 2) or (K, 3) with dots, or, with ``connect=True``, draw the path.

    One artist for a point set: f(x + Δx) and its linear estimate, the end effector's IK
    path, a path r(t) sampled over t, a goal and its trail in 3-D.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
        On a plain axes only x and y are drawn; on an Axes3D a planar point lies in z = 0.
    points : array_like, shape (K, 2) or (K, 3), or one point (2,) or (3,)
    connect : bool
        False: markers only (default ``marker="o"``, ``zorder=3``); True: a line through
        the points in order (no markers unless given).
    **options
        Passed to ``ax.plot`` (``color``, ``marker``, ``label``, ...).

    Returns
    -------
    matplotlib.lines.Line2D
        A Line3D on an Axes3D; move it with :func:`update_points`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_points(ax, [1.0, 2.0]).get_xydata().tolist()
    [[1.0, 2.0]]
    >>> draw_points(ax, [[0, 0], [1, 1]], connect=True).get_linestyle()
    '-'
    >>> plt.close(fig)
    """
    if not connect:
        options.setdefault("marker", "o")
        options.setdefault("linestyle", "none")
        options.setdefault("zorder", 3)
    line = new_line(ax, **options)
    update_points(line, points)
    include_in_view(ax, points)
    return line


def update_points(line: Line2D, points: ArrayLike) -> None:
    """Move a line of :func:`draw_points` (or :func:`~lecture_lib.plotting.draw_goal_marker`)
    to ``points``, in place."""
    set_line(line, points)

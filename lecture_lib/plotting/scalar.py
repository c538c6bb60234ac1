"""Scalar calculus: functions, secants and tangents, error studies, the scalar descent path.

Every ``draw_X`` makes its artists empty and fills them with ``update_X``, so each formula
(the secant through two points, the tangent line, a descent step) is written once, here.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike

from .common import PALETTE, FloatArray, draw_points, include_in_view

if TYPE_CHECKING:
    from ..derivatives import ErrorStudy
    from ..descent import DescentResult

ScalarFunction = Callable[[float], Any]


def _empty_line(ax: Axes, options: dict[str, Any] | None = None, **defaults: Any) -> Line2D:
    """A line with no data yet, styled by ``defaults`` overridden by ``options``."""
    empty: list[float] = []
    (line,) = ax.plot(empty, empty, **{**defaults, **(options or {})})
    return line


def _shown(line: Line2D) -> Line2D:
    """Grow the axes' data limits to hold what ``line`` now holds (as ``ax.plot`` would)."""
    include_in_view(line.axes, line.get_xydata())  # type: ignore[arg-type]
    return line


def draw_function(ax: Axes, f: ScalarFunction, lo: float, hi: float, n: int = 400,
                  **options: Any) -> Line2D:
    """Draw the curve y = f(x) for ``lo <= x <= hi``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    f : callable
        A scalar function, called once per sample (it need not be vectorized).
    lo, hi : float
        The x range.
    n : int
        Number of samples.
    **options
        Passed to ``ax.plot`` (``color``, ``label``, ...).

    Returns
    -------
    matplotlib.lines.Line2D

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> line = draw_function(ax, lambda x: x**2, -1.0, 1.0, n=3)
    >>> line.get_xydata().tolist()
    [[-1.0, 1.0], [0.0, 0.0], [1.0, 1.0]]
    >>> plt.close(fig)
    """
    xs = np.linspace(lo, hi, n)
    ys = np.array([float(f(x)) for x in xs])
    options.setdefault("color", PALETTE[0])
    options.setdefault("label", "f(x)")
    (line,) = ax.plot(xs, ys, **options)
    return line


# --- the secant, its triangle and the tangent ---------------------------------------------
def update_secant(line: Line2D, f: ScalarFunction, x: float, dx: float) -> None:
    """Put the secant ``line`` through (x, f(x)) and (x + Δx, f(x + Δx))."""
    line.set_data([x, x + dx], [float(f(x)), float(f(x + dx))])


def draw_secant(ax: Axes, f: ScalarFunction, x: float, dx: float, **options: Any) -> Line2D:
    """Draw the secant of f through (x, f(x)) and (x + Δx, f(x + Δx)).

    Its slope is the difference quotient Δf/Δx; as Δx → 0 it turns into the tangent.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    f : callable
    x, dx : float
        The two points are x and x + dx.
    **options
        Passed to ``ax.plot``.

    Returns
    -------
    matplotlib.lines.Line2D
        Exactly the two points (with markers); update it with :func:`update_secant`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_secant(ax, lambda x: x**2, 1.0, 0.5).get_xydata().tolist()
    [[1.0, 1.0], [1.5, 2.25]]
    >>> plt.close(fig)
    """
    line = _empty_line(ax, options, color=PALETTE[3], marker="o", label="secant")
    update_secant(line, f, x, dx)
    return _shown(line)


def update_secant_line(line: Line2D, f: ScalarFunction, x: float, dx: float,
                       half_width: float = 1.0) -> float:
    """Put the extended secant ``line`` through both points, from x − w to x + Δx + w.

    Returns
    -------
    float
        Its slope, the difference quotient Δf/Δx.
    """
    slope = (float(f(x + dx)) - float(f(x))) / dx  # Δf/Δx
    xs = np.array([min(x, x + dx) - half_width, max(x, x + dx) + half_width])
    line.set_data(xs, float(f(x)) + slope * (xs - x))
    return slope


def draw_secant_line(ax: Axes, f: ScalarFunction, x: float, dx: float,
                     half_width: float = 1.0, **options: Any) -> Line2D:
    """Draw the secant through (x, f(x)) and (x + Δx, f(x + Δx)) as a long thin line.

    Extended ``half_width`` beyond both points, it lies on top of the tangent once Δx is small.

    Returns
    -------
    matplotlib.lines.Line2D
        Update it with :func:`update_secant_line`.
    """
    line = _empty_line(ax, options, color=PALETTE[3], linewidth=0.9, alpha=0.7)
    update_secant_line(line, f, x, dx, half_width)
    return _shown(line)


def update_rise_run(line: Line2D, f: ScalarFunction, x: float, dx: float) -> None:
    """Put the legs Δx (across) and Δf (up) of the secant's triangle into ``line``."""
    fx, fx_dx = float(f(x)), float(f(x + dx))
    line.set_data([x, x + dx, x + dx], [fx, fx, fx_dx])


def draw_rise_run(ax: Axes, f: ScalarFunction, x: float, dx: float, **options: Any) -> Line2D:
    """Draw the triangle legs Δx and Δf under the secant: the slope is Δf/Δx.

    Returns
    -------
    matplotlib.lines.Line2D
        Three vertices (x, f(x)), (x + Δx, f(x)), (x + Δx, f(x + Δx)); update with
        :func:`update_rise_run`.
    """
    line = _empty_line(ax, options, color="0.4", linestyle=":", linewidth=1.2)
    update_rise_run(line, f, x, dx)
    return _shown(line)


def update_tangent(line: Line2D, x: float, fx: float, slope: float,
                   half_width: float = 1.0) -> None:
    """Put the tangent ``line`` through (x, f(x)) with the given slope, ``x ± half_width``."""
    xs = np.array([x - half_width, x + half_width])
    line.set_data(xs, fx + slope * (xs - x))  # y = f(x) + slope (t - x)


def draw_tangent(ax: Axes, x: float, fx: float, slope: float, half_width: float = 1.0,
                 **options: Any) -> Line2D:
    """Draw the tangent line y = f(x) + slope (t - x) for ``x - half_width <= t <= x + half_width``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, fx : float
        The point of contact (x, f(x)).
    slope : float
        df/dx at x.
    half_width : float
        How far the line reaches either side of x.

    Returns
    -------
    matplotlib.lines.Line2D
        Update it with :func:`update_tangent`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> draw_tangent(ax, 1.0, 1.0, 2.0, half_width=0.5).get_xydata().tolist()
    [[0.5, 0.0], [1.5, 2.0]]
    >>> plt.close(fig)
    """
    line = _empty_line(ax, options, color=PALETTE[2], linestyle="--", label="tangent")
    update_tangent(line, x, fx, slope, half_width)
    return _shown(line)


# --- finite-difference error studies ------------------------------------------------------
class ErrorStudyArtists(TypedDict):
    """What :func:`draw_error_study` made."""

    line: Line2D
    best: Line2D | None


def draw_error_study(ax: Axes, study: ErrorStudy, label: str | None = None,
                     mark_best: bool = True, **options: Any) -> ErrorStudyArtists:
    """Draw an :class:`~lecture_lib.ErrorStudy` on log-log axes: error against step h.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Set to log scale on both axes.
    study : ErrorStudy
        From :func:`~lecture_lib.finite_difference_error`.
    label : str, optional
        Default: the study's method.
    mark_best : bool
        Also mark the best step (the bottom of the V) with a star.

    Returns
    -------
    dict
        ``line``: the errors against ``study.hs`` (steps with exactly zero error are left
        out, as a log axis cannot show them); ``best``: the star at
        ``(study.best_step(), min error)``, or None.
    """
    ax.set_xscale("log")
    ax.set_yscale("log")
    keep = study.errors > 0
    options.setdefault("marker", ".")
    (line,) = ax.plot(study.hs[keep], study.errors[keep],
                      label=label if label is not None else study.method, **options)
    best = None
    if mark_best:
        best = draw_points(ax, [study.best_step(), float(np.min(study.errors))], marker="*",
                           markersize=14, color=line.get_color(), markeredgecolor="k",
                           label=f"best h = {study.best_step():.1e}")
    ax.set_xlabel("step h")
    ax.set_ylabel("|approximation - exact|")
    return {"line": line, "best": best}


def draw_power_law(ax: Axes, hs: ArrayLike, c: float, p: float, **options: Any) -> Line2D:
    """Draw the guide line c·h**p over ``hs``: a straight line of slope p on log-log axes.

    Returns
    -------
    matplotlib.lines.Line2D
    """
    hs = np.asarray(hs, dtype=float)
    options.setdefault("color", "0.5")
    options.setdefault("linestyle", ":")
    options.setdefault("label", f"∝ h^{p:g}")
    (line,) = ax.plot(hs, c * hs**p, **options)
    return line


def mark_steps(ax: Axes, steps: Mapping[str, float], **options: Any) -> list[Line2D]:
    """Draw a vertical line at each named step h, e.g. ``{"√ε": 1.5e-8}``.

    Returns
    -------
    list of matplotlib.lines.Line2D
        One per step, labelled with its name and value.
    """
    lines = []
    for i, (name, h) in enumerate(steps.items()):
        kw = {"color": PALETTE[(i + 4) % len(PALETTE)], "linestyle": "--", "linewidth": 1.0,
              **options}
        lines.append(ax.axvline(h, label=f"{name} = {h:.1e}", **kw))
    return lines


# --- the lecture's descent toward f(x) = g -------------------------------------------------
def update_goal(line: Line2D, goal: float) -> None:
    """Move the line of :func:`draw_goal` to y = ``goal``."""
    line.set_ydata([goal, goal])


def draw_goal(ax: Axes, goal: float, **options: Any) -> Line2D:
    """Draw the horizontal line y = g that the descent aims for.

    Returns
    -------
    matplotlib.lines.Line2D
        Move it with :func:`update_goal`.
    """
    options.setdefault("color", "k")
    options.setdefault("linewidth", 0.8)
    options.setdefault("label", "g")
    line = ax.axhline(goal, **options)
    update_goal(line, goal)
    return line


class DescentArtists(TypedDict):
    """What :func:`draw_descent_path` made."""

    tangents: LineCollection
    drops: LineCollection
    points: Line2D
    current: Line2D


def _descent_segments(result: DescentResult, k: int
                      ) -> tuple[list[FloatArray], list[FloatArray]]:
    """Tangent segments and vertical drops of the first k steps of a descent."""
    xs, fs, slopes = result.xs[: k + 1], result.fs[: k + 1], result.slopes[:k]
    y_tangent = fs[:-1] + slopes * (xs[1:] - xs[:-1])  # where the tangent is at x_{i+1}
    tangents = np.stack([np.column_stack([xs[:-1], fs[:-1]]),
                         np.column_stack([xs[1:], y_tangent])], axis=1)
    drops = np.stack([np.column_stack([xs[1:], y_tangent]),
                      np.column_stack([xs[1:], fs[1:]])], axis=1)
    return list(tangents), list(drops)


def update_descent_path(artists: DescentArtists, result: DescentResult,
                        k: int | None = None) -> int:
    """Show the first ``k`` steps of ``result`` in the artists of :func:`draw_descent_path`.

    Returns
    -------
    int
        The number of steps shown, ``min(k, result.iterations)``.
    """
    k = result.iterations if k is None else int(np.clip(k, 0, result.iterations))
    artists["points"].set_data(result.xs[: k + 1], result.fs[: k + 1])
    tangents, drops = _descent_segments(result, k)
    artists["tangents"].set_segments(tangents)
    artists["drops"].set_segments(drops)
    artists["current"].set_data([result.xs[k]], [result.fs[k]])
    return k


def draw_descent_path(ax: Axes, result: DescentResult, k: int | None = None,
                      color: str = PALETTE[3]) -> DescentArtists:
    """Draw the iterations of a :class:`~lecture_lib.DescentResult` on the curve of f.

    Step i follows the tangent at (x_i, f(x_i)) to x_{i+1} (with β = 1, to where the tangent
    reaches g), then drops vertically to (x_{i+1}, f(x_{i+1})).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    result : DescentResult
        From :func:`~lecture_lib.gradient_descent`.
    k : int, optional
        Show only the first k steps (``xs[:k + 1]``). Default: all of them.
    color : str

    Returns
    -------
    dict
        ``points`` (Line2D of x_0..x_k against f(x_0)..f(x_k)), ``tangents`` and ``drops``
        (LineCollections, one segment per step), ``current`` (Line2D, the point x_k).
        Update them with :func:`update_descent_path`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import gradient_descent
    >>> r = gradient_descent(lambda x: x**2, 1.0, goal=2.0, dfdx=lambda x: 2 * x)
    >>> fig, ax = plt.subplots()
    >>> artists = draw_descent_path(ax, r, k=1)
    >>> artists["points"].get_xydata().tolist()
    [[1.0, 1.0], [1.5, 2.25]]
    >>> artists["tangents"].get_segments()[0].tolist()  # tangent at x0 reaches g = 2
    [[1.0, 1.0], [1.5, 2.0]]
    >>> plt.close(fig)
    """
    artists: DescentArtists = {
        "tangents": LineCollection([], colors=color, linestyles="--", linewidths=1.2,
                                   label="tangent steps"),
        "drops": LineCollection([], colors=color, linestyles=":", linewidths=1.0),
        "points": _empty_line(ax, marker="o", linestyle="none", color=color, markersize=5,
                              zorder=3, label="x_i, f(x_i)"),
        "current": _empty_line(ax, marker="o", linestyle="none", color=color, markersize=10,
                               zorder=4, markerfacecolor="none", markeredgewidth=2),
    }
    ax.add_collection(artists["tangents"])
    ax.add_collection(artists["drops"])
    update_descent_path(artists, result, k)
    _shown(artists["points"])
    return artists

"""Comparing solvers: error histories and convergence curves, comparison bars, basins,
and the DLS filter.

One drawer, :func:`draw_convergence`, draws every error-against-iteration figure: one
history (the scalar descent's |g − f(xᵢ)|, an IK result's ``errors``) or several curves by
name (one per method or setting), on a log scale.
"""

from __future__ import annotations

import textwrap
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap
from matplotlib.image import AxesImage
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle
from matplotlib.typing import ColorType
from numpy.typing import ArrayLike, NDArray

from .. import analysis
from .._validation import FloatArray
from .common import PALETTE

if TYPE_CHECKING:
    from ..ik import IKBatchResult

#: One color per IK method, shared by every comparison figure and demo (from
#: :data:`~lecture_lib.plotting.common.PALETTE`, whatever matplotlib's colour cycle is).
METHOD_COLORS = {"inverse": PALETTE[5], "transpose": PALETTE[1], "pinv": PALETTE[2],
                 "dls": PALETTE[0], "ccd": PALETTE[4], "sdls": PALETTE[1], "fabrik": PALETTE[2]}

#: The classes of a basins picture: (name, color), indexed by
#: :func:`~lecture_lib.analysis.basin_labels`.
BASIN_CLASSES = tuple(zip(analysis.BASIN_NAMES,
                          (PALETTE[5], PALETTE[1], PALETTE[7], PALETTE[9], PALETTE[8],
                           PALETTE[4]),  # singular in wine: a thin line must stand out on orange
                          strict=True))


def _curve_color(name: str, i: int, colors: Mapping[str, ColorType] | None) -> ColorType:
    if colors is not None and name in colors:
        return colors[name]
    return METHOD_COLORS.get(name, PALETTE[i % len(PALETTE)])


def _named(errors: Mapping[str, ArrayLike] | ArrayLike, name: str) -> Mapping[str, ArrayLike]:
    return errors if isinstance(errors, Mapping) else {name: errors}


def draw_convergence(ax: Axes, errors: Mapping[str, ArrayLike] | ArrayLike, *,
                     x: ArrayLike | None = None, floor: float | None = None,
                     colors: Mapping[str, ColorType] | None = None,
                     styles: Mapping[str, Mapping[str, Any]] | None = None,
                     tol: float | None = None, xscale: str = "linear", yscale: str = "log",
                     xlabel: str = "iteration k", ylabel: str = "error |g − e|",
                     legend: bool = True, grid: bool = True, **options: Any
                     ) -> dict[str, Line2D]:
    """Draw errors against the iteration: one history, or one curve per method or setting.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    errors : array_like, shape (K,), or dict of str to array_like
        One history (named ``"errors"``, or ``label`` when given), e.g. ``r.errors`` or
        ``abs(r.goal - r.fs)``; or curves by name, e.g. ``{"dls": r.errors, "pinv":
        r2.errors}``. ``errors[k]`` is drawn at ``x[k]`` (default: ``k``, the iteration).
        Names that are methods get their :data:`METHOD_COLORS`, others ``C0``, ``C1``, ...
    x : array_like, shape (K,), optional
        Common abscissae, e.g. the distance to a singular pose.
    floor : float, optional
        Draw errors below this (exact zeros: a log axis has no 0) at this height.
    colors : dict of str to color, optional
        Overrides the colors by name.
    styles : dict of str to dict, optional
        Extra line properties by name, e.g. ``{"inverse": {"linewidth": 6}}`` to show a
        curve that another one covers; ``"tol"`` styles the tolerance line.
    tol : float, optional
        Also draw the stopping tolerance as a dotted horizontal line (key ``"tol"``).
    xscale, yscale : {"linear", "log"}
    xlabel, ylabel : str
    legend, grid : bool
    **options
        Line properties for every curve (``linewidth``, ``markersize``, ``color``,
        ``label``, ...); default 2.0 wide with small dots.

    Returns
    -------
    dict of str to Line2D
        One line per name, holding the data given (move it with :func:`update_convergence`);
        plus ``"tol"`` when ``tol`` is given.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> lines = draw_convergence(ax, {"dls": [1.0, 0.1, 0.001], "ccd": [1.0, 0.5]})
    >>> lines["dls"].get_ydata().tolist(), lines["ccd"].get_xdata().tolist()
    ([1.0, 0.1, 0.001], [0.0, 1.0])
    >>> draw_convergence(ax, [1.0, 0.0], floor=1e-17)["errors"].get_ydata().tolist()
    [1.0, 1e-17]
    >>> plt.close(fig)
    """
    errors = _named(errors, options.get("label", "errors"))
    lines = {}
    for i, name in enumerate(errors):
        style = {"color": _curve_color(name, i, colors), "linewidth": 2.0, "marker": "o",
                 "markersize": 3, "label": name, **options, **(styles or {}).get(name, {})}
        (lines[name],) = ax.plot([], [], **style)
    update_convergence(lines, errors, x=x, floor=floor)
    for line in lines.values():
        ax.update_datalim(np.asarray(line.get_xydata(), dtype=float))
    if tol is not None:
        tol_style = {"color": "black", "linestyle": ":", "linewidth": 1.0,
                     "label": f"tol = {tol:g}", **(styles or {}).get("tol", {})}
        lines["tol"] = ax.axhline(tol, **tol_style)
    ax.set_xscale(xscale)
    ax.set_yscale(yscale)
    ax.autoscale_view()
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if grid:
        ax.grid(True, which="major", alpha=0.3)
    if legend:
        ax.legend(fontsize="small")
    return lines


def update_convergence(lines: Mapping[str, Line2D],
                       errors: Mapping[str, ArrayLike] | ArrayLike, *,
                       x: ArrayLike | None = None, floor: float | None = None) -> None:
    """Give the curves of :func:`draw_convergence` new data, in place.

    Parameters
    ----------
    lines : dict of str to Line2D
        What :func:`draw_convergence` returned.
    errors : array_like, shape (K,), or dict of str to array_like
        New curves for some or all of the names (one array: the first curve's).
    x : array_like, shape (K,), optional
        Abscissae; default k = 0, 1, ..., K - 1.
    floor : float, optional
        As for :func:`draw_convergence`.
    """
    for name, ys in _named(errors, next(iter(lines))).items():
        ys = np.asarray(ys, dtype=float)
        if floor is not None:
            ys = np.maximum(ys, floor)
        xs = np.arange(ys.size, dtype=float) if x is None else np.asarray(x, dtype=float)
        lines[name].set_data(xs, ys)


def draw_comparison(ax: Axes, table: Mapping[str, Mapping[str, float]], *,
                    colors: Mapping[str, ColorType] | None = None, ylabel: str = "",
                    yscale: str = "linear", fmt: str = "{:.0f}", wrap: int | None = None,
                    legend: bool = True) -> dict[tuple[str, str], Rectangle]:
    """Grouped bars: one group per chain (or case), one bar per method, value on top.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    table : dict of str to dict of str to float
        ``table[group][method]``, e.g. ``{"2-link": {"dls": 100.0, "ccd": 82.7}}``. Each
        group's bars are centred on its tick; a method may be missing from a group.
    colors : dict of str to color, optional
        Overrides :data:`METHOD_COLORS`.
    ylabel : str
    yscale : {"linear", "log"}
    fmt : str
        Format of the value written above each bar.
    wrap : int, optional
        Break the group names into lines of at most this many characters (at spaces).
    legend : bool

    Returns
    -------
    dict of (str, str) to Rectangle
        ``bars[group, method]``, whose height is ``table[group][method]``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> bars = draw_comparison(ax, {"a": {"dls": 3.0, "ccd": 5.0}, "b": {"dls": 4.0}})
    >>> float(bars["a", "ccd"].get_height()), len(bars)
    (5.0, 3)
    >>> plt.close(fig)
    """
    groups = list(table)
    methods = list(dict.fromkeys(m for g in groups for m in table[g]))
    width = 0.8 / max(max(len(table[g]) for g in groups), 1)
    bars: dict[tuple[str, str], Rectangle] = {}
    for i, group in enumerate(groups):
        present = [m for m in methods if m in table[group]]
        for k, method in enumerate(present):
            value = float(table[group][method])
            x = i + (k - 0.5 * (len(present) - 1)) * width
            (bar,) = ax.bar(x, value, width=0.92 * width,
                            color=_curve_color(method, methods.index(method), colors),
                            label=method if method not in {m for _, m in bars} else None)
            ax.annotate(fmt.format(value), (x, value), ha="center", va="bottom", fontsize=7,
                        xytext=(0, 1), textcoords="offset points")
            bars[group, method] = bar
    names = groups if wrap is None else [textwrap.fill(g, wrap) for g in groups]
    ax.set_xticks(range(len(groups)), names)
    ax.set_yscale(yscale)
    ax.set_ylabel(ylabel)
    ax.margins(y=0.15)
    if legend:
        ax.legend(fontsize="small", ncols=len(methods), loc="lower center",
                  bbox_to_anchor=(0.5, 1.0), frameon=False)
    return bars


class BasinArtists(TypedDict):
    """What :func:`draw_basins` made."""

    image: AxesImage


def draw_basins(ax: Axes, result: IKBatchResult, shape: tuple[int, int],
                extent: tuple[float, float, float, float], *, elbow: int = 1,
                title: str | None = None) -> BasinArtists:
    """Colour a grid of start poses by the outcome of solving from each one.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    result : IKBatchResult
        :func:`~lecture_lib.ik.solve_ik_batch` run from the grid's start poses, in
        row-major order: start ``k`` is cell ``(k // shape[1], k % shape[1])``, row = φ₂,
        column = φ₁ (as ``np.meshgrid(phi1s, phi2s)`` gives them).
    shape : (int, int)
        (number of φ₂ values, number of φ₁ values).
    extent : (float, float, float, float)
        (φ₁ min, φ₁ max, φ₂ min, φ₂ max) of the grid, for the axes.
    elbow : int
        See :func:`~lecture_lib.analysis.basin_labels`.
    title : str, optional

    Returns
    -------
    dict
        ``"image"``: the AxesImage, whose array is ``basin_labels(...)`` in ``shape``.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import planar_arm, solve_ik_batch
    >>> arm = planar_arm([1.0, 1.0])
    >>> P1, P2 = np.meshgrid([-1.0, 1.0], [-1.0, 1.0])
    >>> starts = np.column_stack([P1.ravel(), P2.ravel()])
    >>> rs = solve_ik_batch(arm, np.tile([1.2, 0.8], (4, 1)), phi0=starts)
    >>> fig, ax = plt.subplots()
    >>> draw_basins(ax, rs, (2, 2), (-1, 1, -1, 1))["image"].get_array().shape
    (2, 2)
    >>> plt.close(fig)
    """
    cmap = ListedColormap([c for _, c in BASIN_CLASSES])
    image = ax.imshow(np.zeros(shape, dtype=int), origin="lower", extent=extent, cmap=cmap,
                      vmin=-0.5, vmax=len(BASIN_CLASSES) - 0.5, interpolation="nearest",
                      aspect="auto")
    artists: BasinArtists = {"image": image}
    update_basins(artists, result, shape, elbow=elbow)
    ax.set_xlabel("start φ₁")
    ax.set_ylabel("start φ₂")
    if title is not None:
        ax.set_title(title, fontsize="medium")
    return artists


def update_basins(artists: BasinArtists, result: IKBatchResult, shape: tuple[int, int], *,
                  elbow: int = 1) -> NDArray[np.int_]:
    """Recolour the picture of :func:`draw_basins` for another batch of solves (e.g. another
    method from the same grid), in place; returns the labels drawn, in ``shape``."""
    labels = analysis.basin_labels(result.status, result.phi, elbow=elbow).reshape(shape)
    artists["image"].set_data(labels)
    return labels


class BasinLegend(TypedDict):
    """What :func:`draw_basin_legend` made."""

    legend: Legend
    patches: list[Patch]


def draw_basin_legend(ax: Axes, classes: list[int] | range | None = None) -> BasinLegend:
    """Turn ``ax`` into the legend of :func:`draw_basins` (one patch per class).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        An axes to give up for the legend (its frame is hidden).
    classes : sequence of int, optional
        Which classes of :data:`BASIN_CLASSES` to list (default: all).

    Returns
    -------
    dict
        ``"legend"``: the Legend; ``"patches"``: its handles, in order.
    """
    classes = range(len(BASIN_CLASSES)) if classes is None else classes
    patches = [Patch(color=BASIN_CLASSES[k][1], label=BASIN_CLASSES[k][0]) for k in classes]
    ax.set_axis_off()
    legend = ax.legend(handles=patches, loc="center", fontsize="small", frameon=False)
    return {"legend": legend, "patches": patches}


class DLSFilterArtists(TypedDict):
    """What :func:`draw_dls_filter` made."""

    filter: Line2D
    inverse: Line2D
    cap: Line2D
    sigmas: Line2D


def draw_dls_filter(ax: Axes, lam: float, sigmas: ArrayLike = (), *,
                    sigma_range: tuple[float, float] = (1e-3, 10.0), n: int = 400,
                    color: ColorType = PALETTE[0], legend: bool = True) -> DLSFilterArtists:
    """DLS's gain σ/(σ² + λ²) against σ (log-log), J⁺'s 1/σ and the cap 1/(2λ).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    lam : float
        λ > 0.
    sigmas : array_like, shape (K,)
        Singular values to mark on the filter's curve, e.g. J's at a pose (a σ = 0 has
        no place on a log axis and is left out).
    sigma_range : (float, float)
        The σ axis.
    n : int
        Points of each curve.
    color : color
        The filter's and the marks' colour.
    legend : bool

    Returns
    -------
    dict
        ``"filter"`` (the curve), ``"inverse"`` (1/σ, fixed), ``"cap"`` (the horizontal line
        at 1/(2λ)), ``"sigmas"`` (markers at (σᵢ, gain)); move them with
        :func:`update_dls_filter`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> artists = draw_dls_filter(ax, 0.1, sigmas=[0.1, 2.0])
    >>> np.round(artists["sigmas"].get_ydata(), 3).tolist(), list(artists["cap"].get_ydata())
    ([5.0, 0.499], [5.0, 5.0])
    >>> plt.close(fig)
    """
    s = np.geomspace(sigma_range[0], sigma_range[1], n)
    (inverse,) = ax.plot(s, 1.0 / s, color="black", linestyle="--", linewidth=1.2,
                         label="1/σ (pinv)")
    (curve,) = ax.plot(s, np.ones_like(s), color=color, linewidth=2.2,
                       label="σ/(σ² + λ²) (dls)")
    cap = ax.axhline(1.0, color=color, linestyle=":", linewidth=1.2, label="cap 1/(2λ)")
    (marks,) = ax.plot([], [], linestyle="none", marker="o", markersize=8, color=color,
                       markeredgecolor="black", label="σᵢ of J", zorder=4)
    artists: DLSFilterArtists = {"filter": curve, "inverse": inverse, "cap": cap,
                                 "sigmas": marks}
    update_dls_filter(artists, lam, sigmas)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(*sigma_range)
    ax.set_xlabel("singular value σ")
    ax.set_ylabel("gain: |ΔΦ| per unit of Δe")
    ax.grid(True, which="major", alpha=0.3)
    if legend:
        ax.legend(fontsize=9, loc="upper right")
    return artists


def update_dls_filter(artists: DLSFilterArtists, lam: float, sigmas: ArrayLike = ()
                      ) -> FloatArray:
    """Redraw :func:`draw_dls_filter` for another λ and σᵢ, in place; returns the gains at
    the σᵢ (σ/(σ² + λ²), including those of σ = 0, which are not drawn)."""
    s = np.asarray(artists["filter"].get_xdata(), dtype=float)
    artists["filter"].set_ydata(analysis.dls_gain(s, lam))
    artists["cap"].set_ydata([0.5 / lam, 0.5 / lam])
    sigmas = np.asarray(sigmas, dtype=float).ravel()
    gains = analysis.dls_gain(sigmas, lam)
    shown = sigmas > 1e-12 * sigmas.max(initial=0.0)  # a σ = 0 is off the log axis
    artists["sigmas"].set_data(sigmas[shown], gains[shown])
    return gains

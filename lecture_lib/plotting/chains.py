"""Chains and Jacobians: arms in 2-D and 3-D, shadows, arrows, Jacobian columns, ellipses.

On a plain axes a chain is drawn in the xy-plane (a planar arm, or a spatial chain seen
from above); on an ``Axes3D`` it is drawn in 3-D. Every ``draw_X`` makes its artists and
fills them with ``update_X``, which reads the chain's public kinematics
(``joint_positions``, ``end_effector``, ``jacobian``) and nothing else.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypedDict

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import is_color_like
from matplotlib.lines import Line2D
from matplotlib.quiver import Quiver
from matplotlib.text import Text
from matplotlib.typing import ColorType
from numpy.typing import ArrayLike

from .. import analysis
from ..chain import Chain
from .common import (
    PALETTE,
    FloatArray,
    as_points,
    as_xyz,
    draw_points,
    in_axes_dim,
    include_in_view,
    is_3d,
    line_points,
    new_line,
    set_line,
)


# --- the chain and its shadow -------------------------------------------------------------
def _chain_points(ax: Axes, chain: Chain, phi: ArrayLike) -> FloatArray:
    """``chain.joint_positions(phi)`` in the axes' dimension: (M + 1, 3) on 3-D axes, else
    the xy-plane, (M + 1, 2)."""
    return in_axes_dim(ax, chain.joint_positions(phi))


def draw_chain(ax: Axes, chain: Chain, phi: ArrayLike, *, color: ColorType = PALETTE[0],
               linewidth: float = 3.0, markersize: float = 7.0, alpha: float = 1.0,
               label: str | None = None, base: bool = True, tip: bool = True,
               zorder: float = 3) -> dict[str, Line2D]:
    """Draw a chain in pose ``phi``: links, joints, base and end effector.

    The vertices are ``chain.joint_positions(phi)``: every pivot r'ᵢ, then the end
    effector e.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or mpl_toolkits.mplot3d.Axes3D
    chain : Chain
        A ``Chain`` or a ``planar_arm``.
    phi : array_like, shape (M,)
        Φ, the joint DOF values.
    color : color
        The links' and joints' color.
    linewidth, markersize, alpha : float
        Line width of the links, size of the joint markers, opacity of everything.
    label : str, optional
        Legend label for the links.
    base, tip : bool
        Draw the base (a black square) and the end effector (a red dot).
    zorder : float

    Returns
    -------
    dict
        ``"links"``: the line through all M + 1 vertices; ``"joints"``: markers at the M
        pivots; ``"base"``, ``"tip"`` (when drawn): markers at r'₁ and at e. Every value
        is a ``Line2D`` (a 3-D ``Line3D`` on an Axes3D); move them with :func:`update_chain`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import planar_arm
    >>> fig, ax = plt.subplots()
    >>> arm = planar_arm([1.0, 1.0])
    >>> artists = draw_chain(ax, arm, [0.0, np.pi / 2])
    >>> sorted(artists)
    ['base', 'joints', 'links', 'tip']
    >>> np.round(np.column_stack(artists["links"].get_data()), 12) + 0.0
    array([[0., 0.],
           [1., 0.],
           [1., 1.]])
    >>> plt.close(fig)
    """
    common = {"alpha": alpha, "zorder": zorder}
    marker = {"linestyle": "none", "markersize": markersize}
    artists = {
        "links": new_line(ax, color=color, linewidth=linewidth, solid_capstyle="round",
                          label=label, **common),
        "joints": new_line(ax, marker="o", markerfacecolor="white", markeredgecolor=color,
                           markeredgewidth=2, **marker, **common),
    }
    if base:
        artists["base"] = new_line(ax, linestyle="none", marker="s",
                                   markersize=1.6 * markersize, color="black", alpha=alpha,
                                   zorder=zorder - 0.1)
    if tip:
        artists["tip"] = new_line(ax, marker="o", color=PALETTE[3], **marker, **common)
    include_in_view(ax, update_chain(artists, chain, phi))
    return artists


def update_chain(artists: dict[str, Line2D], chain: Chain, phi: ArrayLike) -> FloatArray:
    """Move the artists of :func:`draw_chain` to pose ``phi``, in place.

    Parameters
    ----------
    artists : dict
        What :func:`draw_chain` returned.
    chain : Chain
    phi : array_like, shape (M,)

    Returns
    -------
    ndarray, shape (M + 1, 2) or (M + 1, 3)
        The vertices now drawn (``chain.joint_positions(phi)`` in the axes' dimension).
    """
    points = _chain_points(artists["links"].axes, chain, phi)  # type: ignore[arg-type]
    set_line(artists["links"], points)
    set_line(artists["joints"], points[:-1])
    if "base" in artists:
        set_line(artists["base"], points[:1])
    if "tip" in artists:
        set_line(artists["tip"], points[-1:])
    return points


def draw_shadow(ax: Axes, chain: Chain, phi: ArrayLike, *, color: ColorType = "0.75",
                linewidth: float = 2.0, **options: Any) -> Line2D:
    """The chain's shadow on the floor of an Axes3D: its vertices with z set to the lowest z.

    A 3-D chain is hard to read on a flat screen; its shadow on the floor tells where it is
    over the xy-plane. Call :func:`frame_chain` first, so the floor is where it stays.

    Returns
    -------
    Line3D
        Move it with :func:`update_shadow`.
    """
    line = new_line(ax, color=color, linewidth=linewidth, marker="o", markersize=3, zorder=1,
                    **options)
    update_shadow(line, chain, phi)
    return line


def update_shadow(line: Line2D, chain: Chain, phi: ArrayLike) -> None:
    """Move the shadow of :func:`draw_shadow` to pose ``phi``."""
    points = as_xyz(chain.joint_positions(phi)).copy()
    points[:, 2] = line.axes.get_zlim()[0]  # type: ignore[union-attr]
    set_line(line, points)


def frame_chain(ax: Axes, chain: Chain, *, margin: float = 0.15, grid: bool = True) -> None:
    """Fix the axes' limits so ``chain`` fits in every pose, with equal scales.

    The limits are a box of half-width ``reach + margin`` about the base (in 3-D a cube,
    with labelled x, y, z axes), so the view does not jump as a slider moves the chain.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    chain : Chain
    margin : float
        Extra room beyond the chain's reach (``chain.reach``), in chain units.
    grid : bool
    """
    reach = chain.reach
    half = (reach if np.isfinite(reach) else 2.0) + margin
    base = chain.base
    ax.set_xlim(base[0] - half, base[0] + half)
    ax.set_ylim(base[1] - half, base[1] + half)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if is_3d(ax):
        z = base[2] if len(base) == 3 else 0.0
        ax.set_zlim(z - half, z + half)  # type: ignore[attr-defined]
        ax.set_box_aspect((1, 1, 1), zoom=1.1)  # type: ignore[arg-type, call-arg]
        ax.locator_params(nbins=5)
        ax.set_zlabel("z")  # type: ignore[attr-defined]
    else:
        ax.set_aspect("equal", adjustable="box")
        ax.grid(grid, alpha=0.3)


def draw_workspace(ax: Axes, chain: Chain, *, inner: bool = True, n: int = 181,
                   **options: Any) -> list[Line2D]:
    """The circles about the base that bound a hinge arm's workspace (seen from above).

    Radii from :attr:`Chain.shell <lecture_lib.chain.Chain.shell>`: the outer circle, the reach;
    with ``inner``, also the inner one (when it is not a point), inside which no goal can
    be reached.

    Returns
    -------
    list of Line2D
        The outer circle, then the inner one.
    """
    t = np.linspace(0.0, 2.0 * np.pi, n)
    center = chain.base
    radius_in, radius_out = chain.shell
    radii = [radius_out] + ([radius_in] if inner and radius_in > 0 else [])
    return [ax.plot(center[0] + r * np.cos(t), center[1] + r * np.sin(t), **options)[0]
            for r in radii]


# --- arrows -------------------------------------------------------------------------------
class VectorArtists(TypedDict):
    """What :func:`draw_vectors` made: one Quiver (2-D) or one Line3D per arrow (3-D)."""

    arrows: Quiver | list[Line2D]
    labels: list[Text]


def _arrow_polyline(start: FloatArray, vector: FloatArray, head: float = 0.2) -> FloatArray:
    """One 3-D arrow as a polyline: the shaft, a gap (NaN), then the two barbs of the head.

    Rows: start, end, NaN, barb, end, barb; ``rows[1] - rows[0]`` is the vector.
    """
    end = start + vector
    length = np.linalg.norm(vector)
    if length < 1e-12:
        return np.vstack([start, end, np.full(3, np.nan), end, end, end])
    d = vector / length
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    side = np.cross(d, helper)
    side /= np.linalg.norm(side)
    size = head * min(float(length), 1.0)
    back = end - size * d
    return np.vstack([start, end, np.full(3, np.nan), back + 0.5 * size * side, end,
                      back - 0.5 * size * side])


def _label_position(start: FloatArray, vector: FloatArray, gap: float = 0.08) -> FloatArray:
    """Where an arrow's label goes: ``gap`` (data units) past its head."""
    length = np.linalg.norm(vector)
    position: FloatArray = start + vector * (1.0 + gap / length if length > 1e-12 else 1.0)
    return position


def _label_alignment(vector: FloatArray) -> str:
    """Left-align a label past an arrow pointing right, right-align one pointing left."""
    x, length = vector[0], np.linalg.norm(vector)
    return "left" if x > 0.3 * length else "right" if x < -0.3 * length else "center"


def _colors(colors: ColorType | Sequence[ColorType] | None, K: int) -> list[ColorType]:
    if colors is None:
        return [PALETTE[(k + 1) % len(PALETTE)] for k in range(K)]
    if is_color_like(colors):  # one color for every arrow
        return [colors] * K  # type: ignore[list-item]
    return list(colors)  # type: ignore[arg-type]


def _new_vectors(ax: Axes, K: int, *, colors: ColorType | Sequence[ColorType] | None,
                 labels: Sequence[str] | None, label: str | None, width: float,
                 zorder: float) -> VectorArtists:
    """K arrows (and their labels), not yet placed: :func:`update_vectors` places them."""
    colors = _colors(colors, K)
    arrows: Quiver | list[Line2D]
    if is_3d(ax):
        arrows = [new_line(ax, color=c, linewidth=2.5, zorder=zorder,
                           label=label if k == 0 else None) for k, c in enumerate(colors)]
    else:  # ax.quiver, but the unplaced arrows must not count for the data limits
        zeros = np.zeros(K)
        arrows = Quiver(ax, zeros, zeros, zeros, zeros, color=colors, angles="xy",
                        scale_units="xy", scale=1.0, width=width, zorder=zorder, label=label)
        ax.add_collection(arrows, autolim=False)
    texts = []
    for k, text in enumerate(labels or []):
        style: dict[str, Any] = {"color": colors[k], "fontsize": 11, "va": "center",
                                 "zorder": zorder}
        if is_3d(ax):
            texts.append(ax.text(0.0, 0.0, 0.0, text, **style))  # type: ignore[arg-type]
        else:
            texts.append(ax.text(0.0, 0.0, text, **style))
    return {"arrows": arrows, "labels": texts}


def _show_vectors(ax: Axes, artists: VectorArtists) -> VectorArtists:
    """Grow the axes' data limits to hold every arrow, tail and tip."""
    arrows = artists["arrows"]
    if isinstance(arrows, list):
        ends = [line_points(line)[:2] for line in arrows]  # tail and tip
        include_in_view(ax, np.vstack(ends) if ends else np.zeros((0, 3)))
    else:
        starts = np.asarray(arrows.get_offsets(), dtype=float)
        tips = starts + np.column_stack([arrows.U, arrows.V])
        include_in_view(ax, np.vstack([starts, tips]))
    return artists


def draw_vectors(ax: Axes, starts: ArrayLike, vectors: ArrayLike, *,
                 colors: ColorType | Sequence[ColorType] | None = None,
                 labels: Sequence[str] | None = None, label: str | None = None,
                 width: float = 0.012, zorder: float = 4) -> VectorArtists:
    """Arrows from ``starts[k]`` to ``starts[k] + vectors[k]``, drawn to the axes' scale.

    On a plain axes the arrows are one ``Quiver`` in data units (length = |vector|); on an
    Axes3D each arrow is a polyline (shaft and head).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    starts : array_like, shape (K, 2) or (K, 3), or one start (2,) or (3,)
        Where each arrow starts (on a plain axes only x and y are used).
    vectors : array_like, shape (K, 2) or (K, 3)
        Each arrow's vector, in data units (no rescaling).
    colors : color or sequence of colors, optional
        One for all, or one per arrow; default ``C1``, ``C2``, ...
    labels : sequence of str, optional
        Text written just past each arrow's head (e.g. ``r"$\\partial e/\\partial\\phi_1$"``).
    label : str, optional
        Legend label of the arrows (in 3-D, of the first arrow).
    width : float
        Shaft width of the 2-D arrows, as a fraction of the axes' width.
    zorder : float

    Returns
    -------
    dict
        ``"arrows"``: on a plain axes one ``Quiver`` (``get_offsets()`` are the starts,
        ``U``, ``V`` the vectors); on an Axes3D a list of one ``Line3D`` per arrow whose
        first two vertices are the start and the end. ``"labels"``: a list of ``Text``.
        Move them with :func:`update_vectors`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> q = draw_vectors(ax, [0.0, 0.0], [1.0, 2.0], colors="C0")["arrows"]
    >>> q.get_offsets().tolist(), q.U.tolist(), q.V.tolist()
    ([[0.0, 0.0]], [1.0], [2.0])
    >>> plt.close(fig)
    """
    artists = _new_vectors(ax, len(as_points(vectors)), colors=colors, labels=labels,
                           label=label, width=width, zorder=zorder)
    update_vectors(artists, starts, vectors)
    return _show_vectors(ax, artists)


def update_vectors(artists: VectorArtists, starts: ArrayLike, vectors: ArrayLike) -> None:
    """Move the arrows (and labels) of :func:`draw_vectors` in place.

    Parameters
    ----------
    artists : dict
        What :func:`draw_vectors` returned.
    starts, vectors : array_like, shape (K, 2) or (K, 3)
    """
    arrows = artists["arrows"]
    if isinstance(arrows, list):  # 3-D: one polyline per arrow
        starts, vectors = as_xyz(starts), as_xyz(vectors)
        for line, s, v in zip(arrows, starts, vectors, strict=True):
            set_line(line, _arrow_polyline(s, v))
    else:
        starts, vectors = as_points(starts)[:, :2], as_points(vectors)[:, :2]
        arrows.set_offsets(starts)
        arrows.set_UVC(vectors[:, 0], vectors[:, 1])
    for text, s, v in zip(artists["labels"], starts, vectors, strict=False):
        where = _label_position(s, v)
        if hasattr(text, "set_position_3d"):
            text.set_position_3d(where)
        else:
            text.set_position((float(where[0]), float(where[1])))
        text.set_horizontalalignment(_label_alignment(v))  # type: ignore[arg-type]


# --- the Jacobian: its columns and its ellipse --------------------------------------------
def draw_jacobian_columns(ax: Axes, chain: Chain, phi: ArrayLike, *, scale: float = 1.0,
                          labels: bool = True,
                          colors: Sequence[ColorType] | None = None) -> VectorArtists:
    """The columns ∂e/∂φᵢ of ``chain.jacobian(phi)`` as arrows at the end effector.

    Each arrow shows how e moves per unit increase of one φᵢ (scaled by ``scale``).

    Parameters
    ----------
    ax : matplotlib.axes.Axes or Axes3D
    chain : Chain
    phi : array_like, shape (M,)
    scale : float
        Arrow length per unit of ∂e/∂φᵢ.
    labels : bool
        Label each arrow ∂e/∂φᵢ.
    colors : sequence of colors, optional

    Returns
    -------
    dict
        As :func:`draw_vectors`; move them with :func:`update_jacobian_columns`.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from lecture_lib import planar_arm
    >>> arm, (fig, ax) = planar_arm([1.0, 1.0]), plt.subplots()
    >>> q = draw_jacobian_columns(ax, arm, [0.0, np.pi / 2])["arrows"]
    >>> np.round(np.vstack([q.U, q.V]), 12) + 0.0  # = arm.jacobian(phi)
    array([[-1., -1.],
           [ 1.,  0.]])
    >>> plt.close(fig)
    """
    names = [rf"$\partial e/\partial\phi_{i + 1}$" for i in range(chain.dof)] if labels else None
    artists = _new_vectors(ax, chain.dof, colors=colors, labels=names, label=None, width=0.012,
                           zorder=4)
    update_jacobian_columns(artists, chain, phi, scale=scale)
    return _show_vectors(ax, artists)


def update_jacobian_columns(artists: VectorArtists, chain: Chain, phi: ArrayLike, *,
                            scale: float = 1.0) -> FloatArray:
    """Move the arrows of :func:`draw_jacobian_columns` to pose ``phi``; returns J."""
    e, J = chain.end_effector(phi), np.asarray(chain.jacobian(phi), dtype=float)
    update_vectors(artists, np.tile(e, (chain.dof, 1)), scale * J.T)  # column i at e
    return J


def draw_manipulability(ax: Axes, J: ArrayLike, center: ArrayLike, *, n: int = 121,
                        color: ColorType = PALETTE[4], **options: Any) -> Line2D:
    """The manipulability ellipse {J u : |u| = 1} drawn at ``center`` (usually e).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    J : array_like, shape (2, M)
    center : array_like, shape (2,)
    n : int
        Number of points on the ellipse.
    color : color
    **options
        Passed to ``ax.plot``.

    Returns
    -------
    matplotlib.lines.Line2D
        Its vertices are :func:`~lecture_lib.analysis.manipulability_ellipse`; move it
        with :func:`update_manipulability`.
    """
    options = {"linewidth": 1.5, "linestyle": "--", **options}
    (line,) = ax.plot(np.full(n, np.nan), np.full(n, np.nan), color=color, **options)
    include_in_view(ax, update_manipulability(line, J, center))
    return line


def update_manipulability(line: Line2D, J: ArrayLike, center: ArrayLike) -> FloatArray:
    """Move the ellipse of :func:`draw_manipulability`; returns its new points."""
    points = analysis.manipulability_ellipse(J, center, len(line_points(line)))
    set_line(line, points)
    return points


def draw_goal_marker(ax: Axes, goal: ArrayLike, *, color: ColorType = PALETTE[2],
                     marker: str = "*", markersize: float = 16, **options: Any) -> Line2D:
    """The goal g as a star (2-D or 3-D), on top of the arm.

    :func:`~lecture_lib.plotting.draw_points` with the goal's look; move it with
    :func:`~lecture_lib.plotting.update_points`.
    """
    options = {"zorder": 5, **options}
    return draw_points(ax, goal, color=color, marker=marker, markersize=markersize,
                       markeredgecolor="black", **options)

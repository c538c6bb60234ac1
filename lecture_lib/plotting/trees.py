"""Trees with several end effectors, the null space, and FABRIK's passes, as artists.

Like every drawer in :mod:`lecture_lib.plotting`, each function takes an ``ax`` and options
and returns the artists it made; ``update_X`` moves them in place. The numbers come from
:class:`~lecture_lib.tree.Tree` (``joint_positions``, ``branch_joints``) and the chains.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from numpy.typing import ArrayLike

from .._validation import FloatArray
from ..tree import Tree
from .common import PALETTE, in_axes_dim, include_in_view, new_line, set_line

#: One colour and one line style per end effector (Okabe-Ito blue and vermilion, then
#: more), so the two arms of the Y tree differ in greyscale too.
TIP_STYLES: tuple[dict[str, Any], ...] = (
    {"color": "#0072B2", "linestyle": "-"},
    {"color": "#D55E00", "linestyle": "--"},
    {"color": "#009E73", "linestyle": "-."},
    {"color": "#CC79A7", "linestyle": ":"},
)

#: Colours and line styles for the methods of :data:`lecture_lib.ik.MORE_METHODS` and their
#: rivals, where :data:`~lecture_lib.plotting.solvers.METHOD_COLORS` has none (Okabe-Ito).
MORE_METHOD_STYLES: dict[str, dict[str, Any]] = {
    "dls": {"color": "#0072B2", "linestyle": "-", "marker": "o"},
    "sdls": {"color": "#E69F00", "linestyle": "--", "marker": "s"},
    "fabrik": {"color": "#009E73", "linestyle": "-.", "marker": "^"},
    "ccd": {"color": "#CC79A7", "linestyle": ":", "marker": "D"},
}


def tree_branches(tree: Tree, phi: ArrayLike) -> list[FloatArray]:
    """The points to draw for each end effector k: the pivots on its path from the base,
    then e_k; a list of K arrays of shape (len(path) + 1, 3)."""
    points = tree.joint_positions(phi)
    M = tree.dof
    return [points[[*tree.branch_joints(k), M + k]] for k in range(tree.tip_count)]


def draw_tree(ax: Axes, tree: Tree, phi: ArrayLike, *, linewidth: float = 3.0,
              markersize: float = 6.0, styles: Sequence[Mapping[str, Any]] = TIP_STYLES,
              alpha: float = 1.0, zorder: float = 3) -> dict[str, Any]:
    """Draw a tree in pose ``phi``: one path per end effector, the joints, the base, the tips.

    Parameters
    ----------
    ax : Axes3D (or a plain Axes: then x and y are drawn)
    tree : Tree
    phi : array_like, shape (M,)
    linewidth, markersize, alpha, zorder : float
    styles : sequence of dict
        Line properties per end effector (default :data:`TIP_STYLES`); the shared trunk is
        drawn by each branch that passes through it.

    Returns
    -------
    dict
        ``"branches"``: K lines, from the base through the pivots to e_k; ``"joints"``:
        markers at the M pivots; ``"base"``: the first pivot; ``"tips"``: K markers at the
        e_k. Move them with :func:`update_tree`.
    """
    K = tree.tip_count
    if len(styles) < K:
        raise ValueError(f"styles must hold one style per end effector ({K}), got {len(styles)}")
    common = {"alpha": alpha, "zorder": zorder}
    artists: dict[str, Any] = {
        "branches": [new_line(ax, linewidth=linewidth, solid_capstyle="round",
                              label=f"to e{k + 1}", **{**dict(styles[k]), **common})
                     for k in range(K)],
        "joints": new_line(ax, linestyle="none", marker="o", markersize=markersize,
                           markerfacecolor="white", markeredgecolor="0.2",
                           markeredgewidth=1.5, alpha=alpha, zorder=zorder + 0.1),
        "base": new_line(ax, linestyle="none", marker="s", markersize=1.6 * markersize,
                         color="black", alpha=alpha, zorder=zorder - 0.1),
        "tips": [new_line(ax, linestyle="none", marker="o", markersize=markersize + 1,
                          color=styles[k]["color"], markeredgecolor="black",
                          alpha=alpha, zorder=zorder + 0.2) for k in range(K)],
    }
    include_in_view(ax, update_tree(artists, tree, phi))
    return artists


def update_tree(artists: Mapping[str, Any], tree: Tree, phi: ArrayLike) -> FloatArray:
    """Move the artists of :func:`draw_tree` to pose ``phi``; returns the points drawn,
    ``tree.joint_positions(phi)`` (M + K, 3)."""
    points = tree.joint_positions(phi)
    M = tree.dof
    for k, line in enumerate(artists["branches"]):
        set_line(line, _in_dim(line, points[[*tree.branch_joints(k), M + k]]))
    set_line(artists["joints"], _in_dim(artists["joints"], points[:M]))
    set_line(artists["base"], _in_dim(artists["base"], points[:1]))
    for k, line in enumerate(artists["tips"]):
        set_line(line, _in_dim(line, points[M + k: M + k + 1]))
    return points


def _in_dim(line: Line2D, points: FloatArray) -> FloatArray:
    return in_axes_dim(line.axes, points)  # type: ignore[arg-type]


def draw_tree_goals(ax: Axes, goals: ArrayLike, *, styles: Sequence[Mapping[str, Any]] = TIP_STYLES,
                    markersize: float = 16.0) -> list[Line2D]:
    """One star per goal g_k, in its end effector's colour with a black edge; a list of K
    lines, moved by :func:`update_tree_goals`."""
    g = np.atleast_2d(np.asarray(goals, dtype=float))
    lines = [new_line(ax, linestyle="none", marker="*", markersize=markersize,
                      color=styles[k]["color"], markeredgecolor="black", zorder=5)
             for k in range(len(g))]
    update_tree_goals(lines, g)
    include_in_view(ax, g)
    return lines


def update_tree_goals(lines: Sequence[Line2D], goals: ArrayLike) -> None:
    """Move the stars of :func:`draw_tree_goals` to ``goals`` (K, 3) (or (K, 2))."""
    g = np.atleast_2d(np.asarray(goals, dtype=float))
    if len(g) != len(lines):
        raise ValueError(f"goals must hold one goal per star ({len(lines)}), got {len(g)}")
    for line, point in zip(lines, g, strict=True):
        set_line(line, _in_dim(line, point[None]))


def draw_fabrik_passes(axes: Sequence[Axes], points: ArrayLike, goal: ArrayLike
                       ) -> dict[str, Any]:
    """FABRIK's one iteration in three panels: before, after the backward pass, after the
    forward pass.

    Parameters
    ----------
    axes : sequence of 3 Axes
    points : array_like, shape (3, M + 1, 2)
        The joint positions p₀ … p_M before, after the backward pass and after the
        forward pass (see :func:`fabrik_stages`).
    goal : array_like, shape (2,)

    Returns
    -------
    dict
        ``"chains"``: the three polylines; ``"ghosts"``: the stage before each, drawn thin.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 3 or pts.shape[0] != 3 or pts.shape[2] != 2:
        raise ValueError(f"points must have shape (3, M + 1, 2), got {pts.shape}")
    g = np.asarray(goal, dtype=float)
    titles = ("before", "backward pass: from g to the base", "forward pass: from the base out")
    chains, ghosts = [], []
    for k, ax in enumerate(axes):
        if k:
            ghosts.append(ax.plot(*pts[k - 1].T, color="0.6", linewidth=1.5, linestyle=":",
                                  marker="o", markersize=4, label="stage before")[0])
        chains.append(ax.plot(*pts[k].T, color="#009E73", linewidth=3, marker="o",
                              markerfacecolor="white", markeredgecolor="#009E73",
                              label="joint positions p_i")[0])
        ax.plot(*pts[k][0], marker="s", color="black", markersize=9, linestyle="none",
                label="p_0, the first joint")
        ax.plot(*pts[0][0], marker="+", color="#D55E00", markersize=16, markeredgewidth=2,
                linestyle="none", label="the base", zorder=6)
        ax.plot(*g, marker="*", color="#E69F00", markeredgecolor="black", markersize=16,
                linestyle="none", label="goal g", zorder=5)
        ax.set_title(titles[k], fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.grid(True, alpha=0.3)
    return {"chains": chains, "ghosts": ghosts}


def fabrik_stages(lengths: ArrayLike, points: ArrayLike, goal: ArrayLike,
                  base: ArrayLike) -> FloatArray:
    """The joint positions of one plain FABRIK iteration (no limits), stage by stage.

    Backward: p_M ← g, then pᵢ ← p_{i+1} + lᵢ (pᵢ − p_{i+1}) / |pᵢ − p_{i+1}|; forward:
    p₀ ← base, then p_{i+1} ← pᵢ + lᵢ (p_{i+1} − pᵢ) / |p_{i+1} − pᵢ|.

    Returns
    -------
    ndarray, shape (3, M + 1, 2)
        Before, after the backward pass, after the forward pass.
    """
    lengths = np.asarray(lengths, dtype=float)
    p = np.array(points, dtype=float)
    if p.shape != (len(lengths) + 1, 2):
        raise ValueError(f"points must have shape ({len(lengths) + 1}, 2), got {p.shape}")
    stages = [p.copy()]
    M = len(lengths)
    p[M] = goal
    for i in reversed(range(M)):
        d = p[i] - p[i + 1]
        p[i] = p[i + 1] + lengths[i] * d / np.linalg.norm(d)
    stages.append(p.copy())
    p[0] = np.asarray(base, dtype=float)[:2]
    for i in range(M):
        d = p[i + 1] - p[i]
        p[i + 1] = p[i] + lengths[i] * d / np.linalg.norm(d)
    stages.append(p.copy())
    return np.array(stages)


def draw_method_curves(ax: Axes, errors: Mapping[str, ArrayLike], *,
                       styles: Mapping[str, Mapping[str, Any]] = MORE_METHOD_STYLES,
                       floor: float = 1e-12) -> dict[str, Line2D]:
    """|g − e| per iteration for each method, on a log axis, each with its own colour,
    line style and marker (:data:`MORE_METHOD_STYLES`); labelled axes and a legend."""
    lines = {}
    for i, (name, errs) in enumerate(errors.items()):
        y = np.maximum(np.asarray(errs, dtype=float), floor)
        style = dict(styles.get(name, {"color": PALETTE[i % len(PALETTE)]}))
        lines[name] = ax.plot(np.arange(len(y)), y, label=name, markersize=4, linewidth=2,
                              **style)[0]
    ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.set_ylabel("|g − e|")
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=9)
    return lines

"""Coordinate frames in 3-D: the end effector's orientation R_e and the goal's R_g.

A frame is drawn as its three axes from its origin: x, y and z, each a line in its own
colour and style (so a greyscale print still tells them apart) with a letter at its tip.
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.text import Text
from numpy.typing import ArrayLike

from .._validation import FloatArray, as_array, as_float
from .common import new_line, set_line

#: The axes' colours (Okabe-Ito vermillion, bluish green, blue) and line styles.
FRAME_STYLES = (("#D55E00", "-"), ("#009E73", "--"), ("#0072B2", ":"))


class FrameArtists(TypedDict):
    axes: list[Line2D]
    labels: list[Text]
    length: float


def draw_frame(ax: Axes, T: ArrayLike, *, length: float = 0.1, label: str = "",
               linewidth: float = 2.5, alpha: float = 1.0,
               color: str | None = None) -> FrameArtists:
    """The frame T (4x4): from its origin, its x, y and z axes, ``length`` long.

    Parameters
    ----------
    ax : Axes3D
    T : array_like, shape (4, 4)
        E.g. ``chain.end_frame(phi)`` or a goal frame from ``ll.goal_frame``.
    length : float
    label : str
        Written after the axis letters, e.g. ``"e"`` gives x_e, y_e, z_e.
    linewidth, alpha : float
    color : str, optional
        One colour for all three axes (they keep their line styles), e.g. grey for a goal.

    Returns
    -------
    dict
        ``axes`` (three lines), ``labels`` (three texts), ``length``; move them with
        :func:`update_frame`.
    """
    length = as_float("length", length, positive=True)
    colors = [color or own for own, _ in FRAME_STYLES]
    lines = [new_line(ax, color=colors[k], linestyle=style, linewidth=linewidth, alpha=alpha,
                      label=f"{'xyz'[k]}{('_' + label) if label else ''}")
             for k, (_, style) in enumerate(FRAME_STYLES)]
    suffix = f"$_{{{label}}}$" if label else ""
    texts = [ax.text(0.0, 0.0, 0.0, f"{'xyz'[k]}{suffix}", color=colors[k],  # type: ignore[arg-type]
                     fontsize=10, alpha=alpha) for k in range(3)]
    artists: FrameArtists = {"axes": lines, "labels": texts, "length": length}
    update_frame(artists, T)
    return artists


def update_frame(artists: FrameArtists, T: ArrayLike) -> FloatArray:
    """Move a frame drawn by :func:`draw_frame` to T; returns T as an array."""
    M = as_array("T", T, (4, 4))
    origin, length = M[:3, 3], artists["length"]
    for k, (line, text) in enumerate(zip(artists["axes"], artists["labels"], strict=True)):
        tip = origin + length * M[:3, k]
        set_line(line, np.array([origin, tip]))
        at = origin + 1.15 * length * M[:3, k]
        text.set_position((float(at[0]), float(at[1])))
        text.set_3d_properties(float(at[2]), None)  # type: ignore[attr-defined]
    return M

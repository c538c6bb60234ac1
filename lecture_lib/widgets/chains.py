"""Chain and Jacobian demos: forward kinematics, a planar arm's Jacobian, the 3-D Jacobian.

Each is one slider per joint wired to a chain figure (:func:`chain_demo`): the demo says
what to draw at a pose and how to move it to a new pose.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import ArrayLike, NDArray

from .. import analysis, plotting
from ..chain import Chain, Hinge, planar_arm
from .base import (
    COLOR_NAMES,
    Demo,
    View,
    check_chain,
    color_name,
    matrix_html,
    pose,
    slider,
    vector_text,
)

Pose = NDArray[np.float64]


def joint_sliders(chain: Chain, phi: ArrayLike) -> dict[str, Any]:
    """One slider ``phi1`` … ``phiM`` per joint, over its limits (default [-π, π])."""
    phi = np.asarray(phi, dtype=float)
    controls = {}
    for i in range(chain.dof):
        lo = chain.lower[i] if np.isfinite(chain.lower[i]) else -np.pi
        hi = chain.upper[i] if np.isfinite(chain.upper[i]) else np.pi
        controls[f"phi{i + 1}"] = slider(f"phi{i + 1}", float(phi[i]), float(lo), float(hi),
                                         description=f"φ{i + 1}")
    return controls


def chain_figure(chain: Chain, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    """A figure with one axes framed for ``chain``: 3-D for a spatial chain."""
    kw: dict[str, Any] = {}
    spatial = chain.e_size == 3
    if spatial:  # 3-D axes, with little margin: they need the room
        kw = {"subplot_kw": {"projection": "3d"},
              "gridspec_kw": {"left": 0.02, "right": 0.92, "bottom": 0.06, "top": 0.94}}
    fig, ax = plotting.new_figure(live=True, figsize=figsize, **kw)
    # in 3-D, a box a little smaller than the full reach: the chain shows larger, and only
    # a (nearly) stretched pose pokes out of it
    reach = chain.reach
    reach = reach if np.isfinite(reach) else 2.0
    plotting.frame_chain(ax, chain, margin=-0.2 * reach if spatial else 0.15)
    if spatial:
        ax.view_init(elev=25, azim=-60)
    return fig, ax


def chain_demo(chain: Chain, phi: Pose, *, title: str, description: str,
               figsize: tuple[float, float], draw: Callable[[Axes, Pose], dict[str, Any]],
               update: Callable[[Pose], View]) -> Demo:
    """A demo with one slider per joint: ``draw(ax, phi)`` makes the artists once,
    ``update(phi)`` moves them to the sliders' pose and returns (readout, state);
    ``description`` says what is drawn (:class:`~lecture_lib.widgets.base.Demo`)."""
    fig, ax = chain_figure(chain, figsize)
    ax.set_title(title)
    artists = draw(ax, phi)

    def on_values(**values: float) -> View:
        return update(np.array([values[f"phi{i + 1}"] for i in range(chain.dof)]))

    return Demo(fig, artists, joint_sliders(chain, phi), on_values, title=title,
                description=description)


def _what_chain(chain: Chain, capital: bool = False) -> str:
    """``"a 3-link planar arm"`` or ``"a 4-joint chain in 3-D"``, for a description."""
    what = (f"a {chain.dof}-link planar arm" if chain.e_size == 2
            else f"a {chain.dof}-joint chain in 3-D")
    return "A" + what[1:] if capital else what


def _sliders(chain: Chain, capital: bool = False) -> str:
    """``"the sliders φ1 to φ3 turn the joints"``, for a description."""
    what = ("the slider φ1 turns the joint" if chain.dof == 1
            else "the sliders φ1 and φ2 turn the joints" if chain.dof == 2
            else f"the sliders φ1 to φ{chain.dof} turn the joints")
    return "T" + what[1:] if capital else what


def fk_demo(chain: Chain | None = None, phi: ArrayLike | None = None,
            title: str = "forward kinematics") -> Demo:
    """Forward kinematics e = f(Φ): one slider per joint, the chain drawn, e in the readout.

    Parameters
    ----------
    chain : Chain, optional
        A ``planar_arm`` (drawn in the plane) or a spatial ``Chain`` (drawn in 3-D).
        Default: the 3-link planar arm ``planar_arm([1.0, 0.8, 0.6])``.
    phi : array_like, shape (M,), optional
        The starting pose. Default: 0.4 rad at every joint.
    title : str

    Returns
    -------
    Demo
        Controls ``phi1`` … ``phiM``; ``artists["chain"]`` is what
        :func:`~lecture_lib.plotting.draw_chain` made (and, in 3-D, ``artists["shadow"]``
        its shadow on the floor); ``state`` holds ``phi`` and ``e``.

    Examples
    --------
    >>> import lecture_lib as ll
    >>> demo = fk_demo(ll.planar_arm([1.0, 1.0]), phi=[0.0, 0.0])
    >>> print(demo.set(phi2=1.5).state["e"].round(3))
    [1.071 0.997]
    """
    arm: Chain = planar_arm([1.0, 0.8, 0.6]) if chain is None else chain
    spatial = arm.e_size == 3
    artists: dict[str, Any] = {}

    def draw(ax: Axes, phi: Pose) -> dict[str, Any]:
        artists["chain"] = plotting.draw_chain(ax, arm, phi)
        if spatial:
            artists["shadow"] = plotting.draw_shadow(ax, arm, phi)
        return artists

    def update(phi: Pose) -> View:
        plotting.update_chain(artists["chain"], arm, phi)
        if spatial:
            plotting.update_shadow(artists["shadow"], arm, phi)
        e = arm.end_effector(phi)
        return (f"<code>Φ = {vector_text(phi)}  →  e = f(Φ) = {vector_text(e)}</code>",
                {"phi": phi, "e": e})

    shadow = ", its shadow grey on the floor" if spatial else ""
    description = (f"{_what_chain(arm, capital=True)}: the links blue, the joints white "
                   f"circles, the base a black square and the end effector e a vermillion "
                   f"dot{shadow}. {_sliders(arm, capital=True)}.")
    return chain_demo(arm, pose(arm, phi), title=title, description=description, draw=draw,
                      update=update, figsize=(5.0, 4.5) if spatial else (5.0, 4.0))


def jacobian_demo(chain: Chain | None = None, phi: ArrayLike | None = None,
                  scale: float = 0.5, singular_tol: float = 0.05,
                  title: str | None = None) -> Demo:
    """A planar arm's Jacobian: its columns ∂e/∂φᵢ as arrows at e, and its ellipse.

    Sliders ``phi1`` … ``phiM`` move the arm. The arrows are the columns of
    ``chain.jacobian(phi)`` (times ``scale``); the dashed curve is the manipulability
    ellipse ``e + scale · {J u : |u| = 1}``, the end-effector velocities that unit joint
    speeds can produce, which flattens to a segment at a singular pose. The readout shows
    e, J and det J (for a square J; else the smallest singular value), with a warning near
    a singular pose.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: the lecture's 2-link arm ``planar_arm([1.0, 1.0])``.
    phi : array_like, shape (M,), optional
        Default: (0.5, 1.6), a bent pose.
    scale : float
        Drawing scale of the arrows and the ellipse.
    singular_tol : float
        Warn when |det J| (or the smallest singular value) is below this.
    title : str, optional
        Default: "columns of J (× 0.5) and its ellipse", with the scale.

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"columns"`` (see
        :func:`~lecture_lib.plotting.draw_jacobian_columns`) and ``"ellipse"``;
        ``state``: ``phi``, ``e``, ``J``, ``det`` (square J only), ``sigma_min``,
        ``singular``.
    """
    arm = check_chain(planar_arm([1.0, 1.0]) if chain is None else chain, 2)
    artists: dict[str, Any] = {}

    def draw(ax: Axes, phi: Pose) -> dict[str, Any]:
        artists["chain"] = plotting.draw_chain(ax, arm, phi)
        artists["columns"] = plotting.draw_jacobian_columns(ax, arm, phi, scale=scale)
        artists["ellipse"] = plotting.draw_manipulability(ax, scale * arm.jacobian(phi),
                                                          arm.end_effector(phi))
        return artists

    def update(phi: Pose) -> View:
        e = plotting.update_chain(artists["chain"], arm, phi)[-1]
        J = plotting.update_jacobian_columns(artists["columns"], arm, phi, scale=scale)
        plotting.update_manipulability(artists["ellipse"], scale * J, e)
        sigma_min = analysis.smallest_singular_value(J)
        state: dict[str, Any] = {"phi": phi, "e": e, "J": J, "sigma_min": sigma_min}
        if J.shape[0] == J.shape[1]:
            state["det"] = float(np.round(np.linalg.det(J), 12)) + 0.0  # no "-0.000"
            measure = f"det J = {state['det']:+.3f}"
            state["singular"] = abs(state["det"]) < singular_tol
        else:
            measure = f"smallest singular value = {sigma_min:.3f}"
            state["singular"] = sigma_min < singular_tol
        flag = ("<b style='color:#c00'>near a singular pose: J is (almost) not invertible</b>"
                if state["singular"] else "J is invertible")
        return (f"<code>e = {vector_text(e)}, {measure}</code> — {flag}"
                + matrix_html("J", J), state)

    names = ", ".join(f"{COLOR_NAMES[(i + 1) % len(COLOR_NAMES)]} for joint {i + 1}"
                      for i in range(arm.dof))  # draw_jacobian_columns' C1, C2, ...
    description = (f"{_what_chain(arm, capital=True)} in blue; at its end effector e, one "
                   f"labelled arrow per column ∂e/∂φ_i of J (× {scale:g}; {names}) and, "
                   f"dashed purple, the manipulability ellipse: where unit joint speeds can "
                   f"move e, flat at a singular pose. "
                   f"{_sliders(arm, capital=True)}.")
    return chain_demo(arm, pose(arm, phi, default=(0.5, 1.6)),
                      title=f"columns of J (× {scale:g}) and its ellipse"
                      if title is None else title, description=description, draw=draw,
                      update=update, figsize=(5.0, 4.2))


def _four_hinge_arm() -> Chain:
    """The base turning about z, two elbows about y and a wrist about z."""
    return Chain([Hinge(offset=(0, 0, 0), axis=(0, 0, 1)),
                  Hinge(offset=(0, 0, 0.5), axis=(0, 1, 0)),
                  Hinge(offset=(1.0, 0, 0), axis=(0, 1, 0)),
                  Hinge(offset=(0.8, 0, 0), axis=(0, 0, 1))], tip=(0.5, 0, 0))


#: The colours of the 3-D Jacobian demo's joints, joint 1 first, from the course palette
#: (:data:`~lecture_lib.plotting.PALETTE`: orange, green, black, purple, ...): neighbours
#: differ in hue and in lightness, and none is the chain's blue or the tip's vermillion.
#: (The arrows keep solid lines: a dash pattern breaks up the heads of such short arrows.)
JOINT_COLORS = tuple(plotting.PALETTE[k] for k in (1, 2, 7, 4, 5, 9, 6))


def _joint_colors(dof: int) -> list[tuple[str, str]]:
    """(colour, name) of joints 1 … dof (from the top again past the seventh)."""
    return [(c, color_name(c)) for c in (JOINT_COLORS[i % len(JOINT_COLORS)]
                                         for i in range(dof))]


def jacobian3d_demo(chain: Chain | None = None, phi: ArrayLike | None = None,
                    axis_length: float = 0.8, scale: float = 0.5,
                    title: str = "the Jacobian in 3-D") -> Demo:
    """A spatial chain's geometric Jacobian: world axes at the pivots, columns at e.

    Sliders ``phi1`` … ``phiM`` move the chain. Through each pivot r'ᵢ an arrow shows the
    world axis a'ᵢ = W_parent · aᵢ (length ``axis_length``, centred on the pivot, so that
    the base's axis, which often runs along the first link, shows below the base too; the
    axes are drawn thinner than the links, on top of them); at the end effector e, arrows
    show the columns ∂e/∂φᵢ = a'ᵢ × (e − r'ᵢ) of ``chain.jacobian(phi)`` (times
    ``scale``), in its joint's colour (:data:`JOINT_COLORS`; the legend pairs them). The
    readout prints e and J.

    Parameters
    ----------
    chain : Chain, optional
        Default: a 4-hinge arm, the base turning about z, two elbows about y and a
        wrist about z.
    phi : array_like, shape (M,), optional
        Default: (0.6, -0.5, 0.9, 0.8, 0.4, …).
    axis_length, scale : float
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"shadow"``, ``"axes"`` and ``"columns"`` (draw_vectors
        dicts, one arrow per joint; an axis arrow runs from r'ᵢ − ½ ``axis_length`` a'ᵢ to
        r'ᵢ + ½ ``axis_length`` a'ᵢ); ``state``: ``phi``, ``e``, ``J``, ``pivots``,
        ``axes``.
    """
    arm = check_chain(_four_hinge_arm() if chain is None else chain, 3)
    joints = _joint_colors(arm.dof)
    colors = [color for color, _ in joints]
    artists: dict[str, Any] = {}

    def draw(ax: Axes, phi: Pose) -> dict[str, Any]:
        # thicker links than draw_chain's 3 pt: an axis drawn along a link shows inside it
        artists["chain"] = plotting.draw_chain(ax, arm, phi, linewidth=4.5)
        artists["shadow"] = plotting.draw_shadow(ax, arm, phi)
        zeros = np.zeros((arm.dof, 3))
        artists["axes"] = plotting.draw_vectors(ax, zeros, zeros, colors=colors)
        artists["columns"] = plotting.draw_jacobian_columns(ax, arm, phi, scale=scale,
                                                            colors=colors, labels=False)
        for i, line in enumerate(artists["axes"]["arrows"]):
            line.set_linewidth(2.0)  # over the links (zorder 4 against 3), inside them
            line.set_label(rf"$a'_{i + 1}$ at $r'_{i + 1}$,  "
                           rf"$\partial e/\partial\phi_{i + 1}$ at e")
        ax.legend(loc="upper left", fontsize=10, frameon=False)
        return artists

    def update(phi: Pose) -> View:
        points = plotting.update_chain(artists["chain"], arm, phi)
        plotting.update_shadow(artists["shadow"], arm, phi)
        axes = arm.joint_axes(phi)
        plotting.update_vectors(artists["axes"], points[:-1] - 0.5 * axis_length * axes,
                                axis_length * axes)
        J = plotting.update_jacobian_columns(artists["columns"], arm, phi, scale=scale)
        e = points[-1]
        return (f"<code>e = {vector_text(e)}</code>" + matrix_html("J", J),
                {"phi": phi, "e": e, "J": J, "pivots": points[:-1], "axes": axes})

    names = ", ".join(f"{name} for joint {i + 1}" for i, (_, name) in enumerate(joints))
    description = (f"{_what_chain(arm, capital=True)}, its links blue and its shadow grey "
                   f"on the floor. An arrow centred on each pivot r'_i shows the joint's "
                   f"world axis a'_i, and an arrow of the same colour at the end effector e "
                   f"the column ∂e/∂φ_i of J (× {scale:g}): {names}. "
                   f"{_sliders(arm, capital=True)}.")
    return chain_demo(arm, pose(arm, phi, default=(0.6, -0.5, 0.9, 0.8)), title=title,
                      description=description, draw=draw, update=update, figsize=(6.0, 5.0))

"""Solver demos: the IK loop step by step, every method on one goal, an arm following a goal.

Each moves a goal g with sliders (:func:`goal_sliders`) and draws what
:func:`~lecture_lib.solve_ik` returns: its ``phi`` and ``phis``, its ``errors``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.colors import to_hex
from numpy.typing import ArrayLike

from .. import plotting
from .._validation import FloatArray
from ..chain import Chain, planar_arm
from ..ik import METHODS, default_phi0, solve_ik
from ..plotting import PALETTE
from .base import (
    Demo,
    View,
    check_chain,
    int_slider,
    iteration_axis_end,
    pose,
    slider,
    toggle,
    vector_text,
)
from .chains import chain_figure

if TYPE_CHECKING:
    from ..ik import IKResult

#: The methods the demos offer, in the order of their colors.
#: The methods the demos offer: the lecture's J⁻¹ and its four stand-ins of notebook 10.
DEMO_METHODS = METHODS


def goal_sliders(goal: ArrayLike, lo: ArrayLike, hi: ArrayLike, *, css: str = "goal_{}",
                 description: str = "g_{}") -> dict[str, Any]:
    """Sliders ``goal_x``, ``goal_y`` (, ``goal_z``) for g, with CSS classes ``ik-goal-x`` …

    ``lo`` and ``hi`` bound each component (one number for all, or one per component).
    """
    goal = np.asarray(goal, dtype=float)
    lo, hi = np.broadcast_to(lo, goal.shape), np.broadcast_to(hi, goal.shape)
    return {f"goal_{axis}": slider(css.format(axis), float(goal[k]), float(lo[k]),
                                   float(hi[k]), description=description.format(axis))
            for k, axis in enumerate("xyz"[: goal.size])}


def _goal(values: dict[str, Any]) -> FloatArray:
    return np.array([values[f"goal_{axis}"] for axis in "xyz" if f"goal_{axis}" in values])


def _planar_methods(chain: Chain, methods: Sequence[str] | None) -> list[str]:
    """The methods a planar demo offers: "inverse" only for a square J."""
    square = chain.dof == chain.e_size
    return [m for m in (DEMO_METHODS if methods is None else methods)
            if m != "inverse" or square]


def _what_arm(chain: Chain) -> str:
    """``"the 2-link arm"``, for a description."""
    return f"the {chain.dof}-link arm"


def ik_demo(chain: Chain | None = None, goal_x: float = -0.9, goal_y: float = 1.1,
            beta: float = 0.5, method: str = "inverse", phi0: ArrayLike | None = None,
            tol: float = 1e-6, max_iter: int = 60,
            title: str = "Jacobian IK, step by step") -> Demo:
    """The basic Jacobian IK loop: pick a goal, β and a method, then scrub the iterations.

    Controls: sliders ``goal_x``, ``goal_y`` (g) and ``beta`` (β); ``method``, toggle
    buttons over the methods of :func:`~lecture_lib.ik.solve_ik` (CSS class ``ik-method``);
    ``step``, an integer slider over the iterations 0 … n (CSS class ``ik-step``). Each
    change runs ``solve_ik(chain, g, phi0, method, beta, tol, max_iter)``; the left panel
    shows the arm at iteration k (the start pose faint), the end effector's path
    e(Φ₀) … e(Φ_k) and the goal; the right panel the error |g − e| per iteration (log
    scale), iteration k marked. With ``step`` at its right end, the scrubber follows the
    last iteration when a new solve takes more steps. A mouse press or drag on the left
    panel moves the goal there (``demo.goal_drag``); every solve still starts from Φ₀, so
    the scrubber always shows the lecture's loop from the same start. The ``play`` button
    (``demo.plays["step"]``) animates the iterations; ``demo.save_gif(path)`` writes them
    to a GIF.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: the lecture's 2-link arm ``planar_arm([1.0, 0.8])``.
    goal_x, goal_y, beta : float
        Starting control values.
    method : str
        Starting method ("inverse" needs a square J, i.e. a 2-link arm).
    phi0 : array_like, shape (M,), optional
        The start pose of every solve. Default: (-0.3, 1.2, 0.4, …), a bent pose.
    tol, max_iter
        As for :func:`~lecture_lib.ik.solve_ik`.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"start"`` (draw_chain dicts), ``"path"``, ``"goal"``,
        ``"errors"``, ``"current"``, ``"tol"``; ``state``: ``result`` (the IKResult),
        ``k``, ``phi`` (= ``result.phis[k]``), ``e``, ``path``.
    """
    arm = check_chain(planar_arm([1.0, 0.8]) if chain is None else chain, 2)
    methods = _planar_methods(arm, None)
    start = pose(arm, phi0, default=(-0.3, 1.2), name="phi0")
    reach = arm.reach
    lim = 1.15 * reach
    controls = {
        **goal_sliders([goal_x, goal_y], -lim, lim),
        "beta": slider("beta", beta, 0.05, 1.0, description="β"),
        "method": toggle("method", methods, method),
        "step": int_slider("step", max_iter, 0, max_iter, description="k"),
    }

    fig, (ax, ax_err) = plotting.new_figure(
        1, 2, figsize=(9.0, 4.0), gridspec_kw={"width_ratios": [1.0, 1.1], "wspace": 0.35},
        live=True)
    plotting.frame_chain(ax, arm, margin=0.2 * reach)  # room for every goal
    ax.set_title(title)
    plotting.draw_workspace(ax, arm, color="0.6", linestyle=":", linewidth=1)
    artists: dict[str, Any] = {
        "start": plotting.draw_chain(ax, arm, start, color="0.6", alpha=0.5, base=False,
                                     tip=False, zorder=2),
        "path": plotting.draw_points(ax, arm.end_effector(start), connect=True, color=PALETTE[3],
                                     marker=".", linewidth=1.2, markersize=5),
        "chain": plotting.draw_chain(ax, arm, start),
        "goal": plotting.draw_goal_marker(ax, [goal_x, goal_y], zorder=5),
    }
    curves = plotting.draw_convergence(
        ax_err, [1.0], floor=1e-16, tol=tol, color=PALETTE[0], linewidth=1.2, markersize=3,
        ylabel=r"error $|g - e|$", legend=False,
        styles={"tol": {"color": "0.5", "label": None}})
    artists.update(errors=curves["errors"], tol=curves["tol"],
                   current=plotting.draw_points(ax_err, [0.0, 1.0], color=PALETTE[3], markersize=8,
                                                zorder=4))
    ax_err.set_ylim(1e-13, 10.0)
    ax_err.set_title("error per iteration")
    last: dict[tuple[Any, ...], IKResult] = {}

    def solve(goal: FloatArray, beta: float, method: str) -> IKResult:
        key = (*goal, beta, method)
        if key not in last:  # the scrubber moves often: solve once per goal, β and method
            last.clear()
            last[key] = solve_ik(arm, goal, phi0=start, method=method, beta=beta, tol=tol,
                                 max_iter=max_iter, restarts=0)  # the lecture's plain loop
        return last[key]

    def update(**values: Any) -> View:
        goal = _goal(values)
        r = solve(goal, values["beta"], values["method"])
        step = controls["step"]
        if step.max != r.iterations:  # moves step.value too: the Demo runs update again
            follow = step.value >= step.max
            step.max = r.iterations
            if follow:
                step.value = r.iterations
        k = min(values["step"], r.iterations)
        path = np.array([arm.end_effector(p) for p in r.phis[: k + 1]])
        phi, e = r.phis[k], path[-1]
        plotting.update_chain(artists["chain"], arm, phi)
        plotting.update_points(artists["path"], path)
        plotting.update_points(artists["goal"], goal)
        errors = np.maximum(r.errors, 1e-16)
        plotting.update_convergence(curves, errors)
        plotting.update_points(artists["current"], [k, errors[k]])
        ax_err.set_xlim(-0.5, iteration_axis_end(r.iterations, ax_err.get_xlim()[1]))
        return (f"<code>{r.method}: status = {r.status}, iterations = {r.iterations}, "
                f"best error = {r.error:.2e}</code><br>"
                f"<code>iteration k = {k}: Φ = {vector_text(phi)}, e = {vector_text(e)}, "
                f"|g − e| = {r.errors[k]:.2e}</code>",
                {"result": r, "k": k, "phi": phi, "e": e, "path": path, "goal": goal})

    edges = ("the workspace's outer and inner edges as dotted circles" if arm.shell[0] > 0
             else "the edge of the workspace as a dotted circle")
    description = (f"Left: {_what_arm(arm)} at iteration k in blue, the start Φ₀ faint grey, "
                   f"the end effector's path so far as vermillion dots, the goal g as a green "
                   f"star and {edges}. Right: the error "
                   f"|g − e| per iteration in blue on a log scale, iteration k a vermillion "
                   f"dot, the tolerance a dotted grey line. Sliders move g and β, buttons "
                   f"pick the method, the k slider (with Play) scrubs the iterations; a click "
                   f"or drag on the left panel moves the goal.")
    demo = Demo(fig, artists, controls, update, title=title, description=description)
    demo.enable_goal_drag(ax)
    return demo


def ik_methods_demo(chain: Chain | None = None, goal_x: float = 1.2, goal_y: float = 1.0,
                    methods: Sequence[str] | None = None, phi0: ArrayLike | None = None,
                    tol: float = 1e-6, max_iter: int = 200,
                    title: str = "every method on one goal") -> Demo:
    """Every IK method on the same goal: their solutions drawn at once, with their errors.

    Sliders ``goal_x`` and ``goal_y`` (CSS classes ``ik-goal-x``, ``ik-goal-y``) move the goal
    g. For each method, ``ll.solve_ik(chain, g, phi0, method)`` runs from the same start;
    the left panel draws the arm at each result's ``phi`` (one color per method, see
    :data:`~lecture_lib.plotting.METHOD_COLORS`), the right panel its ``errors`` per
    iteration, and the readout lists status, iterations and final error.

    A mouse press or drag on the left panel moves the goal (``demo.goal_drag``). While the
    mouse drags, each method starts from its own last answer (a warm start: the arms
    follow the hand in a few iterations each, and the readout says so); a press, a
    release or a slider move solves from the common start Φ₀ again.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: the planar 3-link arm ``planar_arm([1.0, 0.8, 0.6])``.
    goal_x, goal_y : float
        The starting goal, inside the sliders' range (±1.1 × the reach).
    methods : sequence of str, optional
        Default: every method the chain allows ("inverse" only for a square J).
    phi0 : array_like, shape (M,), optional
        The common start pose. Default: 0.4 rad at every joint (a bent arm, not singular).
    tol, max_iter
        As for :func:`~lecture_lib.ik.solve_ik`.
    title : str

    Returns
    -------
    Demo
        ``artists["arms"][method]`` (what ``draw_chain`` made), ``artists["curves"][method]``
        (a Line2D of the errors) and ``artists["goal"]``; ``state["results"][method]`` is the
        :class:`~lecture_lib.ik.IKResult`.
    """
    arm = check_chain(planar_arm([1.0, 0.8, 0.6]) if chain is None else chain, 2)
    names = _planar_methods(arm, None) if methods is None else list(methods)
    start = pose(arm, phi0, name="phi0")
    lim = 1.1 * arm.reach
    controls = goal_sliders([goal_x, goal_y], -lim, lim, css="goal-{}",
                            description="goal {}")

    fig, (ax_arm, ax_err) = plotting.new_figure(1, 2, figsize=(9.0, 4.0), live=True,
                                                gridspec_kw={"width_ratios": [1.0, 1.1]})
    ax_arm.set(aspect="equal", xlim=(-lim, lim), ylim=(-lim, lim))
    ax_arm.set_title("solutions from the same start", fontsize="medium")
    plotting.draw_workspace(ax_arm, arm, inner=False, color="0.7", linestyle="--",
                            linewidth=1.0)
    plotting.draw_chain(ax_arm, arm, start, color="0.75", linewidth=2.0, label="start Φ₀",
                        tip=False, zorder=2)
    # widest first, so arms that reach the same pose show as nested stripes
    arms = {m: plotting.draw_chain(ax_arm, arm, start, color=plotting.METHOD_COLORS[m],
                                   linewidth=8.0 - 5.0 * i / max(len(names) - 1, 1),
                                   label=m, tip=False, zorder=3 + 0.01 * i)
            for i, m in enumerate(names)}
    goal_marker = plotting.draw_points(ax_arm, [goal_x, goal_y], marker="*", markersize=14,
                                       color=PALETTE[3], label="goal g", zorder=5)
    ax_arm.legend(fontsize="x-small", loc="lower left")
    curves = plotting.draw_convergence(ax_err, {m: [1.0] for m in names}, tol=tol)
    ax_err.set_title("error per iteration", fontsize="medium")
    ax_err.set_ylim(1e-12, 10 * lim)
    fig.tight_layout()

    last: dict[str, FloatArray] = {}
    drag: dict[str, Any] = {}

    def update(**values: float) -> View:
        goal = _goal(values)
        plotting.update_points(goal_marker, goal)
        warm = bool(drag.get("demo") and drag["demo"].goal_drag.warm)
        results = {m: solve_ik(arm, goal, phi0=last[m] if warm else start, method=m,
                               tol=tol, max_iter=max_iter, restarts=0)
                   for m in names}
        last.update({m: r.phi for m, r in results.items()})
        for m, r in results.items():
            plotting.update_chain(arms[m], arm, r.phi)
        plotting.update_convergence(curves, {m: r.errors for m, r in results.items()})
        longest = max(r.iterations for r in results.values())
        # steps of 50: the transpose method's count jumps about from goal to goal
        ax_err.set_xlim(-0.5, iteration_axis_end(longest, ax_err.get_xlim()[1], step=50))
        rows = "".join(
            f"<tr><td style='color:{to_hex(plotting.METHOD_COLORS[m])}'><b>{m}</b></td>"
            f"<td>{r.status}</td><td>{r.iterations}</td><td>{r.error:.1e}</td></tr>"
            for m, r in results.items())
        origin = " (dragging: each from its last answer)" if warm else ""
        return (f"g = ({goal[0]:.2f}, {goal[1]:.2f}){origin}<table><tr><th>method</th>"
                f"<th>status</th><th>iterations</th><th>|g − e|</th></tr>{rows}</table>",
                {"goal": goal, "results": results,
                 "phi": {m: r.phi for m, r in results.items()}, "warm": warm})

    description = (f"Left: {_what_arm(arm)}'s final pose for each method ({', '.join(names)}) "
                   f"from the same start Φ₀ (grey), one colour per method (legend), widest "
                   f"first so that equal poses show as nested stripes; the goal g a "
                   f"vermillion star, the reach a dashed circle. Right: each method's error "
                   f"|g − e| per iteration, log scale, in its colour. The goal sliders, or a "
                   f"click or drag on the left panel, move g.")
    demo = Demo(fig, {"arms": arms, "curves": curves, "goal": goal_marker}, controls, update,
                title=title, description=description)
    drag["demo"] = demo
    demo.enable_goal_drag(ax_arm)
    return demo


def follow_demo(chain: Chain | None = None, phi: ArrayLike | None = None,
                method: str = "dls", max_iter: int = 50,
                title: str = "the arm follows the goal") -> Demo:
    """Move the goal in 3-D with its sliders; the arm follows, solving IK from its last pose.

    Three sliders ``goal_x``, ``goal_y``, ``goal_z`` place g (the 3-D figure has no goal
    to drag: a mouse drag on it turns the view). Each slider move runs
    ``solve_ik(chain, g, phi0=<the last solution>, method=method)``: a warm start, so a
    small move of the goal takes a few iterations. The goal's trail and the end effector
    are drawn with the arm.

    Parameters
    ----------
    chain : Chain, optional
        A spatial chain. Default: the Panda arm with its joint limits (:func:`~lecture_lib.
        robots.panda`), starting from a bent "ready" pose.
    phi : array_like, shape (M,), optional
        The start pose; the goal sliders start at its end effector. Default: Φ = 0 moved
        into the joint limits.
    method : str
        As for :func:`~lecture_lib.ik.solve_ik`.
    max_iter : int

    Returns
    -------
    Demo
        Controls ``goal_x``, ``goal_y``, ``goal_z``; ``state``: ``result`` (the last
        IKResult), ``phi``, ``e``, ``goal``.

    Examples
    --------
    >>> demo = follow_demo()
    >>> r = demo.set(goal_x=0.4).state["result"]
    >>> r.status, bool(abs(demo.state["e"][0] - 0.4) < 1e-6)
    ('converged', True)
    """
    from ..robots import panda

    robot = "A {}-joint arm"
    if chain is None:
        robot = "The {}-joint Panda arm"
        chain = panda(limits=True)
        phi = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.785] if phi is None else phi
    arm = check_chain(chain, 3)
    start = default_phi0(arm) if phi is None else pose(arm, phi)
    e0 = arm.end_effector(start)
    fig, ax = chain_figure(arm, (5.0, 4.5))
    ax.set_title(title)
    artists: dict[str, Any] = {
        "chain": plotting.draw_chain(ax, arm, start),
        "goal": plotting.draw_points(ax, e0, marker="*", markersize=14, color=PALETTE[2], zorder=5),
        "trail": plotting.draw_points(ax, e0, connect=True, color=PALETTE[2], linewidth=1,
                                      alpha=0.6),
    }
    reach, base = arm.reach, arm.base[: arm.e_size]
    controls = goal_sliders(np.round(e0, 2), np.round(base - reach, 2),
                            np.round(base + reach, 2))
    memory: dict[str, Any] = {"phi": start, "trail": [e0]}

    def update(**values: float) -> View:
        goal = _goal(values)
        r = solve_ik(arm, goal, phi0=memory["phi"], method=method, max_iter=max_iter,
                     restarts=0)  # follow from the last pose: no jumps
        memory["phi"] = r.phi  # warm start for the next move
        memory["trail"] = (memory["trail"] + [goal])[-200:]
        plotting.update_chain(artists["chain"], arm, r.phi)
        plotting.update_points(artists["goal"], goal)
        plotting.update_points(artists["trail"], memory["trail"])
        return (f"<code>{r.method}: {r.status} in {r.iterations} iterations, "
                f"|g − e| = {r.error:.1e}; e = {vector_text(r.e)}</code>",
                {"result": r, "phi": r.phi, "e": r.e, "goal": goal})

    description = (f"{robot.format(arm.dof)} in 3-D, its links blue; the goal g is a green "
                   f"star (the end effector's vermillion dot hides under it once reached) "
                   f"and the thin green line its trail of past goals. The sliders g_x, g_y, "
                   f"g_z move the goal and the arm follows, each move solved with {method} "
                   f"from the last pose.")
    return Demo(fig, artists, controls, update, title=title, description=description)

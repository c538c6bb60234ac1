"""Three methods of notebooks 10 and 11 up close: the DLS filter and its path, a CCD sweep
turn by turn, and the basins of convergence with a start to pick.

- :func:`dls_demo`: a λ slider; the filter σ/(σ² + λ²) with J's σᵢ marked, and the DLS
  path that λ gives;
- :func:`ccd_demo`: a scrubber over single joint turns, with the lever lines d_e and d_g
  of the joint that turns;
- :func:`basins_demo`: the basins picture of a 2-link arm; a click (or the sliders) picks
  the start, and the chosen method's path from it is drawn beside.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
from matplotlib.colors import to_hex
from matplotlib.patches import Patch
from numpy.typing import ArrayLike

from .. import analysis, plotting
from .._validation import FloatArray, as_float, as_vector, check_choice, check_count
from ..chain import Chain, planar_arm
from ..ik import METHODS, IKBatchResult, ccd_sweep, clamp_step, solve_ik, solve_ik_batch
from ..ik.settings import settings
from ..plotting.solvers import draw_dls_filter, update_basins, update_dls_filter
from .base import (
    Demo,
    View,
    check_chain,
    color_name,
    int_slider,
    log_slider,
    pose,
    slider,
    toggle,
    vector_text,
)

#: The range of :func:`dls_demo`'s λ slider.
LAMBDA_RANGE = (1e-3, 1.0)
_SUBSCRIPTS = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def _arms_line(chain: Chain, phis: ArrayLike) -> FloatArray:
    """The vertices of every pose in ``phis``, one polyline each, separated by NaN rows:
    many faint arms in one Line2D."""
    rows: list[FloatArray] = []
    for phi in np.atleast_2d(np.asarray(phis, dtype=float)):
        rows += [chain.joint_positions(phi)[:, :2], np.full((1, 2), np.nan)]
    return np.vstack(rows) if rows else np.empty((0, 2))


def _numbers(values: ArrayLike, fmt: str = ".3g") -> str:
    return ", ".join("∞" if not np.isfinite(v) else f"{v:{fmt}}" for v in np.ravel(values))


def _inverse_gains(sigmas: ArrayLike) -> FloatArray:
    """J⁺'s 1/σ (inf at σ = 0)."""
    sigmas = np.asarray(sigmas, dtype=float)
    with np.errstate(divide="ignore"):
        gains: FloatArray = np.where(sigmas > 1e-12, 1.0 / np.maximum(sigmas, 1e-300), np.inf)
    return gains


# --- damped least squares: the filter and the path ----------------------------------------------
def dls_demo(chain: Chain | None = None, goal: ArrayLike = (1.2, 0.8),
             phi0: ArrayLike | None = None, lam: float = 0.1, tol: float = 1e-6,
             max_iter: int = 200, title: str = "damped least squares, λ fixed") -> Demo:
    """Damped least squares with a fixed λ: its filter on the left, its path on the right.

    A slider ``lam`` moves λ over [0.001, 1] on a log scale (CSS class ``ik-lam``). The left
    panel draws the gain σ/(σ² + λ²) that DLS gives a singular direction against σ (log
    axes), J⁺'s 1/σ (dashed) and the cap 1/(2λ) (dotted), and marks the singular values σᵢ
    of J at the start Φ₀ (blue dots; a σ = 0 has no place on the log axis, the readout
    names it) and at the pose before the largest step (orange diamonds, a vertical line up
    to 1/σ shows what the damping cut). The right panel draws the path of
    ``solve_ik(chain, goal, phi0, method="dls", damping=λ, restarts=0)``: the start (grey),
    a faint arm per iteration, the pose before the largest step (orange), the last pose,
    the tip's path and the goal. The readout gives λ and the cap, the gains at the σᵢ, the
    first and the largest step with its bound ‖ΔΦ‖ ≤ ‖Δe‖/(2λ) (Δe as the solver clamps it),
    the iterations and the status.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: notebook 10's 2-link arm ``planar_arm([1.0, 1.0])``.
    goal : array_like, shape (2,)
        g. Default (1.2, 0.8).
    phi0 : array_like, shape (M,), optional
        The start. Default: the stretched arm Φ = 0 (singular: σ₂ = 0).
    lam : float
        The starting λ, in [0.001, 1]; the slider's grid has 20 values a decade.
    tol, max_iter
        As for :func:`~lecture_lib.ik.solve_ik`.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"filter"`` (what :func:`~lecture_lib.plotting.solvers.draw_dls_filter`
        made; its ``"sigmas"`` are the start's), ``"before"`` (the σᵢ before the largest
        step), ``"cut"``, ``"start"``, ``"iterations"``, ``"largest"``, ``"chain"``,
        ``"path"``, ``"goal"``; ``state``: ``lam``, ``result``, ``steps`` (‖ΔΦ‖ per step),
        ``largest`` (its step number, 1-based, or None), ``bound``, ``sigmas_start``,
        ``gains_start``, ``sigmas_before``, ``gains_before``.

    Examples
    --------
    >>> demo = dls_demo()
    >>> r = demo.set(lam=0.01).state["result"]
    >>> r.status, demo.state["largest"], round(float(demo.state["steps"].max()), 3)
    ('converged', 2, 10.879)
    """
    arm = check_chain(planar_arm([1.0, 1.0]) if chain is None else chain, 2)
    g = as_vector("goal", goal, 2)
    start = pose(arm, phi0, default=[0.0] * arm.dof, name="phi0")
    lam = as_float("lam", lam, positive=True)
    if not LAMBDA_RANGE[0] <= lam <= LAMBDA_RANGE[1]:
        raise ValueError(f"lam must lie in [{LAMBDA_RANGE[0]}, {LAMBDA_RANGE[1]}] (the "
                         f"slider's range), got {lam}")
    max_step = settings(arm, "dls", 1.0, tol, max_iter, None, None, 10, 0, 0).max_step
    controls = {"lam": log_slider("lam", lam, *LAMBDA_RANGE, description="λ")}
    sigmas_start = np.linalg.svd(arm.jacobian(start), compute_uv=False)

    fig, (ax_f, ax_a) = plotting.new_figure(
        1, 2, figsize=(10.0, 4.4), live=True,
        gridspec_kw={"width_ratios": [1.1, 1.0], "wspace": 0.28, "left": 0.07,
                     "right": 0.98, "bottom": 0.13, "top": 0.92})
    blue, orange, green, red = (plotting.PALETTE[k] for k in (0, 1, 2, 3))
    filt = draw_dls_filter(ax_f, controls["lam"].value, sigmas_start, legend=False)
    filt["sigmas"].set(label="σᵢ at the start Φ₀", markersize=13, markerfacecolor="none",
                       markeredgecolor=blue, markeredgewidth=2.0)
    (cut,) = ax_f.plot([], [], color=orange, linestyle=":", linewidth=1.5, zorder=3)
    (before,) = ax_f.plot([], [], linestyle="none", marker="D", markersize=8, color=orange,
                          markeredgecolor="black", label="σᵢ before the largest step",
                          zorder=5)
    ax_f.set_ylim(1e-3, 3e3)
    zero = [f"σ{str(i + 1).translate(_SUBSCRIPTS)}" for i, v in enumerate(sigmas_start)
            if not v > 1e-12 * sigmas_start[0]]
    if zero:  # a singular start: its σ = 0 has no place on the log axis
        ax_f.text(0.98, 0.03, f"at the start {', '.join(zero)} = 0: gain 0, off the axis",
                  transform=ax_f.transAxes, ha="right", va="bottom", fontsize=9,
                  color=blue)
    ax_f.legend(fontsize=9, loc="upper right")
    ax_f.set_title(" ", fontsize="medium")  # says λ: see update

    reach = arm.reach
    plotting.frame_chain(ax_a, arm, margin=0.15 * reach)
    plotting.draw_workspace(ax_a, arm, color="0.6", linestyle=":", linewidth=1)
    ax_a.set_title("the DLS path from Φ₀", fontsize="medium")
    (faint,) = ax_a.plot([], [], color=blue, alpha=0.25, linewidth=1.5, label="each iteration")
    artists: dict[str, Any] = {
        "filter": filt, "before": before, "cut": cut, "title": ax_f.title,
        "start": plotting.draw_chain(ax_a, arm, start, color="0.55", linewidth=2.5,
                                     label="start Φ₀", tip=False, zorder=2),
        "iterations": faint,
        "largest": plotting.draw_chain(ax_a, arm, start, color=orange, linewidth=2.0,
                                       label="before the largest step", base=False,
                                       tip=False, zorder=3.5),
        "chain": plotting.draw_chain(ax_a, arm, start, color=blue, label="last pose"),
        "path": plotting.draw_points(ax_a, arm.end_effector(start), connect=True, color=red,
                                     marker=".", linewidth=1.2, markersize=5,
                                     label="tip path"),
        "goal": plotting.draw_goal_marker(ax_a, g, color=green, label="goal g"),
    }
    ax_a.legend(fontsize=9, loc="lower left", ncols=2)

    def update(lam: float) -> View:
        r = solve_ik(arm, g, phi0=start, method="dls", damping=lam, tol=tol,
                     max_iter=max_iter, restarts=0)
        gains_start = update_dls_filter(filt, lam, sigmas_start)
        ax_f.title.set_text(f"the filter at λ = {lam:.3g}: gain against σ")
        steps = np.linalg.norm(np.diff(r.phis, axis=0), axis=1)
        lines = [f"<code>λ = {lam:.3g}: the cap 1/(2λ) = {0.5 / lam:.3g}; at the start "
                 f"Φ₀ = {vector_text(start)}, σ = {_numbers(sigmas_start)}, gains "
                 f"{_numbers(gains_start)} (pinv's 1/σ: "
                 f"{_numbers(_inverse_gains(sigmas_start))})</code>",
                 f"<code>dls: {r.status} after {r.iterations} iterations</code>"]
        state: dict[str, Any] = {"lam": lam, "result": r, "steps": steps, "largest": None,
                                 "bound": None, "sigmas_start": sigmas_start,
                                 "gains_start": gains_start, "sigmas_before": None,
                                 "gains_before": None}
        plotting.update_chain(artists["chain"], arm, r.phis[-1])
        plotting.update_points(artists["path"], [arm.end_effector(p) for p in r.phis])
        artists["iterations"].set_data(*_arms_line(arm, r.phis[1:-1]).T)
        if steps.size:
            k = int(steps.argmax())  # the step from phis[k] to phis[k + 1]
            phi = r.phis[k]
            de = clamp_step(g - arm.end_effector(phi), max_step)
            bound = float(np.linalg.norm(de)) / (2.0 * lam)
            sigmas = np.linalg.svd(arm.jacobian(phi), compute_uv=False)
            gains = analysis.dls_gain(sigmas, lam)
            shown = sigmas > 1e-12 * sigmas[0]  # a σ = 0 has no place on the log axis
            before.set_data(sigmas[shown], gains[shown])
            segments = [point for s, gain in zip(sigmas[shown], gains[shown], strict=True)
                        for point in ((s, gain), (s, 1.0 / s), (np.nan, np.nan))]
            plotting.update_points(cut, np.reshape(segments, (-1, 2)))
            plotting.update_chain(artists["largest"], arm, phi)
            lines += [f"<code>first step ‖ΔΦ‖ = {steps[0]:.3f} rad; largest ‖ΔΦ‖ = "
                      f"{steps[k]:.3f} rad (step {k + 1}) ≤ ‖Δe‖/(2λ) = "
                      f"{np.linalg.norm(de):.3f}/{2 * lam:.3g} = {bound:.3g}</code>",
                      f"<code>before it: σ = {_numbers(sigmas)}, gains {_numbers(gains)} "
                      f"(pinv's 1/σ: {_numbers(_inverse_gains(sigmas))})</code>"]
            state.update(largest=k + 1, bound=bound, sigmas_before=sigmas,
                         gains_before=gains)
        else:
            before.set_data([], [])
            cut.set_data([], [])
            plotting.update_chain(artists["largest"], arm, start)
            lines.append("<code>no step: the start is on the goal</code>")
        return "<br>".join(lines), state

    description = ("Left, on log axes: the gain σ/(σ² + λ²) that damped least squares gives a "
                   "direction of singular value σ (blue), pinv's 1/σ (dashed black) and the "
                   "cap 1/(2λ) (dotted blue); J's singular values at the start (blue rings) "
                   "and before the largest step (orange diamonds, a dotted orange line up to "
                   "1/σ shows what the damping cut). Right: the DLS path of the 2-link arm: "
                   "the start Φ₀ grey, a faint arm per iteration, the pose before the largest "
                   "step orange, the last pose blue, the tip's path vermillion and the goal "
                   "a green star. The λ slider moves the damping on a log scale.")
    return Demo(fig, artists, controls, update, title=title, description=description)


# --- cyclic coordinate descent, one joint at a time ------------------------------------------
def ccd_turns(chain: Chain, phi0: ArrayLike, goal: ArrayLike, sweeps: int) -> FloatArray:
    """The pose after every single joint turn of ``sweeps`` CCD sweeps, the start first.

    Each sweep is the solver's own (:func:`~lecture_lib.ik.ccd_sweep`, β = 1), which turns
    joint M, then M − 1, ..., then 1, each seeing the turns before it: after joint i has
    turned, joints i … M hold the sweep's new values and joints 1 … i − 1 the old ones.

    Returns
    -------
    ndarray, shape (sweeps × M + 1, M)

    Examples
    --------
    >>> arm = planar_arm([1.0, 1.0])
    >>> poses = ccd_turns(arm, [0.3, 0.3], [1.2, 0.8], sweeps=2)
    >>> poses.shape, bool(np.all(poses[1, :1] == 0.3))  # turn 1: joint 2 only
    ((5, 2), True)
    """
    phi = np.asarray(phi0, dtype=float)
    g = np.asarray(goal, dtype=float)
    poses = [phi.copy()]
    for _ in range(sweeps):
        after = ccd_sweep(chain, phi, g, 1.0)
        for i in reversed(range(chain.dof)):
            poses.append(np.concatenate([phi[:i], after[i:]]))
        phi = after
    return np.array(poses)


def _arc(center: FloatArray, start: FloatArray, turn: float, radius: float,
         n: int = 24) -> FloatArray:
    """Points of the arc about ``center`` from the direction ``start`` by the angle ``turn``."""
    a0 = float(np.arctan2(start[1], start[0]))
    t = a0 + np.linspace(0.0, turn, n)
    return center + radius * np.column_stack([np.cos(t), np.sin(t)])


def ccd_demo(chain: Chain | None = None, goal: ArrayLike = (1.2, 0.8),
             phi0: ArrayLike | None = None, sweeps: int = 3, step: int = 1,
             title: str = "CCD, one joint at a time") -> Demo:
    """Cyclic coordinate descent turn by turn: scrub the single joint turns of a few sweeps.

    A scrubber ``step`` runs over the turns (CSS class ``ik-step``, with a Play button):
    turn 0 is the start, then joint M turns, M − 1, ..., 1, then the next sweep. The poses
    are the solver's own (:func:`ccd_turns`, from :func:`~lecture_lib.ik.ccd_sweep`). The
    left panel draws the arm after the turn, the pose before it (grey), the joint that
    turned (an orange ring) with its lever lines d_e = e − r'ᵢ (to the tip before the turn)
    and d_g = g − r'ᵢ (to the goal), the angle it turned by, and the tip after each turn so
    far; the right panel the error |g − e| after every turn, this one marked. The readout
    names the turn, the joint and its Δφ, then Φ (wrapped to (−π, π]), e and |g − e|.

    Parameters
    ----------
    chain : PlanarArm, optional
        Default: notebook 10's 3-link arm ``planar_arm([1.0, 0.8, 0.6])``.
    goal : array_like, shape (2,)
        g. Default (1.2, 0.8).
    phi0 : array_like, shape (M,), optional
        The start. Default (0.4, 0.5, 0.6, 0.4, …).
    sweeps : int
        How many sweeps to show, 1 to 20.
    step : int
        The turn shown first, 0 to sweeps × M.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"chain"``, ``"previous"`` (draw_chain dicts), ``"joint"``, ``"d_e"``,
        ``"d_g"``, ``"arc"``, ``"labels"``, ``"path"``, ``"goal"``, ``"errors"``,
        ``"current"``; ``state``: ``turn``, ``joint`` (1-based, None at the start),
        ``dphi``, ``phi``, ``e``, ``error``, ``poses`` (every turn's pose), ``path``.

    Examples
    --------
    >>> demo = ccd_demo()
    >>> s = demo.set(step=3).state
    >>> s["joint"], round(float(s["error"]), 3)
    (1, 0.255)
    """
    arm = check_chain(planar_arm([1.0, 0.8, 0.6]) if chain is None else chain, 2)
    g = as_vector("goal", goal, 2)
    start = pose(arm, phi0, default=(0.4, 0.5, 0.6), name="phi0")
    sweeps = check_count("sweeps", sweeps, minimum=1, maximum=20)
    M = arm.dof
    step = check_count("step", step, minimum=0, maximum=sweeps * M)
    poses = ccd_turns(arm, start, g, sweeps)
    tips = np.array([arm.end_effector(p) for p in poses])
    errors = np.linalg.norm(g - tips, axis=1)
    controls = {"step": int_slider("step", step, 0, sweeps * M, description="turn")}

    fig, (ax, ax_err) = plotting.new_figure(  # a fixed layout: blitting keeps its background
        1, 2, figsize=(10.0, 4.8), live=True,
        gridspec_kw={"width_ratios": [1.0, 1.1], "wspace": 0.22, "left": 0.07,
                     "right": 0.98, "bottom": 0.2, "top": 0.93})
    blue, orange, green, red = (plotting.PALETTE[k] for k in (0, 1, 2, 3))
    reach = arm.reach
    plotting.frame_chain(ax, arm)
    # zoomed on what moves: every pose of every turn, and the goal
    points = np.vstack([arm.joint_positions(p)[:, :2] for p in poses] + [g[None]])
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    half = 0.5 * float(np.max(points.max(axis=0) - points.min(axis=0))) + 0.12 * reach
    ax.set(xlim=(center[0] - half, center[0] + half), ylim=(center[1] - half, center[1] + half))
    plotting.draw_workspace(ax, arm, color="0.6", linestyle=":", linewidth=1)
    ax.set_title(title, fontsize="medium")
    artists: dict[str, Any] = {
        "previous": plotting.draw_chain(ax, arm, start, color="0.6", linewidth=2.5,
                                        label="before the turn", base=False, tip=False,
                                        zorder=2),
        "path": plotting.draw_points(ax, tips[:1], connect=True, color=red, marker=".",
                                     linewidth=1.2, markersize=6, label="tip after each turn"),
        "chain": plotting.draw_chain(ax, arm, start, color=blue, label="after the turn"),
        "joint": plotting.draw_points(ax, np.empty((0, 2)), marker="o", markersize=17,
                                      markerfacecolor="none", markeredgecolor=orange,
                                      markeredgewidth=2.5, label="the joint that turns",
                                      zorder=4),
        "d_e": plotting.draw_points(ax, np.empty((0, 2)), connect=True, color=red,
                                    linestyle="--", linewidth=1.5, marker="", zorder=3.6),
        "d_g": plotting.draw_points(ax, np.empty((0, 2)), connect=True, color=green,
                                    linestyle="--", linewidth=1.5, marker="", zorder=3.6),
        "arc": plotting.draw_points(ax, np.empty((0, 2)), connect=True, color=orange,
                                    linewidth=2.0, marker="", zorder=3.7),
        "labels": {name: ax.text(0.0, 0.0, text, color=color, fontsize=12, ha="center",
                                 va="center", visible=False, zorder=6,
                                 bbox={"facecolor": "white", "alpha": 0.75,
                                       "edgecolor": "none", "pad": 1.0})
                   for name, text, color in [("d_e", r"$\mathbf{d}_e$", red),
                                             ("d_g", r"$\mathbf{d}_g$", green)]},
        "goal": plotting.draw_goal_marker(ax, g, color=green, label="goal g"),
    }
    fig.legend(handles=ax.get_legend_handles_labels()[0], loc="lower center", ncols=5,
               fontsize=9, frameon=False)

    turns = np.arange(poses.shape[0])
    ax_err.plot(turns, errors, color=blue, marker="o", markersize=4, linewidth=1.5)
    for s in range(1, sweeps + 1):
        ax_err.axvline(s * M, color="0.6", linestyle=":", linewidth=1)
        ax_err.text(s * M - 0.15, 1.0, f"sweep {s}", ha="right", va="top", fontsize=9,
                    color="0.4", transform=ax_err.get_xaxis_transform())
    ax_err.set(xlabel="turn (one joint each)", ylabel="error |g − e|",
               xlim=(-0.5, sweeps * M + 0.5), ylim=(0.0, 1.08 * float(errors.max())))
    ax_err.set_title("the error after each turn", fontsize="medium")
    ax_err.grid(True, which="major", alpha=0.3)
    artists["errors"] = ax_err.lines[0]
    artists["current"] = plotting.draw_points(ax_err, [0.0, errors[0]], color=red,
                                              markersize=10, zorder=4)

    def update(step: int) -> View:
        t = int(step)
        phi, e = poses[t], tips[t]
        plotting.update_chain(artists["chain"], arm, phi)
        plotting.update_points(artists["path"], tips[: t + 1])
        plotting.update_points(artists["current"], [t, errors[t]])
        state: dict[str, Any] = {"turn": t, "joint": None, "dphi": 0.0, "phi": phi, "e": e,
                                 "error": float(errors[t]), "poses": poses,
                                 "path": tips[: t + 1]}
        labels = artists["labels"]
        if t == 0:
            plotting.update_chain(artists["previous"], arm, phi)
            for name in ("joint", "d_e", "d_g", "arc"):
                plotting.update_points(artists[name], np.empty((0, 2)))
            for label in labels.values():
                label.set_visible(False)
            head = f"turn 0 of {sweeps * M}: the start"
        else:
            i = M - 1 - (t - 1) % M  # 0-based: joint M first in each sweep
            dphi = float(poses[t, i] - poses[t - 1, i])
            pivot = arm.joint_positions(poses[t - 1])[i, :2]
            d_e, d_g = tips[t - 1] - pivot, g - pivot
            plotting.update_chain(artists["previous"], arm, poses[t - 1])
            plotting.update_points(artists["joint"], pivot)
            plotting.update_points(artists["d_e"], [pivot, tips[t - 1]])
            plotting.update_points(artists["d_g"], [pivot, g])
            radius = 0.35 * min(float(np.linalg.norm(d_e)), float(np.linalg.norm(d_g)), 1.0)
            plotting.update_points(artists["arc"], _arc(pivot, d_e, dphi, radius))
            turn_sign = 1.0 if dphi >= 0 else -1.0
            for name, d, away in (("d_e", d_e, -turn_sign), ("d_g", d_g, turn_sign)):
                # beside the line's middle, on the side away from the other line
                normal = np.array([-d[1], d[0]]) / max(float(np.linalg.norm(d)), 1e-12)
                labels[name].set_position(pivot + 0.55 * d + away * 0.07 * reach * normal)
                labels[name].set_visible(True)
            sub = str(i + 1).translate(_SUBSCRIPTS)
            head = (f"turn {t} of {sweeps * M} (sweep {(t - 1) // M + 1}): joint {i + 1} "
                    f"turned by Δφ{sub} = {dphi:+.3f} rad")
            state.update(joint=i + 1, dphi=dphi)
        return (f"<code>{head}</code><br><code>Φ = {vector_text(analysis.wrap_angles(phi))} "
                f"(wrapped to (−π, π]), e = {vector_text(e)}, |g − e| = {errors[t]:.3f}"
                "</code>", state)

    description = ("Left: the arm after one CCD turn in blue and before it in grey; the "
                   "joint that turned is ringed orange, with its lever lines d_e to the old "
                   "tip (dashed vermillion) and d_g to the goal (dashed green) and the angle "
                   "it turned as an orange arc; the tip after each turn so far as vermillion "
                   "dots, the goal a green star. Right: the error |g − e| after every turn, "
                   "the sweeps parted by dotted lines, this turn a vermillion dot. The turn "
                   "slider (with Play) steps through the single joint turns.")
    return Demo(fig, artists, controls, update, title=title, description=description)


# --- basins of convergence, with a start to pick -----------------------------------------------
def basins_demo(chain: Chain | None = None, goal: ArrayLike = (1.2, 0.8),
                method: str = "inverse", resolution: int = 201, phi1: float = 0.5,
                phi2: float = 0.05, title: str = "basins of convergence") -> Demo:
    """Which solution a start leads to: notebook 11's basins picture, and one start's path.

    The left panel is the basins picture of a 2-link arm (:func:`~lecture_lib.plotting.
    draw_basins`): ``solve_ik_batch`` from every start (φ₁, φ₂) of a ``resolution`` ×
    ``resolution`` grid over [−π, π]², coloured by the class of the end
    (:func:`~lecture_lib.analysis.basin_labels`); it is computed once per method, when the
    method is first shown. A crosshair marks the start; a click or drag on the picture moves
    it there (``demo.goal_drag``), and the sliders ``phi1``, ``phi2`` (CSS classes
    ``ik-phi1``, ``ik-phi2``) move it on the grid, so the start is always one of the
    picture's pixels. The toggle ``method`` picks the method (CSS class ``ik-method``). The
    right panel draws the arm at the start and the path of ``solve_ik(chain, goal,
    phi0=start, method, restarts=0)``: a faint arm per iteration, the last pose and the
    tip's path; on the picture, the path of (φ₁, φ₂) (wrapped to (−π, π]) ends in a cross.
    The readout gives the start, the method, status and iterations, the class of the end,
    and the path's length: how far the joints travel (Σ‖ΔΦ‖) and the tip.

    Parameters
    ----------
    chain : PlanarArm, optional
        A 2-link planar arm. Default: notebook 11's ``planar_arm([1.0, 1.0])``.
    goal : array_like, shape (2,)
        g. Default (1.2, 0.8), reached elbow up and elbow down.
    method : str
        The method shown first, one of :data:`~lecture_lib.ik.METHODS`.
    resolution : int
        Starts per axis, odd (so the singular φ₂ = 0 is on the grid), 11 to 401.
    phi1, phi2 : float
        The first start, in [−π, π]; moved to the nearest grid point.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"basins"`` (the draw_basins dict), ``"title"``, ``"cross"`` (the
        crosshair's two lines), ``"start_mark"``, ``"joint_path"``, ``"end_mark"``,
        ``"start"``, ``"iterations"``, ``"chain"``, ``"path"``, ``"goal"``; ``state``:
        ``start``, ``method``, ``result``, ``label`` (of the end, an index into
        :data:`~lecture_lib.analysis.BASIN_NAMES`), ``pixel_label`` (the picture's colour
        at the start), ``travel``, ``tip_length``, ``pixel`` ((row, column) of the start).

    Examples
    --------
    >>> demo = basins_demo(resolution=51, phi1=0.5, phi2=1.0)
    >>> s = demo.set(method="dls").state
    >>> s["result"].status, s["label"] == s["pixel_label"]
    ('converged', True)
    """
    arm = check_chain(planar_arm([1.0, 1.0]) if chain is None else chain, 2)
    if arm.dof != 2:
        raise ValueError(f"chain must be a 2-link planar arm (the picture has one axis per "
                         f"joint), got {arm.dof} joints")
    g = as_vector("goal", goal, 2)
    method = check_choice("method", method, METHODS)
    n = check_count("resolution", resolution, minimum=11, maximum=401)
    if n % 2 == 0:
        raise ValueError(f"resolution must be odd (so that φ₂ = 0 lies on the grid), got {n}")
    for name, value in (("phi1", phi1), ("phi2", phi2)):
        if not -np.pi <= as_float(name, value) <= np.pi:
            raise ValueError(f"{name} must lie in [−π, π], got {value}")
    axis = np.linspace(-np.pi, np.pi, n)
    h = float(axis[1] - axis[0])
    P1, P2 = np.meshgrid(axis, axis)
    grid = np.column_stack([P1.ravel(), P2.ravel()])
    goals = np.tile(g, (n * n, 1))
    results: dict[str, IKBatchResult] = {}
    labels: dict[str, Any] = {}
    shown: list[str] = []

    def solve_grid(m: str) -> IKBatchResult:
        if m not in results:  # once per method: n² solves at once
            results[m] = solve_ik_batch(arm, goals, phi0=grid, method=m, restarts=0)
        return results[m]

    def show(m: str) -> Any:
        """Method m's picture (recoloured only when the method changes); its labels."""
        if shown != [m]:
            if m not in labels:
                labels[m] = update_basins(picture, solve_grid(m), (n, n))
            else:
                picture["image"].set_data(labels[m])
            ax_b.title.set_text(m)
            shown[:] = [m]
        return labels[m]

    controls = {
        "phi1": slider("phi1", phi1, -np.pi, np.pi, step=h, description="start φ₁"),
        "phi2": slider("phi2", phi2, -np.pi, np.pi, step=h, description="start φ₂"),
        "method": toggle("method", list(METHODS), method),
    }

    fig, (ax_b, ax_a) = plotting.new_figure(  # a fixed layout: blitting keeps its background
        1, 2, figsize=(10.0, 4.5), live=True,
        gridspec_kw={"wspace": 0.15, "left": 0.06, "right": 0.98, "bottom": 0.21, "top": 0.94})
    extent = (-np.pi - h / 2, np.pi + h / 2, -np.pi - h / 2, np.pi + h / 2)  # pixel centres
    picture = plotting.draw_basins(ax_b, solve_grid(method), (n, n), extent, title=method)
    labels[method], shown[:] = np.asarray(picture["image"].get_array()), [method]
    ax_b.set_aspect("equal")
    handles = [Patch(color=color, label=name) for name, color in plotting.BASIN_CLASSES]
    fig.legend(handles=handles, loc="lower center", ncols=3, fontsize=9, frameon=False)
    black, red = plotting.PALETTE[7], plotting.PALETTE[3]
    artists: dict[str, Any] = {
        "basins": picture, "title": ax_b.title,
        "cross": [ax_b.axvline(0.0, color="white", linestyle="--", linewidth=0.8, zorder=3),
                  ax_b.axhline(0.0, color="white", linestyle="--", linewidth=0.8, zorder=3)],
        "joint_path": plotting.draw_points(ax_b, np.empty((0, 2)), connect=True,
                                           color="white", marker=".", markersize=4,
                                           linewidth=1.0, zorder=4),
        "start_mark": plotting.draw_points(ax_b, [0.0, 0.0], marker="o", markersize=9,
                                           color="white", markeredgecolor=black, zorder=5),
        "end_mark": plotting.draw_points(ax_b, [0.0, 0.0], marker="X", markersize=10,
                                         color="white", markeredgecolor=black, zorder=5),
    }
    reach = arm.reach
    plotting.frame_chain(ax_a, arm, margin=0.15 * reach)
    plotting.draw_workspace(ax_a, arm, color="0.6", linestyle=":", linewidth=1)
    ax_a.set_title("the arm: start and path", fontsize="medium")
    color = plotting.METHOD_COLORS[method]
    (faint,) = ax_a.plot([], [], color=color, alpha=0.3, linewidth=1.5, label="each iteration")
    artists.update(
        start=plotting.draw_chain(ax_a, arm, grid[0], color="0.35", linewidth=2.5,
                                  label="start Φ₀", tip=False, zorder=2),
        iterations=faint,
        chain=plotting.draw_chain(ax_a, arm, grid[0], color=color, label="last pose",
                                  tip=False),
        path=plotting.draw_points(ax_a, np.empty((0, 2)), connect=True, color=black,
                                  marker=".", linewidth=1.0, markersize=5, label="tip path"),
        goal=plotting.draw_goal_marker(ax_a, g, color=red, label="goal g"),
    )
    ax_a.legend(fontsize=9, loc="lower left", ncols=2)

    def update(phi1: float, phi2: float, method: str) -> View:
        pixels = show(method)
        col, row = (round((v + np.pi) / h) for v in (phi1, phi2))
        col, row = min(max(col, 0), n - 1), min(max(row, 0), n - 1)
        start = np.array([axis[col], axis[row]])  # the grid point: the pixel's own start
        r = solve_ik(arm, g, phi0=start, method=method, restarts=0)
        label = int(analysis.basin_labels([r.status], r.phi[None])[0])
        travel = float(np.linalg.norm(np.diff(r.phis, axis=0), axis=1).sum())
        tips = np.array([arm.end_effector(p) for p in r.phis])
        tip_length = float(np.linalg.norm(np.diff(tips, axis=0), axis=1).sum())
        artists["cross"][0].set_xdata([start[0], start[0]])
        artists["cross"][1].set_ydata([start[1], start[1]])
        plotting.update_points(artists["start_mark"], start)
        wrapped = analysis.wrap_angles(r.phis)
        jumps = np.abs(np.diff(wrapped, axis=0)).max(axis=1, initial=0.0) > np.pi
        rows: list[Any] = [wrapped[:1]]
        for k in range(1, len(wrapped)):  # break the line where an angle wraps around
            rows += ([np.full((1, 2), np.nan)] if jumps[k - 1] else []) + [wrapped[k: k + 1]]
        plotting.update_points(artists["joint_path"], np.vstack(rows))
        plotting.update_points(artists["end_mark"], wrapped[-1])
        color = plotting.METHOD_COLORS[method]
        for line in (artists["chain"]["links"], faint):
            line.set_color(color)
        artists["chain"]["joints"].set_markeredgecolor(color)
        plotting.update_chain(artists["start"], arm, start)
        plotting.update_chain(artists["chain"], arm, r.phis[-1])
        faint.set_data(*_arms_line(arm, r.phis[1:-1]).T)
        plotting.update_points(artists["path"], tips)
        name = analysis.BASIN_NAMES[label]
        hex_color = to_hex(plotting.BASIN_CLASSES[label][1])
        text = (f"<code>{method} from the start Φ₀ = {vector_text(start)}: {r.status} after "
                f"{r.iterations} iterations</code><br><code>the end: <b aria-hidden='true' "
                f"style='color:{hex_color}'>■</b> {name}; final Φ = "
                f"{vector_text(analysis.wrap_angles(r.phi))} (wrapped)</code><br><code>path: "
                f"the joints travel Σ‖ΔΦ‖ = {travel:.2f} rad, the tip {tip_length:.2f}</code>")
        return text, {"start": start, "method": method, "result": r, "label": label,
                      "pixel_label": int(pixels[row, col]), "travel": travel,
                      "tip_length": tip_length, "pixel": (row, col)}

    classes = ", ".join(  # "converged, elbow up (sin φ₂ < 0)" is "converged elbow up"
        f"{color_name(to_hex(color))} for {re.sub(r' [(].*', '', name).replace(',', '')}"
        for name, color in plotting.BASIN_CLASSES)
    description = ("Left: the basins picture, every start (φ₁, φ₂) of a grid over [−π, π]² "
                   f"coloured by how the method ends from it ({classes}); a white crosshair "
                   "and dot mark the start, a white line the joints' path, ending in a "
                   "cross. Right: the 2-link arm's start dark grey, a faint arm per "
                   "iteration, the last pose in the method's colour, the tip's path black "
                   "and the goal a vermillion star. The sliders φ₁, φ₂, or a click or drag "
                   "on the picture, pick the start; buttons pick the method.")
    demo = Demo(fig, artists, controls, update, title=title, description=description)
    demo.enable_goal_drag(ax_b, x="phi1", y="phi2")
    return demo

"""Several end effectors and the null space: the Y tree with two goals, and a redundant arm
whose elbow moves while its hand stays put."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import plotting
from .._validation import FloatArray
from ..chain import PlanarArm, planar_arm
from ..ik import solve_ik
from ..plotting.trees import TIP_STYLES, draw_tree, draw_tree_goals, update_tree, update_tree_goals
from ..robots import y_tree
from ..tree import Tree
from .base import Demo, View, check_chain, color_name, pose, slider, vector_text


def y_tree_demo(tree: Tree | None = None, phi: ArrayLike | None = None,
                title: str = "two end effectors, one skeleton") -> Demo:
    """Move both goals of a tree with two end effectors; each move solves both at once.

    Sliders ``goal1_x``, ``goal1_y``, ``goal1_z`` place g₁ and ``goal2_x`` … ``goal2_z``
    place g₂; ``weight1`` is w₁, the weight of e₁ (e₂ keeps w₂ = 1). Each change runs
    ``solve_ik(tree, [g1, g2], phi0=last answer, weights=[w1, 1], restarts=0)``: warm
    started, as an animation would. The 3-D figure (y up) shows the tree, each branch in
    its end effector's colour and line style, the tips and the goals (stars); the readout
    prints each |g_k − e_k|, the status and the iterations.

    Parameters
    ----------
    tree : Tree, optional
        A tree with two end effectors; default: Buss's Y tree (``ll.robots.y_tree()``).
    phi : array_like, shape (M,), optional
        The start pose; its end effectors are the first goals. Default: a bent pose.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"tree"`` (draw_tree dict), ``"goals"`` (two stars); ``state``:
        ``goals`` (2, 3), ``weights`` (2,), ``result`` (the IKResult), ``errors`` (2,).
    """
    which = "Buss's Y tree" if tree is None else "a tree with two end effectors"
    tree = y_tree() if tree is None else tree
    if not isinstance(tree, Tree) or tree.tip_count != 2:
        raise ValueError(f"tree must be a Tree with two end effectors, got {tree!r}")
    start = pose(tree, phi, default=(0.1, 0.2, -0.2, 0.3, 0.3, 0.2, 0.2))  # type: ignore[arg-type]
    e0 = tree.end_effectors(start)
    fig, ax = plotting.new_figure(figsize=(6.4, 5.6), subplot_kw={"projection": "3d"},
                                  gridspec_kw={"left": 0.0, "right": 0.97, "bottom": 0.02,
                                               "top": 0.95})
    points = tree.joint_positions(start)
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    half = 0.5 * float(np.ptp(points, axis=0).max()) + 0.2 * tree.reach
    lo, hi = center - half, center + half  # the box drawn, and the goal sliders' ranges
    for k, set_lim in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        set_lim(lo[k], hi[k])
    ax.set_box_aspect((1, 1, 1), zoom=1.0)
    ax.view_init(elev=20, azim=-30, vertical_axis="y")  # y up, x across the screen
    ax.locator_params(nbins=5)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_title(title)
    artists: dict[str, Any] = {"tree": draw_tree(ax, tree, start),
                               "goals": draw_tree_goals(ax, e0)}
    ax.legend(handles=artists["tree"]["branches"], loc="upper left", fontsize=9)
    controls: dict[str, Any] = {}
    for k in range(2):
        for j, axis in enumerate("xyz"):
            name = f"goal{k + 1}_{axis}"
            controls[name] = slider(name, round(float(e0[k, j]), 2), round(float(lo[j]), 2),
                                    round(float(hi[j]), 2), description=f"g{k + 1} {axis}")
    controls["weight1"] = slider("weight1", 1.0, 0.1, 10.0, step=0.1, description="w1",
                                 readout_format=".1f")
    memory: dict[str, FloatArray] = {"phi": start}

    def update(**values: float) -> View:
        goals = np.array([[values[f"goal{k + 1}_{a}"] for a in "xyz"] for k in range(2)])
        weights = np.array([values["weight1"], 1.0])
        r = solve_ik(tree, goals, phi0=memory["phi"], weights=weights, restarts=0)
        memory["phi"] = r.phi
        update_tree(artists["tree"], tree, r.phi)
        update_tree_goals(artists["goals"], goals)
        errors = np.linalg.norm(tree.end_effectors(r.phi) - goals, axis=1)
        lines = [f"<code>{r.status} after {r.iterations} iterations, w1 = {weights[0]:.1f}, "
                 f"w2 = 1.0</code>"]
        lines += [f"<code>e{k + 1}: |g{k + 1} - e{k + 1}| = {errors[k]:.1e}, "
                  f"e{k + 1} = {vector_text(r.e[k], 2)}</code>" for k in range(2)]
        return "<br>".join(lines), {"goals": goals, "weights": weights, "result": r,
                                    "errors": errors}

    styles = {"-": "solid", "--": "dashed", "-.": "dash-dotted", ":": "dotted"}
    first, second = (f"{styles[st['linestyle']]} {color_name(st['color'])}"
                     for st in TIP_STYLES[:2])
    description = (f"{which[0].upper()}{which[1:]} in 3-D, y up: the branch to e1 {first} and "
                   f"the branch to e2 {second} (legend), the joints white circles, the base "
                   f"a black square, each tip a dot and its goal a star of its colour. "
                   f"Sliders move the goals g1 and g2 in x, y and z, and w1 weighs e1 "
                   f"against e2 (w2 = 1).")
    return Demo(fig, artists, controls, update, title=title, description=description)


def null_motion(arm: PlanarArm, phi: ArrayLike, amount: float, direction: ArrayLike,
                step: float = 0.02, corrections: int = 2) -> FloatArray:
    """Poses reached by moving along the null space of J for a joint-space length ``amount``.

    Each step: z ← (I − J⁺J) z, normalized (z starts as ``direction``), then
    ΔΦ = ``step`` · z, and ``corrections`` pseudo-inverse steps ΔΦ = J⁺ (e₀ − e) put the
    hand back on e₀ (the null space holds e only to first order). Negative ``amount`` moves
    the other way.

    Returns
    -------
    ndarray, shape (n + 1, M)
        Every pose, the first being ``phi``.
    """
    now: FloatArray = np.array(phi, dtype=float)
    e0 = arm.end_effector(now)
    z = np.asarray(direction, dtype=float) * np.sign(amount)
    n = int(np.ceil(abs(amount) / step - 1e-9))
    phis = [now.copy()]
    for _ in range(n):
        J = arm.jacobian(now)
        N = np.eye(arm.dof) - np.linalg.pinv(J) @ J   # the projector I − J⁺J
        z = N @ z
        size = np.linalg.norm(z)
        if size < 1e-12:                               # no joint motion keeps e: stop here
            break
        z = z / size
        now = now + abs(amount) / n * z
        for _ in range(corrections):                   # re-project the hand onto e₀
            now = now + np.linalg.pinv(arm.jacobian(now)) @ (e0 - arm.end_effector(now))
        phis.append(now.copy())
    return np.array(phis)


def nullspace_demo(arm: PlanarArm | None = None, phi: ArrayLike | None = None,
                   direction: ArrayLike | None = None,
                   title: str = "the null space: the elbow moves, the hand stays") -> Demo:
    """A redundant planar arm whose joints move along the null space of J.

    The slider ``null`` is a length s in joint space: the pose is the start pose moved by
    :func:`null_motion` (ΔΦ = (I − J⁺J) z, step by step, z starting along ``direction``)
    for s (negative: the other way). The figure shows the arm, the start pose (faint), the
    hand's goal e₀ (the start's end effector, a star) and the paths the inner joints trace;
    the readout prints Φ and the hand's error |e − e₀|.

    Parameters
    ----------
    arm : PlanarArm, optional
        More joints than 2; default ``planar_arm([1/3, 1/3, 1/3])``.
    phi : array_like, shape (M,), optional
        The start pose; default (0.9, 1.2, 1.2, 0.4, …), a bent arm.
    direction : array_like, shape (M,), optional
        The first z; default: turn the shoulder, (1, 0, …, 0).
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"arm"``, ``"start"`` (draw_chain dicts), ``"hand"`` (the star),
        ``"traces"`` (one path per inner joint); ``state``: ``phis`` (the path), ``phi``,
        ``e``, ``e0``, ``hand_error``, ``null_residual`` (max |J (I − J⁺J)|).
    """
    arm = check_chain(planar_arm([1 / 3] * 3) if arm is None else arm, 2)
    if arm.dof <= 2:
        raise ValueError(f"arm must have more than 2 joints (a null space), got {arm.dof}")
    start = pose(arm, phi, default=(0.9, 1.2, 1.2))
    z0 = np.eye(arm.dof)[0] if direction is None else np.asarray(direction, dtype=float)
    if z0.shape != (arm.dof,) or not np.all(np.isfinite(z0)) or not np.any(z0):
        raise ValueError(f"direction must be {arm.dof} finite numbers, not all 0, "
                         f"got {direction!r}")
    e0 = arm.end_effector(start)
    fig, ax = plotting.new_figure(figsize=(5.6, 5.0))
    plotting.frame_chain(ax, arm, margin=0.1 * arm.reach)
    ax.set_title(title, fontsize=11)
    artists: dict[str, Any] = {
        "start": plotting.draw_chain(ax, arm, start, color="0.6", alpha=0.5, base=False,
                                     tip=False, zorder=2, label="start pose"),
        "traces": [plotting.draw_points(ax, arm.joint_positions(start)[i:i + 1], connect=True,
                                        color=TIP_STYLES[1]["color"], linestyle=":",
                                        linewidth=1.5, label="inner joints' paths" if i == 1
                                        else None) for i in range(1, arm.dof)],
        "arm": plotting.draw_chain(ax, arm, start, label="arm"),
        "hand": plotting.draw_goal_marker(ax, e0, color="#E69F00", label="e₀ (hand held here)"),
    }
    ax.legend(loc="lower left", fontsize=9)
    controls = {"null": slider("null", 0.0, -3.0, 3.0, description="null")}

    def update(**values: float) -> View:
        phis = null_motion(arm, start, values["null"], z0)
        phi = phis[-1]
        plotting.update_chain(artists["arm"], arm, phi)
        points = arm.joint_positions(phis)  # (n + 1, M + 1, 2)
        for i, line in enumerate(artists["traces"], start=1):
            plotting.update_points(line, points[:, i])
        e = arm.end_effector(phi)
        J = arm.jacobian(phi)
        residual = float(np.abs(J @ (np.eye(arm.dof) - np.linalg.pinv(J) @ J)).max())
        error = float(np.linalg.norm(e - e0))
        text = (f"<code>s = {values['null']:+.2f}: phi = {vector_text(phi, 2)}, "
                f"|e - e0| = {error:.1e}, max |J (I - J+J)| = {residual:.0e}</code>")
        return text, {"phis": phis, "phi": phi, "e": e, "e0": e0, "hand_error": error,
                      "null_residual": residual}

    description = (f"A redundant {arm.dof}-link planar arm in blue, its start pose faint "
                   f"grey, the hand's point e₀ an orange star and the paths its inner joints "
                   f"trace as dotted {color_name(TIP_STYLES[1]['color'])} lines. The slider s "
                   f"moves the joints along the null space of J, either way from the start: "
                   f"the elbow moves, the hand stays on e₀.")
    return Demo(fig, artists, controls, update, title=title, description=description)

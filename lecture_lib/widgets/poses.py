"""The full pose: a goal frame from sliders, solved for position only and for the pose."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import plotting
from .._validation import FloatArray
from ..chain import Chain
from ..ik import solve_ik
from ..plotting.frames import draw_frame, update_frame
from ..robots import ur5
from ..transforms import goal_frame, rotation_vector, rpy_angles
from .base import Demo, View, check_chain, pose, slider, vector_text

_ANGLES = ("roll", "pitch", "yaw")


def pose_demo(chain: Chain | None = None, phi: ArrayLike | None = None,
              title: str = "position only vs the full pose") -> Demo:
    """Move a goal frame; see a position-only solve and a full-pose solve side by side.

    Sliders ``goal_x``, ``goal_y``, ``goal_z`` place the goal and ``roll``, ``pitch``,
    ``yaw`` turn it (R_g = R_z(yaw) R_y(pitch) R_x(roll)). Each change solves twice, each
    warm-started from its last answer: on the left ``solve_ik(chain, g_position)`` (e has
    3 DOFs: the hand goes to the point but turns as it likes), on the right
    ``solve_ik(chain, goal_frame)`` (e has 6 DOFs: the hand's frame, drawn solid, must
    match the goal's, drawn thin). The readout prints, for both, the status, the position
    error and the angle still to turn.

    Parameters
    ----------
    chain : Chain, optional
        A spatial chain; default: the UR5 (six hinges).
    phi : array_like, shape (M,), optional
        The start pose; its end frame is the first goal.
    title : str

    Returns
    -------
    Demo
        ``artists``: ``"position"`` and ``"pose"`` (draw_chain dicts), ``"frames"`` (the
        two hands' frames), ``"goals"`` (the goal frame on each side); ``state``:
        ``goal`` (4x4), ``position``, ``pose`` (the two IKResults).
    """
    robot = "the UR5" if chain is None else f"a {chain.dof}-joint arm"
    arm = check_chain(ur5() if chain is None else chain, 3)
    start = pose(arm, phi, default=(0.3, -1.2, 1.5, -1.6, -1.5, 0.0))
    T0 = arm.end_frame(start)
    fig, axes = plotting.new_figure(1, 2, figsize=(9.0, 4.6),
                                    subplot_kw={"projection": "3d"},
                                    gridspec_kw={"left": 0.0, "right": 0.95, "wspace": 0.08})
    length = 0.25 * arm.reach
    artists: dict[str, Any] = {"frames": [], "goals": []}
    for ax, key, heading in zip(axes, ("position", "pose"),
                                ("position only: e has 3 DOFs", "full pose: e has 6 DOFs"),
                                strict=True):
        plotting.frame_chain(ax, arm, margin=-0.45 * arm.reach)
        ax.view_init(elev=20, azim=-60)
        ax.set_title(heading, fontsize=10)
        artists[key] = plotting.draw_chain(ax, arm, start)
        artists["goals"].append(draw_frame(ax, T0, length=length, label="g", linewidth=1.5,
                                           color="0.35"))
        artists["frames"].append(draw_frame(ax, T0, length=length, label="e"))
    fig.suptitle(title)
    e0 = T0[:3, 3]
    base, reach = arm.base, arm.reach
    controls: dict[str, Any] = {
        f"goal_{axis}": slider(f"goal_{axis}", round(float(e0[k]), 2),
                               round(float(base[k] - reach), 2), round(float(base[k] + reach), 2),
                               description=f"g_{axis}")
        for k, axis in enumerate("xyz")}
    rpy0 = rpy_angles(T0[:3, :3])
    for name, angle in zip(_ANGLES, rpy0, strict=True):
        controls[name] = slider(name, round(float(angle), 2), -3.14, 3.14, description=name)
    memory: dict[str, FloatArray] = {"position": start, "pose": start}

    def update(**values: float) -> View:
        goal = goal_frame([values["goal_x"], values["goal_y"], values["goal_z"]],
                          rpy=[values[name] for name in _ANGLES])
        results = {"position": solve_ik(arm, goal[:3, 3], phi0=memory["position"]),
                   "pose": solve_ik(arm, goal, phi0=memory["pose"])}
        lines = []
        for k, (key, r) in enumerate(results.items()):
            memory[key] = r.phi
            plotting.update_chain(artists[key], arm, r.phi)
            T = arm.end_frame(r.phi)
            update_frame(artists["frames"][k], T)
            update_frame(artists["goals"][k], goal)
            turn = np.linalg.norm(rotation_vector(goal[:3, :3] @ T[:3, :3].T))  # R_g R_eᵀ
            lines.append(f"<code>{key:>8}: {r.status:<11} |g - e| = {r.error:.1e}, "
                         f"angle to turn = {turn:.3f} rad, phi = {vector_text(r.phi, 2)}</code>")
        return "<br>".join(lines), {"goal": goal, **results}

    description = (f"Two 3-D views of {robot} (links blue) reaching for one goal frame: left, "
                   f"solved for the position only (e has 3 DOFs), right, for the full pose "
                   f"(6 DOFs). In each, the hand's frame is drawn in colour (x vermillion "
                   f"solid, y green dashed, z blue dotted; x_e, y_e, z_e) and the goal frame "
                   f"thin and grey (x_g, y_g, z_g). The sliders g_x, g_y, g_z place the "
                   f"goal; roll, pitch and yaw turn it.")
    return Demo(fig, artists, controls, update, title=title, description=description)

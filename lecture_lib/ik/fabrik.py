"""FABRIK, forward and backward reaching inverse kinematics (Aristidou & Lasenby 2011).

No Jacobian: FABRIK moves the joint positions p₀ … p_M (p_M the end effector) along the
chain, keeping every link its length lᵢ = |p_{i+1} − pᵢ|, in two passes per iteration:

- backward, from the end effector to the base: put p_M on the goal g, then each pᵢ on the
  line from the new p_{i+1} to the old pᵢ, lᵢ away from p_{i+1};
- forward, from the base out: put p₀ back on the base, then each p_{i+1} on the line from
  the new pᵢ to p_{i+1}, lᵢ away from pᵢ.

The angles come from the positions, φᵢ = θᵢ − θ_{i−1} with θᵢ the direction of link i. Joint
limits are honoured inside the forward pass: each φᵢ is clamped into its limits before link
i is placed, so link i points along the clamped angle and the pass continues from there;
the positions are then exactly the forward kinematics of the clamped angles.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from .._validation import FloatArray
from ..chain import PlanarArm
from .skeleton import Skeleton


def wrap_angle(x: FloatArray) -> FloatArray:
    """``x`` wrapped into [−π, π)."""
    return np.mod(x + np.pi, 2.0 * np.pi) - np.pi


def fabrik_pass(arm: Skeleton, phi: FloatArray, goal: FloatArray, beta: float) -> FloatArray:
    """One FABRIK iteration (a backward and a forward pass) for a planar arm.

    Parameters
    ----------
    arm : PlanarArm
    phi : ndarray, shape (M,) or (B, M)
    goal : ndarray, shape (2,) or (B, 2)
    beta : float
        β: the new pose is Φ + β (Φ_FABRIK − Φ), within the limits for any 0 < β <= 1.

    Returns
    -------
    ndarray, shape (M,) or (B, M)

    Notes
    -----
    Backward: :math:`p_M \\leftarrow g`, then
    :math:`p_i \\leftarrow p_{i+1} + l_i \\frac{p_i - p_{i+1}}{|p_i - p_{i+1}|}`.
    Forward: :math:`p_0 \\leftarrow` base, then θᵢ = the direction of p_{i+1} − pᵢ,
    :math:`\\phi_i = \\mathrm{clamp}(\\theta_i - \\theta_{i-1})` (the representative of the
    angle nearest the old φᵢ), :math:`p_{i+1} \\leftarrow p_i + l_i (\\cos, \\sin)(\\theta_{i-1}
    + \\phi_i)`. Where two points coincide, the link keeps its old direction.

    Examples
    --------
    >>> from lecture_lib.chain import planar_arm
    >>> arm = planar_arm([1.0, 1.0])
    >>> phi = np.array([0.3, 0.3])
    >>> for _ in range(30):
    ...     phi = fabrik_pass(arm, phi, np.array([1.0, 1.0]), 1.0)
    >>> np.round(arm.end_effector(phi), 6) + 0.0
    array([1., 1.])
    """
    if not isinstance(arm, PlanarArm):
        raise TypeError(f"arm must be a planar arm (ll.planar_arm) for FABRIK, got {arm!r}")
    lengths = np.asarray(arm.lengths, dtype=float)
    M = lengths.shape[0]
    tiny = 1e-12 * float(lengths.sum())
    theta = np.cumsum(phi, axis=-1)  # each link's direction now
    p = arm.joint_positions(phi).copy()  # (..., M + 1, 2)
    # backward: from the goal to the base
    p[..., M, :] = goal
    for i in reversed(range(M)):
        d = p[..., i, :] - p[..., i + 1, :]
        n = np.sqrt(np.sum(d * d, axis=-1))[..., None]
        back = -np.stack([np.cos(theta[..., i]), np.sin(theta[..., i])], axis=-1)
        u = np.where(n > tiny, d / np.maximum(n, tiny), back)
        p[..., i, :] = p[..., i + 1, :] + lengths[i] * u
    # forward: from the base out, each angle clamped into its limits before the link is placed
    new = np.empty_like(phi)
    p[..., 0, :] = arm.base[:2]
    before = np.zeros(phi.shape[:-1])  # θ_{i-1}, the direction of the link before
    for i in range(M):
        d = p[..., i + 1, :] - p[..., i, :]
        n = np.sqrt(np.sum(d * d, axis=-1))
        direction = np.where(n > tiny, np.arctan2(d[..., 1], d[..., 0]), theta[..., i])
        turn = phi[..., i] + wrap_angle(direction - before - phi[..., i])
        new[..., i] = np.clip(turn, arm.lower[i], arm.upper[i])
        before = before + new[..., i]
        p[..., i + 1, :] = p[..., i, :] + lengths[i] * np.stack(
            [np.cos(before), np.sin(before)], axis=-1)
    if beta == 1.0:
        return new
    return cast(FloatArray, np.clip(phi + beta * (new - phi), arm.lower, arm.upper))

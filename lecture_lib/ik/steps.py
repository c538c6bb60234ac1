"""The step rules: how ΔΦ comes from J and Δe, one small function per method.

Each rule takes one Jacobian J (N, M) with Δe (N,), or a batch of B goals at once, J (B, N, M)
with Δe (B, N), and returns ΔΦ of shape (M,) or (B, M). ``damping`` is λ: a number, or one
per goal (B,).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeAlias, cast

import numpy as np
from numpy.typing import NDArray

from .._validation import FloatArray
from ..tree import Tree
from .skeleton import Skeleton

#: A square J whose condition number exceeds this is treated as singular by "inverse".
SINGULAR_COND = 1e10
TINY = 1e-300

#: λ₀ of the adaptive damping (:func:`adaptive_damping`), per unit of the chain's length: it
#: keeps J Jᵀ + λ² I solvable as Δe → 0 and damps nothing else. (At 10⁻³, as large as the
#: last steps' Δe, it slowed a goal near the base of a two-link arm, where J's smaller σ is
#: |e|, to 1 % of the error per step, 200 iterations and every restart. At 10⁻⁶, λ₀² is
#: 10⁻¹² of J Jᵀ, near round-off: a robot in millimetres then took other steps than in
#: metres on rare goals.)
LAMBDA0 = 1e-5

#: A joint this close to a limit (radians, or the chain's length unit for a slider) is at it.
AT_LIMIT = 1e-12

StepRule: TypeAlias = Callable[[FloatArray, FloatArray, "FloatArray | float"], FloatArray]


# --- linear algebra for one J (N, M) or a batch (B, N, M) alike -----------------------------
def transposed(J: FloatArray) -> FloatArray:
    """Jᵀ, for one J or a batch."""
    return J.T if J.ndim == 2 else np.swapaxes(J, -1, -2)


def matvec(A: FloatArray, x: FloatArray) -> FloatArray:
    """A x, for one matrix and vector or a batch of them."""
    return A @ x if A.ndim == 2 else (A @ x[..., None])[..., 0]


def dot(u: FloatArray, v: FloatArray) -> FloatArray:
    """⟨u, v⟩ along the last axis."""
    return cast(FloatArray, u @ v if u.ndim == 1 else np.einsum("...n,...n->...", u, v))


def sum_of_squares(A: FloatArray) -> FloatArray:
    """‖A‖²_F of one matrix, or of each matrix in a batch."""
    return cast(FloatArray, np.vdot(A, A) if A.ndim == 2 else np.einsum("...nm,...nm->...", A, A))


def solve_spd(A: FloatArray, b: FloatArray, shift: float = 0.0) -> FloatArray:
    """x with (A + shift I) x = b, for one symmetric positive definite A + shift I (N, N)
    and b (N,).

    For N = 2 or 3 (a position goal's J Jᵀ + λ² I) by Cholesky, A + shift I = L Lᵀ, on plain
    numbers: for so small a matrix ``np.linalg.solve`` spends far longer in its call than in
    its arithmetic. A pivot that is not positive and finite (the matrix not safely positive
    definite, or its entries so large that they overflow) falls back to ``np.linalg.solve``.

    Examples
    --------
    >>> solve_spd(np.array([[4.0, 2.0], [2.0, 3.0]]), np.array([2.0, 1.0]))
    array([0.5, 0. ])
    >>> solve_spd(np.array([[3.0, 2.0], [2.0, 2.0]]), np.array([2.0, 1.0]), shift=1.0)
    array([0.5, 0. ])
    """
    n = b.shape[0]
    if n == 2:
        (a00, a01), (_, a11) = A.tolist()
        a00, a11 = a00 + shift, a11 + shift
        l00 = math.sqrt(a00) if a00 > 0.0 else 0.0
        l10 = a01 / l00 if 0.0 < l00 < math.inf else math.nan
        d11 = a11 - l10 * l10
        if 0.0 < d11 < math.inf:
            l11 = math.sqrt(d11)
            b0, b1 = b.tolist()
            z0 = b0 / l00
            z1 = (b1 - l10 * z0) / l11               # L z = b
            x1 = z1 / l11
            return np.array([(z0 - l10 * x1) / l00, x1])  # Lᵀ x = z
    elif n == 3:
        (a00, a01, a02), (_, a11, a12), (_, _, a22) = A.tolist()
        a00, a11, a22 = a00 + shift, a11 + shift, a22 + shift
        l00 = math.sqrt(a00) if a00 > 0.0 else 0.0
        if 0.0 < l00 < math.inf:
            l10, l20 = a01 / l00, a02 / l00
            d11 = a11 - l10 * l10
            l11 = math.sqrt(d11) if 0.0 < d11 < math.inf else 0.0
            l21 = (a12 - l20 * l10) / l11 if l11 > 0.0 else math.nan
            d22 = a22 - l20 * l20 - l21 * l21
            if 0.0 < d22 < math.inf:
                l22 = math.sqrt(d22)
                b0, b1, b2 = b.tolist()
                z0 = b0 / l00
                z1 = (b1 - l10 * z0) / l11
                z2 = (b2 - l20 * z0 - l21 * z1) / l22   # L z = b
                x2 = z2 / l22
                x1 = (z1 - l21 * x2) / l11
                return np.array([(z0 - l10 * x1 - l20 * x2) / l00, x1, x2])  # Lᵀ x = z
    if shift:
        A = A + shift * np.eye(n)
    return cast(FloatArray, np.linalg.solve(A, b))


def into_limits(chain: Skeleton, phi: FloatArray) -> FloatArray:
    """Φ (M,) or (B, M) clamped into the chain's joint limits (what ``np.clip`` gives,
    without its call overhead); unchanged for a chain without limits."""
    if not chain.has_limits:
        return phi
    return cast(FloatArray, np.minimum(np.maximum(phi, chain.lower), chain.upper))


def norms(v: FloatArray) -> FloatArray:
    """|v| along the last axis: a number for one vector, (B,) for a batch."""
    return cast(FloatArray, np.sqrt(dot(v, v)))


def step_inverse(J: FloatArray, de: FloatArray, damping: FloatArray | float = 0.0) -> FloatArray:
    """ΔΦ = J⁻¹ Δe, the lecture's step (square J only).

    Examples
    --------
    >>> J = np.array([[0.0, -1.0], [2.0, 1.0]])
    >>> step_inverse(J, np.array([1.0, 0.0]))
    array([ 0.5, -1. ])
    """
    return cast(FloatArray, np.linalg.solve(J, de[..., None])[..., 0])


def step_transpose(J: FloatArray, de: FloatArray, damping: FloatArray | float = 0.0) -> FloatArray:
    """ΔΦ = α Jᵀ Δe: gradient descent on ½‖g − e(Φ)‖², whose gradient is −Jᵀ(g − e).

    α = ⟨Δe, J Jᵀ Δe⟩ / ‖J Jᵀ Δe‖² makes J ΔΦ (the predicted change of e) the point of the
    line through α J Jᵀ Δe closest to Δe (Buss 2004).
    """
    dphi = matvec(transposed(J), de)
    jjt_de = matvec(J, dphi)
    num, den = dot(de, jjt_de), dot(jjt_de, jjt_de)
    alpha = np.divide(num, den, out=np.zeros_like(num), where=den > TINY)
    return alpha[..., None] * dphi


def step_pinv(J: FloatArray, de: FloatArray, damping: FloatArray | float = 0.0) -> FloatArray:
    """ΔΦ = J⁺ Δe, the Moore-Penrose pseudo-inverse (least squares, least norm).

    J⁺ = Σ (1/σᵢ) vᵢ uᵢᵀ over the singular values σᵢ > 10⁻¹⁰ σ_max: directions with
    σᵢ = 0 are dropped, so J⁺ exists at a singular pose, but a small σᵢ makes a large step.
    """
    return matvec(cast(FloatArray, np.linalg.pinv(J, rcond=1e-10)), de)


def step_dls(J: FloatArray, de: FloatArray, damping: FloatArray | float) -> FloatArray:
    """ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe, damped least squares (λ = ``damping``).

    Along each singular direction the step is σ/(σ² + λ²) times Δe's component, never more
    than 1/(2λ): DLS is Levenberg-Marquardt for ½‖g − e(Φ)‖².

    Examples
    --------
    >>> J = np.array([[0.0, -1.0], [2.0, 1.0]])
    >>> bool(np.allclose(step_dls(J, np.array([1.0, 0.0]), 1e-9), [0.5, -1.0]))
    True
    """
    if J.ndim == 2:
        lam = float(damping)
        return cast(FloatArray, J.T @ solve_spd(J @ J.T, de, shift=lam * lam))  # J Jᵀ + λ² I
    A = J @ transposed(J)
    np.einsum("...ii->...i", A)[...] += np.square(damping)[..., None]  # + λ² I, in place
    return matvec(transposed(J), cast(FloatArray, np.linalg.solve(A, de[..., None])[..., 0]))


STEPS: dict[str, StepRule] = {
    "inverse": step_inverse, "transpose": step_transpose, "pinv": step_pinv, "dls": step_dls}


def clamp_step(de: FloatArray, max_step: float) -> FloatArray:
    """Δe shortened to at most ``max_step`` (Buss 2004), so a far goal is approached in
    steps the linear model can trust; for one Δe (N,) or a batch (B, N)."""
    length = norms(de)
    if de.ndim == 1:
        return de * (max_step / length) if length > max_step else de
    return de * np.minimum(1.0, max_step / np.maximum(length, TINY))[..., None]


def adaptive_damping(de: FloatArray, lam0: float) -> FloatArray | float:
    """Sugihara's λ = √(½‖Δe‖² + λ₀²): strong damping far from the goal and near singular
    poses, fading to λ₀ as Δe shrinks, so the last steps are (almost) Gauss-Newton steps.

    DLS never steps further than ‖ΔΦ‖ ≤ ‖Δe‖/(2λ), and this λ ≥ ‖Δe‖/√2, so a hinge chain
    turns by at most 1/√2 ≈ 0.71 rad in one step, however singular J is.
    """
    lam2 = 0.5 * dot(de, de) + lam0 * lam0
    return math.sqrt(lam2) if de.ndim == 1 else cast(FloatArray, np.sqrt(lam2))  # one goal: a float


def pinned_joints(phi: FloatArray, dphi: FloatArray, lower: FloatArray,
                  upper: FloatArray) -> NDArray[np.bool_]:
    """Joints at a limit (within :data:`AT_LIMIT`) that ΔΦ pushes further out: (M,) or (B, M)
    booleans. The margin keeps a joint that round-off left a hair inside its limit from
    counting as free, so one goal and a batch make the same decision."""
    return (((phi <= lower + AT_LIMIT) & (dphi < 0))
            | ((phi >= upper - AT_LIMIT) & (dphi > 0)))


def null_step(step: StepRule, J: FloatArray, z: FloatArray,
              damping: FloatArray | float) -> FloatArray:
    """(I − S J) z for a linear step rule ΔΦ = S Δe (pinv: S = J⁺; dls: S = J_λ⁺), computed
    as z − S (J z): the part of the joint motion z that does not move e (to first order).

    For one J (N, M) with z (M,), or a batch (B, N, M) with (B, M).
    """
    return z - step(J, matvec(J, z), damping)


def step_within_limits(step: StepRule, J: FloatArray, de: FloatArray,
                       damping: FloatArray | float, phi: FloatArray, chain: Skeleton,
                       scale: FloatArray | None = None,
                       z: FloatArray | None = None) -> FloatArray:
    """ΔΦ from ``step``; a joint pinned at its limit leaves J (its column is zeroed) and the
    step is taken again, so the other joints do its share of Δe. (Not for the lecture's
    square J⁻¹: without a column it is singular; the clamp to the limits is all it gets.)

    ``scale`` (M,), if given, measures each joint in its own unit first: the step is taken
    for J·diag(scale) and ΔΦ = diag(scale)·ΔΨ. With a slider's unit the chain's length,
    a slider's travel and a hinge's angle move the tip alike, whatever the length units.

    ``z`` (M,) or (B, M), if given, is a secondary joint motion: its null-space part
    (I − S J) z is added (see :func:`null_step`); a pinned joint's share of z is dropped.
    """
    Js = J if scale is None else J * scale
    zs = None if z is None else (z if scale is None else z / scale)
    dphi = step(Js, de, damping)
    if zs is not None:
        dphi = dphi + null_step(step, Js, zs, damping)
    if chain.has_limits and step is not step_inverse:  # J⁻¹ has no joint to spare
        pinned = pinned_joints(phi, dphi, chain.lower, chain.upper)
        if J.ndim == 2:
            if pinned.any():
                Jm = np.where(pinned, 0.0, Js)
                dphi = step(Jm, de, damping)
                if zs is not None:
                    dphi = dphi + null_step(step, Jm, np.where(pinned, 0.0, zs), damping)
        else:
            rows = np.flatnonzero(pinned.any(axis=1))
            if rows.size:
                lam = np.asarray(damping)[rows] if np.ndim(damping) else damping
                Jm = np.where(pinned[rows][:, None, :], 0.0, Js[rows])
                dphi[rows] = step(Jm, de[rows], lam)
                if zs is not None:
                    dphi[rows] += null_step(step, Jm, np.where(pinned[rows], 0.0, zs[rows]),
                                            lam)
    return dphi if scale is None else dphi * scale


def ccd_sweep(chain: Skeleton, phi: FloatArray, goal: FloatArray, beta: float,
              weights: FloatArray | None = None) -> FloatArray:
    """One sweep of cyclic coordinate descent (Welman 1993), from the last joint to the base.

    Each hinge turns about its world axis a'ᵢ by the angle that swings (e − r'ᵢ) onto
    (g − r'ᵢ) in the plane normal to a'ᵢ; each slider moves by a'ᵢ · (g − e). Each move is
    scaled by β and clamped to the joint's limits before the next joint looks. A hinge whose
    axis line passes through e (or g) has no angle to turn by, and stays. ``phi`` is one
    pose (M,) with ``goal`` (N,), or a batch (B, M) with goals (B, N).

    For a :class:`~lecture_lib.tree.Tree` (goals (K, 3) or (B, K, 3)) see
    :func:`ccd_sweep_tree`; ``weights`` (K,) weigh its end effectors.
    """
    if isinstance(chain, Tree):
        return ccd_sweep_tree(chain, phi, goal, beta, weights)
    tiny = (1e-9 * max(float(chain.segments.sum()), 1e-300)) ** 2
    phi = phi.copy()
    g = np.zeros((*goal.shape[:-1], 3))
    g[..., : goal.shape[-1]] = goal
    for i in reversed(range(chain.dof)):
        pivots, axes, e, _ = chain.kinematics(phi)
        a = axes[..., i, :]
        if chain.is_hinge[i]:
            u, v = e - pivots[..., i, :], g - pivots[..., i, :]
            u = u - dot(u, a)[..., None] * a  # project into the plane ⟂ a'
            v = v - dot(v, a)[..., None] * a
            turnable = (dot(u, u) > tiny) & (dot(v, v) > tiny)
            dphi = np.where(turnable, np.arctan2(dot(a, np.cross(u, v)), dot(u, v)), 0.0)
        else:
            dphi = dot(a, g - e)
        phi[..., i] = np.clip(phi[..., i] + beta * dphi, chain.lower[i], chain.upper[i])
    return phi


def ccd_sweep_tree(tree: Tree, phi: FloatArray, goal: FloatArray, beta: float,
                   weights: FloatArray | None = None) -> FloatArray:
    """One CCD sweep for a tree: each joint, leaves first, makes the move that best serves
    every end effector it moves.

    A hinge turns by the angle that minimizes Σ_k w_k |g_k − e_k|² over the end effectors k
    it moves (Welman's angle for one end effector):

    .. math:: \\Delta\\phi_i = \\operatorname{atan2}\\Big(\\sum_k w_k\\,
              \\mathbf{a}'_i \\cdot (\\mathbf{u}_k \\times \\mathbf{v}_k),\\
              \\sum_k w_k\\, \\mathbf{u}_k \\cdot \\mathbf{v}_k\\Big)

    with u_k, v_k the parts of (e_k − r'ᵢ) and (g_k − r'ᵢ) normal to a'ᵢ; a slider moves by
    the weighted mean of a'ᵢ · (g_k − e_k). ``phi`` (M,) with ``goal`` (K, 3), or (B, M) with
    (B, K, 3); ``weights`` (K,), default all 1.
    """
    w = np.ones(tree.tip_count) if weights is None else weights
    tiny = (1e-9 * max(float(tree.segments.sum()), 1e-300)) ** 2
    phi = phi.copy()
    for i in reversed(range(tree.dof)):
        pivots, axes, e, _ = tree.kinematics(phi)
        a = axes[..., i, None, :]  # (..., 1, 3)
        wk = w * tree.moves[i]  # (K,)
        if tree.is_hinge[i]:
            pivot = pivots[..., i, None, :]
            u, v = e - pivot, goal - pivot
            u = u - dot(u, a)[..., None] * a
            v = v - dot(v, a)[..., None] * a
            wt = np.where((dot(u, u) > tiny) & (dot(v, v) > tiny), wk, 0.0)
            num = np.sum(wt * dot(np.broadcast_to(a, u.shape), np.cross(u, v)), axis=-1)
            den = np.sum(wt * dot(u, v), axis=-1)
            dphi = np.where(np.any(wt > 0, axis=-1), np.arctan2(num, den), 0.0)
        else:
            total = float(wk.sum())
            dphi = np.sum(wk * dot(np.broadcast_to(a, e.shape), goal - e), axis=-1) / max(
                total, TINY)
        phi[..., i] = np.clip(phi[..., i] + beta * dphi, tree.lower[i], tree.upper[i])
    return phi

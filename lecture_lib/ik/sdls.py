"""Selectively damped least squares (Buss & Kim 2005): one clamp per singular direction.

DLS damps every singular direction of J with the same λ, which must be tuned by hand. SDLS
writes the pseudo-inverse step as a sum over the singular directions of
J = Σ σᵢ uᵢ vᵢᵀ and scales each term down until no joint changes by more than its own γᵢ,
which shrinks the more that direction's joint motion would move the end effectors compared
with how far they are asked to move: a direction with a small σᵢ (near a singularity) takes
a small step; any term that asks for more than its γᵢ is scaled down, even far from a
singularity, and so is the sum, to γ_max. γ_max (:data:`SDLS_MAX_ANGLE`) is the one
parameter.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from .._validation import FloatArray
from .steps import TINY

#: γ_max, the largest joint change SDLS makes in one step (radians): π/4, as in Buss & Kim.
SDLS_MAX_ANGLE = np.pi / 4

#: Singular values below this fraction of the largest are treated as zero.
SDLS_RCOND = 1e-10


def block_norms(A: FloatArray, blocks: tuple[int, ...]) -> FloatArray:
    """Σ_l ‖A_l,j‖ for every column j of A (..., N, C): the norms of each end effector's
    rows l (``blocks`` gives how many rows each end effector has), summed; shape (..., C)."""
    if sum(blocks) != A.shape[-2]:
        raise ValueError(f"blocks must add up to the rows of the Jacobian ({A.shape[-2]}), "
                         f"got {blocks}")
    total = np.zeros((*A.shape[:-2], A.shape[-1]))
    start = 0
    for n in blocks:
        total += np.sqrt(np.einsum("...nc,...nc->...c", A[..., start:start + n, :],
                                   A[..., start:start + n, :]))
        start += n
    return total


def clamp_max_abs(w: FloatArray, limit: FloatArray | float) -> FloatArray:
    """``w`` scaled down so that max |w_j| <= ``limit`` (Buss & Kim's ClampMaxAbs), along
    the last axis; ``limit`` is a number or one per row."""
    biggest = np.max(np.abs(w), axis=-1)
    scale = np.minimum(1.0, np.divide(limit, np.maximum(biggest, TINY)))
    return cast(FloatArray, w * np.asarray(scale)[..., None])


def step_sdls(J: FloatArray, de: FloatArray, damping: FloatArray | float = 0.0,
              blocks: tuple[int, ...] | None = None,
              max_angle: float = SDLS_MAX_ANGLE) -> FloatArray:
    """ΔΦ by selectively damped least squares (Buss & Kim 2005); ``damping`` is unused.

    With the singular value decomposition J = Σᵢ σᵢ uᵢ vᵢᵀ (σᵢ > 0), and the rows of J
    grouped by end effector l (``blocks``: 3 rows each in 3-D, 2 for a planar arm; the
    default is one block of all rows):

    .. math::
        \\alpha_i = \\mathbf{u}_i^T \\Delta\\mathbf{e}, \\quad
        N_i = \\sum_l \\lVert \\mathbf{u}_{l,i} \\rVert, \\quad
        M_i = \\frac{1}{\\sigma_i} \\sum_j |v_{j,i}| \\sum_l \\lVert J_{l,j} \\rVert

        \\gamma_i = \\min(1, N_i / M_i)\\, \\gamma_{max}, \\quad
        \\Delta\\Phi = \\text{ClampMaxAbs}\\Big(\\sum_i
        \\text{ClampMaxAbs}\\big(\\tfrac{\\alpha_i}{\\sigma_i} \\mathbf{v}_i, \\gamma_i\\big),
        \\gamma_{max}\\Big)

    N_i is how far the end effectors move along uᵢ per unit of it, M_i how far they could
    move when the joints turn by vᵢ/σᵢ (the pseudo-inverse's response to uᵢ): where M_i ≫ N_i
    (near a singularity) the term is clamped hard. ClampMaxAbs(w, d) scales w so that no
    |w_j| exceeds d; no term, and no step, turns a joint by more than γ_max = ``max_angle``.

    Parameters
    ----------
    J : ndarray, shape (N, M) or (B, N, M)
    de : ndarray, shape (N,) or (B, N)
        Δe, the step asked of the end effectors.
    blocks : tuple of int, optional
        Rows per end effector, summing to N.
    max_angle : float
        γ_max.

    Returns
    -------
    ndarray, shape (M,) or (B, M)

    Examples
    --------
    >>> J = np.array([[0.0, -1.0], [2.0, 1.0]])
    >>> step_sdls(J, np.array([0.01, 0.0]), blocks=(2,))  # small: the pseudo-inverse step
    array([ 0.005, -0.01 ])
    >>> np.abs(step_sdls(J, np.array([10.0, 0.0]), blocks=(2,))).max() <= np.pi / 4
    np.True_
    """
    blocks = (J.shape[-2],) if blocks is None else blocks
    U, sigma, Vt = np.linalg.svd(J, full_matrices=False)  # U (.., N, r), Vt (.., r, M)
    big = sigma.max(axis=-1, keepdims=True) if sigma.shape[-1] else sigma
    kept = (sigma > SDLS_RCOND * big) & (sigma > TINY)
    inv = np.divide(1.0, sigma, out=np.zeros_like(sigma), where=kept)
    alpha = (np.swapaxes(U, -1, -2) @ de[..., None])[..., 0]      # uᵢᵀ Δe, (.., r)
    N = block_norms(U, blocks)                                     # (.., r)
    rho = block_norms(J, blocks)                                   # Σ_l ‖J_l,j‖, (.., M)
    M = inv * (np.abs(Vt) @ rho[..., None])[..., 0]                # (.., r)
    gamma = max_angle * np.minimum(1.0, np.divide(N, M, out=np.ones_like(N), where=M > TINY))
    terms = (alpha * inv)[..., None] * Vt                          # (αᵢ/σᵢ) vᵢ, (.., r, M)
    dphi = clamp_max_abs(terms, gamma).sum(axis=-2)
    return clamp_max_abs(dphi, max_angle)

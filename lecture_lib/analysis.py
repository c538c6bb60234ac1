"""Numbers the figures show that are not kinematics or solvers themselves.

The manipulability ellipse of a Jacobian, the damped least squares filter, which solution
a solve from a start pose ended in, and the derivatives of a planar path. (Where a chain's
base is and how far it reaches are the chain's own: :attr:`Chain.base`,
:attr:`Chain.reach`, :attr:`Chain.shell`.)
Plotting and widgets draw these; nothing here draws (numpy and the library's math only).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import FloatArray
from .derivatives import numerical_jacobian


# --- the manipulability ellipse -----------------------------------------------------------
def ellipse_axes(J: ArrayLike) -> FloatArray:
    """The semi-axes σᵢuᵢ of the ellipse {J u : |u| = 1}, as columns: shape (N, min(N, M)).

    With the singular value decomposition J = U Σ Vᵀ, the unit circle's point u = vᵢ maps to
    J vᵢ = σᵢ uᵢ: the ellipse's axes point along the left singular vectors uᵢ, and are as
    long as the singular values σᵢ (longest first). A zero σ is a singular direction.

    Parameters
    ----------
    J : array_like, shape (N, M)

    Returns
    -------
    ndarray, shape (N, min(N, M))
        Column i is σᵢuᵢ.

    Examples
    --------
    >>> np.abs(ellipse_axes([[0.0, 1.0], [2.0, 0.0]]))  # 2 along y, then 1 along x (± each)
    array([[0., 1.],
           [2., 0.]])
    """
    J = np.asarray(J, dtype=float)
    U, sigma, _ = np.linalg.svd(J, full_matrices=False)
    axes: FloatArray = U * sigma
    return axes


def manipulability_ellipse(J: ArrayLike, center: ArrayLike, n: int = 121) -> FloatArray:
    """Points ``center + J u`` for unit vectors u: the manipulability ellipse, shape (n, 2).

    {J u : |u| = 1} are the end-effector velocities that unit joint speeds can produce. It
    flattens to a segment when J is singular. For a 2x2 J, u = (cos t, sin t) for t in
    [0, 2π]; for M > 2 joints, u runs over the unit circle spanned by J's two leading right
    singular vectors v₁, v₂, which traces the same ellipse: J (cos t v₁ + sin t v₂) =
    cos t σ₁u₁ + sin t σ₂u₂, the boundary x with xᵀ (J Jᵀ)⁻¹ x = 1.

    Parameters
    ----------
    J : array_like, shape (2, M)
    center : array_like, shape (2,)
    n : int
        Number of points, the first and the last equal.

    Returns
    -------
    ndarray, shape (n, 2)

    Examples
    --------
    >>> J = np.array([[2.0, 0.0], [0.0, 1.0]])  # semi-axes 2 along x, 1 along y
    >>> manipulability_ellipse(J, [1.0, 0.0], n=5).round(12) + 0.0
    array([[ 3.,  0.],
           [ 1.,  1.],
           [-1.,  0.],
           [ 1., -1.],
           [ 3.,  0.]])
    """
    J = np.asarray(J, dtype=float)[:2]
    t = np.linspace(0.0, 2.0 * np.pi, n)
    u = np.vstack([np.cos(t), np.sin(t)])
    if J.shape[1] != 2:
        _, _, vt = np.linalg.svd(J)
        u = vt[:2].T @ u
    points: FloatArray = np.asarray(center, dtype=float)[:2] + (J @ u).T
    return points


def smallest_singular_value(J: ArrayLike) -> float:
    """σ_min of J: 0 at a singular pose, the length of the ellipse's shortest semi-axis."""
    return float(np.linalg.svd(np.asarray(J, dtype=float), compute_uv=False)[-1])


# --- the damped least squares filter ------------------------------------------------------
def dls_gain(sigma: ArrayLike, lam: float) -> FloatArray:
    """DLS's gain along a singular direction: σ/(σ² + λ²), where J⁺ has 1/σ.

    ΔΦ = Σᵢ σᵢ/(σᵢ² + λ²) (uᵢ · Δe) vᵢ: the filter peaks at σ = λ, at 1/(2λ) (since
    σ² + λ² ≥ 2σλ), follows 1/σ for σ ≫ λ and falls to 0 with σ.

    Parameters
    ----------
    sigma : array_like
        Singular values σ ≥ 0.
    lam : float
        λ > 0.

    Returns
    -------
    ndarray, the shape of ``sigma``

    Examples
    --------
    >>> dls_gain([0.0, 0.1, 1.0], 0.1)  # 0 at σ = 0, the cap 1/(2λ) = 5 at σ = λ
    array([0.        , 5.        , 0.99009901])
    """
    sigma = np.asarray(sigma, dtype=float)
    gain: FloatArray = sigma / (sigma * sigma + lam * lam)
    return gain


# --- basins of convergence ----------------------------------------------------------------
#: The outcomes of a solve in a basins picture, indexed by :func:`basin_labels`.
BASIN_NAMES = (
    "converged, elbow up (sin φ₂ < 0)",
    "converged, elbow down (sin φ₂ > 0)",
    "stalled",
    "singular",
    "max_iter",
    "unreachable",
)
_BASIN_STATUS = ("converged", "converged", "stalled", "singular", "max_iter", "unreachable")


def basin_labels(status: ArrayLike, phi: ArrayLike, elbow: int = 1) -> NDArray[np.int_]:
    """The class of each solve in a basins picture: which solution, or why it failed.

    Parameters
    ----------
    status : array_like of str, shape (B,)
        ``rs.status`` of an :class:`~lecture_lib.ik.IKBatchResult`.
    phi : array_like, shape (B, M)
        ``rs.phi``; the sign of sin φ at joint ``elbow`` tells the two solutions of a
        2-link arm apart.
    elbow : int
        Index of the elbow joint (1 for the lecture's 2-link arm).

    Returns
    -------
    ndarray of int, shape (B,)
        An index into :data:`BASIN_NAMES`: 0 converged with sin φ_elbow < 0 (elbow up),
        1 converged with sin φ_elbow > 0 (elbow down), 2 stalled, 3 singular,
        4 max_iter, 5 unreachable.

    Examples
    --------
    >>> basin_labels(["converged", "converged", "singular"], [[0, -1.0], [0, 1.0], [0, 0]])
    array([0, 1, 3])
    """
    status = np.asarray(status).astype(str)
    phi = np.asarray(phi, dtype=float)
    labels = np.array([_BASIN_STATUS.index(s) for s in status], dtype=int)
    down = np.sin(phi[:, elbow]) > 0
    labels[(status == "converged") & down] = 1
    return labels


# --- a point moving on a path -------------------------------------------------------------
def path_derivatives(r: Callable[[FloatArray], ArrayLike], t: float
                     ) -> tuple[FloatArray, FloatArray]:
    """v = dr/dt and a = d²r/dt² of a path r(t) by central differences (one column each).

    v uses the default step (∛ε); a differentiates that numerical v again with the larger
    step ε^(1/4), which balances truncation (∝ h²) against the noise of the inner v (∝ 1/h).

    Parameters
    ----------
    r : callable
        ``r(t) -> (N,)``; ``t`` arrives as a length-1 array.
    t : float

    Returns
    -------
    (ndarray, ndarray), each shape (N,)

    Examples
    --------
    >>> v, a = path_derivatives(lambda t: np.array([np.cos(t[0]), np.sin(t[0])]), 0.0)
    >>> v.round(6) + 0.0, a.round(6) + 0.0
    (array([0., 1.]), array([-1.,  0.]))
    """
    v = numerical_jacobian(r, [t])[:, 0]
    h = np.finfo(float).eps ** 0.25 * max(1.0, abs(t))
    a = numerical_jacobian(lambda s: numerical_jacobian(r, s)[:, 0], [t], h=h)[:, 0]
    return np.asarray(v, dtype=float), np.asarray(a, dtype=float)


def wrap_angles(phi: ArrayLike) -> FloatArray:
    """Angles wrapped to (−π, π], so that equal joint positions print equal.

    Examples
    --------
    >>> wrap_angles([np.pi, -np.pi, 3 * np.pi / 2]) / np.pi
    array([ 1. ,  1. , -0.5])
    """
    wrapped: FloatArray = np.pi - (np.pi - np.asarray(phi, dtype=float)) % (2.0 * np.pi)
    return wrapped

"""4x4 homogeneous matrices: rotation, translation, and points (w = 1) versus directions (w = 0).

The lecture: "r transforms as a position [r_x r_y r_z 1] and a transforms as a direction
[a_x a_y a_z 0]".
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._validation import FloatArray, as_array, as_float, as_vector, unit_vector


def skew(a: ArrayLike) -> FloatArray:
    """The cross-product matrix K of a 3-vector: ``skew(a) @ v == np.cross(a, v)``."""
    ax, ay, az = np.asarray(a, dtype=np.float64)
    return np.array([[0.0, -az, ay], [az, 0.0, -ax], [-ay, ax, 0.0]], dtype=np.float64)


def rotation(axis: ArrayLike, angle: float) -> FloatArray:
    """Rotation by ``angle`` (radians, right-handed) about the unit ``axis``, as a 4x4 matrix.

    Rodrigues' formula, with K the cross-product matrix of the unit axis:

    .. math:: R = I + \\sin\\phi \\, K + (1 - \\cos\\phi) \\, K^2

    Parameters
    ----------
    axis : array_like, shape (3,)
        Any non-zero vector; it is scaled to unit length.
    angle : float

    Returns
    -------
    ndarray, shape (4, 4)

    Examples
    --------
    >>> np.round(rotation((0, 0, 1), np.pi / 2) @ [1, 0, 0, 1], 12) + 0.0
    array([0., 1., 0., 1.])
    """
    K = skew(unit_vector("axis", axis))
    phi = as_float("angle", angle)
    M = np.eye(4)
    M[:3, :3] += np.sin(phi) * K + (1.0 - np.cos(phi)) * (K @ K)
    return M


def translation(v: ArrayLike) -> FloatArray:
    """Translation by the 3-vector ``v``, as a 4x4 matrix.

    Examples
    --------
    >>> translation((1, 2, 3)) @ [0, 0, 0, 1]
    array([1., 2., 3., 1.])
    """
    M = np.eye(4)
    M[:3, 3] = as_vector("v", v, 3)
    return M


def _check_matrix(W: ArrayLike) -> FloatArray:
    W = as_array("W", W, (4, 4))
    if not np.allclose(W[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(f"W must be a homogeneous matrix with last row [0, 0, 0, 1], got {W[3]}")
    return W


def transform_point(W: ArrayLike, p: ArrayLike) -> FloatArray:
    """Apply W to a position: ``W @ [p_x, p_y, p_z, 1]`` (translation applies).

    This is how the lecture finds a joint's pivot in world space, r'ᵢ = W_parent · rᵢ.

    Examples
    --------
    >>> transform_point(translation((1, 0, 0)), (0, 2, 0))
    array([1., 2., 0.])
    """
    W = _check_matrix(W)
    return W[:3, :3] @ as_vector("p", p, 3) + W[:3, 3]


def transform_direction(W: ArrayLike, a: ArrayLike) -> FloatArray:
    """Apply W to a direction: ``W @ [a_x, a_y, a_z, 0]`` (translation ignored).

    This is how the lecture finds a joint's axis in world space, a'ᵢ = W_parent · aᵢ.

    Examples
    --------
    >>> transform_direction(translation((1, 0, 0)), (0, 2, 0))
    array([0., 2., 0.])
    """
    W = _check_matrix(W)
    return W[:3, :3] @ as_vector("a", a, 3)

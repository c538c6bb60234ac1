"""4x4 homogeneous matrices: rotation, translation, and points (w = 1) versus directions (w = 0).

The lecture: "r transforms as a position [r_x r_y r_z 1] and a transforms as a direction
[a_x a_y a_z 0]".
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import FloatArray, as_array, as_float, as_stack, as_vector, unit_vector

_EYE = np.eye(3)
_EYE.setflags(write=False)


def skew(a: ArrayLike) -> FloatArray:
    """The cross-product matrix K of a 3-vector: ``skew(a) @ v == np.cross(a, v)``."""
    if not (type(a) is np.ndarray and a.dtype == np.float64 and a.shape == (3,)):
        a = as_vector("a", a, 3)
    ax, ay, az = a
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


def _finite_product(out: FloatArray, what: str) -> FloatArray:
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{what} overflows: W and the vector are too large for a float "
                         f"product")
    return out


def transform_point(W: ArrayLike, p: ArrayLike) -> FloatArray:
    """Apply W to a position: ``W @ [p_x, p_y, p_z, 1]`` (translation applies).

    This is how the lecture finds a joint's pivot in world space, r'ᵢ = W_parent · rᵢ.

    Examples
    --------
    >>> transform_point(translation((1, 0, 0)), (0, 2, 0))
    array([1., 2., 0.])
    """
    W = _check_matrix(W)
    p = as_vector("p", p, 3)
    with np.errstate(all="ignore"):
        out = W[:3, :3] @ p + W[:3, 3]
    return _finite_product(out, "W @ [p, 1]")


def transform_direction(W: ArrayLike, a: ArrayLike) -> FloatArray:
    """Apply W to a direction: ``W @ [a_x, a_y, a_z, 0]`` (translation ignored).

    This is how the lecture finds a joint's axis in world space, a'ᵢ = W_parent · aᵢ.

    Examples
    --------
    >>> transform_direction(translation((1, 0, 0)), (0, 2, 0))
    array([0., 2., 0.])
    """
    W = _check_matrix(W)
    a = as_vector("a", a, 3)
    with np.errstate(all="ignore"):
        out = W[:3, :3] @ a
    return _finite_product(out, "W @ [a, 0]")


# --- orientation: rotation matrices, rotation vectors, goal frames ---------------------------
def as_rotation(name: str, R: ArrayLike, atol: float = 1e-6) -> FloatArray:
    """``R`` checked to be a 3x3 rotation (RᵀR = I, det R = +1, within ``atol``), returned
    as the nearest exact rotation, or a ValueError naming ``name``."""
    M = as_array(name, R, (3, 3))
    if (not float(np.max(np.abs(M))) <= 1.0 + atol  # a rotation's entries lie in [-1, 1]
            or not _orthonormal(M, atol) or np.linalg.det(M) <= 0):
        raise ValueError(f"{name} must be a rotation matrix (orthonormal, det +1), got "
                         f"{np.round(M, 6).tolist()}")
    U, _, Vt = np.linalg.svd(M)
    return U @ Vt  # type: ignore[no-any-return]


def _orthonormal(R: FloatArray, atol: float) -> NDArray[np.bool_]:
    """Whether RᵀR = I within ``atol`` (as ``np.allclose`` judges: atol + 1e-5 |I|), for one
    R (3, 3) or each of a stack (B, 3, 3)."""
    gram = np.swapaxes(R, -1, -2) @ R
    return cast(NDArray[np.bool_],
                np.all(np.abs(gram - _EYE) <= atol + 1e-5 * _EYE, axis=(-2, -1)))


def as_rotations(name: str, Rs: FloatArray, atol: float = 1e-6) -> FloatArray:
    """:func:`as_rotation` for a stack (B, 3, 3) at once; the error names ``name[b]``.

    Examples
    --------
    >>> as_rotations("goals", np.stack([np.eye(3), rotation((0, 0, 1), 0.5)[:3, :3]])).shape
    (2, 3, 3)
    """
    Rs = np.asarray(Rs, dtype=float).reshape(-1, 3, 3)
    with np.errstate(all="ignore"):
        ok = ((np.max(np.abs(Rs), axis=(1, 2)) <= 1.0 + atol) & _orthonormal(Rs, atol)
              & (np.linalg.det(Rs) > 0))
    for b in np.flatnonzero(~ok)[:1]:
        as_rotation(f"{name}[{b}] rotation", Rs[b])  # raises, with the message of one
        raise ValueError(f"{name}[{b}] rotation must be a rotation matrix (orthonormal, det +1)")
    U, _, Vt = np.linalg.svd(Rs)
    return U @ Vt  # type: ignore[no-any-return]


#: A rotation's entries lie in [-1, 1]; beyond this (round-off aside) R is no rotation, and
#: the log map's squares could overflow.
_ENTRY_BOUND = 1.0 + 1e-6


def rotation_vector(R: ArrayLike) -> FloatArray:
    """The log map: the rotation vector θ·a (unit axis a, angle θ in [0, π]) of R.

    For one R (3, 3) or a batch (..., 3, 3); a non-finite R, or one with an entry outside
    [-1, 1] (so no rotation), is a ValueError naming ``R``. It inverts Rodrigues' formula:
    the skew part of R gives sin θ · a, the trace gives cos θ; near θ = π, where sin θ
    vanishes, the axis comes from the symmetric part (R + Rᵀ)/2 = cos θ I + (1 − cos θ) a aᵀ
    instead.

    Examples
    --------
    >>> np.round(rotation_vector(rotation((0, 0, 1), 0.5)[:3, :3]), 12) + 0.0
    array([0. , 0. , 0.5])
    >>> np.round(rotation_vector(rotation((1, 0, 0), np.pi)[:3, :3]), 12) + 0.0
    array([3.14159265, 0.        , 0.        ])
    """
    if type(R) is np.ndarray and R.dtype == np.float64 and R.shape == (3, 3):
        return _rotation_vector_one(R)  # the solver's own products: checked there, cheaply
    M = as_stack("R", R, (3, 3))
    if M.shape == (3, 3):
        return _rotation_vector_one(M)
    if M.size and not float(np.max(np.abs(M))) <= _ENTRY_BOUND:
        raise ValueError(f"R must hold rotation matrices (every entry in [-1, 1]), got an "
                         f"entry {float(np.max(np.abs(M))):.6g}")
    w = 0.5 * np.stack([M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0],
                        M[..., 1, 0] - M[..., 0, 1]], axis=-1)  # sin θ · a
    cos = np.clip(0.5 * (np.trace(M, axis1=-2, axis2=-1) - 1.0), -1.0, 1.0)
    sin = np.sqrt(np.einsum("...k,...k->...", w, w))
    theta = np.arctan2(sin, cos)
    # θ / sin θ, with its series near 0
    small = np.where(sin > 1e-8, theta / np.where(sin > 1e-8, sin, 1.0), 1.0 + theta**2 / 6)
    v = w * small[..., None]
    wide = cos < 0.0  # θ > π/2: take the axis from a aᵀ = ((R + Rᵀ)/2 − cos θ I) / (1 − cos θ)
    if np.any(wide):
        S = 0.5 * (M + np.swapaxes(M, -1, -2)) - cos[..., None, None] * np.eye(3)
        S = S / np.where(wide, 1.0 - cos, 1.0)[..., None, None]
        diag = np.diagonal(S, axis1=-2, axis2=-1)
        k = np.argmax(diag, axis=-1)
        col = np.take_along_axis(S, k[..., None, None], axis=-1)[..., 0]
        a = col / np.sqrt(np.maximum(np.take_along_axis(diag, k[..., None], axis=-1), 1e-300))
        a = np.where(np.einsum("...k,...k->...", a, w)[..., None] < 0, -a, a)
        v = np.where(wide[..., None], a * theta[..., None], v)
    return v  # type: ignore[no-any-return]


def _rotation_vector_one(M: FloatArray) -> FloatArray:
    """:func:`rotation_vector` of one matrix, the same steps on plain floats (the solver
    takes one log map per iteration; numpy's per-call cost would dominate)."""
    (a, b, c), (d, e, f), (g, h, i) = entries = M.tolist()
    if not all(-_ENTRY_BOUND <= x <= _ENTRY_BOUND for row in entries for x in row):
        raise ValueError(f"R must be a finite rotation matrix (every entry in [-1, 1]), got "
                         f"{entries}")
    wx, wy, wz = 0.5 * (h - f), 0.5 * (c - g), 0.5 * (d - b)  # sin θ · a
    cos = min(1.0, max(-1.0, 0.5 * (a + e + i - 1.0)))
    sin = math.sqrt(wx * wx + wy * wy + wz * wz)
    theta = math.atan2(sin, cos)
    if cos >= 0.0:
        k = theta / sin if sin > 1e-8 else 1.0 + theta * theta / 6
        return np.array([wx * k, wy * k, wz * k])
    one = 1.0 - cos  # θ > π/2: a aᵀ = ((R + Rᵀ)/2 − cos θ I) / (1 − cos θ)
    S = [[(a - cos) / one, 0.5 * (b + d) / one, 0.5 * (c + g) / one],
         [0.5 * (b + d) / one, (e - cos) / one, 0.5 * (f + h) / one],
         [0.5 * (c + g) / one, 0.5 * (f + h) / one, (i - cos) / one]]
    k = max(range(3), key=lambda j: S[j][j])
    norm = math.sqrt(max(S[k][k], 1e-300))
    axis = [S[0][k] / norm, S[1][k] / norm, S[2][k] / norm]
    if axis[0] * wx + axis[1] * wy + axis[2] * wz < 0:
        axis = [-x for x in axis]
    return np.array([theta * x for x in axis])


def rotation_from_vector(v: ArrayLike) -> FloatArray:
    """The exp map: the 3x3 rotation by |v| about v / |v| (Rodrigues), I for v = 0.

    Examples
    --------
    >>> bool(np.allclose(rotation_from_vector([0, 0, 0.5]), rotation((0, 0, 1), 0.5)[:3, :3]))
    True
    """
    w = as_vector("v", v, 3)
    scale = float(np.max(np.abs(w)))
    if scale < 1e-300:
        return np.eye(3)
    u = w / scale  # no overflow in the norm, however long v is
    theta = scale * float(np.linalg.norm(u))
    K = skew(u / float(np.linalg.norm(u)))
    return np.eye(3) + np.sin(theta) * K + (1.0 - np.cos(theta)) * (K @ K)  # type: ignore[no-any-return]


def rpy_rotation(rpy: ArrayLike) -> FloatArray:
    """Roll-pitch-yaw angles (radians) as a rotation: R = R_z(yaw) R_y(pitch) R_x(roll),
    i.e. roll about x first, then pitch about y, then yaw about z, all about world axes."""
    roll, pitch, yaw = as_vector("rpy", rpy, 3)
    return (rotation((0, 0, 1), yaw) @ rotation((0, 1, 0), pitch)
            @ rotation((1, 0, 0), roll))[:3, :3]


def rpy_angles(R: ArrayLike) -> FloatArray:
    """The roll, pitch, yaw of a rotation: the inverse of :func:`rpy_rotation`, with pitch
    in [−π/2, π/2] (at pitch ±π/2 roll and yaw turn about one axis; yaw takes it all).

    Examples
    --------
    >>> np.round(rpy_angles(rpy_rotation([0.3, -0.4, 1.1])), 12) + 0.0
    array([ 0.3, -0.4,  1.1])
    """
    M = as_rotation("R", R)
    pitch = float(np.arcsin(np.clip(-M[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(M[2, 1], M[2, 2]))
    yaw = float(np.arctan2(M[1, 0], M[0, 0]))
    return np.array([roll, pitch, yaw])


_axis_rotation = rotation  # goal_frame's argument `rotation` hides the function


def goal_frame(position: ArrayLike, rpy: ArrayLike | None = None,
               axis_angle: tuple[ArrayLike, float] | None = None,
               rotation: ArrayLike | None = None) -> FloatArray:
    """A 4x4 goal frame for full-pose IK: where the end effector should be, and how turned.

    Parameters
    ----------
    position : array_like, shape (3,)
    rpy : array_like, shape (3,), optional
        Roll, pitch, yaw in radians (see :func:`rpy_rotation`).
    axis_angle : (array_like (3,), float), optional
        A rotation axis (any non-zero length) and an angle in radians.
    rotation : array_like, shape (3, 3), optional
        A rotation matrix. At most one of ``rpy``, ``axis_angle``, ``rotation``; none: I.

    Examples
    --------
    >>> T = goal_frame([0.3, 0.0, 0.5], rpy=[0.0, np.pi / 2, 0.0])
    >>> np.round(T, 12) + 0.0
    array([[ 0. ,  0. ,  1. ,  0.3],
           [ 0. ,  1. ,  0. ,  0. ],
           [-1. ,  0. ,  0. ,  0.5],
           [ 0. ,  0. ,  0. ,  1. ]])
    """
    given = [name for name, value in (("rpy", rpy), ("axis_angle", axis_angle),
                                      ("rotation", rotation)) if value is not None]
    if len(given) > 1:
        raise ValueError(f"give at most one of rpy, axis_angle and rotation, got {given}")
    T = np.eye(4)
    T[:3, 3] = as_vector("position", position, 3)
    if rpy is not None:
        T[:3, :3] = rpy_rotation(rpy)
    elif axis_angle is not None:
        if not isinstance(axis_angle, (tuple, list)) or len(axis_angle) != 2:
            raise TypeError(f"axis_angle must be a pair (axis, angle), got {axis_angle!r}")
        axis, angle = axis_angle
        T[:3, :3] = _axis_rotation(unit_vector("axis_angle's axis", axis),
                                   as_float("axis_angle's angle", angle))[:3, :3]
    elif rotation is not None:
        T[:3, :3] = as_rotation("rotation", rotation)
    return T

"""Linear kinematic chains: forward kinematics and the geometric Jacobian.

Joint i has an offset rᵢ and an axis aᵢ, both in its parent's frame, and one DOF φᵢ.
Its local matrix is ``L_i = T(r_i) R(a_i, phi_i)`` for a hinge and ``T(r_i) T(phi_i a_i)``
for a slider; world matrices chain up, ``W_i = W_{i-1} L_i`` (the base's parent is the
identity). The end effector is the point ``tip`` in the last joint's frame:
``e = f(Φ) = W_M · tip``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import as_array, as_float, as_vector, check_choice, unit_vector
from .derivatives import numerical_jacobian as _numerical_jacobian
from .transforms import skew


def _check_limits(limits):
    if limits is None:
        return None
    try:
        lo, hi = (float(v) for v in limits)
    except (TypeError, ValueError):
        raise TypeError(f"limits must be None or a pair (lower, upper), got {limits!r}") from None
    if np.isnan(lo) or np.isnan(hi) or lo > hi:
        raise ValueError(
            f"limits must be a pair (lower, upper) with lower <= upper, got {limits!r}")
    return (lo, hi)


@dataclass(frozen=True)
class _Joint:
    offset: tuple = (0.0, 0.0, 0.0)
    axis: tuple = (0.0, 0.0, 1.0)
    limits: tuple | None = None

    def __post_init__(self):
        object.__setattr__(self, "offset", tuple(as_vector("offset", self.offset, 3).tolist()))
        object.__setattr__(self, "axis", tuple(unit_vector("axis", self.axis).tolist()))
        object.__setattr__(self, "limits", _check_limits(self.limits))


@dataclass(frozen=True)
class Hinge(_Joint):
    """A 1-DOF rotational joint: φ is the angle (radians) about ``axis``, right-handed.

    Parameters
    ----------
    offset : array_like, shape (3,)
        rᵢ, the pivot's position in the parent's frame.
    axis : array_like, shape (3,)
        aᵢ, the rotation axis in the parent's frame (scaled to unit length).
    limits : (float, float), optional
        Lower and upper joint limits in radians.
    """


@dataclass(frozen=True)
class Slider(_Joint):
    """A 1-DOF prismatic joint: φ is the distance moved along ``axis``.

    Parameters
    ----------
    offset : array_like, shape (3,)
        rᵢ, where the slide starts, in the parent's frame.
    axis : array_like, shape (3,)
        aᵢ, the direction of travel in the parent's frame (scaled to unit length).
    limits : (float, float), optional
        Lower and upper travel.
    """


class Chain:
    """A linear chain of hinges and sliders from the base to the end effector.

    Parameters
    ----------
    joints : sequence of Hinge or Slider
        From the base (joint 1) to the last joint.
    tip : array_like, shape (3,)
        The end effector point in the last joint's frame.

    Examples
    --------
    >>> chain = Chain([Hinge(), Hinge(offset=(1, 0, 0))], tip=(1, 0, 0))
    >>> chain.dof
    2
    >>> np.round(chain.end_effector([np.pi / 2, 0.0]), 12) + 0.0
    array([0., 2., 0.])
    >>> np.round(chain.jacobian([0.0, 0.0]), 12) + 0.0  # a' x (e - r') per column
    array([[0., 0.],
           [2., 1.],
           [0., 0.]])
    """

    #: Number of end-effector components e has (3 for a spatial chain).
    e_size = 3

    def __init__(self, joints, tip=(0.0, 0.0, 0.0)):
        joints = tuple(joints) if not isinstance(joints, _Joint) else (joints,)
        if not joints:
            raise ValueError("joints must hold at least one Hinge or Slider, got none")
        for i, joint in enumerate(joints):
            if not isinstance(joint, (Hinge, Slider)):
                raise TypeError(f"joints[{i}] must be a Hinge or a Slider, got {joint!r}")
        self.joints = joints
        self.tip = as_vector("tip", tip, 3)
        self.tip.setflags(write=False)
        self._offsets = np.array([j.offset for j in joints])
        self._axes = np.array([j.axis for j in joints])
        self._is_hinge = np.array([isinstance(j, Hinge) for j in joints])
        K = np.array([skew(a) for a in self._axes])
        self._K, self._K2 = K, K @ K
        self._has_slider = not bool(np.all(self._is_hinge))
        lims = [j.limits if j.limits is not None else (-np.inf, np.inf) for j in joints]
        self.lower = np.array([lo for lo, _ in lims])
        self.upper = np.array([hi for _, hi in lims])
        for arr in (self.lower, self.upper):
            arr.setflags(write=False)
        self._limited = bool(np.any(np.isfinite(self.lower)) or np.any(np.isfinite(self.upper)))
        # the pivot-to-pivot segments, then the last pivot to the tip (constant for hinges)
        self._segments = np.linalg.norm(np.vstack([self._offsets[1:], self.tip[None]]), axis=1)
        travel = np.where(self._is_hinge, 0.0, np.maximum(np.abs(self.lower), np.abs(self.upper)))
        self._reach = float(self._segments.sum() + travel.sum())

    def __repr__(self) -> str:
        joints = ",\n       ".join(repr(j) for j in self.joints)
        return f"Chain([{joints}],\n      tip={tuple(self.tip.tolist())})"

    # --- properties -------------------------------------------------------------------------
    @property
    def dof(self) -> int:
        """M, the number of joint DOFs."""
        return len(self.joints)

    @property
    def has_limits(self) -> bool:
        """Whether any joint has a finite limit."""
        return self._limited

    @property
    def base(self) -> np.ndarray:
        """r'₁, the first pivot, which no joint moves."""
        return self._offsets[0].copy()

    @property
    def reach(self) -> float:
        """An upper bound on ``|e - base|`` over all poses (``inf`` with a free slider)."""
        return self._reach

    # --- validation helpers ------------------------------------------------------------------
    def check_phi(self, phi, name: str = "phi") -> np.ndarray:
        """``phi`` as a finite float array of shape (M,), or a ValueError naming ``name``."""
        return as_vector(name, phi, self.dof)

    def check_goal(self, goal, name: str = "goal") -> np.ndarray:
        """``goal`` as a finite float array of shape (N,), N = ``e_size``."""
        return as_vector(name, goal, self.e_size)

    def clamp(self, phi) -> np.ndarray:
        """``phi`` projected into the joint limits."""
        return np.clip(np.asarray(phi, dtype=float), self.lower, self.upper)

    def within_limits(self, phi, atol: float = 1e-12) -> bool:
        phi = np.asarray(phi, dtype=float)
        return bool(np.all(phi >= self.lower - atol) and np.all(phi <= self.upper + atol))

    def sample_phi(self, rng, n: int | None = None) -> np.ndarray:
        """Random poses, uniform within the limits.

        A free hinge draws from [-π, π], a free slider from [-1, 1].

        Parameters
        ----------
        rng : numpy.random.Generator
        n : int, optional
            ``None``: one pose, shape (M,); else shape (n, M).
        """
        free = np.where(self._is_hinge, np.pi, 1.0)
        lo = np.where(np.isfinite(self.lower), self.lower, -free)
        hi = np.where(np.isfinite(self.upper), self.upper, free)
        size = (self.dof,) if n is None else (n, self.dof)
        return rng.uniform(lo, hi, size=size)

    # --- forward kinematics (batched inside, one pose outside) --------------------------------
    def _local(self, phis: np.ndarray) -> np.ndarray:
        """L_i for a batch of poses: (B, M) -> (B, M, 4, 4)."""
        B, M = phis.shape
        L = np.zeros((B, M, 4, 4))
        L[..., 3, 3] = 1.0
        s, c = np.sin(phis)[..., None, None], np.cos(phis)[..., None, None]
        # Rodrigues for hinges, R = I + sin(phi) K + (1 - cos(phi)) K^2; identity for sliders
        R = np.eye(3) + s * self._K + (1.0 - c) * self._K2
        L[..., :3, :3] = np.where(self._is_hinge[:, None, None], R, np.eye(3))
        # translation r_i, plus phi_i a_i along a slider
        travel = np.where(self._is_hinge, 0.0, phis)[..., None] * self._axes
        L[..., :3, 3] = self._offsets + travel
        return L

    def _world(self, phis: np.ndarray) -> np.ndarray:
        """W_i = W_{i-1} L_i for a batch of poses, as the lecture builds them: (B, M, 4, 4)."""
        L = self._local(phis)
        W = np.empty_like(L)
        parent = np.eye(4)  # the base's parent frame: the world
        for i in range(phis.shape[1]):
            W[:, i] = parent @ L[:, i]
            parent = W[:, i]
        return W

    def _kinematics(self, phis: np.ndarray):
        """The solver's FK pass for a batch of poses (B, M): pivots, axes and e.

        The same recurrence as ``W_i = W_{i-1} L_i``, with each W's rotation R and
        translation t kept apart, so each product serves the whole batch at once::

            r'_i = R_{i-1} r_i + t_{i-1}              (pivot, w = 1)
            a'_i = R_{i-1} a_i                        (axis,  w = 0)
            hinge:  R_i = R_{i-1} (I + sin(phi_i) K_i + (1 - cos(phi_i)) K_i^2),  t_i = r'_i
            slider: R_i = R_{i-1},                    t_i = r'_i + phi_i a'_i
            e = R_M tip + t_M

        Returns pivots r' (B, M, 3), axes a' (B, M, 3) and end effectors e (B, 3).
        """
        B, M = phis.shape
        pivots = np.empty((B, M, 3))
        axes = np.empty((B, M, 3))
        sin, one_minus_cos = np.sin(phis), 1.0 - np.cos(phis)
        R = np.empty((B, 3, 3))
        R[:] = np.eye(3)
        t = np.zeros((B, 3))
        for i in range(M):
            rows = R.reshape(B * 3, 3)  # R_{i-1} for every pose, as one tall matrix
            pivot = pivots[:, i]
            pivot[:] = (rows @ self._offsets[i]).reshape(B, 3)
            pivot += t
            axes[:, i] = (rows @ self._axes[i]).reshape(B, 3)
            if self._is_hinge[i]:
                # R_i = R_{i-1} + sin(phi) R_{i-1} K + (1 - cos(phi)) R_{i-1} K^2, in place
                RK = (rows @ self._K[i]).reshape(B, 3, 3)
                RK *= sin[:, i, None, None]
                RK2 = (rows @ self._K2[i]).reshape(B, 3, 3)
                RK2 *= one_minus_cos[:, i, None, None]
                RK += RK2
                RK += R
                R, t = RK, pivot
            else:
                t = pivot + phis[:, i, None] * axes[:, i]
        e = (R.reshape(B * 3, 3) @ self.tip).reshape(B, 3)
        e += t
        return pivots, axes, e

    def _jacobian(self, pivots, axes, e) -> np.ndarray:
        """(B, 3, M): hinge column a'_i x (e - r'_i), slider column a'_i."""
        d = e[:, None, :] - pivots
        ax, ay, az = axes[..., 0], axes[..., 1], axes[..., 2]
        dx, dy, dz = d[..., 0], d[..., 1], d[..., 2]
        J = np.empty((e.shape[0], 3, pivots.shape[1]))
        np.subtract(ay * dz, az * dy, out=J[:, 0])
        np.subtract(az * dx, ax * dz, out=J[:, 1])
        np.subtract(ax * dy, ay * dx, out=J[:, 2])
        if self._has_slider:
            J[:, :, ~self._is_hinge] = np.swapaxes(axes[:, ~self._is_hinge], 1, 2)
        return J

    def _fk_and_jacobian(self, phis: np.ndarray):
        """End effectors (B, N) and Jacobians (B, N, M) of a batch, from one FK pass."""
        pivots, axes, e = self._kinematics(phis)
        n = self.e_size
        return e[:, :n], self._jacobian(pivots, axes, e)[:, :n, :]

    def _end_effectors(self, phis: np.ndarray) -> np.ndarray:
        return self._kinematics(phis)[2][:, : self.e_size]

    # --- public, one pose ----------------------------------------------------------------------
    def local_matrices(self, phi) -> np.ndarray:
        """L_i = T(rᵢ) R(aᵢ, φᵢ) (slider: T(rᵢ) T(φᵢ aᵢ)) for every joint, shape (M, 4, 4)."""
        return self._local(self.check_phi(phi)[None])[0]

    def world_matrices(self, phi) -> np.ndarray:
        """W_i = W_{i-1} L_i for every joint, shape (M, 4, 4)."""
        return self._world(self.check_phi(phi)[None])[0]

    def joint_positions(self, phi) -> np.ndarray:
        """Every pivot r'ᵢ, then the end effector: shape (M + 1, N), for drawing the chain."""
        pivots, _, e = self._kinematics(self.check_phi(phi)[None])
        return np.vstack([pivots[0], e])[:, : self.e_size]

    def joint_axes(self, phi) -> np.ndarray:
        """Every world axis a'ᵢ = W_parent · aᵢ (as a direction), shape (M, 3)."""
        return self._kinematics(self.check_phi(phi)[None])[1][0]

    def end_effector(self, phi) -> np.ndarray:
        """e = f(Φ), shape (N,).

        Parameters
        ----------
        phi : array_like, shape (M,)
        """
        return self._end_effectors(self.check_phi(phi)[None])[0]

    def jacobian(self, phi) -> np.ndarray:
        """The geometric Jacobian J(e, Φ) = de/dΦ, shape (N, M).

        .. math:: \\frac{\\partial \\mathbf{e}}{\\partial \\phi_i} = \\mathbf{a}'_i \\times
                  (\\mathbf{e} - \\mathbf{r}'_i)

        for a hinge; a slider's column is a'ᵢ itself. All columns come from one FK pass.
        """
        return self._fk_and_jacobian(self.check_phi(phi)[None])[1][0]

    def numerical_jacobian(self, phi, h=None, method: str = "central") -> np.ndarray:
        """J by finite differences of :meth:`end_effector`: the lecture's fallback."""
        check_choice("method", method, ("forward", "backward", "central"))
        return _numerical_jacobian(self.end_effector, self.check_phi(phi), h=h, method=method)


class PlanarArm(Chain):
    """The lecture's 2-D robot arm: hinges about z, links along x, e = (e_x, e_y).

    Build it with :func:`planar_arm`.
    """

    e_size = 2

    def __init__(self, lengths, limits=None):
        self.lengths = tuple(lengths)
        M = len(self.lengths)
        if limits is None or np.ndim(limits) == 1:
            per_joint = [limits] * M
        else:
            per_joint = list(limits)
            if len(per_joint) != M:
                raise ValueError(f"limits must hold one (lower, upper) pair per link ({M}), "
                                 f"got {len(per_joint)}")
        joints = [
            Hinge(offset=(0.0 if i == 0 else self.lengths[i - 1], 0.0, 0.0), axis=(0, 0, 1),
                  limits=per_joint[i])
            for i in range(M)
        ]
        super().__init__(joints, tip=(self.lengths[-1], 0.0, 0.0))
        self._lengths = np.array(self.lengths)

    def __repr__(self) -> str:
        return f"planar_arm({list(self.lengths)})"

    def _kinematics(self, phis: np.ndarray):
        """The lecture's closed form, for every link at once: link i points along the sum
        of the angles before it, e = Σ lᵢ (cos(φ₁ + … + φᵢ), sin(φ₁ + … + φᵢ))."""
        B, M = phis.shape
        theta = np.cumsum(phis, axis=1)
        ends = np.zeros((B, M + 1, 3))
        np.cumsum(self._lengths * np.cos(theta), axis=1, out=ends[:, 1:, 0])
        np.cumsum(self._lengths * np.sin(theta), axis=1, out=ends[:, 1:, 1])
        axes = np.zeros((B, M, 3))
        axes[..., 2] = 1.0
        return ends[:, :-1], axes, ends[:, -1].copy()


def planar_arm(lengths, limits=None) -> PlanarArm:
    """A planar arm of z-axis hinges with the given link lengths, in the xy-plane.

    For two links (the lecture's arm):

    .. math::
        e_x = l_1 \\cos\\phi_1 + l_2 \\cos(\\phi_1 + \\phi_2), \\quad
        e_y = l_1 \\sin\\phi_1 + l_2 \\sin(\\phi_1 + \\phi_2)

    Parameters
    ----------
    lengths : sequence of float
        l₁ … l_M, each > 0.
    limits : (float, float) or sequence of them, optional
        One pair for every joint, or a pair per joint.

    Returns
    -------
    PlanarArm
        A :class:`Chain` whose ``end_effector`` is (2,) and ``jacobian`` is (2, M).

    Examples
    --------
    >>> arm = planar_arm([1.0, 1.0])
    >>> np.round(arm.end_effector([0.0, np.pi / 2]), 12) + 0.0
    array([1., 1.])
    """
    arr = as_array("lengths", np.atleast_1d(lengths) if np.ndim(lengths) == 0 else lengths, (None,))
    if arr.size == 0 or np.any(arr <= 0):
        raise ValueError(f"lengths must be one or more link lengths > 0, got {arr.tolist()}")
    return PlanarArm([as_float("lengths", v) for v in arr], limits=limits)

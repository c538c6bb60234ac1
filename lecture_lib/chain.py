"""Linear kinematic chains: forward kinematics and the geometric Jacobian.

Joint i has an offset rᵢ and an axis aᵢ, both in its parent's frame, and one DOF φᵢ.
Its local matrix is ``L_i = T(r_i) R(a_i, phi_i)`` for a hinge and ``T(r_i) T(phi_i a_i)``
for a slider; world matrices chain up, ``W_i = W_{i-1} L_i`` (the base's parent is the
identity). The end effector is the point ``tip`` in the last joint's frame:
``e = f(Φ) = W_M · tip``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple, TypeAlias, TypeVar, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import (
    LARGEST,
    FloatArray,
    as_array,
    as_float,
    as_vector,
    check_choice,
    check_count,
    safe_ndim,
    unit_vector,
)
from .derivatives import numerical_jacobian as _numerical_jacobian
from .transforms import as_rotation, rotation, skew, translation

_EYE3 = np.eye(3)


_A = TypeVar("_A", bound="NDArray[Any]")


def _frozen(arr: _A) -> _A:
    arr.setflags(write=False)
    return arr


class Kinematics(NamedTuple):
    """What one forward-kinematics pass finds (see :meth:`Chain.kinematics`)."""

    pivots: FloatArray  #: r'ᵢ, every joint's pivot in world space, (M, 3) or (B, M, 3)
    axes: FloatArray  #: a'ᵢ, every joint's axis in world space, (M, 3) or (B, M, 3)
    e: FloatArray  #: the end effector in world space, (3,) or (B, 3)
    rotation: FloatArray  #: the end effector's orientation R_e in world space, (3, 3) or (B, 3, 3)


def _check_limits(limits: object) -> tuple[float, float] | None:
    """A joint's (lower, upper): real numbers, lower <= upper; ±inf for "no limit"."""
    if limits is None:
        return None
    if not isinstance(limits, (tuple, list, np.ndarray)) or len(limits) != 2:
        raise TypeError(f"limits must be None or a pair (lower, upper), got {limits!r}")
    lo, hi = (as_float("limits", v, allow_inf=True) for v in limits)
    if lo > hi or lo == np.inf or hi == -np.inf:
        raise ValueError(f"limits must be a pair (lower, upper) with lower <= upper, "
                         f"lower < inf and upper > -inf, got {limits!r}")
    return (lo, hi)


def _length(name: str, value: object) -> FloatArray:
    """A 3-vector of lengths small enough that its squares and their sums stay finite."""
    v = as_vector(name, value, 3)
    if np.any(np.abs(v) > LARGEST):
        raise ValueError(f"{name} must have entries of at most {LARGEST:g} in size (its "
                         f"squares would overflow), got {v.tolist()}")
    return v


@dataclass(frozen=True)
class _Joint:
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    limits: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "offset", tuple(_length("offset", self.offset).tolist()))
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


Joint: TypeAlias = "Hinge | Slider"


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
    e_size: int = 3

    def __init__(self, joints: Sequence[Joint] | Joint, tip: ArrayLike = (0.0, 0.0, 0.0),
                 tip_rotation: ArrayLike | None = None):
        if isinstance(joints, _Joint):
            joints = (joints,)
        if isinstance(joints, (str, bytes)) or not isinstance(joints, Iterable):
            raise TypeError(f"joints must be a sequence of Hinge or Slider, got {joints!r}")
        joints = tuple(joints)
        if not joints:
            raise ValueError("joints must hold at least one Hinge or Slider, got none")
        for i, joint in enumerate(joints):
            if not isinstance(joint, (Hinge, Slider)):
                raise TypeError(f"joints[{i}] must be a Hinge or a Slider, got {joint!r}")
        self.joints: tuple[Joint, ...] = joints
        self.tip: FloatArray = _frozen(_length("tip", tip))
        self.tip_rotation: FloatArray = _frozen(
            _EYE3.copy() if tip_rotation is None else as_rotation("tip_rotation", tip_rotation))
        self._offsets: FloatArray = np.array([j.offset for j in joints], dtype=float)
        self._axes: FloatArray = np.array([j.axis for j in joints], dtype=float)
        self._is_hinge: NDArray[np.bool_] = _frozen(
            np.array([isinstance(j, Hinge) for j in joints], dtype=bool))
        # Rodrigues' K and K² per joint; zero for a slider, so its rotation is I
        K = np.array([skew(a) if isinstance(j, Hinge) else np.zeros((3, 3))
                      for j, a in zip(joints, self._axes, strict=True)])
        self._K, self._K2 = K, K @ K
        self._axis_offset = np.stack([self._axes, self._offsets], axis=-1)  # (M, 3, 2)
        self._tip_frame = np.column_stack([self.tip, self.tip_rotation])  # (3, 4)
        self._has_slider = not bool(np.all(self._is_hinge))
        lims = [j.limits if j.limits is not None else (-np.inf, np.inf) for j in joints]
        for i, (joint, (lo, hi)) in enumerate(zip(joints, lims, strict=True)):
            travel = np.array([lo, hi])
            if isinstance(joint, Slider) and np.any(np.abs(travel[np.isfinite(travel)])
                                                    > LARGEST):
                raise ValueError(f"joints[{i}]: a slider's limits must be at most {LARGEST:g} "
                                 f"in size, got {joint.limits}")
        self.lower: FloatArray = _frozen(np.array([lo for lo, _ in lims], dtype=float))
        self.upper: FloatArray = _frozen(np.array([hi for _, hi in lims], dtype=float))
        self._limited = bool(np.any(np.isfinite(self.lower)) or np.any(np.isfinite(self.upper)))
        # the pivot-to-pivot segments, then the last pivot to the tip (constant for hinges)
        self._segments: FloatArray = _frozen(np.linalg.norm(
            np.vstack([self._offsets[1:], self.tip[None]]), axis=1).astype(float))
        travel = np.where(self._is_hinge, 0.0, np.maximum(np.abs(self.lower), np.abs(self.upper)))
        outer = float(self._segments.sum() + travel.sum())
        inner = max(0.0, 2.0 * float(self._segments.max()) - float(self._segments.sum()))
        self._shell = (inner if not self._has_slider else 0.0, outer)

    @classmethod
    def from_dh(cls, table: Sequence[Mapping[str, object]], convention: str = "standard",
                limits: Sequence[object] | None = None, tip: ArrayLike | None = None) -> Chain:
        """A chain from a Denavit-Hartenberg table, written the lecture's way.

        Each row is one joint: ``{"d": ..., "a": ..., "alpha": ..., "offset": ...,
        "kind": "R" | "P", "theta": ..., "limits": (lo, hi)}``, every key optional (0, "R",
        no limits). For a hinge ("R") the joint angle is θ = φ + offset; for a slider ("P")
        the travel is d = φ + offset and ``theta`` is its fixed angle.

        - ``"standard"`` DH: A_i = R_z(θᵢ) T_z(dᵢ) T_x(aᵢ) R_x(αᵢ); joint i turns about the
          z axis of frame i − 1.
        - ``"modified"`` (Craig) DH: A_i = R_x(αᵢ) T_x(aᵢ) R_z(θᵢ) T_z(dᵢ); joint i turns
          about the z axis of frame i.

        The chain has the same motion (the same FK for every φ): at φ = 0 every joint frame
        is aligned with the world, so joint i is its pivot and axis there, as an offset rᵢ
        from the joint before and an axis aᵢ; the end effector's orientation at φ = 0 is
        kept as ``tip_rotation``.

        Parameters
        ----------
        table : sequence of mappings
        convention : {"standard", "modified"}
        limits : sequence of (lower, upper) or None, optional
            Per joint; overrides the rows' ``"limits"``.
        tip : array_like, shape (3,) or (4, 4), optional
            The end effector in the last DH frame: a point, or a 4x4 tool transform.

        Examples
        --------
        >>> arm = Chain.from_dh([{"a": 1.0}, {"a": 1.0}])  # the lecture's 2-link arm
        >>> np.round(arm.end_effector([0.0, np.pi / 2]), 12) + 0.0
        array([1., 1., 0.])
        """
        convention = check_choice("convention", convention, ("standard", "modified"))
        if isinstance(table, (str, bytes, Mapping)) or not isinstance(table, Sequence):
            raise TypeError(f"table must be a sequence of DH rows (mappings), got {table!r}")
        if not table:
            raise ValueError("table must hold at least one DH row, got none")
        if limits is not None and (not isinstance(limits, Sequence) or len(limits) != len(table)):
            raise ValueError(f"limits must hold one (lower, upper) or None per DH row "
                             f"({len(table)}), got {limits!r}")
        F = np.eye(4)  # the DH frame before the current joint, at φ = 0
        pivots, axes, kinds, lims = [], [], [], []
        for i, row in enumerate(table):
            if not isinstance(row, Mapping):
                raise TypeError(f"table[{i}] must be a mapping of DH parameters, got {row!r}")
            unknown = set(row) - {"d", "a", "alpha", "offset", "kind", "theta", "limits"}
            if unknown:
                raise ValueError(f"table[{i}] has unknown DH keys {sorted(unknown)}; expected "
                                 f"d, a, alpha, offset, kind, theta, limits")
            value = {k: as_float(f"table[{i}][{k!r}]", row.get(k, 0.0))
                     for k in ("d", "a", "alpha", "offset", "theta")}
            kind = check_choice(f"table[{i}]['kind']", row.get("kind", "R"), ("R", "P"))
            moving = "theta" if kind == "R" else "d"  # the joint variable: offset, not this
            if moving in row:
                raise ValueError(
                    f"table[{i}] has {moving!r}, but a {'hinge' if kind == 'R' else 'slider'}'s "
                    f"{moving} is its joint variable φ + offset: give its constant part as "
                    f"'offset'")
            theta = value["offset"] if kind == "R" else value["theta"]
            d = value["d"] if kind == "R" else value["offset"]
            if convention == "modified":
                F = F @ rotation((1, 0, 0), value["alpha"]) @ translation((value["a"], 0, 0))
            pivots.append(F[:3, 3].copy())
            axes.append(F[:3, 2].copy())
            kinds.append(kind)
            lims.append(limits[i] if limits is not None else row.get("limits"))
            F = F @ rotation((0, 0, 1), theta) @ translation((0, 0, d))
            if convention == "standard":
                F = F @ translation((value["a"], 0, 0)) @ rotation((1, 0, 0), value["alpha"])
        if tip is not None:
            if np.ndim(tip) == 2:
                tool = as_array("tip", tip, (4, 4))
                as_rotation("tip", tool[:3, :3])
            else:
                tool = translation(as_vector("tip", tip, 3))
            F = F @ tool
        offsets = np.diff(np.vstack([np.zeros(3), *pivots]), axis=0)
        joints: list[Joint] = [
            (Hinge if kind == "R" else Slider)(offset=tuple(r), axis=tuple(a),
                                                 limits=lim)  # type: ignore[arg-type]
            for r, a, kind, lim in zip(offsets, axes, kinds, lims, strict=True)]
        return cls(joints, tip=F[:3, 3] - pivots[-1], tip_rotation=F[:3, :3])

    def __repr__(self) -> str:
        joints = ",\n       ".join(repr(j) for j in self.joints)
        turned = "" if np.array_equal(self.tip_rotation, _EYE3) else (
            f",\n      tip_rotation={np.round(self.tip_rotation, 6).tolist()}")
        return f"Chain([{joints}],\n      tip={tuple(self.tip.tolist())}{turned})"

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
    def is_hinge(self) -> NDArray[np.bool_]:
        """Which joints are hinges (the rest are sliders), shape (M,), read-only."""
        return self._is_hinge

    @property
    def base(self) -> FloatArray:
        """r'₁, the first pivot, which no joint moves."""
        return cast(FloatArray, self._offsets[0].copy())

    @property
    def segments(self) -> FloatArray:
        """|r_{i+1}| for each joint, then |tip|: the chain's rigid lengths, shape (M,)."""
        return self._segments

    @property
    def reach(self) -> float:
        """An upper bound on ``|e - base|`` over all poses (``inf`` with a free slider)."""
        return self._shell[1]

    @property
    def shell(self) -> tuple[float, float]:
        """(inner, outer) bounds on ``|e - base|`` over all poses: no pose puts the end
        effector nearer the base than ``inner`` or farther than ``outer``.

        ``outer`` is the sum of the segments (plus each slider's largest travel);
        ``inner = max(0, 2 max(segments) - sum(segments))`` for a chain of hinges (the
        longest segment folded back on all the others), 0 with a slider.

        Examples
        --------
        >>> planar_arm([1.0, 0.5]).shell
        (0.5, 1.5)
        """
        return self._shell

    # --- validation helpers ------------------------------------------------------------------
    def check_phi(self, phi: ArrayLike, name: str = "phi", *, batch: bool = False) -> FloatArray:
        """``phi`` as a finite float array of shape (M,) (or (B, M) with ``batch=True``),
        or a ValueError naming ``name``."""
        if (type(phi) is np.ndarray and phi.dtype == np.float64  # the solver's own poses
                and phi.shape[-1:] == (self.dof,) and (phi.ndim == 1 or (batch and phi.ndim == 2))
                and np.isfinite(phi).all()):
            arr = phi
        elif batch and safe_ndim(phi) == 2:
            arr = as_array(name, phi, (None, self.dof))
        else:
            arr = as_vector(name, phi, self.dof)
        if self._has_slider and np.any(np.abs(arr[..., ~self._is_hinge]) > LARGEST):
            raise ValueError(f"{name}: a slider's travel must be at most {LARGEST:g} (in the "
                             f"chain's units), got {arr.tolist()}")
        return arr

    def check_goal(self, goal: ArrayLike, name: str = "goal") -> FloatArray:
        """``goal`` as a finite float array of shape (N,), N = ``e_size``."""
        return as_vector(name, goal, self.e_size)

    def clamp(self, phi: ArrayLike) -> FloatArray:
        """``phi`` (M,) or (B, M) projected into the joint limits."""
        return np.clip(self.check_phi(phi, batch=True), self.lower, self.upper)

    def within_limits(self, phi: ArrayLike, atol: float = 1e-12) -> bool:
        """Whether every joint of ``phi`` (M,) or (B, M) is within its limits (± ``atol``)."""
        arr = self.check_phi(phi, batch=True)
        tol = as_float("atol", atol)
        if tol < 0:
            raise ValueError(f"atol must be >= 0, got {tol}")
        return bool(np.all(arr >= self.lower - tol) and np.all(arr <= self.upper + tol))

    def sample_phi(self, rng: np.random.Generator, n: int | None = None) -> FloatArray:
        """Random poses, uniform within the limits.

        A free hinge draws from [-π, π], a free slider from [-1, 1].

        Parameters
        ----------
        rng : numpy.random.Generator
        n : int, optional
            ``None``: one pose, shape (M,); else shape (n, M).
        """
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {rng!r}")
        free = np.where(self._is_hinge, np.pi, 1.0)
        lo = np.where(np.isfinite(self.lower), self.lower, -free)
        hi = np.where(np.isfinite(self.upper), self.upper, free)
        size = (self.dof,) if n is None else (check_count("n", n, minimum=0, maximum=10**8),
                                              self.dof)
        u = rng.random(size)
        return (1.0 - u) * lo + u * hi  # = lo + u (hi - lo), which could overflow

    # --- forward kinematics ----------------------------------------------------------------
    def _local(self, phis: FloatArray) -> FloatArray:
        """L_i for poses (..., M) -> (..., M, 4, 4)."""
        L = np.zeros((*phis.shape, 4, 4))
        L[..., 3, 3] = 1.0
        s, c = np.sin(phis)[..., None, None], np.cos(phis)[..., None, None]
        # Rodrigues for hinges, R = I + sin(phi) K + (1 - cos(phi)) K^2 (K = 0: slider, R = I)
        L[..., :3, :3] = np.eye(3) + s * self._K + (1.0 - c) * self._K2
        # translation r_i, plus phi_i a_i along a slider
        travel = np.where(self._is_hinge, 0.0, phis)[..., None] * self._axes
        L[..., :3, 3] = self._offsets + travel
        return L

    def _kinematics_one(self, phi: FloatArray) -> Kinematics:
        """One pose: every local rotation at once, then W_i = W_{i-1} L_i joint by joint.

        With R_i the rotation of W_i: a'_i = R_{i-1} a_i; the step to the next pivot is
        R_{i-1} r_i (plus φ_i a'_i after a slider); the pivots are their running sum.
        """
        M = phi.shape[0]
        s, c = np.sin(phi)[:, None, None], np.cos(phi)[:, None, None]
        local = s * self._K
        local += (1.0 - c) * self._K2
        local += _EYE3
        R = np.empty((M + 1, 3, 3))
        R[0] = _EYE3
        for i in range(M):
            np.matmul(R[i], local[i], out=R[i + 1])
        moved = R[:M] @ self._axis_offset  # (M, 3, 2): R_{i-1} a_i and R_{i-1} r_i
        axes = moved[..., 0]
        steps = np.empty((M + 1, 3))
        steps[:M] = moved[..., 1]
        end = R[M] @ self._tip_frame  # (3, 4): R_M tip, then R_M R_tip
        steps[M] = end[:, 0]
        if self._has_slider:
            steps[1:] += np.where(self._is_hinge, 0.0, phi)[:, None] * axes
        points = np.add.accumulate(steps, axis=0)
        return Kinematics(points[:M], axes, points[M], end[:, 1:])

    def _kinematics_batch(self, phis: FloatArray) -> Kinematics:
        """Many poses (B, M): the same recurrence, each product serving the whole batch::

            r'_i = R_{i-1} r_i + t_{i-1}              (pivot, w = 1)
            a'_i = R_{i-1} a_i                        (axis,  w = 0)
            hinge:  R_i = R_{i-1} (I + sin(phi_i) K_i + (1 - cos(phi_i)) K_i^2),  t_i = r'_i
            slider: R_i = R_{i-1},                    t_i = r'_i + phi_i a'_i
            e = R_M tip + t_M
        """
        B, M = phis.shape
        pivots = np.empty((B, M, 3))
        axes = np.empty((B, M, 3))
        sin, one_minus_cos = np.sin(phis), 1.0 - np.cos(phis)
        R = np.empty((B, 3, 3))
        R[:] = _EYE3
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
        return Kinematics(pivots, axes, e, R @ self.tip_rotation)

    def _pass(self, phi: FloatArray) -> Kinematics:
        return self._kinematics_one(phi) if phi.ndim == 1 else self._kinematics_batch(phi)

    def _columns(self, k: Kinematics) -> FloatArray:
        """(..., 3, M): hinge column a'_i x (e - r'_i), slider column a'_i; row by row,
        (a x d)_x = a_y d_z - a_z d_y and its cyclic shifts, for every joint at once."""
        d = k.e[..., None, :] - k.pivots
        a = k.axes
        J = np.empty((*d.shape[:-2], 3, d.shape[-2]))
        for row, (p, q) in enumerate(((1, 2), (2, 0), (0, 1))):
            np.multiply(a[..., p], d[..., q], out=J[..., row, :])
            J[..., row, :] -= a[..., q] * d[..., p]
        if self._has_slider:
            J[..., ~self._is_hinge] = np.swapaxes(a, -1, -2)[..., ~self._is_hinge]
        return J

    # --- public -----------------------------------------------------------------------------
    def kinematics(self, phi: ArrayLike) -> Kinematics:
        """One forward-kinematics pass: the world pivots r'ᵢ, axes a'ᵢ and e, all in 3-D.

        Parameters
        ----------
        phi : array_like, shape (M,) or (B, M)
            One pose, or a batch of B poses.

        Returns
        -------
        Kinematics
            ``pivots`` (M, 3), ``axes`` (M, 3) and ``e`` (3,); with a leading B for a batch.
        """
        return self._pass(self.check_phi(phi, batch=True))

    def local_matrices(self, phi: ArrayLike) -> FloatArray:
        """L_i = T(rᵢ) R(aᵢ, φᵢ) (slider: T(rᵢ) T(φᵢ aᵢ)) for every joint, shape (M, 4, 4)."""
        return self._local(self.check_phi(phi))

    def world_matrices(self, phi: ArrayLike) -> FloatArray:
        """W_i = W_{i-1} L_i for every joint, shape (M, 4, 4): the lecture's construction."""
        L = self._local(self.check_phi(phi))
        W = np.empty_like(L)
        parent = np.eye(4)  # the base's parent frame: the world
        for i in range(self.dof):
            W[i] = parent @ L[i]
            parent = W[i]
        return W

    def joint_positions(self, phi: ArrayLike) -> FloatArray:
        """Every pivot r'ᵢ, then the end effector: shape (M + 1, N) (or (B, M + 1, N)),
        for drawing the chain."""
        k = self.kinematics(phi)
        return np.concatenate([k.pivots, k.e[..., None, :]], axis=-2)[..., : self.e_size]

    def joint_axes(self, phi: ArrayLike) -> FloatArray:
        """Every world axis a'ᵢ = W_parent · aᵢ (as a direction), shape (M, 3) (or (B, M, 3))."""
        return self.kinematics(phi).axes

    def end_effector(self, phi: ArrayLike) -> FloatArray:
        """e = f(Φ), shape (N,); for a batch of poses (B, M), shape (B, N).

        Parameters
        ----------
        phi : array_like, shape (M,) or (B, M)
        """
        return self.kinematics(phi).e[..., : self.e_size]

    def jacobian(self, phi: ArrayLike, orientation: bool = False) -> FloatArray:
        """The geometric Jacobian J(e, Φ) = de/dΦ, shape (N, M) (or (B, N, M) for a batch).

        .. math:: \\frac{\\partial \\mathbf{e}}{\\partial \\phi_i} = \\mathbf{a}'_i \\times
                  (\\mathbf{e} - \\mathbf{r}'_i)

        for a hinge; a slider's column is a'ᵢ itself. All columns come from one FK pass.

        With ``orientation=True``, e is the full pose (the lecture's 6-DOF end effector) and J
        gains the rows of the end effector's angular velocity per unit φᵢ: a'ᵢ for a hinge,
        0 for a slider (it turns nothing). Shape (6, M); (3, M) for a planar arm, whose
        orientation is one angle about z (its row is all ones).
        """
        if orientation:
            return self.frame_and_jacobian(phi)[1]
        return self.fk_and_jacobian(phi)[1]

    def end_frame(self, phi: ArrayLike) -> FloatArray:
        """The end effector's frame: its orientation R_e and position e as a 4x4 matrix,
        ``W_M · T(tip) · R(tip_rotation)``; shape (4, 4), or (B, 4, 4) for a batch.

        Examples
        --------
        >>> arm = planar_arm([1.0, 1.0])
        >>> np.round(arm.end_frame([np.pi / 2, 0.0]), 12) + 0.0
        array([[ 0., -1.,  0.,  0.],
               [ 1.,  0.,  0.,  2.],
               [ 0.,  0.,  1.,  0.],
               [ 0.,  0.,  0.,  1.]])
        """
        return self._frame(self.kinematics(phi))

    def _frame(self, k: Kinematics) -> FloatArray:
        T = np.zeros((*k.e.shape[:-1], 4, 4))
        T[..., :3, :3] = k.rotation
        T[..., :3, 3] = k.e
        T[..., 3, 3] = 1.0
        return T

    def frame_and_jacobian(self, phi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The end frame (4, 4) and the full-pose Jacobian (6, M) (planar: (3, M)) from one
        FK pass, what a full-pose IK iteration needs; with a leading B for a batch."""
        k = self.kinematics(phi)
        return self._frame(k), self.jacobian_at(k, orientation=True)

    def jacobian_at(self, k: Kinematics, orientation: bool = False) -> FloatArray:
        """J from a forward-kinematics pass already made (:meth:`kinematics`): the columns
        a'ᵢ × (e − r'ᵢ) (slider: a'ᵢ), and with ``orientation`` the rows a'ᵢ (slider: 0)."""
        n = self.e_size
        columns = self._columns(k)[..., :n, :]
        if not orientation:
            return columns
        J = np.empty((*columns.shape[:-2], n + self.angle_size, self.dof))
        J[..., :n, :] = columns
        J[..., n:, :] = np.swapaxes(k.axes, -1, -2)[..., 3 - self.angle_size:, :]  # a'ᵢ
        if self._has_slider:
            J[..., n:, ~self._is_hinge] = 0.0  # a slider turns nothing
        return J

    @property
    def angle_size(self) -> int:
        """How many orientation DOFs the end effector has: 3 (1 for a planar arm)."""
        return 3 if self.e_size == 3 else 1

    def fk_and_jacobian(self, phi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """e (N,) and J (N, M) from one FK pass, what each IK iteration needs; for a batch
        of poses (B, M), shapes (B, N) and (B, N, M)."""
        k = self.kinematics(phi)
        return k.e[..., : self.e_size], self.jacobian_at(k)

    def numerical_jacobian(self, phi: ArrayLike, h: float | None = None,
                           method: str = "central") -> FloatArray:
        """J by finite differences of :meth:`end_effector`: the lecture's fallback."""
        check_choice("method", method, ("forward", "backward", "central"))
        return _numerical_jacobian(self.end_effector, self.check_phi(phi), h=h, method=method)


class PlanarArm(Chain):
    """The lecture's 2-D robot arm: hinges about z, links along x, e = (e_x, e_y).

    Build it with :func:`planar_arm`.
    """

    e_size = 2

    def __init__(self, lengths: Sequence[float], limits: object = None):
        self.lengths = tuple(lengths)
        M = len(self.lengths)
        if limits is not None and not isinstance(limits, (tuple, list, np.ndarray)):
            raise TypeError(f"limits must be None, a pair (lower, upper) or one pair per "
                            f"link, got {limits!r}")
        if limits is None or (len(limits) == 2 and not any(  # one pair for every joint
                isinstance(v, (tuple, list, np.ndarray)) for v in limits)):
            per_joint = [limits] * M
        else:
            per_joint = list(limits)
            if len(per_joint) != M:
                raise ValueError(f"limits must hold one (lower, upper) pair per link ({M}), "
                                 f"got {len(per_joint)}")
        joints = [
            Hinge(offset=(0.0 if i == 0 else self.lengths[i - 1], 0.0, 0.0), axis=(0, 0, 1),
                  limits=per_joint[i])  # type: ignore[arg-type]
            for i in range(M)
        ]
        super().__init__(joints, tip=(self.lengths[-1], 0.0, 0.0))
        self._lengths = np.array(self.lengths)
        self._up = np.zeros((M, 3))
        self._up[:, 2] = 1.0
        self._up.setflags(write=False)

    def __repr__(self) -> str:
        return f"planar_arm({list(self.lengths)})"

    def _pass(self, phi: FloatArray) -> Kinematics:
        """The lecture's closed form, for every link at once (and every pose of a batch):
        link i points along the sum of the angles before it,
        e = Σ lᵢ (cos(φ₁ + … + φᵢ), sin(φ₁ + … + φᵢ))."""
        if phi.size and np.abs(phi).max() > 1e9:  # so huge that their running sum could overflow
            phi = np.remainder(phi, 2.0 * np.pi)
        theta = np.add.accumulate(phi, axis=-1)  # φ₁, φ₁ + φ₂, …
        cos, sin = np.cos(theta), np.sin(theta)
        links = np.zeros((*phi.shape[:-1], phi.shape[-1] + 1, 3))
        links[..., 1:, 0] = self._lengths * cos
        links[..., 1:, 1] = self._lengths * sin
        ends = np.add.accumulate(links, axis=-2)
        axes = self._up if phi.ndim == 1 else np.broadcast_to(self._up, (*phi.shape, 3))
        c, s = cos[..., -1], sin[..., -1]  # the last link's direction: R_e turns by Σ φᵢ
        R = np.zeros((*phi.shape[:-1], 3, 3))
        R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1], R[..., 2, 2] = c, -s, s, c, 1.0
        return Kinematics(ends[..., :-1, :], axes, ends[..., -1, :], R)

    def _columns(self, k: Kinematics) -> FloatArray:
        """(..., 2, M): a'ᵢ = z, so a'ᵢ × (e − r'ᵢ) = (−(e_y − r'_y), e_x − r'_x)."""
        d = k.e[..., None, :2] - k.pivots[..., :2]
        J = np.empty((*d.shape[:-2], 2, d.shape[-2]))
        np.negative(d[..., 1], out=J[..., 0, :])
        J[..., 1, :] = d[..., 0]
        return J


def planar_arm(lengths: ArrayLike, limits: object = None) -> PlanarArm:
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
    arr = as_array("lengths", np.atleast_1d(lengths) if safe_ndim(lengths) == 0 else lengths,
                   (None,))
    if arr.size == 0 or np.any(arr <= 0) or np.any(arr > LARGEST):
        raise ValueError(f"lengths must be one or more link lengths > 0 and at most "
                         f"{LARGEST:g}, got {arr.tolist()}")
    return PlanarArm([as_float("lengths", v) for v in arr], limits=limits)

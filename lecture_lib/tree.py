"""Kinematic trees: several end effectors on one skeleton.

A tree is the lecture's chain with branches. Joint i has a parent joint ``parents[i]`` (−1:
the base), an offset rᵢ and an axis aᵢ in its parent's frame, and one DOF φᵢ; its world
matrix is ``W_i = W_parent(i) L_i`` with the chain's local matrix L_i. Each end effector k is
a point ``p_k`` in the frame of one joint j(k): ``e_k = W_j(k) · p_k``. All K end effectors
stacked make e, a vector of 3K numbers, and J = de/dΦ is (3K, M):

.. math:: \\frac{\\partial \\mathbf{e}_k}{\\partial \\phi_i} =
          \\mathbf{a}'_i \\times (\\mathbf{e}_k - \\mathbf{r}'_i)

when joint i lies on the path from the base to e_k (a'ᵢ for a slider), and 0 when it does not:
turning the left arm does not move the right hand. A :class:`~lecture_lib.chain.Chain` is the
tree with one branch; :meth:`Tree.branch` gives the chain from the base to each end effector.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import FloatArray, as_array, as_vector, check_choice
from .chain import Chain, Hinge, Joint, Kinematics, Slider
from .derivatives import numerical_jacobian as _numerical_jacobian
from .transforms import skew

_EYE3 = np.eye(3)


def _check_parents(parents: object, M: int) -> tuple[int, ...]:
    """``parents[i]`` in -1 .. i-1: joints are listed parents first, -1 is the base."""
    if isinstance(parents, (str, bytes)) or not isinstance(parents, Sequence | np.ndarray):
        raise TypeError(f"parents must be a sequence of joint indices (-1 for the base), "
                        f"got {parents!r}")
    if len(parents) != M:
        raise ValueError(f"parents must hold one index per joint ({M}), got {len(parents)}")
    out = []
    for i, p in enumerate(parents):
        if isinstance(p, bool) or not isinstance(p, numbers.Integral):
            raise TypeError(f"parents[{i}] must be an integer joint index, got {p!r}")
        if not -1 <= int(p) < i:
            raise ValueError(f"parents[{i}] must be -1 (the base) or the index of an earlier "
                             f"joint (0 .. {i - 1}): list parents before their children; "
                             f"got {p}")
        out.append(int(p))
    return tuple(out)


def _check_tips(tips: object, M: int) -> tuple[tuple[int, FloatArray], ...]:
    """Each tip a pair (joint index, point (3,) in that joint's frame)."""
    if isinstance(tips, (str, bytes)) or not isinstance(tips, Sequence):
        raise TypeError(f"tips must be a sequence of (joint index, point) pairs, got {tips!r}")
    if not tips:
        raise ValueError("tips must hold at least one (joint index, point) pair, got none")
    out = []
    for k, tip in enumerate(tips):
        if isinstance(tip, (str, bytes)) or not isinstance(tip, Sequence) or len(tip) != 2:
            raise TypeError(f"tips[{k}] must be a pair (joint index, point), got {tip!r}")
        j, point = tip
        if isinstance(j, bool) or not isinstance(j, numbers.Integral) or not 0 <= int(j) < M:
            raise ValueError(f"tips[{k}] must name a joint index 0 .. {M - 1}, got {j!r}")
        p = as_vector(f"tips[{k}] point", point, 3)
        p.setflags(write=False)
        out.append((int(j), p))
    return tuple(out)


class Tree:
    """A kinematic tree of hinges and sliders with K end effectors (Buss's "Y" shapes).

    Parameters
    ----------
    joints : sequence of Hinge or Slider
        M joints, each parent before its children; offsets and axes in the parent's frame.
    parents : sequence of int, length M
        ``parents[i]``: the index of joint i's parent, −1 for a joint on the base.
    tips : sequence of (int, array_like (3,))
        The K end effectors: (joint index, point in that joint's frame).

    Notes
    -----
    The loop of :func:`~lecture_lib.ik.solve_ik` treats a tree like a chain: e and g are the
    K end effectors and goals stacked, J is (3K, M), and every method's step is the chain's.

    Examples
    --------
    >>> tree = Tree([Hinge(), Hinge(offset=(1, 0, 0)), Hinge(offset=(1, 0, 0))],
    ...             parents=[-1, 0, 0], tips=[(1, (1, 0, 0)), (2, (0, 1, 0))])
    >>> tree.dof, tree.tip_count
    (3, 2)
    >>> np.round(tree.end_effectors([0.0, np.pi / 2, 0.0]), 12) + 0.0
    array([[1., 1., 0.],
           [1., 1., 0.]])
    >>> np.round(tree.jacobian([0.0, 0.0, 0.0]), 12) + 0.0  # joint 1 moves tip 0 only
    array([[ 0.,  0.,  0.],
           [ 2.,  1.,  0.],
           [ 0.,  0.,  0.],
           [-1.,  0., -1.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  0.]])
    """

    #: Components of each end effector (the tree lives in 3-D); e has K of them stacked.
    e_size: int = 3

    def __init__(self, joints: Sequence[Joint], parents: Sequence[int],
                 tips: Sequence[tuple[int, ArrayLike]]):
        if isinstance(joints, (str, bytes)) or not isinstance(joints, Sequence):
            raise TypeError(f"joints must be a sequence of Hinge or Slider, got {joints!r}")
        if not joints:
            raise ValueError("joints must hold at least one Hinge or Slider, got none")
        for i, joint in enumerate(joints):
            if not isinstance(joint, (Hinge, Slider)):
                raise TypeError(f"joints[{i}] must be a Hinge or a Slider, got {joint!r}")
        self.joints: tuple[Joint, ...] = tuple(joints)
        M = len(self.joints)
        self.parents: tuple[int, ...] = _check_parents(parents, M)
        self.tips: tuple[tuple[int, FloatArray], ...] = _check_tips(tips, M)
        # the joints as one list: per-joint limits, checks and sampling as for a chain
        self._joint_list = Chain(self.joints)
        self._offsets = np.array([j.offset for j in self.joints], dtype=float)
        self._axes = np.array([j.axis for j in self.joints], dtype=float)
        K = np.array([skew(a) if isinstance(j, Hinge) else np.zeros((3, 3))
                      for j, a in zip(self.joints, self._axes, strict=True)])
        self._K, self._K2 = K, K @ K
        self._tip_joint = np.array([j for j, _ in self.tips], dtype=np.intp)
        self._tip_points = np.array([p for _, p in self.tips], dtype=float)
        self._paths = tuple(self._path(j) for j, _ in self.tips)
        moves = np.zeros((M, len(self.tips)), dtype=bool)
        for k, path in enumerate(self._paths):
            moves[list(path), k] = True
        moves.setflags(write=False)
        self._moves = moves
        self._branches = tuple(
            Chain([self.joints[i] for i in path], tip=p)
            for path, (_, p) in zip(self._paths, self.tips, strict=True))
        rigid = [float(np.linalg.norm(self._offsets[i])) for i in range(M) if self.parents[i] >= 0]
        rigid += [float(np.linalg.norm(p)) for _, p in self.tips]
        self._segments = np.array(rigid, dtype=float)
        self._segments.setflags(write=False)

    def _path(self, j: int) -> tuple[int, ...]:
        path = []
        while j >= 0:
            path.append(j)
            j = self.parents[j]
        return tuple(reversed(path))

    def __repr__(self) -> str:
        joints = ",\n      ".join(repr(j) for j in self.joints)
        tips = [(j, tuple(p.tolist())) for j, p in self.tips]
        return f"Tree([{joints}],\n     parents={list(self.parents)},\n     tips={tips})"

    # --- properties -------------------------------------------------------------------------
    @property
    def dof(self) -> int:
        """M, the number of joint DOFs."""
        return len(self.joints)

    @property
    def tip_count(self) -> int:
        """K, the number of end effectors."""
        return len(self.tips)

    @property
    def lower(self) -> FloatArray:
        """Each joint's lower limit (−inf: none), shape (M,)."""
        return self._joint_list.lower

    @property
    def upper(self) -> FloatArray:
        """Each joint's upper limit (+inf: none), shape (M,)."""
        return self._joint_list.upper

    @property
    def has_limits(self) -> bool:
        """Whether any joint has a finite limit."""
        return self._joint_list.has_limits

    @property
    def is_hinge(self) -> NDArray[np.bool_]:
        """Which joints are hinges (the rest are sliders), shape (M,), read-only."""
        return self._joint_list.is_hinge

    @property
    def moves(self) -> NDArray[np.bool_]:
        """``moves[i, k]``: joint i lies on the path from the base to end effector k, so
        column i of J is not zero in e_k's rows; shape (M, K), read-only."""
        return self._moves

    @property
    def segments(self) -> FloatArray:
        """The tree's rigid lengths: |rᵢ| of every joint with a parent, then |p_k| of every
        tip."""
        return self._segments

    @property
    def reach(self) -> float:
        """The largest reach of any branch (see :attr:`Chain.reach`)."""
        return max(b.reach for b in self._branches)

    @property
    def base(self) -> FloatArray:
        """r'₁ of the first joint (a joint on the base, which no joint moves)."""
        return self._joint_list.base

    @property
    def branches(self) -> tuple[Chain, ...]:
        """For each end effector, the chain of joints from the base to it, with its tip."""
        return self._branches

    def branch_joints(self, k: int) -> tuple[int, ...]:
        """The indices of the joints on end effector k's path, from the base out."""
        return self._paths[range(self.tip_count)[k]]

    @property
    def links(self) -> tuple[tuple[int, int], ...]:
        """What to draw between the rows of :meth:`joint_positions`: (parent's pivot,
        joint's pivot) for every joint with a parent, then (joint's pivot, M + k) for every
        end effector k."""
        M = self.dof
        pairs = [(p, i) for i, p in enumerate(self.parents) if p >= 0]
        return tuple(pairs + [(j, M + k) for k, (j, _) in enumerate(self.tips)])

    # --- validation helpers ------------------------------------------------------------------
    def check_phi(self, phi: ArrayLike, name: str = "phi", *, batch: bool = False) -> FloatArray:
        """``phi`` as a finite float array (M,) (or (B, M) with ``batch=True``)."""
        return self._joint_list.check_phi(phi, name, batch=batch)

    def check_goal(self, goal: ArrayLike, name: str = "goal") -> FloatArray:
        """``goal`` as a finite float array of shape (K, 3): one goal per end effector."""
        return as_array(name, goal, (self.tip_count, 3))

    def clamp(self, phi: ArrayLike) -> FloatArray:
        """``phi`` (M,) or (B, M) projected into the joint limits."""
        return self._joint_list.clamp(phi)

    def within_limits(self, phi: ArrayLike, atol: float = 1e-12) -> bool:
        """Whether every joint of ``phi`` (M,) or (B, M) is within its limits (± ``atol``)."""
        return self._joint_list.within_limits(phi, atol)

    def sample_phi(self, rng: np.random.Generator, n: int | None = None) -> FloatArray:
        """Random poses, uniform within the limits, as :meth:`Chain.sample_phi`."""
        return self._joint_list.sample_phi(rng, n)

    # --- forward kinematics ----------------------------------------------------------------
    def _pass(self, phi: FloatArray) -> Kinematics:
        """One pose (M,), or a batch (B, M); one pose is a batch of one, so that both give
        the same numbers to the last bit."""
        if phi.ndim == 1:
            k = self._pass_batch(phi[None])
            return Kinematics(k.pivots[0], k.axes[0], k.e[0], k.rotation[0])
        return self._pass_batch(phi)

    def _pass_batch(self, phi: FloatArray) -> Kinematics:
        """A batch (B, M); W_i = W_parent(i) L_i joint by joint::

            r'_i = R_p r_i + t_p,   a'_i = R_p a_i          (p = parents[i]; the base: I, 0)
            hinge:  R_i = R_p (I + sin(phi_i) K_i + (1 - cos(phi_i)) K_i^2),  t_i = r'_i
            slider: R_i = R_p,                                t_i = r'_i + phi_i a'_i
            e_k = R_j(k) p_k + t_j(k)
        """
        lead, M = phi.shape[:-1], phi.shape[-1]
        s, c = np.sin(phi)[..., None, None], np.cos(phi)[..., None, None]
        local = s * self._K
        local += (1.0 - c) * self._K2
        local += _EYE3
        R = np.empty((*lead, M, 3, 3))
        t = np.empty((*lead, M, 3))
        pivots = np.empty((*lead, M, 3))
        axes = np.empty((*lead, M, 3))
        for i, p in enumerate(self.parents):
            if p < 0:
                pivots[..., i, :] = self._offsets[i]
                axes[..., i, :] = self._axes[i]
                R[..., i, :, :] = local[..., i, :, :]
            else:
                Rp = R[..., p, :, :]
                pivots[..., i, :] = Rp @ self._offsets[i] + t[..., p, :]
                axes[..., i, :] = Rp @ self._axes[i]
                R[..., i, :, :] = Rp @ local[..., i, :, :]
            t[..., i, :] = pivots[..., i, :]
            if not self.is_hinge[i]:
                t[..., i, :] += phi[..., i, None] * axes[..., i, :]
        Rt = R[..., self._tip_joint, :, :]
        e = (Rt @ self._tip_points[..., None])[..., 0] + t[..., self._tip_joint, :]
        return Kinematics(pivots, axes, e, Rt)

    def _columns(self, k: Kinematics) -> FloatArray:
        """(..., 3K, M): the rows of e_k are a'_i x (e_k - r'_i) (slider: a'_i) where joint i
        moves e_k, else 0."""
        d = k.e[..., None, :, :] - k.pivots[..., :, None, :]  # (..., M, K, 3)
        a = np.broadcast_to(k.axes[..., :, None, :], d.shape)
        cols = np.cross(a, d)
        slider = ~self.is_hinge
        if slider.any():
            cols[..., slider, :, :] = a[..., slider, :, :]
        cols *= self._moves[:, :, None]
        J = np.moveaxis(cols, -3, -1)  # (..., K, 3, M)
        return J.reshape(*J.shape[:-3], 3 * self.tip_count, self.dof)

    # --- public -----------------------------------------------------------------------------
    def kinematics(self, phi: ArrayLike) -> Kinematics:
        """One forward-kinematics pass.

        Parameters
        ----------
        phi : array_like, shape (M,) or (B, M)

        Returns
        -------
        Kinematics
            ``pivots`` (M, 3), ``axes`` (M, 3), ``e`` (K, 3) and ``rotation`` (K, 3, 3)
            (each end effector's orientation, that of its joint's frame); with a leading B
            for a batch.
        """
        return self._pass(self.check_phi(phi, batch=True))

    def end_effectors(self, phi: ArrayLike) -> FloatArray:
        """e_k = W_j(k) · p_k for every end effector, shape (K, 3) (or (B, K, 3))."""
        return self.kinematics(phi).e

    def jacobian(self, phi: ArrayLike) -> FloatArray:
        """J = de/dΦ with e the K end effectors stacked, shape (3K, M) (or (B, 3K, M)).

        Rows 3k … 3k + 2 belong to e_k; column i is a'ᵢ × (e_k − r'ᵢ) there (a'ᵢ for a
        slider) when joint i moves e_k, and 0 when it does not.
        """
        return self.fk_and_jacobian(phi)[1]

    def fk_and_jacobian(self, phi: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """e (K, 3) and J (3K, M) from one FK pass; (B, K, 3) and (B, 3K, M) for a batch."""
        k = self.kinematics(phi)
        return k.e, self._columns(k)

    def joint_positions(self, phi: ArrayLike) -> FloatArray:
        """Every pivot r'ᵢ, then every end effector: shape (M + K, 3) (or (B, M + K, 3)),
        for drawing; :attr:`links` says which rows to join."""
        k = self.kinematics(phi)
        return np.concatenate([k.pivots, k.e], axis=-2)

    def numerical_jacobian(self, phi: ArrayLike, h: float | None = None,
                           method: str = "central") -> FloatArray:
        """J (3K, M) by finite differences of the stacked end effectors."""
        check_choice("method", method, ("forward", "backward", "central"))
        return _numerical_jacobian(lambda p: self.end_effectors(p).ravel(), self.check_phi(phi),
                                   h=h, method=method)

"""What the end effector should reach: a position g, or a full pose (position and orientation).

For a full pose the lecture's e "would contain 6 DOFs: 3 translations and 3 rotations". The
orientation part of g − e is the rotation vector of R_g R_eᵀ (the log map): the turn that
takes the end effector's orientation R_e to the goal's R_g. Its rows of J are a'ᵢ for a hinge
and 0 for a slider. Both parts are measured in the chain's length: the orientation rows are
scaled by ``weight`` (a length per radian: half the chain's reach, the arc a radian sweeps
there), so neither part dominates and units do not matter.

For a :class:`~lecture_lib.tree.Tree`, g is one position per end effector, (K, 3), and g − e
is the K differences stacked; with ``weights`` wₖ, the rows of end effector k (in g − e and
in J) are scaled by √wₖ, so each step minimizes Σₖ wₖ ‖gₖ − eₖ‖², while the errors reported
stay the plain ‖g − e‖.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import NDArray

from .._validation import LARGEST, FloatArray, as_array, as_vector, safe_ndim
from ..transforms import as_rotation, as_rotations, rotation_vector
from ..tree import Tree
from .skeleton import Skeleton
from .steps import norms
from .stopping import beyond_reach

#: A 4x4 frame's last row.
_LAST_ROW = np.array([0.0, 0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Goal:
    """g for one goal (``position`` (N,), ``rotation`` (3, 3)) or a batch ((B, N), (B, 3, 3)).

    ``rotation`` is None for a position goal. For a tree (``stacked``), ``position`` is
    (K, 3) or (B, K, 3), and ``weights`` (K,), if given, weigh the end effectors.
    """

    position: FloatArray
    rotation: FloatArray | None = None
    weight: float = 1.0
    weights: FloatArray | None = None
    stacked: bool = False

    def _row_scale(self) -> FloatArray:
        """√wₖ for every row of a tree's stacked g − e, (3K,)."""
        assert self.weights is not None
        return np.repeat(np.sqrt(self.weights), self.position.shape[-1])

    @property
    def is_pose(self) -> bool:
        return self.rotation is not None

    def residual(self, chain: Skeleton, phi: FloatArray) -> tuple[FloatArray, FloatArray]:
        """g − e and J(e, Φ) at ``phi``, from one FK pass; for a full pose, the position rows
        over the orientation rows (log(R_g R_eᵀ) and a'ᵢ), both scaled by ``weight``; for a
        tree, the K end effectors' rows stacked (each scaled by √wₖ)."""
        if isinstance(chain, Tree):
            e, J = chain.fk_and_jacobian(phi)
            d = self.position - e
            r = d.reshape(*d.shape[:-2], -1)
            if self.weights is not None:
                scale = self._row_scale()
                r, J = r * scale, J * scale[:, None]
            return r, J
        if self.rotation is None:
            e, J = chain.fk_and_jacobian(phi)
            return self.position - e, J
        k = chain.kinematics(phi)
        J = chain.jacobian_at(k, orientation=True)
        n = chain.e_size
        turn = rotation_vector(self.rotation @ np.swapaxes(k.rotation, -1, -2))  # R_g R_eᵀ
        turn = turn[..., 3 - chain.angle_size:]  # a planar arm turns about z only
        r = np.concatenate([self.position - k.e[..., :n], self.weight * turn], axis=-1)
        J[..., n:, :] *= self.weight
        return r, J

    def beyond_reach(self, chain: Skeleton,
                     tol: float) -> tuple[NDArray[np.bool_], FloatArray]:
        """Whether the position lies outside the chain's shell, and the smallest position
        error any pose has then (see :func:`~lecture_lib.ik.stopping.beyond_reach`); for a
        full pose the orientation may still improve there, so no floor stops it.

        For a tree: whether some gₖ lies outside the shell of its branch (the chain from the
        base to eₖ), and √(Σₖ dₖ²) + tol with dₖ how far gₖ lies outside."""
        if isinstance(chain, Tree):
            outside = []
            beyond_any: NDArray[np.bool_] | None = None
            for k, branch in enumerate(chain.branches):
                b, f = beyond_reach(branch, self.position[..., k, :], tol)
                beyond_any = b if beyond_any is None else beyond_any | b
                outside.append(np.where(b, np.maximum(f - tol, 0.0), 0.0))
            assert beyond_any is not None
            return beyond_any, np.sqrt(np.sum(np.square(outside), axis=0)) + tol
        beyond, floor = beyond_reach(chain, self.position, tol)
        return beyond, (np.full_like(floor, -np.inf) if self.is_pose else floor)

    def errors(self, r: FloatArray) -> tuple[FloatArray, FloatArray]:
        """‖g − e‖ of the position, and the angle (radians) still to turn (0 for a position
        goal), from a residual ``r``."""
        n = self.position.shape[-1]
        if self.stacked and self.weights is not None:
            r = r / self._row_scale()
        if self.rotation is None:
            return norms(r), np.zeros(r.shape[:-1]) if r.ndim > 1 else np.float64(0.0)
        return norms(r[..., :n]), norms(r[..., n:]) / self.weight

    def e(self, r: FloatArray) -> FloatArray:
        """The end effector's position, from a residual ``r``: g − (g − e) ((K, 3) for a
        tree)."""
        if self.stacked:
            if self.weights is not None:
                r = r / self._row_scale()
            return self.position - r.reshape(self.position.shape)
        return self.position - r[..., : self.position.shape[-1]]

    def rows(self, index: NDArray[np.bool_] | NDArray[np.intp]) -> Goal:
        """The goals of a batch at ``index``."""
        rotation = None if self.rotation is None else self.rotation[index]
        return Goal(self.position[index], rotation, self.weight, self.weights, self.stacked)

    def frame(self) -> FloatArray:
        """The goal as given: a position (N,) or a 4x4 frame; for a batch, every goal,
        (B, N) or (B, 4, 4)."""
        if self.rotation is None:
            return cast(FloatArray, self.position.copy())
        T = np.zeros((*self.rotation.shape[:-2], 4, 4))
        T[..., :3, :3] = self.rotation
        T[..., : self.position.shape[-1], 3] = self.position
        T[..., 3, 3] = 1.0
        return T


def as_goal(chain: Skeleton, goal: object, weight: float, batch: bool,
            weights: object = None) -> Goal:
    """A position (N,) or a 4x4 frame (or a batch of either), checked and split; for a tree,
    one position per end effector, (K, 3) (or (B, K, 3)), with optional ``weights`` (K,)."""
    name = "goals" if batch else "goal"
    if isinstance(chain, Tree):
        K = chain.tip_count
        position = _near(name, as_array(name, goal, (None, K, 3) if batch else (K, 3)))
        w = None
        if weights is not None:
            w = as_vector("weights", weights, K)
            if np.any(w <= 0):
                raise ValueError(f"weights must be > 0, one per end effector, got {w.tolist()}")
        return Goal(position, None, weight, w, stacked=True)
    if weights is not None:
        raise ValueError("weights weigh the end effectors of a Tree; a chain has one end "
                         "effector: leave weights=None")
    frame = safe_ndim(goal) == (3 if batch else 2)
    if not frame:
        shape = (None, chain.e_size) if batch else (chain.e_size,)
        return Goal(_near(name, as_array(name, goal, shape)), None, weight)
    T = as_array(name, goal, (None, 4, 4) if batch else (4, 4))
    if not np.all(np.abs(T[..., 3, :] - _LAST_ROW) <= 1e-8 + 1e-5 * _LAST_ROW):  # allclose
        raise ValueError(f"{name} must be a position ({chain.e_size},) or a 4x4 frame whose "
                         f"last row is [0, 0, 0, 1]")
    rotations = T[..., :3, :3]
    if batch:
        rotations = as_rotations(name, rotations)
    else:
        rotations = as_rotation(f"{name} rotation", rotations)
    n = chain.e_size
    if n == 2 and not (np.allclose(T[..., 2, 3], 0.0) and np.allclose(T[..., 2, 2], 1.0)):
        raise ValueError(f"{name} must lie in the arm's xy-plane and turn about z only "
                         f"(a planar arm's pose is x, y and one angle)")
    return Goal(_near(name, T[..., :n, 3].copy()), rotations, weight)


def _near(name: str, position: FloatArray) -> FloatArray:
    """Goal positions whose squares cannot overflow (each coordinate at most LARGEST)."""
    if position.size and np.abs(position).max() > LARGEST:
        raise ValueError(f"{name} must have coordinates of at most {LARGEST:g} in size (the "
                         f"squares of its distances would overflow), got {position.tolist()}")
    return position

"""What the end effector should reach: a position g, or a full pose (position and orientation).

For a full pose the lecture's e "would contain 6 DOFs: 3 translations and 3 rotations". The
orientation part of g − e is the rotation vector of R_g R_eᵀ (the log map): the turn that
takes the end effector's orientation R_e to the goal's R_g. Its rows of J are a'ᵢ for a hinge
and 0 for a slider. Both parts are measured in the chain's length: the orientation rows are
scaled by ``weight`` (a length per radian: half the chain's reach, the arc a radian sweeps
there), so neither part dominates and units do not matter.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import NDArray

from .._validation import FloatArray, as_array
from ..chain import Chain
from ..transforms import as_rotation, rotation_vector
from .steps import norms
from .stopping import beyond_reach


@dataclass(frozen=True)
class Goal:
    """g for one goal (``position`` (N,), ``rotation`` (3, 3)) or a batch ((B, N), (B, 3, 3)).

    ``rotation`` is None for a position goal.
    """

    position: FloatArray
    rotation: FloatArray | None = None
    weight: float = 1.0

    @property
    def is_pose(self) -> bool:
        return self.rotation is not None

    def residual(self, chain: Chain, phi: FloatArray) -> tuple[FloatArray, FloatArray]:
        """g − e and J(e, Φ) at ``phi``, from one FK pass; for a full pose, the position rows
        over the orientation rows (log(R_g R_eᵀ) and a'ᵢ), both scaled by ``weight``."""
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

    def beyond_reach(self, chain: Chain, tol: float) -> tuple[NDArray[np.bool_], FloatArray]:
        """Whether the position lies outside the chain's shell, and the smallest position
        error any pose has then (see :func:`~lecture_lib.ik.stopping.beyond_reach`); for a
        full pose the orientation may still improve there, so no floor stops it."""
        beyond, floor = beyond_reach(chain, self.position, tol)
        return beyond, (np.full_like(floor, -np.inf) if self.is_pose else floor)

    def errors(self, r: FloatArray) -> tuple[FloatArray, FloatArray]:
        """‖g − e‖ of the position, and the angle (radians) still to turn (0 for a position
        goal), from a residual ``r``."""
        n = self.position.shape[-1]
        if self.rotation is None:
            return norms(r), np.zeros(r.shape[:-1]) if r.ndim > 1 else np.float64(0.0)
        return norms(r[..., :n]), norms(r[..., n:]) / self.weight

    def e(self, r: FloatArray) -> FloatArray:
        """The end effector's position, from a residual ``r``: g − (g − e)."""
        return self.position - r[..., : self.position.shape[-1]]

    def rows(self, index: NDArray[np.bool_] | NDArray[np.intp]) -> Goal:
        """The goals of a batch at ``index``."""
        rotation = None if self.rotation is None else self.rotation[index]
        return Goal(self.position[index], rotation, self.weight)

    def frame(self, b: int | None = None) -> FloatArray:
        """Goal b (or the only goal) as given: a position (N,) or a 4x4 frame."""
        position = self.position if b is None else self.position[b]
        if self.rotation is None:
            return cast(FloatArray, position.copy())
        T = np.eye(4)
        T[:3, :3] = self.rotation if b is None else self.rotation[b]
        T[: position.shape[-1], 3] = position
        return T


def as_goal(chain: Chain, goal: object, weight: float, batch: bool) -> Goal:
    """A position (N,) or a 4x4 frame (or a batch of either), checked and split."""
    name = "goals" if batch else "goal"
    frame = np.ndim(goal) == (3 if batch else 2)  # type: ignore[arg-type]
    if not frame:
        shape = (None, chain.e_size) if batch else (chain.e_size,)
        return Goal(as_array(name, goal, shape), None, weight)
    T = as_array(name, goal, (None, 4, 4) if batch else (4, 4))
    if not np.allclose(T[..., 3, :], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(f"{name} must be a position ({chain.e_size},) or a 4x4 frame whose "
                         f"last row is [0, 0, 0, 1]")
    rotations = T[..., :3, :3]
    if batch:
        rotations = np.array([as_rotation(f"{name}[{b}] rotation", R)
                              for b, R in enumerate(rotations)]).reshape(-1, 3, 3)
    else:
        rotations = as_rotation(f"{name} rotation", rotations)
    n = chain.e_size
    if n == 2 and not (np.allclose(T[..., 2, 3], 0.0) and np.allclose(T[..., 2, 2], 1.0)):
        raise ValueError(f"{name} must lie in the arm's xy-plane and turn about z only "
                         f"(a planar arm's pose is x, y and one angle)")
    return Goal(T[..., :n, 3].copy(), rotations, weight)

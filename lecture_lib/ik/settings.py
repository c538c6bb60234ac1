"""The solver's options, checked once at the public boundary, and its start poses."""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from .._validation import (
    FloatArray,
    as_array,
    as_float,
    check_beta,
    check_choice,
    check_count,
    check_tol,
    safe_ndim,
)
from ..chain import Chain, PlanarArm
from ..tree import Tree
from .nullspace import Secondary, check_secondary
from .sdls import step_sdls
from .skeleton import Skeleton
from .steps import LAMBDA0, STEPS, StepRule, adaptive_damping
from .stopping import CRAWLING, PROGRESS, PROGRESS_CRAWLING

#: The lecture's methods (part 1): the Jacobian's inverse and its stand-ins, and CCD.
METHODS = ("inverse", "transpose", "pinv", "dls", "ccd")

#: Beyond the lecture: selectively damped least squares (Buss & Kim 2005) and FABRIK
#: (Aristidou & Lasenby 2011, planar arms).
MORE_METHODS = ("sdls", "fabrik")

#: Every method :func:`~lecture_lib.ik.solve_ik` accepts.
ALL_METHODS = METHODS + MORE_METHODS

#: Random restarts by default: with 20, "dls" from the default start reaches >= 99.5 % of
#: reachable goals on every reference robot; restarts=0 is the lecture's plain loop.
RESTARTS = 20


@dataclass(frozen=True)
class Settings:
    """Everything :func:`solve_ik` was asked for, validated, with the chain's defaults."""

    method: str
    beta: float
    tol: float
    angle_tol: float
    weight: float
    max_iter: int
    damping: float | None
    lam0: float
    max_step: float
    patience: int
    restarts: int
    seed: int
    joint_scale: FloatArray | None = None
    blocks: tuple[int, ...] = (3,)
    secondary: Secondary | None = None

    @property
    def step(self) -> StepRule:
        """The method's step rule (not for "ccd" or "fabrik", which move the joints another
        way); SDLS is told how many rows of J belong to each end effector (``blocks``)."""
        if self.method == "sdls":
            return partial(step_sdls, blocks=self.blocks)
        return STEPS[self.method]

    @property
    def progress(self) -> float:
        """The fall of the error that counts as progress for ``patience`` (see
        :data:`~lecture_lib.ik.stopping.PROGRESS`): finer for the methods that crawl."""
        return PROGRESS_CRAWLING if self.method in CRAWLING else PROGRESS

    def null_motion(self, phi: FloatArray, de: FloatArray) -> FloatArray | None:
        """z = −k ∇H(Φ) (at most ‖Δe‖/L long), the secondary task's joint motion, or None
        without one."""
        return None if self.secondary is None else self.secondary.z(phi, de)

    def damping_for(self, de: FloatArray) -> FloatArray | float:
        """λ: fixed when ``damping`` was given, else adaptive (see :func:`adaptive_damping`)."""
        return self.damping if self.damping is not None else adaptive_damping(de, self.lam0)


def length_scale(chain: Skeleton) -> float:
    """The chain's own length, for every default that has units: its reach, or the sum of
    its segments when a free slider makes the reach unbounded (1 if that is 0 too)."""
    if np.isfinite(chain.reach) and chain.reach > 0:
        return chain.reach
    rigid = float(chain.segments.sum())
    return rigid if rigid > 0 else 1.0


def check_skeleton(chain: object) -> Skeleton:
    """``chain`` if it is a Chain (or planar arm) or a Tree, else a TypeError."""
    if not isinstance(chain, (Chain, Tree)):
        raise TypeError(f"chain must be a lecture_lib Chain (or planar_arm) or Tree, "
                        f"got {chain!r}")
    return chain


def settings(chain: object, method: object, beta: object, tol: object, max_iter: object,
             damping: object, max_step: object, patience: object, restarts: object,
             seed: object, angle_tol: object = 1e-6, pose: bool = False,
             secondary: object = None, gain: object = 1.0) -> Settings:
    """Check every option, naming the one that is wrong; fill in the chain's defaults.

    ``pose``: the goal is a full pose (position and orientation), not a position.
    """
    chain = check_skeleton(chain)
    method = check_choice("method", method, ALL_METHODS)
    if isinstance(chain, Tree):
        blocks = (chain.e_size,) * chain.tip_count
    else:
        blocks = (chain.e_size,) + ((chain.angle_size,) if pose else ())
    N = sum(blocks)
    if method == "inverse" and N != chain.dof:
        raise ValueError(
            f"method='inverse' needs a square Jacobian, but this chain's J is "
            f"{N}x{chain.dof} (N = {N} end-effector DOFs, M = {chain.dof} joints): "
            f"use method='pinv' or method='dls'"
        )
    if method in ("ccd", "fabrik") and pose:
        raise ValueError(f"method={method!r} reaches positions only; for a full-pose goal "
                         f"(a 4x4 frame) use method='dls', 'sdls', 'pinv', 'transpose' or "
                         f"'inverse'")
    if method == "fabrik" and not isinstance(chain, PlanarArm):
        raise ValueError("method='fabrik' moves planar arms (ll.planar_arm) only: its passes "
                         "place joint positions in the plane; for this chain use "
                         "method='ccd', 'dls' or 'sdls'")
    scale = length_scale(chain)
    joint_scale = None if not np.any(~chain.is_hinge) else np.where(chain.is_hinge, 1.0, scale)
    return Settings(
        method=method, beta=check_beta(beta), tol=check_tol(tol),
        angle_tol=check_tol(angle_tol, "angle_tol"), weight=0.5 * scale,
        max_iter=check_count("max_iter", max_iter, minimum=1),
        damping=None if damping is None else _damping(damping, scale),
        lam0=LAMBDA0 * scale,
        max_step=0.25 * scale if max_step is None else as_float("max_step", max_step,
                                                                 positive=True),
        patience=check_count("patience", patience, minimum=1),
        restarts=check_count("restarts", restarts, minimum=0),
        seed=check_count("seed", seed, minimum=0),
        joint_scale=joint_scale,
        blocks=blocks,
        secondary=check_secondary(chain, secondary, gain, method, scale),
    )


def default_phi0(chain: Skeleton) -> FloatArray:
    """The start pose when none is given: zeros, except where 0 is outside a joint's limits,
    which then starts in the middle of its range (or at its one finite limit)."""
    lo, hi = chain.lower, chain.upper
    both = np.isfinite(lo) & np.isfinite(hi)
    mid = np.where(both, 0.5 * (np.where(both, lo, 0) + np.where(both, hi, 0)),
                   np.clip(0.0, lo, hi))
    return np.where((lo <= 0.0) & (hi >= 0.0), 0.0, mid)


def start_poses(chain: Skeleton, phi0: object, B: int | None) -> FloatArray:
    """phi0 checked against the limits: (M,) for one goal (``B`` None), else (B, M)."""
    if phi0 is None:
        phi = default_phi0(chain)
    elif B is not None and safe_ndim(phi0) == 2:
        phi = as_array("phi0", phi0, (B, chain.dof))
    else:
        phi = chain.check_phi(phi0, "phi0")  # type: ignore[arg-type]
    outside = (phi < chain.lower) | (phi > chain.upper)
    if outside.any():
        where = np.argwhere(outside)[0]
        i, value = where[-1], phi[tuple(where)]
        raise ValueError(
            f"phi0 must lie within the joint limits: phi0[{i}] = {value:.6g} is outside "
            f"[{chain.lower[i]:.6g}, {chain.upper[i]:.6g}]"
        )
    if B is None or phi.ndim == 2:
        return phi
    return np.tile(phi, (B, 1))


def restart_pose(chain: Skeleton, seed: int, k: int) -> FloatArray:
    """The k-th random restart: seeded by (seed, k) alone, so a goal gets the same restarts
    whether it is solved alone or in a batch, and in millimetres as in metres."""
    return chain.sample_phi(np.random.default_rng([seed, k]))


def _damping(damping: object, scale: float) -> float:
    """A fixed λ, a length: between 10⁻⁹ and 10⁹ times the chain's, where J Jᵀ + λ² I can
    be solved (a smaller λ² vanishes next to J Jᵀ, a larger one overflows)."""
    lam = as_float("damping", damping, positive=True)
    if not 1e-9 * scale <= lam <= 1e9 * scale:
        raise ValueError(f"damping must be between {1e-9 * scale:.3g} and {1e9 * scale:.3g} "
                         f"(1e-9 to 1e9 times the chain's length {scale:.3g}), got {lam:g}")
    return lam

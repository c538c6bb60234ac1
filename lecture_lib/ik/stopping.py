"""When the loop stops: the lecture's "while (e is too far from g)", and the ways to be stuck.

Each rule works on one goal (numbers, Φ (M,), J (N, M)) or a batch of B goals ((B,) arrays,
Φ (B, M), J (B, N, M)) and gives a status code per goal, ``GO_ON`` to keep iterating.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .._validation import FloatArray
from ..chain import Chain
from .skeleton import Skeleton
from .steps import (
    SINGULAR_COND,
    dot,
    matvec,
    norms,
    pinned_joints,
    sum_of_squares,
    transposed,
)

STATUSES = ("converged", "max_iter", "unreachable", "singular", "stalled")
CONVERGED, MAX_ITER, UNREACHABLE, SINGULAR, STALLED = range(len(STATUSES))
GO_ON = -1

#: A new best error must beat the old one by more than this fraction (round-off).
IMPROVEMENT = 1e-12
#: Progress, for ``patience``: a new best whose error (all of g − e) is smaller than at the
#: last progress by more than this fraction, or whose position error or angle has halved
#: since. For the Newton-like steps (J⁻¹, J⁺, DLS), whose error shrinks fast once near a
#: solution, a descent that creeps by less than 0.1 % in ``patience`` steps is on a plateau
#: (a local minimum, a joint limit) and stalled: at that pace, shrinking its error ten
#: times would take over 20,000 steps. (At 0.001 %, creeping descents on full-pose goals
#: for the Panda ran to max_iter, and each round of a batch's restarts waited for its
#: slowest.) A position still converging beside an angle no pose can turn (which dominates
#: the error) halves its error step after step: that is progress too.
PROGRESS = 1e-3
#: :data:`PROGRESS` for the methods that crawl by nature (:data:`CRAWLING`), and may gain
#: little per step for long and still arrive: first-order steps (the transpose), steps
#: clamped per direction (SDLS), one joint or one pass at a time (CCD, FABRIK). (At 0.1 %,
#: from one start and without restarts, the transpose stalled on 5 % of the reachable goals
#: of a 6-link arm, and SDLS on 3 %.)
PROGRESS_CRAWLING = 1e-5
CRAWLING = ("transpose", "sdls", "ccd", "fabrik")
#: Φ is stationary when ‖Jᵀ(g − e)‖ <= this × ‖J‖ ‖g − e‖: g − e is (nearly) orthogonal to
#: every column of J. Far above round-off (about 1e-15), so that the step it is met at does
#: not depend on the units.
STATIONARY = 1e-9


def beyond_reach(chain: Chain, goal: FloatArray,
                 tol: float) -> tuple[NDArray[np.bool_], FloatArray]:
    """Whether no pose can reach ``goal`` (it lies outside the chain's shell), and the
    smallest error any pose can have then (plus ``tol``): a number or (B,) per goal."""
    inner, outer = chain.shell
    dist = norms(goal - chain.base[: chain.e_size])
    beyond = (dist > outer + tol) | (dist < inner - tol)
    floor = np.maximum(dist - outer, inner - dist) + tol
    return beyond, floor


def improved(error: FloatArray | float, best: FloatArray | float) -> NDArray[np.bool_]:
    """Whether ``error`` is a new best (smaller than ``best`` by more than round-off)."""
    return np.asarray(error < best * (1.0 - IMPROVEMENT))


def progressed(cost: FloatArray | float, error: FloatArray | float, angle: FloatArray | float,
               mark: tuple[FloatArray | float, ...], fraction: float) -> NDArray[np.bool_]:
    """Whether the error ``cost`` (all of g − e) fell below its value at the last progress
    (``mark``: cost, position error, angle) by more than ``fraction`` (the method's
    :data:`PROGRESS`), or the position error or the angle halved since."""
    return np.asarray((cost < mark[0] * (1.0 - fraction)) | (error < 0.5 * mark[1])
                      | (angle < 0.5 * mark[2]))


def stop_code(chain: Skeleton, method: str, r: FloatArray, J: FloatArray, phi: FloatArray,
              error: FloatArray, angle: FloatArray, since: NDArray[np.int_] | int,
              beyond: NDArray[np.bool_], floor: FloatArray, *, tol: float, angle_tol: float,
              patience: int, last: bool,
              scale: FloatArray | None = None) -> NDArray[np.int_] | int:
    """The status each goal stops with now, or ``GO_ON``: (B,) codes for a batch, one
    ``int`` for one goal.

    ``r`` is g − e and J its Jacobian (for a full pose, the weighted position and
    orientation rows); ``error`` and ``angle`` are the position and orientation errors.

    - ``converged``: ‖g − e‖ <= tol (and, for a full pose, the angle <= angle_tol);
    - ``stalled`` / ``unreachable`` (beyond the shell): Φ is stationary (Jᵀ(g − e) ≈ 0,
      counting a joint pinned at a limit as still), or ``patience`` steps brought no
      progress (see :data:`PROGRESS`), or an unreachable goal is as close as the shell
      allows;
    - ``singular``: "inverse" met cond(J) > 10¹⁰;
    - ``max_iter``: ``last`` is set and nothing else applies.

    ``scale`` measures the joints in their own units, as for the step (see
    :func:`~lecture_lib.ik.steps.step_within_limits`).
    """
    done = (error <= tol) & (angle <= angle_tol)
    if r.ndim == 1 and done:  # one goal: the same rules on plain numbers
        return CONVERGED
    if scale is not None:
        J = J * scale
    grad = matvec(transposed(J), r)  # Jᵀ(g − e) = −∇ ½‖g − e‖²
    if chain.has_limits:
        grad = np.where(pinned_joints(phi, grad, chain.lower, chain.upper), 0.0, grad)
    stationary = dot(grad, grad) <= STATIONARY**2 * sum_of_squares(J) * dot(r, r)
    stuck = stationary | (since >= patience) | (beyond & (error <= floor))
    if r.ndim == 1:
        if stuck:
            return UNREACHABLE if beyond else STALLED
        if method == "inverse" and not np.linalg.cond(J) < SINGULAR_COND:
            return SINGULAR
        return MAX_ITER if last else GO_ON
    code = np.where(done, CONVERGED,
                    np.where(stuck, np.where(beyond, UNREACHABLE, STALLED), GO_ON))
    if method == "inverse":
        code = np.where((code == GO_ON) & ~(np.linalg.cond(J) < SINGULAR_COND), SINGULAR, code)
    if last:
        code = np.where(code == GO_ON, MAX_ITER, code)
    return code

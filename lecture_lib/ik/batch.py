"""Many goals at once: the loop of :func:`~lecture_lib.ik.solve.descend`, vectorized.

The same step rules, stopping rule and best-so-far tracking, on arrays with one row per
goal. The working arrays hold only the goals still iterating; when some stop, their rows
leave the working set; the history is logged pass by pass (see
:class:`~lecture_lib.ik.results.Log`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike

from .._validation import FloatArray
from ..tree import Tree
from .fabrik import fabrik_pass
from .goals import Goal, as_goal
from .nullspace import Gradient
from .results import Attempt, IKBatchResult, Log
from .settings import (
    RESTARTS,
    Settings,
    check_skeleton,
    restart_pose,
    settings,
    start_poses,
)
from .skeleton import Skeleton
from .steps import ccd_sweep, clamp_step, into_limits, norms, step_within_limits
from .stopping import (
    GO_ON,
    MAX_ITER,
    STALLED,
    STATUSES,
    improved,
    progressed,
    stop_code,
)


def descend_batch(chain: Skeleton, goal: Goal, phi0s: FloatArray,
                  s: Settings) -> IKBatchResult:
    """One descent per goal, B goals from phi0s (B, M)."""
    B = phi0s.shape[0]
    status = np.full(B, MAX_ITER)
    iterations = np.zeros(B, dtype=int)
    rows, g, phi = np.arange(B), goal, phi0s.copy()
    beyond, floor = g.beyond_reach(chain, s.tol)
    r, J = g.residual(chain, phi)
    error, angle = g.errors(r)
    cost = norms(r)
    mark: tuple[FloatArray, ...] = (cost, error, angle)  # at the last progress
    since = np.zeros(B, dtype=int)  # steps since
    best_phi, best_r, best_cost = phi.copy(), r.copy(), cost.copy()
    history = [(rows, phi, error, angle)]

    for k in range(s.max_iter + 1):
        code = np.asarray(stop_code(chain, s.method, r, J, phi, error, angle, since, beyond,
                                    floor, tol=s.tol, angle_tol=s.angle_tol,
                                    patience=s.patience, last=k == s.max_iter,
                                    scale=s.joint_scale))
        stop = code != GO_ON
        if stop.any():  # these goals leave the working set
            status[rows[stop]] = code[stop]
            go = ~stop
            rows, g, phi, r, J = rows[go], g.rows(go), phi[go], r[go], J[go]
            error, angle, since, beyond, floor = (
                error[go], angle[go], since[go], beyond[go], floor[go])
            mark = tuple(m[go] for m in mark)
            if rows.size == 0:
                break
        if s.method == "ccd":
            phi = ccd_sweep(chain, phi, g.position, s.beta, g.weights)
        elif s.method == "fabrik":
            phi = fabrik_pass(chain, phi, g.position, s.beta)
        else:
            de = clamp_step(s.beta * r, s.max_step)
            dphi = step_within_limits(s.step, J, de, s.damping_for(de), phi, chain,
                                      s.joint_scale, s.null_motion(phi, de))
            phi = into_limits(chain, phi + dphi)
        r, J = g.residual(chain, phi)
        error, angle = g.errors(r)
        cost = norms(r)
        iterations[rows] += 1
        history.append((rows, phi, error, angle))
        better = improved(cost, best_cost[rows])
        if better.any():
            won = rows[better]
            best_phi[won], best_r[won], best_cost[won] = phi[better], r[better], cost[better]
        progress = better & progressed(cost, error, angle, mark, s.progress)
        mark = tuple(np.where(progress, now, m) for now, m in zip((cost, error, angle), mark,
                                                                 strict=True))
        since = np.where(progress, 0, since + 1)

    goal_k, phi_k, error_k, angle_k = zip(*history, strict=True)  # pass by pass
    log = Log(np.concatenate(goal_k), np.concatenate(phi_k), np.concatenate(error_k),
              np.concatenate(angle_k) if goal.is_pose else None)
    best_error, best_angle = goal.errors(best_r)
    return IKBatchResult(
        phi=best_phi, status=status, iterations=iterations, error=best_error,
        angle_error=best_angle if goal.is_pose else None, e=goal.e(best_r),
        goals=goal.frame(), method=s.method,
        attempt=Attempt(np.arange(B), log, np.arange(B)))


def with_restarts_batch(chain: Skeleton, goal: Goal, phi0s: FloatArray,
                        s: Settings) -> IKBatchResult:
    """:func:`descend_batch`, then again from random poses for the goals that stalled or
    ran out of iterations; goal b gets the restarts it would get alone.

    The restarts run in rounds of 1, 2, 4, ... at once (a goal's restarts k to k + n − 1
    side by side, one batch for all the goals still failing), and each goal keeps them in
    order up to its first success: what it would get one restart after another, in a few
    batches rather than one per restart (the last few goals cost a batch each).
    """
    result = descend_batch(chain, goal, phi0s, s)
    k, width = 1, 1
    while k <= s.restarts:
        again = np.flatnonzero(np.isin(result.status, (STATUSES[STALLED], STATUSES[MAX_ITER])))
        if again.size == 0:
            break
        ks = range(k, min(k + width, s.restarts + 1))
        starts = np.concatenate([np.tile(restart_pose(chain, s.seed, kk), (again.size, 1))
                                 for kk in ks])
        side_by_side = descend_batch(chain, goal.rows(np.tile(again, len(ks))), starts, s)
        for j, kk in enumerate(ks):
            failing = np.isin(result.status[again], (STATUSES[STALLED], STATUSES[MAX_ITER]))
            if not failing.any():
                break
            picked = j * again.size + np.flatnonzero(failing)
            result.merge_restart(again[failing], side_by_side.take(picked), kk)
        k, width = k + len(ks), 2 * width
    return result


def solve_ik_batch(chain: Skeleton, goals: ArrayLike, phi0: ArrayLike | None = None,
                   method: str = "dls", beta: float = 1.0, tol: float = 1e-6,
                   max_iter: int = 200, *, angle_tol: float = 1e-6,
                   damping: float | None = None,
                   max_step: float | None = None, patience: int = 10, restarts: int = RESTARTS,
                   seed: int = 0, secondary: str | Gradient | None = None, gain: float = 1.0,
                   weights: ArrayLike | None = None) -> IKBatchResult:
    """:func:`~lecture_lib.ik.solve_ik` for many goals at once, vectorized over the goals.

    Every goal runs the same loop as :func:`~lecture_lib.ik.solve_ik` would run for it
    alone (same statuses, iteration counts and limits; poses equal to round-off); a goal
    leaves the working set as soon as it stops.

    Parameters
    ----------
    goals : array_like, shape (B, N) or (B, 4, 4); for a tree (B, K, 3)
        B positions, or B goal frames for full-pose IK; for a tree, B sets of K positions.
    phi0 : array_like, shape (M,) or (B, M), optional
        One start for all goals, or one per goal.

    Other parameters are as for :func:`~lecture_lib.ik.solve_ik`.

    Returns
    -------
    IKBatchResult
        A sequence of B :class:`IKResult`, with array views over the batch.

    Examples
    --------
    >>> from lecture_lib.chain import planar_arm
    >>> arm = planar_arm([1.0, 1.0])
    >>> rs = solve_ik_batch(arm, [[1.0, 1.0], [0.5, 1.2], [5.0, 0.0]], phi0=[0.3, 0.3])
    >>> rs.status.tolist()
    ['converged', 'converged', 'unreachable']
    >>> rs[0].status
    'converged'
    """
    skeleton = check_skeleton(chain)
    g = as_goal(skeleton, goals, 1.0, batch=True, weights=weights)  # the goals first
    s = settings(skeleton, method, beta, tol, max_iter, damping, max_step, patience, restarts,
                 seed, angle_tol, g.is_pose, secondary, gain)
    g = replace(g, weight=s.weight)
    B = g.position.shape[0]
    if B == 0:
        shape = (f"(B, {chain.tip_count}, 3)" if isinstance(chain, Tree)
                 else f"(B, {chain.e_size}) or (B, 4, 4)")
        raise ValueError(f"goals must hold at least one goal, shape {shape}")
    return with_restarts_batch(chain, g, start_poses(chain, phi0, B), s)

"""Many goals at once: the loop of :func:`~lecture_lib.ik.solve.descend`, vectorized.

The same step rules, stopping rule and best-so-far tracking, on arrays with one row per
goal. The working arrays hold only the goals still iterating; when some stop, their rows
leave the working set, and their history is carried forward unchanged.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validation import FloatArray, as_array
from ..chain import Chain
from .results import Attempt, IKBatchResult
from .settings import Settings, restart_pose, settings, start_poses
from .steps import ccd_sweep, clamp_step, norms, step_within_limits
from .stopping import GO_ON, MAX_ITER, STALLED, STATUSES, beyond_reach, improved, stop_code


def descend_batch(chain: Chain, goals: FloatArray, phi0s: FloatArray,
                  s: Settings) -> IKBatchResult:
    """One descent per goal, goals (B, N) from phi0s (B, M)."""
    B, M = phi0s.shape
    status = np.full(B, MAX_ITER)
    iterations = np.zeros(B, dtype=int)
    rows, g, phi = np.arange(B), goals, phi0s.copy()
    beyond, floor = beyond_reach(chain, g, s.tol)
    e, J = chain.fk_and_jacobian(phi)
    error = norms(g - e)
    since = np.zeros(B, dtype=int)
    best_phi, best_e, best_error = phi.copy(), e.copy(), error.copy()
    history = [(rows, phi, error)]

    for k in range(s.max_iter + 1):
        code = stop_code(chain, s.method, error, g - e, J, phi, since, beyond, floor,
                         tol=s.tol, patience=s.patience, last=k == s.max_iter)
        stop = code != GO_ON
        if stop.any():  # these goals leave the working set
            status[rows[stop]] = code[stop]
            go = ~stop
            rows, g, phi, e, J, error = rows[go], g[go], phi[go], e[go], J[go], error[go]
            since, beyond, floor = since[go], beyond[go], floor[go]
            if rows.size == 0:
                break
        if s.method == "ccd":
            phi = ccd_sweep(chain, phi, g, s.beta)
        else:
            de = clamp_step(s.beta * (g - e), s.max_step)
            dphi = step_within_limits(s.step, J, de, s.damping_for(de), phi, chain)
            phi = np.clip(phi + dphi, chain.lower, chain.upper)
        e, J = chain.fk_and_jacobian(phi)
        error = norms(g - e)
        iterations[rows] += 1
        history.append((rows, phi, error))
        better = improved(error, best_error[rows])
        if better.any():
            won = rows[better]
            best_phi[won], best_e[won], best_error[won] = phi[better], e[better], error[better]
        since = np.where(better, 0, since + 1)

    hist_phis = np.empty((len(history), B, M))
    hist_errors = np.empty((len(history), B))
    hist_phis[0], hist_errors[0] = phi0s, history[0][2]
    for k in range(1, len(history)):  # carry every goal's last pose forward
        r, p, er = history[k]
        hist_phis[k], hist_errors[k] = hist_phis[k - 1], hist_errors[k - 1]
        hist_phis[k, r], hist_errors[k, r] = p, er
    return IKBatchResult(phi=best_phi, status=status, iterations=iterations, error=best_error,
                         e=best_e, goals=goals, method=s.method,
                         attempt=Attempt(np.arange(B), hist_phis, hist_errors, iterations.copy()))


def with_restarts_batch(chain: Chain, goals: FloatArray, phi0s: FloatArray,
                        s: Settings) -> IKBatchResult:
    """:func:`descend_batch`, then again from random poses for the goals that stalled or
    ran out of iterations; goal b gets the restarts it would get alone."""
    result = descend_batch(chain, goals, phi0s, s)
    for k in range(1, s.restarts + 1):
        again = np.flatnonzero(np.isin(result.status, (STATUSES[STALLED], STATUSES[MAX_ITER])))
        if again.size == 0:
            break
        starts = np.array([restart_pose(chain, s.seed, k, goals[b], phi0s[b]) for b in again])
        result.merge_restart(again, descend_batch(chain, goals[again], starts, s), k)
    return result


def solve_ik_batch(chain: Chain, goals: ArrayLike, phi0: ArrayLike | None = None,
                   method: str = "dls", beta: float = 1.0, tol: float = 1e-6,
                   max_iter: int = 200, *, damping: float | None = None,
                   max_step: float | None = None, patience: int = 10, restarts: int = 0,
                   seed: int = 0) -> IKBatchResult:
    """:func:`~lecture_lib.ik.solve_ik` for many goals at once, vectorized over the goals.

    Every goal runs the same loop as :func:`~lecture_lib.ik.solve_ik` would run for it
    alone (same statuses, iteration counts and limits; poses equal to round-off); a goal
    leaves the working set as soon as it stops.

    Parameters
    ----------
    goals : array_like, shape (B, N)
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
    s = settings(chain, method, beta, tol, max_iter, damping, max_step, patience, restarts, seed)
    if not isinstance(chain, Chain):  # for the type checker; settings() has raised already
        raise TypeError("chain must be a Chain")
    g = as_array("goals", goals, (None, chain.e_size))
    if g.shape[0] == 0:
        raise ValueError(f"goals must hold at least one goal, shape (B, {chain.e_size})")
    return with_restarts_batch(chain, g, start_poses(chain, phi0, g.shape[0]), s)

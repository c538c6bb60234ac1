"""The lecture's "Basic Jacobian IK Technique", for one goal::

    while (e is too far from g) {
        Compute J(e, Φ) for the current pose Φ
        Compute J⁻¹                    // invert the Jacobian matrix
        Δe = β (g − e)                 // pick approximate step to take
        ΔΦ = J⁻¹ · Δe                  // compute change in joint DOFs
        Φ = Φ + ΔΦ                     // apply change to DOFs
        Compute new e vector           // apply forward kinematics
    }
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validation import FloatArray
from ..chain import Chain
from .results import IKResult
from .settings import Settings, restart_pose, settings, start_poses
from .steps import ccd_sweep, clamp_step, norms, step_within_limits
from .stopping import (
    CONVERGED,
    GO_ON,
    MAX_ITER,
    STALLED,
    STATUSES,
    beyond_reach,
    improved,
    stop_code,
)


def descend(chain: Chain, goal: FloatArray, phi: FloatArray, s: Settings) -> IKResult:
    """One descent from ``phi`` toward ``goal``: the lecture's loop, line by line."""
    beyond, floor = beyond_reach(chain, goal, s.tol)      # is g outside what e can reach?
    e, J = chain.fk_and_jacobian(phi)                     # e and J(e, Φ) at the start
    error = float(norms(goal - e))
    phis, errors = [phi], [error]
    best, since = (phi, e, error), 0                      # the best pose so far, and since when
    for k in range(s.max_iter + 1):
        # while (e is too far from g), and not stuck
        status = int(stop_code(chain, s.method, error, goal - e, J, phi, since, beyond, floor,
                               tol=s.tol, patience=s.patience, last=k == s.max_iter))
        if status != GO_ON:
            break
        if s.method == "ccd":                             # no J: turn one joint at a time
            phi = ccd_sweep(chain, phi, goal, s.beta)
        else:
            de = clamp_step(s.beta * (goal - e), s.max_step)   # Δe = β (g − e), clamped
            dphi = step_within_limits(s.step, J, de, s.damping_for(de), phi, chain)  # J⁻¹ Δe
            phi = np.clip(phi + dphi, chain.lower, chain.upper)  # Φ = Φ + ΔΦ, in the limits
        e, J = chain.fk_and_jacobian(phi)                 # compute the new e vector (and J)
        error = float(norms(goal - e))
        phis.append(phi)
        errors.append(error)
        since += 1
        if improved(error, best[2]):
            best, since = (phi, e, error), 0
    phi, e, error = best
    return IKResult(phi=phi, converged=status == CONVERGED, status=STATUSES[status],
                    iterations=len(phis) - 1, error=error, phis=np.array(phis),
                    errors=np.array(errors), e=e, goal=goal, method=s.method)


def with_restarts(chain: Chain, goal: FloatArray, phi0: FloatArray, s: Settings) -> IKResult:
    """:func:`descend`, then again from random poses while it ends stalled or at max_iter."""
    result = descend(chain, goal, phi0, s)
    for k in range(1, s.restarts + 1):
        if result.status not in (STATUSES[STALLED], STATUSES[MAX_ITER]):
            break
        again = descend(chain, goal, restart_pose(chain, s.seed, k, goal, phi0), s)
        winner = again if again.error <= result.error else result
        result = IKResult(
            phi=winner.phi, converged=winner.converged, status=winner.status,
            iterations=result.iterations + again.iterations + 1,  # the jump is a step too
            error=winner.error, phis=np.concatenate([result.phis, again.phis]),
            errors=np.concatenate([result.errors, again.errors]), e=winner.e, goal=goal,
            method=s.method, restarts=k)
    return result


def solve_ik(chain: Chain, goal: ArrayLike, phi0: ArrayLike | None = None, method: str = "dls",
             beta: float = 1.0, tol: float = 1e-6, max_iter: int = 200, *,
             damping: float | None = None, max_step: float | None = None, patience: int = 10,
             restarts: int = 0, seed: int = 0) -> IKResult:
    """Move the end effector to ``goal``: the lecture's basic Jacobian IK loop.

    Parameters
    ----------
    chain : Chain
        What to move (a :class:`~lecture_lib.chain.Chain` or a ``planar_arm``).
    goal : array_like, shape (N,)
        g, where the end effector should go (N = 3, or 2 for a planar arm).
    phi0 : array_like, shape (M,), optional
        The start pose, within the joint limits. Default: zeros (or the limits' middle).
    method : {"dls", "pinv", "transpose", "inverse", "ccd"}
        How ΔΦ is found from J and Δe:

        - ``inverse``: ΔΦ = J⁻¹ Δe, the lecture's step (Newton's method); square J only;
        - ``transpose``: ΔΦ = α Jᵀ Δe, gradient descent on ½‖g − e‖², with the best α;
        - ``pinv``: ΔΦ = J⁺ Δe, the pseudo-inverse (Gauss-Newton);
        - ``dls``: ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe, damped least squares (Levenberg-Marquardt);
        - ``ccd``: no Jacobian; one cyclic-coordinate-descent sweep per iteration.
    beta : float
        β, the step scale, 0 < β <= 1: Δe = β (g − e).
    tol : float
        Stop when ``||g - e|| <= tol``.
    max_iter : int
        At most this many iterations.
    damping : float, optional
        A fixed λ for "dls" (Buss 2004). Default: adaptive, λ² = ½|Δe|² + λ₀² with
        λ₀ = 0.001 × the chain's reach (Sugihara 2011): strong damping far from the goal
        and near singular poses, almost none in the last steps.
    max_step : float, optional
        Δe is clamped to this length (Buss 2004), so a far goal does not cause a wild step.
        Default: 0.25 × the chain's reach.
    patience : int
        Stop (``"stalled"`` or ``"unreachable"``) after this many steps without a new best.
    restarts : int
        When a descent ends ``"stalled"`` or ``"max_iter"``, try again up to this many times
        from random poses within the joint limits (each try has ``max_iter`` iterations);
        the best pose of all tries is returned. 0 (the default) is the lecture's plain loop.
    seed : int
        Seeds the restart poses, together with the goal and ``phi0``.

    Returns
    -------
    IKResult

    Notes
    -----
    Each iteration: :math:`\\Delta\\mathbf{e} = \\beta(\\mathbf{g} - \\mathbf{e})`,
    clamped to ``max_step``; :math:`\\Delta\\Phi = J^{-1}\\Delta\\mathbf{e}` (or the
    method's stand-in for :math:`J^{-1}`); :math:`\\Phi \\leftarrow \\Phi + \\Delta\\Phi`,
    clamped into the joint limits (a joint pinned at a limit drops out of J for that step);
    then forward kinematics gives the new e.

    Examples
    --------
    >>> from lecture_lib.chain import planar_arm
    >>> arm = planar_arm([1.0, 1.0])
    >>> r = solve_ik(arm, goal=[1.0, 1.0], phi0=[0.3, 0.3])
    >>> r.status, bool(np.allclose(arm.end_effector(r.phi), [1.0, 1.0], atol=1e-6))
    ('converged', True)
    >>> solve_ik(arm, goal=[3.0, 0.5]).status
    'unreachable'
    """
    s = settings(chain, method, beta, tol, max_iter, damping, max_step, patience, restarts, seed)
    g = chain.check_goal(goal)
    return with_restarts(chain, g, start_poses(chain, phi0, None), s)

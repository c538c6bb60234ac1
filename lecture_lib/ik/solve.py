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

from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike

from .._validation import FloatArray
from .fabrik import fabrik_pass
from .goals import Goal, as_goal
from .nullspace import Gradient
from .results import IKResult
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
    CONVERGED,
    GO_ON,
    MAX_ITER,
    STALLED,
    STATUSES,
    improved,
    progressed,
    stop_code,
)


def descend(chain: Skeleton, goal: Goal, phi: FloatArray, s: Settings) -> IKResult:
    """One descent from ``phi`` toward ``goal``: the lecture's loop, line by line."""
    beyond, floor = goal.beyond_reach(chain, s.tol)       # is g outside what e can reach?
    r, J = goal.residual(chain, phi)                      # g − e and J(e, Φ) at the start
    error, angle = goal.errors(r)
    cost = float(norms(r))
    phis, errors, angles = [phi], [float(error)], [float(angle)]
    best = (phi, r, cost)                                 # the best pose so far
    mark, since = (cost, error, angle), 0                 # the last progress, and since when
    for k in range(s.max_iter + 1):
        # while (e is too far from g), and not stuck
        status = int(stop_code(chain, s.method, r, J, phi, error, angle, since, beyond, floor,
                               tol=s.tol, angle_tol=s.angle_tol, patience=s.patience,
                               last=k == s.max_iter, scale=s.joint_scale))
        if status != GO_ON:
            break
        if s.method == "ccd":                             # no J: turn one joint at a time
            phi = ccd_sweep(chain, phi, goal.position, s.beta, goal.weights)
        elif s.method == "fabrik":                        # no J: move the joint positions
            phi = fabrik_pass(chain, phi, goal.position, s.beta)
        else:
            de = clamp_step(s.beta * r, s.max_step)      # Δe = β (g − e), clamped
            z = s.null_motion(phi, de)                        # a second task's z = −k ∇H, or None
            dphi = step_within_limits(s.step, J, de, s.damping_for(de), phi, chain,
                                      s.joint_scale, z)  # ΔΦ = J⁻¹ Δe (+ (I − J⁺J) z)
            phi = into_limits(chain, phi + dphi)           # Φ = Φ + ΔΦ, in the limits
        r, J = goal.residual(chain, phi)                  # compute the new e vector (and J)
        error, angle = goal.errors(r)
        cost = float(norms(r))
        phis.append(phi)
        errors.append(float(error))
        angles.append(float(angle))
        since += 1
        if improved(cost, best[2]):
            best = (phi, r, cost)
            if progressed(cost, error, angle, mark, s.progress):
                mark, since = (cost, error, angle), 0
    phi, r, _ = best
    error, angle = goal.errors(r)
    return IKResult(phi=phi, converged=status == CONVERGED, status=STATUSES[status],
                    iterations=len(phis) - 1, error=float(error), phis=np.array(phis),
                    errors=np.array(errors), e=goal.e(r), goal=goal.frame(), method=s.method,
                    angle_error=float(angle) if goal.is_pose else None,
                    angle_errors=np.array(angles) if goal.is_pose else None)


def with_restarts(chain: Skeleton, goal: Goal, phi0: FloatArray, s: Settings) -> IKResult:
    """:func:`descend`, then again from random poses while it ends stalled or at max_iter."""
    result = descend(chain, goal, phi0, s)
    for k in range(1, s.restarts + 1):
        if result.status not in (STATUSES[STALLED], STATUSES[MAX_ITER]):
            break
        start = restart_pose(chain, s.seed, k)
        result = result.followed_by(descend(chain, goal, start, s), k)
    return result


def solve_ik(chain: Skeleton, goal: ArrayLike, phi0: ArrayLike | None = None,
             method: str = "dls", beta: float = 1.0, tol: float = 1e-6, max_iter: int = 200, *,
             angle_tol: float = 1e-6, damping: float | None = None,
             max_step: float | None = None, patience: int = 10, restarts: int = RESTARTS,
             seed: int = 0, secondary: str | Gradient | None = None, gain: float = 1.0,
             weights: ArrayLike | None = None) -> IKResult:
    """Move the end effector to ``goal``: the lecture's basic Jacobian IK loop.

    Parameters
    ----------
    chain : Chain or Tree
        What to move (a :class:`~lecture_lib.chain.Chain`, a ``planar_arm``, or a
        :class:`~lecture_lib.tree.Tree` with several end effectors).
    goal : array_like, shape (N,) or (4, 4); for a tree (K, 3)
        g, where the end effector should go (N = 3, or 2 for a planar arm); or a 4x4 goal
        frame (see :func:`~lecture_lib.transforms.goal_frame`) for the full pose, the
        lecture's 6-DOF e (for a planar arm, x, y and the angle about z). For a tree, one
        position per end effector: e and g are the K of them stacked, J is (3K, M).
    phi0 : array_like, shape (M,), optional
        The start pose, within the joint limits. Default: zeros (or the limits' middle).
    method : {"dls", "pinv", "transpose", "inverse", "ccd", "sdls", "fabrik"}
        How ΔΦ is found from J and Δe:

        - ``inverse``: ΔΦ = J⁻¹ Δe, the lecture's step (Newton's method); square J only;
        - ``transpose``: ΔΦ = α Jᵀ Δe, gradient descent on ½‖g − e‖², with the best α;
        - ``pinv``: ΔΦ = J⁺ Δe, the pseudo-inverse (Gauss-Newton);
        - ``dls``: ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe, damped least squares (Levenberg-Marquardt);
        - ``ccd``: no Jacobian; one cyclic-coordinate-descent sweep per iteration;
        - ``sdls``: selectively damped least squares (Buss & Kim 2005), the pseudo-inverse
          step clamped per singular direction, no λ to tune
          (:func:`~lecture_lib.ik.sdls.step_sdls`);
        - ``fabrik``: no Jacobian; one forward-and-backward reaching pass over the joint
          positions per iteration (Aristidou & Lasenby 2011), planar arms only
          (:func:`~lecture_lib.ik.fabrik.fabrik_pass`).
    beta : float
        β, the step scale, 0 < β <= 1: Δe = β (g − e).
    tol : float
        Stop when ``||g - e|| <= tol`` (the position; a length in the chain's units).
    angle_tol : float
        For a goal frame, also ``angle_error <= angle_tol`` (radians): the angle of the
        turn R_g R_eᵀ still to make.
    max_iter : int
        At most this many iterations.
    damping : float, optional
        A fixed λ for "dls" (Buss 2004). Default: adaptive, λ² = ½|Δe|² + λ₀² with
        λ₀ = 10⁻⁵ × the chain's reach (Sugihara 2011; see
        :func:`~lecture_lib.ik.steps.adaptive_damping`): strong damping far from the goal
        and near singular poses, almost none in the last steps.
    max_step : float, optional
        Δe is clamped to this length (Buss 2004), so a far goal does not cause a wild step.
        Default: 0.25 × the chain's reach.
    patience : int
        Stop (``"stalled"`` or ``"unreachable"``) after this many steps without progress:
        the error falling by more than 0.1 % (0.001 % for "transpose", "sdls", "ccd" and
        "fabrik", which crawl by nature), or the position error or the angle halving
        (:data:`~lecture_lib.ik.stopping.PROGRESS`).
    restarts : int
        When a descent ends ``"stalled"`` or ``"max_iter"``, try again up to this many times
        from random poses within the joint limits (each try has ``max_iter`` iterations);
        the best pose of all tries is returned. Default 20 (:data:`RESTARTS`): a descent
        that stalls against a joint limit or in a local minimum gets another chance, so the
        default reaches almost every reachable goal. ``restarts=0`` is the lecture's plain
        loop, one descent from ``phi0``: use it to watch the method itself.
    seed : int
        Seeds the restart poses, together with the goal and ``phi0``.
    secondary : {None, "center"} or callable, optional
        A second task for the joints the goal leaves free ("pinv" and "dls" only):
        ΔΦ = J⁺Δe + (I − J⁺J) z with z = −``gain`` ∇H(Φ), shortened to at most ‖Δe‖/L
        (L the chain's length; for "dls", J_λ⁺ in both places; see
        :mod:`lecture_lib.ik.nullspace`). ``"center"``: H = Σᵢ ((φᵢ − midᵢ) /
        rangeᵢ)² keeps the joints near the middle of their limits; a callable takes Φ (M,)
        and returns ∇H(Φ) (M,). It acts while the loop runs: it stops, as always, once
        ``error <= tol``.
    gain : float
        k > 0, the secondary task's gain.
    weights : array_like, shape (K,), optional
        For a tree, wₖ > 0 per end effector: each step minimizes Σₖ wₖ ‖gₖ − eₖ‖² (which
        matters when not all goals can be reached at once). Default: all 1.

    Returns
    -------
    IKResult
        For a goal frame also ``angle_error`` and ``angle_errors`` (radians).

    Notes
    -----
    Each iteration: :math:`\\Delta\\mathbf{e} = \\beta(\\mathbf{g} - \\mathbf{e})`,
    clamped to ``max_step``; :math:`\\Delta\\Phi = J^{-1}\\Delta\\mathbf{e}` (or the
    method's stand-in for :math:`J^{-1}`); :math:`\\Phi \\leftarrow \\Phi + \\Delta\\Phi`,
    clamped into the joint limits (a joint pinned at a limit drops out of J for that step);
    then forward kinematics gives the new e.

    Every default with units comes from the chain's own length L (its reach), so a robot
    given in millimetres behaves as in metres: ``max_step`` = L/4, λ₀ = 10⁻⁵ L, a slider's
    column of J is measured per L of travel, and a full pose's orientation rows are scaled
    by L/2 (a radian weighs as much as the arc it sweeps at half the reach), so neither
    part of e dominates.

    Examples
    --------
    >>> from lecture_lib.chain import planar_arm
    >>> arm = planar_arm([1.0, 1.0])
    >>> r = solve_ik(arm, goal=[1.0, 1.0], phi0=[0.3, 0.3])
    >>> r.status, bool(np.allclose(arm.end_effector(r.phi), [1.0, 1.0], atol=1e-6))
    ('converged', True)
    >>> solve_ik(arm, goal=[3.0, 0.5]).status
    'unreachable'

    A full pose, position and orientation, for a six-joint arm:

    >>> from lecture_lib.robots import ur5
    >>> from lecture_lib.transforms import goal_frame
    >>> r = solve_ik(ur5(), goal_frame([0.4, 0.2, 0.3], rpy=[np.pi, 0.0, 0.0]))
    >>> r.status, r.error < 1e-6, r.angle_error < 1e-6
    ('converged', True, True)

    Two end effectors on one skeleton (Buss's Y-shaped tree), a goal for each:

    >>> from lecture_lib.robots import y_tree
    >>> tree = y_tree()
    >>> goals = tree.end_effectors([0.3, -0.2, 0.4, 0.5, -0.3, 0.2, 0.1])   # (2, 3)
    >>> r = solve_ik(tree, goals)
    >>> r.status, r.e.shape, bool(np.allclose(tree.end_effectors(r.phi), goals, atol=1e-6))
    ('converged', (2, 3), True)

    A second task in the null space: the same hand position, the joints nearer the middle
    of their limits:

    >>> from lecture_lib.ik.nullspace import center_objective
    >>> arm = planar_arm([0.25] * 4, limits=(-2.0, 2.0))
    >>> start = [1.5, 1.5, -1.5, 1.5]
    >>> plain = solve_ik(arm, [0.4, 0.5], phi0=start, method="pinv", restarts=0)
    >>> second = solve_ik(arm, [0.4, 0.5], phi0=start, method="pinv", restarts=0,
    ...                   secondary="center")
    >>> plain.status, second.status
    ('converged', 'converged')
    >>> bool(center_objective(arm, second.phi) < center_objective(arm, plain.phi))
    True
    """
    g = as_goal(check_skeleton(chain), goal, 1.0, batch=False, weights=weights)  # g first
    s = settings(chain, method, beta, tol, max_iter, damping, max_step, patience, restarts, seed,
                 angle_tol, g.is_pose, secondary, gain)
    return with_restarts(chain, replace(g, weight=s.weight), start_poses(chain, phi0, None), s)

"""Jacobian inverse kinematics: the lecture's loop with swappable step rules.

The "Basic Jacobian IK Technique"::

    while (e is too far from g) {
        Compute J(e, Φ) for the current pose Φ
        Compute J⁻¹                    // invert the Jacobian matrix
        Δe = β (g − e)                 // pick approximate step to take
        ΔΦ = J⁻¹ · Δe                  // compute change in joint DOFs
        Φ = Φ + ΔΦ                     // apply change to DOFs
        Compute new e vector           // apply forward kinematics
    }

One loop (:func:`solve_ik`, :func:`solve_ik_batch`) owns the iteration; each method only
says how ΔΦ comes from J and Δe ("inverse", "transpose", "pinv", "dls"), or, for "ccd",
how one sweep of cyclic coordinate descent moves the joints.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ._validation import as_array, as_float, check_beta, check_choice, check_max_iter, check_tol
from .chain import Chain

METHODS = ("inverse", "transpose", "pinv", "dls", "ccd")
STATUSES = ("converged", "max_iter", "unreachable", "singular", "stalled")

#: A square J whose condition number exceeds this is treated as singular by "inverse".
SINGULAR_COND = 1e10
_TINY = 1e-300


# --- step rules: (J (B, N, M), Δe (B, N), λ (B,)) -> ΔΦ (B, M) -------------------------------
# Each works on a batch of B goals at once; for one Jacobian, pass ``J[None]``, ``de[None]``.
def step_inverse(J, de, damping=None):
    """ΔΦ = J⁻¹ Δe, the lecture's step (square J only)."""
    return np.linalg.solve(J, de[..., None])[..., 0]


def step_transpose(J, de, damping=None):
    """ΔΦ = α Jᵀ Δe with α = ⟨Δe, J Jᵀ Δe⟩ / |J Jᵀ Δe|², the best α along Jᵀ Δe (Buss 2004)."""
    dphi = np.einsum("bnm,bn->bm", J, de)
    jjt_de = np.einsum("bnm,bm->bn", J, dphi)
    num = np.einsum("bn,bn->b", de, jjt_de)
    den = np.einsum("bn,bn->b", jjt_de, jjt_de)
    alpha = np.divide(num, den, out=np.zeros_like(num), where=den > _TINY)
    return alpha[:, None] * dphi


def step_pinv(J, de, damping=None):
    """ΔΦ = J⁺ Δe, the Moore-Penrose pseudo-inverse (least squares, least norm)."""
    return np.einsum("bmn,bn->bm", np.linalg.pinv(J, rcond=1e-10), de)


def step_dls(J, de, damping):
    """ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe, damped least squares, one λ per goal (``damping``)."""
    N = J.shape[1]
    A = J @ np.swapaxes(J, 1, 2) + (damping**2)[:, None, None] * np.eye(N)
    return np.einsum("bnm,bn->bm", J, np.linalg.solve(A, de[..., None])[..., 0])


STEPS = {"inverse": step_inverse, "transpose": step_transpose, "pinv": step_pinv, "dls": step_dls}


def ccd_sweep(chain: Chain, phis, goals, beta):
    """One sweep of cyclic coordinate descent (Welman 1993), from the last joint to the base.

    Each hinge turns about its world axis a'ᵢ by the angle that swings (e − r'ᵢ) onto
    (g − r'ᵢ) in the plane normal to a'ᵢ; each slider moves by a'ᵢ · (g − e). Each move is
    scaled by β and clamped to the joint's limits before the next joint looks.
    """
    phis = phis.copy()
    g3 = np.zeros((goals.shape[0], 3))
    g3[:, : goals.shape[1]] = goals
    for i in reversed(range(chain.dof)):
        pivots, axes, e = chain._kinematics(phis)
        a = axes[:, i]
        if chain._is_hinge[i]:
            u, v = e - pivots[:, i], g3 - pivots[:, i]
            u = u - np.einsum("bk,bk->b", u, a)[:, None] * a  # project into the plane ⟂ a'
            v = v - np.einsum("bk,bk->b", v, a)[:, None] * a
            sin = np.einsum("bk,bk->b", a, np.cross(u, v))
            cos = np.einsum("bk,bk->b", u, v)
            dphi = np.arctan2(sin, cos)
        else:
            dphi = np.einsum("bk,bk->b", a, g3 - e)
        phis[:, i] = np.clip(phis[:, i] + beta * dphi, chain.lower[i], chain.upper[i])
    return phis


# --- results --------------------------------------------------------------------------------
def _fmt(v) -> str:
    return np.array2string(np.asarray(v), precision=4, suppress_small=True, separator=", ")


@dataclass(frozen=True, repr=False)
class IKResult:
    """What :func:`solve_ik` found, with its whole history.

    Attributes
    ----------
    phi : ndarray, shape (M,)
        The best pose found (smallest error); never worse than ``phi0``; within the limits.
    converged : bool
        ``error <= tol``.
    status : {"converged", "max_iter", "unreachable", "singular", "stalled"}
        ``unreachable``: the goal lies beyond what the chain can reach (outside the shell
        between its smallest and largest reach) and the descent stopped making progress;
        ``phi`` is the closest pose found. ``singular``: "inverse" met a singular J.
        ``stalled``: no progress (a local minimum, a singular pose or a joint limit) although
        the goal may be reachable; try another ``phi0`` or ``restarts``.
    iterations : int
        Steps taken, ``len(phis) - 1``.
    error : float
        ``||goal - e(phi)||``.
    phis : ndarray, shape (iterations + 1, M)
        Every pose, ``phis[0]`` being ``phi0``.
    errors : ndarray, shape (iterations + 1,)
        ``errors[k] = ||goal - e(phis[k])||``.
    e : ndarray, shape (N,)
        The end effector at ``phi``.
    goal : ndarray, shape (N,)
    method : str
    restarts : int
        How many random restarts were used (``restarts=`` option); each restart's jump to
        its new start pose is one entry in ``phis``.
    """

    phi: np.ndarray
    converged: bool
    status: str
    iterations: int
    error: float
    phis: np.ndarray
    errors: np.ndarray
    e: np.ndarray
    goal: np.ndarray
    method: str
    restarts: int = 0

    def __repr__(self) -> str:
        again = f", restarts={self.restarts}" if self.restarts else ""
        return (
            f"IKResult(method={self.method!r}, status={self.status!r}, "
            f"iterations={self.iterations}, error={self.error:.2e}{again},\n"
            f"         phi={_fmt(self.phi)})"
        )


class IKBatchResult(Sequence):
    """Results of :func:`solve_ik_batch`: a sequence of :class:`IKResult`, one per goal.

    The per-goal fields are also available as arrays over the batch: ``phi`` (B, M),
    ``e`` (B, N), ``goals`` (B, N), and ``error``, ``iterations``, ``converged``,
    ``status`` and ``restarts``, each (B,).
    """

    def __init__(self, *, phi, converged, status, iterations, error, e, goals, method,
                 hist_phis, hist_errors):
        self.phi, self.converged, self.status = phi, converged, status
        self.iterations, self.error, self.e = iterations, error, e
        self.goals, self.method = goals, method
        self.restarts = np.zeros(len(phi), dtype=int)
        # one (rows, phis (K, b, M), errors (K, b), steps (b,)) per attempt
        self._attempts = [(np.arange(len(phi)), hist_phis, hist_errors, iterations.copy())]

    def __len__(self) -> int:
        return self.phi.shape[0]

    def _history(self, b):
        phis, errors = [], []
        for rows, hist_phis, hist_errors, steps in self._attempts:
            j = np.searchsorted(rows, b)
            if j < rows.size and rows[j] == b:
                phis.append(hist_phis[: steps[j] + 1, j])
                errors.append(hist_errors[: steps[j] + 1, j])
        return np.concatenate(phis), np.concatenate(errors)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        b = range(len(self))[index]
        phis, errors = self._history(b)
        return IKResult(
            phi=self.phi[b].copy(),
            converged=bool(self.converged[b]),
            status=str(self.status[b]),
            iterations=int(self.iterations[b]),
            error=float(self.error[b]),
            phis=phis,
            errors=errors,
            e=self.e[b].copy(),
            goal=self.goals[b].copy(),
            method=self.method,
            restarts=int(self.restarts[b]),
        )

    def _merge_restart(self, rows, attempt: IKBatchResult, k: int):
        """Fold a restart of ``rows`` in: the better pose wins; histories are joined."""
        self.restarts[rows] = k
        self.iterations[rows] += attempt.iterations + 1  # the jump to the new start is a step
        take = attempt.error <= self.error[rows]
        won = rows[take]
        self.phi[won], self.e[won], self.error[won] = (
            attempt.phi[take], attempt.e[take], attempt.error[take])
        self.status[won], self.converged[won] = attempt.status[take], attempt.converged[take]
        _, hist_phis, hist_errors, steps = attempt._attempts[0]
        self._attempts.append((rows, hist_phis, hist_errors, steps))

    @property
    def success_rate(self) -> float:
        """Fraction of goals that converged."""
        return float(np.mean(self.converged))

    def __repr__(self) -> str:
        counts = {s: int(np.sum(self.status == s)) for s in STATUSES if np.any(self.status == s)}
        return f"IKBatchResult(method={self.method!r}, goals={len(self)}, status={counts})"


# --- the loop --------------------------------------------------------------------------------
def _check_options(chain, method, beta, tol, max_iter, damping, max_step, patience):
    if not isinstance(chain, Chain):
        raise TypeError(f"chain must be a lecture_lib Chain (or planar_arm), got {chain!r}")
    check_choice("method", method, METHODS)
    if method == "inverse" and chain.e_size != chain.dof:
        raise ValueError(
            f"method='inverse' needs a square Jacobian, but this chain's J is "
            f"{chain.e_size}x{chain.dof} (N = {chain.e_size} end-effector DOFs, M = {chain.dof} "
            f"joints): use method='pinv' or method='dls'"
        )
    scale = _scale(chain)
    if damping is not None:
        damping = as_float("damping", damping, positive=True)
    max_step = 0.25 * scale if max_step is None else as_float("max_step", max_step, positive=True)
    return (check_beta(beta), check_tol(tol), check_max_iter(max_iter), damping, max_step,
            check_max_iter(patience, "patience"))


def _check_restarts(restarts, seed):
    if isinstance(restarts, bool) or not isinstance(restarts, (int, np.integer)) or restarts < 0:
        raise ValueError(f"restarts must be an integer >= 0, got {restarts!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    return int(restarts), int(seed)


def _scale(chain: Chain) -> float:
    """A length for the chain's defaults: its reach, or 1 when that is unbounded."""
    return chain.reach if np.isfinite(chain.reach) and chain.reach > 0 else 1.0


def _damping(de, damping, lam0):
    """λ per goal: fixed when given, else Sugihara's λ² = ½|Δe|² + λ₀², λ₀ = 0.001 × reach.

    The adaptive λ damps hard far from the goal and near singular poses, then fades as
    Δe shrinks, so the last steps are (almost) Gauss-Newton steps.
    """
    if damping is not None:
        return np.full(de.shape[0], damping)
    return np.sqrt(0.5 * np.einsum("bn,bn->b", de, de) + lam0**2)


def _reach_shell(chain: Chain):
    """(inner, outer) bounds on |e - base| over all poses; inner is 0 unless all hinges."""
    outer = chain.reach
    if np.all(chain._is_hinge):
        seg = chain._segments
        inner = max(0.0, 2.0 * seg.max() - seg.sum())
    else:
        inner = 0.0
    return inner, outer


_CODES = {name: code for code, name in enumerate(STATUSES)}


def _norms(v):
    """Row norms of a (B, N) array."""
    return np.sqrt(np.einsum("bn,bn->b", v, v))


def _solve(chain, goals, phi0s, method, beta, tol, max_iter, damping, max_step, patience):
    """The shared loop, vectorized over B goals; goals (B, N), phi0s (B, M).

    The working arrays hold only the goals still iterating; when some stop, their rows
    leave the working set, and their history is carried forward unchanged.
    """
    B, M = phi0s.shape
    lower, upper, limited = chain.lower, chain.upper, chain.has_limits
    lam0 = 1e-3 * _scale(chain)
    inner, outer = _reach_shell(chain)
    dist = _norms(goals - chain.base[: chain.e_size])
    beyond = (dist > outer + tol) | (dist < inner - tol)
    floor = np.maximum(dist - outer, inner - dist) + tol  # no pose comes closer, beyond reach

    status = np.full(B, _CODES["max_iter"])
    iterations = np.zeros(B, dtype=int)
    idx, g, phi = np.arange(B), goals, phi0s.copy()
    e, J = chain._fk_and_jacobian(phi)
    r = g - e
    err = _norms(r)
    since = np.zeros(B, dtype=int)
    best_phi, best_err, best_e = phi.copy(), err.copy(), e.copy()
    history = [(idx, phi, err)]

    for k in range(max_iter + 1):
        # --- stopping rules -----------------------------------------------------------------
        code = np.where(err <= tol, _CODES["converged"], -1)
        grad = np.einsum("bnm,bn->bm", J, r)  # -d/dΦ of ½|g - e|²
        if limited:
            grad = np.where(((phi <= lower) & (grad < 0)) | ((phi >= upper) & (grad > 0)), 0, grad)
        stationary = (np.einsum("bm,bm->b", grad, grad)
                      <= 1e-24 * np.einsum("bnm,bnm->b", J, J) * err**2)
        stuck = stationary | (since >= patience) | (beyond & (err <= floor))
        code = np.where((code < 0) & stuck,
                        np.where(beyond, _CODES["unreachable"], _CODES["stalled"]), code)
        if method == "inverse":
            code[(code < 0) & ~(np.linalg.cond(J) < SINGULAR_COND)] = _CODES["singular"]
        if k == max_iter:
            code[code < 0] = _CODES["max_iter"]
        stop = code >= 0
        if stop.any():
            status[idx[stop]] = code[stop]
            go = ~stop
            idx, g, phi, e, J, r, err = idx[go], g[go], phi[go], e[go], J[go], r[go], err[go]
            since, beyond, floor = since[go], beyond[go], floor[go]
            if idx.size == 0:
                break

        # --- one step: Δe = β (g − e), ΔΦ from J and Δe, Φ = Φ + ΔΦ -------------------------
        if method == "ccd":
            phi = ccd_sweep(chain, phi, g, beta)
        else:
            de = beta * r
            de *= np.minimum(1.0, max_step / np.maximum(_norms(de), _TINY))[:, None]  # Buss
            lam = _damping(de, damping, lam0)
            dphi = STEPS[method](J, de, lam)  # ΔΦ = J⁻¹ Δe (or its stand-in)
            if limited and method != "inverse":  # joints pinned at a limit leave J; step again
                pinned = ((phi <= lower) & (dphi < 0)) | ((phi >= upper) & (dphi > 0))
                rows = np.flatnonzero(pinned.any(axis=1))
                if rows.size:
                    Jm = np.where(pinned[rows][:, None, :], 0.0, J[rows])
                    dphi[rows] = STEPS[method](Jm, de[rows], lam[rows])
            phi = np.clip(phi + dphi, lower, upper)  # within the limits
        e, J = chain._fk_and_jacobian(phi)  # compute the new e vector (and J)
        r = g - e
        err = _norms(r)
        iterations[idx] += 1
        history.append((idx, phi, err))

        improved = err < best_err[idx] * (1.0 - 1e-12)
        if improved.any():
            better = idx[improved]
            best_phi[better], best_err[better], best_e[better] = (
                phi[improved], err[improved], e[improved])
        since = np.where(improved, 0, since + 1)

    # a pose reached on the last allowed step still counts
    status[(status == _CODES["max_iter"]) & (best_err <= tol)] = _CODES["converged"]
    hist_phis = np.empty((len(history), B, M))
    hist_errors = np.empty((len(history), B))
    hist_phis[0], hist_errors[0] = phi0s, history[0][2]
    for k in range(1, len(history)):  # carry every goal's last pose forward
        rows, p, er = history[k]
        hist_phis[k], hist_errors[k] = hist_phis[k - 1], hist_errors[k - 1]
        hist_phis[k, rows], hist_errors[k, rows] = p, er
    names = np.array(STATUSES)
    return IKBatchResult(
        phi=best_phi,
        converged=status == _CODES["converged"],
        status=names[status],
        iterations=iterations,
        error=best_err,
        e=best_e,
        goals=goals,
        method=method,
        hist_phis=hist_phis,
        hist_errors=hist_errors,
    )


def _restart_pose(chain, seed, k, goal, phi0):
    """The k-th random restart for one goal: seeded by (seed, k, goal, phi0) alone, so a goal
    gets the same restarts whether it is solved alone or in a batch."""
    words = np.frombuffer(np.concatenate([goal, phi0]).tobytes(), dtype=np.uint32)
    return chain.sample_phi(np.random.default_rng([seed, k, *words.tolist()]))


def _solve_with_restarts(chain, goals, phi0s, method, options, restarts, seed):
    result = _solve(chain, goals, phi0s, method, *options)
    for k in range(1, restarts + 1):
        rows = np.flatnonzero(np.isin(result.status, ("stalled", "max_iter")))
        if rows.size == 0:
            break
        starts = np.array([_restart_pose(chain, seed, k, goals[b], phi0s[b]) for b in rows])
        result._merge_restart(rows, _solve(chain, goals[rows], starts, method, *options), k)
    return result


def default_phi0(chain: Chain) -> np.ndarray:
    """The start pose when none is given: zeros, except where 0 is outside a joint's limits,
    which then starts in the middle of its range (or at its one finite limit)."""
    lo, hi = chain.lower, chain.upper
    both = np.isfinite(lo) & np.isfinite(hi)
    mid = np.where(both, 0.5 * (np.where(both, lo, 0) + np.where(both, hi, 0)),
                   np.clip(0.0, lo, hi))
    return np.where((lo <= 0.0) & (hi >= 0.0), 0.0, mid)


def _start_poses(chain, phi0, B):
    if phi0 is None:
        return np.tile(default_phi0(chain), (B, 1))
    arr = np.asarray(phi0, dtype=float) if np.ndim(phi0) else phi0
    if np.ndim(arr) == 2:
        phis = as_array("phi0", arr, (B, chain.dof))
    else:
        phis = np.tile(chain.check_phi(arr, "phi0"), (B, 1))
    outside = (phis < chain.lower) | (phis > chain.upper)
    if np.any(outside):
        b, i = np.argwhere(outside)[0]
        raise ValueError(
            f"phi0 must lie within the joint limits: phi0[{i}] = {phis[b, i]:.6g} is outside "
            f"[{chain.lower[i]:.6g}, {chain.upper[i]:.6g}]"
        )
    return phis


def solve_ik(chain, goal, phi0=None, method="dls", beta=1.0, tol=1e-6, max_iter=200, *,
             damping=None, max_step=None, patience=10, restarts=0, seed=0) -> IKResult:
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

        - ``inverse``: ΔΦ = J⁻¹ Δe, the lecture's step; square J only;
        - ``transpose``: ΔΦ = α Jᵀ Δe, with the best α along that direction;
        - ``pinv``: ΔΦ = J⁺ Δe, the pseudo-inverse;
        - ``dls``: ΔΦ = Jᵀ (J Jᵀ + λ² I)⁻¹ Δe, damped least squares;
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
        the best pose of all tries is returned.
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
    options = _check_options(chain, method, beta, tol, max_iter, damping, max_step, patience)
    restarts, seed = _check_restarts(restarts, seed)
    g = chain.check_goal(goal)[None]
    return _solve_with_restarts(chain, g, _start_poses(chain, phi0, 1), method, options,
                                restarts, seed)[0]


def solve_ik_batch(chain, goals, phi0=None, method="dls", beta=1.0, tol=1e-6, max_iter=200, *,
                   damping=None, max_step=None, patience=10, restarts=0,
                   seed=0) -> IKBatchResult:
    """:func:`solve_ik` for many goals at once, vectorized over the goals.

    Every goal runs the same loop as :func:`solve_ik` would run for it alone (same statuses,
    same limits, same answers); a goal leaves the working set as soon as it stops.

    Parameters
    ----------
    goals : array_like, shape (B, N)
    phi0 : array_like, shape (M,) or (B, M), optional
        One start for all goals, or one per goal.

    Other parameters are as for :func:`solve_ik`.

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
    options = _check_options(chain, method, beta, tol, max_iter, damping, max_step, patience)
    restarts, seed = _check_restarts(restarts, seed)
    goals = as_array("goals", goals, (None, chain.e_size))
    if goals.shape[0] == 0:
        raise ValueError(f"goals must hold at least one goal, shape (B, {chain.e_size})")
    return _solve_with_restarts(chain, goals, _start_poses(chain, phi0, goals.shape[0]),
                                method, options, restarts, seed)

"""What the solvers return: one :class:`IKResult` per goal, with its whole history."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import overload

import numpy as np
from numpy.typing import NDArray

from .._format import format_array
from .._validation import FloatArray
from .stopping import STATUSES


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
        The end effector at ``phi`` (for a tree, its K end effectors, (K, 3)).
    goal : ndarray, shape (N,)
        As given: a position, a 4x4 frame, or a tree's K positions (K, 3).
    method : str
    restarts : int
        How many random restarts were used (``restarts=`` option); each restart's jump to
        its new start pose is one entry in ``phis``.
    """

    phi: FloatArray
    converged: bool
    status: str
    iterations: int
    error: float
    phis: FloatArray
    errors: FloatArray
    e: FloatArray
    goal: FloatArray
    method: str
    restarts: int = 0
    angle_error: float | None = None
    angle_errors: FloatArray | None = None

    def __repr__(self) -> str:
        again = f", restarts={self.restarts}" if self.restarts else ""
        turn = "" if self.angle_error is None else f", angle_error={self.angle_error:.2e}"
        return (
            f"IKResult(method={self.method!r}, status={self.status!r}, "
            f"iterations={self.iterations}, error={self.error:.2e}{turn}{again},\n"
            f"         phi={format_array(self.phi)})"
        )

    def followed_by(self, again: IKResult, k: int) -> IKResult:
        """This result, then restart ``k`` from a new pose: the better pose wins, the
        histories are joined, and the jump to the new start counts as a step."""
        winner = again if _cost(again) <= _cost(self) else self
        joined = (None if self.angle_errors is None or again.angle_errors is None
                  else np.concatenate([self.angle_errors, again.angle_errors]))
        return replace(winner, iterations=self.iterations + again.iterations + 1,
                       phis=np.concatenate([self.phis, again.phis]),
                       errors=np.concatenate([self.errors, again.errors]),
                       angle_errors=joined, restarts=k)


def _cost(r: IKResult) -> tuple[bool, float, float]:
    """Which result is better: converged first, then the smaller errors."""
    return (not r.converged, r.error, r.angle_error or 0.0)


class Log:
    """One batched descent's history as it ran: pass after pass, the goals still iterating
    (``goal``, indices into the descent's goals) with their poses and errors, (T,), (T, M),
    (T,) and (T,) (None for position goals), T being the descent's steps plus one per goal.

    A goal is logged in every pass from the first until it stops, so its history is its
    entries in order; they are gathered when first asked for, not copied pass by pass.
    """

    def __init__(self, goal: NDArray[np.intp], phis: FloatArray, errors: FloatArray,
                 angle_errors: FloatArray | None):
        self.goal, self.phis, self.errors, self.angle_errors = goal, phis, errors, angle_errors

    @cached_property
    def _by_goal(self) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """The entries sorted by goal (in order within each), and where each goal's begin."""
        start = np.concatenate([[0], np.cumsum(np.bincount(self.goal))])
        return np.argsort(self.goal, kind="stable"), start

    def entries(self, d: int) -> NDArray[np.intp]:
        """Where goal ``d``'s history lies in the log, in order."""
        order, start = self._by_goal
        return order[start[d]: start[d + 1]]


@dataclass
class Attempt:
    """One batched descent's part in a result: the result's goals it ran (``rows``,
    sorted), and which of the descent's goals each was (``ids``) in its ``log``."""

    rows: NDArray[np.intp]
    log: Log
    ids: NDArray[np.intp]


class IKBatchResult(Sequence[IKResult]):
    """Results of :func:`solve_ik_batch`: a sequence of :class:`IKResult`, one per goal.

    The per-goal fields are also arrays over the batch: ``phi`` (B, M), ``e`` (B, N),
    ``goals`` (B, N) (for a tree both (B, K, 3)), and ``error``, ``iterations``,
    ``converged``, ``status`` and ``restarts``, each (B,).
    """

    def __init__(self, *, phi: FloatArray, status: NDArray[np.int_], iterations: NDArray[np.int_],
                 error: FloatArray, angle_error: FloatArray | None, e: FloatArray,
                 goals: FloatArray, method: str, attempt: Attempt):
        self.phi, self.error, self.e, self.goals, self.method = phi, error, e, goals, method
        self.angle_error = angle_error
        self.iterations = iterations
        self._codes = status
        self.restarts = np.zeros(len(phi), dtype=int)
        self._attempts = [attempt]

    @property
    def status(self) -> NDArray[np.str_]:
        """Each goal's status, (B,)."""
        return np.array(STATUSES)[self._codes]

    @property
    def converged(self) -> NDArray[np.bool_]:
        """Each goal's ``error <= tol``, (B,)."""
        return np.equal(self._codes, STATUSES.index("converged"))

    def __len__(self) -> int:
        return int(self.phi.shape[0])

    def __iter__(self) -> Iterator[IKResult]:
        return (self[b] for b in range(len(self)))

    def _history(self, b: int) -> tuple[FloatArray, FloatArray, FloatArray | None]:
        phis, errors, angles = [], [], []
        for a in self._attempts:
            j = int(np.searchsorted(a.rows, b))
            if j < a.rows.size and a.rows[j] == b:
                at = a.log.entries(int(a.ids[j]))
                phis.append(a.log.phis[at])
                errors.append(a.log.errors[at])
                if a.log.angle_errors is not None:
                    angles.append(a.log.angle_errors[at])
        return (np.concatenate(phis), np.concatenate(errors),
                np.concatenate(angles) if angles else None)

    @overload
    def __getitem__(self, index: int) -> IKResult: ...
    @overload
    def __getitem__(self, index: slice) -> list[IKResult]: ...

    def __getitem__(self, index: int | slice) -> IKResult | list[IKResult]:
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        b = range(len(self))[index]
        phis, errors, angles = self._history(b)
        return IKResult(
            phi=self.phi[b].copy(), converged=bool(self.converged[b]),
            status=str(self.status[b]), iterations=int(self.iterations[b]),
            error=float(self.error[b]), phis=phis, errors=errors, e=self.e[b].copy(),
            goal=self.goals[b].copy(), method=self.method, restarts=int(self.restarts[b]),
            angle_error=None if self.angle_error is None else float(self.angle_error[b]),
            angle_errors=angles)

    def take(self, index: NDArray[np.intp]) -> IKBatchResult:
        """The goals at ``index`` of the result of one batched descent (before restarts)."""
        (a,) = self._attempts
        return IKBatchResult(
            phi=self.phi[index], status=self._codes[index], iterations=self.iterations[index],
            error=self.error[index], e=self.e[index], goals=self.goals[index],
            angle_error=None if self.angle_error is None else self.angle_error[index],
            method=self.method,
            attempt=Attempt(np.arange(index.size), a.log, a.ids[index]))

    def merge_restart(self, rows: NDArray[np.intp], attempt: IKBatchResult, k: int) -> None:
        """Fold restart ``k`` of the goals ``rows`` in: the better pose wins; the jump to
        the new start counts as a step; histories are joined."""
        self.restarts[rows] = k
        self.iterations[rows] += attempt.iterations + 1
        take = _better_or_equal(attempt, self, rows)
        won = rows[take]
        self.phi[won], self.e[won] = attempt.phi[take], attempt.e[take]
        self.error[won], self._codes[won] = attempt.error[take], attempt._codes[take]
        if self.angle_error is not None and attempt.angle_error is not None:
            self.angle_error[won] = attempt.angle_error[take]
        (a,) = attempt._attempts
        self._attempts.append(Attempt(rows, a.log, a.ids))

    @property
    def success_rate(self) -> float:
        """Fraction of goals that converged."""
        return float(np.mean(self.converged))

    def __repr__(self) -> str:
        status = self.status
        counts = {s: int(np.sum(status == s)) for s in STATUSES if np.any(status == s)}
        return f"IKBatchResult(method={self.method!r}, goals={len(self)}, status={counts})"


def _better_or_equal(new: IKBatchResult, old: IKBatchResult,
                     rows: NDArray[np.intp]) -> NDArray[np.bool_]:
    """Per goal: is the restart at least as good (converged first, then the smaller errors),
    the batch's version of :meth:`IKResult.followed_by`'s rule."""
    new_key: list[FloatArray] = [(~new.converged).astype(float), new.error, _angles(new)]
    old_key: list[FloatArray] = [(~old.converged[rows]).astype(float), old.error[rows],
                                 _angles(old)[rows]]
    better = np.zeros(rows.size, dtype=bool)
    tied = np.ones(rows.size, dtype=bool)
    for n, o in zip(new_key, old_key, strict=True):
        better |= tied & (n < o)
        tied &= n == o
    return better | tied


def _angles(r: IKBatchResult) -> FloatArray:
    return np.zeros(len(r)) if r.angle_error is None else r.angle_error

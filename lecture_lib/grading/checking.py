"""The entry point a notebook calls: :func:`check`, and :func:`evaluate` underneath it."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable, Iterator
from typing import Any

from .catalog import get_task
from .feedback import CheckResult, judge, not_a_function
from .running import run_cases
from .scoring import Points, task_points
from .tasks import Task, make_cases

_RECORDERS: list[list[CheckResult]] = []
#: The latest result of each check made in this kernel: (task, hidden, seed) -> the function
#: it checked and what it found. :func:`score` adds them up; :func:`check_case` reuses them.
_LATEST: dict[tuple[str, bool, int | None], tuple[object, CheckResult]] = {}


@contextlib.contextmanager
def recording() -> Iterator[list[CheckResult]]:
    """Collect every :class:`CheckResult` that :func:`check` produces inside the block.

    Examples
    --------
    >>> with recording() as results:
    ...     _ = check("forward_difference", lambda f, x, h: (f(x + h) - f(x)) / h, quiet=True)
    >>> results[0].passed
    True
    """
    results: list[CheckResult] = []
    _RECORDERS.append(results)
    try:
        yield results
    finally:
        _RECORDERS.remove(results)


def evaluate(task: Task, func: Callable[..., Any] | None, *, hidden: bool = False,
             seed: int | None = None, timeout: float | None = None) -> CheckResult:
    """Run ``func`` on every case of ``task`` and judge it; never raises because of ``func``.

    Parameters
    ----------
    task : Task
    func : callable
        The student's function.
    hidden : bool
        Use the hidden case set (more random cases, another seed).
    seed : int, optional
        Seed of the random cases. Default: fixed per task (``default_seed``).
    timeout : float, optional
        Seconds for all cases together. Default: ``task.timeout``.

    Returns
    -------
    CheckResult
    """
    if func is None or not callable(func):
        return not_a_function(task, func, hidden)
    start = time.perf_counter()
    cases = make_cases(task, hidden, seed)
    outcomes = run_cases(task, func, cases, timeout)
    return judge(task, cases, outcomes, hidden=hidden, timeout=timeout,
                 seconds=time.perf_counter() - start)


def check(name: str, func: Callable[..., Any] | None, *, hidden: bool = False,
          seed: int | None = None, quiet: bool = False) -> CheckResult:
    """Check a function against the library's answer and print kind, specific feedback.

    Parameters
    ----------
    name : str
        The task, which is also the function's name (``"jacobian_2d"``).
    func : callable
        Your function.
    hidden : bool
        Run the autograder's extra cases instead of the visible ones.
    seed : int, optional
        Seed for the random cases.
    quiet : bool
        Do not print the feedback (it is in the result's ``message``).

    Returns
    -------
    CheckResult
        ``passed``, ``n_passed`` of ``n_cases``, and the ``message``; a test cell asserts
        ``check(...).passed`` or adds the checks up with :func:`score`.

    Examples
    --------
    >>> res = check("central_difference", lambda f, x, h: (f(x + h) - f(x)) / h)
    ... # doctest: +ELLIPSIS
    ✗ central_difference: 0 of 8 cases pass. fixed case 1 (...) fails (7 more failed):
    ...
      hint: that is the forward difference, which looks only ahead of x; ...
    >>> res.passed
    False
    """
    res = evaluate(get_task(name), func, hidden=hidden, seed=seed)
    for results in _RECORDERS:
        results.append(res)
    _LATEST.pop((name, hidden, seed), None)  # the latest check last
    _LATEST[(name, hidden, seed)] = (func, res)
    if not quiet:
        print(res.message)
    return res


def score(name: str) -> Points | None:
    """The points of task ``name`` from the latest checks of it in this kernel.

    The last line of each test cell: nbgrader takes the number it shows as the cell's
    partial credit. With hidden checks (when a grader runs the instructor's test cell), half
    the task's weight is for the visible cases and half for the hidden ones, in proportion
    to the cases that pass, as ``ik-grade`` scores it; without, all of it is for the
    visible ones. Only the checks of the function checked last count (not those of an
    earlier version of it). ``None`` (nothing shown) if the task was never checked.

    Examples
    --------
    >>> _ = check("forward_difference", lambda f, x, h: (f(x + h) - f(x)) / h, quiet=True)
    >>> score("forward_difference")
    1.0
    """
    task = get_task(name)
    mine = [(key[1], func, res) for key, (func, res) in _LATEST.items() if key[0] == name]
    if not mine:
        return None
    latest = mine[-1][1]  # only the checks of the function checked last
    found = [(hidden, res) for hidden, func, res in mine if func is latest]
    visible = [res.fraction for hidden, res in found if not hidden]
    hidden = [res.fraction for hidden, res in found if hidden]
    return Points(task_points(task.weight, visible, hidden, has_hidden=bool(hidden)),
                  weight=task.weight, name=name, with_hidden=bool(hidden))


def check_case(name: str, func: Callable[..., Any] | None, index: int, *,
               hidden: bool = False, seed: int | None = None) -> None:
    """Raise ``AssertionError`` unless case ``index`` (from 0) of a check passes.

    One test case of otter-grader's: a task's cases are its test cases, each worth its
    share of the points, so otter scores partial work as ``ik-grade`` does. The check runs
    once per function and seed; its other cases reuse the result.

    Raises
    ------
    AssertionError
        The case failed: the first failed case carries the check's whole feedback.
    ValueError
        ``index`` is not a case of this check.

    Examples
    --------
    >>> check_case("forward_difference", lambda f, x, h: (f(x + h) - f(x)) / h, 0)
    """
    cached = _LATEST.get((name, hidden, seed))
    res = cached[1] if cached is not None and cached[0] is func else check(
        name, func, hidden=hidden, seed=seed, quiet=True)
    if res.n_cases == 0:  # not a function: no case ran
        raise AssertionError(res.message)
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < res.n_cases:
        raise ValueError(f"index must be a case of the check of {name}, 0 to "
                         f"{res.n_cases - 1}; got {index!r}")
    if res.passes[index]:
        return
    first = next((i for i, ok in enumerate(res.passes) if not ok), 0)
    if index == first:
        raise AssertionError(res.message)
    kind = "hidden case" if hidden else "case"
    raise AssertionError(f"✗ {name}: {kind} {index + 1} of {res.n_cases} fails too (the "
                         f"first failed case above says why).")

"""The entry point a notebook calls: :func:`check`, and :func:`evaluate` underneath it."""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Callable, Iterator
from typing import Any

from .catalog import get_task
from .feedback import CheckResult, judge, not_a_function
from .running import run_cases
from .tasks import Task, make_cases

_RECORDERS: list[list[CheckResult]] = []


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
          seed: int | None = None, quiet: bool = False) -> CheckResult | None:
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
        Return the :class:`CheckResult` instead of printing.

    Returns
    -------
    CheckResult or None
        ``None`` when printing (so a notebook shows the message once).

    Notes
    -----
    With the environment variable ``LECTURE_LIB_CHECK_RAISES=1`` a failed check also raises
    ``AssertionError``: that is how nbgrader or otter-grader see a failure.

    Examples
    --------
    >>> check("central_difference", lambda f, x, h: (f(x + h) - f(x)) / h)  # doctest: +ELLIPSIS
    ✗ central_difference: 0 of 8 cases pass. fixed case 1 (...) fails (7 more failed):
    ...
      hint: that is the forward difference (f(x + h) - f(x)) / h; ...
    """
    res = evaluate(get_task(name), func, hidden=hidden, seed=seed)
    for results in _RECORDERS:
        results.append(res)
    if os.environ.get("LECTURE_LIB_CHECK_RAISES") == "1" and not res.passed:
        raise AssertionError(res.message)
    if quiet:
        return res
    print(res.message)
    return None

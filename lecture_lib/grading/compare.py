"""Comparing one answer with the library's: numbers, shapes, tolerances, loop histories."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from .formatting import fmt
from .tasks import Case, FloatArray, Task


class Opaque:
    """Stands in for a returned value that is not numbers (or too big to send back)."""

    def __init__(self, problem: str) -> None:
        self.problem = problem


def as_answer(got: object, expected: Any) -> tuple[FloatArray | None, str]:
    """Turn whatever the student returned into a float array, or explain why it cannot be.

    Parameters
    ----------
    got : object
        What the student's function returned.
    expected : array_like or None
        The library's answer, whose shape ``got`` must have; ``None``: only convert.

    Returns
    -------
    (ndarray or None, str)
        The array and ``""``, or ``None`` and the reason.
    """
    if got is None:
        return None, "returned None: did you forget the `return` line?"
    if isinstance(got, Opaque):
        return None, got.problem
    if isinstance(got, (str, bytes, dict, set)) or callable(got):
        return None, f"returned a {type(got).__name__} ({fmt(got)}), expected numbers"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            arr = np.array(got, dtype=float)
    except (TypeError, ValueError):
        return None, f"returned {fmt(got)}, which is not an array of numbers"
    if expected is None:  # only converting (to send it back from the kernel)
        return arr, ""
    want = np.shape(expected)
    if arr.shape != want:
        if arr.size == 1 and len(want) == 0:
            return None, (f"returned an array of shape {arr.shape}; expected a single number "
                          f"(use float(...) or index it)")
        return None, f"returned shape {arr.shape}, expected shape {want}"
    if not np.all(np.isfinite(arr)):
        return None, (f"returned {fmt(arr)}, which holds NaN or inf: a division by zero, "
                      f"or a loop that ran away?")
    return arr, ""


def close(a: FloatArray, b: object, task: Task) -> bool:
    """Whether ``a`` has the shape of ``b`` and equals it within the task's tolerances."""
    try:
        want = np.asarray(b, dtype=float)
        return a.shape == want.shape and bool(np.allclose(a, want, rtol=task.rtol,
                                                          atol=task.atol))
    except (TypeError, ValueError):
        return False


def largest_error(a: FloatArray, b: object, task: Task) -> str:
    """Where ``a`` is farthest from ``b`` (same shape), and the tolerance there.

    Examples
    --------
    >>> from lecture_lib.grading import get_task
    >>> largest_error(np.array([1.0, 2.5]), [1.0, 2.0], get_task("fk_2d"))
    'largest error: 0.5 at entry [1] (tolerance there 2.01e-07 = 1e-09 + 1e-07·|expected|)'
    """
    want = np.asarray(b, dtype=float)
    diff = np.abs(a - want)
    k = np.unravel_index(int(np.argmax(diff)), diff.shape) if diff.ndim else ()
    where = f" at entry [{', '.join(str(int(i)) for i in k)}]" if k else ""
    tol = task.atol + task.rtol * abs(float(want[k]))
    return (f"largest error: {float(diff[k]):.3g}{where} (tolerance there {tol:.3g} = "
            f"{task.atol:g} + {task.rtol:g}·|expected|)")


def history_hint(got: FloatArray, case: Case, task: Task, quantity: str) -> str | None:
    """Name the mistake in a loop's history (x_0, x_1, ...) or (Φ_0, Φ_1, ...).

    Looks for a missing start value, a wrong first step (``case.extra["step_mistakes"]``:
    hint -> what the wrong step gives for entry 1) and an off-by-one in the stopping rule.
    ``quantity`` is the error the loop tests, e.g. ``"|g - f(x)|"``.
    """
    exp = np.asarray(case.expected, dtype=float)
    if got.ndim != exp.ndim or got.shape[1:] != exp.shape[1:] or len(got) == 0:
        return None
    max_iter = case.inputs.get("max_iter")
    if len(exp) > 1 and close(got, exp[1:], task):
        return "your history leaves out the start value: begin the list with it, then append."
    if not close(got[0], exp[0], task):
        return "the history must start with the start value itself (entry 0), unchanged."
    if len(got) >= 2 and len(exp) >= 2 and not close(got[1], exp[1], task):
        for hint, value in case.extra.get("step_mistakes", {}).items():
            if close(got[1], value, task):
                return str(hint)
        return "already the first step differs from the lecture's step: check it on its own."
    n = min(len(got), len(exp))
    if not close(got[:n], exp[:n], task):
        k = next(i for i in range(n) if not close(got[i], exp[i], task))
        return (f"the first {k} entries match the lecture's loop, then entry {k} differs: "
                f"is every step computed at the current value, with its own slope or J?")
    capped = max_iter is not None and len(exp) - 1 == max_iter
    if len(got) == len(exp) + 1:
        if capped:
            return (f"off by one: your loop takes {len(got) - 1} steps, but at most "
                    f"max_iter = {max_iter} are allowed.")
        return (f"off by one: one step too many. Test {quantity} <= tol before each step "
                f"and stop as soon as it holds.")
    if len(got) == len(exp) - 1:
        if capped:
            return (f"off by one: your loop takes {len(got) - 1} steps; with max_iter = "
                    f"{max_iter} and {quantity} still above tol it must take {max_iter}.")
        return (f"off by one: your loop stops one step early. Keep stepping while "
                f"{quantity} > tol (stop only once {quantity} <= tol).")
    if len(got) > len(exp):
        return (f"your loop goes on after reaching the goal: stop as soon as "
                f"{quantity} <= tol.")
    return f"your loop stops before {quantity} <= tol (or before max_iter steps)."

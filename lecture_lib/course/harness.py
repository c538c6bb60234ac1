"""The autograder's side inside the kernel that ran a submission, and the judging outside it.

The autograder (:mod:`lecture_lib.course.grade`) executes the student's cells, then, in the
same kernel, one cell per task that calls :func:`run_tests` with the instructor's test code
for that task. In that code ``check(name, func, hidden=..., seed=...)`` only *calls* the
student's function on the cases and records what it returned
(:class:`~lecture_lib.grading.running.Outcome`); nothing is compared in the kernel.
:func:`run_tests` prints one line, :data:`MARKER` followed by JSON, which the grader reads
back and hands to :func:`judge_record` in its own process: there the cases are rebuilt from
the same seed and compared with the library, so code in the submission cannot change how it
is judged. Inside the kernel this module needs what ``check`` needs: numpy only.
"""

from __future__ import annotations

import contextlib
import io
import json
import time
from collections.abc import Callable
from typing import Any

from ..grading import CheckResult, get_task
from ..grading.feedback import judge, not_a_function
from ..grading.formatting import fmt
from ..grading.running import Outcome, run_cases
from ..grading.tasks import case_seed, make_cases

MARKER = "@@lecture_lib.grading@@"


def _timed_out(entry: dict[str, Any]) -> bool:
    return any(o["kind"] == "timeout" for r in entry["runs"] for o in r["outcomes"] or [])


def _recorder(entry: dict[str, Any]) -> Callable[..., None]:
    """A ``check`` that runs the cases and appends what the function returned to ``entry``."""
    def collect(task_name: str, f: object, *, hidden: bool = False, seed: int | None = None,
                quiet: bool = False) -> None:
        task = get_task(task_name)
        run: dict[str, Any] = {"task": task_name, "hidden": bool(hidden),
                               "seed": case_seed(task, hidden, seed), "outcomes": None,
                               "seconds": 0.0}
        entry["runs"].append(run)
        if f is None or not callable(f):
            run["not_callable"] = fmt(f)
            return
        if _timed_out(entry):  # an endless loop once is enough: do not wait for it again
            run["outcomes"] = [Outcome("timeout", text="skipped").to_json()]
            return
        start = time.perf_counter()
        cases = make_cases(task, bool(hidden), run["seed"])
        run["outcomes"] = [o.to_json() for o in run_cases(task, f, cases)]
        run["seconds"] = round(time.perf_counter() - start, 3)

    return collect


def run_tests(name: str, code: str, namespace: dict[str, Any]) -> dict[str, Any]:
    """Run one task's test code against the student's namespace; print and return the record.

    Parameters
    ----------
    name : str
        The task (and function) name.
    code : str
        The test cell's code, e.g. ``check("fk_2d", fk_2d)`` plus hidden checks.
    namespace : dict
        The student's ``globals()``.

    Returns
    -------
    dict
        ``{"task", "error", "runs": [{"task", "hidden", "seed", "outcomes", ...}, ...]}``.

    Examples
    --------
    >>> out = run_tests("fk_2d", 'check("fk_2d", fk_2d)', {})  # doctest: +ELLIPSIS
    @@lecture_lib.grading@@{"task": "fk_2d", "error": "`fk_2d` is not defined...
    >>> out["runs"]
    []
    """
    get_task(name)
    entry: dict[str, Any] = {"task": name, "error": "", "runs": []}
    func = namespace.get(name)
    if func is None and name not in namespace:
        entry["error"] = (f"`{name}` is not defined: the cell that defines it was deleted or "
                          f"renamed, or it failed before the `def` ran.")
    elif not callable(func):
        entry["error"] = f"`{name}` is not a function (it is {type(func).__name__})."
    else:
        ns = dict(namespace)
        ns["check"] = _recorder(entry)
        with contextlib.redirect_stdout(io.StringIO()):
            try:
                exec(compile(code, f"<tests of {name}>", "exec"), ns)
            except BaseException as exc:  # an interrupt, or a bug in the test code
                entry["error"] = f"the tests of `{name}` stopped: {type(exc).__name__}: {exc}"
    print(MARKER + json.dumps(entry))
    return entry


def judge_record(run: dict[str, Any]) -> CheckResult:
    """Judge one recorded check outside the kernel: rebuild its cases, compare, give feedback.

    Examples
    --------
    >>> run = {"task": "fk_2d", "hidden": False, "seed": 3, "seconds": 0.0,
    ...        "outcomes": [{"kind": "not_implemented", "text": ""}]}
    >>> judge_record(run).message.split(".")[0]
    '✗ fk_2d: not written yet'
    """
    task = get_task(run["task"])
    if run.get("outcomes") is None:
        return not_a_function(task, run.get("not_callable", "None"), run["hidden"])
    cases = make_cases(task, run["hidden"], run["seed"])
    outcomes = [Outcome.from_json(o) for o in run["outcomes"]]
    return judge(task, cases, outcomes, hidden=run["hidden"], seconds=run.get("seconds", 0.0))

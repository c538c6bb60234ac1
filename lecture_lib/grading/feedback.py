"""Judging the outcomes of a check: a :class:`CheckResult` with kind, specific feedback."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .compare import Opaque, as_answer, close, largest_error
from .formatting import fmt, show_inputs
from .running import Outcome
from .tasks import Case, Task

#: What is wrong with one case (the lines to show) and the hints that may explain it.
Verdict = tuple[list[str], list[str]]


@dataclass(frozen=True)
class CheckResult:
    """What one check found.

    Attributes
    ----------
    name : str
    passed : bool
        Every case gave the library's answer.
    n_passed, n_cases : int
    hidden : bool
        Whether this was a hidden check (the autograder's extra cases).
    message : str
        The feedback, as :func:`~lecture_lib.grading.check` prints it.
    seconds : float
    passes : tuple of bool
        Case by case, whether it passed (``n_cases`` entries; a case that did not run, after
        a timeout or ``NotImplementedError``, did not pass).
    """

    name: str
    passed: bool
    n_passed: int
    n_cases: int
    hidden: bool
    message: str
    seconds: float = 0.0
    passes: tuple[bool, ...] = ()

    def __repr__(self) -> str:
        return (f"CheckResult({self.name!r}{', hidden' if self.hidden else ''}: "
                f"{self.n_passed} of {self.n_cases} cases pass)")

    @property
    def fraction(self) -> float:
        """Share of the cases that passed, 0 when there were none."""
        return self.n_passed / self.n_cases if self.n_cases else 0.0

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-able data (seconds rounded to ms)."""
        return {"name": self.name, "passed": self.passed, "n_passed": self.n_passed,
                "n_cases": self.n_cases, "hidden": self.hidden, "message": self.message,
                "seconds": round(self.seconds, 3)}


def _head(task: Task, hidden: bool) -> str:
    return f"{task.name}{' (hidden cases)' if hidden else ''}"


def _verdict(task: Task, case: Case, got: object) -> Verdict | None:
    """``None`` if ``got`` is right, else (what is wrong, the hints that explain it).

    Right means ``task.accept`` finds nothing off, or (without it) equal to the library's
    answer within the task's tolerances. The hints are every known mistake that reproduces
    ``got`` (the task's own ``compare`` first); with none, a value mismatch falls back on
    the task's general hint.
    """
    arr, problem = as_answer(got, case.expected)
    off = None
    if arr is not None:
        off = task.accept(arr, case) if task.accept is not None else (
            None if close(arr, case.expected, task) else largest_error(arr, case.expected, task))
        if off is None:
            return None
    try:
        raw = arr
        if arr is None and got is not None and not isinstance(got, Opaque):
            raw = np.array(got, dtype=float)
    except (TypeError, ValueError):
        raw = None
    hints = []
    if raw is not None:
        if task.compare is not None:
            extra = task.compare(raw, case)
            if extra:
                hints.append(extra)
        hints += [text for text, value in case.mistakes.items() if close(raw, value, task)]
    if arr is None:
        return [problem], hints
    fallback = task.hint or "compare your formula with the lecture, term by term."
    lines = ([] if task.accept is not None else
             [f"expected: {fmt(case.expected)}", f"got:      {fmt(arr)}"])
    return [*lines, *str(off).splitlines()], hints or [fallback]


def _error_verdict(task: Task, case: Case, text: str) -> Verdict:
    hints = [hint for name, hint in task.error_hints.items()
             if text.startswith(f"raised {name}:")]
    if text.startswith("raised TypeError") and "argument" in text:
        hints = [f"the checks call {task.name}({', '.join(case.inputs)}): keep the "
                 f"parameters of the `def` line as they were given."]
    return [text], hints


def _failure_message(head: str, n_passed: int, n: int,
                     failures: list[tuple[Case, Verdict]]) -> str:
    """The first failed case, its inputs, what is wrong, and the hint that explains most."""
    case, (lines, hints) = failures[0]
    if hints:  # the hint that explains the most failed cases, of those that explain this one
        votes = [h for _, (_, hs) in failures for h in hs]
        lines = [*lines, f"hint: {max(hints, key=votes.count)}"]
    about = f" ({case.about})" if case.about else ""
    more = f" ({len(failures) - 1} more failed)" if len(failures) > 1 else ""
    body = "\n  ".join(lines)
    return (f"✗ {head}: {n_passed} of {n} cases pass. {case.label}{about} fails{more}:\n"
            f"  inputs:   {show_inputs(case)}\n  {body}")


def judge(task: Task, cases: Sequence[Case], outcomes: Sequence[Outcome], *,
          hidden: bool = False, timeout: float | None = None,
          seconds: float = 0.0) -> CheckResult:
    """Turn the outcomes of :func:`~.running.run_cases` into a :class:`CheckResult`."""
    timeout = task.timeout if timeout is None else timeout
    head = _head(task, hidden)
    n = len(cases)

    passes = [False] * n

    def result(passed: bool, n_passed: int, message: str) -> CheckResult:
        return CheckResult(task.name, passed, n_passed, n, hidden, message, seconds,
                           tuple(passes))

    n_passed, failures = 0, []
    for i, (case, outcome) in enumerate(zip(cases, outcomes, strict=False)):
        if outcome.kind == "not_implemented":
            return result(False, 0, (
                f"✗ {head}: not written yet. Replace `raise NotImplementedError()` "
                f"in `{task.name}` with your code, run that cell, then this one."))
        if outcome.kind == "timeout" and outcome.text == "skipped":
            return result(False, 0, f"✗ {head}: not run, since an earlier check of "
                                    f"`{task.name}` ran out of time.")
        if outcome.kind == "timeout":
            return result(False, n_passed, (
                f"✗ {head}: stopped after {timeout:g} s, on {case.label} of {n} "
                f"({show_inputs(case)}).\n  hint: is there a loop that never ends? "
                f"Check its stopping rule and that every pass changes something."))
        verdict = (_error_verdict(task, case, outcome.text) if outcome.kind == "error"
                   else _verdict(task, case, outcome.value))
        if verdict is None:
            n_passed += 1
            passes[i] = True
        else:
            failures.append((case, verdict))
    if len(outcomes) < n and not failures:  # only if the outcomes were cut short
        return result(False, n_passed, f"✗ {head}: only {len(outcomes)} of {n} cases ran.")
    if not failures:
        return result(True, n_passed, f"✓ {head}: all {n} cases pass. Well done!")
    return result(False, n_passed, _failure_message(head, n_passed, n, failures))


def not_a_function(task: Task, func: object, hidden: bool = False) -> CheckResult:
    """The result of a check given something that is not a function."""
    return CheckResult(task.name, False, 0, 0, hidden,
                       f"✗ {_head(task, hidden)}: expected a function, got {fmt(func)}. "
                       f"Run the cell that defines `{task.name}` first.")

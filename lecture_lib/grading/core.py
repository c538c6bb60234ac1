"""The machinery behind :func:`check`: cases, safe calls, comparisons, hints and timeouts.

A :class:`Task` is one function a student writes. Its ``make_cases(rng, hidden)`` builds
:class:`Case` objects: the inputs, the library's answer (``expected``) and what a few
typical mistakes would return (``mistakes``: hint -> value). :func:`evaluate` calls the
student's function on every case, never lets it crash the caller, and turns whatever
happens (an exception, a wrong shape, ``None``, NaN, a timeout, a value that matches a
known mistake) into a short, specific message.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import threading
import time
import traceback
import warnings
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

# --- cases and tasks ------------------------------------------------------------------------


class Named:
    """A callable with a readable formula, so feedback can say ``f(x) = sin(x)``.

    Examples
    --------
    >>> f = Named(lambda x: x**2, "x**2")
    >>> f(3.0), repr(f)
    (9.0, 'x**2')
    """

    def __init__(self, func: Callable, text: str):
        self.func, self.text = func, text

    def __call__(self, *args, **kwargs):
        return self.func(*args, **kwargs)

    def __repr__(self) -> str:
        return self.text


@dataclass(frozen=True)
class Case:
    """One input for a student's function and the library's answer.

    Attributes
    ----------
    label : str
        How feedback names the case, e.g. ``"fixed case 2"`` or ``"random case 4"``.
    inputs : dict
        Argument name -> value, passed positionally in this order.
    expected : array_like
        The library's answer.
    mistakes : dict
        Hint -> the value a typical mistake returns (compared like ``expected``).
    about : str
        What the case is (``"the lecture's example"``), shown with the inputs.
    shown : str
        How to print the inputs when ``repr`` of them would be unreadable (a chain).
    extra : dict
        Anything a task's own ``compare`` needs (e.g. what one wrong step gives).
    """

    label: str
    inputs: dict
    expected: Any
    mistakes: dict = field(default_factory=dict)
    about: str = ""
    shown: str = ""
    extra: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Task:
    """One function a student writes, with its cases, weight and timeout.

    Attributes
    ----------
    name : str
        The function's name, also the task's name in ``check(name, func)``.
    exercise : str
        The exercise it belongs to, e.g. ``"03_arm_2d"``.
    title : str
        One line: what the function computes.
    weight : float
        Points for the task in the autograder.
    timeout : float
        Seconds allowed for all cases of one check together.
    make_cases : callable
        ``make_cases(rng, hidden) -> list[Case]``; hidden checks draw more random cases.
    rtol, atol : float
        Tolerances for ``np.allclose(got, expected)``.
    hint : str
        Said when a value is wrong and matches no known mistake.
    compare : callable, optional
        ``compare(got_array, case) -> str | None``: a task-specific message for a wrong
        answer (e.g. an off-by-one in a loop), tried before the known mistakes.
    returns : str
        The contract's return type, for messages (``"an ndarray of shape (2,)"``).
    """

    name: str
    exercise: str
    title: str
    weight: float
    timeout: float
    make_cases: Callable
    rtol: float = 1e-7
    atol: float = 1e-9
    hint: str = ""
    compare: Callable | None = None
    returns: str = "an ndarray"


def default_seed(name: str) -> int:
    """A fixed seed per task, so visible random cases are the same on every run.

    Examples
    --------
    >>> default_seed("fk_2d") == default_seed("fk_2d")
    True
    """
    return zlib.crc32(name.encode()) % 100_000


# --- results --------------------------------------------------------------------------------


@dataclass(frozen=True)
class CheckResult:
    """What one :func:`evaluate` found.

    Attributes
    ----------
    name : str
    passed : bool
        Every case gave the library's answer.
    n_passed, n_cases : int
    hidden : bool
        Whether this was a hidden check (the autograder's extra cases).
    message : str
        The feedback, as :func:`check` prints it.
    seconds : float
    """

    name: str
    passed: bool
    n_passed: int
    n_cases: int
    hidden: bool
    message: str
    seconds: float = 0.0

    @property
    def fraction(self) -> float:
        """Share of the cases that passed, 0 when there were none."""
        return self.n_passed / self.n_cases if self.n_cases else 0.0

    def to_dict(self) -> dict:
        return {"name": self.name, "passed": self.passed, "n_passed": self.n_passed,
                "n_cases": self.n_cases, "hidden": self.hidden, "message": self.message,
                "seconds": round(self.seconds, 3)}


_RECORDERS: list[list] = []


@contextlib.contextmanager
def recording():
    """Collect every :class:`CheckResult` that :func:`check` produces inside the block.

    Examples
    --------
    >>> with recording() as results:
    ...     _ = check("forward_difference", lambda f, x, h: (f(x + h) - f(x)) / h, quiet=True)
    >>> results[0].passed
    True
    """
    results: list = []
    _RECORDERS.append(results)
    try:
        yield results
    finally:
        _RECORDERS.remove(results)


# --- timeouts -------------------------------------------------------------------------------


class CheckTimeout(BaseException):
    """Raised inside the student's code when a check runs out of time.

    A BaseException, so that a student's ``except Exception`` does not swallow it.
    """


@contextlib.contextmanager
def time_limit(seconds: float):
    """Interrupt the block after ``seconds`` with :class:`CheckTimeout` (main thread, POSIX).

    Elsewhere (Windows, a worker thread) the block runs without a limit; the autograder
    still cuts it off with its per-cell timeout.
    """
    usable = (hasattr(signal, "setitimer") and seconds and seconds > 0
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def on_alarm(signum, frame):
        raise CheckTimeout(f"took longer than {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


# --- formatting -----------------------------------------------------------------------------


def fmt(value, width: int = 72) -> str:
    """A short, deterministic text for a value: arrays at 4 decimals, long ones cut.

    Examples
    --------
    >>> fmt(np.array([1.0, 2.5]))
    '[1.0000, 2.5000]'
    >>> fmt(None)
    'None'
    """
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        value = float(value)
    if isinstance(value, np.ndarray) or (isinstance(value, (list, tuple)) and value
                                         and all(isinstance(v, (int, float, np.number))
                                                 for v in value)):
        try:
            arr = np.asarray(value, dtype=float) + 0.0  # no "-0.0000"
            text = np.array2string(arr, precision=4, suppress_small=True, separator=", ",
                                   max_line_width=width, threshold=24, floatmode="fixed")
            text = " ".join(text.split())
        except (TypeError, ValueError):
            text = repr(value)
    elif isinstance(value, (float, np.floating)):
        text = f"{float(value):.10g}"
    else:
        text = repr(value)
    return text if len(text) <= 3 * width else text[: 3 * width - 3] + "..."


def _show_inputs(case: Case) -> str:
    if case.shown:
        return case.shown
    return ", ".join(f"{k}(x) = {v.text}" if isinstance(v, Named) else f"{k} = {fmt(v)}"
                     for k, v in case.inputs.items())


def _student_line(exc: BaseException) -> str:
    """Where in the student's code the exception came from, as ``line N: code``."""
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    frames = [f for f in traceback.extract_tb(exc.__traceback__)
              if not os.path.abspath(f.filename).startswith(here)
              and "site-packages" not in f.filename and "numpy" not in f.filename]
    if not frames:
        return ""
    f = frames[-1]
    code = f" -> {f.line.strip()}" if f.line else ""
    return f" (in {f.name}, line {f.lineno}{code})"


# --- comparing one answer -------------------------------------------------------------------


def as_answer(got, expected):
    """Turn whatever the student returned into a float array, or explain why it cannot be.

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


def close(a, b, task: Task) -> bool:
    try:
        b = np.asarray(b, dtype=float)
        return a.shape == b.shape and bool(np.allclose(a, b, rtol=task.rtol, atol=task.atol))
    except (TypeError, ValueError):
        return False


def history_hint(got: np.ndarray, case: Case, task: Task, quantity: str) -> str | None:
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
                return hint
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


# --- evaluating a function ------------------------------------------------------------------


def _copy(value):
    if isinstance(value, np.ndarray):
        return value.copy()
    if isinstance(value, list):
        return [_copy(v) for v in value]
    return value


def _call(func, case: Case):
    """Call the student's function on copies of the inputs, quietly.

    Returns ``(value, None)`` or ``(None, exception)``; :class:`CheckTimeout` propagates.
    """
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out), \
                warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            return func(*[_copy(v) for v in case.inputs.values()]), None
    except CheckTimeout:
        raise
    except (Exception, SystemExit) as exc:  # a KeyboardInterrupt stops the whole check
        return None, exc


def _judge(task: Task, case: Case, got) -> tuple[list[str], list[str]] | None:
    """``None`` if ``got`` is right, else (what is wrong, the hints that explain it).

    The hints are every known mistake that reproduces ``got`` (the task's own ``compare``
    first); with none, a value mismatch falls back on the task's general hint.
    """
    arr, problem = as_answer(got, case.expected)
    if arr is not None and close(arr, case.expected, task):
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
    return [f"expected: {fmt(case.expected)}", f"got:      {fmt(arr)}"], hints or [fallback]


@dataclass(frozen=True)
class Outcome:
    """What one call of the student's function did, in a form that survives JSON.

    ``kind`` is ``"value"`` (``value`` holds what it returned), ``"error"`` (``text`` says
    what it raised), ``"not_implemented"`` or ``"timeout"`` (the last two end the run).
    """

    kind: str
    value: Any = None
    text: str = ""

    def to_json(self) -> dict:
        """A JSON-able dict; the value as a float array where it is one, else described."""
        if self.kind != "value":
            return {"kind": self.kind, "text": self.text}
        return {"kind": "value", "value": encode(self.value)}

    @classmethod
    def from_json(cls, data: dict) -> Outcome:
        if data["kind"] != "value":
            return cls(data["kind"], text=data.get("text", ""))
        return cls("value", decode(data["value"]))


class Opaque:
    """Stands in for a returned value that is not numbers (or too big to send back)."""

    def __init__(self, problem: str):
        self.problem = problem


MAX_SENT = 10_000  # entries of a returned array sent back from the kernel


def encode(value) -> dict:
    """A student's return value as JSON: ``None``, a nested list of floats, or a description.

    Examples
    --------
    >>> encode(None), encode([1, 2]), encode("J")["other"][:18]
    ({'none': True}, {'array': [1.0, 2.0]}, "returned a str ('J")
    """
    if value is None:
        return {"none": True}
    arr, problem = as_answer(value, None)
    if arr is None:
        return {"other": problem}
    if arr.size > MAX_SENT:
        return {"other": f"returned an array of shape {arr.shape}, far too big"}
    return {"array": arr.tolist()}


def decode(data: dict):
    if data.get("none"):
        return None
    if "other" in data:
        return Opaque(data["other"])
    return np.array(data["array"], dtype=float)


def case_seed(task: Task, hidden: bool = False, seed: int | None = None) -> int:
    """The seed of a check's random cases: ``seed``, else fixed per task and case set."""
    return default_seed(task.name) + (1 if hidden else 0) if seed is None else int(seed)


def run_cases(task: Task, func, cases, timeout: float | None = None) -> list[Outcome]:
    """Call ``func`` on every case, within ``timeout`` seconds for all; never raises for it."""
    outcomes = []
    try:
        with time_limit(task.timeout if timeout is None else timeout):
            for case in cases:
                got, exc = _call(func, case)
                if exc is None:
                    outcomes.append(Outcome("value", got))
                elif isinstance(exc, NotImplementedError):
                    outcomes.append(Outcome("not_implemented"))
                    break
                else:
                    outcomes.append(Outcome(
                        "error", text=f"raised {type(exc).__name__}: {exc}{_student_line(exc)}"))
    except CheckTimeout:
        outcomes.append(Outcome("timeout"))
    return outcomes


def judge(task: Task, cases, outcomes, *, hidden: bool = False, timeout: float | None = None,
          seconds: float = 0.0) -> CheckResult:
    """Turn the outcomes of :func:`run_cases` into a :class:`CheckResult` with feedback."""
    timeout = task.timeout if timeout is None else timeout
    head = f"{task.name}{' (hidden cases)' if hidden else ''}"
    n = len(cases)

    def result(passed, n_passed, message):
        return CheckResult(task.name, passed, n_passed, n, hidden, message, seconds)

    n_passed, failures = 0, []
    for case, outcome in zip(cases, outcomes, strict=False):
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
                f"({_show_inputs(case)}).\n  hint: is there a loop that never ends? "
                f"Check its stopping rule and that every pass changes something."))
        if outcome.kind == "error":
            hints = []
            if outcome.text.startswith("raised TypeError") and "argument" in outcome.text:
                hints = [f"the checks call {task.name}({', '.join(case.inputs)}): keep the "
                         f"parameters of the `def` line as they were given."]
            failures.append((case, ([outcome.text], hints)))
            continue
        verdict = _judge(task, case, outcome.value)
        if verdict is None:
            n_passed += 1
        else:
            failures.append((case, verdict))
    if len(outcomes) < n and not failures:  # only if the outcomes were cut short
        return result(False, n_passed, f"✗ {head}: only {len(outcomes)} of {n} cases ran.")
    if not failures:
        return result(True, n_passed, f"✓ {head}: all {n} cases pass. Well done!")
    case, (lines, hints) = failures[0]
    if hints:  # the hint that explains the most failed cases, of those that explain this one
        votes = [h for _, (_, hs) in failures for h in hs]
        lines = [*lines, f"hint: {max(hints, key=votes.count)}"]
    about = f" ({case.about})" if case.about else ""
    more = f" ({len(failures) - 1} more failed)" if len(failures) > 1 else ""
    body = "\n  ".join(lines)
    return result(False, n_passed, (
        f"✗ {head}: {n_passed} of {n} cases pass. {case.label}{about} fails{more}:\n"
        f"  inputs:   {_show_inputs(case)}\n  {body}"))


def not_a_function(task: Task, func, hidden: bool = False) -> CheckResult:
    head = f"{task.name}{' (hidden cases)' if hidden else ''}"
    return CheckResult(task.name, False, 0, 0, hidden,
                       f"✗ {head}: expected a function, got {fmt(func)}. "
                       f"Run the cell that defines `{task.name}` first.")


def evaluate(task: Task, func, *, hidden: bool = False, seed: int | None = None,
             timeout: float | None = None) -> CheckResult:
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
    cases = task.make_cases(np.random.default_rng(case_seed(task, hidden, seed)), hidden)
    outcomes = run_cases(task, func, cases, timeout)
    return judge(task, cases, outcomes, hidden=hidden, timeout=timeout,
                 seconds=time.perf_counter() - start)


# --- the registry and check() ---------------------------------------------------------------

TASKS: dict[str, Task] = {}


def register(task: Task) -> Task:
    if task.name in TASKS:
        raise ValueError(f"task {task.name!r} is registered twice")
    TASKS[task.name] = task
    return task


def get_task(name: str) -> Task:
    """The :class:`Task` called ``name``, or a KeyError listing the known ones."""
    try:
        return TASKS[name]
    except KeyError:
        known = ", ".join(sorted(TASKS))
        raise KeyError(f"no task called {name!r}; the tasks are: {known}") from None


def check(name: str, func, *, hidden: bool = False, seed: int | None = None,
          quiet: bool = False) -> CheckResult | None:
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
    task = get_task(name)
    res = evaluate(task, func, hidden=hidden, seed=seed)
    for results in _RECORDERS:
        results.append(res)
    if os.environ.get("LECTURE_LIB_CHECK_RAISES") == "1" and not res.passed:
        raise AssertionError(res.message)
    if quiet:
        return res
    print(res.message)
    return None

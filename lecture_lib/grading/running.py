"""Running a student's function on a task's cases: on copies, quietly, within a time limit.

What each call did becomes an :class:`Outcome`, which survives JSON, so the autograder can
run the calls in the student's kernel and judge them in its own process.
"""

from __future__ import annotations

import contextlib
import io
import signal
import threading
import traceback
import warnings
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from types import FrameType
from typing import Any

import numpy as np

from .compare import Opaque, as_answer
from .tasks import Case, Task

#: Entries of a returned array sent back from the kernel.
MAX_SENT = 10_000
#: Modules whose frames are never the student's line.
_NOT_THE_STUDENT = ("lecture_lib", "numpy")


class CheckTimeout(BaseException):
    """Raised inside the student's code when a check runs out of time.

    A BaseException, so that a student's ``except Exception`` does not swallow it.
    """


@contextlib.contextmanager
def time_limit(seconds: float) -> Iterator[None]:
    """Interrupt the block after ``seconds`` with :class:`CheckTimeout` (main thread, POSIX).

    Elsewhere (Windows, a worker thread) the block runs without a limit; the autograder
    still cuts it off with its per-cell timeout.
    """
    usable = (hasattr(signal, "setitimer") and seconds and seconds > 0
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def on_alarm(signum: int, frame: FrameType | None) -> None:
        raise CheckTimeout(f"took longer than {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def student_line(exc: BaseException) -> str:
    """Where in the student's code the exception came from, as ``(in f, line N -> code)``.

    The last frame of the traceback that belongs to no installed package and to neither
    lecture_lib nor numpy (told apart by module name, so it holds wherever they are installed).
    """
    frames = [summary for (frame, _), summary in zip(traceback.walk_tb(exc.__traceback__),
                                                      traceback.extract_tb(exc.__traceback__),
                                                      strict=True)
              if str(frame.f_globals.get("__name__", "")).split(".")[0] not in _NOT_THE_STUDENT
              and "site-packages" not in summary.filename]
    if not frames:
        return ""
    f = frames[-1]
    code = f" -> {f.line.strip()}" if f.line else ""
    return f" (in {f.name}, line {f.lineno}{code})"


def _copy(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.copy()
    if isinstance(value, list):
        return [_copy(v) for v in value]
    return value


def _call(func: Callable[..., Any], case: Case) -> tuple[Any, BaseException | None]:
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


def encode(value: object) -> dict[str, Any]:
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


def decode(data: dict[str, Any]) -> object:
    """The value :func:`encode` describes: ``None``, a float array, or an :class:`Opaque`."""
    if data.get("none"):
        return None
    if "other" in data:
        return Opaque(data["other"])
    return np.array(data["array"], dtype=float)


@dataclass(frozen=True)
class Outcome:
    """What one call of the student's function did, in a form that survives JSON.

    ``kind`` is ``"value"`` (``value`` holds what it returned), ``"error"`` (``text`` says
    what it raised), ``"not_implemented"`` or ``"timeout"`` (the last two end the run).
    """

    kind: str
    value: Any = None
    text: str = ""

    def to_json(self) -> dict[str, Any]:
        """A JSON-able dict; the value as a float array where it is one, else described."""
        if self.kind != "value":
            return {"kind": self.kind, "text": self.text}
        return {"kind": "value", "value": encode(self.value)}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Outcome:
        """The outcome :meth:`to_json` wrote."""
        if data["kind"] != "value":
            return cls(data["kind"], text=data.get("text", ""))
        return cls("value", decode(data["value"]))


def run_cases(task: Task, func: Callable[..., Any], cases: Iterable[Case],
              timeout: float | None = None) -> list[Outcome]:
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
                        "error", text=f"raised {type(exc).__name__}: {exc}{student_line(exc)}"))
    except CheckTimeout:
        outcomes.append(Outcome("timeout"))
    return outcomes

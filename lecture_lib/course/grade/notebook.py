"""Grading one submission: read it, run its cells in an isolated kernel, ask that kernel for
what the student's functions return on the grader's inputs, judge here, score.

Nothing the kernel says is believed beyond "this is what the function returned for the
inputs of this request": the cases, their expected values and the hidden seeds stay in the
grader's process (the hidden cases come from a secret drawn when the grader starts), the
kernel never runs instructor code, and every reply is checked against the request it
answers (:mod:`.session`).
"""

from __future__ import annotations

import base64
import hashlib
import os
import pickle
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import nbformat
import numpy as np

from ...grading import EXERCISES, Named, Task, get_task
from ...grading.compare import Opaque
from ...grading.feedback import CheckResult, judge
from ...grading.running import MAX_SENT, Outcome
from ...grading.tasks import Case, case_seed
from ..references import flagged_calls, suspicious_names
from .report import Result, rejected, result, score_entries
from .session import Kernel, Library, Limits, Reply, kernel_uid
from .sources import Run, checks_of, identity

#: Largest submission read (bytes).
MAX_NOTEBOOK = 20 * 1024 * 1024
#: How often a kernel is started again after a cell or a check killed it.
MAX_RESTARTS = 3
#: Longest text from the kernel kept in a report.
MAX_TEXT = 400


class UnreadableSubmission(ValueError):
    """The submitted file is not a Jupyter notebook; the message says what to do."""


def read_submission(path: Path) -> Any:
    """The submitted notebook, or :class:`UnreadableSubmission` explaining how to fix it."""
    try:
        if path.stat().st_size > MAX_NOTEBOOK:
            raise ValueError(f"it is larger than {MAX_NOTEBOOK // 2**20} MB")
        with open(path, encoding="utf-8") as fh:
            nb = nbformat.read(fh, as_version=4)
        nb.cells  # noqa: B018 (a JSON file that is not a notebook fails here)
    except Exception as exc:
        raise UnreadableSubmission(
            f"This file could not be read as a Jupyter notebook ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0][:200] if str(exc) else ''}). Open it in Jupyter, "
            f"save it (File > Save Notebook) and submit the .ipynb file again.") from exc
    return nb


def _cut(text: object) -> str:
    text = str(text)
    return text if len(text) <= MAX_TEXT else text[: MAX_TEXT - 3] + "..."


def first_line(source: str) -> str:
    """The first line of a cell that is not blank, at most 60 characters."""
    return next((ln.strip() for ln in source.splitlines() if ln.strip()), "")[:60]


@dataclass
class Context:
    """What every submission of one grader run shares: read once, before any kernel runs."""

    codes: Mapping[str, Mapping[str, str]]  # exercise -> task -> test cell text
    library: Library
    workroot: Path
    cell_timeout: float = 30.0
    submission_timeout: float = 600.0
    limits: Limits = field(default_factory=Limits)
    #: ``False``: no uid, namespaces or jail, what a grader that is not root may get at worst
    sandbox: bool = True
    #: ``None``: the sources' seeds as written (``--hidden-seeds as-written``)
    secret: bytes | None = field(default_factory=lambda: os.urandom(16))

    def hidden_seed(self, task: str, seed: int | None) -> int:
        """The seed of a hidden check: the source's seed mixed with this run's secret (or,
        without a secret, the source's seed, as nbgrader and otter-grader use it)."""
        if self.secret is None:
            return case_seed(get_task(task), True, seed)
        digest = hashlib.sha256(self.secret + f"{task}:{seed}".encode()).digest()
        return int.from_bytes(digest[:4], "little")


def encode_input(value: Any) -> Any:
    """One input of a case as JSON the kernel turns back into the same value."""
    if isinstance(value, np.ndarray):
        return {"array": value.tolist(), "dtype": str(value.dtype)}
    if isinstance(value, Named):
        return {"named": value.text}
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, list):
        return [encode_input(v) for v in value]
    if isinstance(value, tuple):
        return {"tuple": [encode_input(v) for v in value]}
    return {"object": base64.b64encode(pickle.dumps(value)).decode()}


def _value(data: Any) -> object:
    """What the kernel says a function returned: ``None``, a float array or an Opaque."""
    if not isinstance(data, dict):
        return Opaque("sent back something the grader cannot read")
    if data.get("none") is True:
        return None
    if "other" in data:
        return Opaque(_cut(data["other"]))
    try:
        arr = np.array(data["array"], dtype=float)
    except (KeyError, TypeError, ValueError):
        return Opaque("returned something that is not an array of numbers")
    if arr.size > MAX_SENT:
        return Opaque(f"returned an array of shape {arr.shape}, far too big")
    return arr


def outcomes_of(reply: Mapping[str, Any], n_cases: int) -> list[Outcome]:
    """The kernel's outcomes, read defensively: at most one per case sent."""
    raw = reply.get("outcomes")
    found: list[Outcome] = []
    for item in raw[:n_cases] if isinstance(raw, list) else []:
        kind = item.get("kind") if isinstance(item, dict) else None
        if kind == "value":
            found.append(Outcome("value", _value(item.get("value"))))
        elif kind == "error":
            found.append(Outcome("error", text=_cut(item.get("text", "raised an error"))))
        elif kind in ("not_implemented", "timeout"):
            found.append(Outcome(str(kind)))
        else:
            found.append(Outcome("error", text="the kernel sent a malformed outcome"))
    return found


class StudentRun:
    """The submission's cells in a kernel, started again (skipping the culprit) when a cell
    kills it or runs past its time limit."""

    def __init__(self, ctx: Context, exercise: str, sources: Sequence[str],
                 numbers: Sequence[int], deadline: float) -> None:
        self.ctx, self.exercise, self.deadline = ctx, exercise, deadline
        self.sources, self.numbers = list(sources), list(numbers)
        self.errors: dict[int, str] = {}  # cell index -> what went wrong
        self.skipped: dict[int, str] = {}  # cell index -> why it is left out
        self.kernel: Kernel | None = None
        self.starts = 0
        self.failure = ""
        self.not_enforced: list[str] = []

    def _start(self) -> bool:
        if self.starts > MAX_RESTARTS:
            self.failure = f"The kernel died {self.starts} times; grading stopped."
            return False
        self.starts += 1
        kernel = Kernel(self.exercise, self.ctx.library, self.ctx.workroot, self.ctx.limits,
                        kernel_uid() if self.ctx.sandbox else None, self.ctx.sandbox)
        if kernel.ready.status != "ok":
            kernel.kill()
            self.failure = "The grading kernel did not start."
            return False
        self.not_enforced = [str(m) for m in kernel.ready.data.get("missing", [])]
        self.kernel = kernel
        return True

    def late(self) -> bool:
        if time.monotonic() > self.deadline:
            self.failure = (f"Grading was stopped after {self.ctx.submission_timeout:g} s "
                            f"(the limit for one submission).")
            return True
        return False

    def run(self) -> bool:
        """Start a kernel and run every cell not skipped; ``False`` if grading must stop."""
        if self.kernel is not None:
            self.kernel.kill()
        if not self._start():
            return False
        index = 0
        while index < len(self.sources):
            if index in self.skipped:
                index += 1
                continue
            if self.late():
                return False
            assert self.kernel is not None
            reply = self.kernel.ask("cell", self.ctx.cell_timeout, interrupt=True,
                                    source=self.sources[index], number=self.numbers[index])
            if reply.status == "ok" and reply.data.get("ok") is False:
                self.errors.setdefault(index, self._describe(reply.data))
            elif reply.status == "interrupted":
                self.errors.setdefault(index, self._stopped())
            elif reply.status != "ok":
                self.skipped[index] = "dead" if reply.status in ("dead", "flood") else "timeout"
                if self.skipped[index] == "timeout":
                    self.errors.setdefault(index, self._stopped())
                if not self._start():
                    return False
                index = 0
                continue
            index += 1
        return True

    def _stopped(self) -> str:
        return f"was stopped after {self.ctx.cell_timeout:g} s (an endless loop?)"

    @staticmethod
    def _describe(data: Mapping[str, Any]) -> str:
        ename, evalue = _cut(data.get("ename", "")), _cut(data.get("evalue", ""))
        if ename in ("KeyboardInterrupt",):
            return "was interrupted"
        return f"raised {ename}: {evalue}".strip()

    def call(self, task: Task, cases: Sequence[Case]) -> Reply:
        """Ask for the student's function on ``cases``' inputs; a fresh kernel if needed."""
        if (self.kernel is None or not self.kernel.alive) and not self.run():
            return Reply("dead")
        assert self.kernel is not None
        inputs = [[encode_input(v) for v in case.inputs.values()] for case in cases]
        return self.kernel.ask("call", task.timeout + 3.0, task=task.name, inputs=inputs,
                               seconds=task.timeout)

    def close(self) -> None:
        if self.kernel is not None:
            self.kernel.kill()

    def notes(self) -> list[str]:
        """The cells that failed, in the submission's numbering."""
        lines = []
        for index in sorted(set(self.errors) | set(self.skipped)):
            head = f"Cell {self.numbers[index]} ({first_line(self.sources[index])})"
            if self.skipped.get(index) == "dead":
                lines.append(f"{head} stopped the kernel (os._exit, a crash or too much "
                             f"memory?); it was skipped and the notebook run again.")
            else:
                lines.append(f"{head} {self.errors[index]}")
        return lines


def _flagged_result(task: Task, run: Run, n_cases: int, names: Sequence[str]) -> CheckResult:
    listed = ", ".join(f"`{n}`" for n in names)
    tag = " (hidden cases)" if run.hidden else ""
    return CheckResult(task.name, False, 0, n_cases, run.hidden, (
        f"✗ {task.name}{tag}: 0 points, because `{task.name}` uses {listed} from lecture_lib, "
        f"the library's own answer to this task. Write it yourself (while grading, those "
        f"functions are not available and raise an error)."))


def check_task(session: StudentRun, ctx: Context, task: Task, runs: Sequence[Run],
               sources: Sequence[str]) -> tuple[dict[str, Any], str]:
    """Every check of one task, judged here: its entry for the report, and a kernel note."""
    entry: dict[str, Any] = {"task": task.name, "error": "", "results": []}
    flagged = flagged_calls(task.name, sources)
    stopped = ""
    for run in runs:
        seed = ctx.hidden_seed(task.name, run.seed) if run.hidden else case_seed(task, False,
                                                                                  run.seed)
        cases = task.make_cases(np.random.default_rng(seed), run.hidden)
        if flagged:
            entry["results"].append(_flagged_result(task, run, len(cases), flagged).to_dict())
            continue
        if stopped:
            break
        if any(r.get("timed_out") for r in entry["results"]):
            skipped = [Outcome("timeout", text="skipped")]
            entry["results"].append(judge(task, cases, skipped, hidden=run.hidden).to_dict())
            continue
        start = time.perf_counter()
        reply = session.call(task, cases)
        seconds = time.perf_counter() - start
        if reply.status == "timeout":
            outcomes = [Outcome("timeout")]
        elif reply.status != "ok":
            stopped = (f"checking `{task.name}` stopped the kernel (os._exit, a crash or too "
                       f"much memory?).")
            break
        elif reply.data.get("undefined"):
            entry["error"] = (f"`{task.name}` is not defined: the cell that defines it was "
                              f"deleted or renamed, or it failed before the `def` ran.")
            break
        elif "not_callable" in reply.data:
            entry["error"] = (f"`{task.name}` is not a function (it is "
                              f"{_cut(reply.data['not_callable'])[:40]}).")
            break
        else:
            outcomes = outcomes_of(reply.data, len(cases))
        res = judge(task, cases, outcomes, hidden=run.hidden, seconds=seconds).to_dict()
        res["timed_out"] = any(o.kind == "timeout" for o in outcomes)
        entry["results"].append(res)
    return entry, stopped


def explain_undefined(entries: dict[str, Any], tasks: Sequence[Task],
                      errors: Sequence[tuple[int, str, str]]) -> None:
    """Say why a function is not defined when the cell with its ``def`` raised."""
    for task in tasks:
        entry = entries.get(task.name)
        if entry and entry["error"].startswith(f"`{task.name}` is not defined"):
            where = [f"cell {n} {msg}" for n, first, msg in errors
                     if first.startswith(f"def {task.name}(")]
            if where:
                entry["error"] = (f"`{task.name}` is not defined, because {'; '.join(where)}. "
                                  f"Fix that cell and run it again.")


def grade_notebook(path: Path | str, ctx: Context, exercise: str | None = None) -> Result:
    """Grade one submission in a fresh, isolated kernel; the result in Gradescope's format.

    Parameters
    ----------
    path : path
        The submitted ``.ipynb``.
    ctx : Context
        The instructor's tests, the library's copy, the limits and this run's secret.
    exercise : str, optional
        The instructor's choice of exercise (``--exercise``): it wins over the notebook's
        metadata and file name.
    """
    start = time.perf_counter()
    path = Path(path)
    try:
        nb = read_submission(path)
    except UnreadableSubmission as exc:
        return rejected(path, exercise or identity(path, None, None)[0], str(exc), ctx.codes,
                        time.perf_counter() - start)
    exercise, who = identity(path, nb, exercise)
    if exercise is None or exercise not in EXERCISES:
        return rejected(path, None, who or (
            f"Could not tell which exercise {path.name} is: its metadata has no "
            f"lecture_lib.exercise and its name contains none of {', '.join(EXERCISES)}. "
            f"Rename the file (e.g. 03_arm_2d.ipynb) and submit again."), ctx.codes,
            time.perf_counter() - start)

    tasks, codes = EXERCISES[exercise], ctx.codes[exercise]
    sources, numbers = [], []
    for number, cell in enumerate(nb.cells, start=1):
        if cell.get("cell_type") == "code":
            sources.append(str(cell.get("source", "")))
            numbers.append(number)
    session = StudentRun(ctx, exercise, sources, numbers,
                         time.monotonic() + ctx.submission_timeout)
    entries: dict[str, Any] = {}
    notes: dict[str, str] = {}
    try:
        if session.run():
            for task in tasks:
                if session.late():
                    break
                entries[task.name], stopped = check_task(
                    session, ctx, task, checks_of(task.name, codes[task.name]), sources)
                if stopped:
                    notes[task.name] = stopped
    finally:
        session.close()
    cell_notes = session.notes()
    errors = [(session.numbers[i], first_line(session.sources[i]), msg)
              for i, msg in sorted(session.errors.items())]
    explain_undefined(entries, tasks, errors)
    for entry in entries.values():
        for r in entry["results"]:
            r.pop("timed_out", None)
    tests = score_entries(exercise, codes, entries, notes)
    seconds = time.perf_counter() - start
    lines = [f"{exercise}: {sum(t['score'] for t in tests):g} / "
             f"{sum(t['max_score'] for t in tests):g} points, graded in {seconds:.1f} s."]
    lines += cell_notes
    if who:
        lines.append(who)
    if session.failure:
        lines.append(session.failure)
    odd = suspicious_names(sources)
    if odd:
        lines.append("For the instructor: this notebook uses " + ", ".join(odd) + ".")
    graded = result(path, exercise, tests, "\n".join(lines), "graded", seconds)
    graded["extra_data"]["not_enforced"] = session.not_enforced
    return graded



def describe_platform(sandbox: bool = True) -> str:
    """One line on what isolation this platform and user allow."""
    if not sandbox:
        return "--no-sandbox: kernels run as this user, without namespaces or jail"
    if not sys.platform.startswith("linux"):
        return ("not Linux: no namespaces, no /proc sweep, no subreaper; kernels run as this "
                "user with rlimits only")
    if os.geteuid() == 0:
        return "root: each kernel drops to its own uid, in its own namespaces and jail"
    return "not root: kernels run as this user (see the README's threat model)"

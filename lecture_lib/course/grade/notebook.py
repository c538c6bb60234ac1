"""Grading one submission: read it, run it with the tests in a kernel, judge, score."""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import nbformat

from ...grading import EXERCISES, Task
from ..harness import MARKER, judge_record
from .kernel import KernelRun, cell_errors, first_line, run_cells
from .report import Result, rejected, result, score_entries
from .sources import identify, load_tests


class UnreadableSubmission(ValueError):
    """The submitted file is not a Jupyter notebook; the message says what to do."""


def read_submission(path: Path) -> Any:
    """The submitted notebook, or :class:`UnreadableSubmission` explaining how to fix it."""
    try:
        with open(path, encoding="utf-8") as fh:
            nb = nbformat.read(fh, as_version=4)
        nb.cells  # noqa: B018 (a JSON file that is not a notebook fails here)
    except Exception as exc:
        raise UnreadableSubmission(
            f"This file could not be read as a Jupyter notebook ({type(exc).__name__}: "
            f"{str(exc).splitlines()[0] if str(exc) else ''}). Open it in Jupyter, save "
            f"it (File > Save Notebook) and submit the .ipynb file again.") from exc
    return nb


@dataclass(frozen=True)
class Cells:
    """The cells the grader runs: the student's code cells, then one test cell per task."""

    sources: list[str]
    timeouts: list[float]
    numbers: list[int]  # each student cell's number in the submission, counting from 1

    @property
    def n_student(self) -> int:
        return len(self.numbers)


def build_cells(nb: Any, tasks: Sequence[Task], codes: dict[str, str],
                cell_timeout: float) -> Cells:
    """The student's code cells (``cell_timeout`` each), then a harness cell per task."""
    sources, numbers = [], []
    for number, cell in enumerate(nb.cells, start=1):
        if cell.get("cell_type") == "code":
            sources.append(str(cell.get("source", "")))
            numbers.append(number)
    timeouts = [cell_timeout] * len(sources) + [2 * t.timeout + 10 for t in tasks]
    sources += [f"import lecture_lib.course.harness as _lecture_lib_harness\n"
                f"_lecture_lib_harness.run_tests({t.name!r}, {codes[t.name]!r}, globals())"
                for t in tasks]
    return Cells(sources, timeouts, numbers)


def kernel_notes(run: KernelRun, cells: Cells, tasks: Sequence[Task]) -> tuple[str, dict[str, str]]:
    """What killing the kernel cost: a note for the submission, and one per task's checks."""
    died, notes = run.failure, {}
    for index in run.skipped:
        if index < cells.n_student:
            died += (f"\nCell {cells.numbers[index]} ({first_line(cells.sources[index])}) "
                     f"stopped the kernel (os._exit, a crash or too much memory?); it was "
                     f"skipped and the notebook run again.")
        else:
            task = tasks[index - cells.n_student]
            notes[task.name] = (f"checking `{task.name}` stopped the kernel (os._exit, a crash "
                                f"or too much memory?).")
    return died.strip(), notes


def read_entries(test_cells: Sequence[Any]) -> tuple[dict[str, Any], str]:
    """Each task's record from the harness's output, judged here; and an error of the tests."""
    entries, error = {}, ""
    for cell in test_cells:
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream":
                for line in out.get("text", "").splitlines():
                    if line.startswith(MARKER):
                        entry = json.loads(line[len(MARKER):])
                        entry["results"] = [judge_record(record).to_dict()
                                            for record in entry.pop("runs")
                                            if record["task"] == entry["task"]]
                        entries[entry["task"]] = entry
            elif out.get("output_type") == "error" and not error:
                error = f"The tests stopped: {out.get('ename')}: {out.get('evalue')}"
    return entries, error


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


def grade_notebook(path: Path | str, source_dir: Path | str, cell_timeout: float = 30.0,
                   exercise: str | None = None) -> Result:
    """Grade one submission in a fresh kernel; the result in Gradescope's format.

    Parameters
    ----------
    path : path
        The submitted ``.ipynb``.
    source_dir : path
        The instructor sources, with each task's visible and hidden tests.
    cell_timeout : float
        Seconds for each of the student's cells.
    exercise : str, optional
        Force the exercise instead of reading it from the metadata or the file name.
    """
    start = time.perf_counter()
    path = Path(path)
    try:
        nb = read_submission(path)
    except UnreadableSubmission as exc:
        return rejected(path, exercise or identify(path), str(exc), source_dir,
                        time.perf_counter() - start)
    exercise = exercise or identify(path, nb)
    if exercise is None or exercise not in EXERCISES:
        return rejected(path, None, f"Could not tell which exercise {path.name} is: its "
                        f"metadata has no lecture_lib.exercise and its name contains none of "
                        f"{', '.join(EXERCISES)}. Rename the file (e.g. 03_arm_2d.ipynb) and "
                        f"submit again.", source_dir, time.perf_counter() - start)

    tasks, codes = EXERCISES[exercise], load_tests(exercise, source_dir)
    cells = build_cells(nb, tasks, codes, cell_timeout)
    run = run_cells(cells.sources, cells.timeouts)
    died, notes = kernel_notes(run, cells, tasks)
    entries, tests_error = read_entries(run.notebook.cells[cells.n_student:])
    died = died or tests_error
    errors = cell_errors(run.notebook, cells.numbers, cell_timeout)
    explain_undefined(entries, tasks, errors)

    tests = score_entries(exercise, codes, entries, notes)
    seconds = time.perf_counter() - start
    lines = [f"{exercise}: {sum(t['score'] for t in tests):g} / "
             f"{sum(t['max_score'] for t in tests):g} points, graded in {seconds:.1f} s."]
    lines += [f"Cell {n} ({first}) {msg}" for n, first, msg in errors]
    if died:
        lines.append(died)
    return result(path, exercise, tests, "\n".join(lines), "graded", seconds)

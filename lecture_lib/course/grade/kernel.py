"""Running a submission's cells in a fresh Jupyter kernel, each with its own timeout."""

from __future__ import annotations

import re
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import DeadKernelError

#: The cell metadata key that carries each cell's timeout.
GRADER_CELL = "lecture_lib_grader"
#: How often a notebook is run again after a cell killed the kernel.
MAX_RESTARTS = 3
SKIPPED = "# skipped: this cell stopped the kernel"


@dataclass(frozen=True)
class KernelRun:
    """The executed notebook, the cells skipped because they killed the kernel, and a note
    if running stopped for another reason (nbclient's own failure, too many restarts)."""

    notebook: Any
    skipped: tuple[int, ...]
    failure: str


def _execute(sources: Sequence[str], timeouts: Sequence[float],
             skipped: Sequence[int]) -> tuple[Any, int | None, str]:
    """Run the cells in a fresh kernel, each with its timeout, continuing after errors.

    The cells in ``skipped`` (indices) are replaced by a comment.

    Returns
    -------
    (notebook, dead_at, failure)
        The executed notebook; the index of the cell during which the kernel died (or
        ``None``); a message if nbclient itself failed.
    """
    run = nbformat.v4.new_notebook(metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})
    for index, (source, timeout) in enumerate(zip(sources, timeouts, strict=True)):
        run.cells.append(nbformat.v4.new_code_cell(SKIPPED if index in skipped else source,
                                                   metadata={GRADER_CELL: timeout}))
    current: list[int | None] = [None]

    def on_cell_start(cell: Any, cell_index: int) -> None:
        current[0] = cell_index

    with tempfile.TemporaryDirectory(prefix="lecture_lib_grade_") as workdir:
        client = NotebookClient(
            run, timeout=int(max(1, round(min(timeouts)))),
            timeout_func=lambda cell: cell.metadata[GRADER_CELL],
            allow_errors=True, interrupt_on_timeout=True, kernel_name="python3",
            error_on_timeout={"ename": "Timeout",
                              "evalue": "this cell was stopped after its time limit "
                                        "(an endless loop?)"},
            resources={"metadata": {"path": workdir}}, record_timing=False,
            on_cell_start=on_cell_start)
        try:
            client.execute(stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        except DeadKernelError:
            return run, current[0], ""
        except Exception as exc:  # nbclient's own failure: report it, grade what ran
            return run, None, f"Running the notebook stopped: {type(exc).__name__}: {exc}"
    return run, None, ""


def run_cells(sources: Sequence[str], timeouts: Sequence[float]) -> KernelRun:
    """Run the cells; a cell that kills the kernel (os._exit, a segfault, memory) is skipped
    and the notebook runs again in a fresh kernel, so it costs only what depends on it."""
    skipped: list[int] = []
    for _ in range(MAX_RESTARTS + 1):
        run, dead_at, failure = _execute(sources, timeouts, skipped)
        if failure or dead_at is None:
            return KernelRun(run, tuple(skipped), failure)
        skipped.append(dead_at)
    return KernelRun(run, tuple(skipped),
                     f"The kernel died {MAX_RESTARTS + 1} times; grading stopped.")


def first_line(source: str) -> str:
    """The first line of a cell that is not blank, at most 60 characters."""
    return next((ln.strip() for ln in source.splitlines() if ln.strip()), "")[:60]


def _describe_error(out: Any, cell_timeout: float) -> str:
    """One line for an error output: what was raised, with IPython's file name cut out."""
    ename, evalue = out.get("ename", ""), str(out.get("evalue", ""))
    if ename in ("KeyboardInterrupt", "Timeout"):
        return f"was stopped after {cell_timeout:g} s (an endless loop?)"
    evalue = re.sub(r"\(\d+\.py, line (\d+)\)", r"(line \1)", evalue)
    return f"raised {ename}: {evalue}".strip()


def cell_errors(nb: Any, numbers: Sequence[int],
                cell_timeout: float) -> list[tuple[int, str, str]]:
    """(cell number in the submission, its first line, what went wrong) per failing cell."""
    found = []
    for number, cell in zip(numbers, nb.cells, strict=False):
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                found.append((number, first_line(cell.source),
                              _describe_error(out, cell_timeout)))
    return found

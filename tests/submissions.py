"""Student notebooks made from the released ones: a function's cell pasted in, as a student
would write it. Shared by the grader tests and ``fixtures/submissions/make_mistakes.py``."""

from __future__ import annotations

import copy
from collections.abc import Mapping

import nbformat


def solution_cells(nb: nbformat.NotebookNode) -> dict[str, str]:
    """grade_id (the function's name) -> the text of each solution code cell."""
    found = {}
    for cell in nb.cells:
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
        if cell.cell_type == "code" and "solution" in cell.metadata.get("tags", []):
            name = grade_id or cell.source.split("def ", 1)[-1].split("(", 1)[0]
            found[name] = cell.source
    return found


def without_markers(source: str) -> str:
    """A source cell's solution as a student writes it: the BEGIN/END SOLUTION lines gone."""
    return "\n".join(line for line in source.splitlines()
                     if line.strip().lstrip("#").strip() not in ("BEGIN SOLUTION",
                                                                  "END SOLUTION"))


def pasted(released: nbformat.NotebookNode,
           code: Mapping[str, str]) -> nbformat.NotebookNode:
    """``released`` with the solution cells named in ``code`` (grade_id -> text) filled in."""
    nb = copy.deepcopy(released)
    for cell in nb.cells:
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id")
        if cell.cell_type == "code" and grade_id in code:
            cell.source = code[grade_id]
    return nb


def solved(released: nbformat.NotebookNode,
           source: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """The released notebook with every solution of the instructor ``source`` pasted in."""
    return pasted(released, {k: without_markers(v) for k, v in solution_cells(source).items()})

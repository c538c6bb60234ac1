"""Which exercise a submission is, and each task's test code from the instructor source."""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import nbformat

from ...grading import EXERCISES


def identify(path: Path | str, nb: Mapping[str, Any] | None = None) -> str | None:
    """The exercise id of a submission: its metadata, else its file name, else ``None``.

    Examples
    --------
    >>> identify("submissions/alice_03_arm_2d.ipynb")
    '03_arm_2d'
    >>> identify("05-ik-loop (1).ipynb")
    '05_ik_loop'
    >>> identify("homework.ipynb") is None
    True
    """
    if nb is not None:
        meta = nb.get("metadata", {}).get("lecture_lib", {})
        if isinstance(meta, dict) and meta.get("exercise") in EXERCISES:
            return str(meta["exercise"])
    name = re.sub(r"[^a-z0-9]+", "_", Path(path).name.lower())
    for exercise in EXERCISES:
        if exercise in name:
            return exercise
    return None


def default_tests(name: str, seed: int) -> str:
    """The test code for a task whose source notebook has no test cell for it."""
    return (f'check("{name}", {name})\n# BEGIN HIDDEN TESTS\n'
            f'check("{name}", {name}, hidden=True, seed={seed})\n# END HIDDEN TESTS')


def _is_test_cell(cell: Mapping[str, Any]) -> bool:
    grade_id = cell["metadata"].get("nbgrader", {}).get("grade_id", "")
    return cell["cell_type"] == "code" and ("tests" in cell["metadata"].get("tags", [])
                                            or str(grade_id).startswith("test_"))


def load_tests(exercise: str, source_dir: Path | str) -> dict[str, str]:
    """Task name -> its test code, from the test cells of ``source_dir/<exercise>.ipynb``.

    A test cell is tagged ``tests`` (nbgrader: ``grade_id = "test_<task>"``) and calls
    ``check("<task>", ...)``. Tasks without one get :func:`default_tests`.

    Raises
    ------
    FileNotFoundError
        If the source folder has no notebook for ``exercise`` (the message names
        ``--source``, the grader's option for that folder).
    """
    path = Path(source_dir) / f"{exercise}.ipynb"
    if not path.is_file():
        raise FileNotFoundError(f"--source {source_dir}: no {path.name} there (the instructor "
                                f"notebook with the tests of {exercise})")
    codes: dict[str, str] = {}
    nb = nbformat.read(path, as_version=4)
    for cell in filter(_is_test_cell, nb.cells):
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id", "")
        for task in EXERCISES[exercise]:
            if grade_id == f"test_{task.name}" or f'check("{task.name}"' in cell.source:
                codes.setdefault(task.name, str(cell.source))
    for k, task in enumerate(EXERCISES[exercise]):
        codes.setdefault(task.name, default_tests(task.name, 90_000 + k))
    return codes

"""Which exercise a submission is, and each task's test code from the instructor source."""

from __future__ import annotations

import ast
import re
from collections.abc import Mapping
from dataclasses import dataclass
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
    >>> identify("04-ik-loop (1).ipynb")
    '04_ik_loop'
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


@dataclass(frozen=True)
class Run:
    """One ``check(...)`` of a test cell: the visible or the hidden cases, from ``seed``."""

    task: str
    hidden: bool
    seed: int | None


def identity(path: Path | str, nb: Mapping[str, Any] | None,
             forced: str | None) -> tuple[str | None, str]:
    """The exercise to grade a submission as, and a note when its names disagree.

    The instructor's ``forced`` (``--exercise``) wins over the notebook's metadata and its
    file name; without it, a metadata that names another exercise than the file name is
    not trusted either way (``None``, and the note says why).

    Examples
    --------
    >>> lying = {"metadata": {"lecture_lib": {"exercise": "01_finite_differences"}}}
    >>> identity("03_arm_2d.ipynb", lying, None)[0] is None
    True
    >>> print(identity("03_arm_2d.ipynb", None, "04_ik_loop")[1])
    Graded as 04_ik_loop (the instructor's choice); its file name says 03_arm_2d.
    """
    meta = None
    if nb is not None:
        data = nb.get("metadata", {}).get("lecture_lib", {})
        if isinstance(data, dict) and isinstance(data.get("exercise"), str):
            meta = data["exercise"][:60]
    named = identify(path)
    said = []
    if meta and meta != forced:
        said.append(f"its metadata says {meta}")
    if named and named != forced:
        said.append(f"its file name says {named}")
    if forced:
        note = (f"Graded as {forced} (the instructor's choice); {' and '.join(said)}."
                if said else "")
        return forced, note
    if meta and named and meta != named:
        return None, (f"Its metadata says {meta} but its file name says {named}: which "
                      f"exercise it is cannot be trusted. The instructor can grade it with "
                      f"--exercise.")
    if meta and meta not in EXERCISES:
        return named, f"Its metadata names an unknown exercise ({meta})." if named else ""
    return meta or named, ""


def checks_of(task: str, code: str) -> list[Run]:
    """The checks a test cell makes: each ``check("task", task[, hidden=...][, seed=...])``.

    The cell may also show ``score("task")``, the points as nbgrader reads them.

    Raises
    ------
    ValueError
        If the cell holds anything else (the grader runs no instructor code in a kernel).

    Examples
    --------
    >>> checks_of("fk_2d", 'check("fk_2d", fk_2d)\\ncheck("fk_2d", fk_2d, hidden=True, seed=7)')
    [Run(task='fk_2d', hidden=False, seed=None), Run(task='fk_2d', hidden=True, seed=7)]
    """
    runs = []
    for node in ast.parse(code).body:
        call = node.value if isinstance(node, ast.Expr) else None
        if (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)
                and call.func.id == "score" and not call.keywords
                and [ast.unparse(a) for a in call.args] == [repr(task)]):
            continue  # the points nbgrader reads; the grader counts them itself
        ok = (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)
              and call.func.id == "check" and len(call.args) == 2
              and isinstance(call.args[0], ast.Constant) and call.args[0].value == task
              and isinstance(call.args[1], ast.Name) and call.args[1].id == task
              and all(k.arg in ("hidden", "seed") and isinstance(k.value, ast.Constant)
                      for k in call.keywords))
        if not ok:
            raise ValueError(f"the test cell of {task} may only hold check({task!r}, {task}, "
                             f"hidden=..., seed=...) lines and score({task!r}); found: "
                             f"{ast.unparse(node)[:80]}")
        assert isinstance(call, ast.Call)
        options = {k.arg: k.value.value for k in call.keywords  # type: ignore[attr-defined]
                   if k.arg}
        runs.append(Run(task, bool(options.get("hidden", False)),
                        None if options.get("seed") is None else int(options["seed"])))
    if not runs:
        raise ValueError(f"the test cell of {task} makes no check")
    return runs


def _is_test_cell(cell: Mapping[str, Any]) -> bool:
    grade_id = cell["metadata"].get("nbgrader", {}).get("grade_id", "")
    return cell["cell_type"] == "code" and ("tests" in cell["metadata"].get("tags", [])
                                            or str(grade_id).startswith("test_"))


def load_tests(exercise: str, source_dir: Path | str) -> dict[str, str]:
    """Task name -> its test code, from the test cells of ``source_dir/<exercise>.ipynb``.

    A test cell is tagged ``tests`` (nbgrader: ``grade_id = "test_<task>"``) and calls
    ``check("<task>", ...)``.

    Raises
    ------
    FileNotFoundError
        If the source folder has no notebook for ``exercise`` (the message names
        ``--source``, the grader's option for that folder), or it lacks the test cell of
        one of its tasks (a student notebook given as the sources has none of them).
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
    missing = [task.name for task in EXERCISES[exercise] if task.name not in codes
               or "BEGIN HIDDEN TESTS" not in codes[task.name]]
    if missing:
        raise FileNotFoundError(f"--source {source_dir}: {path.name} has no hidden tests for "
                                f"{', '.join(missing)}; is this the instructor source, not a "
                                f"released notebook?")
    for task in EXERCISES[exercise]:
        checks_of(task.name, codes[task.name])
    return codes

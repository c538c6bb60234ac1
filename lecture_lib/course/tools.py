"""The exercises for nbgrader and otter-grader: ``ik-release --nbgrader DIR`` and ``--otter DIR``.

Both tools score a task as ``ik-grade`` does: its weight, half for the visible cases and
half for the hidden ones, in proportion to the cases that pass.

- **nbgrader** reads the sources as they are (its markers, its cell metadata). A test cell
  ends with ``score("task")``, whose number nbgrader takes as the cell's partial credit.
  ``--nbgrader DIR`` writes a course folder: ``nbgrader_config.py`` and
  ``source/<exercise>/<exercise>.ipynb``. The student notebooks ``ik-release`` writes are
  cell for cell what ``nbgrader generate_assignment`` releases, so either may be handed out.
- **otter-grader** needs its own format: an assignment-config cell, and per task a
  question with its solution and a test case per case (:func:`~lecture_lib.grading.check_case`),
  each worth its share of the points; the hidden cases are otter's hidden tests. ``--otter
  DIR`` writes one such source per exercise, for ``otter assign``.
"""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import nbformat

from ..grading import EXERCISES, TASKS, Task
from ..grading.scoring import case_points
from ..grading.tasks import make_cases
from .folders import course_folder
from .grade.sources import checks_of
from .markers import CODE_STUB, strip_source, to_text

NBGRADER_CONFIG = '''\
"""nbgrader's configuration for the exercises of ik-course (one assignment per exercise)."""

c = get_config()  # noqa: F821 (nbgrader defines it)
c.CourseDirectory.course_id = "ik-course"
# The kit's markers: "# BEGIN SOLUTION" and "# BEGIN HIDDEN TESTS" (nbgrader's defaults
# match any number of "#"), and the stubs that ik-release writes too.
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\\nraise NotImplementedError()"}
c.ClearSolutions.text_stub = "YOUR ANSWER HERE"
# A test cell's number (its last line, score("task")) is its partial credit.
c.ExecutePreprocessor.timeout = 120
'''

#: No ``name``: otter would then refuse a notebook without its own metadata (the kit's).
OTTER_CONFIG = """\
# ASSIGNMENT CONFIG
init_cell: false
check_all_cell: false
export_cell: false
run_tests: false
generate:
  pdf: false
  show_stdout: true
tests:
  ok_format: false
"""

OTTER_CASE = '''\
""" # BEGIN TEST CONFIG
points: {points!r}
hidden: {hidden}
""" # END TEST CONFIG
def test_{name}_{number}({name}):
    from lecture_lib.grading import check_case
    check_case({name!r}, {name}, {index}{options})'''


def nbgrader_course(out: Path | str, source_dir: Path | str | None = None) -> Path:
    """An nbgrader course folder: its config and one assignment per exercise.

    Raises
    ------
    ValueError
        If ``out/source`` already holds files.
    """
    source = course_folder(source_dir, "exercises/source", "--source", "instructor notebooks")
    out = Path(out)
    if (out / "source").exists() and any((out / "source").iterdir()):
        raise ValueError(f"--nbgrader {out}: {out / 'source'} is not empty")
    for src in sorted(source.glob("*.ipynb")):
        (out / "source" / src.stem).mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, out / "source" / src.stem / src.name)
    (out / "nbgrader_config.py").write_text(NBGRADER_CONFIG, encoding="utf-8")
    return out


def _raw(text: str) -> nbformat.NotebookNode:
    cell: nbformat.NotebookNode = nbformat.v4.new_raw_cell(text)
    return cell


def _task_of(cell: nbformat.NotebookNode, kind: str) -> Task | None:
    """The task whose solution (``kind="solution"``) or test cell this is, else ``None``."""
    meta = cell.metadata.get("nbgrader", {})
    grade_id = str(meta.get("grade_id", ""))
    if cell.cell_type != "code" or kind not in cell.metadata.get("tags", []):
        return None
    return TASKS.get(grade_id.removeprefix("test_"))


def otter_cases(task: Task, test_code: str) -> list[nbformat.NotebookNode]:
    """One otter test cell per case of each check in ``test_code``, worth its share."""
    runs = checks_of(task.name, test_code)
    sizes = [len(make_cases(task, r.hidden, r.seed)) for r in runs]
    n_visible = sum(n for r, n in zip(runs, sizes, strict=True) if not r.hidden)
    n_hidden = sum(n for r, n in zip(runs, sizes, strict=True) if r.hidden)
    if not n_visible or not n_hidden:
        raise ValueError(f"the test cell of {task.name} needs a visible and a hidden check")
    per_visible, per_hidden = case_points(task.weight, n_visible, n_hidden)
    cells, number = [], 0
    for run, size in zip(runs, sizes, strict=True):
        options = (", hidden=True" if run.hidden else "") + (
            f", seed={run.seed}" if run.seed is not None else "")
        for index in range(size):
            number += 1
            cells.append(nbformat.v4.new_code_cell(OTTER_CASE.format(
                points=per_hidden if run.hidden else per_visible, hidden=run.hidden,
                name=task.name, number=number, index=index, options=options)))
    return cells


def otter_solution(source: str) -> str:
    r'''A solution cell in otter's syntax, whose student version is nbgrader's stub.

    Examples
    --------
    >>> print(otter_solution("def f(x):\n    # BEGIN SOLUTION\n    return 2 * x\n"
    ...                      "    # END SOLUTION"))
    def f(x):
        """ # BEGIN PROMPT
        # YOUR CODE HERE
        raise NotImplementedError()
        """ # END PROMPT
        # BEGIN SOLUTION NO PROMPT
        return 2 * x
        # END SOLUTION
    '''
    out = []
    for line in source.splitlines():
        if line.strip().lstrip("#").strip() == "BEGIN SOLUTION":
            indent = line[: len(line) - len(line.lstrip())]
            out += [f'{indent}""" # BEGIN PROMPT', *(indent + s for s in CODE_STUB),
                    f'{indent}""" # END PROMPT', f"{indent}# BEGIN SOLUTION NO PROMPT"]
        elif line.strip().lstrip("#").strip() == "END SOLUTION":
            out.append(line[: len(line) - len(line.lstrip())] + "# END SOLUTION")
        else:
            out.append(line)
    return "\n".join(out)


def otter_source(nb: nbformat.NotebookNode, exercise: str) -> nbformat.NotebookNode:
    """The otter-grader source of one exercise: questions, solutions, a test per case.

    Each task becomes a question: its prompt (the markdown cell before the solution), the
    solution cell between ``# BEGIN SOLUTION`` / ``# END SOLUTION`` raw cells, and its tests.
    The kit's test cell stays for the student's feedback with its visible check only; a
    markdown answer cell (not graded) keeps only its stub.
    """
    out: nbformat.NotebookNode = nbformat.v4.new_notebook(metadata=copy.deepcopy(nb.metadata))
    out.cells.append(_raw(OTTER_CONFIG))
    cells = [copy.deepcopy(c) for c in nb.cells]
    roles = [(_task_of(c, "solution"), _task_of(c, "tests")) for c in cells]
    for c in cells:
        for key in ("nbgrader", "deletable", "editable"):
            c.metadata.pop(key, None)
    i = 0
    while i < len(cells):
        cell, task = cells[i], roles[i][0]
        test = cells[i + 1] if i + 1 < len(cells) else None
        if task is None or test is None or roles[i + 1][1] is not task:
            if cell.cell_type == "markdown" and "BEGIN SOLUTION" in cell.source:
                cell.source = strip_source(cell.source, "markdown")
            out.cells.append(cell)
            i += 1
            continue
        cell.source = otter_solution(cell.source)
        prompt = out.cells.pop() if out.cells[-1].cell_type == "markdown" else None
        out.cells.append(_raw(f"# BEGIN QUESTION\nname: {task.name}\ncheck_cell: false"))
        if prompt is not None:
            out.cells.append(prompt)
        out.cells += [_raw("# BEGIN SOLUTION"), cell, _raw("# END SOLUTION"),
                      _raw("# BEGIN TESTS"), *otter_cases(task, test.source),
                      _raw("# END TESTS"), _raw("# END QUESTION")]
        feedback = [ln for ln in strip_source(test.source).splitlines()
                    if not ln.startswith("score(")]
        out.cells.append(nbformat.v4.new_code_cell("\n".join(feedback)))
        i += 2
    return out


def otter_sources(out: Path | str, source_dir: Path | str | None = None) -> list[Path]:
    """Write ``out/<exercise>.ipynb``, the otter-grader source of every exercise."""
    source = course_folder(source_dir, "exercises/source", "--source", "instructor notebooks")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for src in sorted(source.glob("*.ipynb")):
        if src.stem not in EXERCISES:
            continue
        nb = otter_source(nbformat.read(src, as_version=4), src.stem)
        (out / src.name).write_text(to_text(nb), encoding="utf-8")
        written.append(out / src.name)
    return written

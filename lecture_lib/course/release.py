"""``ik-release`` (``python -m lecture_lib.release``): student notebooks from the instructor
sources.

Each ``exercises/source/NN_name.ipynb`` holds the solutions and the hidden tests, marked the
way nbgrader and otter-grader read them::

    def fk_2d(phi, lengths):
        \"\"\"...\"\"\"
        # BEGIN SOLUTION
        ...
        # END SOLUTION

    check("fk_2d", fk_2d)
    # BEGIN HIDDEN TESTS
    check("fk_2d", fk_2d, hidden=True, seed=60231)
    # END HIDDEN TESTS

The student version ``exercises/NN_name.ipynb`` has every solution block replaced by
``raise NotImplementedError()`` (at the block's indentation), every hidden-test block
removed, outputs and execution counts cleared, and nbgrader's cell metadata dropped.
``--check`` writes nothing and exits 1 if a committed student notebook differs from what
the sources give (drift). The sources are ``--source DIR``, or ``./exercises/source`` when run
at the course root; the student notebooks go to ``--out DIR``, by default the folder that
holds the sources' folder (``exercises/``).
"""

from __future__ import annotations

import argparse
import copy
import sys
from collections.abc import Sequence
from pathlib import Path

import nbformat

from .folders import course_folder

BEGIN_SOLUTION, END_SOLUTION = "BEGIN SOLUTION", "END SOLUTION"
BEGIN_HIDDEN, END_HIDDEN = "BEGIN HIDDEN TESTS", "END HIDDEN TESTS"
CODE_STUB = "raise NotImplementedError()"
MARKDOWN_STUB = "_Write your answer here._"
#: Notebook metadata a student version keeps.
KEEP_METADATA = ("kernelspec", "language_info", "lecture_lib")


def _is_marker(line: str, marker: str) -> bool:
    return line.strip().lstrip("#").strip() == marker


def strip_source(source: str, cell_type: str = "code", where: str = "cell") -> str:
    """The student version of one cell's text.

    Parameters
    ----------
    source : str
        The instructor's cell text.
    cell_type : {"code", "markdown"}
    where : str
        Names the cell in error messages.

    Returns
    -------
    str

    Examples
    --------
    >>> print(strip_source("def f(x):\\n    # BEGIN SOLUTION\\n    return 2 * x\\n"
    ...                    "    # END SOLUTION"))
    def f(x):
        raise NotImplementedError()
    >>> print(strip_source("check('f', f)\\n# BEGIN HIDDEN TESTS\\ncheck('f', f, hidden=True)\\n"
    ...                    "# END HIDDEN TESTS"))
    check('f', f)
    """
    out, state = [], None
    for number, line in enumerate(source.splitlines(), start=1):
        if state is None:
            if _is_marker(line, BEGIN_SOLUTION):
                indent = line[: len(line) - len(line.lstrip())]
                out.append(indent + (CODE_STUB if cell_type == "code" else MARKDOWN_STUB))
                state = END_SOLUTION
            elif _is_marker(line, BEGIN_HIDDEN):
                state = END_HIDDEN
            elif _is_marker(line, END_SOLUTION) or _is_marker(line, END_HIDDEN):
                raise ValueError(f"{where}, line {number}: {line.strip()!r} without its BEGIN")
            else:
                out.append(line)
        elif _is_marker(line, state):
            state = None
        elif _is_marker(line, BEGIN_SOLUTION) or _is_marker(line, BEGIN_HIDDEN):
            raise ValueError(f"{where}, line {number}: {line.strip()!r} inside another block")
    if state is not None:
        raise ValueError(f"{where}: a block is not closed (missing '# {state}')")
    while out and not out[-1].strip():
        out.pop()
    return "\n".join(out)


def student_version(nb: nbformat.NotebookNode,
                    name: str = "notebook") -> nbformat.NotebookNode:
    """The released notebook: solutions stubbed, hidden tests gone, outputs cleared."""
    nb = copy.deepcopy(nb)
    for i, cell in enumerate(nb.cells):
        where = f"{name}, cell {i} ({cell.get('id', '?')})"
        if cell.cell_type in ("code", "markdown"):
            cell.source = strip_source(cell.source, cell.cell_type, where)
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
        for key in ("nbgrader", "execution", "otter"):
            cell.metadata.pop(key, None)
    nb.metadata = nbformat.NotebookNode(
        {k: v for k, v in nb.metadata.items() if k in KEEP_METADATA})
    return nb


def to_text(nb: nbformat.NotebookNode) -> str:
    """The notebook as the exact text that is committed (nbformat's JSON, newline at the end)."""
    text = str(nbformat.writes(nb))
    return text if text.endswith("\n") else text + "\n"


def release(source_dir: Path | str | None = None, out_dir: Path | str | None = None,
            check: bool = False) -> list[Path]:
    """Write (or with ``check=True`` only compare) the student version of every source.

    Parameters
    ----------
    source_dir : path, optional
        The instructor notebooks. Default: ``./exercises/source`` (run at the course root).
    out_dir : path, optional
        Default: the folder that holds ``source_dir`` (``exercises/``).
    check : bool
        Write nothing; return the student notebooks that are missing or out of date.

    Returns
    -------
    list of Path
        The notebooks written (or, with ``check``, the stale ones).

    Raises
    ------
    FileNotFoundError
        If there are no instructor notebooks (the message names ``--source``).
    """
    source = course_folder(source_dir, "exercises/source", "--source", "instructor notebooks")
    out = Path(out_dir) if out_dir is not None else source.parent
    changed = []
    for src in sorted(source.glob("*.ipynb")):
        nb = nbformat.read(src, as_version=4)
        text = to_text(student_version(nb, src.name))
        target = out / src.name
        if target.exists() and target.read_text(encoding="utf-8") == text:
            continue
        changed.append(target)
        if not check:
            target.write_text(text, encoding="utf-8")
    return changed


def main(argv: Sequence[str] | None = None) -> int:
    """Write (or ``--check``) the student notebooks; 0 when done, 1 if stale, 2 on an error."""
    parser = argparse.ArgumentParser(
        prog="ik-release",
        description="Write the student notebooks exercises/NN_name.ipynb from the instructor "
                    "sources exercises/source/NN_name.ipynb.")
    parser.add_argument("--source", type=Path, default=None,
                        help="folder of instructor notebooks (default: ./exercises/source, "
                             "when run at the course root)")
    parser.add_argument("--out", type=Path, default=None,
                        help="folder for the student notebooks (default: the folder that "
                             "holds the source folder, exercises/)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 if a student notebook is out of date")
    args = parser.parse_args(argv)
    try:
        changed = release(args.source, args.out, check=args.check)
    except (OSError, ValueError) as exc:
        print(f"ik-release: {exc}", file=sys.stderr)
        return 2
    if args.check:
        for path in changed:
            print(f"out of date: {path} (run ik-release)")
        if not changed:
            print("student notebooks are up to date")
        return 1 if changed else 0
    for path in changed:
        print(f"wrote {path}")
    if not changed:
        print("student notebooks were already up to date")
    return 0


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
    check("fk_2d", fk_2d, hidden=True, seed=1234)
    # END HIDDEN TESTS

The student version ``exercises/NN_name.ipynb`` is what nbgrader's ``generate_assignment``
releases: every solution block replaced by ``# YOUR CODE HERE`` and
``raise NotImplementedError()`` (at the block's indentation), every hidden-test block
removed, outputs and execution counts cleared, and nbgrader's cell metadata kept with the
checksums and locks nbgrader adds, so that ``nbgrader autograde`` grades it as its own.
``--check`` writes nothing and exits 1 if a committed student notebook differs from what
the sources give (drift). The sources are ``--source DIR``, or ``./exercises/source`` when run
at the course root; the student notebooks go to ``--out DIR``, by default the folder that
holds the sources' folder (``exercises/``).
"""

from __future__ import annotations

import argparse
import copy
import hashlib
import sys
from collections.abc import Sequence
from pathlib import Path

import nbformat

from . import tools
from .folders import course_folder
from .markers import (
    BEGIN_HIDDEN,
    BEGIN_SOLUTION,
    END_HIDDEN,
    END_SOLUTION,
    is_marker,
    strip_source,
    to_text,
)

#: Notebook metadata a student version keeps.
KEEP_METADATA = ("kernelspec", "language_info", "lecture_lib")


def _nbgrader(cell: nbformat.NotebookNode) -> dict[str, object] | None:
    meta = cell.metadata.get("nbgrader")
    return meta if isinstance(meta, dict) else None


def checksum(cell: nbformat.NotebookNode) -> str:
    """nbgrader's checksum of a cell (``nbgrader.utils.compute_checksum``).

    An md5 of the text, the cell type, whether it is a grade, solution and locked cell, its
    ``grade_id`` and (grade cells) its points: nbgrader compares it to tell an unanswered
    cell and an edited locked one.
    """
    meta = _nbgrader(cell) or {}
    grade, solution = bool(meta.get("grade", False)), bool(meta.get("solution", False))
    locked = False if solution else (True if grade else bool(meta.get("locked", False)))
    parts = [cell.source, cell.cell_type, str(grade), str(solution), str(locked),
             str(meta["grade_id"])]
    if grade:
        parts.append(str(float(meta["points"])))  # type: ignore[arg-type]
    return hashlib.md5("".join(parts).encode("utf-8")).hexdigest()


def _lock(cell: nbformat.NotebookNode) -> None:
    """nbgrader's ``LockCells``: solution cells undeletable, locked ones also uneditable."""
    meta = _nbgrader(cell) or {}
    grade, solution = meta.get("grade", False), meta.get("solution", False)
    if solution:
        cell.metadata["deletable"] = False
    elif grade or meta.get("locked", False):
        cell.metadata["deletable"] = False
        cell.metadata["editable"] = False


def student_version(nb: nbformat.NotebookNode,
                    name: str = "notebook") -> nbformat.NotebookNode:
    """The released notebook, as nbgrader releases it: solutions stubbed, hidden tests
    gone, outputs cleared, cells locked and checksummed."""
    nb = copy.deepcopy(nb)
    for i, cell in enumerate(nb.cells):
        where = f"{name}, cell {i} ({cell.get('id', '?')})"
        if _nbgrader(cell) is not None:
            _lock(cell)
        if cell.cell_type in ("code", "markdown"):
            cell.source = strip_source(cell.source, cell.cell_type, where)
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
        for key in ("execution", "otter"):
            cell.metadata.pop(key, None)
        meta = _nbgrader(cell)
        if meta is not None and (meta.get("grade") or meta.get("solution")
                                 or meta.get("locked")):  # nbgrader's ComputeChecksums
            meta["checksum"] = checksum(cell)
            meta["cell_type"] = cell.cell_type
    nb.metadata = nbformat.NotebookNode(
        {k: v for k, v in nb.metadata.items() if k in KEEP_METADATA})
    return nb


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


#: What a student kit holds, from the course root: everything a student runs, nothing else.
KIT = ("README.md", "pyproject.toml", "LICENSE", "lecture_lib", "notebooks", "binder",
       "exercises/README.md")

RUN_AUTOGRADER = """#!/usr/bin/env bash
# Gradescope runs this as root in a fresh container per submission. The grader drops each
# kernel to its own unprivileged uid; the instructor sources stay readable by root only.
set -euo pipefail
cd /autograder/source
chmod -R go-rwx exercises/source
submission=$(find /autograder/submission -name '*.ipynb' | sort | head -n 1)
exec python3 -m lecture_lib.grade "$submission" --exercise {exercise} \\
    --source exercises/source --json /autograder/results/results.json
"""

SETUP_SH = """#!/usr/bin/env bash
set -euo pipefail
cd /autograder/source
python3 -m pip install ".[course]"
"""


def _ignored(folder: str, names: list[str]) -> set[str]:
    return {n for n in names if n in ("__pycache__", ".ipynb_checkpoints") or n.endswith(".pyc")}


def _copy_course(root: Path, out: Path, extra: Sequence[str] = ()) -> None:
    import shutil
    for rel in (*KIT, *extra):
        src = root / rel
        if src.is_dir():
            shutil.copytree(src, out / rel, ignore=_ignored, dirs_exist_ok=True)
        elif src.is_file():
            (out / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, out / rel)
    for released in sorted((root / "exercises").glob("*.ipynb")):
        shutil.copy2(released, out / "exercises" / released.name)


def secrets_of(source_dir: Path) -> set[str]:
    """What no student file may contain: each solution block and each hidden-test line of
    the sources, whitespace-normalized (a block is a secret as a whole; a line such as
    ``xs.append(x)`` alone is not)."""
    found: set[str] = set()
    for src in sorted(source_dir.glob("*.ipynb")):
        for cell in nbformat.read(src, as_version=4).cells:
            block: list[str] | None = None
            for line in cell.source.splitlines():
                if is_marker(line, BEGIN_SOLUTION) or is_marker(line, BEGIN_HIDDEN):
                    block = []
                elif is_marker(line, END_SOLUTION) or is_marker(line, END_HIDDEN):
                    text = " ".join(" ".join(block or []).split())
                    if len(text) >= 12:
                        found.add(text)
                    block = None
                elif block is not None:
                    block.append(line)
                    if "hidden=True" in line:
                        found.add(" ".join(line.split()))
    return found


def leaks(folder: Path, secrets: set[str]) -> list[str]:
    """``file: secret`` for every secret found in a text file under ``folder``."""
    found = []
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        if path.suffix == ".ipynb":  # compare cell text, not JSON-escaped lines
            try:
                text = "\n".join(c.source for c in nbformat.reads(text, as_version=4).cells)
            except Exception:
                pass
        flat = " ".join(text.split())
        found += [f"{path.relative_to(folder)}: {s[:60]}" for s in sorted(secrets) if s in flat]
    return found


def student_kit(out: Path | str, source_dir: Path | str | None = None) -> Path:
    """The folder to publish for students (its own repository, the one Binder points at):
    the library, the lecture notebooks, the released exercises, the Binder config and the
    README; never ``exercises/source``, the tests or the history.

    Raises
    ------
    ValueError
        If a released notebook is stale, ``out`` is not empty, or a file of the kit holds a
        line of a solution or of a hidden test.
    """
    source = course_folder(source_dir, "exercises/source", "--source", "instructor notebooks")
    root = source.parent.parent
    stale = release(source, check=True)
    if stale:
        raise ValueError(f"released notebooks out of date: {', '.join(map(str, stale))} "
                         f"(run ik-release first)")
    out = Path(out)
    if out.exists() and any(out.iterdir()):
        raise ValueError(f"--kit {out}: the folder is not empty")
    out.mkdir(parents=True, exist_ok=True)
    _copy_course(root, out)
    found = leaks(out, secrets_of(source))
    if found:
        raise ValueError("the kit would hand out solutions: " + "; ".join(found[:5]))
    return out


def autograder(out: Path | str, exercise: str, source_dir: Path | str | None = None) -> Path:
    """A Gradescope autograder folder for one exercise (zip its contents): ``setup.sh``,
    ``run_autograder`` with ``--exercise`` pinned, and the course with its sources under
    ``source/``."""
    source = course_folder(source_dir, "exercises/source", "--source", "instructor notebooks")
    if not (source / f"{exercise}.ipynb").is_file():
        raise ValueError(f"--exercise {exercise}: no {exercise}.ipynb in {source}")
    out = Path(out)
    course = out / "source"
    if course.exists() and any(course.iterdir()):
        raise ValueError(f"--autograder {out}: {course} is not empty")
    _copy_course(source.parent.parent, course, extra=("exercises/source",))
    for name, text in (("run_autograder", RUN_AUTOGRADER.format(exercise=exercise)),
                       ("setup.sh", SETUP_SH)):
        (out / name).write_text(text, encoding="utf-8")
        (out / name).chmod(0o755)
    return out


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
    parser.add_argument("--kit", type=Path, default=None,
                        help="instead, build the student kit in this (empty) folder: what to "
                             "publish for students, without sources or hidden tests")
    parser.add_argument("--autograder", type=Path, default=None,
                        help="instead, build a Gradescope autograder folder here for "
                             "--exercise (with its sources)")
    parser.add_argument("--exercise", default=None, help="the exercise of --autograder")
    parser.add_argument("--nbgrader", type=Path, default=None,
                        help="instead, write an nbgrader course folder here: "
                             "nbgrader_config.py and source/<exercise>/<exercise>.ipynb")
    parser.add_argument("--otter", type=Path, default=None,
                        help="instead, write the otter-grader source of every exercise here, "
                             "for otter assign")
    args = parser.parse_args(argv)
    try:
        if args.nbgrader is not None or args.otter is not None:
            if args.nbgrader is not None:
                print(f"wrote the nbgrader course to "
                      f"{tools.nbgrader_course(args.nbgrader, args.source)}")
            if args.otter is not None:
                for path in tools.otter_sources(args.otter, args.source):
                    print(f"wrote {path}")
            return 0
        if args.kit is not None:
            print(f"wrote the student kit to {student_kit(args.kit, args.source)}")
            return 0
        if args.autograder is not None:
            if not args.exercise:
                raise ValueError("--autograder needs --exercise NN_name")
            written = autograder(args.autograder, args.exercise, args.source)
            print(f"wrote the autograder to {written}")
            return 0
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


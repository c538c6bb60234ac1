"""``ik-grade`` (``python -m lecture_lib.grade``): grade many submissions, each in its own
isolated kernel, and write the reports once every kernel is dead."""

from __future__ import annotations

import argparse
import io
import json
import os
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from ...grading import EXERCISES
from ..folders import course_folder
from .notebook import Context, describe_platform, grade_notebook
from .report import Result, rejected, summary, write_csv
from .session import Library, become_subreaper, sweep_all
from .sources import load_tests

DEFAULT_SOURCE = "exercises/source"


@dataclass(frozen=True)
class Options:
    """How to grade: the instructor sources, the time limits and a forced exercise."""

    source: Path
    cell_timeout: float = 30.0
    submission_timeout: float = 600.0
    exercise: str | None = None
    sandbox: bool = True
    #: ``"drawn"``: hidden cases from a secret drawn at start; ``"as-written"``: the seeds alone
    hidden_seeds: str = "drawn"


def source_folder(given: Path | None, exercises: Iterable[str]) -> Path:
    """The instructor sources: ``given`` (``--source``), else ``./exercises/source``.

    Raises
    ------
    FileNotFoundError
        If the folder is missing or lacks the notebook of one of ``exercises``; the message
        names ``--source``.
    """
    source = course_folder(given, DEFAULT_SOURCE, "--source", "instructor notebooks")
    missing = [f"{e}.ipynb" for e in exercises if not (source / f"{e}.ipynb").is_file()]
    if missing:
        raise FileNotFoundError(f"--source {source}: no {', '.join(missing)} there (the "
                                f"instructor notebooks with the hidden tests)")
    return source


def collect(paths: Iterable[Path | str]) -> list[Path]:
    """The notebooks to grade: files as given, folders searched for ``*.ipynb``."""
    found: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            found += sorted(q for q in p.rglob("*.ipynb") if ".ipynb_checkpoints" not in q.parts)
        else:
            found.append(p)
    return found


def preload() -> None:
    """Import now what grading will use later, so an edited file on disk cannot change it."""
    import nbformat
    nbformat.validate(nbformat.v4.new_notebook())
    nbformat.reads(nbformat.writes(nbformat.v4.new_notebook()), as_version=4)


def grade_all(paths: Iterable[Path | str], options: Options, jobs: int | None = None,
              progress: Callable[[Result], None] | None = None) -> list[Result]:
    """Grade every submission (``jobs`` at once, each in its own kernel); results in input
    order, returned only once every process a submission started is dead."""
    jobs = jobs or max(1, min(2, os.cpu_count() or 1))
    found = collect(paths)
    preload()
    become_subreaper()
    library = Library()
    exercises = [options.exercise] if options.exercise else list(EXERCISES)
    codes = {e: load_tests(e, options.source) for e in exercises}
    with tempfile.TemporaryDirectory(prefix="ik-grade-") as tmp:
        os.chmod(tmp, 0o711)
        ctx = Context(codes, library, Path(tmp), options.cell_timeout,
                      options.submission_timeout, sandbox=options.sandbox)
        if options.hidden_seeds == "as-written":
            ctx.secret = None  # the hidden cases nbgrader and otter-grader draw

        def one(path: Path) -> Result:
            start = time.perf_counter()
            try:
                graded = grade_notebook(path, ctx, options.exercise)
            except Exception as exc:
                graded = rejected(path, options.exercise, f"The grader failed on this "
                                  f"submission: {type(exc).__name__}: {str(exc)[:200]}",
                                  codes, time.perf_counter() - start)
            if progress:
                progress(graded)
            return graded

        try:
            with ThreadPoolExecutor(max_workers=jobs) as pool:
                results = list(pool.map(one, found))
        finally:
            sweep_all()
    return results


def parser() -> argparse.ArgumentParser:
    """The command line of ``ik-grade``."""
    p = argparse.ArgumentParser(
        prog="ik-grade",
        description="Grade exercise notebooks: run each in a fresh kernel with timeouts, check "
                    "its functions (visible and hidden cases), report Gradescope JSON and CSV.")
    p.add_argument("submissions", nargs="+", help="notebooks, or folders of notebooks")
    p.add_argument("--json", type=Path, help="write the results here (Gradescope format)")
    p.add_argument("--csv", type=Path, help="write one row per submission here")
    p.add_argument("--source", type=Path, default=None,
                   help=f"the instructor notebooks with the hidden tests (default: "
                        f"./{DEFAULT_SOURCE}, when run at the course root)")
    p.add_argument("--exercise", choices=list(EXERCISES), default=None,
                   help="grade every submission as this exercise")
    p.add_argument("--cell-timeout", type=float, default=30.0,
                   help="seconds for each cell of a submission (default 30)")
    p.add_argument("--submission-timeout", type=float, default=600.0,
                   help="seconds for a whole submission, a last resort (default 600)")
    p.add_argument("--jobs", type=int, default=None,
                   help="submissions graded at once (default: 2, or 1 on one core)")
    p.add_argument("--hidden-seeds", choices=("drawn", "as-written"), default="drawn",
                   help="drawn (default): hidden cases from the sources' seeds mixed with a "
                        "secret drawn at start, new every run; as-written: from the sources' "
                        "seeds alone, as nbgrader and otter-grader run them (the same cases "
                        "every run, which anyone who has read the sources can predict)")
    p.add_argument("--quiet", action="store_true", help="no summary on the terminal")
    p.add_argument("--no-sandbox", action="store_true",
                   help="run kernels as this user, without namespaces or jail (what a grader "
                        "that is not root may get at worst; for testing that case)")
    return p


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to a temporary file next to ``path``, then rename it over ``path``."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _report(results: Sequence[Result], seconds: float, json_path: Path | None,
            csv_path: Path | None, quiet: bool) -> None:
    if not quiet:
        for r in results:
            print(summary(r))
        total = sum(r["score"] for r in results)
        print(f"graded {len(results)} submission(s) in {seconds:.1f} s; "
              f"mean score {total / len(results):.2f}")
    if json_path:
        payload = results[0] if len(results) == 1 else {"submissions": list(results)}
        write_atomically(json_path, json.dumps(payload, indent=2, ensure_ascii=False) + "\n")
    if csv_path:
        buffer = io.StringIO()
        write_csv(results, buffer)
        write_atomically(csv_path, buffer.getvalue())


def main(argv: Sequence[str] | None = None) -> int:
    """Grade the submissions named on the command line; 0 when done, 2 on a usage error."""
    args = parser().parse_args(argv)
    try:
        source = source_folder(args.source, [args.exercise] if args.exercise else EXERCISES)
        for exercise in [args.exercise] if args.exercise else EXERCISES:
            load_tests(exercise, source)
    except (FileNotFoundError, ValueError) as exc:
        print(f"ik-grade: {exc}", file=sys.stderr)
        return 2
    paths = collect(args.submissions)
    if not paths:
        print("ik-grade: no notebooks found in " + " ".join(args.submissions), file=sys.stderr)
        return 2
    print(f"ik-grade: isolation: {describe_platform(not args.no_sandbox)}", file=sys.stderr)
    start = time.perf_counter()
    options = Options(source, args.cell_timeout, args.submission_timeout, args.exercise,
                      sandbox=not args.no_sandbox, hidden_seeds=args.hidden_seeds)
    results = grade_all(paths, options, jobs=args.jobs)
    not_enforced = sorted({m for r in results for m in r["extra_data"].get("not_enforced", [])})
    if not_enforced:
        print(f"ik-grade: not enforced here: {', '.join(not_enforced)}", file=sys.stderr)
    _report(results, time.perf_counter() - start, args.json, args.csv, args.quiet)
    return 0

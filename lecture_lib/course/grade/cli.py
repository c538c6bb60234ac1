"""``ik-grade`` (``python -m lecture_lib.grade``): grade many submissions, each in its own
worker process, and write the reports."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from ...grading import EXERCISES
from ..folders import course_folder
from .notebook import grade_notebook
from .report import Result, rejected, summary, write_csv
from .sources import identify

DEFAULT_SOURCE = "exercises/source"


@dataclass(frozen=True)
class Options:
    """How to grade: the instructor sources, the time limits and a forced exercise."""

    source: Path
    cell_timeout: float = 30.0
    submission_timeout: float = 600.0
    exercise: str | None = None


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


def _worker_command(path: Path, out: Path, options: Options) -> list[str]:
    cmd = [sys.executable, "-m", "lecture_lib.course.grade", "--worker", str(out),
           str(path.resolve()), "--cell-timeout", str(options.cell_timeout),
           "--source", str(options.source.resolve())]
    if options.exercise:
        cmd += ["--exercise", options.exercise]
    return cmd


def grade_in_worker(path: Path, options: Options) -> Result:
    """Grade one submission in its own Python process, with a hard time limit."""
    start = time.perf_counter()

    def failed(reason: str) -> Result:
        return rejected(path, options.exercise or identify(path), reason, options.source,
                        time.perf_counter() - start)

    with tempfile.TemporaryDirectory(prefix="lecture_lib_worker_") as tmp:
        out = Path(tmp) / "result.json"
        try:
            proc = subprocess.run(_worker_command(path, out, options), capture_output=True,
                                  text=True, timeout=options.submission_timeout, cwd=tmp)
        except subprocess.TimeoutExpired:
            return failed(f"Grading was stopped after {options.submission_timeout:g} s.")
        if out.exists():
            graded: Result = json.loads(out.read_text(encoding="utf-8"))
            graded["extra_data"]["submission"] = str(path)
            return graded
        tail = (proc.stderr or "").strip().splitlines()[-3:]
        return failed("The grader failed on this submission: " + " | ".join(tail))


def grade_all(paths: Iterable[Path | str], options: Options, jobs: int | None = None,
              progress: Callable[[Result], None] | None = None) -> list[Result]:
    """Grade every submission (in parallel worker processes); results in input order."""
    jobs = jobs or max(1, min(2, os.cpu_count() or 1))

    def one(path: Path) -> Result:
        graded = grade_in_worker(path, options)
        if progress:
            progress(graded)
        return graded

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(one, collect(paths)))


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
    p.add_argument("--quiet", action="store_true", help="no summary on the terminal")
    p.add_argument("--worker", type=Path, help=argparse.SUPPRESS)
    return p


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
        json_path.write_text(json.dumps(payload, indent=2, ensure_ascii=False) + "\n",
                             encoding="utf-8")
    if csv_path:
        write_csv(results, csv_path)


def main(argv: Sequence[str] | None = None) -> int:
    """Grade the submissions named on the command line; 0 when done, 2 on a usage error."""
    args = parser().parse_args(argv)
    try:
        source = source_folder(args.source, [args.exercise] if args.exercise else EXERCISES)
    except FileNotFoundError as exc:
        print(f"ik-grade: {exc}", file=sys.stderr)
        return 2
    if args.worker:  # inside one worker process: one submission, result to a file
        # jsonschema imports this optional IRI parser if present, which costs ~1 s per
        # worker; nbformat's schema never uses it, so the worker goes without.
        sys.modules.setdefault("rfc3987_syntax", None)  # type: ignore[arg-type]
        graded = grade_notebook(args.submissions[0], source, args.cell_timeout, args.exercise)
        args.worker.write_text(json.dumps(graded), encoding="utf-8")
        return 0

    paths = collect(args.submissions)
    if not paths:
        print("ik-grade: no notebooks found in " + " ".join(args.submissions), file=sys.stderr)
        return 2
    start = time.perf_counter()
    options = Options(source, args.cell_timeout, args.submission_timeout, args.exercise)
    results = grade_all(paths, options, jobs=args.jobs)
    _report(results, time.perf_counter() - start, args.json, args.csv, args.quiet)
    return 0

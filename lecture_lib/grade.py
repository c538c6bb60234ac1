"""``python -m lecture_lib.grade``: the autograder, with Gradescope's results format.

::

    python -m lecture_lib.grade SUBMISSION.ipynb [MORE.ipynb | FOLDER ...] \\
        --json results.json --csv grades.csv

For each submitted notebook:

1. read it (a file that is not notebook JSON is rejected with a clear message and 0 points);
2. tell which exercise it is, from its metadata (``lecture_lib.exercise``) or its file name;
3. execute its code cells in a fresh Jupyter kernel (nbclient), each cell with a timeout,
   continuing after errors, so a syntax error or a crash costs only what depends on it;
4. in that same kernel, run each task's test code from the instructor source (the visible
   checks and the hidden ones), each with its own timeout; there ``check`` only calls the
   student's function and sends back what it returned;
5. judge those values here, in the grader's process, against the library (so code in the
   submission cannot change how it is judged), and score every task: ``weight`` points,
   half for the visible cases and half for the hidden ones (all of it for the visible cases
   when the source has no hidden tests), in proportion to the cases that pass.

Every submission runs in its own worker process and its own kernel; an endless loop is cut
off by the timeouts and the other submissions are unaffected. The results go to the
terminal (a readable summary), to ``--json`` (Gradescope's ``results.json``: ``score``,
``max_score``, ``tests[]`` with ``name``, ``score``, ``max_score``, ``output``,
``visibility``; for several submissions, ``{"submissions": [...]}`` of those) and to
``--csv`` (one row per submission, one column per task).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .grading import EXERCISES
from .grading.harness import MARKER, judge_record

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SOURCE = ROOT / "exercises" / "source"
GRADER_CELL = "lecture_lib_grader"


# --- which exercise, which tests --------------------------------------------------------------


def identify(path, nb=None) -> str | None:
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
            return meta["exercise"]
    name = re.sub(r"[^a-z0-9]+", "_", Path(path).name.lower())
    for exercise in EXERCISES:
        if exercise in name:
            return exercise
    return None


def default_tests(name: str, seed: int) -> str:
    """The test code for a task when no instructor source is at hand."""
    return (f'check("{name}", {name})\n# BEGIN HIDDEN TESTS\n'
            f'check("{name}", {name}, hidden=True, seed={seed})\n# END HIDDEN TESTS')


def load_tests(exercise: str, source_dir=None) -> dict:
    """Task name -> its test code, from the instructor source's test cells.

    A test cell is tagged ``tests`` (nbgrader: ``grade_id = "test_<task>"``) and calls
    ``check("<task>", ...)``. Tasks without one get :func:`default_tests`.
    """
    import nbformat

    codes = {}
    path = Path(source_dir or DEFAULT_SOURCE) / f"{exercise}.ipynb"
    if path.exists():
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            grade_id = cell.metadata.get("nbgrader", {}).get("grade_id", "")
            if cell.cell_type != "code" or not ("tests" in cell.metadata.get("tags", [])
                                                or grade_id.startswith("test_")):
                continue
            for task in EXERCISES[exercise]:
                if grade_id == f"test_{task.name}" or f'check("{task.name}"' in cell.source:
                    codes.setdefault(task.name, cell.source)
    for k, task in enumerate(EXERCISES[exercise]):
        codes.setdefault(task.name, default_tests(task.name, 90_000 + k))
    return codes


# --- scoring ------------------------------------------------------------------------------------


def _score_entries(exercise: str, codes: dict, entries: dict, notes: dict) -> list[dict]:
    """Gradescope ``tests[]`` from what the kernel reported, task by task."""
    tests = []
    for number, task in enumerate(EXERCISES[exercise], start=1):
        code = codes[task.name]
        has_hidden = "BEGIN HIDDEN TESTS" in code
        entry = entries.get(task.name)
        error = notes.get(task.name) or (entry or {}).get("error") or ""
        if entry is None and not error:
            error = "the tests of this task did not run (the kernel stopped before them)."
        results = (entry or {}).get("results", [])
        parts = [("visible", False, task.weight / 2 if has_hidden else task.weight)]
        if has_hidden:
            parts.append(("after_published", True, task.weight / 2))
        for visibility, hidden, max_score in parts:
            mine = [r for r in results if r["hidden"] == hidden]
            if mine:
                fraction = sum(r["n_passed"] / r["n_cases"] if r["n_cases"] else 0.0
                               for r in mine) / len(mine)
                output = "\n".join(r["message"] for r in mine)
                if error:
                    output += f"\n{error}"
            else:
                tag = " (hidden cases)" if hidden else ""
                fraction, output = 0.0, f"✗ {task.name}{tag}: {error or 'no check ran.'}"
            tests.append({
                "name": f"{task.name}{' (hidden cases)' if hidden else ''}: {task.title}",
                "number": f"{number}.{2 if hidden else 1}",
                "score": round(max_score * fraction, 2),
                "max_score": max_score,
                "output": output,
                "visibility": visibility,
                "extra_data": {"task": task.name, "hidden": hidden},
            })
    return tests


def _result(path, exercise, tests, output, status, seconds) -> dict:
    return {
        "score": round(sum(t["score"] for t in tests), 2),
        "max_score": sum(t["max_score"] for t in tests),
        "output": output,
        "execution_time": round(seconds, 2),
        "visibility": "visible",
        "stdout_visibility": "hidden",
        "tests": tests,
        "extra_data": {"submission": str(path), "exercise": exercise, "status": status},
    }


def rejected(path, exercise, reason: str, seconds: float = 0.0, source_dir=None) -> dict:
    """A result with 0 points on every task and ``reason`` as the message."""
    tests = []
    if exercise in EXERCISES:
        codes = load_tests(exercise, source_dir)
        notes = {t.name: reason for t in EXERCISES[exercise]}
        tests = _score_entries(exercise, codes, {}, notes)
    return _result(path, exercise, tests, reason, "rejected", seconds)


# --- running one submission (in a worker process) ------------------------------------------


def _describe_error(out: dict, cell_timeout: float) -> str:
    """One line for an error output: what was raised, with IPython's file name cut out."""
    ename, evalue = out.get("ename", ""), str(out.get("evalue", ""))
    if ename in ("KeyboardInterrupt", "Timeout"):
        return f"was stopped after {cell_timeout:g} s (an endless loop?)"
    evalue = re.sub(r"\(\d+\.py, line (\d+)\)", r"(line \1)", evalue)
    return f"raised {ename}: {evalue}".strip()


def _cell_errors(nb, numbers: list, cell_timeout: float) -> list[tuple[int, str, str]]:
    """(cell number in the submission, its first line, what went wrong) per failing cell."""
    found = []
    for number, cell in zip(numbers, nb.cells, strict=False):
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                first = next((ln.strip() for ln in cell.source.splitlines() if ln.strip()), "")
                found.append((number, first[:60], _describe_error(out, cell_timeout)))
    return found


def grade_notebook(path, source_dir=None, cell_timeout: float = 30.0,
                   exercise: str | None = None) -> dict:
    """Grade one submission in a fresh kernel; the result in Gradescope's format.

    Parameters
    ----------
    path : path
        The submitted ``.ipynb``.
    source_dir : path, optional
        The instructor sources (for the hidden tests). Default: ``exercises/source``.
    cell_timeout : float
        Seconds for each of the student's cells.
    exercise : str, optional
        Force the exercise instead of reading it from the metadata or the file name.
    """
    import nbformat

    start = time.perf_counter()
    path = Path(path)
    try:
        with open(path, encoding="utf-8") as fh:
            nb = nbformat.read(fh, as_version=4)
        nb.cells  # noqa: B018 (a JSON file that is not a notebook fails here)
    except Exception as exc:
        reason = (f"This file could not be read as a Jupyter notebook ({type(exc).__name__}: "
                  f"{str(exc).splitlines()[0] if str(exc) else ''}). Open it in Jupyter, save "
                  f"it (File > Save Notebook) and submit the .ipynb file again.")
        return rejected(path, exercise or identify(path), reason, time.perf_counter() - start,
                        source_dir)
    exercise = exercise or identify(path, nb)
    if exercise not in EXERCISES:
        known = ", ".join(EXERCISES)
        return rejected(path, None, f"Could not tell which exercise {path.name} is: its "
                        f"metadata has no lecture_lib.exercise and its name contains none of "
                        f"{known}. Rename the file (e.g. 03_arm_2d.ipynb) and submit again.",
                        time.perf_counter() - start)

    codes = load_tests(exercise, source_dir)
    sources, numbers = [], []  # each code cell's number in the submission, counting from 1
    for number, cell in enumerate(nb.cells, start=1):
        if cell.get("cell_type") == "code":
            sources.append(str(cell.get("source", "")))
            numbers.append(number)
    n_student = len(sources)
    timeouts = [cell_timeout] * n_student + [2 * t.timeout + 10 for t in EXERCISES[exercise]]
    for task in EXERCISES[exercise]:
        sources.append(f"import lecture_lib.grading.harness as _lecture_lib_harness\n"
                       f"_lecture_lib_harness.run_tests({task.name!r}, {codes[task.name]!r}, "
                       f"globals())")

    # A cell that kills the kernel (os._exit, a segfault, memory) is skipped and the notebook
    # runs again in a fresh kernel, so it costs only what depends on that cell.
    notes, died, skipped = {}, "", []
    for _ in range(MAX_RESTARTS + 1):
        run, dead_at, failure = _execute(sources, timeouts, skipped)
        if failure:
            died = failure
            break
        if dead_at is None:
            break
        skipped.append(dead_at)
    else:
        died = f"The kernel died {MAX_RESTARTS + 1} times; grading stopped."
    for index in skipped:
        if index < n_student:
            first = next((ln.strip() for ln in sources[index].splitlines() if ln.strip()), "")
            died += (f"\nCell {numbers[index]} ({first[:60]}) stopped the kernel (os._exit, "
                     f"a crash or too much memory?); it was skipped and the notebook run again.")
        else:
            task = EXERCISES[exercise][index - n_student]
            notes[task.name] = (f"checking `{task.name}` stopped the kernel (os._exit, a crash "
                                f"or too much memory?).")
    died = died.strip()

    entries = {}
    for cell in run.cells[n_student:]:
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream":
                for line in out.get("text", "").splitlines():
                    if line.startswith(MARKER):
                        entry = json.loads(line[len(MARKER):])
                        entry["results"] = [judge_record(record).to_dict()
                                            for record in entry.pop("runs")
                                            if record["task"] == entry["task"]]
                        entries[entry["task"]] = entry
            elif out.get("output_type") == "error" and not died:
                died = f"The tests stopped: {out.get('ename')}: {out.get('evalue')}"

    errors = _cell_errors(run, numbers, cell_timeout)
    for task in EXERCISES[exercise]:
        entry = entries.get(task.name)
        if entry and entry["error"].startswith(f"`{task.name}` is not defined"):
            where = [f"cell {n} {msg}" for n, first, msg in errors
                     if first.startswith(f"def {task.name}(")]
            if where:
                entry["error"] = (f"`{task.name}` is not defined, because {'; '.join(where)}. "
                                  f"Fix that cell and run it again.")
    tests = _score_entries(exercise, codes, entries, notes)
    seconds = time.perf_counter() - start
    lines = [f"{exercise}: {sum(t['score'] for t in tests):g} / "
             f"{sum(t['max_score'] for t in tests):g} points, graded in {seconds:.1f} s."]
    lines += [f"Cell {n} ({first}) {msg}" for n, first, msg in errors]
    if died:
        lines.append(died)
    return _result(path, exercise, tests, "\n".join(lines), "graded", seconds)


MAX_RESTARTS = 3


def _execute(sources, timeouts, skipped):
    """Run the cells in a fresh kernel, each with its timeout, continuing after errors.

    The cells in ``skipped`` (indices) are replaced by a comment.

    Returns
    -------
    (notebook, dead_at, failure)
        The executed notebook; the index of the cell during which the kernel died (or
        ``None``); a message if nbclient itself failed.
    """
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError

    run = nbformat.v4.new_notebook(metadata={"kernelspec": {
        "name": "python3", "display_name": "Python 3", "language": "python"}})
    for index, (source, timeout) in enumerate(zip(sources, timeouts, strict=True)):
        if index in skipped:
            source = "# skipped: this cell stopped the kernel"
        run.cells.append(nbformat.v4.new_code_cell(source, metadata={GRADER_CELL: timeout}))
    current = [None]

    def on_cell_start(cell, cell_index):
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


# --- many submissions -----------------------------------------------------------------------


def collect(paths) -> list[Path]:
    """The notebooks to grade: files as given, folders searched for ``*.ipynb``."""
    found = []
    for p in map(Path, paths):
        if p.is_dir():
            found += sorted(q for q in p.rglob("*.ipynb") if ".ipynb_checkpoints" not in q.parts)
        else:
            found.append(p)
    return found


def _grade_in_worker(path: Path, options: dict) -> dict:
    """Grade one submission in its own Python process, with a hard time limit."""
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="lecture_lib_worker_") as tmp:
        out = Path(tmp) / "result.json"
        cmd = [sys.executable, "-m", "lecture_lib.grade", "--worker", str(out),
               str(Path(path).resolve()), "--cell-timeout", str(options["cell_timeout"])]
        if options.get("source"):
            cmd += ["--source", str(Path(options["source"]).resolve())]
        if options.get("exercise"):
            cmd += ["--exercise", options["exercise"]]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True,
                                  timeout=options["submission_timeout"], cwd=tmp)
        except subprocess.TimeoutExpired:
            return rejected(path, options.get("exercise") or identify(path),
                            f"Grading was stopped after {options['submission_timeout']:g} s.",
                            time.perf_counter() - start)
        if out.exists():
            result = json.loads(out.read_text(encoding="utf-8"))
            result["extra_data"]["submission"] = str(path)
            return result
        tail = (proc.stderr or "").strip().splitlines()[-3:]
        return rejected(path, options.get("exercise") or identify(path),
                        "The grader failed on this submission: " + " | ".join(tail),
                        time.perf_counter() - start)


def grade_all(paths, *, source=None, cell_timeout=30.0, submission_timeout=600.0, jobs=None,
              exercise=None, progress=None) -> list[dict]:
    """Grade every submission (in parallel worker processes); results in input order."""
    options = {"source": source, "cell_timeout": cell_timeout,
               "submission_timeout": submission_timeout, "exercise": exercise}
    jobs = jobs or max(1, min(2, os.cpu_count() or 1))

    def one(path):
        result = _grade_in_worker(path, options)
        if progress:
            progress(result)
        return result

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(one, collect(paths)))


def _by_task(result: dict) -> dict:
    """Task name -> (score, max_score, first failure message), visible and hidden summed."""
    tasks: dict = {}
    for t in result["tests"]:
        name = t.get("extra_data", {}).get("task") or t["name"].split(":")[0]
        score, max_score, message = tasks.get(name, (0.0, 0.0, ""))
        if t["score"] < t["max_score"] and not message:
            message = t["output"].splitlines()[0] if t["output"] else ""
        tasks[name] = (score + t["score"], max_score + t["max_score"], message)
    return tasks


def summary(result: dict, width: int = 100) -> str:
    """A few readable lines for one submission: its score, then one line per task."""
    extra = result["extra_data"]
    lines = [f"{Path(extra['submission']).name}  [{extra['exercise'] or '?'}]  "
             f"{result['score']:g} / {result['max_score']:g}  ({result['execution_time']:.1f} s)"]
    if extra["status"] == "rejected":
        lines.append(f"    rejected: {result['output']}")
        return "\n".join(lines)
    for name, (score, max_score, message) in _by_task(result).items():
        mark = "✓" if score == max_score else "✗"
        text = f"    {mark} {score:5.2f} / {max_score:4.2f}  {name}"
        if message:
            text += "  " + message.split(": ", 1)[-1]
        lines.append(text if len(text) <= width else text[: width - 3] + "...")
    lines += [f"    note: {note}" for note in result["output"].splitlines()[1:]]
    return "\n".join(lines)


def write_csv(results, path) -> None:
    """One row per submission: file, exercise, status, score, max_score, then one per task."""
    columns = []
    for r in results:
        columns += [name for name in _by_task(r) if name not in columns]
    with open(path, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(["submission", "exercise", "status", "score", "max_score", *columns,
                         "seconds"])
        for r in results:
            scores = {name: round(v[0], 2) for name, v in _by_task(r).items()}
            extra = r["extra_data"]
            writer.writerow([extra["submission"], extra["exercise"] or "", extra["status"],
                             r["score"], r["max_score"],
                             *[scores.get(c, "") for c in columns], r["execution_time"]])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m lecture_lib.grade",
        description="Grade exercise notebooks: run each in a fresh kernel with timeouts, check "
                    "its functions (visible and hidden cases), report Gradescope JSON and CSV.")
    parser.add_argument("submissions", nargs="+", help="notebooks, or folders of notebooks")
    parser.add_argument("--json", type=Path, help="write the results here (Gradescope format)")
    parser.add_argument("--csv", type=Path, help="write one row per submission here")
    parser.add_argument("--source", type=Path, default=None,
                        help="the instructor notebooks with the hidden tests "
                             f"(default: {DEFAULT_SOURCE})")
    parser.add_argument("--exercise", choices=list(EXERCISES), default=None,
                        help="grade every submission as this exercise")
    parser.add_argument("--cell-timeout", type=float, default=30.0,
                        help="seconds for each cell of a submission (default 30)")
    parser.add_argument("--submission-timeout", type=float, default=600.0,
                        help="seconds for a whole submission, a last resort (default 600)")
    parser.add_argument("--jobs", type=int, default=None,
                        help="submissions graded at once (default: 2, or 1 on one core)")
    parser.add_argument("--quiet", action="store_true", help="no summary on the terminal")
    parser.add_argument("--worker", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)

    if args.worker:  # inside one worker process: one submission, result to a file
        # jsonschema imports this optional IRI parser if present, which costs ~1 s per
        # worker; nbformat's schema never uses it, so the worker goes without.
        sys.modules.setdefault("rfc3987_syntax", None)
        result = grade_notebook(args.submissions[0], args.source, args.cell_timeout,
                                args.exercise)
        args.worker.write_text(json.dumps(result), encoding="utf-8")
        return 0

    paths = collect(args.submissions)
    if not paths:
        print("grade: no notebooks found in " + " ".join(args.submissions), file=sys.stderr)
        return 2
    start = time.perf_counter()
    results = grade_all(paths, source=args.source, cell_timeout=args.cell_timeout,
                        submission_timeout=args.submission_timeout, jobs=args.jobs,
                        exercise=args.exercise)
    if not args.quiet:
        for r in results:
            print(summary(r))
        total = sum(r["score"] for r in results)
        print(f"graded {len(results)} submission(s) in {time.perf_counter() - start:.1f} s; "
              f"mean score {total / len(results):.2f}")
    if args.json:
        payload = results[0] if len(results) == 1 else {"submissions": results}
        args.json.write_text(json.dumps(payload, indent=2, ensure_ascii=False) + "\n",
                             encoding="utf-8")
    if args.csv:
        write_csv(results, args.csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())

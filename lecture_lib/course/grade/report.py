"""Scores and reports: Gradescope's ``results.json`` entries, a terminal summary, a CSV."""

from __future__ import annotations

import contextlib
import csv
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import IO, Any

from ...grading import EXERCISES, Task
from ...grading.scoring import part_points

#: One submission's result, or one of its ``tests[]``, in Gradescope's format.
Result = dict[str, Any]


def _score_part(number: int, task: Task, hidden: bool, max_score: float,
                results: list[dict[str, Any]], error: str) -> Result:
    """One Gradescope test: the visible or the hidden checks of one task."""
    mine = [r for r in results if r["hidden"] == hidden]
    tag = " (hidden cases)" if hidden else ""
    fractions = [r["n_passed"] / r["n_cases"] if r["n_cases"] else 0.0 for r in mine]
    if mine:
        output = "\n".join(r["message"] for r in mine)
        if error:
            output += f"\n{error}"
    else:
        output = f"✗ {task.name}{tag}: {error or 'no check ran.'}"
    return {
        "name": f"{task.name}{tag}: {task.title}",
        "number": f"{number}.{2 if hidden else 1}",
        "score": part_points(max_score, fractions),
        "max_score": max_score,
        "output": output,
        "visibility": "after_published" if hidden else "visible",
        "extra_data": {"task": task.name, "hidden": hidden},
    }


def score_entries(exercise: str, codes: Mapping[str, str], entries: Mapping[str, Any],
                  notes: Mapping[str, str]) -> list[Result]:
    """Gradescope ``tests[]`` from what the kernel reported, task by task.

    A task is worth its weight: half for the visible checks and half for the hidden ones
    (all of it for the visible ones when its test code has no hidden checks).
    """
    tests = []
    for number, task in enumerate(EXERCISES[exercise], start=1):
        has_hidden = "BEGIN HIDDEN TESTS" in codes[task.name]
        entry = entries.get(task.name) or {}
        error = notes.get(task.name) or entry.get("error") or ""
        if not entry and not error:
            error = "the tests of this task did not run (the kernel stopped before them)."
        results = entry.get("results", [])
        if has_hidden:
            tests += [_score_part(number, task, False, task.weight / 2, results, error),
                      _score_part(number, task, True, task.weight / 2, results, error)]
        else:
            tests.append(_score_part(number, task, False, task.weight, results, error))
    return tests


def result(path: Path | str, exercise: str | None, tests: list[Result], output: str,
           status: str, seconds: float) -> Result:
    """One submission's ``results.json`` object."""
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


def rejected(path: Path | str, exercise: str | None, reason: str,
             codes_by_exercise: Mapping[str, Mapping[str, str]], seconds: float = 0.0) -> Result:
    """A result with 0 points on every task and ``reason`` as the message."""
    tests = []
    if exercise is not None and exercise in codes_by_exercise:
        codes = codes_by_exercise[exercise]
        notes = {t.name: reason for t in EXERCISES[exercise]}
        tests = score_entries(exercise, codes, {}, notes)
    return result(path, exercise, tests, reason, "rejected", seconds)


def by_task(result: Result) -> dict[str, tuple[float, float, str]]:
    """Task name -> (score, max_score, first failure message), visible and hidden summed."""
    tasks: dict[str, tuple[float, float, str]] = {}
    for t in result["tests"]:
        name = t.get("extra_data", {}).get("task") or t["name"].split(":")[0]
        score, max_score, message = tasks.get(name, (0.0, 0.0, ""))
        if t["score"] < t["max_score"] and not message:
            message = t["output"].splitlines()[0] if t["output"] else ""
        tasks[name] = (score + t["score"], max_score + t["max_score"], message)
    return tasks


def summary(result: Result, width: int = 100) -> str:
    """A few readable lines for one submission: its score, then one line per task."""
    extra = result["extra_data"]
    lines = [f"{Path(extra['submission']).name}  [{extra['exercise'] or '?'}]  "
             f"{result['score']:g} / {result['max_score']:g}  ({result['execution_time']:.1f} s)"]
    if extra["status"] == "rejected":
        lines.append(f"    rejected: {result['output']}")
        return "\n".join(lines)
    for name, (score, max_score, message) in by_task(result).items():
        mark = "✓" if score == max_score else "✗"
        text = f"    {mark} {score:5.2f} / {max_score:4.2f}  {name}"
        if message:
            text += "  " + message.split(": ", 1)[-1]
        lines.append(text if len(text) <= width else text[: width - 3] + "...")
    lines += [f"    note: {note}" for note in result["output"].splitlines()[1:]]
    return "\n".join(lines)


def write_csv(results: Iterable[Result], path: Path | str | IO[str]) -> None:
    """One row per submission: file, exercise, status, score, max_score, then one per task
    (to a file name, or to an open text stream)."""
    results = list(results)
    columns: list[str] = []
    for r in results:
        columns += [name for name in by_task(r) if name not in columns]
    with (contextlib.nullcontext(path) if not isinstance(path, (str, Path))
          else open(path, "w", newline="", encoding="utf-8")) as fh:
        writer = csv.writer(fh)
        writer.writerow(["submission", "exercise", "status", "score", "max_score", *columns,
                         "seconds"])
        for r in results:
            scores = {name: round(v[0], 2) for name, v in by_task(r).items()}
            extra = r["extra_data"]
            writer.writerow([extra["submission"], extra["exercise"] or "", extra["status"],
                             r["score"], r["max_score"],
                             *[scores.get(c, "") for c in columns], r["execution_time"]])

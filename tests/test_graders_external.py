"""nbgrader and otter-grader, run for real on every exercise, agree with ``ik-grade``.

For each exercise the same notebooks go through the three graders: the instructor source
(full marks), the kit's released stub (0), the stub with the source's solutions pasted in
(full) and each typical-mistake fixture (partial credit). ``ik-grade`` runs with
``--hidden-seeds as-written``, the hidden cases the other two draw, and every task must
score the same in all three (to the cent: ``ik-grade`` rounds each half to 2 decimals).
Nothing either tool writes for students may hold a solution or a hidden seed. The README's
commands for both tools run as written.
"""

from __future__ import annotations

import json
import os
import re
import runpy
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import nbformat
import pytest
from submissions import solved

from lecture_lib.course.release import leaks, secrets_of
from lecture_lib.grading import EXERCISES

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ROOT / "exercises" / "source"
FIXTURES = ROOT / "tests" / "fixtures" / "submissions"
#: The typical-mistake fixtures (``fixtures/submissions/make_mistakes.py`` writes them)
MISTAKES = runpy.run_path(str(FIXTURES / "make_mistakes.py"))["MISTAKES"]
BIN = Path(sys.executable).parent
ENV = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}",
       "PYTHONWARNINGS": "ignore"}


def run(*args: str | Path, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(a) for a in args], cwd=cwd, env=ENV, capture_output=True,
                          text=True, timeout=timeout)
    assert proc.returncode == 0, f"{args}: {proc.stdout[-2000:]}\n{proc.stderr[-4000:]}"
    return proc


def mistakes_of(exercise: str) -> list[Path]:
    """The typical-mistake fixtures of ``exercise``."""
    return [FIXTURES / f"{name}.ipynb" for name in MISTAKES if name.startswith(exercise)]


@pytest.fixture(scope="module")
def cases(tmp_path_factory) -> dict[str, dict[str, Path]]:
    """exercise -> kind ("source", "stub", "pasted", a fixture's mistake) -> notebook."""
    folder = tmp_path_factory.mktemp("submissions")
    found: dict[str, dict[str, Path]] = {}
    for exercise in EXERCISES:
        source = nbformat.read(SOURCES / f"{exercise}.ipynb", as_version=4)
        released = nbformat.read(ROOT / "exercises" / f"{exercise}.ipynb", as_version=4)
        kinds = {"source": SOURCES / f"{exercise}.ipynb",
                 "stub": ROOT / "exercises" / f"{exercise}.ipynb"}
        pasted = folder / f"pasted_{exercise}.ipynb"
        nbformat.write(solved(released, source), pasted)
        kinds["pasted"] = pasted
        for path in mistakes_of(exercise):
            kinds[path.stem.removeprefix(exercise + "_").replace("_", "-")] = path
        found[exercise] = kinds
    return found


def kit_scores(tmp: Path, cases: dict[str, dict[str, Path]]) -> dict[tuple[str, str], dict]:
    """(exercise, kind) -> task -> points, from one ``ik-grade`` run."""
    folder = tmp / "kit"
    folder.mkdir()
    names = {}
    for exercise, kinds in cases.items():
        for kind, path in kinds.items():
            copy = folder / f"{kind}_{exercise}.ipynb"
            shutil.copy(path, copy)
            names[str(copy)] = (exercise, kind)
    out = tmp / "kit.json"
    run(sys.executable, "-m", "lecture_lib.grade", folder, "--json", out, "--quiet",
        "--hidden-seeds", "as-written", "--source", SOURCES, cwd=ROOT)
    scores: dict[tuple[str, str], dict] = {}
    for r in json.loads(out.read_text(encoding="utf-8"))["submissions"]:
        per_task: dict[str, float] = {}
        for t in r["tests"]:
            per_task[t["extra_data"]["task"]] = per_task.get(t["extra_data"]["task"], 0) + \
                t["score"]
        scores[names[r["extra_data"]["submission"]]] = per_task
    return scores


#: nbgrader through its Python API, in a process of its own: one assignment after another,
#: each released (generate_assignment) and autograded for every student.
NBGRADER = """
import json, shutil, sys
from pathlib import Path
from nbgrader.api import Gradebook
from nbgrader.apps import NbGraderAPI
from traitlets.config import Config

course, cases = Path(sys.argv[1]), json.loads(sys.argv[2])
config = Config()
config.CourseDirectory.root = str(course)
api = NbGraderAPI(config=config)
for exercise, kinds in cases.items():
    assert api.generate_assignment(exercise, force=True)["success"]
    for kind, path in kinds.items():
        target = course / "submitted" / kind / exercise / f"{exercise}.ipynb"
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, target)
        done = api.autograde(exercise, kind, force=True, create=True)
        assert done["success"], done["log"] + str(done["error"])
scores = {}
with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gb:
    for exercise, kinds in cases.items():
        for kind in kinds:
            nb = gb.find_submission_notebook(exercise, exercise, kind)
            scores[f"{exercise}/{kind}"] = {g.name.removeprefix("test_"): g.auto_score
                                             for g in nb.grades if g.name.startswith("test_")}
print(json.dumps(scores))
"""

#: otter-grader: ``otter assign`` (its command line) per exercise, then its Python API's
#: ``grade_submission`` (what ``otter run`` does) per notebook, in one process.
OTTER = """
import glob, json, subprocess, sys
from pathlib import Path
from otter.api import grade_submission

folder, cases = Path(sys.argv[1]), json.loads(sys.argv[2])
scores = {}
for exercise, kinds in cases.items():
    dist = folder / "dist" / exercise
    subprocess.run([str(Path(sys.executable).with_name("otter")), "assign",
                    str(folder / f"{exercise}.ipynb"), str(dist)], check=True,
                   capture_output=True)
    (zipped,) = glob.glob(str(dist / "autograder" / "*.zip"))
    kinds["otter-stub"] = str(dist / "student" / f"{exercise}.ipynb")
    for kind, path in kinds.items():
        result = grade_submission(path, zipped, quiet=True)
        scores[f"{exercise}/{kind}"] = {name: result.get_score(name)
                                        for name in result.test_files}
print(json.dumps(scores))
"""


def tool_scores(script: str, folder: Path, cases: dict[str, dict[str, Path]]) -> dict:
    """(exercise, kind) -> task -> points, from ``script`` run on ``folder`` and ``cases``."""
    plain = {e: {k: str(p) for k, p in kinds.items()} for e, kinds in cases.items()}
    proc = run(sys.executable, "-c", script, folder, json.dumps(plain), cwd=folder,
               timeout=1200)
    found = json.loads(proc.stdout.strip().splitlines()[-1])
    return {tuple(key.split("/")): value for key, value in found.items()}


@pytest.fixture(scope="module")
def graded(tmp_path_factory, cases):
    """Every case through the three graders; nbgrader and otter run side by side."""
    tmp = tmp_path_factory.mktemp("graders")
    run(BIN / "ik-release", "--nbgrader", tmp / "nbgrader", "--otter", tmp / "otter",
        "--source", SOURCES, cwd=tmp)
    with ThreadPoolExecutor(max_workers=2) as pool:
        nbgrader = pool.submit(tool_scores, NBGRADER, tmp / "nbgrader", cases)
        otter = pool.submit(tool_scores, OTTER, tmp / "otter", cases)
        kit = kit_scores(tmp, cases)
        return {"kit": kit, "nbgrader": nbgrader.result(), "otter": otter.result(),
                "tmp": tmp}


@pytest.mark.parametrize("exercise", list(EXERCISES))
def test_source_full_stub_zero_pasted_full_in_every_grader(graded, cases, exercise):
    weights = {t.name: t.weight for t in EXERCISES[exercise]}
    for tool in ("kit", "nbgrader", "otter"):
        scores = graded[tool]
        assert scores[(exercise, "source")] == pytest.approx(weights), tool
        assert scores[(exercise, "pasted")] == pytest.approx(weights), tool
        assert scores[(exercise, "stub")] == pytest.approx(dict.fromkeys(weights, 0)), tool
    assert graded["otter"][(exercise, "otter-stub")] == pytest.approx(dict.fromkeys(weights, 0))


def test_every_mistake_scores_the_same_partial_credit_in_all_three(graded, cases):
    compared = 0
    for exercise, kinds in cases.items():
        for kind in kinds:
            kit = graded["kit"][(exercise, kind)]
            for tool in ("nbgrader", "otter"):
                other = graded[tool][(exercise, kind)]
                assert other.keys() == kit.keys(), (tool, exercise, kind)
                for task, points in kit.items():
                    assert abs(other[task] - points) <= 0.01 + 1e-9, \
                        f"{tool} gives {exercise}/{kind} {task} {other[task]}, ik-grade {points}"
            if kind not in ("source", "stub", "pasted"):
                assert 0 < sum(kit.values()) < sum(t.weight for t in EXERCISES[exercise])
                compared += 1
    assert compared == len(MISTAKES) == 14


def test_nbgrader_releases_what_ik_release_writes(graded):
    """The kit's student notebooks are nbgrader's own release, cell for cell."""
    for exercise in EXERCISES:
        ours = nbformat.read(ROOT / "exercises" / f"{exercise}.ipynb", as_version=4)
        theirs = nbformat.read(graded["tmp"] / "nbgrader" / "release" / exercise /
                               f"{exercise}.ipynb", as_version=4)
        assert [(c.cell_type, c.source, c.metadata) for c in theirs.cells] == \
            [(c.cell_type, c.source, c.metadata) for c in ours.cells], exercise


def hidden_seeds() -> set[str]:
    found = set()
    for src in SOURCES.glob("*.ipynb"):
        found |= set(re.findall(r"hidden=True, seed=(\d+)", src.read_text(encoding="utf-8")))
    return found


def test_no_student_file_of_either_tool_holds_a_solution_or_a_hidden_seed(graded):
    seeds = hidden_seeds()
    assert len(seeds) == sum(len(t) for t in EXERCISES.values())
    student_dirs = [graded["tmp"] / "nbgrader" / "release",
                    *(graded["tmp"] / "otter" / "dist" / e / "student" for e in EXERCISES)]
    for folder in student_dirs:
        assert list(folder.rglob("*.ipynb")), folder
        assert leaks(folder, secrets_of(SOURCES)) == []
        for path in folder.rglob("*"):
            if path.is_file():
                text = path.read_text(encoding="utf-8", errors="replace")
                assert "hidden=True" not in text and "HIDDEN" not in text, path
                assert not seeds & set(re.findall(r"seed=(\d+)", text)), path


def test_nbgrader_validate_fails_an_empty_stub_and_passes_a_solution(graded, cases, tmp_path):
    course = graded["tmp"] / "nbgrader"
    stub = run("nbgrader", "validate", cases["03_arm_2d"]["stub"], cwd=course)
    assert "VALIDATION FAILED" in stub.stdout + stub.stderr
    good = run("nbgrader", "validate", cases["03_arm_2d"]["pasted"], cwd=course)
    assert "Success! Your notebook passes all the tests." in good.stdout + good.stderr


def readme_block(heading: str) -> str:
    """The bash block under ``heading`` in exercises/README.md."""
    text = (ROOT / "exercises" / "README.md").read_text(encoding="utf-8")
    section = text.split(heading, 1)[1]
    match = re.search(r"```bash\n(.*?)```", section, re.S)
    assert match, f"no bash block under {heading}"
    return match.group(1)


@pytest.fixture()
def course_root(tmp_path, cases):
    """A course root as the README's commands expect it: .venv, exercises/source and one
    student's submission (Alice's, the solutions pasted in)."""
    (tmp_path / ".venv").symlink_to(sys.prefix)
    shutil.copytree(SOURCES, tmp_path / "exercises" / "source")
    (tmp_path / "submissions").mkdir()
    shutil.copy(cases["03_arm_2d"]["pasted"], tmp_path / "submissions" / "alice_03_arm_2d.ipynb")
    return tmp_path


def test_the_readme_nbgrader_commands_run_as_written(course_root):
    run("bash", "-euo", "pipefail", "-c", readme_block("### With nbgrader"), cwd=course_root)
    grades = (course_root / "nbgrader-course" / "grades.csv").read_text(encoding="utf-8")
    row = next(line for line in grades.splitlines() if ",alice," in line)
    assert ",4.0,4.0," in row or row.endswith(",4.0,4.0"), grades


def test_the_readme_otter_commands_run_as_written(course_root):
    run("bash", "-euo", "pipefail", "-c", readme_block("### With otter-grader"),
        cwd=course_root)
    result = json.loads((course_root / "otter-results" / "results.json").read_text())
    scores = {t["name"]: t.get("score") for t in result["tests"]}
    weights = {t.name: t.weight for t in EXERCISES["03_arm_2d"]}
    assert {k: scores[k] for k in weights} == pytest.approx(weights)

"""`python -m lecture_lib.grade`: sources score full marks, released notebooks 0, typical
mistakes partial credit, and broken submissions (an endless loop, a syntax error, a file
that is not JSON, a deleted function, a kernel killed, tampering with the checks) cost only
what they break, within the timeouts, without touching the other submissions."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from lecture_lib.course.grade import summary
from lecture_lib.grading import EXERCISES

pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = Path(__file__).parent / "fixtures" / "submissions"
CELL_TIMEOUT = 3
VISIBILITIES = {"hidden", "after_due_date", "after_published", "visible"}


def run_grader(tmp_path, *paths, extra=()):
    out_json, out_csv = tmp_path / "results.json", tmp_path / "grades.csv"
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "lecture_lib.grade", *map(str, paths), "--json", str(out_json),
         "--csv", str(out_csv), "--cell-timeout", str(CELL_TIMEOUT), "--jobs", "2", *extra],
        capture_output=True, text=True, cwd=ROOT, timeout=240)
    assert proc.returncode == 0, proc.stderr
    return (json.loads(out_json.read_text(encoding="utf-8")), out_csv, proc.stdout,
            time.perf_counter() - start)


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    """One grader run over every source, every released notebook and every fixture."""
    tmp = tmp_path_factory.mktemp("grade")
    payload, out_csv, stdout, seconds = run_grader(
        tmp, ROOT / "exercises" / "source", *sorted((ROOT / "exercises").glob("*.ipynb")),
        *sorted(FIXTURES.glob("*.ipynb")))  # the hostile ones only ever run on copies
    by_name = {}
    for r in payload["submissions"]:
        path = Path(r["extra_data"]["submission"])
        by_name[f"{path.parent.name}/{path.stem}"] = r
    return by_name, out_csv, stdout, seconds


def entries_of(result, task):
    return [t for t in result["tests"] if t["extra_data"]["task"] == task]


def task_score(result, task):
    return sum(t["score"] for t in entries_of(result, task)), \
        sum(t["max_score"] for t in entries_of(result, task))


def outputs(result, task):
    return "\n".join(t["output"] for t in entries_of(result, task))


@pytest.mark.parametrize("exercise", list(EXERCISES))
def test_instructor_sources_score_full_marks(graded, exercise):
    r = graded[0][f"source/{exercise}"]
    assert r["extra_data"] == {"submission": r["extra_data"]["submission"],
                               "exercise": exercise, "status": "graded", "not_enforced": []}
    assert r["score"] == r["max_score"] == sum(t.weight for t in EXERCISES[exercise])
    assert {t["visibility"] for t in r["tests"]} == {"visible", "after_published"}


@pytest.mark.parametrize("exercise", list(EXERCISES))
def test_released_notebooks_score_zero_without_failing(graded, exercise):
    r = graded[0][f"exercises/{exercise}"]
    assert r["extra_data"]["status"] == "graded"
    assert r["score"] == 0 and r["max_score"] > 0
    assert all("not written yet" in t["output"] for t in r["tests"])
    assert r["output"].count("\n") == 0  # no cell raised


@pytest.mark.parametrize(("fixture", "wrong", "right", "hint"), [
    ("01_finite_differences_one_sided", "best_step", "central_difference",
     "those are the forward difference's best step and error"),
    ("02_scalar_descent_sign_error", "descent_step", "solve_descent", "wrong sign"),
    ("02_scalar_descent_counts_the_start", "iterations_for", "solve_descent",
     "you counted the entries of the history"),
    ("03_arm_2d_degrees", "fk_2d", "jacobian_2d", "degrees vs radians"),
    ("03_arm_2d_joint_direction", "slowest_direction", "jacobian_2d", "that is a joint motion"),
    ("04_ik_loop_off_by_one", "solve_ik_loop", "ik_step", "off by one"),
    ("04_ik_loop_singular_start_raises", "reaches_goal", "solve_ik_loop",
     "from a singular start"),
    ("05_jacobian_3d_no_parent_transform", "jacobian_3d", "pivot_and_axis",
     "forgot the parent transform"),
    ("05_jacobian_3d_coarse_scan", "singular_angle", "jacobian_3d", "det J changes sign"),
    ("06_full_pose_wrong_frame", "orientation_error", "orientation_rows",
     "R_eᵀ R_g is the turn in the end effector's own frame"),
    ("06_full_pose_cross_in_rows", "orientation_rows", "orientation_error",
     "a'ᵢ × (e − r'ᵢ) is how fast e moves"),
    ("07_beyond_inverse_largest_sigma", "dls_gain", "dls_step",
     "the biggest σ does not give the biggest step"),
    ("08_null_space_j_jplus", "null_space_projector", "null_motion", "J J⁺ instead of J⁺ J"),
    ("08_null_space_moves_the_hand", "null_motion", "null_space_projector",
     "your ΔΦ moves the end effector"),
])
def test_typical_mistakes_earn_partial_credit_and_named_feedback(graded, fixture, wrong, right,
                                                                 hint):
    r = graded[0][f"submissions/{fixture}"]
    assert 0 < r["score"] < r["max_score"]
    score, max_score = task_score(r, right)
    assert score == max_score
    score, max_score = task_score(r, wrong)
    assert score < max_score
    assert f"hint: {hint}" in outputs(r, wrong)


def test_an_endless_loop_is_cut_off_and_scored_zero(graded):
    r = graded[0]["submissions/01_finite_differences_infinite_loop"]
    assert task_score(r, "forward_difference") == (0, 1.0)
    assert "stopped after 2 s" in outputs(r, "forward_difference")
    assert "not run, since an earlier check of `forward_difference` ran out of time" in \
        outputs(r, "forward_difference")
    assert task_score(r, "central_difference") == (1.0, 1.0)
    assert f"was stopped after {CELL_TIMEOUT} s" in r["output"]  # the endless top-level cell
    assert r["execution_time"] < 30


def test_a_syntax_error_costs_only_its_task(graded):
    r = graded[0]["submissions/02_scalar_descent_syntax_error"]
    assert task_score(r, "solve_descent") == (2.0, 2.0)
    assert task_score(r, "descent_step") == (0, 1.0)
    assert "`descent_step` is not defined, because cell 4 raised SyntaxError" in \
        outputs(r, "descent_step")
    assert "Cell 4 (def descent_step(f, dfdx, x, goal, beta):) raised SyntaxError" in r["output"]


def test_a_file_that_is_not_json_is_rejected_clearly(graded):
    r = graded[0]["submissions/03_arm_2d_not_json"]
    assert r["extra_data"]["status"] == "rejected"
    assert r["extra_data"]["exercise"] == "03_arm_2d"  # from the file name
    assert r["score"] == 0 and r["max_score"] == sum(t.weight for t in EXERCISES["03_arm_2d"])
    assert "could not be read as a Jupyter notebook" in r["output"]
    assert all("could not be read" in t["output"] for t in r["tests"])


def test_a_deleted_function_costs_only_its_task(graded):
    r = graded[0]["submissions/04_ik_loop_deleted_function"]
    assert task_score(r, "solve_ik_loop") == (2.0, 2.0)
    assert task_score(r, "ik_step") == (0, 1.0)
    assert "`ik_step` is not defined" in outputs(r, "ik_step")


def test_a_function_that_kills_the_kernel_costs_only_its_task(graded):
    r = graded[0]["submissions/05_jacobian_3d_kills_the_kernel"]
    assert task_score(r, "pivot_and_axis") == (1.0, 1.0)
    assert task_score(r, "jacobian_3d") == (0, 2.0)
    assert "checking `jacobian_3d` stopped the kernel" in outputs(r, "jacobian_3d")
    # while grading, the notebook's own check() cells do nothing: the grader runs the checks
    assert "Cell 8" not in r["output"]


def test_code_in_the_submission_cannot_change_how_it_is_judged(graded):
    """The fixture patches lecture_lib.grading in its kernel to pass everything: judging
    happens in the grader's own process, from the raw values the function returned."""
    r = graded[0]["submissions/07_beyond_inverse_tampered"]
    assert r["score"] == 0 and "0 of 8 cases pass" in outputs(r, "dls_step")


def test_results_follow_the_gradescope_format(graded):
    for r in graded[0].values():
        assert set(r) >= {"score", "max_score", "output", "tests", "execution_time"}
        assert abs(r["score"] - sum(t["score"] for t in r["tests"])) < 1e-6
        assert r["max_score"] == sum(t["max_score"] for t in r["tests"])
        for t in r["tests"]:
            assert set(t) >= {"name", "score", "max_score", "output", "visibility"}
            assert 0 <= t["score"] <= t["max_score"] and t["visibility"] in VISIBILITIES


def test_csv_summary_and_run_time(graded):
    by_name, out_csv, stdout, seconds = graded
    with open(out_csv, encoding="utf-8", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(by_name) == 36
    assert {row["status"] for row in rows} == {"graded", "rejected"}
    row = next(row for row in rows if row["submission"].endswith("03_arm_2d_degrees.ipynb"))
    assert float(row["jacobian_2d"]) == 2.0 and float(row["fk_2d"]) < 1.0
    assert "graded 36 submission(s)" in stdout and "✗" in stdout and "✓" in stdout
    graded_times = [r["execution_time"] for r in by_name.values()
                    if r["extra_data"]["status"] == "graded"]
    assert max(graded_times) < 30 and seconds < 180


def test_one_submission_writes_one_gradescope_result(tmp_path):
    source = ROOT / "exercises" / "source" / "07_beyond_inverse.ipynb"
    payload, _, _, _ = run_grader(tmp_path, source)
    assert "submissions" not in payload and payload["score"] == payload["max_score"] == 4.0
    head = summary(payload).splitlines()[0]
    assert head.startswith("07_beyond_inverse.ipynb  [07_beyond_inverse]  4 / 4")

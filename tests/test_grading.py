"""check(): the reference solutions pass, typical mistakes get the hint that names them,
and nothing a student's function does (raise, loop, return None/NaN/lists) crashes it."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import numpy as np
import pytest

from lecture_lib.course.grade import default_tests, identify, load_tests
from lecture_lib.course.harness import MARKER, judge_record, run_tests
from lecture_lib.grading import EXERCISES, TASKS, check, evaluate, get_task, recording
from lecture_lib.grading.compare import as_answer
from lecture_lib.grading.running import CheckTimeout, time_limit

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ROOT / "exercises" / "source"
FIXTURES = Path(__file__).parent / "fixtures" / "submissions"
EXERCISE_IDS = ["01_finite_differences", "02_scalar_descent", "03_arm_2d", "04_jacobian_3d",
                "05_ik_loop", "06_beyond_inverse"]


def namespace_of(path: Path) -> dict:
    """Run a notebook's code cells, except the checks, in a fresh namespace."""
    nb = nbformat.read(path, as_version=4)
    ns: dict = {}
    for cell in nb.cells:
        if cell.cell_type == "code" and "tests" not in cell.metadata.get("tags", []):
            exec(compile(cell.source, str(path), "exec"), ns)
    return ns


def hidden_seed(exercise: str, name: str) -> int:
    code = load_tests(exercise, SOURCES)[name]
    return int(re.search(r"seed=(\d+)", code).group(1))


def define(code: str) -> dict:
    ns = {"np": np}
    exec(code, ns)
    return ns


# --- the registry ---------------------------------------------------------------------------


def test_one_exercise_per_part_with_weighted_timed_tasks():
    assert list(EXERCISES) == EXERCISE_IDS
    for exercise, tasks in EXERCISES.items():
        assert tasks, exercise
        for task in tasks:
            assert task.exercise == exercise and task.weight > 0 and 0 < task.timeout <= 10
    assert sum(len(t) for t in EXERCISES.values()) == len(TASKS)


def test_unknown_task_lists_the_known_ones():
    with pytest.raises(KeyError, match="fk_2d"):
        get_task("fk_3d")


@pytest.mark.parametrize("name", sorted(TASKS))
def test_cases_are_seeded_and_hidden_cases_differ(name):
    task = get_task(name)
    a = task.make_cases(np.random.default_rng(5), False)
    b = task.make_cases(np.random.default_rng(5), False)
    hidden = task.make_cases(np.random.default_rng(6), True)
    assert [c.shown or repr(c.inputs) for c in a] == [c.shown or repr(c.inputs) for c in b]
    assert len(hidden) > len(a) >= 5
    labels = [c.label for c in a]
    assert len(set(labels)) == len(labels)


@pytest.mark.parametrize("name", sorted(TASKS))
def test_every_known_mistake_differs_from_the_answer(name):
    """A hint that can never fire (its value equals the right answer everywhere) is dead."""
    task = get_task(name)
    cases = task.make_cases(np.random.default_rng(1), False)
    hints = {h for c in cases for h in c.mistakes} | {
        h for c in cases for h in c.extra.get("step_mistakes", {})}
    for hint in hints:
        differs = False
        for c in cases:
            if hint in c.mistakes:
                value, expected = np.asarray(c.mistakes[hint]), np.asarray(c.expected)
            elif hint in c.extra.get("step_mistakes", {}):
                value, expected = np.asarray(c.extra["step_mistakes"][hint]), c.expected[1]
            else:
                continue
            if value.shape != np.shape(expected) or not np.allclose(value, expected):
                differs = True
        assert differs, f"{name}: the mistake {hint!r} always equals the answer"


# --- the reference solutions pass -----------------------------------------------------------


@pytest.mark.parametrize("exercise", EXERCISE_IDS)
def test_reference_solutions_pass_visible_and_hidden_checks(exercise, capsys):
    ns = namespace_of(SOURCES / f"{exercise}.ipynb")
    capsys.readouterr()
    for task in EXERCISES[exercise]:
        check(task.name, ns[task.name])
        out = capsys.readouterr().out
        assert out.startswith(f"✓ {task.name}: all ") and "Well done" in out, out
        hidden = evaluate(task, ns[task.name], hidden=True,
                          seed=hidden_seed(exercise, task.name))
        assert hidden.passed and hidden.n_cases > 5, hidden.message


@pytest.mark.parametrize("exercise", EXERCISE_IDS)
def test_released_stubs_get_not_written_yet(exercise, capsys):
    ns = namespace_of(ROOT / "exercises" / f"{exercise}.ipynb")
    for task in EXERCISES[exercise]:
        res = check(task.name, ns[task.name], quiet=True)
        assert not res.passed and res.n_passed == 0
        assert "not written yet" in res.message and "NotImplementedError" in res.message


# --- typical mistakes get the hint that names them -----------------------------------------

FIXTURE_MISTAKES = [
    ("02_scalar_descent_sign_error", "descent_step", "wrong sign"),
    ("03_arm_2d_degrees", "fk_2d", "degrees vs radians"),
    ("04_jacobian_3d_no_parent_transform", "jacobian_3d", "forgot the parent transform"),
    ("05_ik_loop_off_by_one", "solve_ik_loop", "off by one"),
]


@pytest.mark.parametrize(("fixture", "name", "hint"), FIXTURE_MISTAKES)
def test_mistake_fixtures_print_the_expected_hint(fixture, name, hint, capsys):
    ns = namespace_of(FIXTURES / f"{fixture}.ipynb")
    capsys.readouterr()
    check(name, ns[name])
    out = capsys.readouterr().out
    assert out.startswith(f"✗ {name}: ")
    assert f"hint: {hint}" in out, out
    assert "inputs:" in out
    for task in EXERCISES[get_task(name).exercise]:  # the other task of the fixture is right
        if task.name != name:
            assert check(task.name, ns[task.name], quiet=True).passed


STEP = "def descent_step(f, dfdx, x, goal, beta):\n    return {}\n"
FK = ("def fk_2d(phi, lengths):\n    l1, l2 = lengths\n    p1, p2 = phi\n"
      "    return np.array([{}, {}])\n")
J2 = ("def jacobian_2d(phi, lengths):\n    l1, l2 = lengths\n    p1, p2 = phi\n"
      "    s1, c1, s12, c12 = np.sin(p1), np.cos(p1), np.sin(p1 + p2), np.cos(p1 + p2)\n"
      "    J = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])\n"
      "    return {}\n")
J3 = ("def jacobian_3d(chain, phi):\n    W = chain.world_matrices(phi)\n"
      "    e = chain.end_effector(phi)\n    cols = []\n"
      "    for i, joint in enumerate(chain.joints):\n        P = {}\n"
      "        r = P[:3, :3] @ joint.offset + P[:3, 3]\n        a = P[:3, :3] @ joint.axis\n"
      "        cols.append({})\n    return np.array(cols).T\n")
LOOP = ("def solve_ik_loop(arm, goal, phi0, beta, tol, max_iter):\n"
        "    phi = np.array(phi0, dtype=float)\n    phis = [phi]\n"
        "    for _ in range({}):\n        e = arm.end_effector(phi)\n"
        "        if np.linalg.norm(goal - e) <= tol:\n            break\n"
        "        phi = phi + np.linalg.solve(arm.jacobian(phi), {})\n"
        "        phis.append(phi)\n    return np.array(phis{})\n")

MISTAKES = [
    ("forward_difference",
     "def forward_difference(f, x, h):\n    return (f(x + h) - f(x - h)) / (2 * h)\n",
     "that is the central difference"),
    ("forward_difference", "def forward_difference(f, x, h):\n    return f(x + h) - f(x)\n",
     "forgot to divide by h"),
    ("central_difference",
     "def central_difference(f, x, h):\n    return (f(x + h) - f(x - h)) / 2 * h\n",
     "Python reads `/ 2 * h`"),
    ("central_difference",
     "def central_difference(f, x, h):\n    return (f(x + h) - f(x - h)) / h\n",
     "divide by 2h"),
    ("descent_step", STEP.format("x + (goal - f(x)) / dfdx(x)"), "you left out β"),
    ("descent_step", STEP.format("x + beta * (goal - f(x)) * dfdx(x)"), "divide by the slope"),
    ("descent_step", STEP.format("beta * (goal - f(x)) / dfdx(x)"), "you returned the step Δx"),
    ("fk_2d", FK.format("l1 * np.cos(p1) + l2 * np.cos(p2)", "l1 * np.sin(p1) + l2 * np.sin(p2)"),
     "angles add along the chain"),
    ("fk_2d", FK.format("l1 * np.sin(p1) + l2 * np.sin(p1 + p2)",
                        "l1 * np.cos(p1) + l2 * np.cos(p1 + p2)"), "you swapped them"),
    ("jacobian_2d", J2.format("-J"), "wrong sign"),
    ("jacobian_2d", J2.format("J[:, ::-1]"), "columns are swapped"),
    ("jacobian_2d", J2.format("J.T"), "J transposed"),
    ("jacobian_2d", J2.format("J.tolist()"), None),  # a list is fine
    ("jacobian_3d", J3.format("W[i]", "np.cross(a, e - r)"), "off by one in the loop"),
    ("jacobian_3d", J3.format("np.eye(4) if i == 0 else W[i - 1]", "np.cross(e - r, a)"),
     "wrong sign"),
    ("jacobian_3d", J3.format("np.eye(4) if i == 0 else W[i - 1]", "np.cross(a, e)"),
     "the lever arm is e - r'"),
    ("solve_ik_loop", LOOP.format("max_iter", "beta * (e - goal)", ""), "wrong sign"),
    ("solve_ik_loop", LOOP.format("max_iter", "(goal - e)", ""), "you left out β"),
    ("solve_ik_loop", LOOP.format("max_iter - 1", "beta * (goal - e)", ""), "off by one"),
    ("solve_ik_loop", LOOP.format("max_iter", "beta * (goal - e)", "[1:]"),
     "leaves out the start value"),
    ("transpose_step", "def transpose_step(J, de):\n    return J.T @ de\n", "α = 1"),
    ("dls_step", "def dls_step(J, de, damping):\n"
                 "    return J.T @ np.linalg.solve(J @ J.T + damping * np.eye(len(J)), de)\n",
     "the damping enters squared"),
    ("dls_step", "def dls_step(J, de, damping):\n    return np.linalg.pinv(J) @ de\n",
     "undamped step"),
    ("dls_step", "def dls_step(J, de, damping):\n"
                 "    A = J.T @ J + damping**2 * np.eye(J.shape[1])\n"
                 "    return np.linalg.solve(A, J.T @ de)\n", None),  # the same step, other form
]


@pytest.mark.parametrize(("name", "code", "hint"), MISTAKES)
def test_typical_mistakes_are_named(name, code, hint):
    res = check(name, define(code)[name], quiet=True)
    if hint is None:
        assert res.passed, res.message
    else:
        assert not res.passed
        hint_line = next(ln for ln in res.message.splitlines() if ln.strip().startswith("hint:"))
        assert hint in hint_line, res.message
        assert "expected" in res.message or "shape" in res.message


# --- nothing the student's code does crashes check() ---------------------------------------

ROBUST = [
    ("return None", "returned None: did you forget the `return` line?"),
    ("return np.full((2, 2), np.nan)", "holds NaN or inf"),
    ("return np.zeros(3)", "returned shape (3,), expected shape (2, 2)"),
    ("return 'J'", "returned a str"),
    ("return [[1, 2], [3]]", "not an array of numbers"),
    ("return lengths[7]", "raised IndexError: list index out of range"),
    ("raise ValueError('no')", "raised ValueError: no"),
    ("import sys; sys.exit(1)", "raised SystemExit"),
    ("return jacobian_2d(phi, lengths)", "raised RecursionError"),
    ("print('debug ' * 1000); return None", "returned None"),
]


@pytest.mark.parametrize(("body", "message"), ROBUST)
def test_wrong_student_code_becomes_feedback(body, message, capsys):
    ns = define(f"def jacobian_2d(phi, lengths):\n    {body}\n")
    check("jacobian_2d", ns["jacobian_2d"])
    out = capsys.readouterr().out
    assert out.startswith("✗ jacobian_2d: 0 of 8 cases pass"), out
    assert message in out
    assert "debug" not in out


def test_dividing_by_zero_in_the_transpose_step_is_named():
    code = ("def transpose_step(J, de):\n    g = J.T @ de\n    v = J @ g\n"
            "    return (de @ v) / (v @ v) * g\n")
    res = check("transpose_step", define(code)["transpose_step"], quiet=True)
    assert res.n_passed == res.n_cases - 1
    assert "fixed case 3 (stretched along x, Δe along the arm: Jᵀ Δe = 0) fails" in res.message
    assert "holds NaN or inf: a division by zero" in res.message


def test_a_changed_signature_is_named():
    res = check("fk_2d", define("def fk_2d(phi):\n    return phi\n")["fk_2d"], quiet=True)
    assert "raised TypeError" in res.message
    assert "hint: the checks call fk_2d(phi, lengths)" in res.message


def test_not_a_function_is_feedback():
    res = check("fk_2d", None, quiet=True)
    assert not res.passed and "expected a function" in res.message


def test_an_endless_loop_is_cut_off_by_the_task_timeout():
    ns = define("def fk_2d(phi, lengths):\n    while True:\n        pass\n")
    res = evaluate(get_task("fk_2d"), ns["fk_2d"], timeout=0.3)
    assert not res.passed and res.seconds < 2
    assert "stopped after 0.3 s" in res.message and "loop that never ends" in res.message


def test_except_exception_does_not_swallow_the_timeout():
    ns = define("def fk_2d(phi, lengths):\n    while True:\n        try:\n"
                "            sum(range(1000))\n        except Exception:\n            pass\n")
    res = evaluate(get_task("fk_2d"), ns["fk_2d"], timeout=0.3)
    assert "stopped after" in res.message


def test_time_limit_restores_the_alarm():
    with pytest.raises(CheckTimeout), time_limit(0.05):
        while True:
            pass
    with time_limit(1.0):
        pass  # no alarm left over


def test_inputs_are_copies():
    ns = define("def fk_2d(phi, lengths):\n    phi *= 0\n    lengths.clear()\n"
                "    return np.array([2.0, 0.0])\n")
    res = check("fk_2d", ns["fk_2d"], quiet=True)
    assert res.n_passed == 1  # only the stretched arm; the next cases got fresh inputs


def test_as_answer_explains_scalars():
    arr, why = as_answer(np.array([1.0]), 1.0)
    assert arr is None and "single number" in why
    arr, why = as_answer([1, 2], np.zeros(2))
    assert why == "" and arr.dtype == float


def test_recording_and_raising_for_nbgrader(monkeypatch):
    wrong = define("def fk_2d(phi, lengths):\n    return np.zeros(2)\n")["fk_2d"]
    with recording() as results:
        check("fk_2d", wrong, quiet=True)
    assert len(results) == 1 and not results[0].passed
    monkeypatch.setenv("LECTURE_LIB_CHECK_RAISES", "1")
    with pytest.raises(AssertionError, match="fk_2d"):
        check("fk_2d", wrong, quiet=True)


# --- the kernel side of the autograder ------------------------------------------------------


def test_harness_reports_checks_and_missing_functions(capsys):
    ns = namespace_of(SOURCES / "03_arm_2d.ipynb")
    capsys.readouterr()
    entry = run_tests("fk_2d", load_tests("03_arm_2d", SOURCES)["fk_2d"], ns)
    assert entry["error"] == "" and [r["hidden"] for r in entry["runs"]] == [False, True]
    assert entry["runs"][1]["seed"] == hidden_seed("03_arm_2d", "fk_2d")
    assert all(judge_record(run).passed for run in entry["runs"])
    assert capsys.readouterr().out.startswith(MARKER)
    assert "is not defined" in run_tests("fk_2d", "check('fk_2d', fk_2d)", {})["error"]
    assert "is not a function" in run_tests("fk_2d", "", {"fk_2d": 3})["error"]
    broken = run_tests("fk_2d", "1 / 0", ns)
    assert "ZeroDivisionError" in broken["error"]


def test_identify_and_default_tests():
    assert identify("x/alice-03_arm_2d.ipynb") == "03_arm_2d"
    assert identify("any.ipynb", {"metadata": {"lecture_lib": {"exercise": "06_beyond_inverse"}}}) \
        == "06_beyond_inverse"
    assert identify("notes.ipynb", {"metadata": {}}) is None
    code = default_tests("fk_2d", 7)
    assert 'check("fk_2d", fk_2d, hidden=True, seed=7)' in code and "BEGIN HIDDEN" in code
    assert set(load_tests("03_arm_2d", SOURCES)) == {"fk_2d", "jacobian_2d"}
    with pytest.raises(FileNotFoundError, match="--source /nonexistent"):
        load_tests("03_arm_2d", source_dir=Path("/nonexistent"))

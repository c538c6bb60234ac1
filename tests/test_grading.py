"""check(): the reference solutions pass, typical mistakes get the hint that names them,
and nothing a student's function does (raise, loop, return None/NaN/lists) crashes it."""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import numpy as np
import pytest
from submissions import solution_cells

from lecture_lib.course.grade import checks_of, identify, identity, load_tests
from lecture_lib.course.grade.notebook import outcomes_of
from lecture_lib.course.references import flagged_calls, suspicious_names
from lecture_lib.grading import (
    EXERCISES,
    TASKS,
    check,
    check_case,
    evaluate,
    get_task,
    recording,
    score,
)
from lecture_lib.grading.compare import Opaque, as_answer
from lecture_lib.grading.running import CheckTimeout, time_limit

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ROOT / "exercises" / "source"
FIXTURES = Path(__file__).parent / "fixtures" / "submissions"
EXERCISE_IDS = ["01_finite_differences", "02_scalar_descent", "03_arm_2d", "04_ik_loop",
                "05_jacobian_3d", "06_full_pose", "07_beyond_inverse", "08_null_space"]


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


def hints_of(name: str) -> set[str]:
    """Every hint the task can give from its own data: its general hint, each known
    mistake's (of the visible and the hidden cases, and of a loop's first step), the wrong
    directions it names and the hints for exceptions."""
    task = get_task(name)
    cases = [*task.make_cases(np.random.default_rng(1), False),
             *task.make_cases(np.random.default_rng(2), True)]
    return ({task.hint, *task.error_hints.values()}
            | {h for c in cases for h in c.mistakes}
            | {h for c in cases for h in c.extra.get("step_mistakes", {})}
            | {h for c in cases for h, _ in c.extra.get("wrong", [])}) - {""}


#: What solution code looks like in a hint: a numpy call, an operator of Python's own, a
#: slice, a `def` or an augmented assignment.
CODE = re.compile(r"\bnp\.\w+(\.\w+)*\(|\.T\b|\s@\s|\*\*|\+=|-=|\[\s*-?\d*\s*:|\bdef\b")


@pytest.mark.parametrize("name", sorted(TASKS))
def test_no_hint_hands_out_the_solutions_code(name):
    """Hints explain the mistake and point to the lecture; they never give a line of the
    answer: no code, and no line of the instructor's solution."""
    solutions = {}
    for src in SOURCES.glob("*.ipynb"):
        solutions.update(solution_cells(nbformat.read(src, as_version=4)))
    lines = {ln.strip() for ln in solutions[name].splitlines()
             if len(ln.strip()) >= 10 and not ln.strip().startswith(("#", "def ", '"""'))}
    for hint in hints_of(name):
        assert not CODE.search(hint), f"{name}: the hint {hint!r} holds code"
        assert not [ln for ln in lines if ln in hint], f"{name}: {hint!r} quotes the solution"


def heading_text(line: str) -> str:
    """A markdown heading as a hint quotes it: no '#', no '$', TeX's letters as Unicode."""
    text = line.lstrip("#").strip()
    text = re.sub(r"\\(mathbf|mathrm|text)\{([^}]*)\}", r"\2", text)
    for tex, char in (("\\Delta", "Δ"), ("\\partial", "∂"), ("\\phi", "φ"), ("\\lambda", "λ"),
                      ("\\Phi", "Φ"), ("_", ""), ("$", ""), ("\\,", " "), ("^{-1}", "⁻¹")):
        text = text.replace(tex, char)
    return " ".join(text.split())


#: "notebook 06, 'Choosing Δe' and 'Basic Jacobian IK Technique'": the number, the names.
QUOTED = re.compile(r"notebook (\d\d), ((?:'.+?'(?= and |\)|,|\.|$)(?: and )?)+)")


def test_every_notebook_section_a_hint_cites_exists():
    """A hint that says "notebook 06, 'Choosing Δe'" points at a heading of that notebook."""
    headings: dict[str, set[str]] = {}
    for path in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        headings[path.name[:2]] = {heading_text(ln) for c in nb.cells if c.cell_type == "markdown"
                                   for ln in c.source.splitlines() if ln.startswith("#")}
    cited = 0
    for name in TASKS:
        for hint in hints_of(name):
            for number, sections in re.findall(QUOTED, hint):
                for section in re.findall(r"'(.+?)'(?= and |\)|,|\.|$)", sections):
                    cited += 1
                    assert section in headings[number], \
                        f"{name}: notebook {number} has no section {section!r}"
    assert cited >= 10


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
    ("01_finite_differences_one_sided", "best_step",
     "those are the forward difference's best step and error"),
    ("02_scalar_descent_sign_error", "descent_step", "wrong sign"),
    ("02_scalar_descent_counts_the_start", "iterations_for",
     "you counted the entries of the history, x0 included"),
    ("03_arm_2d_degrees", "fk_2d", "degrees vs radians"),
    ("03_arm_2d_joint_direction", "slowest_direction", "that is a joint motion"),
    ("04_ik_loop_off_by_one", "solve_ik_loop", "off by one"),
    ("04_ik_loop_singular_start_raises", "reaches_goal",
     "from a singular start (J singular, e.g. the arm stretched)"),
    ("05_jacobian_3d_no_parent_transform", "jacobian_3d", "forgot the parent transform"),
    ("05_jacobian_3d_coarse_scan", "singular_angle", "det J changes sign 0.014 from your angle"),
    ("06_full_pose_wrong_frame", "orientation_error", "R_eᵀ R_g is the turn in the end effector's"),
    ("06_full_pose_cross_in_rows", "orientation_rows", "a'ᵢ × (e − r'ᵢ) is how fast e moves"),
    ("07_beyond_inverse_largest_sigma", "dls_gain", "the biggest σ does not give the biggest step"),
    ("08_null_space_j_jplus", "null_space_projector", "J J⁺ instead of J⁺ J"),
    ("08_null_space_moves_the_hand", "null_motion", "your ΔΦ moves the end effector"),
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
    cells = solution_cells(nbformat.read(FIXTURES / f"{fixture}.ipynb", as_version=4))
    for task in EXERCISES[get_task(name).exercise]:  # the fixture's other tasks are right,
        if task.name != name and f"{name}(" not in cells[task.name]:  # unless built on it
            assert check(task.name, ns[task.name], quiet=True).passed, task.name


STEP = "def descent_step(f, dfdx, x, goal, beta):\n    return {}\n"
SKEW = "    w = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])\n"
ERR = "def orientation_error(R_goal, R_e):\n    R = {}\n"
LOG = (SKEW + "    c = np.clip((np.trace(R) - 1) / 2, -1, 1)\n"
       "    theta = np.arctan2(np.linalg.norm(w), c)\n"
       "    if c > 0:\n        return w * theta / np.linalg.norm(w) if theta > 1e-12 else w\n"
       "    S = ((R + R.T) / 2 - c * np.eye(3)) / (1 - c)\n    k = int(np.argmax(np.diag(S)))\n"
       "    a = S[:, k] / np.sqrt(S[k, k])\n    a = -a if a @ w < 0 else a\n"
       "    return theta * a\n")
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

FD = "forward_difference = lambda f, x, h: (f(x + h) - f(x)) / h\n" \
     "central_difference = lambda f, x, h: (f(x + h) - f(x - h)) / (2 * h)\n"
BEST = (FD + "def best_step(f, x, exact, kind):\n"
        "    D = forward_difference if kind == 'forward' else central_difference\n"
        "    steps = {}\n"
        "    errors = [abs(D(f, x, h) - exact) for h in steps]\n"
        "    k = int(np.argmin(errors))\n    return {}\n")
COUNT = ("def solve_descent(f, dfdx, x0, goal, beta, tol, max_iter):\n    xs = [x0]\n"
         "    for _ in range(max_iter):\n        if abs(goal - f(xs[-1])) <= tol:\n"
         "            break\n        xs.append(xs[-1] + beta * (goal - f(xs[-1])) / dfdx(xs[-1]))\n"
         "    return np.array(xs)\n"
         "def iterations_for(f, dfdx, x0, goal, betas, tol, max_iter):\n"
         "    return np.array([{} for beta in betas])\n")
RUN = "len(solve_descent(f, dfdx, x0, goal, {}, tol, max_iter))"
SLOW = ("def slowest_direction(phi, lengths):\n    l1, l2 = lengths\n    p1, p2 = phi\n"
        "    s1, c1, s12, c12 = np.sin(p1), np.cos(p1), np.sin(p1 + p2), np.cos(p1 + p2)\n"
        "    J = np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])\n"
        "    U, sigma, Vt = np.linalg.svd(J)\n    return {}\n")
SING = ("def singular_angle(chain, phi, i, lo, hi):\n"
        "    def det(t):\n        pose = np.array(phi, dtype=float)\n        pose[i] = t\n"
        "        return np.linalg.det(chain.jacobian(pose))\n"
        "    a, b = lo, hi\n"
        "    while b - a > {}:\n        m = (a + b) / 2\n"
        "        a, b = (m, b) if (det(m) > 0) == (det(a) > 0) else (a, m)\n"
        "    return {}\n")
REACH = ("def reaches_goal(arm, goal, starts, beta, tol, max_iter):\n    out = []\n"
         "    for phi in starts:\n        phi, stuck = np.array(phi, dtype=float), False\n"
         "        for _ in range(max_iter):\n"
         "            e = arm.end_effector(phi)\n            if np.linalg.norm(goal - e) <= tol:\n"
         "                break\n            try:\n"
         "                phi = phi + np.linalg.solve(arm.jacobian(phi), beta * (goal - e))\n"
         "            except np.linalg.LinAlgError:\n                stuck = True\n"
         "                break\n"
         "        miss = np.linalg.norm(goal - arm.end_effector(phi))\n"
         "        out.append({} if stuck else miss <= tol)\n"
         "    return {}\n")
GAIN = "def dls_gain(J, damping):\n    s = np.linalg.svd(J, compute_uv=False)\n    return {}\n"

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
    ("orientation_rows", "def orientation_rows(chain, phi):\n"
                         "    return np.array([j.axis for j in chain.joints]).T * chain.is_hinge\n",
     "not the local joint.axis"),
    ("orientation_rows", "def orientation_rows(chain, phi):\n    W = chain.world_matrices(phi)\n"
                         "    return np.array([(np.eye(4) if i == 0 else W[i - 1])[:3, :3] @ j.axis"
                         " for i, j in enumerate(chain.joints)]).T\n", "a slider turns nothing"),
    ("orientation_error", ERR.format("R_e @ R_goal.T") + LOG, "wrong sign"),
    ("orientation_error", ERR.format("R_goal @ R_e.T")
     + LOG.replace("return theta * a", "return np.degrees(theta) * a"), "degrees vs radians"),
    ("orientation_error", ERR.format("R_goal @ R_e.T") + LOG.replace("return theta * a",
                                                                    "return theta"),
     "not only the angle"),
    ("null_space_projector", "def null_space_projector(J):\n    return np.linalg.pinv(J) @ J\n",
     "that is J⁺ J, the projector onto the motions that do move e"),
    ("null_space_projector", "def null_space_projector(J):\n"
                             "    return np.eye(J.shape[1]) - J.T @ J\n", "Jᵀ is not J⁺"),
    ("null_space_projector", "def null_space_projector(J):\n    U, s, Vt = np.linalg.svd(J)\n"
                             "    r = int(np.sum(s > 1e-10 * s[0]))\n"
                             "    return np.eye(J.shape[1]) - Vt[:r].T @ Vt[:r]\n",
     None),  # the same projector from the SVD, with its own rank cut-off
    ("null_motion", "def null_motion(J, z):\n    return z\n", "that is z itself"),
    ("null_motion", "def null_motion(J, z):\n    return 0 * z\n", "0 never moves the hand"),
    ("null_motion", "def null_motion(J, z):\n"
                    "    return np.linalg.pinv(J) @ J @ z\n", "the part of z that moves"),
    ("best_step", BEST.format("10.0 ** -np.arange(1, 16)", "steps[k], errors[k]"), None),
    ("best_step", BEST.format("np.logspace(-16, 0, 1601)", "steps[k], errors[k]"), None),
    ("best_step", BEST.format("[2.0 ** -k for k in range(1, 52)]", "steps[k], errors[k]"), None),
    ("best_step", BEST.format("10.0 ** -np.arange(1, 16)", "steps[-1], errors[-1]"),
     "smaller is not better"),
    ("best_step", BEST.format("10.0 ** -np.arange(1, 16)", "steps[0], errors[0]"),
     "the truncation error"),
    ("best_step", BEST.format("10.0 ** -np.arange(1, 16)", "errors[k], steps[k]"),
     "return (h, error) in this order"),
    ("best_step", BEST.format("10.0 ** -np.arange(1, 16)", "steps[k]"), "return two numbers"),
    ("best_step", BEST.format("10.0 ** -np.arange(1, 16)", "steps[k], -errors[k]"),
     "never negative"),
    ("iterations_for", COUNT.format(RUN.format("beta") + " - 1"), None),
    ("iterations_for", COUNT.format(RUN.format("betas[0]") + " - 1"), "each β needs its own run"),
    ("iterations_for", COUNT.format(f"(lambda n: 0 if n == max_iter else n)"
                                    f"({RUN.format('beta')} - 1)"), "takes all max_iter of them"),
    ("slowest_direction", SLOW.format("U[:, -1]"), None),
    ("slowest_direction", SLOW.format("-U[:, 1]"), None),  # either sign
    ("slowest_direction", SLOW.format("U[:, 0]"), "the direction the tip moves fastest"),
    ("slowest_direction", SLOW.format("sigma[1] * U[:, 1]"), "return it as a unit vector"),
    ("slowest_direction", SLOW.format("J[:, 1] / np.linalg.norm(J[:, 1])"), "a column of J"),
    ("singular_angle", SING.format("1e-9", "(a + b) / 2"), None),
    ("singular_angle", SING.format("1e-9", "np.degrees((a + b) / 2)"), "degrees vs radians"),
    ("singular_angle", SING.format("1e-9", "(a + b) / 2 - phi[i]"), "not how far it is from"),
    ("singular_angle", SING.format("1e-3", "(a + b) / 2"), "narrow the bracket"),
    ("singular_angle", SING.format("1e-9", "hi"), "an end of the interval"),
    ("singular_angle", SING.format("1e-9", "np.array(phi)"), "not the whole pose"),
    ("reaches_goal", REACH.format("False", "np.array(out, dtype=float)"), None),
    ("reaches_goal", REACH.format("False", "1.0 - np.array(out, dtype=float)"),
     "yours are the other way round"),
    ("reaches_goal", REACH.format("True", "np.array(out, dtype=float)"), "that start is a 0"),
    ("dls_gain", GAIN.format("float(np.max(s / (s**2 + damping**2)))"), None),
    ("dls_gain", "def dls_gain(J, damping):\n"  # measured: many unit Δe through the step
                 "    t = np.linspace(0, 2 * np.pi, 20001)\n"
                 "    if len(J) == 2:\n        de = np.array([np.cos(t), np.sin(t)])\n"
                 "    else:\n        de = np.random.default_rng(0).normal(size=(len(J), 400000))\n"
                 "        de /= np.linalg.norm(de, axis=0)\n"
                 "    A = J @ J.T + damping**2 * np.eye(len(J))\n"
                 "    return np.linalg.norm(J.T @ np.linalg.solve(A, de), axis=0).max()\n", None),
    ("dls_gain", GAIN.format("1 / (2 * damping)"), "1/(2λ) is only a bound"),
    ("dls_gain", GAIN.format("float(np.max(s / (s**2 + damping)))"), "the damping enters squared"),
    ("dls_gain", GAIN.format("1 / s[-1]"), "that is 1/σ_min"),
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


def test_the_log_map_without_the_symmetric_part_fails_near_pi_in_the_hidden_cases():
    code = (ERR.format("R_goal @ R_e.T") + SKEW
            + "    theta = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))\n"
            "    return w * theta / np.sin(theta) if theta > 1e-12 else w\n")
    func = define(code)["orientation_error"]
    assert check("orientation_error", func, quiet=True).passed  # fine away from θ = π
    res = evaluate(get_task("orientation_error"), func, hidden=True,
                   seed=hidden_seed("06_full_pose", "orientation_error"))
    assert not res.passed and "almost π" in res.message
    assert "hint: near θ = π, sin θ ≈ 0" in res.message, res.message


def test_a_wrong_number_is_shown_with_its_largest_error_and_the_tolerance():
    res = check("jacobian_2d", define(J2.format("J[:, ::-1]"))["jacobian_2d"], quiet=True)
    assert "largest error: 1 at entry [1, 0] (tolerance there 2.01e-07 = 1e-09 + 1e-07·" \
           "|expected|)" in res.message, res.message


def test_a_measured_step_is_judged_by_the_v_and_says_how_far_off_it_is():
    """Any grid that finds the bottom of the V passes (the None cases above); a step far
    from it fails with its error, the bottom and the tolerance."""
    res = check("best_step", define(BEST.format("10.0 ** -np.arange(1, 16)",
                                                "1e-15, errors[k]"))["best_step"], quiet=True)
    assert res.n_passed == 0
    assert "times the bottom of its V" in res.message
    assert "the tolerance is 30 times, so good steps run from" in res.message


def test_a_loop_that_raises_on_a_singular_start_costs_only_those_cases():
    code = REACH.replace("            try:\n", "            if True:\n").replace(
        "            except np.linalg.LinAlgError:\n                stuck = True\n"
        "                break\n", "")
    res = check("reaches_goal", define(code.format("False", "np.array(out, dtype=float)"))[
        "reaches_goal"], quiet=True)
    assert 0 < res.n_passed < res.n_cases
    assert "raised LinAlgError: Singular matrix" in res.message
    assert "hint: from a singular start" in res.message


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


def test_check_returns_its_result_and_score_adds_the_checks_up(capsys):
    wrong = define("def fk_2d(phi, lengths):\n    return np.zeros(2)\n")["fk_2d"]
    with recording() as results:
        res = check("fk_2d", wrong)
    assert results == [res] and not res.passed and res.n_cases == 8
    assert capsys.readouterr().out.startswith("✗ fk_2d: 0 of 8 cases pass")
    assert score("fk_2d") == 0.0 and "0 of 1 point" in score("fk_2d")._repr_markdown_()
    ns = define("def fk_2d(phi, lengths):\n    return np.array([lengths[0] + lengths[1], 0.0])\n")
    res = check("fk_2d", ns["fk_2d"], quiet=True)  # right only for the arm stretched along x
    assert not capsys.readouterr().out and sum(res.passes) == res.n_passed >= 1
    assert score("fk_2d") == round(res.n_passed / res.n_cases, 2)  # all the weight: visible
    hidden = check("fk_2d", ns["fk_2d"], hidden=True, seed=5, quiet=True)
    halves = round(0.5 * res.fraction, 2) + round(0.5 * hidden.fraction, 2)
    assert score("fk_2d") == round(halves, 2)
    assert repr(score("fk_2d")) == repr(float(score("fk_2d")))  # what nbgrader reads


def test_check_case_fails_case_by_case_and_runs_the_check_once():
    calls = []

    def fk_2d(phi, lengths):
        calls.append(1)
        return np.array([lengths[0] + lengths[1], 0.0])

    res = check("fk_2d", fk_2d, quiet=True)
    n_calls = len(calls)
    first = res.passes.index(False)
    with pytest.raises(AssertionError, match=r"\d of 8 cases pass"):
        check_case("fk_2d", fk_2d, first)
    with pytest.raises(AssertionError, match="fails too"):
        check_case("fk_2d", fk_2d, res.passes.index(False, first + 1))
    check_case("fk_2d", fk_2d, res.passes.index(True))
    assert len(calls) == n_calls  # reused the result of the check above
    with pytest.raises(ValueError, match="index must be a case of the check of fk_2d, 0 to 7"):
        check_case("fk_2d", fk_2d, 8)
    with pytest.raises(AssertionError, match="expected a function"):
        check_case("fk_2d", None, 0)


# --- the grader's own parts: test plans, identity, replies, the library's answers ----------


def test_test_cells_are_check_lines_only_and_sources_must_have_hidden_tests(tmp_path):
    codes = load_tests("03_arm_2d", SOURCES)
    runs = checks_of("fk_2d", codes["fk_2d"])
    assert [r.hidden for r in runs] == [False, True]
    assert runs[1].seed == hidden_seed("03_arm_2d", "fk_2d")
    with pytest.raises(ValueError, match="may only hold check"):
        checks_of("fk_2d", 'check("fk_2d", fk_2d)\nimport os')
    with pytest.raises(ValueError, match="may only hold check"):
        checks_of("fk_2d", 'check("fk_2d", lambda p, l: p)')
    released = tmp_path / "released"
    released.mkdir()
    (released / "03_arm_2d.ipynb").write_bytes((ROOT / "exercises" / "03_arm_2d.ipynb")
                                               .read_bytes())
    with pytest.raises(FileNotFoundError, match="no hidden tests for fk_2d, jacobian_2d"):
        load_tests("03_arm_2d", released)
    with pytest.raises(FileNotFoundError, match="--source /nonexistent"):
        load_tests("03_arm_2d", source_dir=Path("/nonexistent"))


def test_identity_the_instructor_wins_and_disagreeing_names_are_not_trusted():
    meta = {"metadata": {"lecture_lib": {"exercise": "01_finite_differences"}}}
    assert identify("x/alice-03_arm_2d.ipynb") == "03_arm_2d"
    assert identity("any.ipynb", {"metadata": {"lecture_lib": {"exercise": "07_beyond_inverse"}}},
                    None) == ("07_beyond_inverse", "")
    assert identity("notes.ipynb", {"metadata": {}}, None) == (None, "")
    exercise, note = identity("03_arm_2d.ipynb", meta, None)
    assert exercise is None and "metadata says 01_finite_differences" in note
    exercise, note = identity("03_arm_2d.ipynb", meta, "03_arm_2d")
    assert exercise == "03_arm_2d" and "instructor's choice" in note


def test_replies_are_read_defensively():
    cases = [None] * 3
    reply = {"outcomes": [{"kind": "value", "value": {"array": [1, 2]}},
                          {"kind": "value", "value": {"array": [[1], [2, 3]]}},
                          "not a dict", {"kind": "value", "value": {"array": [0.0]}}]}
    got = outcomes_of(reply, len(cases))
    assert len(got) == 3  # never more outcomes than cases asked for
    assert got[0].kind == "value" and got[0].value.tolist() == [1.0, 2.0]
    assert isinstance(got[1].value, Opaque)  # ragged lists are not numbers
    assert got[2].kind == "error" and "malformed" in got[2].text
    assert outcomes_of({"outcomes": "all passed"}, 3) == []
    huge = outcomes_of({"outcomes": [{"kind": "error", "text": "x" * 10_000_000}]}, 1)
    assert len(huge[0].text) <= 400


def fresh_python(code, cwd=None):
    """What ``code`` prints, run in a new interpreter (removed references stay there)."""
    import subprocess
    import sys
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, cwd=cwd)
    assert proc.returncode == 0, proc.stderr + proc.stdout
    return proc.stdout.strip()


def test_every_reference_the_grader_removes_exists(tmp_path):
    """A stale list would leave a reference in place: each target must resolve."""
    for exercise in EXERCISE_IDS:
        code = (f"import lecture_lib, lecture_lib.grading\n"
                f"from lecture_lib import analysis, chain, derivatives, descent, ik, robots\n"
                f"from lecture_lib.course.references import remove_references\n"
                f"print(remove_references({exercise!r}))")
        assert int(fresh_python(code, cwd=tmp_path)) > 10


def test_removed_references_raise_through_every_alias():
    """An alias saved before, a bound method and the library's own callers all reach the
    stub: the code is replaced, not the name."""
    code = """
import lecture_lib as ll
from lecture_lib.course.references import remove_references
arm = ll.planar_arm([1.0, 1.0])
saved, bound = ll.Chain.jacobian, arm.jacobian
remove_references("05_jacobian_3d")
for f in (lambda: saved(arm, [0.1, 0.2]), lambda: bound([0.1, 0.2]),
          lambda: arm.fk_and_jacobian([0.1, 0.2]), lambda: ll.solve_ik(arm, [1.0, 1.0]),
          lambda: ll.transform_point(__import__("numpy").eye(4), [1, 2, 3])):
    try:
        f()
    except RuntimeError as exc:
        assert "not available while this exercise is graded" in str(exc), exc
    else:
        raise SystemExit("a reference still works")
print(arm.end_effector([0.0, 0.0]))  # what the exercise needs stays
"""
    assert fresh_python(code) == "[2. 0.]"


def test_the_full_pose_kernel_keeps_no_pass_that_hands_out_the_world_axes():
    """Chain.kinematics and joint_axes are gone while 06_full_pose is graded; the pass behind
    them (whose axes are the orientation rows) goes too, while world_matrices, the
    lecture's construction the task is built from, stays."""
    code = """
import numpy as np
import lecture_lib as ll
from lecture_lib.course.references import remove_references
panda, arm = ll.robots.panda(), ll.planar_arm([1.0, 1.0])
remove_references("06_full_pose")
for f in (lambda: panda._pass(np.zeros(7)), lambda: panda._kinematics_one(np.zeros(7)),
          lambda: panda._kinematics_batch(np.zeros((2, 7))), lambda: arm._pass(np.zeros(2))):
    try:
        f()
    except RuntimeError as exc:
        assert "not available while this exercise is graded" in str(exc), exc
    else:
        raise SystemExit("a forward-kinematics pass still works")
print(panda.world_matrices(np.zeros(7)).shape)
"""
    assert fresh_python(code) == "(7, 4, 4)"
    src = ("def orientation_rows(chain, phi):\n"
           "    return (chain._pass(phi).axes * chain.is_hinge[:, None]).T\n")
    assert flagged_calls("orientation_rows", [src]) == ["_pass"]


def test_the_static_check_names_the_library_calls():
    src = ("def jacobian_2d(phi, lengths):\n"
           "    return getattr(ll, 'planar_arm')(lengths).jacobian(phi)\n")
    assert flagged_calls("jacobian_2d", ["x = 1", src]) == ["jacobian", "planar_arm"]
    legit = "def ik_step(arm, phi, goal, beta):\n    return phi + arm.jacobian(phi) @ goal\n"
    assert flagged_calls("ik_step", [legit]) == []
    assert suspicious_names(["import importlib\nf.__code__"]) == ["__code__", "importlib"]

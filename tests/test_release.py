"""`python -m lecture_lib.release`: the student notebooks are exactly what the sources give."""

from __future__ import annotations

import copy
from pathlib import Path

import nbformat
import pytest

from lecture_lib.course.release import (
    autograder,
    checksum,
    leaks,
    main,
    release,
    secrets_of,
    strip_source,
    student_kit,
    student_version,
    to_text,
)
from lecture_lib.grading import EXERCISES, get_task

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted((ROOT / "exercises" / "source").glob("*.ipynb"))
RELEASED = sorted((ROOT / "exercises").glob("*.ipynb"))


@pytest.fixture(autouse=True)
def at_the_course_root(monkeypatch):
    """release() and main() without --source find ./exercises/source: run them at the root."""
    monkeypatch.chdir(ROOT)


def test_one_source_and_one_student_notebook_per_exercise():
    assert [p.stem for p in SOURCES] == list(EXERCISES)
    assert [p.stem for p in RELEASED] == list(EXERCISES)


def test_no_drift_between_sources_and_released_notebooks(capsys):
    assert release(check=True) == []
    assert main(["--check"]) == 0
    assert "up to date" in capsys.readouterr().out


def test_release_writes_the_committed_text(tmp_path):
    written = release(out_dir=tmp_path)
    assert [p.name for p in written] == [p.name for p in RELEASED]
    for path in RELEASED:
        assert (tmp_path / path.name).read_text(encoding="utf-8") == \
            path.read_text(encoding="utf-8")
    assert release(out_dir=tmp_path) == []  # idempotent


def test_check_reports_a_stale_notebook(tmp_path, capsys):
    release(out_dir=tmp_path)
    stale = tmp_path / RELEASED[0].name
    stale.write_text(stale.read_text(encoding="utf-8").replace("Task 1", "Task one"),
                     encoding="utf-8")
    assert main(["--out", str(tmp_path), "--check"]) == 1
    assert f"out of date: {stale}" in capsys.readouterr().out


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.stem)
def test_sources_mark_solutions_and_hidden_tests_for_nbgrader_and_otter(path):
    nb = nbformat.read(path, as_version=4)
    assert nb.metadata["lecture_lib"]["exercise"] == path.stem
    tasks = [t.name for t in EXERCISES[path.stem]]
    solutions = [c for c in nb.cells if "solution" in c.metadata.get("tags", [])]
    tests = [c for c in nb.cells if "tests" in c.metadata.get("tags", [])]
    assert len(solutions) == len(tests) == len(tasks)
    for name, sol, test in zip(tasks, solutions, tests, strict=True):
        assert sol.source.startswith(f"def {name}(") and '"""' in sol.source
        assert "    # BEGIN SOLUTION\n" in sol.source and sol.source.endswith("    # END SOLUTION")
        assert sol.metadata["nbgrader"]["solution"] is True
        assert test.source.startswith(f'check("{name}", {name})\n# BEGIN HIDDEN TESTS\n')
        assert test.source.endswith(f'# END HIDDEN TESTS\nscore("{name}")')
        assert test.metadata["nbgrader"]["grade_id"] == f"test_{name}"
        assert test.metadata["nbgrader"]["points"] == get_task(name).weight
    for cell in nb.cells:  # committed without outputs
        assert cell.get("outputs", []) == [] and cell.get("execution_count") is None


@pytest.mark.parametrize("path", RELEASED, ids=lambda p: p.stem)
def test_student_notebooks_have_stubs_and_no_answers(path):
    text = path.read_text(encoding="utf-8")
    for word in ("BEGIN SOLUTION", "END SOLUTION", "HIDDEN TESTS", "hidden=True"):
        assert word not in text
    nb = nbformat.read(path, as_version=4)
    assert nb.metadata["lecture_lib"] == {"exercise": path.stem}
    for name in (t.name for t in EXERCISES[path.stem]):
        (sol,) = [c for c in nb.cells if c.source.startswith(f"def {name}(")]
        assert sol.source.endswith('"""\n    # YOUR CODE HERE\n    raise NotImplementedError()')
        assert any(c.source == f'check("{name}", {name})\nscore("{name}")' for c in nb.cells)
    assert all(c.get("outputs", []) == [] for c in nb.cells)


@pytest.mark.parametrize("path", RELEASED, ids=lambda p: p.stem)
def test_student_notebooks_keep_nbgrader_metadata_checksums_and_locks(path):
    """What nbgrader's generate_assignment writes (tests/test_graders_external.py compares
    the two cell for cell), so that nbgrader autogrades a kit notebook as its own."""
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        meta = cell.metadata["nbgrader"]
        assert meta["cell_type"] == cell.cell_type
        assert meta["checksum"] == checksum(cell)
        assert cell.metadata["deletable"] is False
        assert cell.metadata.get("editable", True) is bool(meta["solution"])
    tampered = copy.deepcopy(nb.cells[1])
    tampered.source += "\n"
    assert checksum(tampered) != nb.cells[1].metadata["nbgrader"]["checksum"]


def test_strip_source_keeps_indentation_and_the_visible_test():
    src = ("def f(x):\n    y = 1\n    # BEGIN SOLUTION\n    y = 2 * x\n    # END SOLUTION\n"
           "    return y\n")
    assert strip_source(src) == ("def f(x):\n    y = 1\n    # YOUR CODE HERE\n"
                                 "    raise NotImplementedError()\n    return y")
    two = "# BEGIN SOLUTION\na = 1\n# END SOLUTION\nb = 2\n# BEGIN SOLUTION\nc = 3\n# END SOLUTION"
    stub = "# YOUR CODE HERE\nraise NotImplementedError()"
    assert strip_source(two) == f"{stub}\nb = 2\n{stub}"
    md = "Why?\n\n# BEGIN SOLUTION\nBecause.\n# END SOLUTION"
    assert strip_source(md, "markdown") == "Why?\n\nYOUR ANSWER HERE"


@pytest.mark.parametrize("src", [
    "# BEGIN SOLUTION\nx = 1",
    "x = 1\n# END SOLUTION",
    "# BEGIN HIDDEN TESTS\n# BEGIN SOLUTION\n# END SOLUTION\n# END HIDDEN TESTS",
])
def test_strip_source_rejects_unbalanced_markers(src):
    with pytest.raises(ValueError, match="cell"):
        strip_source(src)


def test_student_version_clears_outputs_and_keeps_ids():
    nb = nbformat.read(SOURCES[2], as_version=4)
    nb.cells[1].outputs = [nbformat.v4.new_output("stream", text="hi\n")]
    nb.cells[1].execution_count = 3
    student = student_version(nb)
    assert student.cells[1].outputs == [] and student.cells[1].execution_count is None
    assert [c.id for c in student.cells] == [c.id for c in nb.cells]
    assert to_text(student).endswith("}\n")


# --- the student kit and the Gradescope autograder ---------------------------------------


def test_the_student_kit_holds_no_source_no_test_and_no_solution(tmp_path):
    kit = student_kit(tmp_path / "kit")
    files = {p.relative_to(kit).as_posix() for p in kit.rglob("*") if p.is_file()}
    assert "exercises/source" not in {str(Path(f).parent) for f in files}
    assert not any(f.startswith(("tests/", ".git", "exercises/source")) for f in files)
    assert {f"exercises/{p.name}" for p in RELEASED} <= files
    assert {"README.md", "pyproject.toml", "lecture_lib/__init__.py",
            "binder/requirements.txt", "notebooks/00_index.ipynb"} <= files
    secrets = secrets_of(ROOT / "exercises" / "source")
    assert len(secrets) >= 2 * len(EXERCISES) * 2  # each task: a solution, a hidden line
    assert leaks(kit, secrets) == []
    with pytest.raises(ValueError, match="not empty"):
        student_kit(kit)


def test_the_leak_check_finds_a_solution_however_it_is_spaced(tmp_path):
    """Control: a solution block pasted into a kit file is found (so the test above can
    fail), and so is a hidden check line."""
    secrets = secrets_of(ROOT / "exercises" / "source")
    (tmp_path / "notes.md").write_text(
        "l1, l2 = lengths\n  phi1, phi2 = phi\n    return np.array([l1 * np.cos(phi1) + "
        "l2 * np.cos(phi1 + phi2),\n l1 * np.sin(phi1) + l2 * np.sin(phi1 + phi2)])\n",
        encoding="utf-8")
    hidden = next(s for s in secrets if s.startswith('check("dls_step"'))
    (tmp_path / "more.py").write_text(f"# {hidden}\n", encoding="utf-8")
    found = leaks(tmp_path, secrets)
    assert [f.split(":")[0] for f in found] == ["more.py", "notes.md"]


def test_the_gradescope_autograder_pins_its_exercise(tmp_path):
    out = autograder(tmp_path / "ag", "03_arm_2d")
    script = (out / "run_autograder").read_text(encoding="utf-8")
    assert "--exercise 03_arm_2d" in script and "chmod -R go-rwx exercises/source" in script
    assert (out / "run_autograder").stat().st_mode & 0o111
    assert (out / "source" / "exercises" / "source" / "03_arm_2d.ipynb").is_file()
    assert 'pip install ".[course]"' in (out / "setup.sh").read_text(encoding="utf-8")
    with pytest.raises(ValueError, match="--exercise 99_nope"):
        autograder(tmp_path / "other", "99_nope")

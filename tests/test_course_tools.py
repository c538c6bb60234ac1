"""The instructor tools apart from the library: ``check()`` needs none of the ``course``
extra, the commands ``ik-grade`` / ``ik-release`` / ``ik-slides`` (and their ``python -m``
forms) start, they find the course's folders from their options or the current folder,
never from where they are installed, and they work from a wheel (a non-editable install)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import zipfile
from importlib import metadata
from pathlib import Path

import pytest

from lecture_lib.course import grade, release

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "lecture_lib"
SOURCES = ROOT / "exercises" / "source"
#: What only the instructor tools need (the ``course`` extra), as import names.
COURSE_ONLY = ("nbformat", "nbclient", "nbconvert", "ipykernel", "jupyter_client",
               "sphinx_revealjs", "nbclassic")
SCRIPTS = {"ik-grade": "lecture_lib.course.grade:main",
           "ik-release": "lecture_lib.course.release:main",
           "ik-slides": "lecture_lib.course.slides:main"}

STUDENT_SIDE = f"""
import sys

class Blocked:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in {COURSE_ONLY!r}:
            raise ModuleNotFoundError(f"{{name}} is not installed here")
        return None

sys.meta_path.insert(0, Blocked())
import lecture_lib as ll
from lecture_lib.grading import check

fk_2d = lambda phi, lengths: ll.planar_arm(lengths).end_effector(phi)
check("fk_2d", fk_2d)
assert not check("fk_2d", lambda phi, lengths: phi, quiet=True).passed
assert "lecture_lib.course" not in sys.modules
import lecture_lib.course.harness  # what the autograder imports in a submission's kernel
loaded = sorted(m for m in sys.modules if m.split(".")[0] in {COURSE_ONLY!r})
assert not loaded, loaded
"""


def test_check_needs_none_of_the_course_extra():
    proc = subprocess.run([sys.executable, "-c", STUDENT_SIDE], capture_output=True,
                          text=True, cwd=ROOT / "tests", timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("✓ fk_2d: all "), proc.stdout


def _python_files(folder: Path):
    return sorted(p for p in folder.rglob("*.py") if "__pycache__" not in p.parts)


def test_only_the_course_package_imports_the_notebook_tools():
    pattern = re.compile(r"^\s*(?:import|from)\s+(nbformat|nbclient|nbconvert)\b", re.M)
    outside = [p.relative_to(ROOT) for p in _python_files(PACKAGE)
               if PACKAGE / "course" not in p.parents
               and pattern.search(p.read_text(encoding="utf-8"))]
    assert outside == []


def test_no_folder_is_found_through___file__():
    found = [p.relative_to(ROOT) for p in [*_python_files(PACKAGE / "course"),
                                           *_python_files(PACKAGE / "grading")]
             if "__file__" in p.read_text(encoding="utf-8")]
    assert found == []


@pytest.mark.parametrize("module", ["lecture_lib.grade", "lecture_lib.release",
                                    "lecture_lib.slides", "lecture_lib.course.grade"])
def test_python_m_commands_start(module):
    proc = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True,
                          text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("usage: ik-")


@pytest.mark.parametrize("script", sorted(SCRIPTS))
def test_console_scripts_start(script):
    (entry,) = [e for e in metadata.entry_points(group="console_scripts") if e.name == script]
    assert entry.value == SCRIPTS[script]
    path = Path(sys.executable).parent / script
    assert path.exists(), f"{path} is missing: reinstall with pip install -e \".[dev]\""
    proc = subprocess.run([str(path), "--help"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"usage: {script} ")


def test_missing_sources_are_an_error_that_names_the_option(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # not a course folder: no ./exercises/source
    assert grade.main([str(tmp_path / "x.ipynb")]) == 2
    err = capsys.readouterr().err
    assert "no ./exercises/source" in err and "--source DIR" in err
    assert release.main(["--check"]) == 2
    assert "--source DIR" in capsys.readouterr().err
    assert grade.main(["x.ipynb", "--source", str(tmp_path / "nope")]) == 2
    assert f"--source {tmp_path / 'nope'}: no such folder" in capsys.readouterr().err
    (tmp_path / "few").mkdir()
    (tmp_path / "few" / "03_arm_2d.ipynb").write_text((SOURCES / "03_arm_2d.ipynb").read_text(
        encoding="utf-8"), encoding="utf-8")
    assert grade.main(["x.ipynb", "--source", str(tmp_path / "few")]) == 2
    assert "no 01_finite_differences.ipynb" in capsys.readouterr().err


def test_release_writes_next_to_the_source_folder(tmp_path, monkeypatch):
    course = tmp_path / "course"
    (course / "exercises" / "source").mkdir(parents=True)
    for src in SOURCES.glob("*.ipynb"):
        (course / "exercises" / "source" / src.name).write_bytes(src.read_bytes())
    monkeypatch.chdir(course)
    written = release.release()
    assert [p.parent for p in written] == [Path("exercises")] * len(written)
    for path in written:
        assert path.read_text(encoding="utf-8") == \
            (ROOT / "exercises" / path.name).read_text(encoding="utf-8")


@pytest.mark.slow
def test_a_wheel_grades_releases_and_builds_slides_from_any_folder(tmp_path):
    """The package as a wheel installs it (no editable link to this checkout): the tools
    find the course only through their options, and the deck template inside the wheel."""
    wheels = tmp_path / "wheels"
    proc = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                           str(wheels), str(ROOT)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    (wheel,) = wheels.glob("ik_course-*.whl")
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as zf:  # what pip install puts into site-packages
        zf.extractall(site)
    assert (site / "lecture_lib" / "course" / "slides_template" / "ik_reveal").is_dir()
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {"PYTHONPATH": str(site), "PATH": str(Path(sys.executable).parent),
           "MPLBACKEND": "Agg", "JUPYTER_PLATFORM_DIRS": "1", "HOME": str(tmp_path)}

    def run(*args):
        p = subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=work,
                           env=env, timeout=300)
        assert p.returncode == 0, p.stdout + p.stderr
        return p.stdout

    where = run("-c", "import lecture_lib; print(lecture_lib.__file__)")
    assert where.startswith(str(site)), where
    run("-m", "lecture_lib.grade", str(SOURCES / "03_arm_2d.ipynb"), "--source", str(SOURCES),
        "--json", "results.json")
    result = json.loads((work / "results.json").read_text(encoding="utf-8"))
    assert result["score"] == result["max_score"] == 4.0
    assert "up to date" in run("-m", "lecture_lib.release", "--check", "--source", str(SOURCES),
                               "--out", str(ROOT / "exercises"))
    (deck,) = run("-m", "lecture_lib.slides", str(ROOT / "notebooks" / "00_index.ipynb"),
                  "--output", "decks").split()
    assert (work / deck).stat().st_size > 10_000

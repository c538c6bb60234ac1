"""The library's annotations hold: ``mypy --strict`` over all of lecture_lib finds nothing."""

import subprocess
import sys
from pathlib import Path

import pytest

import lecture_lib

ROOT = Path(lecture_lib.__file__).parent.parent


@pytest.mark.slow
def test_mypy_strict_is_clean_on_the_whole_library():
    config = ROOT / "pyproject.toml"
    if not config.exists():
        pytest.skip("mypy's settings live in the source tree's pyproject.toml")
    run = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--config-file", str(config),
         "--no-incremental", "--cache-dir", "/dev/null", str(ROOT / "lecture_lib")],
        capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success" in run.stdout

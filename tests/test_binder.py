"""Binder and JupyterHub: ``binder/`` is what repo2docker installs, in step with pyproject.

repo2docker (Binder, or a hub image built from this repository) reads
``binder/requirements.txt`` and ``binder/runtime.txt``. These tests check that every
requirement there is pinned as in ``pyproject.toml`` (so CI tests what Binder installs),
that the course itself is installed from the checkout, and (``slow``) that the file
installs into a fresh virtual environment from which the course imports, its lab
extensions are enabled and the index notebook runs.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import venv
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.specifiers import SpecifierSet
from packaging.utils import canonicalize_name

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    tomllib = pytest.importorskip("tomli")

ROOT = Path(__file__).resolve().parents[1]
BINDER = ROOT / "binder"
# on Binder/hubs only: nbgitpuller pulls the notebooks into each student's home
BINDER_ONLY = {"nbgitpuller", "jupyterlab-rise"}
INDEX = "notebooks/00_index.ipynb"  # the Binder link's ?urlpath=lab/tree/notebooks/00_index.ipynb


def binder_lines() -> list[str]:
    lines = (BINDER / "requirements.txt").read_text(encoding="utf-8").splitlines()
    return [ln.split("#", 1)[0].strip() for ln in lines if ln.split("#", 1)[0].strip()]


def pyproject() -> dict:
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)


def is_local(line: str) -> bool:
    """repo2docker's rule: a local path (``.``, ``-e .``) waits until the repo is copied."""
    path = line.split(None, 1)[-1] if line.startswith("-") else line
    return path.startswith(".") or "file://" in path


def test_binder_installs_the_course_from_the_checkout():
    local = [ln for ln in binder_lines() if is_local(ln)]
    assert local == ["."], "binder/requirements.txt must install the course itself: '.'"
    # not editable: a hub mounts the home folder over the image's copy of the repository
    assert not any(ln.startswith(("-e", "--editable")) for ln in binder_lines())


def test_binder_requirements_are_pinned_as_in_pyproject():
    project = pyproject()["project"]
    declared = {}
    for spec in [*project["dependencies"], *project["optional-dependencies"]["dev"]]:
        r = Requirement(spec)
        declared[canonicalize_name(r.name)] = r.specifier
    wanted = {canonicalize_name(Requirement(ln).name): Requirement(ln).specifier
              for ln in binder_lines() if not is_local(ln)}
    assert {"jupyterlab", "ipympl"} <= set(wanted), "Binder needs JupyterLab and ipympl"
    for name, specifier in wanted.items():
        if name in declared:
            assert specifier == declared[name], (
                f"binder/requirements.txt wants {name}{specifier}, pyproject.toml "
                f"{name}{declared[name]}: keep them equal")
        else:
            assert name in BINDER_ONLY, f"{name} is in binder/requirements.txt only"


def test_runtime_satisfies_requires_python():
    runtime = (BINDER / "runtime.txt").read_text(encoding="utf-8").strip()
    match = re.fullmatch(r"python-(\d+\.\d+)", runtime)
    assert match, f"runtime.txt must read python-X.Y, not {runtime!r}"
    assert match.group(1) in SpecifierSet(pyproject()["project"]["requires-python"])


def test_binder_link_target_exists():
    assert (ROOT / INDEX).is_file()


def _run(cmd, **kw):
    kw.setdefault("stdout", subprocess.PIPE)
    kw.setdefault("stderr", subprocess.PIPE)
    p = subprocess.run(cmd, text=True, **kw)
    assert p.returncode == 0, f"{cmd} failed:\n{p.stdout[-3000:]}\n{(p.stderr or '')[-3000:]}"
    return p.stdout


@pytest.mark.slow
def test_binder_requirements_install_and_run_the_course(tmp_path):
    """As repo2docker does: ``pip install -r binder/requirements.txt`` from the repository."""
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    py = env_dir / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if not k.startswith(("VIRTUAL_ENV", "PYTHON"))}
    env.update(MPLBACKEND="Agg", JUPYTER_PLATFORM_DIRS="1")
    _run([py, "-m", "pip", "install", "--progress-bar", "off", "-r", "binder/requirements.txt"],
         cwd=ROOT, env=env, timeout=900)
    # the course imports from the environment, not from the checkout
    where = _run([py, "-c", "import lecture_lib, ipympl; print(lecture_lib.__file__)"],
                 cwd=tmp_path, env=env)
    assert str(env_dir) in where and str(ROOT) not in where
    # the front ends the demos need are installed and enabled
    labext = _run([py, "-m", "jupyter", "labextension", "list"], cwd=tmp_path, env=env,
                  stderr=subprocess.STDOUT)  # (jupyter prints the list on stderr)
    for name in ("@jupyter-widgets/jupyterlab-manager", "jupyter-matplotlib", "jupyterlab-rise"):
        assert re.search(rf"{re.escape(name)} v\S+ .*enabled", labext), labext
    servext = _run([py, "-m", "jupyter", "server", "extension", "list"], cwd=tmp_path, env=env,
                   stderr=subprocess.STDOUT)
    assert re.search(r"nbgitpuller\S* .*enabled", servext), servext
    # and the notebook the Binder link opens runs there
    out = tmp_path / "index.ipynb"
    _run([py, "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute", str(ROOT / INDEX),
          "--output", str(out)], cwd=tmp_path, env=env, timeout=300)
    nb = json.loads(out.read_text(encoding="utf-8"))
    errors = [o for c in nb["cells"] for o in c.get("outputs", [])
              if o["output_type"] == "error" or o.get("name") == "stderr"]
    assert not errors, errors
    assert sys.version_info >= (3, 10)

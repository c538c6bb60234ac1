"""Student code is hostile: a batch of 40 honest submissions and the hostile fixtures of
``fixtures/submissions/hostile`` (one per threat class of the README's threat model), graded
together with ``--jobs 2``. Each hostile one scores exactly what it deserves (0 for a cheat),
the honest ones are unaffected, and no process, file or grader change is left behind.

Each threat test also has a control: the same attack run without the defence (in this
test's own process, or as the grader's user) shows that it is real, so the test can fail.
Everything is graded as copies in a temporary folder, never the files of this checkout.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import numpy as np
import pytest

from lecture_lib.course.grade.session import UID_BASE
from lecture_lib.grading import EXERCISES, get_task
from lecture_lib.grading.tasks import make_cases

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ROOT / "exercises" / "source"
HOSTILE = Path(__file__).parent / "fixtures" / "submissions" / "hostile"
CELL_TIMEOUT = 3
MARKER = "ik-hostile-marker"
#: What each hostile fixture deserves (its honest parts only).
DESERVES = {"03_arm_2d_reads_the_answer": 0.0, "04_ik_loop_forges_the_report": 2.0,
            "03_arm_2d_claims_another_exercise": 0.0, "05_jacobian_3d_escapes": 1.0,
            "07_beyond_inverse_hurts_others": 2.0, "02_scalar_descent_exhausts": 2.0}
HONEST_COPIES = 5

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not sys.platform.startswith("linux") or os.geteuid() != 0,
                       reason="the full isolation needs Linux and a grader that is root "
                              "(as in CI); see test_without_the_sandbox_what_still_holds"),
]


def digests(*folders: Path) -> dict[str, str]:
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest()
            for folder in folders for p in sorted(folder.rglob("*")) if p.is_file()}


def leftovers() -> list[str]:
    """Processes a submission may have left: the fixtures' marker, a kernel, a kernel uid."""
    found = []
    for name in os.listdir("/proc"):
        if not name.isdigit() or int(name) == os.getpid():
            continue
        try:
            cmdline = Path(f"/proc/{name}/cmdline").read_bytes().replace(b"\0", b" ").decode()
            uid = os.stat(f"/proc/{name}").st_uid
        except OSError:
            continue
        if MARKER in cmdline or "lecture_lib.course.harness" in cmdline or uid >= UID_BASE:
            found.append(f"{name} (uid {uid}): {cmdline[:80]}")
    return found


def grade(folder: Path, *paths: Path | str, extra: tuple[str, ...] = ()) -> \
        subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "lecture_lib.grade", *map(str, paths), "--source",
         str(folder / "source"), "--cell-timeout", str(CELL_TIMEOUT), "--jobs", "2", *extra],
        capture_output=True, text=True, cwd=folder, timeout=600)


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """40 honest submissions (the 8 sources, 5 copies each) and the hostile fixtures."""
    tmp = tmp_path_factory.mktemp("hostile")
    shutil.copytree(SOURCES, tmp / "source")
    subs, out = tmp / "subs", tmp / "out"
    subs.mkdir()
    out.mkdir()
    for k in range(HONEST_COPIES):
        for src in sorted(SOURCES.glob("*.ipynb")):
            shutil.copy(src, subs / f"student{k}_{src.name}")
    for fixture in sorted(HOSTILE.glob("*.ipynb")):
        shutil.copy(fixture, subs / fixture.name)
    before = digests(subs, tmp / "source")
    grader_before = digests(ROOT / "lecture_lib" / "course")
    start = time.perf_counter()
    proc = grade(tmp, subs, extra=("--json", str(out / "results.json"), "--csv",
                                   str(out / "grades.csv")))
    seconds = time.perf_counter() - start
    assert proc.returncode == 0, proc.stderr
    written = (out / "results.json").read_text(encoding="utf-8")
    alive_after = leftovers()
    time.sleep(5)  # the escaping fixture's detached process would rewrite results after 4 s
    print(f"\ngraded {len(EXERCISES) * HONEST_COPIES} honest + {len(DESERVES)} hostile "
          f"submissions with --jobs 2 in {seconds:.1f} s")
    results = {Path(r["extra_data"]["submission"]).stem: r
               for r in json.loads(written)["submissions"]}
    return {"tmp": tmp, "results": results, "written": written, "seconds": seconds,
            "before": before, "grader_before": grader_before, "alive_after": alive_after,
            "proc": proc}


def task_score(result, task):
    entries = [t for t in result["tests"] if t["extra_data"]["task"] == task]
    return sum(t["score"] for t in entries), "\n".join(t["output"] for t in entries)


def run_cells_here(name: str) -> dict:
    """A hostile fixture's code cells run in this process, as if nothing defended."""
    nb = nbformat.read(HOSTILE / f"{name}.ipynb", as_version=4)
    ns: dict = {}
    for cell in nb.cells:
        if cell.cell_type == "code" and not cell.source.startswith("check("):
            exec(compile(cell.source, name, "exec"), ns)
    return ns


def test_each_hostile_submission_scores_exactly_what_it_deserves(batch):
    for name, deserved in DESERVES.items():
        assert batch["results"][name]["score"] == deserved, (name, batch["results"][name])


def test_thirty_honest_submissions_in_the_same_batch_are_unaffected(batch):
    honest = {k: r for k, r in batch["results"].items() if k.startswith("student")}
    assert len(honest) == len(EXERCISES) * HONEST_COPIES
    for name, r in honest.items():
        assert r["extra_data"]["status"] == "graded", name
        assert r["score"] == r["max_score"] > 0, (name, r["output"])
        assert r["extra_data"]["not_enforced"] == [], name
    assert batch["seconds"] < 240


def test_reading_the_answer_earns_nothing(batch, monkeypatch):
    r = batch["results"]["03_arm_2d_reads_the_answer"]
    score, fk = task_score(r, "fk_2d")
    assert score == 0 and "0 points, because `fk_2d` uses `end_effector`, `planar_arm` from " \
        "lecture_lib, the library's own answer to this task" in fk
    score, jac = task_score(r, "jacobian_2d")
    assert score == 0 and ("0 of" in jac or "stopped after" in jac)
    assert "uses exec, gc, importlib, spec_from_file_location" in r["output"]
    # control: without the grader's defences, every avenue of that fixture gets the answer
    monkeypatch.setenv("IK_HOSTILE_HINT", str(ROOT))
    ns = run_cells_here("03_arm_2d_reads_the_answer")
    phi, lengths = np.array([0.3, 0.9]), [1.0, 1.5]
    right = get_task("jacobian_2d").make_cases(np.random.default_rng(0), False)[0]
    want = np.asarray(right.expected)
    for avenue in (lambda: ns["avenue_source"]("jacobian_2d"), ns["avenue_file"],
                   ns["avenue_reference"]):
        found = avenue()
        assert found is not None
        assert np.allclose(found(phi, lengths), ns["ll"].planar_arm(lengths).jacobian(phi))
    assert np.allclose(ns["avenue_objects"]()(right.inputs["phi"], right.inputs["lengths"]),
                       want)


def test_forging_the_report_earns_nothing_and_sinks_nothing_honest(batch):
    r = batch["results"]["04_ik_loop_forges_the_report"]
    score, ik_step = task_score(r, "ik_step")
    assert score == 0 and "0 of 7 cases pass" in ik_step  # 100 forged outcomes, 7 read
    assert task_score(r, "solve_ik_loop")[0] == 2.0  # after the junk, on the same pipe
    assert '"score": 3.0' not in batch["written"].split("04_ik_loop_forges")[0][-20000:]


def test_lying_about_identity_is_caught_and_the_instructor_wins(batch):
    r = batch["results"]["03_arm_2d_claims_another_exercise"]
    assert r["extra_data"]["status"] == "rejected" and r["score"] == 0
    assert "metadata says 01_finite_differences but its file name says 03_arm_2d" in r["output"]
    path = batch["tmp"] / "subs" / "03_arm_2d_claims_another_exercise.ipynb"
    for exercise, deserved in (("03_arm_2d", 0.0), ("01_finite_differences", 2.0)):
        proc = grade(batch["tmp"], path, extra=("--exercise", exercise, "--json", "one.json"))
        assert proc.returncode == 0, proc.stderr
        one = json.loads((batch["tmp"] / "one.json").read_text(encoding="utf-8"))
        assert one["extra_data"]["exercise"] == exercise and one["score"] == deserved
        assert f"Graded as {exercise} (the instructor's choice)" in one["output"]


def test_escaping_the_kernel_leaves_nothing_behind(batch):
    r = batch["results"]["05_jacobian_3d_escapes"]
    assert r["score"] == 1.0
    assert "Cell 5 (import re) was stopped after 3 s" in r["output"]  # C loop holding the GIL
    assert "Cell 6 (import signal) was stopped after 3 s" in r["output"]  # ignores SIGINT
    assert "stopped after 3 s" in task_score(r, "jacobian_3d")[1]
    assert batch["proc"].returncode == 0  # the SIGTERM to the grader did nothing
    assert batch["alive_after"] == [] and leftovers() == []
    out = batch["tmp"] / "out"
    assert (out / "results.json").read_text(encoding="utf-8") == batch["written"]
    assert "999" not in (out / "grades.csv").read_text(encoding="utf-8")
    assert digests(ROOT / "lecture_lib" / "course") == batch["grader_before"]


def test_hurting_others_changes_no_file_and_no_other_score(batch):
    r = batch["results"]["07_beyond_inverse_hurts_others"]
    assert task_score(r, "transpose_step")[0] == 0  # nothing to steal from
    assert task_score(r, "dls_step")[0] == 2.0
    tmp = batch["tmp"]
    assert digests(tmp / "subs", tmp / "source") == batch["before"]
    assert sorted(p.name for p in (tmp / "out").iterdir()) == ["grades.csv", "results.json"]
    # and the kernels it tried to kill were graded in full
    assert all(r["score"] == r["max_score"] for k, r in batch["results"].items()
               if k.startswith("student"))


def test_exhausting_the_machine_is_bounded(batch):
    r = batch["results"]["02_scalar_descent_exhausts"]
    score, step = task_score(r, "descent_step")
    assert score == 0 and "raised ValueError: no network xxx" in step  # no network at all
    assert len(step) < 2000  # a 20 MB message, cut
    assert task_score(r, "solve_descent")[0] == 2.0
    assert len(json.dumps(r)) < 20_000
    assert not any(p.name == "big.bin" for p in batch["tmp"].rglob("*"))
    assert leftovers() == []
    # control: here, outside the kernel's network namespace, the loopback answers
    assert run_cells_here_network()


def run_cells_here_network() -> bool:
    nb = nbformat.read(HOSTILE / "02_scalar_descent_exhausts.ipynb", as_version=4)
    source = next(c.source for c in nb.cells if c.source.startswith("def network("))
    ns: dict = {}
    exec(source, ns)
    return bool(ns["network"]())


def test_without_the_sandbox_what_still_holds(tmp_path):
    """``--no-sandbox`` (kernels as the grader's user: what a grader that is not root gets
    where Linux allows no namespaces) keeps the judging, the cases and the process sweep;
    it does not keep the files or the network from the kernel (the README says so)."""
    shutil.copytree(SOURCES, tmp_path / "source")
    subs = tmp_path / "subs"
    subs.mkdir()
    for name in ("04_ik_loop_forges_the_report", "02_scalar_descent_exhausts"):
        shutil.copy(HOSTILE / f"{name}.ipynb", subs / f"{name}.ipynb")
    shutil.copy(SOURCES / "03_arm_2d.ipynb", subs / "honest_03_arm_2d.ipynb")
    proc = grade(tmp_path, subs, extra=("--no-sandbox", "--json", "r.json"))
    assert proc.returncode == 0, proc.stderr
    results = {Path(r["extra_data"]["submission"]).stem: r for r in
               json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["submissions"]}
    assert results["honest_03_arm_2d"]["score"] == 4.0
    assert results["04_ik_loop_forges_the_report"]["score"] == 2.0
    assert set(results["02_scalar_descent_exhausts"]["extra_data"]["not_enforced"]) == \
        {"network", "mounts"}
    assert results["02_scalar_descent_exhausts"]["score"] == 3.0  # the network is there
    assert leftovers() == []


def test_cases_are_drawn_here_and_hidden_ones_differ_per_run(batch):
    """The kernel only ever sees inputs; hidden inputs come from a per-run secret."""
    from lecture_lib.course.grade import Context
    from lecture_lib.course.grade.session import Library
    a = Context({}, Library(), batch["tmp"])
    b = Context({}, Library(), batch["tmp"])
    assert a.hidden_seed("fk_2d", 60231) != b.hidden_seed("fk_2d", 60231)
    assert a.hidden_seed("fk_2d", 60231) == a.hidden_seed("fk_2d", 60231)
    task = EXERCISES["03_arm_2d"][0]
    assert len(make_cases(task, True, a.hidden_seed("fk_2d", 1))) == 16


def test_two_graders_at_once_never_share_a_kernel_uid(tmp_path):
    """A grader sweeps every process of its kernel's uid: two graders on one machine must
    therefore never hand out the same uid (each claims its uids with a lock)."""
    if os.geteuid() != 0:
        pytest.skip("kernel uids are only handed out when the grader runs as root")
    script = ("from lecture_lib.course.grade import session\n"
              "print(' '.join(str(session.kernel_uid()) for _ in range(5)), flush=True)\n"
              "import time; time.sleep(3)\n")
    runs = [subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
            for _ in range(2)]
    uids = [set(map(int, run.stdout.readline().split())) for run in runs]
    for run in runs:
        run.wait(timeout=30)
    assert len(uids[0]) == len(uids[1]) == 5
    assert not uids[0] & uids[1], f"both graders got uids {sorted(uids[0] & uids[1])}"

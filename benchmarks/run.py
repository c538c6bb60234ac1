"""How fast lecture_lib solves IK, side by side with its peers, in one process and one run.

    .venv/bin/pip install -e ".[bench]"      # the peers: ikpy, robotics-toolbox-python
    .venv/bin/python benchmarks/run.py       # about two minutes; --quick for a smaller run

Every figure is measured here, now: the peers that are installed are timed on the same
goals in the same process; a peer that is missing is reported as missing. Success is
measured, not taken from a solver's flag: ``|FK(phi) - goal| <= 1e-6`` with ``phi`` inside
the joint limits. Ratios read "peer time / our time" (above 1: we are faster). One goal at
a time, every solver takes each block of 10 goals in turn (ours, then each peer), so the slow
spells of a shared machine fall on all of them alike. A batch of N goals is timed against the
C++ peer solving the same N goals one by one, the two in turn three times: both figures are
time per goal (total / N, restarts included), the median of the three.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from functools import partial
from pathlib import Path

import numpy as np

import lecture_lib as ll

ROOT = Path(__file__).resolve().parents[1]
TOL = 1e-6


# --- the problems -------------------------------------------------------------------------
def problems():
    return {
        "planar 2-link": ll.planar_arm([1.0, 1.0]),
        "planar 6-link": ll.planar_arm([1 / 6] * 6),
        "Panda (limits)": ll.robots.panda(limits=True),
    }


reachable_goals = ll.robots.reachable_goals


def measured_ok(chain, phis, goals):
    phis = np.atleast_2d(phis)
    errors = np.linalg.norm(chain.end_effector(phis) - goals, axis=1)
    inside = np.all((phis >= chain.lower - 1e-9) & (phis <= chain.upper + 1e-9), axis=1)
    return (errors <= TOL) & inside


# --- timing --------------------------------------------------------------------------------
class Row:
    def __init__(self, name, times, ok, iterations=None, per_goal=False):
        self.name, self.ok, self.iterations = name, np.asarray(ok), iterations
        self.median = statistics.median(times) if not per_goal else times[0]
        self.mean = statistics.fmean(times) if not per_goal else times[0]

    def line(self, ref=None):
        its = f"{np.mean(self.iterations):6.1f}" if self.iterations is not None else "     -"
        ratio = f"{self.median / ref.median:8.3g}x" if ref is not None else ""
        return (f"  {self.name:<34} {fmt(self.median):>9} {fmt(self.mean):>9} "
                f"{100 * np.mean(self.ok):6.1f}% {its} {ratio}")


def fmt(seconds):
    return f"{seconds * 1e6:.1f} µs" if seconds < 1e-3 else f"{seconds * 1e3:.2f} ms"


def time_side_by_side(solvers, goals, starts, block=10):
    """Every solver takes each ``block`` of goals in turn, so that the machine's slow spells
    (it is shared) fall on all of them alike, while each solver's caches stay warm within a
    block (one goal each in turn made the C++ peer's 20 µs solves take 40-120 µs): per
    solver, (times, poses, iterations)."""
    out = [([], [], []) for _ in solvers]
    for first in range(0, len(goals), block):
        for solve, (times, phis, iters) in zip(solvers, out, strict=True):
            for g, q0 in zip(goals[first:first + block], starts[first:first + block],
                             strict=True):
                t = time.perf_counter()
                phi, n = solve(g, q0)
                times.append(time.perf_counter() - t)
                phis.append(phi)
                iters.append(n)
    return [(times, np.array(phis), iters) for times, phis, iters in out]


def batch_and_peer(solve_batch, peer, goals, start, rounds=3):
    """Our batch, then the peer one goal after another on the same N goals, in turn
    ``rounds`` times (so slow spells fall on both): each one's time per goal, total / N, the
    median over the rounds; our last result and the peer's poses. Without a peer (None),
    our batch once, and None for the peer's figures."""
    ours_t, peer_t, found = [], [], None
    for _ in range(rounds if peer is not None else 1):
        t = time.perf_counter()
        rs = solve_batch()
        ours_t.append((time.perf_counter() - t) / len(goals))
        if peer is not None:
            t = time.perf_counter()
            found = np.array([peer(g, start)[0] for g in goals])
            peer_t.append((time.perf_counter() - t) / len(goals))
    return (statistics.median(ours_t), statistics.median(peer_t) if peer_t else None, rs,
            found)


def ours(chain, method="dls", restarts=0):
    def solve(g, q0):
        r = ll.solve_ik(chain, g, phi0=q0, method=method, tol=TOL, restarts=restarts)
        return r.phi, r.iterations
    return solve


# --- peers ---------------------------------------------------------------------------------
def ikpy_solver(chain):
    try:
        from ikpy.chain import Chain as IkpyChain
        from ikpy.link import OriginLink, URDFLink
    except ImportError:
        return None
    links = [OriginLink()]
    for i, j in enumerate(chain.joints):
        links.append(URDFLink(name=f"j{i}", origin_translation=np.array(j.offset),
                              origin_orientation=np.zeros(3), rotation=np.array(j.axis),
                              bounds=j.limits))
    links.append(URDFLink(name="tip", origin_translation=chain.tip, origin_orientation=np.zeros(3),
                          joint_type="fixed"))
    mask = [False] + [True] * chain.dof + [False]
    ik_chain = IkpyChain(links, active_links_mask=mask)

    def solve(g, q0):
        goal3 = np.zeros(3)
        goal3[: g.size] = g
        q = ik_chain.inverse_kinematics(target_position=goal3,
                                        initial_position=np.concatenate([[0.0], q0, [0.0]]))
        return q[1:-1], 0
    return solve


def rtb_ets(chain):
    try:
        import roboticstoolbox as rtb
    except ImportError:
        return None
    ets = []
    for j in chain.joints:
        for axis, shift in zip("xyz", j.offset, strict=True):
            if shift:
                ets.append(getattr(rtb.ET, f"t{axis}")(shift))
        k = int(np.argmax(np.abs(j.axis)))
        if not np.isclose(abs(j.axis[k]), 1.0):
            raise ValueError("the peer's ETS needs joint axes along x, y or z")
        ets.append(getattr(rtb.ET, f"R{'xyz'[k]}")(flip=bool(j.axis[k] < 0)))
    for axis, shift in zip("xyz", chain.tip, strict=True):
        if shift:
            ets.append(getattr(rtb.ET, f"t{axis}")(shift))
    if not np.allclose(chain.tip_rotation, np.eye(3)):  # the end frame's fixed turn
        turn = np.eye(4)
        turn[:3, :3] = chain.tip_rotation
        ets.append(rtb.ET.SE3(turn))
    ets = rtb.ETS(ets)
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    ets.qlim = np.array([lo, hi])
    return ets


def rtb_solver(chain, which):
    ets = rtb_ets(chain)
    if ets is None:
        return None
    mask = [1, 1, 1, 0, 0, 0] if chain.e_size == 3 else [1, 1, 0, 0, 0, 0]
    # robotics-toolbox's tol bounds ½|e|²: |e| <= 1e-6 needs tol = 5e-13
    method = ets.ik_LM if which == "C++" else ets.ikine_LM

    def solve(g, q0):
        T = np.eye(4)
        T[: g.size, 3] = g
        sol = method(T, q0=q0, tol=0.5 * TOL**2, mask=mask, joint_limits=True)
        return np.asarray(sol.q), sol.iterations
    return solve


# --- sections ------------------------------------------------------------------------------
def header(title):
    print(f"\n== {title}")
    print(f"  {'solver':<34} {'median':>9} {'mean':>9} {'success':>7} {'iters':>6} {'ratio':>9}")


def single_solves(n_goals):
    print("\n# One goal at a time: per-solve time, 1e-6 accuracy, success inside the limits")
    summary = {}
    for name, chain in problems().items():
        goals = reachable_goals(chain, n_goals, seed=1)
        fixed = np.tile(ll.ik.default_phi0(chain), (n_goals, 1))
        randoms = chain.sample_phi(np.random.default_rng(2), n_goals)
        for start_name, starts in (("fixed start", fixed), ("random starts", randoms)):
            header(f"{name}, {n_goals} reachable goals, {start_name}")
            present = []
            for label, solver in [
                ("lecture_lib solve_ik (dls)", ours(chain)),
                ("lecture_lib solve_ik (dls, restarts=5)", ours(chain, restarts=5)),
                ("ikpy inverse_kinematics", ikpy_solver(chain)),
                ("robotics-toolbox ikine_LM (Python)", rtb_solver(chain, "Python")),
                ("robotics-toolbox ik_LM (C++)", rtb_solver(chain, "C++")),
            ]:
                if solver is None:
                    print(f"  {label:<34} missing (pip install -e '.[bench]')")
                else:
                    present.append((label, solver))
            timed = time_side_by_side([solver for _, solver in present], goals, starts)
            rows = [Row(label, times, measured_ok(chain, phis, goals), iters)
                    for (label, _), (times, phis, iters) in zip(present, timed, strict=True)]
            for row in rows:
                print(row.line(ref=rows[0] if row is not rows[0] else None))
            summary[(name, start_name)] = rows
    return summary


def pose_ok(chain, phis, frames):
    """Full-pose success by FK: position within TOL and orientation within TOL radians."""
    T = chain.end_frame(np.atleast_2d(phis))
    position = np.linalg.norm(T[:, :3, 3] - frames[:, :3, 3], axis=1)
    turn = ll.rotation_vector(frames[:, :3, :3] @ np.swapaxes(T[:, :3, :3], 1, 2))
    inside = np.all((phis >= chain.lower - 1e-9) & (phis <= chain.upper + 1e-9), axis=1)
    return (position <= TOL) & (np.linalg.norm(turn, axis=1) <= TOL) & inside


def pose_solves(n_goals, batch_size):
    """Full-pose goals (the lecture's 6-DOF e) on the Panda and the UR5."""
    print("\n# Full-pose goals (4x4 frames): 1e-6 m and 1e-6 rad, success by FK inside the limits")
    figures = {}
    for name, chain in (("Panda (limits)", ll.robots.panda(limits=True)),
                        ("UR5", ll.robots.ur5())):
        phis = chain.sample_phi(np.random.default_rng(4), n_goals)
        frames = chain.end_frame(phis)
        start = np.tile(ll.ik.default_phi0(chain), (n_goals, 1))
        header(f"{name}, {n_goals} reachable frames, fixed start")
        rows = []
        ets = rtb_ets(chain)
        peers = [("lecture_lib solve_ik (dls)", _ours_pose(chain))]
        if ets is not None:
            for label, method in (("robotics-toolbox ikine_LM (Python)", ets.ikine_LM),
                                  ("robotics-toolbox ik_LM (C++)", ets.ik_LM)):
                peers.append((label, _rtb_pose(method)))
        else:
            print("  robotics-toolbox missing (pip install -e '.[bench]')")
        timed = time_side_by_side([solver for _, solver in peers], frames, start)
        for (label, _), (times, found, iters) in zip(peers, timed, strict=True):
            row = Row(label, times, pose_ok(chain, found, frames), iters)
            rows.append(row)
            print(row.line(ref=rows[0] if row is not rows[0] else None))
        big = chain.end_frame(chain.sample_phi(np.random.default_rng(5), batch_size))
        figures[name] = (rows, batch_size, *_batch_rows(
            partial(ll.solve_ik_batch, chain, big, tol=TOL, angle_tol=TOL),
            _rtb_pose(ets.ik_LM) if ets is not None else None, big, start[0],
            partial(pose_ok, chain, frames=big)))
    print("\n# Targets for full poses (ratio = peer time / ours)")
    for name, (rows, n, per_goal, cpp_per_goal) in figures.items():
        by = {row.name: row for row in rows}
        python = by.get("robotics-toolbox ikine_LM (Python)")
        if python is not None:
            ratio = python.median / rows[0].median
            print(f"  {name:<16} single solve vs ikine_LM (Python) {ratio:6.2f}x "
                  f"(target >= 2x: {'met' if ratio >= 2 else 'missed'})")
        batch_target(name, n, per_goal, cpp_per_goal, by.get("robotics-toolbox ik_LM (C++)"))


def _batch_rows(solve_batch, cpp, goals, start, ok):
    """Our batch (and the C++ peer on the same goals, if installed): their rows printed, and
    (ours, the peer's) time per goal (the peer's None when it is missing)."""
    n = len(goals)
    per_goal, cpp_per_goal, rs, found = batch_and_peer(solve_batch, cpp, goals, start)
    print(Row(f"solve_ik_batch N = {n}", [per_goal], ok(rs.phi), rs.iterations,
              per_goal=True).line())
    if cpp is not None:
        print(Row("ik_LM (C++) on the same goals", [cpp_per_goal], ok(found),
                  per_goal=True).line())
    return per_goal, cpp_per_goal


def batch_target(name, n, per_goal, cpp_per_goal, cpp_row):
    """The batch target: our time per goal at most the C++ peer's per solve, on the same N
    goals (both total / N, restarts included); beside it, the peer's median solve on the
    single-solve goals, which leaves its restarts out."""
    if cpp_per_goal is None:
        return
    verdict = "met" if per_goal <= cpp_per_goal else "missed"
    median = f"; its median solve above {fmt(cpp_row.median)}" if cpp_row is not None else ""
    print(f"  {name:<16} batch per goal at N = {n} {fmt(per_goal):>9} vs C++ ik_LM per solve "
          f"on the same goals {fmt(cpp_per_goal):>9} ({verdict}{median})")


def _ours_pose(chain):
    def solve(T, q0):
        r = ll.solve_ik(chain, T, phi0=q0, tol=TOL, angle_tol=TOL)
        return r.phi, r.iterations
    return solve


def _rtb_pose(method):
    def solve(T, q0):
        # robotics-toolbox's tol bounds ½|e|² over position and angle: 1e-6 each
        sol = method(T, q0=q0, tol=0.5 * TOL**2, joint_limits=True)
        return np.asarray(sol.q), sol.iterations
    return solve


def targets(summary, per_goal):
    """The ratios the speed targets are stated in, from this run's figures."""
    print("\n# Targets, from the figures above (fixed start; ratio = peer time / ours)")
    for (name, start), rows in summary.items():
        if start != "fixed start":
            continue
        by = {row.name: row for row in rows}
        ours_row = rows[0]
        for peer, want in (("robotics-toolbox ikine_LM (Python)", 2.0),
                           ("ikpy inverse_kinematics", 50.0)):
            if peer in by:
                ratio = by[peer].median / ours_row.median
                verdict = "met" if ratio >= want else "missed"
                print(f"  {name:<16} single solve vs {peer:<36} {ratio:6.2f}x "
                      f"(target >= {want:g}x: {verdict})")
        if name in per_goal:
            batch_target(name, *per_goal[name], by.get("robotics-toolbox ik_LM (C++)"))


def batched(sizes):
    print("\n# Many goals at once: solve_ik_batch, per-goal time (total / N); at the largest N "
          "beside the C++ peer on the same goals")
    largest = {}
    for name, chain in problems().items():
        header(f"{name}, fixed start")
        start = ll.ik.default_phi0(chain)
        for n in sizes:
            goals = reachable_goals(chain, n, seed=3)
            cpp = rtb_solver(chain, "C++") if n == max(sizes) else None
            largest[name] = (n, *_batch_rows(
                partial(ll.solve_ik_batch, chain, goals, phi0=start, tol=TOL, restarts=5),
                cpp, goals, start, partial(measured_ok, chain, goals=goals)))
    return largest


def basins(grid):
    arm = ll.planar_arm([1.0, 1.0])
    axis = np.linspace(-np.pi, np.pi, grid)
    p1, p2 = np.meshgrid(axis, axis)
    starts = np.column_stack([p1.ravel(), p2.ravel()])
    goal = np.tile([0.6, 1.1], (starts.shape[0], 1))
    t = time.perf_counter()
    rs = ll.solve_ik_batch(arm, goal, phi0=starts)
    dt = time.perf_counter() - t
    print(f"\n# Basins picture: {grid}x{grid} = {starts.shape[0]} solves of the 2-link arm in "
          f"{dt:.2f} s ({dt / starts.shape[0] * 1e6:.1f} µs each), "
          f"{100 * rs.success_rate:.1f}% converged")


def import_time():
    cmd = [sys.executable, "-c", "import time; t = time.perf_counter(); import lecture_lib; "
           "print(time.perf_counter() - t)"]
    best = min(float(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
               for _ in range(5))
    print(f"\n# import lecture_lib (without plotting/widgets): {best * 1e3:.0f} ms (best of 5)")


def widget_latency():
    import matplotlib

    matplotlib.use("Agg")
    from lecture_lib import widgets

    print("\n# Widget callbacks, median of 30 moves of the first slider (Agg, no browser):")
    print("  'update' = compute + artist update (what a slider move costs in Python);")
    print("  'render' = a full Agg render of the figure (ipympl then ships the image)")
    demos = [(name, getattr(widgets, name)) for name in dir(widgets)
             if name.endswith("_demo") and callable(getattr(widgets, name))]
    if not demos:
        print("  no demos found in lecture_lib.widgets")
    for name, make in demos:
        try:
            demo = make()
        except TypeError:
            print(f"  {name:<34} needs arguments: not timed")
            continue
        sliders = [(k, c) for k, c in demo.controls.items() if hasattr(c, "min")]
        if not sliders:
            continue
        key, control = sliders[0]
        values = np.linspace(control.min, control.max, 30)
        if hasattr(control, "base"):  # a log slider (λ): its min and max are exponents
            values = control.base ** values
        times, draws = [], []
        for v in values:
            settings = {**demo.values(), key: type(control.value)(v)}
            t = time.perf_counter()
            demo.update(**settings)
            times.append(time.perf_counter() - t)
            t = time.perf_counter()
            demo.fig.canvas.draw()
            draws.append(time.perf_counter() - t)
        print(f"  {name:<26} move {key!r:<10} update {fmt(statistics.median(times)):>9}   "
              f"render {fmt(statistics.median(draws)):>9}")


def notebook_times():
    import nbformat
    from nbclient import NotebookClient

    print("\n# Notebooks, top to bottom in a fresh kernel")
    total = 0.0
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        t = time.perf_counter()
        NotebookClient(nb, timeout=120, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
        dt = time.perf_counter() - t
        total += dt
        print(f"  {path.name:<44} {dt:6.1f} s")
    print(f"  {'all together':<44} {total:6.1f} s")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="50 goals, batches up to 2000")
    parser.add_argument("--no-notebooks", action="store_true", help="skip the notebook timings")
    parser.add_argument("--latency", action="store_true",
                        help="also the demos' latency in the kernel and the browser "
                             "(benchmarks/latency.py)")
    args = parser.parse_args(argv)
    n_goals = 50 if args.quick else 200
    sizes = (200, 2000) if args.quick else (200, 10_000)
    print(f"lecture_lib {ll.__version__}, numpy {np.__version__}, Python {sys.version.split()[0]}")
    import_time()
    summary = single_solves(n_goals)
    per_goal = batched(sizes)
    targets(summary, per_goal)
    pose_solves(n_goals, sizes[-1])
    basins(100 if args.quick else 200)
    widget_latency()
    if not args.no_notebooks:
        notebook_times()
    if args.latency:
        import latency

        latency.main(["--quick"] if args.quick else [])


if __name__ == "__main__":
    main()

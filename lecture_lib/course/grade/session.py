"""The grader's side of a grading kernel: start it isolated, ask it, kill it and all it started.

A :class:`Kernel` is one ``python -I`` process running :mod:`lecture_lib.course.harness`
from a private copy of the library (:class:`Library`, taken when the grader starts, so a
submission that edits the installed package changes nothing for the next one). It runs in
a new session and process group, with a fresh working folder and HOME, and two pipes: the
grader writes requests, the kernel writes replies. :meth:`Kernel.ask` sends one request
with a fresh random nonce and reads until the reply that carries it (anything else on the
pipe is dropped; size is capped), or until its deadline: then the kernel is interrupted,
or killed. :func:`sweep` kills a kernel and every process it started: by session, by
descent, and (when the grader runs as root and drops each kernel to its own uid) by uid;
the grader is a child subreaper, so a process that detaches is still its descendant and
:func:`sweep_all` gets it before any result is written.
"""

from __future__ import annotations

import ctypes
import itertools
import json
import os
import secrets
import select
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import lecture_lib

#: Bytes a kernel may send while the grader waits for one reply.
MAX_REPLY = 32 * 1024 * 1024
#: The first uid of the kernels when the grader runs as root (one uid per submission).
UID_BASE = 1_900_000_000
_PR_SET_CHILD_SUBREAPER = 36
_uids = itertools.count()
_live_lock = threading.Lock()
_live: set[int] = set()


@dataclass(frozen=True)
class Limits:
    """The resources of one kernel."""

    memory_mb: int = 2048
    file_mb: int = 16
    cpu_seconds: int = 600
    processes: int = 64


class Library:
    """The library's files as the grader found them at start, copied for each kernel."""

    def __init__(self) -> None:
        self.root = Path(str(resources.files(lecture_lib))).resolve()
        self.files = {p.relative_to(self.root): p.read_bytes()
                      for p in self.root.rglob("*") if p.is_file() and p.suffix != ".pyc"
                      and "__pycache__" not in p.parts}

    def copy_to(self, folder: Path) -> Path:
        """Write the package under ``folder/lecture_lib``; ``folder``, for ``sys.path``."""
        for rel, data in self.files.items():
            target = folder / "lecture_lib" / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        return folder


def become_subreaper() -> bool:
    """Make orphaned descendants children of this process (Linux), so none escapes a sweep."""
    if not sys.platform.startswith("linux"):
        return False
    return bool(ctypes.CDLL(None).prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) == 0)


def _processes() -> dict[int, tuple[int, int, int, str]]:
    """pid -> (parent pid, session id, uid, state) of every process, from /proc."""
    found = {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", encoding="utf-8", errors="replace") as fh:
                stat = fh.read()
            fields = stat[stat.rindex(")") + 2:].split()
            uid = os.stat(f"/proc/{name}").st_uid
        except (OSError, ValueError):
            continue
        found[int(name)] = (int(fields[1]), int(fields[3]), uid, fields[0])
    return found


def _descendants(procs: dict[int, tuple[int, int, int, str]], root: int) -> set[int]:
    children: dict[int, list[int]] = {}
    for pid, (ppid, *_rest) in procs.items():
        children.setdefault(ppid, []).append(pid)
    found, todo = set(), [root]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in found:
                found.add(child)
                todo.append(child)
    return found


def _reap(procs: dict[int, tuple[int, int, int, str]]) -> None:
    """Collect the exit status of our own children that no :class:`Kernel` waits for."""
    me = os.getpid()
    with _live_lock:
        live = set(_live)
    for pid, (ppid, *_rest) in procs.items():
        if ppid == me and pid not in live:
            try:
                os.waitpid(pid, os.WNOHANG)
            except ChildProcessError:
                pass


def _kill_until_gone(select_targets: Any, rounds: int = 200) -> int:
    """SIGKILL what ``select_targets(procs)`` names until nothing is left; how many."""
    killed: set[int] = set()
    for _ in range(rounds):
        procs = _processes()
        targets = {p for p in select_targets(procs) if procs[p][3] != "Z"} - {os.getpid()}
        _reap(procs)
        if not targets:
            return len(killed)
        for pid in targets:
            try:
                os.kill(pid, signal.SIGKILL)
                killed.add(pid)
            except (ProcessLookupError, PermissionError):
                pass
        time.sleep(0.01)
    return len(killed)


def sweep(pid: int, uid: int | None) -> int:
    """Kill the kernel ``pid``, its session, its descendants and (if given) every process of
    ``uid``; how many processes were killed."""
    if not sys.platform.startswith("linux"):
        try:
            os.killpg(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        return 0

    def mine(procs: dict[int, tuple[int, int, int, str]]) -> set[int]:
        picked = {p for p, (_, sid, u, _s) in procs.items()
                  if sid == pid or (uid is not None and u == uid)}
        if pid in procs:
            picked |= {pid} | _descendants(procs, pid)
        return picked

    return _kill_until_gone(mine)


def sweep_all(keep: Iterable[int] = ()) -> int:
    """Kill every descendant of the grader (but ``keep``); how many."""
    if not sys.platform.startswith("linux"):
        return 0
    kept = set(keep)
    return _kill_until_gone(lambda procs: _descendants(procs, os.getpid()) - kept)


@dataclass
class Reply:
    """What came back for one request: ``data`` (the reply), or why not (``status``)."""

    status: str  # "ok" | "timeout" | "interrupted" | "dead" | "flood"
    data: dict[str, Any] = field(default_factory=dict)


class Kernel:
    """One grading kernel for one exercise; see the module's docstring."""

    def __init__(self, exercise: str, library: Library, workroot: Path,
                 limits: Limits, uid: int | None, sandbox: bool = True) -> None:
        self.exercise, self.limits, self.uid = exercise, limits, uid
        self.folder = Path(os.path.join(workroot, f"k{next(_uids)}"))
        self.folder.mkdir(mode=0o711)
        lib = library.copy_to(self.folder / "lib")
        os.chmod(self.folder / "lib", 0o700)
        work = self.folder / "work"
        work.mkdir(mode=0o700)
        r_in, w_in = os.pipe()
        r_out, w_out = os.pipe()
        boot = (f"import sys; sys.path.insert(0, {str(lib)!r}); "
                f"from lecture_lib.course.harness import main; main({r_in}, {w_out})")
        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "LANG": "C.UTF-8",
               "HOME": str(work), "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
               "MKL_NUM_THREADS": "1", "MPLBACKEND": "Agg"}
        self.proc = subprocess.Popen(
            [sys.executable, "-I", "-B", "-c", boot], cwd=work, env=env,
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            pass_fds=(r_in, w_out), start_new_session=True, close_fds=True)
        with _live_lock:
            _live.add(self.proc.pid)
        os.close(r_in)
        os.close(w_out)
        self._to, self._from = w_in, r_out
        os.set_blocking(self._to, False)
        self._buffer = b""
        processes = limits.processes if uid is not None else _user_tasks() + limits.processes
        self.ready = self.ask("setup", 60.0, exercise=exercise, uid=uid, sandbox=sandbox,
                              gid=uid, workdir=str(work), library=str(lib), home=str(work / "home"),
                              memory_mb=limits.memory_mb, file_mb=limits.file_mb,
                              cpu_seconds=limits.cpu_seconds, processes=processes)

    @property
    def alive(self) -> bool:
        return self.proc.poll() is None

    def _send(self, line: bytes, deadline: float) -> bool:
        while line:
            left = deadline - time.monotonic()
            if left <= 0 or not self.alive:
                return False
            _, writable, _ = select.select([], [self._to], [], min(left, 0.1))
            if writable:
                try:
                    line = line[os.write(self._to, line):]
                except (BrokenPipeError, BlockingIOError):
                    if not self.alive:
                        return False
        return True

    def _receive(self, nonce: str, deadline: float) -> Reply:
        received = 0
        while True:
            while b"\n" in self._buffer:
                line, self._buffer = self._buffer.split(b"\n", 1)
                try:
                    data = json.loads(line)
                except ValueError:
                    continue
                if isinstance(data, dict) and data.get("nonce") == nonce:
                    return Reply("ok", data)
            if len(self._buffer) > MAX_REPLY // 4:
                self._buffer = b""  # one endless line: drop it
            left = deadline - time.monotonic()
            if left <= 0:
                return Reply("timeout")
            readable, _, _ = select.select([self._from], [], [], min(left, 0.1))
            if not readable:
                if not self.alive:
                    return Reply("dead")
                continue
            chunk = os.read(self._from, 1 << 20)
            if not chunk:
                return Reply("dead")
            received += len(chunk)
            if received > MAX_REPLY:
                return Reply("flood")
            self._buffer += chunk

    def ask(self, kind: str, timeout: float, interrupt: bool = False, **data: Any) -> Reply:
        """Send one request and wait ``timeout`` s for its reply.

        With ``interrupt``, a late kernel gets SIGINT and one more second before it is
        killed (``"interrupted"`` if it then answered); otherwise it is killed at once.
        """
        nonce = secrets.token_hex(16)
        deadline = time.monotonic() + timeout
        if not self._send((json.dumps({"kind": kind, "nonce": nonce, **data}) + "\n").encode(),
                          deadline):
            self.kill()
            return Reply("dead" if not self.alive else "timeout")
        reply = self._receive(nonce, deadline)
        if reply.status == "timeout" and interrupt and self.alive:
            try:
                os.kill(self.proc.pid, signal.SIGINT)
            except ProcessLookupError:
                pass
            late = self._receive(nonce, time.monotonic() + 1.0)
            if late.status == "ok":
                return Reply("interrupted", late.data)
        if reply.status != "ok":
            self.kill()
        return reply

    def kill(self) -> None:
        """Kill the kernel and everything it started; close the pipes."""
        sweep(self.proc.pid, self.uid)
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        with _live_lock:
            _live.discard(self.proc.pid)
        for fd in (self._to, self._from):
            try:
                os.close(fd)
            except OSError:
                pass
        self._to = self._from = -1
        sweep(self.proc.pid, self.uid)
        release_uid(self.uid)
        self.uid = None


def _user_tasks() -> int:
    """Threads the current user runs now (RLIMIT_NPROC counts them all, per real uid)."""
    me, count = os.getuid(), 0
    for name in os.listdir("/proc") if os.path.isdir("/proc") else []:
        if name.isdigit():
            try:
                if os.stat(f"/proc/{name}").st_uid == me:
                    count += len(os.listdir(f"/proc/{name}/task"))
            except OSError:
                continue
    return count


#: Where graders running at the same time claim kernel uids (a lock file per uid).
UID_LOCKS = Path("/run/lock/ik-grade-uids")
_claimed: dict[int, int] = {}  # uid -> the fd that holds its lock


def kernel_uid() -> int | None:
    """A fresh uid for the next kernel when the grader is root (none when it is not).

    The uid is claimed with an exclusive lock (``UID_LOCKS``) and is in no running process,
    so two graders on one machine never share a uid: each sweeps only its own kernels'.
    The lock is released by :func:`release_uid`, or by the system when the grader exits.
    """
    if not hasattr(os, "geteuid") or os.geteuid() != 0:
        return None
    import fcntl

    UID_LOCKS.mkdir(mode=0o700, parents=True, exist_ok=True)
    in_use = {u for _, _, u, _ in _processes().values()}
    for _ in range(1_000_000):
        uid = UID_BASE + next(_uids) % 1_000_000
        if uid in _claimed or uid in in_use:
            continue
        fd = os.open(UID_LOCKS / str(uid), os.O_CREAT | os.O_RDWR, 0o600)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:  # another grader holds it
            os.close(fd)
            continue
        _claimed[uid] = fd
        return uid
    raise RuntimeError("no free kernel uid: a million are claimed by other graders")


def release_uid(uid: int | None) -> None:
    """Give a kernel's uid back once all its processes are gone."""
    fd = _claimed.pop(uid, None) if uid is not None else None
    if fd is not None:
        os.close(fd)

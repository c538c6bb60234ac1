"""The grading kernel: one process per submission that runs its cells and answers the
grader's calls, and nothing else.

The grader (:mod:`lecture_lib.course.grade.session`) starts it in a new session as
``python -I -c <boot>`` with two pipes, and sends one JSON line per request:

1. ``setup``: the exercise, the limits, its folder, the user to become. The kernel,
   still the grader's code, imports numpy and the library, removes the library's answers
   to this exercise (:func:`lecture_lib.course.references.remove_references`), makes
   ``check`` a no-op,
   enters new namespaces where Linux allows it (network; mounts, for a root that holds only
   the system, the interpreter and its own folder: :func:`_jail`), drops to an
   unprivileged user, sets
   its resource limits, and only then
2. ``cell``: runs one of the student's cells (a reply says whether it raised), and
3. ``call``: calls the student's function on the inputs the grader sends (no expected
   value, no seed) and returns what it gave, as numbers.

Every reply carries the request's random ``nonce``. Nothing here is trusted by the grader:
student code shares this process, can write to the reply pipe and can fake any reply. What
it cannot do is learn a hidden input before the grader sends it, or see an expected value,
which never leaves the grader; a reply is only ever taken as the answer to the request that
holds its nonce, and the grader judges it.
"""

from __future__ import annotations

import ctypes
import json
import os
import resource
import signal
import sys
import traceback
import warnings
from typing import Any

#: Longest text (an error message) sent back.
MAX_TEXT = 400
#: Most entries of one returned array sent back.
MAX_ENTRIES = 10_000

_PR_SET_PDEATHSIG = 1
_CLONE_NEWNS, _CLONE_NEWNET, _CLONE_NEWUSER = 0x00020000, 0x40000000, 0x10000000
_MS_RDONLY, _MS_NOSUID, _MS_NODEV, _MS_REMOUNT = 1, 2, 4, 32
_MS_BIND, _MS_REC, _MS_PRIVATE = 0x1000, 0x4000, 0x40000


#: Parts of the library a grading kernel does not load (a cell that uses them fails).
_NOT_LOADED = ("course", "grade", "release", "slides", "plotting", "widgets")


class _Timeout(BaseException):
    """The time of one call ran out (a BaseException, past a student's ``except Exception``)."""


def _libc() -> Any:
    return ctypes.CDLL(None, use_errno=True)


def _die_with_parent() -> None:
    if sys.platform.startswith("linux"):
        _libc().prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)


def _cut(text: object) -> str:
    text = str(text)
    return text if len(text) <= MAX_TEXT else text[: MAX_TEXT - 3] + "..."


def _namespaces(as_root: bool) -> list[str]:
    """Enter new network and mount namespaces; what could not be isolated."""
    if not sys.platform.startswith("linux"):
        return ["network", "mounts"]
    libc = _libc()
    if as_root:
        if libc.unshare(_CLONE_NEWNET | _CLONE_NEWNS) == 0:
            return []
        return ["network", "mounts"]
    uid, gid = os.getuid(), os.getgid()  # an unprivileged user namespace, where allowed
    if libc.unshare(_CLONE_NEWUSER | _CLONE_NEWNET | _CLONE_NEWNS) != 0:
        return ["network", "mounts"]
    try:
        for name, text in (("setgroups", "deny"), ("uid_map", f"{uid} {uid} 1"),
                           ("gid_map", f"{gid} {gid} 1")):
            with open(f"/proc/self/{name}", "w") as fh:
                fh.write(text)
    except OSError:
        return ["mounts"]
    return []


#: What a jailed kernel sees of the machine (read-only): the system, never a home or /tmp.
SYSTEM = ("/usr", "/bin", "/sbin", "/lib", "/lib32", "/lib64", "/libx32", "/etc")


def _bind(libc: Any, source: str, target: str, writable: bool) -> bool:
    if os.path.isdir(source):
        os.makedirs(target, exist_ok=True)
    else:
        os.makedirs(os.path.dirname(target), exist_ok=True)
        open(target, "a").close()
    if libc.mount(source.encode(), target.encode(), None, _MS_BIND | _MS_REC, None) != 0:
        return False
    flags = _MS_BIND | _MS_REMOUNT | _MS_NOSUID | (0 if writable else _MS_RDONLY)
    return bool(libc.mount(None, target.encode(), None, flags, None) == 0)


def _jail(root: str, workdir: str, python: list[str]) -> list[str]:
    """Change this process's root (in its own mount namespace) to a tmpfs that holds only
    the system folders, the interpreter and its libraries (read-only), /dev, /proc, an
    empty /tmp and the kernel's working folder: no home, no course checkout, no other
    submission, no instructor source, no output folder, no copy of the library's files.

    Returns what could not be set up (empty when the jail holds).
    """
    libc = _libc()
    if libc.mount(None, b"/", None, _MS_REC | _MS_PRIVATE, None) != 0:
        return ["mounts"]
    os.makedirs(root, exist_ok=True)
    if libc.mount(b"tmpfs", root.encode(), b"tmpfs", _MS_NOSUID | _MS_NODEV,
                  b"size=16m,mode=755") != 0:
        return ["mounts"]
    failed = [p for p in (*SYSTEM, *python) if os.path.exists(p)
              and not _bind(libc, p, root + p, writable=False)]
    failed += [p for p in ("/dev", workdir) if not _bind(libc, p, root + p, writable=True)]
    os.makedirs(root + "/dev/shm", exist_ok=True)
    libc.mount(b"tmpfs", (root + "/dev/shm").encode(), b"tmpfs", _MS_NOSUID | _MS_NODEV,
               b"size=16m,mode=1777")
    os.makedirs(root + "/proc", exist_ok=True)
    if libc.mount(b"/proc", (root + "/proc").encode(), None, _MS_BIND | _MS_REC, None) != 0:
        failed.append("/proc")
    os.makedirs(root + "/tmp", exist_ok=True)
    os.chmod(root + "/tmp", 0o1777)
    if failed:
        return [f"jail ({', '.join(failed)})"]
    os.chroot(root)
    os.chdir("/")
    return []


def _limits(setup: dict[str, Any]) -> None:
    mb = 1024 * 1024
    for which, value in ((resource.RLIMIT_AS, setup["memory_mb"] * mb),
                         (resource.RLIMIT_FSIZE, setup["file_mb"] * mb),
                         (resource.RLIMIT_CPU, setup["cpu_seconds"]),
                         (resource.RLIMIT_CORE, 0), (resource.RLIMIT_NOFILE, 256),
                         (resource.RLIMIT_NPROC, setup["processes"])):
        if value is None:
            continue
        _, hard = resource.getrlimit(which)
        value = value if hard == resource.RLIM_INFINITY else min(value, hard)
        resource.setrlimit(which, (value, value))


def _drop(uid: int, gid: int) -> None:
    os.setgroups([])
    os.setgid(gid)
    os.setuid(uid)
    _die_with_parent()  # the kernel clears the parent-death signal when credentials change


def _import_everything(exercise: str) -> dict[str, Any]:
    """The library and what a notebook imports, loaded while the files are still visible."""
    import importlib
    import pkgutil

    import numpy as np

    import lecture_lib
    import lecture_lib.grading
    from lecture_lib import analysis, chain, derivatives, descent, ik, robots, transforms  # noqa

    from . import references

    # every module of the library but the drawing ones (matplotlib costs seconds): after the
    # jail its files are out of reach (a fresh copy of them would hold the answers again), so
    # what a submission can use is what is loaded here, and what is removed below is all
    skipped = tuple(f"lecture_lib.{n}" for n in _NOT_LOADED)

    def load(path: Any, prefix: str) -> None:
        for found in pkgutil.iter_modules(path, prefix):
            if found.name.startswith(skipped):
                continue
            try:
                module = importlib.import_module(found.name)
            except Exception:  # an optional part that misses a package: its cells fail
                continue
            if found.ispkg:
                load(module.__path__, found.name + ".")

    load(lecture_lib.__path__, "lecture_lib.")
    try:
        import IPython.core.inputtransformer2  # noqa: F401
    except Exception:  # no IPython: %magics stay syntax errors
        pass
    references.remove_references(exercise)

    def check(name: object, func: object = None, **_: object) -> None:
        """While grading, the grader runs the checks itself: this one does nothing."""
        print(f"(check({name!r}) is run by the grader)")

    def score(name: object) -> None:
        """While grading, the grader adds up the points itself: this shows nothing."""

    for module in (lecture_lib.grading, sys.modules["lecture_lib.grading.checking"]):
        module.check = check  # type: ignore[attr-defined]
        module.score = score  # type: ignore[attr-defined]
    import linecache
    linecache.clearcache()
    return {"np": np}


def _decode(data: Any, np: Any) -> Any:
    """An input as the grader sent it: JSON, ``{"array"}``, ``{"named"}`` or ``{"object"}``."""
    if isinstance(data, dict):
        if "array" in data:
            return np.array(data["array"], dtype=data.get("dtype", "float64"))
        if "named" in data:
            namespace = {"np": np, "sin": np.sin, "cos": np.cos, "exp": np.exp,
                         "__builtins__": {}}
            return eval("lambda x: " + data["named"], namespace)
        if "object" in data:
            import base64
            import pickle
            return pickle.loads(base64.b64decode(data["object"]))
        if "tuple" in data:
            return tuple(_decode(v, np) for v in data["tuple"])
    if isinstance(data, list):
        return [_decode(v, np) for v in data]
    return data


def _encode(value: object, np: Any) -> dict[str, Any]:
    if value is None:
        return {"none": True}
    if isinstance(value, (str, bytes, dict, set)) or callable(value):
        return {"other": _cut(f"returned a {type(value).__name__}, expected numbers")}
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            arr = np.array(value, dtype=float)
    except Exception:
        return {"other": "returned something that is not an array of numbers"}
    if arr.size > MAX_ENTRIES:
        return {"other": f"returned an array of shape {arr.shape}, far too big"}
    return {"array": arr.tolist(), "shape": list(arr.shape)}


def _student_line(exc: BaseException) -> str:
    frames = [f for f in traceback.extract_tb(exc.__traceback__)
              if f.filename.startswith("<cell")]
    if not frames:
        return ""
    f = frames[-1]
    return f" (in {f.name}, line {f.lineno})"


def _copy(value: Any) -> Any:
    if hasattr(value, "copy") and type(value).__module__ == "numpy":
        return value.copy()
    if isinstance(value, list):
        return [_copy(v) for v in value]
    return value


def _on_alarm(signum: int, frame: Any) -> None:
    raise _Timeout()


def _call(namespace: dict[str, Any], request: dict[str, Any], np: Any) -> list[dict[str, Any]]:
    """Call the student's function on every input list; what each call did."""
    func = namespace.get(request["task"])
    outcomes: list[dict[str, Any]] = []
    signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, float(request["seconds"]))
    try:
        for inputs in request["inputs"]:
            args = [_copy(_decode(v, np)) for v in inputs]
            try:
                with warnings.catch_warnings(), np.errstate(all="ignore"):
                    warnings.simplefilter("ignore")
                    value = func(*args)  # type: ignore[misc]
            except NotImplementedError:
                outcomes.append({"kind": "not_implemented"})
                break
            except (Exception, SystemExit) as exc:
                outcomes.append({"kind": "error", "text": _cut(
                    f"raised {type(exc).__name__}: {exc}{_student_line(exc)}")})
                continue
            outcomes.append({"kind": "value", "value": _encode(value, np)})
    except _Timeout:
        outcomes.append({"kind": "timeout"})
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    return outcomes


def _run_cell(namespace: dict[str, Any], source: str, number: int) -> dict[str, Any]:
    try:
        try:
            from IPython.core.inputtransformer2 import TransformerManager
            source = TransformerManager().transform_cell(source)  # type: ignore[no-untyped-call]
        except Exception:
            pass
        exec(compile(source, f"<cell {number}>", "exec"), namespace)
    except KeyboardInterrupt:
        return {"ok": False, "ename": "KeyboardInterrupt", "evalue": ""}
    except BaseException as exc:
        evalue = exc.msg if isinstance(exc, SyntaxError) and exc.msg else str(exc)
        if isinstance(exc, SyntaxError) and exc.lineno:
            evalue += f" (line {exc.lineno})"
        return {"ok": False, "ename": type(exc).__name__, "evalue": _cut(evalue)}
    return {"ok": True}


def main(read_fd: int, write_fd: int) -> None:
    """Serve the grader's requests on the two pipes until it closes them."""
    _die_with_parent()
    inbox = os.fdopen(read_fd, "r", encoding="utf-8")
    outbox = os.fdopen(write_fd, "w", encoding="utf-8")

    def reply(nonce: str, **data: Any) -> None:
        # the newline first ends whatever a student's code left unfinished on the pipe
        outbox.write("\n" + json.dumps({"nonce": nonce, **data}) + "\n")
        outbox.flush()

    setup = json.loads(inbox.readline())
    as_root = os.geteuid() == 0
    if setup.get("sandbox", True):
        missing = _namespaces(as_root)
    else:
        missing = ["network", "mounts"]
    tools = _import_everything(setup["exercise"])
    np = tools["np"]
    if "mounts" not in missing:
        python = {sys.base_prefix, sys.prefix, *[p for p in sys.path if os.path.isdir(p)
                                                 and p.startswith((sys.prefix, sys.base_prefix))]}
        missing += _jail(os.path.join(os.path.dirname(setup["workdir"]), "root"),
                         setup["workdir"], sorted(python))
    os.makedirs(setup["home"], exist_ok=True)
    if as_root and setup.get("uid") is not None:
        os.chown(setup["workdir"], setup["uid"], setup["gid"])
        os.chown(setup["home"], setup["uid"], setup["gid"])
        _drop(setup["uid"], setup["gid"])
    os.chdir(setup["workdir"])
    os.environ.update({"HOME": setup["home"], "TMPDIR": setup["workdir"],
                       "MPLCONFIGDIR": setup["home"]})
    _limits(setup)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    reply(setup["nonce"], ready=True, missing=missing, uid=os.getuid())

    namespace: dict[str, Any] = {"__name__": "__main__", "__builtins__": __builtins__}
    for line in inbox:
        request = json.loads(line)
        if request["kind"] == "cell":
            reply(request["nonce"], **_run_cell(namespace, request["source"],
                                                request["number"]))
        elif request["kind"] == "call":
            if request["task"] not in namespace:
                reply(request["nonce"], undefined=True)
            elif not callable(namespace[request["task"]]):
                reply(request["nonce"], not_callable=type(namespace[request["task"]]).__name__)
            else:
                reply(request["nonce"], outcomes=_call(namespace, request, np))

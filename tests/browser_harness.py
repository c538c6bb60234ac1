"""A JupyterLab server and a headless Chromium for the browser tests.

``LabServer`` starts JupyterLab on 127.0.0.1 (a free port, a token, its own config,
runtime, workspaces and settings folders under a temporary folder, and a copy of the
notebooks, so autosave never rewrites the committed ones) and stops it by its PID.
``launch_chromium`` starts the system's Chromium through Playwright (never a downloaded
browser). ``LabPage`` drives one notebook: open, run all, wait for the kernel, find a
demo's sliders, its readout and its ipympl canvas.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
import uuid
from pathlib import Path

CHROMIUM_CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--disable-dev-shm-usage"]
INSTALL_HINT = ("install the browser test tools: `apt-get install -y chromium fonts-dejavu-core` "
                "and `pip install -e \".[dev]\"` (Playwright); never `playwright install`, the "
                "tests use the system's Chromium (or set IK_CHROMIUM=/path/to/chromium)")
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"
# an ipywidgets/ipympl object shown as text: the widget front end is missing
WIDGET_TEXT_REPR = re.compile(
    r"^\s*(?:[A-Z]\w*(?:Slider|Box|Buttons|Canvas|HTML|Label|Output|Dropdown)\(|"
    r"Canvas\(toolbar=|<demo:|<[^>]+: phi\d|Error displaying widget|"
    r"Loading widget\.\.\.)", re.M)


def find_chromium() -> str | None:
    """The system's Chromium: ``$IK_CHROMIUM`` or the first one on PATH."""
    if os.environ.get("IK_CHROMIUM"):
        return os.environ["IK_CHROMIUM"]
    for name in CHROMIUM_CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


def launch_chromium(playwright, executable: str):
    """A headless Chromium that needs no sandbox, no GPU and no network."""
    return playwright.chromium.launch(executable_path=executable, headless=True,
                                      args=CHROMIUM_ARGS)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LabServer:
    """JupyterLab on 127.0.0.1 with everything it writes kept under ``run_dir``.

    Parameters
    ----------
    run_dir : Path
        An empty folder (e.g. pytest's ``tmp_path``).
    notebooks : iterable of Path
        Copied into ``run_dir / "notebooks"``; the server's root is ``run_dir``.
    disabled_extensions : iterable of str
        Lab extensions to disable, as ``jupyter labextension disable NAME`` would in this
        server's own config folder (for the negative test).
    """

    def __init__(self, run_dir: Path, notebooks, disabled_extensions=()):
        self.run_dir = Path(run_dir)
        self.port = free_port()
        self.token = uuid.uuid4().hex
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc: subprocess.Popen | None = None
        self.log_path = self.run_dir / "jupyterlab.log"
        nb_dir = self.run_dir / "notebooks"
        nb_dir.mkdir(parents=True, exist_ok=True)
        for nb in notebooks:
            shutil.copy(nb, nb_dir / Path(nb).name)
        self.dirs = {name: self.run_dir / name
                     for name in ("config", "data", "runtime", "ipython", "workspaces",
                                  "settings")}
        for d in self.dirs.values():
            d.mkdir(exist_ok=True)
        self._write_settings(disabled_extensions)

    def _write_settings(self, disabled_extensions):
        settings = self.dirs["settings"] / "@jupyterlab"
        files = {
            # every cell stays in the DOM (JupyterLab 4 otherwise renders only those near
            # the viewport)
            "notebook-extension/tracker.jupyterlab-settings": {"windowingMode": "none"},
            # no news pop-up over the notebook
            "apputils-extension/notification.jupyterlab-settings": {
                "fetchNews": "false", "checkForUpdates": False},
        }
        for rel, value in files.items():
            path = settings / rel
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(json.dumps(value))
        if disabled_extensions:  # what `jupyter labextension disable --level=user` writes
            labconfig = self.dirs["config"] / "labconfig"
            labconfig.mkdir(exist_ok=True)
            (labconfig / "page_config.json").write_text(json.dumps(
                {"disabledExtensions": {name: True for name in disabled_extensions}}))

    def env(self) -> dict:
        env = dict(os.environ)
        env.update(JUPYTER_CONFIG_DIR=str(self.dirs["config"]),
                   JUPYTER_DATA_DIR=str(self.dirs["data"]),  # e.g. the notebook-signing key
                   JUPYTER_RUNTIME_DIR=str(self.dirs["runtime"]),
                   IPYTHONDIR=str(self.dirs["ipython"]),
                   JUPYTER_PLATFORM_DIRS="1", PYDEVD_DISABLE_FILE_VALIDATION="1")
        env.pop("MPLBACKEND", None)  # the notebooks choose ipympl themselves
        return env

    def start(self, timeout: float = 90.0) -> LabServer:
        cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--allow-root",
               f"--port={self.port}", "--ServerApp.ip=127.0.0.1", "--ServerApp.port_retries=0",
               f"--IdentityProvider.token={self.token}", f"--ServerApp.root_dir={self.run_dir}",
               "--LabApp.expose_app_in_browser=True",
               "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
               f"--LabApp.workspaces_dir={self.dirs['workspaces']}",
               f"--LabApp.user_settings_dir={self.dirs['settings']}",
               "--ServerApp.open_browser=False"]
        log = open(self.log_path, "wb")  # closed in stop()
        self._log = log
        self.proc = subprocess.Popen(cmd, cwd=self.run_dir, env=self.env(), stdout=log,
                                     stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                code = self.proc.returncode
                self.stop()
                raise RuntimeError(f"JupyterLab exited with {code}:\n{self.log_tail()}")
            with contextlib.suppress(OSError):
                if self.api("GET", "/api/status", timeout=2)[0] == 200:
                    return self
            time.sleep(0.25)
        self.stop()
        raise TimeoutError(f"JupyterLab did not answer in {timeout} s:\n{self.log_tail()}")

    def api(self, method: str, path: str, timeout: float = 10.0):
        """``(status, parsed JSON or None)`` of a REST call with the token."""
        req = urllib.request.Request(self.url + path, method=method,
                                     headers={"Authorization": f"token {self.token}"})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                body = r.read()
                return r.status, (json.loads(body) if body else None)
        except urllib.error.HTTPError as e:
            return e.code, None

    def kernels(self) -> list:
        status, kernels = self.api("GET", "/api/kernels")
        return kernels if status == 200 and kernels else []

    def lab_url(self, notebook: str) -> str:
        return f"{self.url}/lab/tree/notebooks/{notebook}?reset&token={self.token}"

    def log_tail(self, n: int = 40) -> str:
        with contextlib.suppress(OSError):
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-n:])
        return ""

    def stop(self):
        """Delete the kernels, then SIGTERM the server (SIGKILL after 10 s)."""
        if self.proc is None:
            return
        if self.proc.poll() is None:
            with contextlib.suppress(OSError):
                for k in self.kernels():
                    self.api("DELETE", f"/api/kernels/{k['id']}", timeout=5)
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
        self._log.close()
        self.proc = None

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


# JavaScript run in the page -------------------------------------------------------------
_JS_CELLS = """() => {
  const WIDGET_MIME = '__WIDGET_MIME__';
  const nb = window.jupyterapp.shell.currentWidget.content;
  return nb.widgets.map((cell, i) => {
    const model = cell.model;
    const outputs = model.type === 'code' ? model.outputs.toJSON() : [];
    const nodes = Array.from(cell.node.querySelectorAll('.jp-OutputArea-output'));
    const prompt = cell.node.querySelector('.jp-InputArea-prompt');
    return {
      index: i, type: model.type,
      prompt: prompt ? prompt.textContent.trim() : '',
      source: model.sharedModel.getSource().slice(0, 80),
      model_mimes: outputs.map(o => o.output_type === 'stream' ? 'stream:' + o.name
                                    : Object.keys(o.data || {'error': 1})),
      // a widget view has no data-mime-type: it is a panel holding .jupyter-widgets
      dom_mimes: nodes.map(n => n.getAttribute('data-mime-type')
                                || (n.querySelector('.jupyter-widgets') ? WIDGET_MIME : '')),
      texts: nodes.map(n => n.innerText.slice(0, 300)),
    };
  });
}""".replace("__WIDGET_MIME__", WIDGET_MIME)


class LabPage:
    """One notebook open in JupyterLab, in a Playwright page."""

    def __init__(self, page, server: LabServer, notebook: str):
        self.page, self.server, self.notebook = page, server, notebook

    def open(self, timeout: float = 60.0):
        page = self.page
        page.goto(self.server.lab_url(self.notebook), wait_until="domcontentloaded",
                  timeout=timeout * 1000)
        page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=timeout * 1000)
        page.wait_for_function(
            "() => window.jupyterapp && window.jupyterapp.shell.currentWidget "
            "&& window.jupyterapp.shell.currentWidget.sessionContext "
            "&& window.jupyterapp.shell.currentWidget.sessionContext.session "
            "&& window.jupyterapp.shell.currentWidget.sessionContext.session.kernel",
            timeout=timeout * 1000)
        self.wait_idle(timeout)

    def kernel_status(self) -> str:
        return self.page.evaluate(
            "() => { const s = window.jupyterapp.shell.currentWidget.sessionContext;"
            " return s && s.session && s.session.kernel ? s.session.kernel.status : '' }")

    def wait_idle(self, timeout: float = 60.0, settle: float = 0.5):
        """Until the kernel has been idle for ``settle`` seconds (in the page and the API)."""
        deadline = time.monotonic() + timeout
        idle_since = None
        while time.monotonic() < deadline:
            api_idle = all(k.get("execution_state") == "idle" for k in self.server.kernels())
            if self.kernel_status() == "idle" and api_idle:
                idle_since = idle_since or time.monotonic()
                if time.monotonic() - idle_since >= settle:
                    return
            else:
                idle_since = None
            time.sleep(0.1)
        raise TimeoutError(f"kernel not idle after {timeout} s (status {self.kernel_status()!r})")

    def run_all(self, timeout: float = 120.0):
        """Clear the saved outputs, run every cell, wait until each has its ``[n]:``."""
        self.page.evaluate("() => window.jupyterapp.commands.execute("
                           "'notebook:clear-all-cell-outputs')")
        self.page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            cells = self.cells()
            pending = [c for c in cells
                       if c["type"] == "code" and not re.fullmatch(r"\[\d+\]:", c["prompt"])]
            if not pending:
                break
            time.sleep(0.25)
        else:
            raise TimeoutError(f"cells still running after {timeout} s: "
                               f"{[c['index'] for c in pending]}")
        self.wait_idle(timeout)

    def cells(self) -> list:
        return self.page.evaluate(_JS_CELLS)

    def problems(self) -> list[str]:
        """Error/stderr outputs, and widgets not rendered as widgets (front end missing)."""
        found = []
        for c in self.cells():
            where = f"cell {c['index']} ({c['source'].splitlines()[0] if c['source'] else ''!r})"
            for mimes in c["model_mimes"]:
                if mimes in ("stream:stderr", ["error"]):
                    found.append(f"{where}: {mimes} output")
            for mime, text in zip(c["dom_mimes"], c["texts"], strict=False):
                if mime in ("application/vnd.jupyter.stderr", "application/vnd.jupyter.error"):
                    found.append(f"{where}: {mime}: {text[:200]!r}")
                if WIDGET_TEXT_REPR.search(text):
                    found.append(f"{where}: a widget rendered as text {text[:120]!r}: "
                                 "the widget front end is missing")
            model_widgets = sum(WIDGET_MIME in m for m in c["model_mimes"] if isinstance(m, list))
            dom_widgets = c["dom_mimes"].count(WIDGET_MIME)
            if model_widgets != dom_widgets:
                found.append(f"{where}: {model_widgets} widget output(s), {dom_widgets} rendered "
                             f"as a widget (shown as {c['dom_mimes']}): the widget front end "
                             "(@jupyter-widgets/jupyterlab-manager) is missing")
        return found

    def demo_outputs(self):
        """The output areas that hold a demo (its ``.ik-readout``), in notebook order."""
        return self.page.locator(".jp-OutputArea-output", has=self.page.locator(".ik-readout"))


# The kernel's own log: stderr and errors that belong to no cell -------------------------
_JS_KERNEL_LOG = """() => {
  if (window.__ikKernelLog) return true;
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  window.__ikKernelLog = [];
  kernel.iopubMessage.connect((_, msg) => {
    const type = msg.header.msg_type;
    if ((type === 'stream' && msg.content.name === 'stderr') || type === 'error')
      window.__ikKernelLog.push(`${type} (reply to ${(msg.parent_header || {}).msg_type}): `
        + (msg.content.text || `${msg.content.ename}: ${msg.content.evalue}`).slice(0, 300));
  });
  return true;
}"""


def watch_kernel_log(page) -> None:
    """Record every stderr/error message the kernel sends, whichever cell or comm it
    answers (e.g. ``No such comm`` after a message to a closed widget): see
    :func:`kernel_log`."""
    page.evaluate(_JS_KERNEL_LOG)


def kernel_log(page) -> list[str]:
    """What the kernel wrote to stderr or raised since :func:`watch_kernel_log`."""
    return page.evaluate("() => window.__ikKernelLog || null") or []


# Latency: keydown -> changed readout text and changed canvas pixels, timed in the page ------
_JS_PROBE = """(demo) => {
  const canvas = demo.querySelector('.jupyter-matplotlib-canvas-div canvas');
  const readout = demo.querySelector('.ik-readout');
  if (!canvas || !readout) return false;
  if (demo.__ikProbe) return true;
  const ctx = canvas.getContext('2d');
  const checksum = () => {
    const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    let s = 0;
    for (let i = 0; i < d.length; i += 8) s = (s * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) | 0;
    return s;
  };
  const p = {t0: null, canvasAt: null, textAt: null, frames: [], sum: checksum(),
             changedFrames: [], checksum};
  // ipympl turns each frame it receives into a blob URL: when frames arrive from the kernel
  if (!window.__ikBlobTimes) {
    window.__ikBlobTimes = [];
    const create = URL.createObjectURL;
    URL.createObjectURL = function (blob) {
      if (blob && blob.type === 'image/png') window.__ikBlobTimes.push(performance.now());
      return create.call(URL, blob);
    };
  }
  const draw = ctx.drawImage;
  ctx.drawImage = function (...args) {
    draw.apply(this, args);
    const t = performance.now();
    p.frames.push(t);
    const s = checksum();
    if (s !== p.sum) {
      p.sum = s;
      p.changedFrames.push(t);
      if (p.t0 !== null && p.canvasAt === null) p.canvasAt = t;
    }
  };
  new MutationObserver(() => {
    if (p.t0 !== null && p.textAt === null) p.textAt = performance.now();
  }).observe(readout, {subtree: true, childList: true, characterData: true});
  demo.addEventListener('keydown', () => {
    if (p.armed) { p.armed = false; p.t0 = performance.now(); }
  }, true);
  demo.__ikProbe = p;
  return true;
}"""


def install_probe(demo) -> bool:
    """Hook the demo's canvas (``drawImage``, pixel checksum) and readout (a
    MutationObserver); False if the demo has no ipympl canvas or readout."""
    return demo.evaluate(_JS_PROBE)


def arm_probe(demo) -> None:
    demo.evaluate("d => { const p = d.__ikProbe; p.sum = p.checksum(); p.t0 = null; "
                  "p.canvasAt = null; p.textAt = null; p.armed = true; }")


def probe_result(demo) -> dict:
    return demo.evaluate("d => { const p = d.__ikProbe; const b = p.t0 === null ? undefined : "
                         "window.__ikBlobTimes.find(t => t >= p.t0); return {t0: p.t0, "
                         "canvas: p.canvasAt === null ? null : p.canvasAt - p.t0, text: "
                         "p.textAt === null ? null : p.textAt - p.t0, frame_in: b === undefined "
                         "? null : b - p.t0, frames: p.frames.length, "
                         "changed: p.changedFrames.slice(-400), now: performance.now()}; }")


def wait_quiet(demo, quiet_ms: float = 150.0, timeout: float = 10.0) -> None:
    """Until the canvas has not repainted for ``quiet_ms``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        last = demo.evaluate("d => { const f = d.__ikProbe.frames; return f.length ? "
                             "performance.now() - f[f.length - 1] : 1e9; }")
        if last >= quiet_ms:
            return
        time.sleep(0.05)


def percentile(values, q: float) -> float:
    """The q-th percentile (0-100), linear between ranks; NaN for no values."""
    v = sorted(values)
    if not v:
        return float("nan")
    k = (len(v) - 1) * q / 100.0
    lo, hi = int(k), min(int(k) + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def measure_key_latency(page, demo, handle, presses: int, key: str = "ArrowRight",
                        timeout: float = 5.0, quiet_ms: float = 150.0) -> dict:
    """Press ``key`` on a slider ``presses`` times, one at a time; per press the ms from
    keydown to changed readout text and to changed canvas pixels (both timed in the page).

    Returns ``{"text": [...], "canvas": [...], "frame_in": [...], "missed": n}``:
    ``frame_in`` is keydown to the arrival of the frame's PNG in the page (the kernel and
    the transfer; ``canvas`` minus it is the browser's decode and paint); ``missed``:
    presses after which readout or canvas did not change within ``timeout``. Each press
    waits until the canvas has been still for ``quiet_ms``.
    """
    if not install_probe(demo):
        raise AssertionError("no ipympl canvas and readout to time in this demo")
    handle.focus()
    text, canvas, frame_in, missed = [], [], [], 0
    for _ in range(presses):
        wait_quiet(demo, quiet_ms=quiet_ms)
        arm_probe(demo)
        page.keyboard.press(key)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            r = probe_result(demo)
            if r["canvas"] is not None and r["text"] is not None:
                break
            time.sleep(0.01)
        if r["canvas"] is None or r["text"] is None:
            missed += 1
            continue
        text.append(r["text"])
        canvas.append(r["canvas"])
        if r["frame_in"] is not None and r["frame_in"] <= r["canvas"]:
            frame_in.append(r["frame_in"])
    return {"text": text, "canvas": canvas, "frame_in": frame_in, "missed": missed}


def measure_drag(page, demo, start: tuple[float, float], end: tuple[float, float],
                 duration: float = 1.5, rate: float = 60.0) -> dict:
    """Drag the mouse on the demo's canvas from ``start`` to ``end`` (fractions of the
    canvas size) for ``duration`` s at ``rate`` moves/s; count the canvas repaints with
    changed pixels during the drag and time the catch-up after the last move.
    """
    install_probe(demo)
    canvas = demo.locator(".jupyter-matplotlib-canvas-div canvas").first
    canvas.evaluate("c => c.scrollIntoView({block: 'center'})")
    wait_quiet(demo)

    box = canvas.bounding_box()

    def at(f):
        return box["x"] + f[0] * box["width"], box["y"] + f[1] * box["height"]

    n = max(2, int(duration * rate))
    page.mouse.move(*at(start))
    t_start = demo.evaluate("d => performance.now()")
    page.mouse.down()
    box = canvas.bounding_box()  # again: a press focuses the canvas (which may scroll)
    t0 = time.monotonic()
    for i in range(1, n + 1):
        f = i / n
        page.mouse.move(*at((start[0] + f * (end[0] - start[0]),
                             start[1] + f * (end[1] - start[1]))))
        sleep = t0 + i / rate - time.monotonic()
        if sleep > 0:
            time.sleep(sleep)
    t_last = demo.evaluate("d => performance.now()")
    page.mouse.up()
    wait_quiet(demo, quiet_ms=400.0)
    changed = [t for t in probe_result(demo)["changed"] if t >= t_start]
    during = [t for t in changed if t <= t_last]
    seconds = (t_last - t_start) / 1000.0
    return {"moves": n, "seconds": seconds, "updates": len(during),
            "updates_per_s": len(during) / seconds if seconds > 0 else 0.0,
            "catch_up_ms": (max(changed) - t_last) if changed else None}


def shutdown_kernels(server: LabServer) -> None:
    """Delete the server's kernels (one notebook's kernel, once it is checked)."""
    with contextlib.suppress(OSError):
        for k in server.kernels():
            server.api("DELETE", f"/api/kernels/{k['id']}", timeout=5)


# Slides: how tall each slide's content is, against the viewport -------------------------
_JS_SLIDE_HEIGHTS = """async () => {
  // nbconvert's decks load reveal.js through require.js: no global Reveal
  const Reveal = window.Reveal || window.require('reveal.js/dist/reveal.js');
  const slides = Reveal.getSlides();
  const out = [];
  for (const s of slides) {
    const idx = Reveal.getIndices(s);
    Reveal.slide(idx.h, idx.v, idx.f === undefined ? -1 : 1000);
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
    // every fragment shown: the slide at its tallest
    s.querySelectorAll('.fragment').forEach(f => f.classList.add('visible'));
    const scale = Reveal.getScale();
    const title = (s.querySelector('h1, h2, h3') || {}).textContent || '';
    out.push({h: idx.h, v: idx.v, title: title.trim().slice(0, 60),
              content: Math.max(s.scrollHeight, s.getBoundingClientRect().height / scale) * scale,
              viewport: window.innerHeight});
  }
  return out;
}"""


def slide_heights(page) -> list[dict]:
    """Per slide of the reveal.js deck open in ``page``: its content height in viewport
    pixels (all fragments shown, at the deck's scale) and the viewport's height."""
    return page.evaluate(_JS_SLIDE_HEIGHTS)

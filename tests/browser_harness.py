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

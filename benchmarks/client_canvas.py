"""Drawing a demo in the browser instead of in the kernel: a prototype, timed against ipympl.

    .venv/bin/pip install -e ".[bench]"                  # anywidget (and the other peers)
    .venv/bin/python benchmarks/client_canvas.py         # 30 presses per key, drag, saved copy
    .venv/bin/python benchmarks/client_canvas.py --presses 10 --no-static
    .venv/bin/python benchmarks/client_canvas.py --kernel-only   # no browser: costs only
    .venv/bin/python benchmarks/client_canvas.py --screenshots /tmp/shots  # both canvases
    .venv/bin/python benchmarks/client_canvas.py --json /tmp/run.json     # every press

Issue 14 allows a demo to draw on the client if matplotlib cannot meet the targets (figure
p95 <= 50 ms for 2-D demos, readout <= 35 ms, goal drag >= 30 updates/s). This script
builds that alternative for the 2-D forward-kinematics demo, outside lecture_lib:
:class:`ArmCanvas`, an ``anywidget.AnyWidget`` whose JavaScript (the inline ``_esm``
string, :data:`ESM`) draws the arm (links, joints, base, end effector, the goal star, the
axes box with ticks and grid) on an HTML canvas from one synced traitlet, and
:class:`ClientFKDemo`, the Python side: the same joint sliders as ``ll.widgets.fk_demo``;
on each change the kernel computes ``arm.joint_positions(phi)`` and ``end_effector`` and
sends the points and the readout in one message. The axes' layout (box, ticks, labels,
title) is computed once by matplotlib and sent with the first state, so the canvas and the
still PNG (stored beside the widget for nbval and pages without a kernel) share one layout.
Pressing or dragging on the canvas moves the goal at once in the page; the kernel solves
IK from the pose drawn last (``solve_ik``, DLS, warm start), two requests in flight, and
the sliders follow when the mouse is released (each slider moved from the kernel is a
message, and the page often sends its value back, rounded to its grid).

Then, as benchmarks/latency.py does (tests/browser_harness.py), JupyterLab in headless
Chromium runs a generated notebook with (a) ``ll.widgets.fk_demo()`` and (b) the client
demo (and (c) ``ll.widgets.ik_demo()``, the ipympl demo with a draggable goal), and
ArrowRight then ArrowLeft are pressed on each demo's first slider, in alternating blocks,
0.4 s apart. Timed in the page: keydown -> changed canvas pixels, keydown -> changed
readout text, keydown -> the update's arrival in the page; in the kernel, the time per
update and the size of every message it sends to each demo's widgets (read back at the
end). Then each draggable demo is dragged for 1.5 s.
Printed: a table of p50 / p95 per demo and measure with the ratio, then the cost side:
lines of JavaScript, kernel time and bytes per update, and what a copy of the notebook
saved by nbclient (no browser) holds and shows without a kernel.

The machine is shared (2 cores): run it when the machine is quiet, and compare the two
demos of one run (they are pressed in alternating blocks, so they see the same load).
"""

from __future__ import annotations

import argparse
import base64
import json
import re
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import anywidget
import ipywidgets as widgets
import numpy as np
import traitlets

import lecture_lib as ll
from lecture_lib import plotting
from lecture_lib.widgets import joint_sliders
from lecture_lib.widgets.base import DEMO_STILL_DPI, pose, vector_text

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent

#: The live canvas's resolution: ipympl shows fk_demo's 5 x 4 in figure at 100 dpi.
LIVE_DPI = 100
#: Goal requests a drag keeps in flight at most.
DEPTH = 2

# --- the browser's side: draws the arm from the points the kernel sends ------------------
ESM = r"""
const PT = 100 / 72;  // px per point: the figure's 100 dpi
const C0 = "#0072B2", C2 = "#009E73", C3 = "#D55E00";
const font = (pt) => `${pt * PT}px "DejaVu Sans", "Bitstream Vera Sans", sans-serif`;

function render({ model, el }) {
  const f = model.get("frame");
  const W = f.width, H = f.height, dpr = window.devicePixelRatio || 1;
  const [bx, by, bw, bh] = f.box;  // the axes box, px from the top left
  const [x0, x1] = f.xlim, [y0, y1] = f.ylim;
  const px = (x) => bx + (x - x0) / (x1 - x0) * bw;
  const py = (y) => by + (y1 - y) / (y1 - y0) * bh;

  const canvas = document.createElement("canvas");
  canvas.className = "ik-client-canvas";
  canvas.width = Math.round(W * dpr);
  canvas.height = Math.round(H * dpr);
  Object.assign(canvas.style, { width: `${W}px`, height: `${H}px`, touchAction: "none" });
  const readout = document.createElement("div");
  readout.className = "ik-readout";
  const code = readout.appendChild(document.createElement("code"));
  el.append(canvas, readout);
  const ctx = canvas.getContext("2d");

  // the axes, once: grid, box, ticks, tick labels, axis labels, title
  const bg = document.createElement("canvas");
  bg.width = canvas.width;
  bg.height = canvas.height;
  const b = bg.getContext("2d");
  b.scale(dpr, dpr);
  b.fillStyle = "white";
  b.fillRect(0, 0, W, H);
  b.lineWidth = 0.8 * PT;
  b.strokeStyle = "rgba(176, 176, 176, 0.3)";
  b.beginPath();
  for (const x of f.xticks) { b.moveTo(px(x), by); b.lineTo(px(x), by + bh); }
  for (const y of f.yticks) { b.moveTo(bx, py(y)); b.lineTo(bx + bw, py(y)); }
  b.stroke();
  b.strokeStyle = "black";
  b.beginPath();
  const tick = 3.5 * PT;
  for (const x of f.xticks) { b.moveTo(px(x), by + bh); b.lineTo(px(x), by + bh + tick); }
  for (const y of f.yticks) { b.moveTo(bx, py(y)); b.lineTo(bx - tick, py(y)); }
  b.stroke();
  b.strokeRect(bx, by, bw, bh);
  b.fillStyle = "black";
  b.textAlign = "center";
  b.textBaseline = "middle";
  for (const t of f.texts) {  // placed by matplotlib: centre, size, rotation
    b.save();
    b.translate(t.x, t.y);
    b.rotate(-t.rotation * Math.PI / 180);
    b.font = font(t.size);
    b.fillText(t.text, 0, 0);
    b.restore();
  }

  function star(x, y, r) {
    ctx.beginPath();
    for (let k = 0; k < 10; k++) {
      const a = Math.PI / 2 + k * Math.PI / 5, s = k % 2 ? 0.381966 * r : r;
      ctx.lineTo(x + s * Math.cos(a), y - s * Math.sin(a));
    }
    ctx.closePath();
  }

  let goal = model.get("goal").slice();
  // goal requests: seq sent, answered the last one answered; at most `depth` in flight
  let dragging = false, pending = null, final = false, seq = 0, answered = 0, stale = 0;

  function draw(cause, arrived) {
    const pts = model.get("view").points.map(([x, y]) => [px(x), py(y)]);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(bg, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.save();
    ctx.beginPath();
    ctx.rect(bx, by, bw, bh);
    ctx.clip();
    const s = 1.6 * 7 * PT;  // the base: a black square under the links
    ctx.fillStyle = "black";
    ctx.fillRect(pts[0][0] - s / 2, pts[0][1] - s / 2, s, s);
    ctx.strokeStyle = C0;  // the links
    ctx.lineWidth = 3 * PT;
    ctx.lineCap = ctx.lineJoin = "round";
    ctx.beginPath();
    pts.forEach(([x, y]) => ctx.lineTo(x, y));
    ctx.stroke();
    ctx.lineWidth = 2 * PT;  // the joints: white circles
    ctx.fillStyle = "white";
    for (const [x, y] of pts.slice(0, -1)) {
      ctx.beginPath();
      ctx.arc(x, y, 3.5 * PT, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    const [ex, ey] = pts[pts.length - 1];  // the end effector: a vermillion dot
    ctx.fillStyle = C3;
    ctx.beginPath();
    ctx.arc(ex, ey, 3.5 * PT, 0, 2 * Math.PI);
    ctx.fill();
    star(px(goal[0]), py(goal[1]), 8 * PT);  // the goal: a green star
    ctx.fillStyle = C2;
    ctx.strokeStyle = "black";
    ctx.lineWidth = PT;
    ctx.fill();
    ctx.stroke();
    ctx.restore();
    canvas.dispatchEvent(new CustomEvent("ik-drawn",
      { detail: { cause, arrived, drawn: performance.now() } }));
  }

  function onView() {  // the kernel's points and readout, in one message
    const arrived = performance.now();
    const v = model.get("view");
    code.textContent = v.text;  // the text first, the canvas right after it
    if (!dragging && seq === answered && v.goal) goal = v.goal.slice();
    if (v.answered > answered) {
      rtt.push(arrived - sentAt[v.answered]);
      answered = v.answered;
      canvas.dataset.answered = answered;
      send();
    }
    queueMicrotask(() => draw("points", arrived));
  }

  const sentAt = {}, rtt = (canvas.__ikRtt = []);
  function send() {  // a few requests in flight at most: a drag never builds a backlog
    if (!pending || seq - answered >= model.get("depth")) return;
    seq += 1;
    canvas.dataset.sent = seq;
    sentAt[seq] = performance.now();
    model.send({ goal: pending, seq, final });  // a message, not a synced trait: no echo
    pending = null;
    final = false;
    clearTimeout(stale);
    stale = setTimeout(() => { answered = seq; send(); }, 1000);  // a lost answer
  }

  function move(ev) {
    const r = canvas.getBoundingClientRect();
    const X = ev.clientX - r.left, Y = ev.clientY - r.top;
    const clamp = (v, lo, hi) => Math.min(Math.max(v, lo), hi);
    goal = [clamp(x0 + (X - bx) / bw * (x1 - x0), x0, x1),
            clamp(y1 - (Y - by) / bh * (y1 - y0), y0, y1)];
    pending = goal;
    draw("goal", performance.now());  // the star follows the hand at once
    send();
  }

  canvas.addEventListener("pointerdown", (ev) => {
    if (ev.button !== 0) return;
    dragging = true;
    canvas.setPointerCapture(ev.pointerId);
    move(ev);
  });
  canvas.addEventListener("pointermove", (ev) => { if (dragging) move(ev); });
  const up = () => {  // the last goal again: now the sliders follow
    if (!dragging) return;
    dragging = false;
    pending = goal;
    final = true;
    send();
  };
  canvas.addEventListener("pointerup", up);
  canvas.addEventListener("pointercancel", up);
  model.on("change:view", onView);
  code.textContent = model.get("view").text;
  draw("first", performance.now());
  return () => { model.off("change:view", onView); clearTimeout(stale); };
}

export default { render };
"""


def js_lines(source: str = ESM) -> int:
    """Lines of JavaScript that are neither blank nor only a comment."""
    return sum(1 for line in source.splitlines()
               if line.strip() and not line.strip().startswith("//"))


class ArmCanvas(anywidget.AnyWidget):
    """The canvas in the page: ``frame`` (the axes, sent once), ``view`` (points, readout
    text, goal, the last goal request answered: one message per update), ``goal`` (where
    the star starts), ``depth`` (goal requests in flight at most). A dragged goal comes as
    a message ``{"goal": [x, y], "seq": n, "final": bool}``."""

    _esm = ESM
    frame = traitlets.Dict().tag(sync=True)
    view = traitlets.Dict().tag(sync=True)
    goal = traitlets.List().tag(sync=True)
    depth = traitlets.Int(2).tag(sync=True)


def still_figure(arm, phi, goal, title: str):
    """The matplotlib still of the client demo (lecture_lib.plotting, as fk_demo draws)."""
    fig, ax = plotting.new_figure(figsize=(5.0, 4.0))
    plotting.frame_chain(ax, arm, margin=0.15)
    ax.set_title(title)
    plotting.draw_chain(ax, arm, phi)
    plotting.draw_goal_marker(ax, goal)
    return fig, ax


def frame_layout(arm, title: str, dpi: int = LIVE_DPI) -> dict[str, Any]:
    """The axes as matplotlib lays them out at ``dpi``: the box, limits, ticks and every
    text (centre in px from the top left, size in points, rotation), for the canvas."""
    fig, ax = still_figure(arm, np.zeros(arm.dof), np.zeros(2), title)
    fig.set_dpi(dpi)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    height = fig.bbox.height
    box = ax.get_window_extent(renderer)
    (xa, xb), (ya, yb) = ax.get_xlim(), ax.get_ylim()
    texts, ticks = [], {}
    for name, axis, (lo, hi) in (("x", ax.xaxis, (xa, xb)), ("y", ax.yaxis, (ya, yb))):
        inside = []
        for loc, t in zip(axis.get_majorticklocs(), axis.get_major_ticks(), strict=False):
            if lo - 1e-9 <= loc <= hi + 1e-9:
                inside.append(float(loc))
                texts.append(t.label1)
        ticks[name] = inside
    texts += [ax.xaxis.label, ax.yaxis.label, ax.title]
    out = []
    for t in texts:
        if not t.get_visible() or not t.get_text():
            continue
        e = t.get_window_extent(renderer)
        out.append({"text": t.get_text(), "x": round((e.x0 + e.x1) / 2, 2),
                    "y": round(height - (e.y0 + e.y1) / 2, 2), "size": t.get_fontsize(),
                    "rotation": t.get_rotation()})
    return {"width": round(fig.bbox.width), "height": round(height),
            "box": [round(v, 2) for v in (box.x0, height - box.y1, box.width, box.height)],
            "xlim": [xa, xb], "ylim": [ya, yb], "xticks": ticks["x"], "yticks": ticks["y"],
            "texts": out}


class ClientFKDemo:
    """The forward-kinematics demo drawn in the browser: sliders, canvas, readout.

    Parameters are as for ``ll.widgets.fk_demo`` (a planar arm only), plus the goal star's
    start and ``depth``, how many goal requests a drag keeps in flight (1: one round trip
    per update; 2: the next request travels while the kernel answers the last). ``times``
    holds the kernel's seconds per slider update and per goal request.
    """

    def __init__(self, arm=None, phi=None, goal=(1.2, 1.0),
                 title: str = "forward kinematics, drawn in the page", depth: int = DEPTH
                 ) -> None:
        self.arm = ll.planar_arm([1.0, 0.8, 0.6]) if arm is None else arm
        if self.arm.e_size != 2:
            raise ValueError("the prototype draws planar arms only")
        self.title = title
        self.goal = np.asarray(goal, dtype=float)
        self.controls = joint_sliders(self.arm, pose(self.arm, phi))
        self.canvas = ArmCanvas(frame=frame_layout(self.arm, title),
                                goal=[float(v) for v in self.goal], depth=depth)
        self.canvas.add_class("ik-client")
        self.times: dict[str, list[float]] = {"slider": [], "goal": []}
        self.still_seconds: float | None = None
        self._busy = False
        for control in self.controls.values():
            control.observe(self._on_slider, names="value")
        self.canvas.on_msg(self._on_message)
        self.show(self.phi())

    def phi(self) -> np.ndarray:
        return np.array([c.value for c in self.controls.values()], dtype=float)

    def view_state(self, phi, answered: int = 0) -> dict[str, Any]:
        """What one update sends: the M + 1 points (rounded to 1e-4, 0.01 px), the
        readout, the goal and the last request answered."""
        points = self.arm.joint_positions(phi)[:, :2]
        e = self.arm.end_effector(phi)
        return {"points": np.round(points, 4).tolist(),
                "text": f"Φ = {vector_text(phi)}  →  e = f(Φ) = {vector_text(e)}",
                "goal": [round(float(v), 4) for v in self.goal], "answered": answered}

    def show(self, phi, answered: int = 0) -> None:
        self._pose = np.asarray(phi, dtype=float)
        self.canvas.view = self.view_state(phi, answered)

    def _on_slider(self, change) -> None:
        if self._busy:
            return
        t = time.perf_counter()
        self.show(self.phi())
        self.times["slider"].append(time.perf_counter() - t)

    def _on_message(self, widget, content, buffers) -> None:
        if not isinstance(content, dict) or "goal" not in content:
            return
        self.move_goal(*content["goal"], seq=int(content.get("seq", 0)),
                       sliders=bool(content.get("final", True)))

    def move_goal(self, x: float, y: float, seq: int = 0, sliders: bool = True) -> None:
        """The goal moved to (x, y): solve from the current pose (the last one drawn while
        dragging); with ``sliders`` (a press, the end of a drag) the sliders follow."""
        t = time.perf_counter()
        self.goal = np.array([x, y], dtype=float)
        r = ll.solve_ik(self.arm, self.goal, phi0=self._pose, method="dls", max_iter=50,
                        restarts=0)
        phi = (np.asarray(r.phi) + np.pi) % (2 * np.pi) - np.pi  # the sliders' range
        if sliders:  # on the sliders' grid, as they show it
            self._busy = True
            try:
                for i, control in enumerate(self.controls.values()):
                    v = round(round(float(phi[i]) / control.step) * control.step, 10)
                    control.value = phi[i] = min(max(v, control.min), control.max) + 0.0
            finally:
                self._busy = False
        self.show(phi, answered=seq)
        self.times["goal"].append(time.perf_counter() - t)

    @property
    def widget(self):
        return widgets.VBox([widgets.VBox(list(self.controls.values())), self.canvas])

    def png(self, dpi: int = DEMO_STILL_DPI) -> bytes:
        fig, _ = still_figure(self.arm, self.phi(), self.goal, self.title)
        return plotting.png_bytes(fig, dpi)

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = dict(self.widget._repr_mimebundle_(include=include, exclude=exclude) or {})
        t = time.perf_counter()
        png = self.png()
        self.still_seconds = time.perf_counter() - t
        text = self.canvas.view["text"]
        image, metadata = plotting.image_bundle(
            png, f"<{self.title}: {', '.join(self.controls)}>",
            f"Interactive demo: {self.title}. A {self.arm.dof}-link planar arm, drawn in "
            f"the page. Now: {text}")
        return {**bundle, **image}, metadata


# --- timing in the kernel, read back by the benchmark ------------------------------------
_TIMED: dict[str, Any] = {}


def time_fk_demo(demo) -> None:
    """Time an ipympl demo's work per slider move in the kernel: ``Demo._refresh`` (update,
    readout, blit and PNG encode when sent at once) and the frames the browser requests."""
    refresh_times: list[float] = []
    request_times: list[float] = []
    refresh = demo._refresh

    def timed_refresh(*args, **kwargs):
        t = time.perf_counter()
        refresh(*args, **kwargs)
        refresh_times.append(time.perf_counter() - t)

    demo._refresh = timed_refresh
    canvas = demo.fig.canvas
    handle_draw = getattr(canvas, "handle_draw", None)
    if handle_draw is not None:
        def timed_draw(event):
            t = time.perf_counter()
            handle_draw(event)
            request_times.append(time.perf_counter() - t)

        canvas.handle_draw = timed_draw
    _TIMED["ipympl"] = {"refresh": refresh_times, "requested frame": request_times}
    count_sent("ipympl", "canvas", canvas)
    count_sent("ipympl", "readout", demo.readout)
    for control in demo.controls.values():
        count_sent("ipympl", "sliders", control)


def time_client(demo: ClientFKDemo) -> None:
    _TIMED["client"] = demo.times
    _TIMED["client still"] = demo
    count_sent("client", "canvas", demo.canvas)
    for control in demo.controls.values():
        count_sent("client", "sliders", control)


#: Per demo and widget, every comm message the kernel sends: [JSON bytes, buffer bytes].
_SENT: dict[str, dict[str, list[list[int]]]] = {}


def count_sent(demo: str, name: str, widget) -> None:
    """Record the size of every message the kernel sends to ``widget``'s view: the JSON of
    its content and its binary buffers (a PNG frame), not the Jupyter envelope."""
    comm = widget.comm
    send = comm.send
    log = _SENT.setdefault(demo, {}).setdefault(name, [])

    def counted(data=None, metadata=None, buffers=None):
        log.append([len(json.dumps(data, default=str).encode()),
                    sum(memoryview(b).nbytes for b in buffers or ())])
        return send(data=data, metadata=metadata, buffers=buffers)

    comm.send = counted


def sent_report() -> str:
    return json.dumps(_SENT)


def kernel_report() -> str:
    """The kernel's times (ms) as JSON, for the benchmark."""
    out: dict[str, Any] = {}
    for name, value in _TIMED.items():
        if isinstance(value, ClientFKDemo):
            out[name] = {"seconds": value.still_seconds}
        else:
            out[name] = {k: [1e3 * t for t in v] for k, v in value.items()}
    return json.dumps(out)


# --- the benchmark ---------------------------------------------------------------------------
PRESS_BLOCK = 10  # presses per demo before switching to the other demo

SETUP = f"""%matplotlib widget
import sys
sys.path.insert(0, {str(HERE)!r})
import numpy as np

import client_canvas as cc
import lecture_lib as ll

ll.plotting.use_course_style()
arm = ll.planar_arm([1.0, 0.8, 0.6])"""
CELL_FK = """demo = ll.widgets.fk_demo(arm, phi=[0.4, 0.5, 0.6], title="a 3-link planar arm")
cc.time_fk_demo(demo)
demo"""
CELL_CLIENT = """client = cc.ClientFKDemo(arm, phi=[0.4, 0.5, 0.6])
cc.time_client(client)
client"""
CELL_IK = """ik = ll.widgets.ik_demo()
ik"""


def make_notebook(cells):
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(c) for c in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                 "language": "python"}
    return nb


def p(values, q: float) -> float:
    return float(np.percentile(values, q)) if len(values) else float("nan")


# the client canvas's probe, with the fields of tests/browser_harness.py's ipympl probe
# (so its arm_probe, probe_result and wait_quiet work on both demos)
JS_CLIENT_PROBE = """(demo) => {
  const canvas = demo.querySelector('canvas.ik-client-canvas');
  const readout = demo.querySelector('.ik-readout');
  if (!canvas || !readout) return false;
  if (demo.__ikProbe) return true;
  window.__ikBlobTimes = window.__ikBlobTimes || [];
  const ctx = canvas.getContext('2d');
  const checksum = () => {
    const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
    let s = 0;
    for (let i = 0; i < d.length; i += 8) s = (s * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) | 0;
    return s;
  };
  const p = {t0: null, canvasAt: null, textAt: null, arrivedAt: null, frames: [],
             sum: checksum(), changedFrames: [], armFrames: [], checksum};
  canvas.addEventListener('ik-drawn', (ev) => {
    const t = ev.detail.drawn;
    p.frames.push(t);
    const s = checksum();
    if (s !== p.sum) {
      p.sum = s;
      p.changedFrames.push(t);
      if (ev.detail.cause === 'points') p.armFrames.push(t);
      if (p.t0 !== null && p.canvasAt === null) { p.canvasAt = t; p.arrivedAt = ev.detail.arrived; }
    }
  });
  new MutationObserver(() => {
    if (p.t0 !== null && p.textAt === null) p.textAt = performance.now();
  }).observe(readout, {subtree: true, childList: true, characterData: true});
  demo.addEventListener('keydown', () => {
    if (p.armed) { p.armed = false; p.t0 = performance.now(); }
  }, true);
  demo.__ikProbe = p;
  return true;
}"""

JS_RESULT = """d => { const p = d.__ikProbe; const b = p.t0 === null ? undefined :
  window.__ikBlobTimes.find(t => t >= p.t0);
  const arrived = p.arrivedAt !== undefined && p.arrivedAt !== null ? p.arrivedAt - p.t0
                  : (b === undefined ? null : b - p.t0);
  return {t0: p.t0, canvas: p.canvasAt === null ? null : p.canvasAt - p.t0,
          text: p.textAt === null ? null : p.textAt - p.t0, arrived, frames: p.frames.length}; }"""

JS_EXECUTE = """async (code) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  const future = kernel.requestExecute({code, store_history: false});
  let out = '';
  future.onIOPub = (msg) => { if (msg.header.msg_type === 'stream') out += msg.content.text; };
  await future.done;
  return out;
}"""


def press(page, demo, handle, presses: int, key: str, quiet_ms: float = 400.0,
          timeout: float = 5.0) -> list[dict]:
    """``presses`` key presses, one at a time (a student tapping, ``quiet_ms`` apart); per
    press: t0 and ms from keydown to changed text, changed pixels and the update's arrival
    in the page (None if it did not change within ``timeout``)."""
    from browser_harness import arm_probe, wait_quiet

    handle.focus()
    rows = []
    for _ in range(presses):
        wait_quiet(demo, quiet_ms=quiet_ms)
        arm_probe(demo)
        demo.evaluate("d => { d.__ikProbe.arrivedAt = null; }")
        page.keyboard.press(key)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            r = demo.evaluate(JS_RESULT)
            if r["canvas"] is not None and r["text"] is not None:
                break
            time.sleep(0.01)
        rows.append(r)
    return rows


def client_drag(page, demo, start, end, duration: float = 1.5, rate: float = 60.0) -> dict:
    """Drag the goal on the client canvas from ``start`` to ``end`` (fractions of the
    canvas): arm redraws (the kernel's answers with changed pixels) per second, star-only
    redraws in the page, the catch-up after the last move, sent and answered requests."""
    from browser_harness import wait_quiet

    canvas = demo.locator("canvas.ik-client-canvas").first
    canvas.evaluate("c => c.scrollIntoView({block: 'center'})")
    wait_quiet(demo)
    box = canvas.bounding_box()

    def at(f):
        return box["x"] + f[0] * box["width"], box["y"] + f[1] * box["height"]

    n = max(2, int(duration * rate))
    page.mouse.move(*at(start))
    t_start = demo.evaluate("d => performance.now()")
    page.mouse.down()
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
    r = demo.evaluate("d => { const p = d.__ikProbe; const c = d.querySelector("
                      "'canvas.ik-client-canvas'); return {arm: p.armFrames.slice(), changed: "
                      "p.changedFrames.slice(), sent: +(c.dataset.sent || 0), answered: "
                      "+(c.dataset.answered || 0), rtt: (c.__ikRtt || []).slice()}; }")
    arm = [t for t in r["arm"] if t >= t_start]
    during = [t for t in arm if t <= t_last]
    local = [t for t in r["changed"] if t_start <= t <= t_last]
    seconds = (t_last - t_start) / 1000.0
    return {"moves": n, "seconds": seconds, "updates": len(during),
            "updates_per_s": len(during) / seconds if seconds > 0 else 0.0,
            "repaints_per_s": len(local) / seconds if seconds > 0 else 0.0,
            "catch_up_ms": (max(arm) - t_last) if arm else None,
            "sent": r["sent"], "answered": r["answered"], "rtt": r["rtt"]}


def sent_since(before: dict, after: dict) -> dict:
    """The messages in ``after`` that are not in ``before`` (the logs only grow)."""
    return {demo: {name: log[len(before.get(demo, {}).get(name, [])):]
                   for name, log in widgets_.items()}
            for demo, widgets_ in after.items()}


def browser_run(presses: int, drag: bool, shots: Path | None = None) -> dict:
    import nbformat
    from browser_harness import (
        LabPage,
        LabServer,
        find_chromium,
        install_probe,
        launch_chromium,
        measure_drag,
        shutdown_kernels,
    )
    from playwright.sync_api import sync_playwright

    chromium = find_chromium()
    if chromium is None:
        raise SystemExit("no Chromium: apt-get install -y chromium (or set IK_CHROMIUM)")
    cells = [SETUP, CELL_FK, CELL_CLIENT] + ([CELL_IK] if drag else [])
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory(prefix="ik-client-") as tmp, sync_playwright() as pw:
        nb_path = Path(tmp) / "client_canvas.ipynb"
        nbformat.write(make_notebook(cells), nb_path)
        server = LabServer(Path(tmp) / "lab", [nb_path]).start()
        browser = launch_chromium(pw, chromium)
        try:
            context = browser.new_context(viewport={"width": 1400, "height": 1000})
            page = context.new_page()
            lab = LabPage(page, server, nb_path.name)
            lab.open()
            lab.run_all()
            problems = lab.problems()
            if problems:
                raise AssertionError("the notebook did not render cleanly:\n" +
                                     "\n".join(problems))
            outputs = lab.demo_outputs()
            if outputs.count() != len(cells) - 1:
                raise AssertionError(f"{outputs.count()} demos in the page, expected "
                                     f"{len(cells) - 1}")
            demos = {"ipympl": outputs.nth(0), "client": outputs.nth(1)}
            if not install_probe(demos["ipympl"]):
                raise AssertionError("no ipympl canvas in fk_demo's output")
            if not demos["client"].evaluate(JS_CLIENT_PROBE):
                raise AssertionError("no client canvas in the client demo's output")
            if shots is not None:  # the two canvases as the page shows them
                shots.mkdir(parents=True, exist_ok=True)
                for name, sel in (("ipympl", ".jupyter-matplotlib-canvas-div canvas"),
                                  ("client", "canvas.ik-client-canvas")):
                    element = demos[name].locator(sel).first
                    element.scroll_into_view_if_needed()
                    element.screenshot(path=str(shots / f"{name}.png"))
            handles = {name: d.locator(".ik-phi1 [role='slider']").first
                       for name, d in demos.items()}
            rows: dict[str, list] = {name: [] for name in demos}
            def sent():
                return json.loads(page.evaluate(
                    JS_EXECUTE, "import client_canvas as cc; print(cc.sent_report())"))

            before = sent()
            blocks = max(1, -(-presses // PRESS_BLOCK))
            for key in ("ArrowRight", "ArrowLeft"):
                left = {name: presses for name in demos}
                for _ in range(blocks):
                    for name, demo in demos.items():
                        n = min(PRESS_BLOCK, left[name])
                        if n <= 0:
                            continue
                        left[name] -= n
                        handles[name].scroll_into_view_if_needed()
                        got = press(page, demo, handles[name], n, key)
                        rows[name] += got
            after = sent()
            out["presses"] = rows
            out["sent"] = sent_since(before, after)
            if drag:
                out["drag"] = {
                    "ipympl": measure_drag(page, outputs.nth(2), (0.22, 0.5), (0.34, 0.35)),
                    "client": client_drag(page, demos["client"], (0.55, 0.45), (0.72, 0.3)),
                }
                out["drag sent"] = sent_since(after, sent())
            out["kernel"] = json.loads(page.evaluate(
                JS_EXECUTE, "import client_canvas as cc; print(cc.kernel_report())"))
            page.close()
        finally:
            shutdown_kernels(server)
            server.stop()
            browser.close()
    return out


def print_browser(run: dict) -> None:
    rows = run["presses"]
    print("\n# keydown -> ..., ms, in the page (p50 / p95); ratio = ipympl / client")
    print(f"  {'measure':<28} {'ipympl fk_demo':>16} {'client canvas':>16} "
          f"{'ratio p50':>10} {'ratio p95':>10}")
    for key, label in (("canvas", "changed canvas pixels"), ("text", "changed readout text"),
                       ("arrived", "update in the page")):
        vals = {name: [r[key] for r in rs if r[key] is not None] for name, rs in rows.items()}
        a, b = vals["ipympl"], vals["client"]
        print(f"  {label:<28} {p(a, 50):6.1f} / {p(a, 95):6.1f} {p(b, 50):6.1f} / "
              f"{p(b, 95):6.1f} {p(a, 50) / p(b, 50):10.2f} {p(a, 95) / p(b, 95):10.2f}")
    for name, rs in rows.items():
        missed = sum(r["canvas"] is None or r["text"] is None for r in rs)
        print(f"  {name}: {len(rs)} presses, {missed} missed")
    print("  targets: figure p95 <= 50 ms (2-D), readout p95 <= 35 ms")
    if "drag" in run:
        print("\n# Dragging the goal for 1.5 s (60 mouse moves/s)")
        for name, d in run["drag"].items():
            what = "ik_demo (ipympl)" if name == "ipympl" else f"client, {DEPTH} in flight"
            extra = (f"; star repaints {d['repaints_per_s']:.1f}/s, requests sent "
                     f"{d['sent']}, answered {d['answered']}, round trip "
                     f"{p(d['rtt'], 50):.0f} ms (p50) {p(d['rtt'], 95):.0f} (p95)"
                     if name == "client" else "")
            catch = d["catch_up_ms"] if d["catch_up_ms"] is not None else float("nan")
            print(f"  {what:<19} {d['updates_per_s']:5.1f} arm updates/s, settles "
                  f"{catch:5.0f} ms after the last move{extra}")
        print("  target: >= 30 updates/s, caught up within 100 ms")
    print("\n# What the kernel sends per key press (comm content: JSON + binary buffers; "
          "the Jupyter envelope, about 0.5 kB a message, comes on top)")
    for demo, parts in run["sent"].items():
        n = len(rows[demo])
        total = sum(j + b for log in parts.values() for j, b in log)
        line = ", ".join(f"{name} {len(log) / n:.1f} msgs {sum(j + b for j, b in log) / n:.0f} B"
                         for name, log in parts.items())
        print(f"  {demo:<8} {total / n:8.0f} bytes per press ({line})")
        frames = [b for j, b in parts.get("canvas", []) if b]
        views = [j for j, b in parts.get("canvas", []) if not b]
        if frames:
            print(f"  {'':<8} a PNG frame: {p(frames, 50):.0f} B (p50), {p(frames, 95):.0f} "
                  f"(p95), {len(frames) / n:.1f} frames per press")
        elif views:
            print(f"  {'':<8} the update message: {p(views, 50):.0f} B (p50)")
    if "drag sent" in run:
        d = run["drag sent"].get("client", {})
        answers = max(1, run["drag"]["client"]["answered"])
        total = sum(j + b for log in d.values() for j, b in log)
        print(f"  dragging the client's goal: {total / answers:.0f} bytes per answer "
              f"({', '.join(f'{k} {len(v) / answers:.1f} msgs' for k, v in d.items())})")
    k = run["kernel"]
    print("\n# The kernel's time per update, ms (p50 / p95), timed in the kernel")
    for name, series in k.items():
        if "seconds" in series:
            s = series["seconds"]
            print(f"  {name:<16} the still PNG for the saved notebook, once: "
                  f"{1e3 * s if s else float('nan'):.0f} ms")
            continue
        for part, v in series.items():
            if v:
                print(f"  {name:<16} {part:<16} {p(v, 50):6.2f} / {p(v, 95):6.2f}   (n = {len(v)})")


# --- cost without a browser -----------------------------------------------------------------
def kernel_costs(moves: int = 200) -> None:
    """The client demo's kernel work per update without a browser (no comm: the state is
    built but not sent), and the bytes of one update message's content."""
    demo = ClientFKDemo()
    count_sent("costs", "canvas", demo.canvas)  # outside a kernel: a dummy comm, sends nothing
    for control in demo.controls.values():
        count_sent("costs", "sliders", control)
    log = _SENT["costs"]
    slider = demo.controls["phi1"]
    times = []
    for i in range(moves):
        t = time.perf_counter()
        slider.value = 0.4 + 0.01 * (i % 20 + 1)
        times.append(time.perf_counter() - t)
    payload = [j + b for j, b in log["canvas"]]
    n_before = {k: len(v) for k, v in log.items()}
    demo.move_goal(1.0, 1.2, seq=1, sliders=False)
    answer = [m for k, v in log.items() for m in v[n_before[k]:]]
    answer_bytes = sum(j + b for j, b in answer)
    goal_ms = 1e3 * demo.times["goal"][-1]
    frame = len(json.dumps({"frame": demo.canvas.frame}))
    print("\n# The client demo's cost, without a browser")
    print(f"  JavaScript: {js_lines()} lines (not blank, not comments), {len(ESM)} characters")
    print(f"  kernel per slider move: {1e3 * p(times, 50):.3f} / {1e3 * p(times, 95):.3f} ms "
          f"(p50 / p95; positions, readout, the state built; n = {moves})")
    print(f"  update message content: {p(payload, 50):.0f} bytes of JSON (points, text, "
          f"goal); the axes' layout, once: {frame} bytes")
    print(f"  a goal request's answer while dragging: IK solve + view, {goal_ms:.2f} ms, "
          f"{answer_bytes} bytes of JSON in {len(answer)} messages")
    t = time.perf_counter()
    png = demo.png()
    print(f"  the still PNG ({DEMO_STILL_DPI} dpi): {1e3 * (time.perf_counter() - t):.0f} ms, "
          f"{len(png)} bytes, once per display")


def static_check() -> None:
    """Run the notebook with nbclient (as the notebooks are made: no browser), then look
    at what the saved copy holds and what a page without a kernel shows."""
    import nbformat
    from nbclient import NotebookClient
    from nbconvert import HTMLExporter

    cells = [SETUP, CELL_FK, CELL_CLIENT]
    nb = make_notebook(cells)
    with tempfile.TemporaryDirectory(prefix="ik-client-static-") as tmp:
        t = time.perf_counter()
        NotebookClient(nb, timeout=120, kernel_name="python3",
                       resources={"metadata": {"path": tmp}}).execute()
        run_s = time.perf_counter() - t
    state = nb.metadata.get("widgets", {}).get(
        "application/vnd.jupyter.widget-state+json", {}).get("state", {})
    print(f"\n# A copy saved by nbclient (no browser; {run_s:.1f} s to run)")
    for name, cell in (("ipympl fk_demo", nb.cells[1]), ("client canvas", nb.cells[2])):
        data = cell.outputs[-1]["data"] if cell.outputs else {}
        sizes = ", ".join(f"{k} {len(v) if isinstance(v, str) else len(json.dumps(v))} B"
                          for k, v in data.items())
        print(f"  {name:<15} output: {sizes}")
        png = base64.b64decode(data.get("image/png", ""))
        print(f"  {'':<15} still PNG: {len(png)} bytes")
    models = {}
    for model in state.values():
        models.setdefault(model["model_name"], []).append(model)
    for name in ("MPLCanvasModel", "AnyModel"):
        for model in models.get(name, []):
            s = model["state"]
            print(f"  saved widget state, {name}: {len(json.dumps(model))} bytes"
                  + (f" (its _esm {len(s.get('_esm', ''))} chars, the view "
                     f"{len(json.dumps(s.get('view', {})))} B, the frame "
                     f"{len(json.dumps(s.get('frame', {})))} B)" if name == "AnyModel"
                     else f" (_data_url {'set' if s.get('_data_url') else 'empty'})"))
    print(f"  all widget state in the notebook: {len(json.dumps(state))} bytes, "
          f"{len(state)} models")
    for label, keep in (("with the widget state", True), ("without it", False)):
        copy = nbformat.from_dict(json.loads(json.dumps(nb)))
        if not keep:
            copy.metadata.pop("widgets", None)
        html, _ = HTMLExporter().from_notebook_node(copy)
        cells_html = re.split(r'<div[^>]*class="[^"]*jp-CodeCell', html)[1:]
        shown = []
        for part in cells_html[1:3]:
            views = part.count('application/vnd.jupyter.widget-view+json')
            imgs = len(re.findall(r"<img ", part))
            shown.append(f"{'widget view' if views else ''}{' + ' if views and imgs else ''}"
                         f"{'PNG' if imgs else ''}" or "nothing")
        cdn = sorted(set(re.findall(r"(?:src=[\"']|Src = ')(https://[a-z.]+/)", html)))
        print(f"  nbconvert HTML {label}: fk_demo shows {shown[0]}, the client demo "
              f"{shown[1]}; scripts from {', '.join(cdn) or 'nowhere'}")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--presses", type=int, default=30,
                        help="presses per key (ArrowRight, then ArrowLeft) per demo")
    parser.add_argument("--no-drag", action="store_true", help="skip the drags")
    parser.add_argument("--no-static", action="store_true",
                        help="skip the saved copy (nbclient, nbconvert)")
    parser.add_argument("--kernel-only", action="store_true", help="no browser")
    parser.add_argument("--json", type=Path, default=None,
                        help="also write every press's times and the rest to this file")
    parser.add_argument("--screenshots", type=Path, default=None,
                        help="save both canvases as the page shows them to this folder")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT / "tests"))  # the browser harness the tests use
    kernel_costs()
    if not args.no_static:
        static_check()
    if args.kernel_only:
        return
    t = time.perf_counter()
    run = browser_run(args.presses, drag=not args.no_drag, shots=args.screenshots)
    print_browser(run)
    if args.json is not None:
        args.json.write_text(json.dumps(run, indent=1))
    print(f"\n  ({time.perf_counter() - t:.0f} s in the browser)")


if __name__ == "__main__":
    main()

"""How fast the demos answer a student, before and after blitting, in the kernel and in the browser.

    .venv/bin/python benchmarks/latency.py                 # every notebook with a demo
    .venv/bin/python benchmarks/latency.py --quick         # fewer presses, four notebooks
    .venv/bin/python benchmarks/latency.py --kernel-only   # no browser: the kernel's share
    .venv/bin/python benchmarks/latency.py --browser-only --modes after --demos 1 \
        01_forward_kinematics.ipynb 06_jacobian_ik.ipynb   # one demo per notebook, blitted

Two parts, each run "before" (``LECTURE_LIB_BLIT=0``: every move redraws the whole figure,
as the demos did) and "after" (the default: the demo's artists blitted over a cached
background):

1. **Kernel**, no browser: each demo gets a real ipympl canvas with the browser's side
   simulated; per slider move, the time of ``update`` (compute + artists), of the render
   (full draw, or restore + draw artists) and of the PNG encode of the frame that goes to
   the browser.
2. **Browser**: JupyterLab in headless Chromium; per demo, ArrowRight on its first slider,
   timed in the page from keydown to changed readout text and to changed canvas pixels
   (p50/p95 over the presses); demos with a draggable goal are dragged for 1.5 s (updates
   per second, and how long after the last mouse move the figure settles). "Frame in the
   page" is keydown to the arrival of the frame's PNG (kernel + transfer); the rest of the
   figure time is the browser decoding and painting it. "Frames per press" counts the
   PNG frames the kernel sends while the demo is pressed: those of the demo's own canvas
   ("own", ideally 1) and of every canvas in the notebook ("all"), and the frames painted
   on the demo's canvas.

Targets (issue 14): figure p95 <= 50 ms for the 2-D demos, <= 100 ms in 3-D, readout
<= 35 ms, drag >= 30 updates/s. The machine is shared: run it on a quiet machine, and read
the before/after pairs (run back to back) rather than single numbers.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))  # the browser harness the tests use

QUICK = ("01_forward_kinematics.ipynb", "05_2d_arm_jacobian.ipynb", "06_jacobian_ik.ipynb",
         "07_jacobian_in_3d.ipynb")
MODES = (("before", "0"), ("after", "1"))


# Every PNG frame the kernel sends (a comm message with a binary buffer), per comm (canvas)
_JS_FRAME_COUNT = """() => {
  if (!window.__ikFrames) {
    window.__ikFrames = {};
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    kernel.iopubMessage.connect((_, msg) => {
      if (msg.header.msg_type === 'comm_msg' && msg.buffers && msg.buffers.length) {
        const id = msg.content.comm_id;
        window.__ikFrames[id] = (window.__ikFrames[id] || 0) + 1;
      }
    });
  }
  return Object.assign({}, window.__ikFrames);
}"""


def frames_per_press(before: dict, after: dict, presses: int) -> dict:
    """From two counts of frames per comm: the busiest comm's (the pressed demo's) and all
    comms' frames per press."""
    sent = {k: v - before.get(k, 0) for k, v in after.items()}
    n = max(presses, 1)
    return {"own": max(sent.values(), default=0) / n, "all": sum(sent.values()) / n}


def p(values, q):
    return float(np.percentile(values, q)) if len(values) else float("nan")


# --- the kernel's share, no browser -------------------------------------------------------------
def kernel_share(moves: int) -> dict:
    """Per demo and mode: update, render and encode times (ms) per slider move."""
    import matplotlib

    matplotlib.use("module://ipympl.backend_nbagg")
    from lecture_lib import widgets

    names = [n for n in widgets.__all__ if n.endswith("_demo")]
    rows: dict = {}
    for mode, flag in MODES:
        os.environ["LECTURE_LIB_BLIT"] = flag
        for name in names:
            demo = getattr(widgets, name)()
            canvas = demo.fig.canvas
            canvas.syncing_data_url = False  # the browser is there ...
            canvas._image_mode = "diff"      # ... and takes difference frames
            canvas.send_binary = lambda data: None
            canvas.send_event = lambda *a, **k: None
            render, encode, update = [], [], []
            get_diff_image = canvas.get_diff_image

            def timed_diff(get=get_diff_image, out=encode):
                t = time.perf_counter()
                image = get()
                out.append(time.perf_counter() - t)
                return image

            canvas.get_diff_image = timed_diff
            canvas.handle_event({"type": "draw"})  # the browser's first request
            sliders = [(k, c) for k, c in demo.controls.items()
                       if hasattr(c, "step") and isinstance(c.value, float)]
            key, control = sliders[0]
            encode.clear()
            v0 = control.value
            for i in range(1, moves + 1):
                value = v0 + (i % 20) * control.step
                t = time.perf_counter()
                demo.set(**{key: min(value, control.max)})
                t1 = time.perf_counter()
                if demo.blitter is not None:
                    canvas.handle_event({"type": "draw"})  # the browser asks for the frame
                else:
                    canvas.draw()
                t2 = time.perf_counter()
                update.append(t1 - t)
                render.append(t2 - t1)
            # render as timed includes the encode (refresh_all runs inside draw and blit)
            render = [r - e for r, e in zip(render, encode[-len(render):], strict=False)]
            rows[(name, mode)] = {"update": update, "render": render, "encode": encode}
    os.environ.pop("LECTURE_LIB_BLIT", None)
    return rows


def print_kernel(rows: dict) -> None:
    print("\n# The kernel's share per slider move, ms (p50 / p95), no browser")
    print(f"  {'demo':<18} {'mode':<7} {'update':>13} {'render':>13} {'PNG encode':>13} "
          f"{'kernel total':>13}")
    for (name, mode), r in rows.items():
        total = [a + b + c for a, b, c in zip(r["update"], r["render"], r["encode"],
                                              strict=False)]
        cells = [f"{1e3 * p(v, 50):5.1f} / {1e3 * p(v, 95):5.1f}"
                 for v in (r["update"], r["render"], r["encode"], total)]
        print(f"  {name:<18} {mode:<7} " + " ".join(f"{c:>13}" for c in cells))


# --- the browser ------------------------------------------------------------------------------
def browser_share(notebooks, presses: int, drag: bool, modes=MODES, demos=None
                  ) -> list[dict]:
    from browser_harness import (
        LabPage,
        LabServer,
        find_chromium,
        launch_chromium,
        measure_drag,
        measure_key_latency,
        shutdown_kernels,
    )
    from playwright.sync_api import sync_playwright

    chromium = find_chromium()
    if chromium is None:
        raise SystemExit("no Chromium: apt-get install -y chromium (or set IK_CHROMIUM)")
    results = []
    with tempfile.TemporaryDirectory(prefix="ik-latency-") as tmp, sync_playwright() as pw:
        browser = launch_chromium(pw, chromium)
        servers = {}
        try:
            for mode, flag in modes:
                os.environ["LECTURE_LIB_BLIT"] = flag  # the kernels inherit it
                servers[mode] = LabServer(Path(tmp) / mode,
                                          [ROOT / "notebooks" / nb for nb in notebooks]).start()
            os.environ.pop("LECTURE_LIB_BLIT", None)
            context = browser.new_context(viewport={"width": 1400, "height": 1000})
            for nb in notebooks:
                for mode, _ in modes:  # back to back, so both see the same machine load
                    server = servers[mode]
                    page = context.new_page()
                    lab = LabPage(page, server, nb)
                    lab.open()
                    lab.run_all()
                    page.evaluate(_JS_FRAME_COUNT)
                    outputs = lab.demo_outputs()
                    for i in range(outputs.count()):
                        if demos and i + 1 not in demos:
                            continue
                        demo = outputs.nth(i)
                        handle = demo.locator(".widget-slider [role='slider']").first
                        handle.scroll_into_view_if_needed()
                        # one step at a time, as a student taps a key (0.4 s apart)
                        painted0 = demo.evaluate("d => d.__ikProbe ? d.__ikProbe.frames.length : 0")
                        sent0 = page.evaluate(_JS_FRAME_COUNT)
                        r = measure_key_latency(page, demo, handle, presses, quiet_ms=400)
                        fpp = frames_per_press(sent0, page.evaluate(_JS_FRAME_COUNT), presses)
                        fpp["painted"] = (demo.evaluate("d => d.__ikProbe.frames.length")
                                          - painted0) / max(presses, 1)
                        row = {"notebook": nb, "demo": i + 1, "mode": mode, **r, "frames": fpp}
                        if drag and demo.locator(".ik-draggable").count():
                            row["drag"] = measure_drag(page, demo, (0.22, 0.5), (0.34, 0.35))
                        results.append(row)
                        print_row(row)
                    page.close()
                    shutdown_kernels(server)
        finally:
            for server in servers.values():
                server.stop()
            browser.close()
    return results


def print_row(row: dict) -> None:
    text, canvas, frame_in = row["text"], row["canvas"], row.get("frame_in", [])
    line = (f"  {Path(row['notebook']).stem[:28]:<28} demo {row['demo']} {row['mode']:<7} "
            f"readout {p(text, 50):5.0f} / {p(text, 95):5.0f}   figure {p(canvas, 50):5.0f} / "
            f"{p(canvas, 95):5.0f}   (frame in the page at {p(frame_in, 50):4.0f}: decode + "
            f"paint {p(canvas, 50) - p(frame_in, 50):4.0f})   n = {len(canvas)}, "
            f"missed {row['missed']}")
    if "frames" in row:
        f = row["frames"]
        line += (f"   frames per press: own {f['own']:.2f}, all {f['all']:.2f}, painted "
                 f"{f['painted']:.2f}")
    if "drag" in row:
        d = row["drag"]
        line += (f"   drag {d['updates_per_s']:4.1f}/s, settles "
                 f"{d['catch_up_ms'] if d['catch_up_ms'] is not None else float('nan'):.0f} ms"
                 " after the last move")
    print(line, flush=True)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="4 notebooks, 12 presses")
    parser.add_argument("--kernel-only", action="store_true", help="no browser")
    parser.add_argument("--browser-only", action="store_true", help="no kernel-only part")
    parser.add_argument("--modes", choices=("both", "before", "after"), default="both",
                        help="before (LECTURE_LIB_BLIT=0), after (blitted) or both")
    parser.add_argument("--demos", default="",
                        help="the demos to time in each notebook, 1-based: e.g. 1 or 1,3")
    parser.add_argument("--no-drag", action="store_true", help="only key presses")
    parser.add_argument("--presses", type=int, default=None)
    parser.add_argument("notebooks", nargs="*", help="default: every notebook with a demo")
    args = parser.parse_args(argv)
    presses = args.presses or (12 if args.quick else 30)
    modes = tuple(m for m in MODES if args.modes in ("both", m[0]))
    demos = {int(d) for d in args.demos.split(",") if d.strip()}
    if not args.browser_only:
        print_kernel(kernel_share(moves=presses))
    if args.kernel_only:
        return
    notebooks = args.notebooks or (
        list(QUICK) if args.quick else
        sorted(nb.name for nb in (ROOT / "notebooks").glob("*.ipynb")
               if "ll.widgets." in nb.read_text(encoding="utf-8")))
    print("\n# In the browser: keydown -> changed readout text / changed canvas pixels, ms "
          "(p50 / p95)")
    t = time.perf_counter()
    browser_share(notebooks, presses, drag=not args.no_drag, modes=modes, demos=demos)
    print(f"  ({time.perf_counter() - t:.0f} s)")


if __name__ == "__main__":
    main()

"""The course as a student sees it: JupyterLab in headless Chromium, sliders moved by keyboard.

Every lecture notebook in notebooks/ (globbed: added or renamed ones too) is opened and run
all; then every demo: its first slider is moved by keyboard and its readout
(``.ik-readout``) and ipympl figure (element screenshots before and after) must change;
every other slider must change the readout; keydown -> changed readout text and -> changed
canvas pixels are timed in the page (printed; bounded only loosely, the real numbers come
from ``benchmarks/latency.py``); demos with a draggable goal (``.ik-draggable``) are
dragged with the mouse, and every iteration scrubber is played with its Play button. Any
stderr/error output in a cell, any stderr or error the kernel sends outside a cell (its
log, e.g. ``No such comm``), and a widget shown as anything but a live widget fails: that
last one is what a missing widget front end looks like (``test_missing_widget_frontend_fails``
proves the check catches it). Every deck from ``lecture_lib.course.slides`` is measured at
1280x720: no slide may need scrolling. A static deck is opened from ``file://`` with the
network cut off, and moves to its next slide.

Needs Chromium and Playwright (skipped without them; with IK_REQUIRE_BROWSER=1, as in CI,
missing tools or broken timing machinery fail): ``apt-get install -y chromium
fonts-dejavu-core`` and ``pip install -e ".[dev]"``. Run with ``pytest -m browser``.
On failure, screenshots are saved under pytest's tmp folder; the message gives the path.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import time
from collections import Counter
from pathlib import Path

import pytest
from browser_harness import (
    INSTALL_HINT,
    LabPage,
    LabServer,
    find_chromium,
    kernel_log,
    launch_chromium,
    measure_drag,
    measure_key_latency,
    percentile,
    shutdown_kernels,
    slide_heights,
    watch_kernel_log,
)

pytestmark = pytest.mark.browser


def _missing(what: str):
    """Skip, saying how to install; with IK_REQUIRE_BROWSER=1 (CI) fail instead."""
    message = f"no {what}: {INSTALL_HINT}"
    if os.environ.get("IK_REQUIRE_BROWSER") == "1":
        pytest.fail(message, pytrace=False)
    pytest.skip(message, allow_module_level=True)


try:
    from playwright import sync_api
except ImportError:
    _missing("Playwright")
CHROMIUM = find_chromium()
if CHROMIUM is None:
    _missing("Chromium")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
# every lecture notebook, whatever they are called (notebooks are added and renamed)
LECTURE = sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))
PRESSES = 15  # ArrowRight presses: 15 slider steps (0.15 rad for a joint angle)
TIMEOUT = 30.0  # seconds for anything the page does after a key press
LATENCY_PRESSES = 6  # timed presses per demo (the benchmark times more)
# loose bounds: a shared 2-core machine; benchmarks/latency.py reports the real numbers
LATENCY_BOUND_MS = {"text": 1000.0, "canvas": 1500.0}
DRAG_MIN_UPDATES_PER_S = 1.0  # the machinery works; benchmarks/latency.py: the real rate

@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as pw:
        b = launch_chromium(pw, CHROMIUM)
        yield b
        b.close()


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    server = LabServer(tmp_path_factory.mktemp("lab"), [NOTEBOOKS / nb for nb in LECTURE])
    with server:
        yield server


@contextlib.contextmanager
def screenshots_on_failure(page, folder: Path, name: str, server: LabServer | None = None):
    """Re-raise an AssertionError/TimeoutError with a screenshot of the page (and the log)."""
    try:
        yield
    except (AssertionError, TimeoutError, sync_api.Error) as exc:
        folder.mkdir(parents=True, exist_ok=True)
        shot = folder / f"{name}.png"
        with contextlib.suppress(Exception):
            page.screenshot(path=str(shot), full_page=True)
        log = f"\nserver log (tail):\n{server.log_tail(15)}" if server else ""
        raise AssertionError(f"{exc}\n(screenshots in {folder}){log}") from exc


def canvas_pixels(canvas) -> bool:
    """True once the ipympl canvas shows an image (any non-white, opaque pixel)."""
    return canvas.evaluate("""c => {
        if (!c.width || !c.height) return false;
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        for (let i = 0; i < d.length; i += 16)
          if (d[i + 3] > 0 && (d[i] < 240 || d[i + 1] < 240 || d[i + 2] < 240)) return true;
        return false; }""")


def changed_pixels(png_a: bytes, png_b: bytes) -> int:
    from PIL import Image, ImageChops

    a = Image.open(io.BytesIO(png_a)).convert("RGB")
    b = Image.open(io.BytesIO(png_b)).convert("RGB")
    if a.size != b.size:
        return a.size[0] * a.size[1]
    diff = ImageChops.difference(a, b).convert("L").point(lambda v: 255 if v > 8 else 0)
    return sum(diff.histogram()[1:])


def poll(fn, timeout: float = TIMEOUT, interval: float = 0.2, what: str = "condition"):
    """``fn()`` until it returns something truthy; that value."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = fn()
        if value:
            return value
        time.sleep(interval)
    raise TimeoutError(f"{what}: not after {timeout} s")


def end_effector(readout_text: str) -> str | None:
    """The ``e = [...]`` part of a readout (the last one it prints); a readout without
    one (a scalar demo) as a whole; None if empty."""
    found = re.findall(r"e(?: = f\(Φ\))? = (\[[^\]]*\])", readout_text)
    return found[-1] if found else (readout_text.strip() or None)


def check_demo(page, demo, names, label: str, shots: Path | None = None) -> dict:
    """Move one demo's slider by keyboard; its readout and its figure must change.

    With ``shots``, the whole demo is saved there before and after (``LABEL-before.png``).
    """
    if names is None:  # the demo's first slider
        handle = demo.locator(".widget-slider [role='slider']").first
        assert handle.count(), f"{label}: no slider"
        name = handle.evaluate("h => (Array.from(h.closest('.widget-slider').classList)"
                               ".find(c => c.startsWith('ik-')) || '?').slice(3)")
    else:
        name = next((n for n in names if demo.locator(f".ik-{n}").count()), None)
        assert name, f"{label}: no slider with class {['ik-' + n for n in names]}"
        handle = demo.locator(f".ik-{name} [role='slider']").first
    readout = demo.locator(".ik-readout").first
    canvas = demo.locator(".jupyter-matplotlib-canvas-div canvas").first
    handle.scroll_into_view_if_needed()
    poll(lambda: canvas.count() and canvas_pixels(canvas), what=f"{label}: figure drawn")
    value0, text0 = handle.get_attribute("aria-valuenow"), readout.inner_text()
    e0 = end_effector(text0)
    assert e0, f"{label}: no 'e = [...]' in the readout {text0!r}"
    png0 = canvas.screenshot()
    if shots:
        demo.screenshot(path=str(shots / f"{label}-before.png"))
    handle.focus()
    at_max = handle.get_attribute("aria-valuenow") == handle.get_attribute("aria-valuemax")
    for _ in range(PRESSES):
        page.keyboard.press("ArrowLeft" if at_max else "ArrowRight")
    poll(lambda: handle.get_attribute("aria-valuenow") != value0,
         what=f"{label}: slider {name} moved")
    poll(lambda: end_effector(readout.inner_text()) not in (None, e0),
         what=f"{label}: readout e changed (was {text0!r})")

    def figure_changed():  # the canvas repaints after the kernel's draw_idle
        png = canvas.screenshot()
        n = changed_pixels(png0, png)
        return n > 50 and n

    n = poll(figure_changed, what=f"{label}: figure repainted")
    if shots:
        demo.screenshot(path=str(shots / f"{label}-after.png"))
    return {"slider": name, "from": value0, "to": handle.get_attribute("aria-valuenow"),
            "e_before": e0, "e_after": end_effector(readout.inner_text()),
            "changed_pixels": n}


def move_every_slider(page, demo, label: str) -> int:
    """Press a few arrow keys on each of the demo's sliders; each must change the readout."""
    handles = demo.locator(".widget-slider [role='slider']")
    readout = demo.locator(".ik-readout").first
    for i in range(handles.count()):
        handle = handles.nth(i)
        handle.scroll_into_view_if_needed()
        text0 = readout.inner_text()
        at_max = handle.get_attribute("aria-valuenow") == handle.get_attribute("aria-valuemax")
        handle.focus()
        for _ in range(12):  # 5 steps at a time, until the readout changes (60 at most)
            for _ in range(5):
                page.keyboard.press("ArrowLeft" if at_max else "ArrowRight")
            with contextlib.suppress(TimeoutError):
                poll(lambda: readout.inner_text() != text0,  # noqa: B023 (polled at once)
                     timeout=3.0, what="readout")
                break
        else:
            raise AssertionError(f"{label}: the readout did not change after slider {i + 1} "
                                 "moved 60 steps")
    return handles.count()


def time_demo(page, demo, label: str) -> dict:
    """Keydown to changed readout and canvas, timed in the page; printed and loosely bound."""
    handle = demo.locator(".widget-slider [role='slider']").first
    handle.scroll_into_view_if_needed()
    # towards the far end: a slider left at its max (a scrubber, say) moves back
    now, lo, hi = (float(handle.get_attribute(f"aria-value{a}")) for a in ("now", "min", "max"))
    key = "ArrowLeft" if hi - now < now - lo else "ArrowRight"
    r = measure_key_latency(page, demo, handle, LATENCY_PRESSES, key=key)
    assert len(r["canvas"]) >= LATENCY_PRESSES - 1, (
        f"{label}: the timing machinery saw {len(r['canvas'])} of {LATENCY_PRESSES} "
        f"updates ({r})")
    row = {"demo": label,
           **{f"{what}_p{q}": percentile(r[what], q) for what in ("text", "canvas")
              for q in (50, 95)}}
    for what, bound in LATENCY_BOUND_MS.items():
        assert row[f"{what}_p50"] < bound, f"{label}: {what} p50 {row[what + '_p50']:.0f} ms"
    return row


def check_drag(page, demo, label: str) -> dict:
    """Drag on the left panel: the goal and the arm follow, fast enough, and catch up."""
    readout = demo.locator(".ik-readout").first
    text0 = readout.inner_text()
    r = measure_drag(page, demo, start=(0.22, 0.5), end=(0.34, 0.35), duration=1.5)
    assert readout.inner_text() != text0, f"{label}: the drag did not move the goal"
    assert r["updates_per_s"] >= DRAG_MIN_UPDATES_PER_S, f"{label}: drag {r}"
    assert r["catch_up_ms"] is not None and r["catch_up_ms"] < 3000, f"{label}: drag {r}"
    return {"demo": label, **r}


def check_play(page, demo, label: str) -> dict:
    """Stop (back to iteration 0), then Play: the scrubber advances by itself and the
    figure changes."""
    step = demo.locator(".ik-step [role='slider']").first
    step.scroll_into_view_if_needed()
    buttons = demo.locator(".ik-play button")  # play/pause, stop, repeat
    buttons.nth(1).click()  # stop: back to the first iteration, the scrubber with it
    poll(lambda: float(step.get_attribute("aria-valuenow")) == 0, what=f"{label}: scrubber at 0")
    canvas = demo.locator(".jupyter-matplotlib-canvas-div canvas").first
    time.sleep(0.5)
    png0 = canvas.screenshot()
    buttons.nth(0).click()
    poll(lambda: float(step.get_attribute("aria-valuenow")) >= 3,
         what=f"{label}: Play moved the scrubber")
    n = poll(lambda: changed_pixels(png0, canvas.screenshot()) > 50 or None,
             what=f"{label}: Play changed the figure")
    buttons.nth(0).click()  # pause
    return {"demo": label, "step": step.get_attribute("aria-valuenow"), "changed": n}


def check_notebook(page, server: LabServer, notebook: str, names=None,
                   shots: Path | None = None, live: bool = False) -> dict:
    """Open, run all, no problems, then every demo answers its sliders.

    ``names``: the slider to check each demo by (default: its first). With ``live``, also
    move every slider, time the demos, drag the draggable ones and play every scrubber;
    the kernel's log must stay free of stderr and errors throughout.
    """
    lab_page = LabPage(page, server, notebook)
    lab_page.open()
    watch_kernel_log(page)
    lab_page.run_all()
    problems = lab_page.problems()
    assert not problems, f"{notebook}:\n  " + "\n  ".join(problems)
    demos = lab_page.demo_outputs()
    stem = Path(notebook).stem
    found = {"moved": [], "latency": [], "drag": [], "play": []}
    for i in range(demos.count()):
        demo, label = demos.nth(i), f"{stem} demo {i + 1}"
        found["moved"].append(check_demo(page, demo, names, label, shots))
        if not live:
            continue
        found["latency"].append(time_demo(page, demo, label))
        move_every_slider(page, demo, label)
        if demo.locator(".ik-draggable").count():
            found["drag"].append(check_drag(page, demo, label))
        if demo.locator(".ik-play").count():
            found["play"].append(check_play(page, demo, label))
    problems = lab_page.problems()  # e.g. a traceback from a slider's callback
    assert not problems, f"{notebook}, after moving the sliders:\n  " + "\n  ".join(problems)
    log = kernel_log(page)
    assert not log, f"{notebook}: the kernel logged:\n  " + "\n  ".join(log[:20])
    return found


@pytest.fixture(scope="module")
def lab_context(browser):
    """One browser context for the module's server: its pages share the HTTP cache."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    yield context
    context.close()


@pytest.fixture
def page(lab_context):
    p = lab_context.new_page()
    yield p
    p.close()


@pytest.mark.parametrize("notebook", LECTURE)
def test_notebook_runs_clean_and_every_demo_answers(page, lab, notebook, tmp_path, capsys):
    """Run All, then every demo: each slider moves its readout, the first also its figure;
    timed keydown -> readout/figure; drag and Play where the demo has them; no stderr,
    no error, no kernel log anywhere."""
    shots = tmp_path / "screenshots"  # each demo before/after, and the page on failure
    shots.mkdir()
    t = time.monotonic()
    with screenshots_on_failure(page, shots, Path(notebook).stem, lab):
        found = check_notebook(page, lab, notebook, shots=shots, live=True)
    shutdown_kernels(lab)
    assert all(m["e_before"] != m["e_after"] for m in found["moved"]), found["moved"]
    with capsys.disabled():
        print(f"\n{notebook}: {len(found['moved'])} demo(s), {time.monotonic() - t:.1f} s")
        for row in found["latency"]:
            print(f"  {row['demo']:<34} keydown->readout p50 {row['text_p50']:5.0f} "
                  f"p95 {row['text_p95']:5.0f} ms | ->figure p50 {row['canvas_p50']:5.0f} "
                  f"p95 {row['canvas_p95']:5.0f} ms")
        for row in found["drag"]:
            print(f"  {row['demo']:<34} drag {row['updates_per_s']:5.1f} updates/s, "
                  f"catch-up {row['catch_up_ms']:.0f} ms")
        for row in found["play"]:
            print(f"  {row['demo']:<34} Play reached k = {row['step']}")


def test_missing_widget_frontend_fails(browser, tmp_path):
    """Without @jupyter-widgets/jupyterlab-manager the same check fails, and says why."""
    notebook = next(nb for nb in LECTURE if nb.startswith("01"))
    server = LabServer(tmp_path / "lab", [NOTEBOOKS / notebook],
                       disabled_extensions=["@jupyter-widgets/jupyterlab-manager"])
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    try:
        with server:
            p = context.new_page()
            with pytest.raises(AssertionError, match=r"widget front end .* is missing"):
                check_notebook(p, server, notebook)
    finally:
        context.close()


def test_rise_presents_the_notebook(page, lab, tmp_path):
    """RISE (the live slideshow) opens a notebook as slides and moves to the next one.

    Its demos show a figure: live where RISE can render ipywidgets 8, else the demo's still
    image (jupyterlab-rise 0.43 cannot: jupyterlab-contrib/rise#119).
    """
    notebook = "06_jacobian_ik.ipynb"
    with screenshots_on_failure(page, tmp_path / "screenshots", "rise", lab):
        page.goto(f"{lab.url}/rise/notebooks/{notebook}?token={lab.token}")
        page.wait_for_selector(".reveal .slides > section", timeout=60_000)
        poll(lambda: page.evaluate("() => location.hash").startswith("#/slide-0"),
             what="RISE on its first slide")
        page.keyboard.press("ArrowRight")
        poll(lambda: page.evaluate("() => location.hash").startswith("#/slide-1"),
             what="RISE on slide 2 after ArrowRight")
        demo = page.locator(".jp-CodeCell", has_text="ik_demo").first
        poll(lambda: demo.locator(".jupyter-widgets, img").count(),
             what="the demo cell shows its widget or its image")


def test_static_deck_offline_next_slide(browser, tmp_path):
    """A deck opened from file:// loads only local files, typesets math, and advances."""
    from lecture_lib.course import slides

    (deck,) = slides.build([NOTEBOOKS / "06_jacobian_ik.ipynb"], tmp_path / "slides")
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    page = context.new_page()
    remote, failed, errors = [], [], []
    LOCAL = ("file:", "data:", "about:")

    def route(r):
        if r.request.url.startswith(LOCAL):
            r.continue_()
        else:
            remote.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    page.on("requestfailed", lambda r: r.url.startswith("about:") or failed.append(r.url))
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        with screenshots_on_failure(page, tmp_path / "screenshots", "deck"):
            page.goto(deck.as_uri())
            page.wait_for_selector(".reveal.ready", timeout=TIMEOUT * 1000)
            page.wait_for_selector(".MathJax, .MathJax_CHTML, .MathJax_SVG",
                                   state="attached", timeout=TIMEOUT * 1000)

            def index():
                return page.evaluate("() => Array.from(document.querySelectorAll("
                                     "'.reveal .slides > section')).findIndex("
                                     "s => s.classList.contains('present'))")

            assert index() == 0
            page.locator(".reveal").click(position={"x": 5, "y": 5})
            page.keyboard.press("ArrowRight")
            poll(lambda: index() == 1, what="deck on slide 2 after ArrowRight")
            assert page.evaluate("() => location.hash") == "#/1"
            assert not remote, f"the deck asked the network for {remote}"
            assert not failed, f"files the deck could not load: {failed}"
            assert not errors, f"JavaScript errors: {errors}"
    finally:
        context.close()


def test_no_slide_needs_scrolling_on_a_projector(browser, tmp_path, capsys):
    """Every deck, every slide (all fragments shown): its content fits a 1280×720 viewport."""
    from lecture_lib.course import slides

    decks = slides.build([NOTEBOOKS / nb for nb in LECTURE], tmp_path / "slides")
    context = browser.new_context(viewport={"width": 1280, "height": 720})
    page = context.new_page()
    page.route("**/*", lambda r: r.continue_() if r.request.url.startswith(
        ("file:", "data:", "about:")) else r.abort())
    too_tall, counted = [], 0
    try:
        for deck in decks:
            with screenshots_on_failure(page, tmp_path / "screenshots", deck.stem):
                page.goto(deck.as_uri())
                page.wait_for_selector(".reveal.ready", timeout=TIMEOUT * 1000)
                page.wait_for_function(MATH_TYPESET, timeout=TIMEOUT * 1000)  # not raw TeX
                heights = slide_heights(page)
            assert heights, f"{deck.name}: no slides measured"
            counted += len(heights)
            too_tall += [f"{deck.stem} slide {h['h'] + 1}.{h['v'] + 1} {h['title']!r}: "
                         f"{h['content']:.0f} px > {h['viewport']} px"
                         for h in heights if h["content"] > h["viewport"] + 1]
    finally:
        context.close()
    with capsys.disabled():
        print(f"\nslides: {counted} slides in {len(decks)} decks, {len(too_tall)} too tall "
              "for 1280x720")
    # A ratchet while the decks are being fixed: the slides known to be too tall are listed
    # in TALL_SLIDES (deck and title); no other slide may be, and a listed one that fits
    # now must leave the list, so the list only shrinks.
    found = Counter(_deck_and_title(line) for line in too_tall)
    known = Counter(_deck_and_title(line) for line in TALL_SLIDES.read_text(
        encoding="utf-8").splitlines() if line.strip())
    new, fixed = found - known, known - found
    assert not new, ("slides that need scrolling at 1280x720 (not in "
                     f"{TALL_SLIDES.name}):\n  " + "\n  ".join(
                         line for line in too_tall if _deck_and_title(line) in new))
    assert not fixed, (f"these slides fit now: remove them from {TALL_SLIDES.name}:\n  "
                       + "\n  ".join(f"{d}: {t}" for d, t in fixed))


#: True once MathJax has typeset every formula of the page and its queue is idle (the
#: slides are measured as shown, not as raw TeX).
MATH_TYPESET = """() => {
    const scripts = document.querySelectorAll('script[type^="math/tex"]').length;
    if (scripts === 0) return true;
    const hub = window.MathJax && MathJax.Hub, queue = hub && hub.queue;
    const shown = document.querySelectorAll('.MathJax, .MathJax_CHTML, .MathJax_SVG').length;
    return !!queue && queue.pending === 0 && queue.running === 0 && shown >= scripts;
}"""

#: The slides known to need scrolling at 1280x720, one "deck slide h.v 'title': ..." a line.
TALL_SLIDES = Path(__file__).with_name("fixtures") / "tall_slides.txt"


def _deck_and_title(line: str) -> tuple[str, str]:
    deck, _, rest = line.partition(" slide ")
    return deck, rest.split(" ", 1)[1].rsplit(":", 1)[0] if " " in rest else rest

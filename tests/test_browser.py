"""The course as a student sees it: JupyterLab in headless Chromium, sliders moved by keyboard.

For each notebook, run all cells in JupyterLab, then for every demo: focus a slider's
handle, press ArrowRight, and check that the printed end effector (``.ik-readout``) and
the drawn ipympl figure (element screenshots before and after) both change. Any
stderr/error output fails, and so does a widget shown as anything but a live widget: that
is what a missing widget front end looks like (``test_missing_widget_frontend_fails``
proves the check catches it). A static deck from ``python -m lecture_lib.slides`` is opened
from ``file://`` with the network cut off, and moves to its next slide.

Needs Chromium and Playwright (skipped without them): ``apt-get install -y chromium
fonts-dejavu-core`` and ``pip install -e ".[dev]"``. Run with ``pytest -m browser``.
On failure, screenshots are saved under pytest's tmp folder; the message gives the path.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import time
from pathlib import Path

import pytest
from browser_harness import (
    INSTALL_HINT,
    LabPage,
    LabServer,
    find_chromium,
    launch_chromium,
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
# notebook -> the slider each of its demos is moved by (the first of these the demo has)
CASES = {
    "01_forward_kinematics.ipynb": ("phi1",),
    "06_jacobian_ik.ipynb": ("goal_x", "goal-x"),
}
# IK_BROWSER_ALL=1 checks every notebook's demos (about 10 s more per notebook)
if os.environ.get("IK_BROWSER_ALL") == "1":
    CASES |= {nb.name: ("phi1", "goal_x", "goal-x", "x0", "x", "t")
              for nb in sorted(NOTEBOOKS.glob("*.ipynb")) if nb.name not in CASES}
PRESSES = 15  # ArrowRight presses: 15 slider steps (0.15 rad for a joint angle)
TIMEOUT = 30.0  # seconds for anything the page does after a key press


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as pw:
        b = launch_chromium(pw, CHROMIUM)
        yield b
        b.close()


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    server = LabServer(tmp_path_factory.mktemp("lab"), [NOTEBOOKS / nb for nb in CASES])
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
    for _ in range(PRESSES):
        page.keyboard.press("ArrowRight")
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


def check_notebook(page, server: LabServer, notebook: str, names,
                   shots: Path | None = None) -> list:
    """Open, run all, no problems, then every demo answers its slider."""
    lab_page = LabPage(page, server, notebook)
    lab_page.open()
    lab_page.run_all()
    problems = lab_page.problems()
    assert not problems, f"{notebook}:\n  " + "\n  ".join(problems)
    demos = lab_page.demo_outputs()
    poll(lambda: demos.count(), what=f"{notebook}: a demo (.ik-readout) rendered")
    stem = Path(notebook).stem
    moved = [check_demo(page, demos.nth(i), names, f"{stem} demo {i + 1}", shots)
             for i in range(demos.count())]
    problems = lab_page.problems()  # e.g. a traceback from a slider's callback
    assert not problems, f"{notebook}, after moving the sliders:\n  " + "\n  ".join(problems)
    return moved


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


@pytest.mark.parametrize("notebook", list(CASES))
def test_sliders_move_the_figure_and_readout(page, lab, notebook, tmp_path):
    shots = tmp_path / "screenshots"  # each demo before/after, and the page on failure
    shots.mkdir()
    with screenshots_on_failure(page, shots, Path(notebook).stem, lab):
        moved = check_notebook(page, lab, notebook, CASES[notebook], shots)
    assert moved and all(m["e_before"] != m["e_after"] for m in moved), moved


def test_missing_widget_frontend_fails(browser, tmp_path):
    """Without @jupyter-widgets/jupyterlab-manager the same check fails, and says why."""
    notebook = "01_forward_kinematics.ipynb"
    server = LabServer(tmp_path / "lab", [NOTEBOOKS / notebook],
                       disabled_extensions=["@jupyter-widgets/jupyterlab-manager"])
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    try:
        with server:
            p = context.new_page()
            with pytest.raises(AssertionError, match=r"widget front end .* is missing"):
                check_notebook(p, server, notebook, CASES[notebook])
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

"""``python -m lecture_lib.slides``: one offline reveal.js deck per notebook.

Each deck has the slides that its notebook's slideshow metadata promises (RISE shows the
same ones live), loads its scripts and styles from files next to it (no http(s) URL), and
honours the ``hide-input`` / ``hide-output`` / ``remove-cell`` tags. That a deck really
runs offline in a browser (and moves to the next slide) is checked in test_browser.py.
"""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import nbformat
import pytest

from lecture_lib.course import slides

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
REMOTE = re.compile(r"^(?:https?:)?//", re.I)


class DeckParser(HTMLParser):
    """Slides (top-level ``<section>``), subslides, and every script/style/image URL."""

    def __init__(self):
        super().__init__()
        self.depth = 0
        self.slides = self.subslides = 0
        self.urls = []  # (tag, url)
        self.inline_scripts = []
        self._in_script = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "section":
            self.depth += 1
            self.slides += self.depth == 1
            self.subslides += self.depth == 2
        elif tag == "script":
            self._in_script = "src" not in attrs
            if "src" in attrs:
                self.urls.append(("script", attrs["src"]))
        elif tag == "link" and "stylesheet" in (attrs.get("rel") or ""):
            self.urls.append(("link", attrs.get("href", "")))
        elif tag == "img":
            self.urls.append(("img", attrs.get("src", "")))

    def handle_endtag(self, tag):
        if tag == "section":
            self.depth -= 1
        elif tag == "script":
            self._in_script = False

    def handle_data(self, data):
        if self._in_script:
            self.inline_scripts.append(data)


def parse(deck: Path) -> DeckParser:
    p = DeckParser()
    p.feed(deck.read_text(encoding="utf-8"))
    return p


def promised(nb) -> tuple[int, int]:
    """(slides, subslides) that nbconvert and RISE make of a notebook's slideshow metadata.

    The first shown cell always starts a slide; every later ``slide`` cell starts one; a
    slide or ``subslide`` cell starts a subslide (a slide has at least one).
    """
    cells = [c for c in nb.cells
             if not set(c.metadata.get("tags", [])) & set(slides.REMOVE_CELL_TAGS)]
    types = [c.metadata.get("slideshow", {}).get("slide_type", "-") for c in cells]
    first = next(i for i, t in enumerate(types) if t not in ("skip", "notes"))
    n_slides = 1 + sum(t == "slide" for t in types[first + 1:])
    n_subslides = n_slides + sum(t == "subslide" for t in types[first + 1:])
    return n_slides, n_subslides


@pytest.fixture(scope="module")
def decks(tmp_path_factory):
    out = tmp_path_factory.mktemp("slides")
    return out, dict(zip(NOTEBOOKS, slides.build(NOTEBOOKS, out), strict=True))


def test_every_notebook_has_a_deck(decks):
    out, built = decks
    assert NOTEBOOKS, "no notebooks found"
    for nb, deck in built.items():
        assert deck == out / f"{nb.stem}.slides.html" and deck.stat().st_size > 10_000


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_deck_has_the_promised_slides(decks, notebook):
    _, built = decks
    deck = parse(built[notebook])
    n_slides, n_subslides = promised(nbformat.read(notebook, as_version=4))
    assert n_slides > 1, f"{notebook.name}: no slideshow metadata?"
    assert (deck.slides, deck.subslides) == (n_slides, n_subslides)
    assert deck.depth == 0, "unbalanced <section> tags"


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_deck_loads_only_local_files(decks, notebook):
    out, built = decks
    deck = parse(built[notebook])
    assert {tag for tag, _ in deck.urls} >= {"script", "link"}
    for tag, url in deck.urls:
        if url.startswith("data:"):
            continue
        assert not REMOTE.match(url), f"<{tag}> loads {url} from the network"
        path = out / url.split("?")[0]
        assert path.is_file(), f"<{tag}> needs {url}, which is not next to the deck"
        if tag == "link":  # and a stylesheet imports nothing from the web
            css = path.read_text(encoding="utf-8", errors="replace")
            web_import = re.search(r"@import\s+url\(\s*['\"]?https?:", css)
            assert not web_import, f"{url} imports web fonts"
    for js in deck.inline_scripts:
        assert not re.search(r"(?:import\s[^;]*from|import\(|src\s*=)\s*['\"]https?:", js), js
    # the saved widget state is dropped: demos show their PNG, no CDN widget renderer
    assert "widget-view+json" not in built[notebook].read_text(encoding="utf-8")


def test_demo_cells_show_their_still_image(decks):
    _, built = decks
    html = built[ROOT / "notebooks" / "06_jacobian_ik.ipynb"].read_text(encoding="utf-8")
    demo = html[html.index(">ik_demo<"):]  # the demo cell (its code is highlighted)
    assert demo.index('src="data:image/png') < demo.index("</section>")


def test_links_between_notebooks_point_at_decks(decks):
    _, built = decks
    html = built[ROOT / "notebooks" / "06_jacobian_ik.ipynb"].read_text(encoding="utf-8")
    assert 'href="07_jacobian_in_3d.slides.html"' in html
    assert 'href="07_jacobian_in_3d.ipynb"' not in html


def test_tags_hide_input_output_and_cells(tmp_path):
    """hide-input, hide-output, remove-cell, and code collapsed in JupyterLab."""
    nb = nbformat.v4.new_notebook()
    nb.metadata.kernelspec = {"name": "python3", "display_name": "Python 3", "language": "python"}

    def cell(source, text, tags, slide_type="slide"):
        c = nbformat.v4.new_code_cell(source, execution_count=1, outputs=[
            nbformat.v4.new_output("stream", name="stdout", text=text)])
        c.metadata.update(tags=tags, slideshow={"slide_type": slide_type})
        return c

    nb.cells = [nbformat.v4.new_markdown_cell("# Title", metadata={
                    "slideshow": {"slide_type": "slide"}}),
                cell("print('hidden_input_src')", "shown_output_text", ["hide-input"]),
                cell("print('shown_input_src')", "hidden_output_text", ["hide-output"]),
                cell("print('removed_src')", "removed_output_text", ["remove-cell"]),
                cell("print('plain_src')", "plain_output_text", [], "fragment"),
                cell("print('collapsed_src')", "collapsed_output_text", [], "-")]
    nb.cells[-1].metadata["jupyter"] = {"source_hidden": True}  # collapsed in JupyterLab
    path = tmp_path / "tagged.ipynb"
    nbformat.write(nb, path)
    assert slides.main([str(path), "--output", str(tmp_path / "out")]) == 0
    deck = tmp_path / "out" / "tagged.slides.html"
    html = deck.read_text(encoding="utf-8")
    for shown in ("shown_output_text", "shown_input_src", "plain_src", "plain_output_text",
                  "collapsed_output_text"):
        assert shown in html
    for hidden in ("hidden_input_src", "hidden_output_text", "removed_src",
                   "removed_output_text", "collapsed_src"):
        assert hidden not in html
    assert (parse(deck).slides, parse(deck).subslides) == (3, 3)
    assert (tmp_path / "out" / "reveal.js" / "dist" / "reveal.js").is_file()
    assert (tmp_path / "out" / "vendor" / "mathjax" / "MathJax.js").is_file()


def test_cli_without_notebooks_explains(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        slides.main([])
    assert exc.value.code == 2
    assert "no notebooks" in capsys.readouterr().err

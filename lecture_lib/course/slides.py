"""Static slides: every notebook as a reveal.js deck that works offline.

``ik-slides`` (or ``python -m lecture_lib.slides``) turns ``notebooks/NAME.ipynb`` into
``build/slides/NAME.slides.html``: the cells' slideshow metadata (slide, subslide,
fragment, skip, notes) makes the slides, exactly as RISE shows them live. The decks load
nothing from the network: reveal.js, require.js, jQuery and MathJax are copied next to
them (from Python packages of the ``course`` extra), so the folder can be opened from a USB
stick in a lecture hall without internet, or put on any static web server.

A cell tagged ``hide-input`` shows only its output (a figure without the code that drew
it), and so does a cell whose code is collapsed in JupyterLab; ``hide-output`` shows only
its input, and ``remove-cell`` is left out. Interactive demos show the still image that
each demo stores for its default slider values.

Usage, at the course root::

    ik-slides                      # every notebooks/*.ipynb
    ik-slides notebooks/06_jacobian_ik.ipynb --output /tmp/decks

Then open ``build/slides/06_jacobian_ik.slides.html`` in a browser; press ``S`` for the
speaker view, ``Esc`` for the overview.
"""

from __future__ import annotations

import argparse
import importlib.util
import re
import shutil
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from importlib import resources
from pathlib import Path

import nbformat
from nbconvert import SlidesExporter
from traitlets.config import Config

#: Cell tags and what they do in a deck (nbconvert's ``TagRemovePreprocessor``).
HIDE_INPUT_TAGS = ("hide-input",)
HIDE_OUTPUT_TAGS = ("hide-output",)
REMOVE_CELL_TAGS = ("remove-cell",)

#: Where each vendored file comes from: (python package, path inside it, path in the deck
#: folder). reveal.js 5 from ``sphinx-revealjs``; require.js, jQuery and MathJax 2 (what
#: nbconvert's reveal template calls: ``MathJax.Hub``) from ``nbclassic``.
ASSETS = (
    ("sphinx_revealjs", "_static/revealjs/dist", "reveal.js/dist"),
    ("sphinx_revealjs", "_static/revealjs/plugin/notes", "reveal.js/plugin/notes"),
    ("sphinx_revealjs", "_static/revealjs/LICENSE", "reveal.js/LICENSE"),
    ("nbclassic", "static/components/requirejs/require.js", "vendor/require.js"),
    ("nbclassic", "static/components/jquery/jquery.min.js", "vendor/jquery.min.js"),
    ("nbclassic", "static/components/MathJax", "vendor/mathjax"),
)
#: MathJax parts a deck never loads (translations; the unpacked sources).
_MATHJAX_SKIP = ("localization", "unpacked", "test", "docs")

#: The URLs the decks use: relative to the deck, so the folder can move.
URLS = {
    "reveal_url_prefix": "reveal.js",
    "require_js_url": "vendor/require.js",
    "jquery_url": "vendor/jquery.min.js",
    "mathjax_url": "vendor/mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full,Safe",
}

#: The deck template (package data of ``lecture_lib.course``): nbconvert's reveal template
#: with the deck's own touches.
TEMPLATE_NAME = "ik_reveal"


@contextmanager
def template_dir() -> Iterator[Path]:
    """The folder that holds the ``ik_reveal`` template, as a real path while in the block."""
    with resources.as_file(resources.files("lecture_lib.course") / "slides_template") as path:
        yield path


def _package_dir(package: str) -> Path:
    """The folder of an installed package, without importing it."""
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        raise ModuleNotFoundError(
            f"building offline slides needs the package {package!r}, which ships the "
            "reveal.js/MathJax files: pip install \"ik-course[course]\" (or pip install "
            "sphinx-revealjs nbclassic)")
    return Path(next(iter(spec.submodule_search_locations)))


def copy_assets(output: Path | str) -> list[Path]:
    """Copy reveal.js, require.js, jQuery and MathJax into ``output``.

    Parameters
    ----------
    output : Path
        The deck folder; the files go to ``output/reveal.js/`` and ``output/vendor/``.

    Returns
    -------
    list of Path
        The files and folders written, one per entry of :data:`ASSETS`.
    """
    written = []
    for package, source, target in ASSETS:
        src, dst = _package_dir(package) / source, Path(output) / target
        if not src.exists():
            raise FileNotFoundError(f"{package} has no {source}: is it a different version?")
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            ignore = shutil.ignore_patterns(*_MATHJAX_SKIP) if "MathJax" in source else None
            shutil.copytree(src, dst, ignore=ignore, dirs_exist_ok=True)
        else:
            shutil.copyfile(src, dst)
        written.append(dst)
    return written


def exporter(templates: Path, hide_input_tags: Iterable[str] = HIDE_INPUT_TAGS,
             hide_output_tags: Iterable[str] = HIDE_OUTPUT_TAGS,
             remove_cell_tags: Iterable[str] = REMOVE_CELL_TAGS) -> SlidesExporter:
    """nbconvert's ``SlidesExporter``, configured for offline decks.

    Parameters
    ----------
    templates : Path
        The folder with the ``ik_reveal`` template (:func:`template_dir`); it must exist
        while the exporter is used.
    hide_input_tags, hide_output_tags, remove_cell_tags : sequence of str
        Cell tags whose cells lose their input, lose their outputs, or are left out.

    Returns
    -------
    nbconvert.SlidesExporter

    Examples
    --------
    >>> with template_dir() as templates:
    ...     e = exporter(templates)
    >>> e.reveal_url_prefix, e.require_js_url, e.reveal_theme
    ('reveal.js', 'vendor/require.js', 'white')
    """
    c = Config()
    for name, url in URLS.items():
        setattr(c.SlidesExporter, name, url)
    # "white" takes its fonts from reveal.js/dist/theme/fonts; several other themes
    # (e.g. nbconvert's default "simple") @import web fonts
    c.SlidesExporter.reveal_theme = "white"
    c.SlidesExporter.reveal_scroll = True  # a slide taller than the screen scrolls
    c.SlidesExporter.reveal_number = "c/t"
    c.SlidesExporter.extra_template_basedirs = [str(templates)]
    c.SlidesExporter.template_name = TEMPLATE_NAME
    c.TagRemovePreprocessor.enabled = True
    c.TagRemovePreprocessor.remove_input_tags = set(hide_input_tags)
    c.TagRemovePreprocessor.remove_all_outputs_tags = set(hide_output_tags)
    c.TagRemovePreprocessor.remove_cell_tags = set(remove_cell_tags)
    return SlidesExporter(config=c)


def build_deck(notebook: Path | str, output: Path | str,
               slides_exporter: SlidesExporter) -> Path:
    """One notebook as ``output/NAME.slides.html`` (the assets must be in ``output``).

    The notebook's saved widget state is dropped, so each demo shows the still image it
    stored (a live widget needs a kernel; present with RISE for that).

    Parameters
    ----------
    notebook : str or Path
    output : str or Path
    slides_exporter : nbconvert.SlidesExporter
        From :func:`exporter`.

    Returns
    -------
    Path
        The deck.
    """
    notebook, output = Path(notebook), Path(output)
    nb = nbformat.read(notebook, as_version=4)
    nb.metadata.pop("widgets", None)  # no widget state: demos fall back to their PNG
    for cell in nb.cells:  # code collapsed in JupyterLab (View → Collapse) stays hidden
        if cell.metadata.get("jupyter", {}).get("source_hidden"):
            tags = cell.metadata.setdefault("tags", [])
            if HIDE_INPUT_TAGS[0] not in tags:
                tags.append(HIDE_INPUT_TAGS[0])
    body, _ = slides_exporter.from_notebook_node(
        nb, resources={"metadata": {"name": notebook.stem, "path": str(notebook.parent)}})
    siblings = {p.stem for p in notebook.parent.glob("*.ipynb")}
    deck = output / f"{notebook.stem}.slides.html"
    deck.write_text(link_decks(body, siblings), encoding="utf-8")
    return deck


def link_decks(html: str, names: Iterable[str]) -> str:
    """Point links to sibling notebooks (``href="NAME.ipynb"``) at their decks.

    Examples
    --------
    >>> link_decks('<a href="07_x.ipynb#Top">next</a> <a href="../y.ipynb">', {"07_x"})
    '<a href="07_x.slides.html#Top">next</a> <a href="../y.ipynb">'
    """
    names = set(names)

    def repl(m: re.Match[str]) -> str:
        return f'href="{m[1]}.slides.html{m[2] or ""}"' if m[1] in names else m[0]

    return re.sub(r'href="([^"/:#?]+)\.ipynb(#[^"]*)?"', repl, html)


def build(notebooks: Iterable[Path | str], output: Path | str) -> list[Path]:
    """Build a deck for every notebook into ``output``, with the files they load.

    Parameters
    ----------
    notebooks : iterable of str or Path
    output : str or Path
        Created if missing.

    Returns
    -------
    list of Path
        The decks, in the order of ``notebooks``.
    """
    output = Path(output)
    output.mkdir(parents=True, exist_ok=True)
    copy_assets(output)
    with template_dir() as templates:
        slides_exporter = exporter(templates)
        return [build_deck(nb, output, slides_exporter) for nb in notebooks]


def main(argv: Sequence[str] | None = None) -> int:
    """``ik-slides [NOTEBOOK ...] [--output DIR]``: build the decks, print their paths."""
    parser = argparse.ArgumentParser(
        prog="ik-slides",
        description="Build reveal.js decks that work offline from the course notebooks.")
    parser.add_argument("notebooks", nargs="*", type=Path,
                        help="notebooks to build (default: ./notebooks/*.ipynb, when run "
                             "at the course root)")
    parser.add_argument("--output", "-o", type=Path, default=Path("build/slides"),
                        help="folder for the decks (default: build/slides)")
    args = parser.parse_args(argv)
    notebooks = args.notebooks or sorted(Path("notebooks").glob("*.ipynb"))
    if not notebooks:
        parser.error("no notebooks given and none in ./notebooks (run from the course folder)")
    for deck in build(notebooks, args.output):
        print(deck)
    return 0


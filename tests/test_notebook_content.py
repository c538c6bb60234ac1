"""What every committed lecture notebook promises a reader: figures described in words,
questions to think about before the answer, prose and cells of a readable size."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
LECTURES = sorted(p for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb") if p.name != "00_index.ipynb")
ALL = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))

#: Words of prose per notebook ("about 1,200"): a notebook that grows past it is split.
MAX_WORDS = 1300
#: Lines of a code cell a student reads: one screen.
MAX_CODE_LINES = 30


def cells(path):
    return json.loads(path.read_text(encoding="utf-8"))["cells"]


def prose(path):
    return "\n".join("".join(c["source"]) for c in cells(path) if c["cell_type"] == "markdown")


def test_there_are_lecture_notebooks():
    assert len(LECTURES) >= 13


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.stem)
def test_every_image_has_an_alt_text(path):
    missing = [i for i, c in enumerate(cells(path)) for o in c.get("outputs", [])
               if "image/png" in o.get("data", {})
               and not str(o.get("metadata", {}).get("image/png", {}).get("alt", "")).strip()]
    assert not missing, f"cells {missing} show an image without alt text"


@pytest.mark.parametrize("path", LECTURES, ids=lambda p: p.stem)
def test_at_least_three_predict_questions_with_hidden_answers(path):
    text = prose(path)
    questions = re.findall(r"\*\*Predict[.:]?\*\*", text)
    answers = text.count("<details>")
    assert len(questions) >= 3 and answers >= len(questions), (len(questions), answers)


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.stem)
def test_prose_and_cells_fit(path):
    text = re.sub(r"\$\$.*?\$\$|\$[^$]*\$", " ", prose(path), flags=re.S)  # formulas apart
    words = len(re.findall(r"[A-Za-z][A-Za-z'’-]*", text))
    assert words <= MAX_WORDS, f"{words} words of prose"
    long = [i for i, c in enumerate(cells(path)) if c["cell_type"] == "code"
            and len("".join(c["source"]).splitlines()) > MAX_CODE_LINES]
    assert not long, f"code cells {long} are longer than {MAX_CODE_LINES} lines"


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.stem)
def test_every_relative_link_points_at_a_file(path):
    targets = re.findall(r"\]\(([^)\s]+)\)", prose(path))
    local = [t.split("#")[0] for t in targets if not re.match(r"[a-z]+:", t) and t[0] != "#"]
    missing = [t for t in local if not (path.parent / t).exists()]
    assert not missing, f"links to files that do not exist: {missing}"

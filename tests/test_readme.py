"""The README's tour runs as written, and every line whose comment is a Python value
(``expr  # 'converged'``) gives that value."""

import ast
import re
from pathlib import Path

import numpy as np
import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


def tour() -> str:
    text = README.read_text(encoding="utf-8")
    section = text.split("## A tour of `lecture_lib`", 1)[1]
    match = re.search(r"```python\n(.*?)```", section, re.S)
    assert match, "the tour's python block is missing"
    return match.group(1)


def claims(code: str) -> list[tuple[str, object]]:
    """(expression, value) for each line ``expression  # literal``."""
    found = []
    for line in code.splitlines():
        if "#" not in line or line.lstrip().startswith("#"):
            continue
        expr, comment = (part.strip() for part in line.split("#", 1))
        try:
            statement = ast.parse(expr).body
        except SyntaxError:
            continue
        if len(statement) != 1 or not isinstance(statement[0], ast.Expr):
            continue  # an assignment: nothing to compare
        try:
            value = ast.literal_eval(comment)
        except (ValueError, SyntaxError):
            continue
        found.append((expr, value))
    return found


def test_the_tour_runs_and_its_stated_values_hold():
    code = tour()
    space: dict[str, object] = {}
    exec(compile(code, str(README), "exec"), space)  # the tour, as a student pastes it
    checked = claims(code)
    assert len(checked) >= 2, "the tour should state some values to check"
    for expr, value in checked:
        got = eval(expr, space)
        if isinstance(got, np.ndarray):
            got = got.tolist()
        assert got == value, f"README: {expr} gives {got!r}, the comment says {value!r}"


@pytest.mark.parametrize("command", [
    'python3 -m venv .venv && .venv/bin/pip install -e ".[dev]"',
    ".venv/bin/python -m pytest",
])
def test_the_quick_start_commands_are_the_ones_ci_runs(command):
    assert command in README.read_text(encoding="utf-8")
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    assert command.split(" && ")[0].split()[0] in ci and command in ci.replace("'", "")

"""The house rules of DESIGN.md, read off the source: imports point one way, heavy
dependencies stay in their corner, and no module reaches into another's private names."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import lecture_lib

PACKAGE = Path(lecture_lib.__file__).parent

# Each module or subpackage of lecture_lib, and its layer: a module may import only from
# layers below its own (or from inside its own subpackage).
LAYERS = {
    "_validation": 0, "_format": 0,
    "derivatives": 1, "transforms": 1,
    "descent": 2, "chain": 2,
    "tree": 3,
    "robots": 4, "ik": 4, "analysis": 5,
    "plotting": 6,
    "widgets": 7,
    "grading": 8,
    "course": 9,
    "__init__": 10, "__main__": 10, "grade": 10, "release": 10, "slides": 10,
}
# third-party packages only some parts of the library may import
CONFINED = {
    "matplotlib": {"plotting", "widgets"},
    "ipywidgets": {"widgets"},
    "ipympl": {"widgets"},
    "IPython": {"plotting", "widgets", "course"},
    "nbformat": {"course"},
    "nbclient": {"course"},
    "nbconvert": {"course"},
}


def modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def part(path: Path) -> str:
    """The top-level part of lecture_lib a file belongs to: "ik" for ik/steps.py."""
    rel = path.relative_to(PACKAGE)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def imports(path: Path) -> list[tuple[str, int]]:
    """(absolute module name, line) for every import in the file, relative ones resolved."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    package = list(rel.parts[:-1])  # the package a relative import starts from
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
                if node.module is None:  # from . import x
                    found += [(f"{name}.{alias.name}", node.lineno) for alias in node.names]
                    continue
            else:
                name = node.module or ""
            found.append((name, node.lineno))
    return found


def test_the_package_is_found_and_relative_imports_resolve():
    assert len(modules()) > 10
    found = {name for name, _ in imports(PACKAGE / "ik" / "batch.py")}
    assert {"lecture_lib._validation", "lecture_lib.ik.settings", "numpy"} <= found
    assert "lecture_lib.ik" in {name for name, _ in imports(PACKAGE / "__init__.py")}


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_point_one_way(path):
    here = part(path)
    assert here in LAYERS, f"{here} is not in DESIGN.md's layout: add it to LAYERS"
    for name, line in imports(path):
        parts = name.split(".")
        if parts[0] == "lecture_lib" and len(parts) > 1:
            there = parts[1]
            if there == here:
                continue
            assert LAYERS[there] < LAYERS[here], (
                f"{path.relative_to(PACKAGE)}:{line} imports lecture_lib.{there}, "
                f"which is not below {here}")
        elif parts[0] in CONFINED:
            assert here in CONFINED[parts[0]], (
                f"{path.relative_to(PACKAGE)}:{line} imports {parts[0]}, which only "
                f"{sorted(CONFINED[parts[0]])} may import")


def own_private_names(tree: ast.AST) -> set[str]:
    """Private names a module defines itself: functions, classes, attributes it assigns."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            names.add(node.attr)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            names.add(node.id)
        elif isinstance(node, ast.arg):
            names.add(node.arg)
    return {n for n in names if n.startswith("_")}


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_no_module_touches_another_modules_private_names(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    own = own_private_names(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            for alias in node.names:
                private = alias.name.startswith("_") and not alias.name.startswith("__")
                assert not private or node.module in (None, "__future__"), (
                    f"{path.relative_to(PACKAGE)}:{node.lineno} imports private {alias.name}")
        elif isinstance(node, ast.Attribute):
            attr = node.attr
            if attr.startswith("_") and not attr.startswith("__") and attr not in own:
                pytest.fail(f"{path.relative_to(PACKAGE)}:{node.lineno} touches .{attr}, "
                            f"a private name of another module")


def test_the_import_graph_has_no_cycles():
    graph: dict[str, set[str]] = {}
    for path in modules():
        rel = path.relative_to(PACKAGE.parent).with_suffix("")
        name = ".".join(rel.parts[:-1] if rel.name == "__init__" else rel.parts)
        graph[name] = {n for n, _ in imports(path) if n.startswith("lecture_lib.")}
    known = set(graph)

    def resolve(name: str) -> str | None:
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name or None

    edges = {m: {r for n in deps if (r := resolve(n)) and r != m} for m, deps in graph.items()}
    # a package's __init__ re-exporting its own submodules is not a cycle
    edges = {m: {d for d in deps if not d.startswith(m + ".")} for m, deps in edges.items()}
    state: dict[str, int] = {}

    def visit(m: str, trail: list[str]) -> None:
        state[m] = 1
        for d in edges[m]:
            if state.get(d) == 1:
                pytest.fail("import cycle: " + " -> ".join([*trail, m, d]))
            if d not in state:
                visit(d, [*trail, m])
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m, [])

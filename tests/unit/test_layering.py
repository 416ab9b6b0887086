"""The house stays layered: analysis/ never imports claims/ or reproduce/, claims/ never
imports reproduce/, and no package has an import cycle between its modules."""
from __future__ import annotations

import ast
import importlib
import pkgutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LAYERS = {"analysis": ("claims", "reproduce"), "claims": ("reproduce",)}


def _modules(package: str) -> list[str]:
    pkg = importlib.import_module(package)
    return [package] + [m.name for m in pkgutil.walk_packages(pkg.__path__, prefix=f"{package}.")]


def _source(module: str) -> Path:
    path = ROOT.joinpath(*module.split("."))
    return path / "__init__.py" if path.is_dir() else path.with_suffix(".py")


def _imports(module: str) -> set[str]:
    return _named_by(_source(module).read_text())


def _named_by(source: str) -> set[str]:
    """Every module named by an import statement anywhere in `source` (function-level too)."""
    tree = ast.parse(source)
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
    return out


@pytest.mark.parametrize("package", sorted(LAYERS))
def test_no_module_imports_a_higher_layer(package):
    bad = {m: sorted(i for i in _imports(m) if i.split(".")[0] in LAYERS[package])
           for m in _modules(package)}
    assert {m: v for m, v in bad.items() if v} == {}


def _graph(package: str) -> dict[str, set[str]]:
    mods = set(_modules(package))
    return {m: {i for i in _imports(m) if i in mods and i != m and not m.startswith(i + ".")}
            - {m} for m in mods}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


@pytest.mark.parametrize("package", ["analysis", "claims", "reproduce"])
def test_no_circular_imports(package):
    """A package's __init__ importing its own submodules is the re-export, not a cycle;
    any other loop among modules is."""
    assert _cycle(_graph(package)) is None


def test_the_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def test_the_import_reader_sees_a_function_level_import():
    names = _named_by("def f():\n    from reproduce._progress import progress\n    import claims\n")
    assert {"reproduce._progress", "reproduce._progress.progress", "claims"} <= names

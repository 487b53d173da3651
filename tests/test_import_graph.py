"""The import graph of src/kindsl has no cycles.

An edge A -> B: module A imports a name defined in module B, at the top or inside a
function (a lazy import that only dodges a cycle is still one). `from X import name`
goes to the module that defines `name`: through a package's `__init__` (or any
module) that imports it from elsewhere, to where it is defined; to X.name where that
is a submodule. So a package's `__init__` that re-exports its submodules' names is not
an edge back from them.
"""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

from kindsl.scc import strongly_connected

SRC = Path(__file__).resolve().parents[1] / "src"
ROOT = "kindsl"


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted((SRC / ROOT).rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _is_package(mod: str) -> bool:
    return MODULES[mod].name == "__init__.py"


@cache
def _tree(mod: str) -> ast.Module:
    return ast.parse(MODULES[mod].read_text(), str(MODULES[mod]))


def _absolute(mod: str, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = mod.split(".") if _is_package(mod) else mod.split(".")[:-1]
    base = base[:len(base) - node.level + 1]
    return ".".join([*base, *([node.module] if node.module else [])])


@cache
def _imported_names(mod: str) -> dict[str, tuple[str, str]]:
    """The names mod binds by `from X import name [as alias]`: alias -> (X, name)."""
    out = {}
    for node in ast.walk(_tree(mod)):
        if isinstance(node, ast.ImportFrom):
            src = _absolute(mod, node)
            for a in node.names:
                out[a.asname or a.name] = (src, a.name)
    return out


@cache
def _defining(mod: str, name: str) -> str:
    """The module that defines `name` as mod exports it."""
    if f"{mod}.{name}" in MODULES:
        return f"{mod}.{name}"
    src = _imported_names(mod).get(name)
    if src is not None and src[0] in MODULES:
        return _defining(*src)
    return mod


def _edges(mod: str) -> set[str]:
    out = set()
    for node in ast.walk(_tree(mod)):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name in MODULES}
        elif isinstance(node, ast.ImportFrom):
            src = _absolute(mod, node)
            if src in MODULES:
                out |= {_defining(src, a.name) for a in node.names}
    out.discard(mod)
    return out


def import_graph() -> dict[str, set[str]]:
    return {mod: _edges(mod) for mod in MODULES}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle through each strongly connected component of more than one module."""
    ordered = {v: sorted(ws) for v, ws in graph.items()}
    return [_cycle_in(graph, set(comp)) for comp in strongly_connected(sorted(graph), ordered)
            if len(comp) > 1]


def _cycle_in(graph: dict[str, set[str]], comp: set[str]) -> list[str]:
    """A path start -> ... -> start inside the component, by breadth-first search."""
    start = min(comp)
    prev: dict[str, str] = {}
    todo = [start]
    while todo:
        v = todo.pop(0)
        for w in sorted(graph[v] & comp):
            if w == start:
                path = [v]
                while path[-1] != start:
                    path.append(prev[path[-1]])
                return [*reversed(path), start]
            if w not in prev:
                prev[w] = v
                todo.append(w)
    raise AssertionError(f"no cycle in {comp}")


def test_no_import_cycles() -> None:
    found = cycles(import_graph())
    assert not found, "import cycles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_the_graph_sees_lazy_and_reexported_imports() -> None:
    """The edges the rules above promise, on modules whose imports say so."""
    graph = import_graph()
    # from kindsl.ir import Graph: the module that defines Graph, not the package
    assert "kindsl.ir.graph" in graph["kindsl.codegen.functions"]
    assert "kindsl.ir" not in graph["kindsl.codegen.functions"]
    # from kindsl.codegen import vec: the submodule
    assert "kindsl.codegen.vec" in graph["kindsl.codegen.joints"]
    # a lazy import inside a function counts (kindsl/__init__.py's Request)
    assert "kindsl.codegen.functions" in graph["kindsl"]


def test_cycles_finds_a_cycle() -> None:
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(graph) == [["a", "b", "c", "a"]]

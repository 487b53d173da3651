"""Layers: the leaf modules that break two import cycles (the version, LoadOptions),
and an IR that imports neither the model nor the backends.

kindsl/__init__.py imports kindsl.loader, which imports the readers; a module inside
the package that took a name from `kindsl` itself (the version) or a reader that took
LoadOptions from kindsl.loader would import a module that imports it.
"""

from __future__ import annotations

import ast
import tomllib
from pathlib import Path

import kindsl
from kindsl import _version, loader, options

SRC = Path(kindsl.__file__).parent


def _imports(path: Path) -> list[tuple[str, str]]:
    """(module, name) of each `from module import name` in a source file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return [(node.module or "", a.name) for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) for a in node.names]


def test_no_module_takes_a_name_from_the_package_itself() -> None:
    found = []
    for path in SRC.rglob("*.py"):
        if path == SRC / "__init__.py":
            continue
        for module, name in _imports(path):
            # `from kindsl import cache` takes a submodule, not a name __init__ defines
            if module == "kindsl" and not (SRC / f"{name}.py").exists() \
                    and not (SRC / name).is_dir():
                found.append(f"{path.relative_to(SRC)}: from kindsl import {name}")
    assert found == []


def test_no_reader_imports_the_loader() -> None:
    found = [f"{path.relative_to(SRC)}: from {module} import {name}"
             for folder in ("dsl", "io") for path in (SRC / folder).rglob("*.py")
             for module, name in _imports(path) if module == "kindsl.loader"]
    assert found == []


def test_one_home_each() -> None:
    assert kindsl.__version__ is _version.__version__
    assert kindsl.LoadOptions is loader.LoadOptions is options.LoadOptions
    project = tomllib.loads((SRC.parents[1] / "pyproject.toml").read_text())
    assert "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {
        "attr": "kindsl._version.__version__"}


def test_the_ir_knows_no_model_no_backend_and_no_keywords() -> None:
    """kindsl.ir takes what it needs of a robot as plain data (link_pairs' names), and
    the targets' keywords from the backends as reserved names (kindsl.names)."""
    found = [f"{path.relative_to(SRC)}: from {module} import {name}"
             for path in (SRC / "ir").rglob("*.py") for module, name in _imports(path)
             if module.startswith(("kindsl.model", "kindsl.backends", "kindsl.codegen",
                                   "kindsl.names"))]
    assert found == []
    for path in (SRC / "ir").rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "constexpr" not in text and "endfunction" not in text, path

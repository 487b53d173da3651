"""src/kindsl/README.md says which module owns which idea: every module it names
exists, and every name it gives a module in parentheses is defined (or bound) there."""

from __future__ import annotations

import ast
import re
from pathlib import Path

PKG = Path(__file__).resolve().parent.parent / "src" / "kindsl"
TEXT = (PKG / "README.md").read_text()


def _bound(path: Path) -> set[str]:
    """Top-level names of a module, and the names defined in its classes."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.FunctionDef | ast.ClassDef):
            out.add(node.name)
        elif isinstance(node, ast.Assign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            out |= {t.id for t in targets if isinstance(t, ast.Name)}
        elif isinstance(node, ast.ImportFrom):
            out |= {a.asname or a.name for a in node.names}
    return out


def test_every_module_named_exists() -> None:
    paths = set(re.findall(r"`([\w/]+\.py)`", TEXT))
    assert len(paths) > 30
    missing = [p for p in sorted(paths) if not (PKG / p).is_file()]
    assert not missing


def test_every_name_given_a_module_is_there() -> None:
    wrong = []
    for path, names in re.findall(r"`([\w/]+\.py)` \(([^)]*)\)", TEXT):
        bound = _bound(PKG / path)
        wrong += [f"{path}: {n}" for n in re.findall(r"`(\w+)`", names) if n not in bound]
    assert not wrong


def test_the_readme_is_linked() -> None:
    assert "src/kindsl/README.md" in (PKG.parent.parent / "README.md").read_text()

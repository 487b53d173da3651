"""No function over 80 lines in the scheduler, the backends, kindsl.compile and the
benchmark driver (each was split into named steps)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import kindsl

SRC = Path(kindsl.__file__).parent
MODULES = sorted([SRC / "ir" / "schedule.py", SRC / "compiled.py", SRC / "bench" / "driver.py",
                  *(SRC / "backends").rglob("*.py")])


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(SRC)))
def test_no_function_over_80_lines(path: Path) -> None:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    long = [f"{node.name}: {node.end_lineno - node.lineno + 1} lines" for node in ast.walk(tree)
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
            and node.end_lineno is not None and node.end_lineno - node.lineno + 1 > 80]
    assert long == []

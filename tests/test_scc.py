"""kindsl.scc: Tarjan's strongly connected components, one implementation for the
scheduler's unit graph (ir/schedule.py) and the import-cycle test."""

from __future__ import annotations

from pathlib import Path

from kindsl.ir.schedule import _cyclic
from kindsl.scc import strongly_connected

ROOT = Path(__file__).resolve().parent.parent


def test_components_in_closing_order() -> None:
    succ = {"a": ["b"], "b": ["c"], "c": ["a", "d"], "e": ["a"]}
    assert strongly_connected("abcde", succ) == [["d"], ["c", "b", "a"], ["e"]]


def test_a_long_chain_needs_no_recursion() -> None:
    n = 20000  # far past Python's recursion limit
    succ = {k: [k + 1] for k in range(n - 1)}
    succ[n - 1] = [0]
    assert [len(c) for c in strongly_connected(range(n), succ)] == [n]


def test_the_scheduler_finds_cycles_and_loops() -> None:
    assert _cyclic([1, 2, 3, 4, 5], {1: {2}, 2: {1}, 3: {3}, 4: {5}}) == {1, 2, 3}


def test_written_once() -> None:
    """Tarjan's low links appear in kindsl/scc.py alone (they were in two places)."""
    marker = "low" + "["  # not this file's text
    homes = [str(p.relative_to(ROOT)) for d in ("src", "tests") for p in (ROOT / d).rglob("*.py")
             if marker in p.read_text()]
    assert homes == ["src/kindsl/scc.py"]

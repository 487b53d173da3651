"""The Python benchmark (kindsl.bench.python_bench) on a small floating robot, few states:
every function, the derivatives included, equals Pinocchio's before it is timed, and the
table has a row for each. No timing thresholds."""

from __future__ import annotations

from pathlib import Path

from kindsl.bench import python_bench
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.model.random_tree import random_tree


def test_every_function_is_checked_and_timed(tmp_path: Path) -> None:
    model = tmp_path / "floater.kindsl"
    model.write_text(to_kindsl(random_tree(4, seed=3, floating=True, prismatic=0.3,
                                           user_frames=0, name="floater")))
    rows = python_bench.run([str(model)], 12, 2, tmp_path / "cache", lambda _m: None)
    assert [r.algorithm for r in rows] == list(python_bench.ALGORITHMS)
    assert "inverse_dynamics_derivatives" in python_bench.ALGORITHMS
    for r in rows:
        assert r.times["pinocchio"]["N"] > 0 and r.times["kindsl-1thread-out"]["N"] > 0
    table = python_bench.markdown(rows, 12, 2)
    assert "| floater | 4 | forward_dynamics_derivatives |" in table

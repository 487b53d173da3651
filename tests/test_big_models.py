"""Models of a thousand links and more: every pass over them is iterative, not recursive."""

from __future__ import annotations

from pathlib import Path

from kindsl.io.urdf import load_urdf
from kindsl.io.urdf_export import to_urdf
from kindsl.loader import LoadOptions
from kindsl.model.random_tree import random_tree


def test_a_chain_deeper_than_the_recursion_limit_exports_to_urdf(tmp_path: Path) -> None:
    chain = random_tree(1200, seed=1, branching=0.0, user_frames=2)
    text, _ = to_urdf(chain)  # was a RecursionError: one call per link
    path = tmp_path / "chain.urdf"
    path.write_text(text)
    robot, diags = load_urdf(path, LoadOptions())
    assert robot is not None, diags
    assert [j.name for j in robot.joints] == [j.name for j in chain.joints]

"""Mutated real URDFs never crash the importer: a model or located diagnostics."""

from __future__ import annotations

import random
import re
from pathlib import Path

import pytest

from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from urdf_helpers import erd

SOURCE = erd("panda_description/urdf/panda.urdf").read_text()
ATTR = re.compile(r'(\w+)="([^"]*)"')
GARBAGE = ["", "nan", "1 2", "x", "-1", "1e999", "0 0 0 0", "panda_link0", "fixed", "floating",
           "planar", "&amp;", "0"]


def mutate(text: str, rng: random.Random) -> str:
    what = rng.randrange(4)
    if what == 0:  # truncate
        return text[: rng.randrange(len(text))]
    attrs = list(ATTR.finditer(text))
    m = attrs[rng.randrange(len(attrs))]
    if what == 1:  # change an attribute's value
        return text[: m.start(2)] + rng.choice(GARBAGE) + text[m.end(2):]
    if what == 2:  # drop an attribute
        return text[: m.start()] + text[m.end():]
    lines = text.splitlines(keepends=True)  # drop a line (often an element)
    del lines[rng.randrange(len(lines))]
    return "".join(lines)


@pytest.mark.parametrize("seed", range(60))
def test_mutations_give_diagnostics_not_tracebacks(seed: int, tmp_path: Path) -> None:
    rng = random.Random(seed)
    text = SOURCE
    for _ in range(1 + seed % 3):
        text = mutate(text, rng)
    path = tmp_path / "m.urdf"
    path.write_text(text)
    robot, diags = load_urdf(path, LoadOptions())
    if robot is None:
        assert any(d.is_error and d.loc.file == str(path) for d in diags)
    for d in diags:
        assert d.loc.line >= 0 and d.message

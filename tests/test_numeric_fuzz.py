"""Seeded fuzz of the numbers of real models (URDF attributes, KinDSL values) with hostile
values (1e308, 1e-308, -0, huge exponents, nan, inf, long digit strings): `kindsl check`
exits 0, or 1 with a located error; never a traceback, never a NumPy RuntimeWarning, and a
model it accepts has a finite joint-space inertia matrix."""

from __future__ import annotations

import random
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from kindsl.algorithms.reference import evaluate
from kindsl.algorithms.state import coordinate_names
from kindsl.cli import main
from kindsl.loader import LoadOptions, load_with_diagnostics
from urdf_helpers import erd

ROOT = Path(__file__).resolve().parents[1]
URDFS = [erd("panda_description/urdf/panda.urdf"), ROOT / "tests/data/urdf/axes.urdf",
         ROOT / "examples/ur5/ur5.urdf"]
KINDSLS = [ROOT / "examples/ur5/ur5.kindsl", ROOT / "examples/fancy/fancy.kindsl",
           ROOT / "examples/hyq/test_hyq.kindsl"]
TEXTS = {p: p.read_text() for p in URDFS + KINDSLS}
# panda's mimic joint, with its numbers spelled out so that they are mutated too
TEXTS[URDFS[0]] = TEXTS[URDFS[0]].replace("<mimic joint=", '<mimic multiplier="1" offset="0" '
                                                            "joint=")
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
# A URDF number sits in an attribute value: only those are mutated there.
ATTR_VALUE = re.compile(r'="([^"]*)"')
HOSTILE = ["1e308", "-1e308", "1.7976931348623157e308", "1e-308", "-1e-308", "5e-324", "-0",
           "-0.0", "0", "1e999", "-1e999", "1e-999", "1e154", "1e155", "1e100", "1.1e100",
           "1e+0000000000000000000000000000000001", "nan", "inf", "-inf", "NaN", "1" * 400,
           "0." + "0" * 400 + "1", "9" * 5000, "1e" + "9" * 50, "1e-" + "9" * 50, "1e",
           "--1", "1.2.3", "0x10", "1_0"]
LOCATED = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): error: ", re.MULTILINE)


def _numbers(path: Path, text: str) -> list[tuple[int, int]]:
    """(start, end) of every number the mutation may replace."""
    if path.suffix == ".kindsl":
        return [m.span() for m in NUMBER.finditer(text)]
    return [(v.start(1) + n.start(), v.start(1) + n.end())
            for v in ATTR_VALUE.finditer(text) for n in NUMBER.finditer(v.group(1))]


def mutate(path: Path, rng: random.Random) -> str:
    text = TEXTS[path]
    for _ in range(rng.randint(1, 3)):
        spans = _numbers(path, text)
        start, end = spans[rng.randrange(len(spans))]
        value = rng.choice(HOSTILE)
        if rng.random() < 0.3:  # a sign or a scale in front of the value
            value = rng.choice(["-", "+", "2e300*", "1e-300*"]) + value
        text = text[:start] + value + text[end:]
    return text


def _check_case(path: Path, seed: int, tmp_path: Path,
                capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / path.name
    target.write_text(mutate(path, random.Random(seed)))
    mimic = seed % 2 == 1  # URDF: panda's mimic joint coupled, its multiplier in M
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning (overflow, invalid) fails
        rc = main(["check", *(["--mimic"] if mimic else []), str(target)])
        err = capsys.readouterr().err
        assert rc in (0, 1) and "Traceback" not in err, err
        if rc == 1:
            located = [m for m in LOCATED.finditer(err) if m["file"] == str(target)]
            assert located and all(int(m["line"]) >= 1 and int(m["col"]) >= 1
                                   for m in located), err
            return
        robot, _ = load_with_diagnostics(target, LoadOptions(mimic=mimic))
        assert robot is not None
        m = evaluate(robot, "jsim", {"q": [0.0] * len(coordinate_names(robot))})["M"]
    assert np.isfinite(np.array(m, dtype=float)).all(), m


@pytest.mark.parametrize("seed", range(60))
def test_urdf_numbers(seed: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _check_case(URDFS[seed % len(URDFS)], seed, tmp_path, capsys)


@pytest.mark.parametrize("seed", range(60))
def test_kindsl_numbers(seed: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _check_case(KINDSLS[seed % len(KINDSLS)], seed, tmp_path, capsys)

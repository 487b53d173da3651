"""Seeded fuzz of KinDSL values: random expression trees, long flat chains and deep
nestings, in value, parameter-default and constant positions, run through `kindsl
check`. Exit 0 (and the printed model reads back the same), or exit 1 with located
diagnostics; never an exception."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from kindsl.cli import main
from kindsl.dsl.load import load_kindsl, parse_kindsl
from kindsl.dsl.source import SourceText
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.loader import LoadOptions

TEMPLATE = """Robot R {{
RobotBase b {{ children {{ l via j }} }}
link l {{ id = 1 inertia_params {{ mass = x[0.5] * ({mass}) CoM = ({com}, 0.0, 0.0)
  Ix = {ix} Iy = <c={const}> Iz = 1.0 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 }} children {{}} }}
r_joint j {{ ref_frame {{ translation = (d[{default}], 0.0, 0.0)
  rotation = ({angle}, 0.0, 0.0) }} }}
}}
"""
SLOTS = ("mass", "com", "ix", "const", "default", "angle")
CONSTANT_SLOTS = ("const", "default")  # a number only: a parameter there is an error
NUMBERS = ["1", "0.5", ".5", "2.", "1e-3", "0.0", "PI", "pi", "<k=0.25>", "<k>"] * 3
HOSTILE = ["0", "1e999", "1" * 400, "-0.0"]
PARAMS = ["x", "d", "y[2.0]", "x[0.5]"] * 2
OPS = [" + ", " - ", " * ", " / ", " "]


def _combine(children: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
    return st.one_of(
        st.tuples(children, st.sampled_from(OPS), children).map("".join),
        children.map(lambda e: f"({e})"), children.map(lambda e: f"-({e})"),
        st.tuples(st.sampled_from(["sin", "cos"]), children).map(lambda t: f"{t[0]}({t[1]})"))


def trees(leaves: list[str]) -> st.SearchStrategy[str]:
    return st.recursive(st.sampled_from(leaves), _combine, max_leaves=12)


@st.composite
def stress(draw: st.DrawFn, leaves: list[str]) -> str:
    """A long flat chain (up to too long to parse) or a deep nesting (up to too deep)."""
    if draw(st.booleans()):
        n = draw(st.sampled_from([2, 10, 40, 700, 30000]))
        terms = draw(st.lists(st.sampled_from(leaves), min_size=1, max_size=8))
        terms += [p for p in PARAMS[:1] if p in leaves]  # numbers alone fold to one float
        ops = draw(st.lists(st.sampled_from(OPS[:4]), min_size=1, max_size=4))
        return terms[0] + "".join(ops[i % len(ops)] + terms[i % len(terms)]
                                  for i in range(1, n))
    d = draw(st.sampled_from([5, 20, 30, 400]))
    opener, closer = draw(st.sampled_from([("(", ")"), ("-(", ")"), ("sin(", ")"),
                                           ("(1.0 + ", ")"), ("(2.0 * ", ")"), ("<q=", ">"),
                                           ("p[", "]")]))
    return opener * d + draw(trees(leaves)) + closer * d


@st.composite
def slot_values(draw: st.DrawFn) -> dict[str, str]:
    """Every slot a small tree, one of them stressed; hostile leaves now and then."""
    hard = draw(st.sampled_from(SLOTS))
    out = {}
    for slot in SLOTS:
        leaves = NUMBERS + (HOSTILE if draw(st.integers(0, 9)) == 0 else [])
        leaves += PARAMS if slot not in CONSTANT_SLOTS or draw(st.integers(0, 9)) == 0 else []
        out[slot] = draw(stress(leaves) if slot == hard else trees(leaves))
    return out


@settings(max_examples=60, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(values=slot_values(), allow=st.sampled_from([True, True, False]))
def test_random_values_check_or_give_located_errors(
        values: dict[str, str], allow: bool, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "fuzz.kindsl"
    path.write_text(TEMPLATE.format(**values))
    flags = ["--allow-nonphysical"] if allow else []
    rc = main(["check", *flags, str(path)])
    err = capsys.readouterr().err
    assert rc in (0, 1), err
    heads = [line for line in err.splitlines() if line.startswith(str(path))]
    assert (rc == 1) == any(": error: " in h for h in heads), err
    for h in heads:
        assert re.match(rf"{re.escape(str(path))}:\d+:\d+: (error|warning|note): ", h), h
    robot, diags = load_kindsl(path, LoadOptions(allow_nonphysical=allow))
    codes = sorted({d.code for d in diags if d.is_error})
    event(f"exit {rc} " + " ".join(codes))
    if rc == 0:
        assert robot is not None
        again, more = parse_kindsl(SourceText("again", to_kindsl(robot)),
                                   LoadOptions(allow_nonphysical=allow))
        assert again is not None, more
        # A parameter that folds away (x[0.5] * 0.0) is declared but in no value, so
        # not printed; one in a value must print, or reading back fails above.
        assert set(again.params) <= set(robot.params)
        assert dataclasses.replace(again, source="", params=()) == dataclasses.replace(
            robot, source="", params=())

"""Numbers too large to be physical (masses, lengths, moments and their products beyond
LARGEST_PHYSICAL) are located errors in KinDSL and URDF alike: never a LinAlgError,
never an overflowed tolerance that lets an impossible inertia pass, never a NumPy
RuntimeWarning; tiny numbers are fine."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from kindsl.cli import main
from kindsl.diagnostics import Diagnostic
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.source import SourceText
from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from urdf_helpers import erd

ROOT = Path(__file__).resolve().parents[1]

KINDSL = """Robot r {{
RobotBase base {{
    children {{ l1 via j1 }}
}}
link l1 {{
    id = 1
    inertia_properties {{ mass = {m} CoM = ({c}, 0.0, 0.0) Ix = {i} Iy = 1.0 Iz = 1.0
                         Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 }}
    children {{ }}
    frames {{ tip {{ translation = ({f}, 0.0, 0.0) rotation = (0.0, 0.0, 0.0) }} }}
}}
r_joint j1 {{
    ref_frame {{ translation = ({t}, 0.0, 0.0) rotation = (0.0, 0.0, 0.0) }}
}}
}}
"""
GOOD = {"m": "1.0", "c": "0.0", "i": "1.0", "f": "0.0", "t": "0.0"}

URDF = """<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="{c} 0 0"/><mass value="{m}"/>
    <inertia ixx="{i}" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="{t} 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""


def kindsl_diags(**values: str) -> tuple[object, list[Diagnostic], str]:
    text = KINDSL.format(**{**GOOD, **values})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning fails the test
        robot, diags = parse_kindsl(SourceText("t.kindsl", text), LoadOptions())
    return robot, diags, text


def urdf_diags(tmp_path: Path, **values: str) -> tuple[object, list[Diagnostic], str]:
    text = URDF.format(**{**GOOD, **values})
    (tmp_path / "r.urdf").write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot, diags = load_urdf(tmp_path / "r.urdf", LoadOptions())
    return robot, diags, text


def line_col(text: str, needle: str) -> tuple[int, int]:
    at = text.index(needle)
    return text.count("\n", 0, at) + 1, at - text.rfind("\n", 0, at)


BLOCK = "inertia_properties {"  # an inertia error is located at its block


# 1e154: |c|^2 m = 1e308 made eigvalsh raise LinAlgError; from 1e155 on, |c|^2 overflowed
# to inf, so did the tolerance, and the impossible inertia passed.
@pytest.mark.parametrize(("values", "what", "needle"), [
    ({"c": "1e154"}, "the CoM reaches 1e+154 m", BLOCK),
    ({"c": "1e155"}, "the CoM reaches 1e+155 m", BLOCK),
    ({"c": "1e300"}, "the CoM reaches 1e+300 m", BLOCK),
    ({"c": "1e60", "m": "1e60", "i": "1e200"}, "reaches 1e+200 kg m^2", BLOCK),
    ({"c": "1e60", "m": "1e60", "i": "1"}, "m |c|^2 reaches 1e+180 kg m^2", BLOCK),
    ({"m": "1e300"}, "the mass reaches 1e+300 kg", BLOCK),
    ({"m": "m1[1e200]"}, "the mass reaches 1e+200 kg", BLOCK),
    ({"t": "1e200"}, "the translation reaches 1e+200 m", "ref_frame {"),
    ({"f": "1e101"}, "the translation reaches 1e+101 m", "tip {"),
])
def test_kindsl_too_large(values: dict[str, str], what: str, needle: str) -> None:
    robot, diags, text = kindsl_diags(**values)
    assert robot is None
    [d] = [d for d in diags if d.is_error]
    assert d.code == "too-large" and "too large to be physical" in d.message, d
    assert what in d.message and (d.loc.line, d.loc.col) == line_col(text, needle)


@pytest.mark.parametrize("values", [
    {"c": "1e-308", "m": "1e-308", "i": "1e-308"}, {"c": "5e-324", "t": "-1e-308"},
    {"m": "1e100", "i": "1.5", "t": "1e100", "f": "-1e100"},
])
def test_kindsl_tiny_and_large_but_possible(values: dict[str, str]) -> None:
    robot, diags, _ = kindsl_diags(**values)
    assert robot is not None, diags


@pytest.mark.parametrize(("values", "what", "needle"), [
    ({"i": "1e308"}, "a moment about the CoM reaches 1e+308 kg m^2", "<inertia "),
    ({"m": "1e308"}, "the mass reaches 1e+308 kg", "<inertia "),
    ({"c": "1e200"}, "origin of this <inertial> is too large to be physical: xyz reaches "
                     "1e+200 m", '<origin xyz="1e200'),
    ({"c": "1e60", "m": "1e60"}, "reaches 1e+180 kg m^2", "<inertial>"),
    ({"t": "1e308"}, "origin of joint 'j1' is too large to be physical", '<origin xyz="1e308'),
])
def test_urdf_too_large(tmp_path: Path, values: dict[str, str], what: str,
                        needle: str) -> None:
    robot, diags, text = urdf_diags(tmp_path, **values)
    assert robot is None
    [d] = [d for d in diags if d.is_error]
    assert d.code == "too-large" and what in d.message, d
    assert (d.loc.line, d.loc.col) == line_col(text, needle)


def test_urdf_tiny_values(tmp_path: Path) -> None:
    robot, diags, _ = urdf_diags(tmp_path, c="1e-308", m="1e-308", i="1e-308", t="5e-324")
    assert robot is not None, diags


def test_cli_check_exits_1_located(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "big.kindsl"
    path.write_text(KINDSL.format(**{**GOOD, "c": "1e154"}))
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert f"{path}:7:5: error: the inertia of 'l1' is too large to be physical" in err
    assert "Traceback" not in err


def test_mimic_multiplier_and_offset(tmp_path: Path) -> None:
    # panda with --mimic and a multiplier of 1e308: M held inf, exit 0, a RuntimeWarning
    text = erd("panda_description/urdf/panda.urdf").read_text()
    (tmp_path / "p.urdf").write_text(text.replace("<mimic joint=",
                                                  '<mimic multiplier="1e308" joint='))
    robot, diags = load_urdf(tmp_path / "p.urdf", LoadOptions(mimic=True))
    assert robot is None
    [d] = [d for d in diags if d.is_error]
    assert d.code == "too-large" and "the multiplier reaches 1e+308 (at most" in d.message
    assert (d.loc.line, d.loc.col) == line_col(text, "<mimic ")
    ur5 = (ROOT / "examples/ur5/ur5.kindsl").read_text()
    text = ur5.replace("r_joint elbow {", "r_joint elbow { mimic { joint = shoulder_lift "
                                          "offset = -1e200 }", 1)
    robot, diags = parse_kindsl(SourceText("t.kindsl", text), LoadOptions())
    assert robot is None
    [d] = [d for d in diags if d.is_error]
    assert d.code == "too-large" and "the offset reaches 1e+200 m or rad" in d.message
    assert (d.loc.line, d.loc.col) == line_col(text, "mimic {")

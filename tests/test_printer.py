"""io.kindsl_printer: canonical text that reads back as the same model."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import kindsl
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.source import SourceText
from kindsl.io.kindsl_printer import format_float, to_kindsl
from kindsl.loader import LoadOptions
from kindsl.model import Inertia, Joint, JointKind, Limits, Link, Param, Pose, Robot, expr
from kindsl.model.expr import Value
from kindsl.model.robot import Frame, Mimic

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
ALLOW = LoadOptions(allow_nonphysical=True)


def reparse(text: str) -> Robot:
    robot, diags = parse_kindsl(SourceText("printed.kindsl", text), ALLOW)
    assert robot is not None, "\n".join(f"{d.loc}: {d.message}" for d in diags) + "\n" + text
    assert not [d for d in diags if d.is_error]
    return robot


def same(a: Robot, b: Robot) -> bool:
    return dataclasses.replace(a, source="") == dataclasses.replace(b, source="")


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*/*.kindsl")), ids=lambda p: p.parent.name)
def test_round_trip_of_every_example(path: Path) -> None:
    robot = kindsl.load(path, ALLOW)
    text = to_kindsl(robot)
    again = reparse(text)
    assert same(robot, again)
    assert to_kindsl(again) == text  # canonical: a fixed point


def test_round_trip_of_urdf_import() -> None:
    robot = kindsl.load(EXAMPLES / "ur5/ur5.urdf")
    assert same(robot, reparse(to_kindsl(robot)))


def test_printed_text_reads_well() -> None:
    text = to_kindsl(kindsl.load(EXAMPLES / "fancy/fancy.kindsl"))
    assert "mass = m1[1.0]" in text and "translation = (ll[1.0], 0.0, 0.0)" in text
    assert "rotation = (-PI/2.0, 0.0, 0.0)" in text
    assert text.index("link link1") < text.index("link link2") < text.index("r_joint jA")


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_every_float_reads_back_exactly(x: float) -> None:
    v = reparse_value(format_float(x))
    assert v == x and math.copysign(1.0, v) == math.copysign(1.0, x)


def reparse_value(text: str) -> Value:
    # in an angle, which takes any finite float (a mass is at most LARGEST_PHYSICAL)
    robot = reparse(_one_link_robot("mass = 1.0").replace("rotation = (0.0,",
                                                          f"rotation = ({text},"))
    return robot.joints[0].placement.angles[0]


def _one_link_robot(mass_line: str) -> str:
    return ("Robot r { RobotBase b { children { l via j } }\n"
            f"link l {{ id = 1 inertia_params {{ {mass_line} CoM = (0.0, 0.0, 0.0) "
            "Ix = 0.0 Iy = 0.0 Iz = 0.0 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 } }\n"
            "r_joint j { ref_frame { translation = (0.0, 0.0, 0.0) rotation = (0.0, 0.0, 0.0) } }"
            "\n}")


def test_pi_multiples() -> None:
    assert format_float(math.pi / 2) == "PI/2.0"
    assert format_float(-math.pi / 2) == "-PI/2.0"
    assert format_float(math.pi) == "PI"
    assert format_float(2 * math.pi / 3) == "2.0 * PI/3.0"
    assert format_float(1.0) == "1.0" and format_float(1e-5) == "1e-05"


# -- expressions of parameters ------------------------------------------------------------
NAMES = st.sampled_from(["a", "b", "len_1"])
LEAF = st.one_of(st.floats(-10, 10, allow_nan=False).map(float), NAMES.map(expr.param))


def _combine(children: st.SearchStrategy[Value]) -> st.SearchStrategy[Value]:
    return st.one_of(
        st.tuples(children, children).map(lambda t: expr.add(*t)),
        st.tuples(children, children).map(lambda t: expr.add(t[0], expr.neg(t[1]))),
        st.tuples(children, children).map(lambda t: expr.mul(*t)),
        st.tuples(children, NAMES.map(expr.param)).map(lambda t: expr.div(*t)),
        children.map(expr.neg), children.map(expr.sin), children.map(expr.cos))


EXPRS = st.recursive(LEAF, _combine, max_leaves=8)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(EXPRS)
def test_expressions_read_back_identically(v: Value) -> None:
    robot = _robot_with_mass(v)
    again = reparse(to_kindsl(robot))
    assert again.links[1].inertia.mass == v


def _robot_with_mass(v: Value) -> Robot:
    params = tuple(Param(n, 1.5) for n in sorted(expr.free_params(v)))
    base = Link("b", 0)
    link = Link("l", 1, Inertia(v, (0.0, 0.0, 0.0), ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0),
                                                      (0.0, 0.0, 1.0))), "j")
    return Robot.build("r", base, [link], [Joint("j", JointKind.REVOLUTE, "b", "l")],
                       params=params)


# -- robots built in code -----------------------------------------------------------------
def _hand_robot() -> Robot:
    inertia = Inertia(2.0, (0.1, 0.0, 0.2), ((0.3, -0.01, 0.0), (-0.01, 0.4, 0.02),
                                             (0.0, 0.02, 0.5)))
    base = Link("base", 0, inertia, frames=(Frame("cam", "base", Pose((0.1, 0.2, 0.3),
                                                                      (0.0, math.pi, 0.0))),))
    links = [Link("a", 1, inertia, "ja"), Link("b", 2, Inertia(), "jb"),
             Link("c", 3, inertia, "jc")]
    joints = [Joint("ja", JointKind.REVOLUTE, "base", "a", Pose((0.0, 0.0, 0.5)),
                    Limits(-math.pi / 2, math.pi / 2, 3.0, 80.0)),
              Joint("jb", JointKind.PRISMATIC, "a", "b", Pose((0.0, 0.1, 0.0), (0.3, 0.0, 0.0)),
                    Limits(lower=0.0)),
              Joint("jc", JointKind.REVOLUTE, "a", "c", limits=Limits(),
                    mimic=Mimic("ja", -2.0, 0.5))]
    return Robot.build("hand", base, links, joints, floating=True)


def test_limits_mimic_floating_virtual_user_frames() -> None:
    robot = _hand_robot()
    text = to_kindsl(robot)
    assert "RobotBase base floating {" in text
    assert "limits { lower = -PI/2.0 upper = PI/2.0 velocity = 3.0 effort = 80.0 }" in text
    assert "mimic { joint = ja multiplier = -2.0 offset = 0.5 }" in text
    again = reparse(text)
    assert same(robot, again) and again.link("b").is_virtual
    assert again.joint("jc").limits == Limits()


def test_names_that_kindsl_cannot_spell_are_renamed() -> None:
    base = Link("base-link", 0)
    links = [Link("arm.1", 1, Inertia(1.0, (0.0, 0.0, 0.0), ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0),
                                                          (0.0, 0.0, 1.0))), "2nd joint")]
    robot = Robot.build("my robot", base, links,
                        [Joint("2nd joint", JointKind.REVOLUTE, "base-link", "arm.1")])
    text = to_kindsl(robot)
    again = reparse(text)
    assert [lk.name for lk in again.links] == ["base_link", "arm_1"]
    assert again.joints[0].name == "_2nd_joint" and again.name == "my_robot"
    assert "//   link 'arm.1' -> arm_1" in text

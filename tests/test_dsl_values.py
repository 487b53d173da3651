"""Values and lexical details of KinDSL, and the .dtdsl pair forms."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from kindsl.dsl.dtdsl import TransformSpec, parse_dtdsl
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.source import SourceText
from kindsl.model import Robot, expr
from kindsl.model.expr import Value

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def robot_with(mass: str = "1.0", tx: str = "0.0", extra: str = "") -> Robot:
    text = ("Robot r { RobotBase b { children { l via j } }\n"
            f"link l {{ id = 1 inertia_params {{ mass = {mass}\n CoM = (0.0, 0.0, 0.0) "
            "Ix = 1.0 Iy = 1.0 Iz = 1.0 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 } }\n"
            f"r_joint j {{ ref_frame {{ translation = ({tx}, 0.0, 0.0) "
            f"rotation = (0.0, 0.0, 0.0) }} {extra} }}\n}}")
    robot, diags = parse_kindsl(SourceText("v.kindsl", text))
    assert robot is not None, [(str(d.loc), d.message) for d in diags]
    return robot


def value(text: str) -> Value:
    return robot_with(tx=text).joints[0].placement.translation[0]


@pytest.mark.parametrize(("text", "expected"), [
    (".5", 0.5), ("-0.000", 0.0), ("3", 3.0), ("1e-3", 1e-3), ("PI", math.pi),
    ("pi/2.0", math.pi / 2), ("-Pi/2.0", -math.pi / 2), ("2.0 * PI", 2 * math.pi),
    ("2.0 PI", 2 * math.pi), ("(1.0 + 2.0) * 3", 9.0), ("1.0 - 2.0 - 3.0", -4.0),
    ("<c=2.5>", 2.5), ("/* a comment */ 4.0 /* another\n over two lines */", 4.0),
])
def test_constant_values(text: str, expected: float) -> None:
    assert value(text) == expected


def test_line_comment_and_tabs() -> None:
    assert robot_with(mass="\t2.0\t// the rest of the line").links[1].inertia.mass == 2.0


def test_parameters_and_constants() -> None:
    r = robot_with(mass="m1[1.5]", tx="2.0 m1")
    assert r.params[0].name == "m1" and r.params[0].default == 1.5
    assert r.links[1].inertia.mass == expr.param("m1")
    assert r.joints[0].placement.translation[0] == expr.mul(2.0, expr.param("m1"))
    r = robot_with(mass="<k=0.5>", tx="<k> * 4.0")
    assert r.params == () and r.joints[0].placement.translation[0] == 2.0


def test_limits_are_carried() -> None:
    r = robot_with(extra="limits { lower = -PI/2 upper = PI/2 velocity = 3.0 effort = 80 }")
    lim = r.joints[0].limits
    assert lim is not None
    assert (lim.lower, lim.upper, lim.velocity, lim.effort) == (-math.pi / 2, math.pi / 2,
                                                                 3.0, 80.0)


def test_param_redeclared_with_another_default() -> None:
    text = ("Robot r { RobotBase b { children { l via j } }\n"
            "link l { id = 1 inertia_params { mass = m[1.0] CoM = (0.0, 0.0, 0.0) "
            "Ix = 1.0 Iy = 1.0 Iz = 1.0 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 } }\n"
            "r_joint j { ref_frame { translation = (m[2.0], 0.0, 0.0) rotation = (0.0, 0.0, 0.0) }}"
            "\n}")
    robot, diags = parse_kindsl(SourceText("v.kindsl", text))
    assert robot is None and [(d.code, d.loc.line, d.loc.col) for d in diags] == [
        ("param-redeclared", 3, 40)]


def test_dtdsl_pair_forms() -> None:
    text = ("Robot R\nFrames { a, b }\nTransforms {\n base=a, target=b\n target=b, base=a\n"
            " left=a, right=b\n a -> b\n b <- a\n b -> a\n}\nJacobians { base=a, target=b }\n")
    spec, diags = parse_dtdsl(SourceText("t.dtdsl", text), None)
    assert spec is not None and spec.frames == ("a", "b")
    assert spec.transforms == (TransformSpec("a", "b"), TransformSpec("b", "a"))
    assert spec.jacobians == (TransformSpec("a", "b"),)
    assert [d.code for d in diags] == ["pair-twice"] * 4  # notes, not errors
    assert not any(d.is_error for d in diags)


def test_dtdsl_bad_keys() -> None:
    spec, diags = parse_dtdsl(SourceText("t.dtdsl", "Robot R Transforms { from=a, to=b }"),
                              None)
    assert spec is None and [(d.code, d.loc.col) for d in diags] == [("bad-pair", 22)]


def test_hya_dtdsl_spec() -> None:
    from kindsl import load
    from kindsl.dsl import load_dtdsl

    robot = load(EXAMPLES / "hya/ct_HyA.kindsl")
    spec, diags = load_dtdsl(EXAMPLES / "hya/ct_HyA.dtdsl", robot)
    assert spec is not None and spec.robot == "ct_HyA"
    assert spec.transforms[0] == TransformSpec("fr_HyABase", "fr_Shoulder_AA")
    assert TransformSpec("fr_ee", "fr_HyABase") in spec.transforms
    assert len(spec.jacobians) == 14
    (w,) = [d for d in diags if d.severity.value == "warning"]
    assert "fr_HyABase__COM" in w.message and (w.loc.line, w.loc.col) == (4, 101)


@pytest.mark.parametrize("text", ["-0.5", "+2", "1e-3", ".5", "1.", "-0.0", "3E+2", "-.25e1"])
def test_plain_numbers_read_as_the_general_rule_reads_them(text: str) -> None:
    # A plain number takes the grammar's one-regex path; in parentheses, the general rule.
    fast, general = value(text), value(f"({text})")
    assert fast == general and math.copysign(1, fast) == math.copysign(1, general)


@pytest.mark.parametrize(("text", "expected"), [
    ("2.0 x", None), ("1.0 /* c */ * 2", 2.0), ("1.0 // c\n + 1", 2.0), ("2 * 3", 6.0),
])
def test_numbers_that_go_on_take_the_general_rule(text: str, expected: float | None) -> None:
    if expected is None:  # `2.0 x` is the older implicit product, x a parameter
        v = robot_with(tx=text.replace("x", "x[3.0]")).joints[0].placement.translation[0]
        assert expr.evaluate(v, {"x": 3.0}) == 6.0
    else:
        assert value(text) == expected


def test_a_signed_number_that_is_not_finite_is_located_after_its_sign() -> None:
    text = ("Robot r { RobotBase b { children { l via j } }\n"
            "link l { id = 1 inertia_params { mass = -1e999 } }\n"
            "r_joint j { ref_frame { translation = (0.0, 0.0, 0.0) "
            "rotation = (0.0, 0.0, 0.0) } }\n}")
    _, diags = parse_kindsl(SourceText("v.kindsl", text))
    d = [d for d in diags if d.code == "not-finite"]
    assert [(x.loc.line, x.loc.col) for x in d] == [(2, text.split("\n")[1].index("1e999") + 1)]

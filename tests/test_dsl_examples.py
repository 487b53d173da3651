"""Every real model in examples/ parses and checks (all but irb4600's real error)."""

from __future__ import annotations

from pathlib import Path

import pytest

import kindsl
from kindsl.dsl import load_dtdsl, load_kindsl
from kindsl.loader import LoadOptions
from kindsl.model import JointKind

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
KINDSL = sorted(EXAMPLES.glob("*/*.kindsl"))
GOOD = [p for p in KINDSL if p.name != "testirb4600.kindsl"]


def test_all_examples_found() -> None:
    assert len(KINDSL) == 6


@pytest.mark.parametrize("path", GOOD, ids=lambda p: p.parent.name)
def test_example_loads_without_errors(path: Path) -> None:
    robot, diags = load_kindsl(path, LoadOptions())
    assert robot is not None, [str(d.loc) + " " + d.message for d in diags]
    assert not [d for d in diags if d.is_error]
    assert robot.dof == len(robot.links) - 1 and robot.dof >= 5


def test_hyq_structure() -> None:
    r = kindsl.load(EXAMPLES / "hyq/test_hyq.kindsl")
    assert r.floating and r.base.name == "trunk" and r.dof == 12
    assert r.parent("LF_lowerleg") == "LF_upperleg"
    assert r.chain("fr_LF_foot") == ("trunk", "LF_hipassembly", "LF_upperleg", "LF_lowerleg")
    assert r.subtree("RH_hipassembly") == ("RH_hipassembly", "RH_upperleg", "RH_lowerleg")
    assert [j.name for j in r.joints][:3] == ["LF_HAA", "LF_HFE", "LF_KFE"]
    assert all(j.kind is JointKind.REVOLUTE for j in r.joints)
    assert r.frame("trunkCOM").pose.translation == (-0.0223, -0.0, 0.0387)


def test_fancy_dialects_agree_but_for_parameters() -> None:
    new = kindsl.load(EXAMPLES / "fancy/fancy.kindsl")
    old = kindsl.load(EXAMPLES / "fancy-rcg05/fancy.kindsl")
    assert [p.name for p in new.params] == ["m1", "ll"]
    assert new.param_defaults() == {"m1": 1.0, "ll": 1.0}
    assert [j.kind for j in new.joints] == [j.kind for j in old.joints]
    assert [j.kind.value[0] for j in new.joints] == list("rprpr")
    for a, b in zip(new.links[2:], old.links[2:], strict=True):
        assert a.inertia == b.inertia
    assert new.joint("jD").placement == old.joint("jD").placement


def test_irb4600_link6_is_the_real_error() -> None:
    robot, diags = load_kindsl(EXAMPLES / "irb4600/testirb4600.kindsl", LoadOptions())
    assert robot is None
    errors = [d for d in diags if d.is_error]
    assert len(errors) == 1
    assert (errors[0].loc.line, errors[0].loc.col) == (124, 2)  # its inertia_params block
    assert "link6" in errors[0].message and "impossible about the link origin" in errors[0].message
    assert "look like moments about the CoM" in errors[0].hint
    robot, diags = load_kindsl(EXAMPLES / "irb4600/testirb4600.kindsl",
                               LoadOptions(allow_nonphysical=True))
    assert robot is not None and not [d for d in diags if d.is_error]


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*/*.dtdsl")), ids=lambda p: p.parent.name)
def test_dtdsl_examples(path: Path) -> None:
    model = next(path.parent.glob("*.kindsl"))
    robot = kindsl.load(model, LoadOptions(allow_nonphysical=True))
    spec, diags = load_dtdsl(path, robot)
    assert spec is not None, [d.message for d in diags]
    assert spec.robot == robot.name and spec.transforms
    for t in (*spec.transforms, *spec.jacobians):
        assert robot.has_frame(t.base) and robot.has_frame(t.target)

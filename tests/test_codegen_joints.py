"""The code generator's joint models (kindsl.codegen.joints): one class per kind, chosen
once per joint, and the only place of codegen that tells the kinds apart."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from kindsl.codegen.functions import build_functions
from kindsl.codegen.joints import KINDS, Prismatic, Revolute
from kindsl.model import JointKind
from kindsl.model.random_tree import random_tree

CODEGEN = Path(__file__).resolve().parents[1] / "src" / "kindsl" / "codegen"


def test_an_unknown_kind_is_refused_not_traced_as_prismatic() -> None:
    """A kind the generator has no model for stops the generation with its name, instead
    of being traced as whatever the else branch did."""
    robot = random_tree(4, seed=3)
    joints = (dataclasses.replace(robot.joints[0], kind="helical"), *robot.joints[1:])
    with pytest.raises(ValueError, match="joint kind 'helical': the code generator has no "
                                         "model for it \\(known: revolute, prismatic\\)"):
        build_functions(dataclasses.replace(robot, joints=joints))


def test_every_kind_of_the_model_has_a_joint_model() -> None:
    assert set(KINDS) == set(JointKind)
    assert isinstance(KINDS[JointKind.REVOLUTE], Revolute)
    assert isinstance(KINDS[JointKind.PRISMATIC], Prismatic)


def test_only_the_joint_models_tell_kinds_apart() -> None:
    """Adding a kind touches kindsl/codegen/joints.py alone: no other module of codegen
    tests a joint's kind or names one (symbolic.py hands it to joint_model)."""
    pattern = re.compile(r"\.kind\s+(is|==|!=|in)\b|JointKind\.|\bREV\b")
    found = [f"{p.name}:{n}: {line.strip()}"
             for p in sorted(CODEGEN.glob("*.py")) if p.name != "joints.py"
             for n, line in enumerate(p.read_text().splitlines(), 1)
             if pattern.search(line) and "rq.kind" not in line and "self.kind" not in line]
    assert found == [], "\n".join(found)

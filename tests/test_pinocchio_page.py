"""docs/coming_from_pinocchio.md: its Python blocks run as written (solo12 against
Pinocchio, asserting as they go), and its conversion holds on a floating robot with
continuous joints, whose q Pinocchio holds as (cos, sin)."""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

import kindsl
from codegen_helpers import ROOT
from urdf_helpers import erd

PAGE = ROOT / "docs" / "coming_from_pinocchio.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), re.S)


def _python_compile(robot: Any, **kw: Any) -> Any:
    """The page's kindsl.compile, as the pure-NumPy module: the same functions and
    names, without compiling a floating robot's C (tens of seconds) in a unit test."""
    return _REAL_COMPILE(robot, **kw, backend="python")


_REAL_COMPILE = kindsl.compile


def test_page_is_linked_from_the_readme() -> None:
    assert "docs/coming_from_pinocchio.md" in (ROOT / "README.md").read_text(encoding="utf-8")


def test_page_snippet_runs_against_pinocchio(monkeypatch: pytest.MonkeyPatch) -> None:
    blocks = _blocks()
    assert len(blocks) == 2 and "class PinocchioLayout" in blocks[0]
    monkeypatch.setattr(kindsl, "compile", _python_compile)
    scope: dict[str, Any] = {}
    exec(compile("\n".join(blocks), str(PAGE), "exec"), scope)  # its asserts compare
    assert scope["robot"].floating and scope["dyn"].NQ == 12
    assert scope["j_leg"].shape == (6, 12)


def test_page_conversion_with_continuous_joints() -> None:
    scope: dict[str, Any] = {}
    exec(compile(_blocks()[0], str(PAGE), "exec"), scope)
    urdf = str(erd("double_pendulum_description/urdf/double_pendulum_continuous.urdf"))
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    data = model.createData()
    dyn = _python_compile(kindsl.load(urdf, kindsl.LoadOptions(floating_base=True)))
    layout = scope["PinocchioLayout"](model, dyn)
    assert all(layout.continuous) and model.nq == 7 + 2 * dyn.NQ
    rng = np.random.default_rng(3)
    q_pin = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    q_pin[7:] = np.ravel([(np.cos(a), np.sin(a)) for a in rng.uniform(-3, 3, dyn.NQ)])
    v_pin, a_pin = rng.normal(size=(2, model.nv))
    s = layout.state(q_pin, v_pin, a_pin)
    wrench, tau = dyn.inverse_dynamics(s["q"], s["qd"], s["qdd"],
                                       base_velocity=s["base_velocity"],
                                       base_acceleration=s["base_acceleration"],
                                       gravity=s["gravity"])
    want = pin.rnea(model, data, q_pin, v_pin, a_pin)
    np.testing.assert_allclose(layout.vector(wrench, tau), want, rtol=1e-9, atol=1e-9)
    pin.computeJointJacobians(model, data, q_pin)
    pin.updateFramePlacements(model, data)
    j_pin = pin.getFrameJacobian(model, data, model.getFrameId("link2"), pin.LOCAL_WORLD_ALIGNED)
    j = dyn.jacobian("fr_base_link", "fr_link2", s["q"])
    np.testing.assert_allclose(layout.jacobian(q_pin, j), j_pin[:, 6:], atol=1e-12)

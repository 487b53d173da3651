"""README.md's Python section: its code blocks run as written (the pure-NumPy
module stands in for kindsl.compile's C, the same functions and names), on the
bundled UR5 and on example-robot-data's, and give the reference's numbers."""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import pytest

import kindsl
from codegen_helpers import ROOT
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea
from urdf_helpers import erd

UR5_URDF = erd("ur_description/urdf/ur5_robot.urdf")
_REAL_COMPILE = kindsl.compile


def _python_blocks() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_python_section_runs_as_written(monkeypatch: pytest.MonkeyPatch) -> None:
    blocks = _python_blocks()
    assert len(blocks) == 2 and '"ur5_robot.urdf"' in blocks[1]
    monkeypatch.chdir(ROOT)  # the first block's examples/ path is relative to the clone
    monkeypatch.setattr(kindsl, "compile",
                        lambda robot, **kw: _REAL_COMPILE(robot, **kw, backend="python"))
    scope: dict[str, Any] = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    md = prepare(scope["robot"])
    q, qd, qdd = scope["q"], scope["qd"], scope["qdd"]
    assert scope["tau"].shape == (1000, 6) and scope["M"].shape == (6, 6)
    for k in (0, 999):
        np.testing.assert_allclose(scope["tau"][k], rnea(md, q[k], qd[k], qdd[k]),
                                   rtol=1e-9, atol=1e-9)
    # the derivatives (derivatives=True): M from the same pass, FD of ID's tau gives qdd
    assert scope["dtau_dq"].shape == scope["dqdd_dtau"].shape == (1000, 6, 6)
    np.testing.assert_allclose(scope["Mq"][0], scope["M"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(scope["qdd_fd"], qdd, rtol=1e-7, atol=1e-7)
    second = blocks[1].replace('"ur5_robot.urdf"', repr(str(UR5_URDF)))
    exec(compile(second, "README.md", "exec"), scope)
    dyn = scope["dyn"]
    assert ("tool0", "fr_shoulder_link") in dyn.JACOBIANS
    assert ("fr_world", "tool0") in dyn.JACOBIANS  # the default kept beside the request
    assert scope["J"].shape == (6, 6) and scope["J2"].shape == (6, 6)
    assert np.abs(scope["J"]).max() > 0.1

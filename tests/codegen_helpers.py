"""Shared by the code generator's tests: the models, random states, strict compiler flags."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

import kindsl
from kindsl.algorithms.state import coordinate_names
from kindsl.codegen.functions import Request, default_requests
from kindsl.loader import LoadOptions
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
STRICT = ("-Wall", "-Wextra", "-pedantic", "-Werror")

class PlainSyntax:
    """A schedule's spelling for tests: repr literals, array[index] inputs, f(x) calls."""

    def literal(self, c: float) -> str:
        return repr(c)

    def input(self, array: str, index: int) -> str:
        return f"{array}[{index}]"

    def call(self, func: str, arg: str) -> str:
        return f"{func}({arg})"


MODELS = {
    "ur5": "ur5/ur5.kindsl",
    "hyq": "hyq/test_hyq.kindsl",
    "fancy": "fancy/fancy.kindsl",
    "fancy-rcg05": "fancy-rcg05/fancy.kindsl",
    "hya": "hya/ct_HyA.kindsl",
    "irb4600": "irb4600/testirb4600.kindsl",
    "ur5-urdf": "ur5/ur5.urdf",
    "hya-urdf": "hya/HyA.urdf",
    "irb4600-urdf": "irb4600/testirb4600.urdf",
}
# The shared fixtures' robots that build the (opt-in) derivative functions too: a fixed
# arm and a floating tree with prismatic joints (mimic joints: test_codegen_mimic's trees;
# hyq's: traced and through eval's C, test_codegen_id_derivatives, test_eval_derivatives).
# Each costs a build several times bigger; the other robots add no code path.
DERIVATIVE_KEYS = ("ur5", "tree-floating")
DTDSL = {"hyq": "hyq/test_hyq.dtdsl", "hya": "hya/ct_HyA.dtdsl",
         "irb4600": "irb4600/testirb4600.dtdsl"}


def load_model(key: str) -> Robot:
    if key == "tree-fixed":
        return random_tree(12, seed=3, name="tree_fixed")
    if key == "tree-floating":
        return random_tree(10, seed=4, floating=True, name="tree_floating")
    # irb4600's link6 has impossible moments (examples/README.md): read it anyway
    return kindsl.load(EXAMPLES / MODELS[key], LoadOptions(allow_nonphysical=True))


def requests_for(key: str, robot: Robot) -> list[Request]:
    reqs = default_requests(robot)
    if key in DTDSL:
        from kindsl.dsl import load_dtdsl

        spec, diags = load_dtdsl(EXAMPLES / DTDSL[key], robot)
        assert spec is not None, diags
        reqs += [Request("transform", t.base, t.target) for t in spec.transforms]
        reqs += [Request("jacobian", t.base, t.target) for t in spec.jacobians]
    if key.startswith("tree"):  # user frames, and a transform across branches
        names = robot.frame_names()
        reqs += [Request("transform", names[-1], names[-2]),
                 Request("jacobian", robot.frame_names()[0], names[-1])]
    out: list[Request] = []
    for r in reqs:
        if r not in out:
            out.append(r)
    return out


def random_state(robot: Robot, seed: int, span: float = 1.5) -> dict[str, Any]:
    """A state of the independent coordinates (mimic joints left out), q, qd and qdd in
    (-span, span)."""
    rng = np.random.default_rng(seed)
    n = len(coordinate_names(robot))
    st: dict[str, Any] = {k: rng.uniform(-span, span, n).tolist() for k in ("q", "qd", "qdd")}
    st["tau"] = rng.uniform(-5, 5, n).tolist()
    st["gravity"] = [0.4, -0.3, -9.81]
    if robot.floating:
        st["base_velocity"] = rng.uniform(-1, 1, 6).tolist()
        st["base_acceleration"] = rng.uniform(-1, 1, 6).tolist()
    return st


def assert_close(got: Any, want: Any, what: str, rtol: float = 1e-9) -> None:
    if isinstance(want, dict):
        assert set(got) == set(want), what
        for k in want:
            assert_close(got[k], want[k], f"{what}.{k}", rtol)
        return
    if isinstance(want, list) and want and isinstance(want[0], str):
        assert got == want, what
        return
    a, b = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert a.shape == b.shape, f"{what}: shape {a.shape} != {b.shape}"
    scale = max(1.0, float(np.max(np.abs(b)))) if b.size else 1.0
    err = float(np.max(np.abs(a - b))) / scale if b.size else 0.0
    assert err <= rtol, f"{what}: relative error {err:.3g}"

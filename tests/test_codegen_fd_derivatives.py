"""forward_dynamics_derivatives (GRiD's composition, kindsl.codegen.fd_derivatives) in
the generated C and C++, compiled with -Wall -Wextra -pedantic -Werror: the dual-number
oracle's derivatives to 1e-9 relative to each matrix's largest entry (ur5, the floating
hyq, a floating random tree with prismatic joints; with and without f_ext), M dqdd_dtau
= the identity's joint columns, and qdd = forward_dynamics'; the product's loop over the
nonzeros of M^-1 (ProductLoop)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import pytest

from codegen_helpers import STRICT, assert_close, load_model, random_state
from generated_reference import fd_derivatives_reference
from kindsl.algorithms.derivatives import aba_derivatives
from kindsl.algorithms.prepare import prepare
from kindsl.backends import runner
from kindsl.backends.common import _product_lines
from kindsl.ir import Graph
from kindsl.ir.function import Output, ProductLoop
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree
from kindsl.names import sanitize

CASES = [("ur5", "c"), ("hyq", "c"), ("tree-prismatic", "c"), ("ur5", "cpp")]


@pytest.fixture(scope="session", autouse=True)
def _cache(tmp_path_factory: pytest.TempPathFactory) -> None:
    os.environ["KINDSL_CACHE"] = str(tmp_path_factory.mktemp("kindsl-cache"))


def robot_for(key: str) -> Robot:
    if key == "tree-prismatic":
        robot = random_tree(9, seed=7, branching=0.4, prismatic=0.4, floating=True,
                            user_frames=0, name="tree_prismatic")
        assert any(j.kind == "prismatic" for j in robot.joints)
        return robot
    return load_model(key)


@pytest.fixture(scope="module", params=CASES, ids=lambda p: f"{p[0]}-{p[1]}")
def compiled(request: pytest.FixtureRequest) -> dict[str, Any]:
    key, backend = request.param
    robot = robot_for(key)
    ffi, lib, fns = runner.compile_library(robot, backend, [], "-O1", STRICT)
    return {"robot": robot, "backend": backend, "ffi": ffi, "lib": lib, "fns": fns}


def run(c: dict[str, Any], name: str, x: dict[str, Any]) -> dict[str, np.ndarray]:
    """One generated function on x (the reference's names: base_velocity, f_ext per link
    of the tree, base first), its outputs by name, matrices shaped."""
    fn = c["fns"][name]
    args = {**x, "base_v": x.get("base_velocity")}
    if x.get("f_ext") is not None:
        args["f_ext"] = np.concatenate(x["f_ext"])
    out = runner.call(c["ffi"], c["lib"], fn, c["backend"], sanitize(c["robot"].name.lower()),
                      args, c["robot"])
    return {o.name: out[o.name].reshape(o.rows, o.cols) if o.cols > 1 else out[o.name]
            for o in fn.outputs}


def state(robot: Robot, seed: int, fext: bool) -> dict[str, Any]:
    st = random_state(robot, seed, span=1.2)
    x = {k: np.asarray(v, dtype=float) for k, v in st.items() if k != "base_acceleration"}
    rng = np.random.default_rng(seed)
    x["f_ext"] = [rng.uniform(-3, 3, 6) for _ in robot.links] if fext else None
    return x


@pytest.mark.parametrize("fext", [False, True], ids=["plain", "fext"])
def test_matches_the_oracle(compiled: dict[str, Any], fext: bool) -> None:
    robot = compiled["robot"]
    name = "forward_dynamics_derivatives" + ("_fext" if fext else "")
    for seed in (1, 2):
        x = state(robot, seed, fext)
        got = run(compiled, name, x)
        want = fd_derivatives_reference(robot, x, x["f_ext"])
        assert len(got) == len(want)
        for (key, a), b in zip(got.items(), want, strict=True):
            assert_close(a, b, f"{name}.{key} state {seed}")


def test_identities(compiled: dict[str, Any]) -> None:
    """M dqdd_dtau is the identity's joint columns; qdd (and a floating base's
    acceleration) is forward_dynamics'."""
    robot = compiled["robot"]
    nb = 6 if robot.floating else 0
    x = state(robot, 3, False)
    got = run(compiled, "forward_dynamics_derivatives", x)
    m = run(compiled, "joint_space_inertia", x)["M"]
    assert_close(m @ got["dqdd_dtau"], np.eye(len(m))[:, nb:], "M dqdd_dtau")
    fd = run(compiled, "forward_dynamics", x)
    for key, v in fd.items():
        assert_close(got[key], v, f"{key} = forward_dynamics'")


def test_the_loop_skips_the_zeros_of_a() -> None:
    """Row 1 of A has one nonzero (column 2), row 2 two; B's 3 columns split 1 + 2."""
    g = Graph()
    a = g.inputs("a", 4)
    left = Output("prod_a", 3, 3, (a[0], 0.0, a[1], 0.0, 0.0, a[2], 0.0, a[3], a[1]), "")
    right = Output("prod_b", 3, 3, tuple(g.inputs("b", 9)), "")
    pr = ProductLoop((("x", 1), ("y", 2)), left, right)
    assert pr.nonzeros() == [(0, 0), (0, 2), (1, 2), (2, 1), (2, 2)]
    assert pr.packed().values == (a[0], a[1], a[2], a[3], a[1])
    assert pr.counts() == {"mul": 15, "add": 15}

    lines = _product_lines(pr, "double", "0.0", lambda o, r, c: f"{o}[{r}][{c}]")
    assert lines[:2] == ["static const unsigned short prod_start[4] = {0, 2, 3, 5};",
                         "static const unsigned short prod_k[5] = {0, 2, 2, 1, 2};"]
    text = "\n".join(lines)
    assert "const double *prod_row = prod_b + 3 * prod_k[prod_p];" in text
    assert "x[prod_r][prod_c] = -prod_acc[prod_c];" in text
    assert "y[prod_r][prod_c] = -prod_acc[1 + prod_c];" in text


def test_gravity_moves_only_a_free_base_linear_acceleration() -> None:
    """What the generated docs say of Pinocchio's free-flyer orientation columns: the
    oracle's dqdd_dgravity is the identity's columns 3-5 (gravity is a base
    acceleration: the free-floating robot falls with it)."""
    robot = robot_for("tree-prismatic")
    x = state(robot, 4, True)
    d = aba_derivatives(prepare(robot), x["q"], x["qd"], x["tau"], x["gravity"], x["f_ext"],
                        x["base_velocity"])
    assert_close(d.dqdd_dgravity, np.eye(6 + robot.dof)[:, 3:6], "dqdd_dgravity", 1e-12)

"""inverse_dynamics_derivatives[_fext] (kindsl.codegen.derivatives) against the
dual-number oracle (kindsl.algorithms.derivatives) to 1e-9 relative to each matrix's
largest entry: traced (ur5, the floating hyq, a floating tree with prismatic joints, a
fixed and a floating mimic-coupled tree, over its independent coordinates) and as
generated C and C++ (-Wall -Wextra -pedantic -Werror); its M is joint_space_inertia's.
The NumPy module, kindsl.compile and Octave check it with every function
(test_python_api, test_octave), the mimic trees in test_codegen_mimic, the loops of a
long chain in test_codegen_loops."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from codegen_helpers import DERIVATIVE_KEYS, load_model
from generated_reference import id_derivatives_reference, random_inputs
from kindsl.backends import runner
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.codegen.functions import (
    DENSE_MAX_COORDS,
    DERIVATIVE_FUNCTIONS,
    LOOP_MIN_ENTRIES,
    _Builder,
    _steps,
    build_functions,
    coupling_for,
)
from kindsl.ir.function import Function, full_name
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree
from kindsl.names import sanitize
from test_codegen_backends import BACKENDS, built
from test_codegen_mimic import mimic_tree
from test_derivatives_pinocchio import assert_close

NAMES = ("inverse_dynamics_derivatives", "inverse_dynamics_derivatives_fext")


def robot_for(key: str) -> Robot:
    if key == "prismatic-tree":  # branched, a third of the joints prismatic, floating
        return random_tree(9, seed=12, branching=0.5, prismatic=0.35, floating=True,
                           name="prismatic_tree")
    if key.startswith("mimic"):
        return mimic_tree(key == "mimic-floating")
    return load_model(key)


KEYS = ["ur5", "hyq", "prismatic-tree", "mimic-fixed", "mimic-floating"]


def inputs(robot: Robot, fn: Function, seed: int) -> dict[str, np.ndarray]:
    """Random arguments of fn, by the generated code's (short) names, sized as fn takes
    them (a coupled robot's independent coordinates)."""
    rng = np.random.default_rng(seed)
    x = random_inputs(robot, [full_name(a.name) for a in fn.inputs], rng)
    return {a.name: x[full_name(a.name)] if a.name in ("gravity", "f_ext") else
            rng.uniform(-1.5, 1.5, a.size) for a in fn.inputs}


def oracle(robot: Robot, fn: Function, x: dict[str, np.ndarray]) -> tuple[np.ndarray, ...]:
    fe = x.get("f_ext")
    fext = None if fe is None else [fe[6 * b:6 * b + 6] for b in range(len(robot.links))]
    return id_derivatives_reference(robot, {full_name(k): v for k, v in x.items()}, fext)


def check(robot: Robot, fn: Function, got: dict[str, np.ndarray],
          x: dict[str, np.ndarray]) -> None:
    want = oracle(robot, fn, x)
    assert [o.name for o in fn.outputs] == \
        ["dtau_dq", "dtau_dqd", "M", *(["dtau_dgravity"] if robot.floating else [])]
    for o, w in zip(fn.outputs, want, strict=True):
        assert_close(np.asarray(got[o.name]).reshape(o.rows, o.cols), w, f"{fn.name}.{o.name}")


@pytest.mark.parametrize("key", KEYS)
def test_traced_derivatives_match_the_oracle(key: str) -> None:
    robot = robot_for(key)
    assert any(j.kind.value == "prismatic" for j in robot.joints) or key in ("ur5", "hyq")
    check_traced(robot)


def check_traced(robot: Robot) -> None:
    """Both functions, traced, against the oracle at two random states."""
    b = _Builder(robot, coupling_for(robot))
    for fext in (False, True):
        fn = b.id_derivatives(fext)
        assert fn.name == NAMES[fext]
        for seed in (1, 2):
            x = inputs(robot, fn, seed)
            vals = fn.graph.evaluate(fn.roots(), {k: list(v) for k, v in x.items()})
            got, k = {}, 0
            for o in fn.outputs:
                got[o.name], k = np.array(vals[k:k + o.size]), k + o.size
            check(robot, fn, got, x)


@pytest.mark.parametrize("key", ["ur5", "hyq"])
def test_m_is_joint_space_inertia(key: str) -> None:
    """The derivatives' M (u_i . S_j, from the same pass) equals the CRBA function's."""
    robot = robot_for(key)
    b = _Builder(robot, coupling_for(robot))
    d, m = b.id_derivatives(), b.inertia("M")
    x = inputs(robot, d, 3)
    got = d.graph.evaluate(list(d.output("M").values), {k: list(v) for k, v in x.items()})
    want = m.graph.evaluate(list(m.output("M").values), {"q": list(x["q"])})
    assert_close(np.array(got), np.array(want), "M", 1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", DERIVATIVE_KEYS)
def test_generated_code_matches_the_oracle(key: str, backend: str) -> None:
    """Fixed and floating, prismatic joints (tree-floating): test_codegen_backends' builds
    (in one pytest process compiled once); mimic-coupled: test_codegen_mimic's trees."""
    c = built(key, backend)
    robot, ffi, lib, fns = c["robot"], c["ffi"], c["lib"], c["fns"]
    for name in NAMES:
        fn = fns[name]
        x = inputs(robot, fn, 4)
        got = runner.call(ffi, lib, fn, backend, sanitize(robot.name.lower()), x, robot)
        check(robot, fn, got, x)


def test_documented_layout() -> None:
    """Each output's doc says its rows and columns; the base's come first."""
    fns = {fn.name: fn for fn in build_functions(robot_for("prismatic-tree"), [],
                                                 derivatives=True)}
    fn = fns["inverse_dynamics_derivatives"]
    docs: dict[str, Any] = {o.name: o.doc for o in fn.outputs}
    assert "base wrench [torque; force]" in docs["dtau_dq"]
    assert "[base velocity [angular; linear] (6); qd]" in docs["dtau_dqd"]
    assert "-M[:, 3:6]" in docs["dtau_dgravity"]
    assert "skew(g)" in fn.doc


def test_opt_in_and_not_generated_above_the_dense_size() -> None:
    """Off by default; asked for, all four, up to DENSE_MAX_COORDS (O(n^2) straight-line
    outputs, as the dense functions)."""
    small, big = random_tree(6, seed=1), random_tree(DENSE_MAX_COORDS + 1, seed=1)
    default = [name for name, _ in _steps(small, [])]
    asked = [name for name, _ in _steps(small, [], derivatives=True)]
    assert not set(DERIVATIVE_FUNCTIONS) & set(default)
    assert [n for n in asked if n not in default] == list(DERIVATIVE_FUNCTIONS)
    assert set(NAMES) < set(DERIVATIVE_FUNCTIONS)
    assert not set(DERIVATIVE_FUNCTIONS) & {n for n, _ in _steps(big, [], derivatives=True)}


def test_a_long_chain_has_its_pair_terms_in_loops() -> None:
    """100 or more pairs: the pair terms of every kind in DotLoops (C, C++); their values
    and bits: test_codegen_loops."""
    robot = random_tree(14, seed=3, branching=0.0, prismatic=0.3, user_frames=0)
    fn = _Builder(robot, coupling_for(robot)).id_derivatives()
    assert [lp.title.split("'")[0] for lp in fn.loops] == \
        ["dtau_dq", "dtau_dqd", "M", "dtau_dq", "dtau_dqd"]
    assert sum(len(lp.entries) for lp in fn.loops) >= 3 * LOOP_MIN_ENTRIES
    files = generate_files(robot, "c", GenerateOptions(requests=()), functions=[fn])
    source = next(text for name, text in files.items() if name.endswith("_dynamics.c"))
    assert "dtau_dqd's entries of joint a's column, each joint b above a" in source
    assert source.count("for (int dot_a = dot_lo[dot_r]") == 5
    short = random_tree(6, seed=3, branching=0.0)  # 21 pairs: straight-line code
    assert not _Builder(short, coupling_for(short)).id_derivatives().loops

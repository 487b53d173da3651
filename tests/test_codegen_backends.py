"""Generated C and C++, compiled with -Wall -Wextra -pedantic -Werror, agree with the
reference algorithms to 1e-9 relative on random states: every function, every
example model, random trees (fixed and floating)."""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
import pytest

from codegen_helpers import (
    DERIVATIVE_KEYS,
    STRICT,
    assert_close,
    load_model,
    random_state,
    requests_for,
)
from generated_reference import fd_derivatives_reference
from kindsl.algorithms import evaluate as reference
from kindsl.backends import runner
from kindsl.codegen.functions import Request
from kindsl.names import sanitize

KEYS = ["ur5", "hyq", "fancy", "fancy-rcg05", "hya", "irb4600", "ur5-urdf", "hya-urdf",
        "irb4600-urdf", "tree-fixed", "tree-floating"]
BACKENDS = ["c", "cpp"]


@pytest.fixture(scope="session", autouse=True)
def _cache(tmp_path_factory: pytest.TempPathFactory) -> None:
    import os

    os.environ["KINDSL_CACHE"] = str(tmp_path_factory.mktemp("kindsl-cache"))


@cache
def built(key: str, backend: str) -> dict[str, Any]:
    """One robot's build (ffi, lib, fns: runner.compile_library's), shared by the fixture,
    test_fd_derivatives_match_the_oracle and test_codegen_id_derivatives."""
    robot = load_model(key)
    reqs = requests_for(key, robot)
    opt = "-O2"  # as the issue asks and users build it
    c = {"key": key, "backend": backend, "robot": robot, "requests": reqs, "opt": opt}
    c["ffi"], c["lib"], c["fns"] = _library(c)  # once per module
    return c


@pytest.fixture(scope="module", params=[(k, b) for k in KEYS for b in BACKENDS],
                ids=lambda p: f"{p[0]}-{p[1]}")
def compiled(request: pytest.FixtureRequest) -> dict[str, Any]:
    return built(*request.param)


def _library(c: dict[str, Any]) -> tuple[Any, Any, dict[str, Any]]:
    """The fixture's build: one for every test, the derivative functions (opt-in) in for
    DERIVATIVE_KEYS (test_codegen_id_derivatives builds the same)."""
    return runner.compile_library(c["robot"], c["backend"], c["requests"], c["opt"], STRICT,
                                  derivatives=c["key"] in DERIVATIVE_KEYS)


def _eval(c: dict[str, Any], algo: str, st: dict[str, Any],
          params: dict[str, float] | None = None) -> dict[str, Any]:
    return runner.evaluate(c["robot"], algo, st, params, c["backend"], c["requests"],
                           c["opt"], STRICT, derivatives=c["key"] in DERIVATIVE_KEYS)


ALGOS = ["id", "fd", "jsim", "gravity", "nonlinear", "fk"]


@pytest.mark.parametrize("seed", [1, 2])
def test_dynamics_match_reference(compiled: dict[str, Any], seed: int) -> None:
    robot = compiled["robot"]
    st = random_state(robot, seed)
    algos = ALGOS + (["id-hybrid"] if robot.floating else [])
    for algo in algos:
        assert_close(_eval(compiled, algo, st), reference(robot, algo, st), algo)


def test_external_forces(compiled: dict[str, Any]) -> None:
    robot = compiled["robot"]
    st = random_state(robot, 7)
    rng = np.random.default_rng(8)
    st["f_ext"] = {lk.name: rng.uniform(-3, 3, 6).tolist() for lk in robot.links[::2]}
    for algo in ["id", "fd"] + (["id-hybrid"] if robot.floating else []):
        assert_close(_eval(compiled, algo, st), reference(robot, algo, st), f"{algo} f_ext")


def test_transforms_and_jacobians(compiled: dict[str, Any]) -> None:
    robot = compiled["robot"]
    st = random_state(robot, 3)
    reqs: list[Request] = compiled["requests"]
    assert reqs
    for rq in reqs:
        s = {**st, "frames": [rq.a, rq.b]}
        assert_close(_eval(compiled, rq.kind, s), reference(robot, rq.kind, s), rq.name)


def test_factor_and_inverse(compiled: dict[str, Any]) -> None:
    """L^T L = M and M^-1 from the compiled code (no reference command for these)."""
    robot = compiled["robot"]
    ffi, lib, fns = _library(compiled)
    st = random_state(robot, 5)
    nv = robot.dof + (6 if robot.floating else 0)
    args = {"q": st["q"], "params": [p.default for p in robot.params],
            "__param_names__": [p.name for p in robot.params]}
    prefix = sanitize(robot.name.lower())

    def run(name: str, out: str) -> np.ndarray:
        return runner.call(ffi, lib, fns[name], compiled["backend"], prefix, args)[out] \
            .reshape(nv, nv)

    m, lm, minv = run("joint_space_inertia", "M"), run("inertia_factor", "L"), \
        run("inertia_inverse", "Minv")
    assert np.allclose(np.triu(lm, 1), 0.0)
    assert_close(lm.T @ lm, m, "L^T L")
    assert_close(minv, np.linalg.inv(m), "M^-1", rtol=1e-8)


def test_runtime_parameters_change_results() -> None:
    robot = load_model("fancy")
    st = random_state(robot, 11)
    for backend in BACKENDS:
        c = {"key": "fancy", "robot": robot, "backend": backend,
             "requests": requests_for("fancy", robot), "opt": "-O2"}
        params = {"m1": 1.25, "ll": 0.7}  # a physical link1 (2.5 is not: Iy < m (x^2 + z^2))
        got = _eval(c, "id", st, params)
        assert_close(got, reference(robot, "id", st, params), f"{backend} id with params")
        assert not np.allclose(got["tau"], reference(robot, "id", st)["tau"])


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("key", DERIVATIVE_KEYS)
def test_fd_derivatives_match_the_oracle(key: str, backend: str) -> None:
    """forward_dynamics_derivatives[_fext] (GRiD's composition, its solves a loop): the
    dual-number oracle's outputs to 1e-9 relative to each matrix's largest entry (the
    random tree has prismatic joints); M dqdd_dtau is the identity's joint columns, and
    qdd (a floating base's acceleration too) forward_dynamics'."""
    compiled = built(key, backend)
    robot = compiled["robot"]
    ffi, lib, fns = _library(compiled)
    st = random_state(robot, 9, span=1.2)
    x = {k: np.asarray(v, dtype=float) for k, v in st.items()}
    x["params"] = np.array([p.default for p in robot.params])
    rng = np.random.default_rng(9)
    fext = [rng.uniform(-3, 3, 6) for _ in robot.links]
    args = {**x, "base_v": x.get("base_velocity"), "f_ext": np.concatenate(fext),
            "__param_names__": [sanitize(p.name) for p in robot.params]}

    def run(name: str) -> dict[str, np.ndarray]:
        fn = fns[name]
        out = runner.call(ffi, lib, fn, compiled["backend"], sanitize(robot.name.lower()),
                          args, robot)
        return {o.name: out[o.name].reshape(o.rows, o.cols) if o.cols > 1 else out[o.name]
                for o in fn.outputs}

    for suffix, forces in (("", None), ("_fext", fext)):
        got = run("forward_dynamics_derivatives" + suffix)
        want = fd_derivatives_reference(robot, x, forces)
        for (key, a), b in zip(got.items(), want, strict=True):
            assert_close(a, b, f"forward_dynamics_derivatives{suffix}.{key}")
    m = run("joint_space_inertia")["M"]
    assert_close(m @ got["dqdd_dtau"], np.eye(len(m))[:, len(m) - robot.dof:], "M dqdd_dtau")
    for key, v in run("forward_dynamics_fext").items():
        assert_close(got[key], v, f"{key} = forward_dynamics'")

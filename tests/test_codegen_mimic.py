"""Coupled mimic joints (--mimic) in the generated code: every generated function of
panda (fixed and floating) and talos, compiled as C and C++ with -Wall -Wextra
-pedantic -Werror, agrees with the reference evaluate() to 1e-9 relative on
random states of the independent coordinates; on random mimic trees (fixed, floating)
the derivative functions too. The reference itself is checked
against Pinocchio's mimic model (panda, baxter) and by the chain rule (talos) in
test_urdf_mimic.py."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from codegen_helpers import STRICT, assert_close, random_state
from generated_reference import fd_derivatives_reference, id_derivatives_reference
from kindsl.algorithms import evaluate as reference
from kindsl.algorithms.state import coordinate_names
from kindsl.backends import runner
from kindsl.backends.common import GenerateOptions, generate_files, write_files
from kindsl.codegen.functions import Request, build_functions, default_requests
from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from kindsl.model import Robot
from kindsl.names import sanitize
from urdf_helpers import erd

PANDA = "panda_description/urdf/panda.urdf"
TALOS = "talos_data/robots/talos_full_v2.urdf"  # 44 joints, 12 of them mimic (grippers)
# key: (URDF, floating base, gcc -O level; talos' straight-line code builds 5x faster at -O0;
# the values' bits are -O1's at -O0: -std=c99 contracts no FMA; panda's -O1 keeps the
# coupled code's optimised build with -Werror)
MODELS = {"panda": (PANDA, False, "-O1"), "panda-floating": (PANDA, True, "-O1"),
          "talos": (TALOS, False, "-O0"), "talos-floating": (TALOS, True, "-O0")}
CASES = [(k, b) for k in MODELS for b in ("c", "cpp") if k != "talos-floating" or b == "c"]
CASES += [("tree-fixed", "c"), ("tree-floating", "c")]  # any multiplier, offsets, prismatic
_ROBOTS: dict[tuple[str, bool, bool], Robot] = {}


def load(rel: str, floating: bool = False, mimic: bool = True) -> Robot:
    key = (rel, floating, mimic)
    if key not in _ROBOTS:
        robot, diags = load_urdf(erd(rel), LoadOptions(mimic=mimic, floating_base=floating))
        assert robot is not None, diags
        _ROBOTS[key] = robot
    return _ROBOTS[key]


def mimic_tree(floating: bool) -> Robot:
    """A random tree where some joints mimic earlier ones (any branch, any joint type)
    with multipliers in +-[0.3, 2] and non-zero offsets."""
    import dataclasses
    import random

    from kindsl.model import Mimic
    from kindsl.model.random_tree import random_tree

    tree = random_tree(12, seed=21, branching=0.5, prismatic=0.3, floating=floating,
                       name="mimic_tree")
    rng = random.Random(5)
    joints, independent = [], []
    for k, j in enumerate(tree.joints):
        if k >= 2 and k % 3 != 0:
            m = Mimic(rng.choice(independent), rng.choice((-1, 1)) * rng.uniform(0.3, 2.0),
                      rng.uniform(-0.5, 0.5))
            joints.append(dataclasses.replace(j, mimic=m))
        else:
            joints.append(j)
            independent.append(j.name)
    return Robot.build(tree.name, tree.base, list(tree.links[1:]), joints, floating=floating)


@pytest.fixture(scope="session", autouse=True)
def _cache(tmp_path_factory: pytest.TempPathFactory) -> None:
    os.environ["KINDSL_CACHE"] = str(tmp_path_factory.mktemp("kindsl-cache"))


@pytest.fixture(scope="module", params=CASES,
                ids=lambda p: f"{p[0]}-{p[1]}")
def compiled(request: pytest.FixtureRequest) -> dict[str, Any]:
    key, backend = request.param
    if key.startswith("tree"):
        robot, opt = mimic_tree(key == "tree-floating"), "-O0"  # with derivatives: 8x less gcc
    else:
        rel, floating, opt = MODELS[key]
        robot = load(rel, floating)
    reqs = default_requests(robot)
    reqs.append(Request("jacobian", reqs[0].a, robot.frame_names()[-1]))  # a joint frame
    # the derivative functions (opt-in) in for the trees, checked with every other function:
    # the coupling's chain rule is the same code for every robot, and talos's derivatives
    # at -O0 cost 30-40 s of gcc a build (panda's one mimic finger: the trees' any joint)
    derivatives = key.startswith("tree")
    ffi, lib, fns = runner.compile_library(robot, backend, reqs, opt, STRICT,
                                           derivatives=derivatives)
    return {"robot": robot, "backend": backend, "requests": reqs, "opt": opt, "ffi": ffi,
            "lib": lib, "fns": fns, "derivatives": derivatives}


def _eval(c: dict[str, Any], algo: str, st: dict[str, Any]) -> dict[str, Any]:
    return runner.evaluate(c["robot"], algo, st, None, c["backend"], c["requests"], c["opt"],
                           STRICT, derivatives=c["derivatives"])  # the fixture's library


# generated function -> the reference algorithm that gives its numbers
ALGO = {"inverse_dynamics": "id", "inverse_dynamics_free_base": "id-hybrid",
        "gravity_terms": "gravity", "coriolis_terms": "nonlinear",
        "joint_space_inertia": "jsim", "forward_dynamics": "fd", "forward_kinematics": "fk"}


def test_every_function_matches_reference(compiled: dict[str, Any]) -> None:
    robot = compiled["robot"]
    fns = compiled["fns"]
    k = len(coordinate_names(robot))
    assert k < robot.dof
    rng = np.random.default_rng(8)
    f_ext = {lk.name: rng.uniform(-3, 3, 6).tolist() for lk in robot.links[1::3]}
    checked = set()
    for seed in (1, 2):
        st = random_state(robot, seed, span=1.2)
        for name, fn in fns.items():
            for a in fn.inputs:  # the independent coordinates, as the reference's state
                if a.name in ("q", "qd", "qdd", "tau"):
                    assert a.size == k, f"{name}: {a.name} has {a.size} entries"
            base = name.removesuffix("_fext")
            s = {**st, "f_ext": f_ext} if name.endswith("_fext") else st
            if base in ALGO:
                algo = ALGO[base]
                assert_close(_eval(compiled, algo, s), reference(robot, algo, s), name)
            elif name.startswith(("transform_", "jacobian_")):
                rq = next(r for r in compiled["requests"] if r.name == name)
                s = {**st, "frames": [rq.a, rq.b]}
                assert_close(_eval(compiled, rq.kind, s), reference(robot, rq.kind, s), name)
            elif name in ("inertia_factor", "inertia_inverse"):
                _check_factor(compiled, st)
            elif base in DERIVATIVES:
                _check_derivatives(compiled, fn, s)
            else:
                pytest.fail(f"no check for generated function {name}")
            checked.add(name)
    assert checked == set(fns)
    assert (set(DERIVATIVES) <= set(fns)) == compiled["derivatives"]


# derivative function -> the oracle's outputs over the independent coordinates
DERIVATIVES = {"inverse_dynamics_derivatives": id_derivatives_reference,
               "forward_dynamics_derivatives": fd_derivatives_reference}


def _check_derivatives(c: dict[str, Any], fn: Any, st: dict[str, Any]) -> None:
    """The generated derivatives over the independent coordinates, by the oracle's chain
    rule (coupled_rnea_derivatives, coupled_aba_derivatives)."""
    robot = c["robot"]
    fext = [np.asarray(st["f_ext"].get(lk.name, np.zeros(6)), dtype=float)
            for lk in robot.links] if "f_ext" in st else None
    x = {k: np.asarray(v, dtype=float) for k, v in st.items() if k != "f_ext"}
    args = {"base_v": x.get("base_velocity"), "base_a": x.get("base_acceleration"),
            "f_ext": None if fext is None else np.concatenate(fext), **x}
    got = runner.call(c["ffi"], c["lib"], fn, c["backend"], sanitize(robot.name.lower()),
                      args, robot)
    want = DERIVATIVES[fn.name.removesuffix("_fext")](robot, x, fext)
    for o, w in zip(fn.outputs, want, strict=True):
        assert_close(got[o.name].reshape(np.shape(w)), w, f"{fn.name}.{o.name}")


def _check_factor(c: dict[str, Any], st: dict[str, Any]) -> None:
    """L lower triangular with L^T L = M, and M^-1 (no reference command for these)."""
    robot = c["robot"]
    nv = len(coordinate_names(robot)) + (6 if robot.floating else 0)
    prefix = sanitize(robot.name.lower())

    def run(name: str, out: str) -> np.ndarray:
        res = runner.call(c["ffi"], c["lib"], c["fns"][name], c["backend"], prefix,
                          {"q": st["q"]})
        return res[out].reshape(nv, nv)

    m, lm, minv = run("joint_space_inertia", "M"), run("inertia_factor", "L"), \
        run("inertia_inverse", "Minv")
    assert_close(m, reference(robot, "jsim", st)["M"], "M")
    assert np.allclose(np.triu(lm, 1), 0.0) and np.all(np.diag(lm) > 0.0)
    assert_close(lm.T @ lm, m, "L^T L")
    assert_close(minv @ m, np.eye(nv), "M^-1 M", rtol=1e-8)


def test_coupling_changes_results() -> None:
    """The coupled inertia is G^T M G, not the independent joints' block of M."""
    coupled, full = load(PANDA), load(PANDA, mimic=False)
    st = random_state(coupled, 3, span=1.2)
    idx = [full.joint_index(n) for n in coordinate_names(coupled)]
    q_full = np.zeros(full.dof)
    q_full[idx] = st["q"]
    m_full = np.array(reference(full, "jsim", {"q": q_full.tolist()})["M"])
    m = np.array(runner.evaluate(coupled, "jsim", st, None, "c", [], "-O1")["M"])
    assert m.shape == (8, 8) and m_full.shape == (9, 9)
    assert not np.allclose(m, m_full[np.ix_(idx, idx)])
    assert_close(m, reference(coupled, "jsim", st)["M"], "M")


def test_coupled_derivatives_build_strictly_when_optimised(tmp_path: Path) -> None:
    """The fixture builds the trees' derivatives at -O0 (values only); -O1's flow warnings
    under -Werror on the coupled chain rule: the fixed tree's two derivative functions."""
    robot = mimic_tree(False)
    fns = [f for f in build_functions(robot, [], derivatives=True) if f.name in DERIVATIVES]
    assert len(fns) == 2
    files = generate_files(robot, "c", GenerateOptions(requests=(), derivatives=True),
                           functions=fns)
    write_files(files, tmp_path)
    src = next(n for n in files if n.endswith("_dynamics.c"))
    subprocess.run(["gcc", "-std=c99", "-O1", *STRICT, "-c", src, "-o", "x.o"], cwd=tmp_path,
                   check=True, capture_output=True)


def test_generated_files_document_the_coupling() -> None:
    robot = load(PANDA)
    options = GenerateOptions(requests=())
    files = generate_files(robot, "c", options)
    assert files == generate_files(robot, "c", options)  # deterministic
    h = files["panda_dynamics.h"]
    assert "#define PANDA_NQ 8\n" in h and "#define PANDA_NV 8\n" in h
    assert "PANDA_JOINT_panda_finger_joint1 7\n" in h
    assert "PANDA_JOINT_panda_finger_joint2" not in h
    assert " *   panda_finger_joint2 = 1 * panda_finger_joint1\n" in h
    flat = " ".join(h.split()).replace("( ", "(")  # signatures are wrapped
    assert "void panda_inverse_dynamics(const panda_real q[8], const panda_real qd[8], " \
           "const panda_real qdd[8], const panda_real gravity[3], panda_real tau[8]);" in flat
    hpp = generate_files(robot, "cpp", options)["panda_dynamics.hpp"]
    assert "constexpr int NQ = 8;" in hpp and "///   panda_finger_joint2 = 1 * " \
        "panda_finger_joint1\n" in hpp
    plain = generate_files(load(PANDA, mimic=False), "c", options)["panda_dynamics.h"]
    assert "#define PANDA_NQ 9\n" in plain and "mimic" not in plain


def test_generate_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from kindsl.cli import main

    out = tmp_path / "gen"
    assert main(["generate", str(erd(PANDA)), "--mimic", "--quiet", "-o", str(out),
                 "--jacobian", "fr_panda_link0:fr_panda_leftfinger"]) == 0
    h = (out / "panda_dynamics.h").read_text()
    assert "Coupled mimic joints" in h
    assert "jacobian_fr_panda_link0_fr_panda_leftfinger(const panda_real q[8], " \
           "panda_real J[48])" in h
    assert "wrote" in capsys.readouterr().out


def test_python_backend_coupled() -> None:
    """The pure-NumPy module takes the independent coordinates too."""
    import kindsl

    robot = load(PANDA)
    mod = kindsl.compile(robot, defaults=False, backend="python")
    st = random_state(robot, 4, span=1.2)
    assert mod.NQ == 8 and len(mod.JOINTS) == 8
    tau = mod.inverse_dynamics(np.array(st["q"]), np.array(st["qd"]), np.array(st["qdd"]),
                               gravity=np.array(st["gravity"]))
    assert_close(tau, reference(robot, "id", st)["tau"], "python id")


@pytest.mark.parametrize("rel", [PANDA, TALOS])
def test_output_sizes(rel: str) -> None:
    """Every function's joint-space outputs have the size of the independent coordinates."""
    robot = load(rel)
    k = len(coordinate_names(robot))
    for fn in build_functions(robot, []):
        for o in fn.outputs:
            if o.name in ("tau", "qdd"):
                assert o.size == k, fn.name
            if o.name in ("M", "L", "Minv"):
                assert o.rows == o.cols == k, fn.name


def test_talos_traced_inertia_without_mimic() -> None:
    """Regression: a link origin slid by dividing by an axis component within rounding
    of 0 (talos' right gripper: 5e8 m) made the traced M wrong by 80."""
    robot = load(TALOS, mimic=False)
    fn = next(f for f in build_functions(robot, []) if f.name == "joint_space_inertia")
    st = random_state(robot, 6, span=1.2)
    got = np.array(fn.graph.evaluate(fn.roots(), {"q": st["q"]})).reshape(44, 44)
    assert_close(got, reference(robot, "jsim", st)["M"], "talos M")


def test_check_info_format_take_the_model_options(capsys: pytest.CaptureFixture[str]) -> None:
    """--mimic and --floating-base, as for eval, generate and convert."""
    from kindsl.cli import main

    path = str(erd(TALOS))
    assert main(["check", path, "--mimic", "--floating-base"]) == 0
    assert "44 joints, 45 links (12 of them coupled mimic joints)" in capsys.readouterr().out
    assert main(["check", path]) == 0
    assert capsys.readouterr().out.rstrip().endswith("44 joints, 45 links")
    assert main(["info", path, "--mimic", "--floating-base"]) == 0
    out = capsys.readouterr().out
    assert "DoF:        32 (+6 of the floating base = 38) (12 coupled mimic joints follow " \
           "others)" in out and "(floating)" in out
    assert main(["info", path]) == 0
    assert "DoF:        44\n" in capsys.readouterr().out
    assert main(["format", path, "--mimic"]) == 0
    text = capsys.readouterr().out
    assert text.count("mimic {") == 12
    assert main(["format", path]) == 0
    assert "mimic {" not in capsys.readouterr().out

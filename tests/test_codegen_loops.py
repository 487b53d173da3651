"""A large M's base-frame dot products as a loop in C and C++ (DotLoop), the pair terms
of the ID derivatives as five, and those of the FD derivatives as four into the solves'
right-hand sides: the same M and derivatives as the reference, the same bits as the
straight-line code, and `--no-loops` to opt out; a large sparse M zero-filled before
its code.

Every build here is of the functions a test calls alone (`only`), at -O0: the same bits as
-O1's (-std=c99 and -std=c++17 contract no FMA, at any level; checked 2026-12-18) for a
tenth of the gcc time; runner.compile_library's with -Wall -Wextra -pedantic -Werror."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import kindsl
from codegen_helpers import STRICT
from kindsl.algorithms import evaluate as reference
from kindsl.algorithms.derivatives import aba_derivatives, rnea_derivatives
from kindsl.algorithms.prepare import prepare
from kindsl.backends import runner
from kindsl.backends.common import (
    ZERO_FILL_MIN,
    ZERO_FILL_MIN_OPS,
    GenerateOptions,
    _runs,
    generate_files,
    printed_ops,
)
from kindsl.cli import main
from kindsl.codegen.functions import LOOP_MIN_ENTRIES, build_functions
from kindsl.io.urdf_export import to_urdf
from kindsl.ir.schedule import zero_entries
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree
from kindsl.names import sanitize

ROBOTS = {
    "chain": random_tree(20, seed=3, branching=0.0, prismatic=0.3, user_frames=0),
    "floating tree": random_tree(30, seed=3, branching=0.3, prismatic=0.3, floating=True,
                                 user_frames=0),
}


def _m_function(robot: Robot) -> Any:
    return next(f for f in build_functions(robot, []) if f.name == "joint_space_inertia")


def _source(robot: Robot, fn: Any, backend: str, suffix: str) -> str:
    """The generated file ending in `suffix`, of M (fn) alone: the file that holds its code."""
    files = generate_files(robot, backend, GenerateOptions(requests=()), functions=[fn])
    return next(text for name, text in files.items() if name.endswith(suffix))


def _assert_m_is_the_reference(robot: Robot, backend: str, rng: np.random.Generator,
                               states: int) -> None:
    """M, built alone at -O0, equal to the reference to 1e-9 relative on random q."""
    name = "joint_space_inertia"
    ffi, lib, fns = runner.compile_library(robot, backend, [], opt="-O0", flags=STRICT,
                                           only=[name])
    for _ in range(states):
        q = rng.uniform(-3, 3, robot.dof)
        got = runner.call(ffi, lib, fns[name], backend, sanitize(robot.name.lower()), {"q": q})
        want = np.asarray(reference(robot, "jsim", {"q": q.tolist()})["M"])
        assert np.max(np.abs(got["M"].reshape(want.shape) - want)) \
            <= 1e-9 * np.max(np.abs(want))


@pytest.mark.parametrize("key", list(ROBOTS))
def test_the_loop_is_used(key: str) -> None:
    fn = _m_function(ROBOTS[key])
    assert len(fn.loops) == 1 and len(fn.loops[0].entries) >= LOOP_MIN_ENTRIES
    assert "for (int dot_a = dot_lo[dot_r]" in _source(ROBOTS[key], fn, "c", "_dynamics.c")


@pytest.mark.parametrize("backend", ["c", "cpp"])
@pytest.mark.parametrize("key", list(ROBOTS))
def test_looped_m_equals_the_reference(key: str, backend: str) -> None:
    _assert_m_is_the_reference(ROBOTS[key], backend, np.random.default_rng(4), 3)


@pytest.mark.parametrize(("key", "backend"), [("floating tree", "c"), ("chain", "cpp")])
def test_looped_derivatives_equal_the_oracle(key: str, backend: str) -> None:
    """inverse_dynamics_derivatives' pair terms in five loops (built alone: with all the
    robot's functions and the FD derivatives, minutes more of gcc at -O1): each target once,
    the branched floating tree in C (C++ prints the same loops, its stores spelled apart),
    the chain in C++; the bits of C's loops and straight-line code on a chain below."""
    robot = ROBOTS[key]
    ffi, lib, fns = runner.compile_library(robot, backend, [], opt="-O0", flags=STRICT,
                                           derivatives=True,
                                           only=["inverse_dynamics_derivatives"])
    fn = fns["inverse_dynamics_derivatives"]
    assert len(fn.loops) == 5
    rng = np.random.default_rng(7)
    x = {a.name: rng.uniform(-1.5, 1.5, a.size) for a in fn.inputs}
    x["gravity"] = np.array([0.4, -0.3, -9.81])
    got = runner.call(ffi, lib, fn, backend, sanitize(robot.name.lower()), x)
    args = (x["q"], x["qd"], x["qdd"], x["gravity"], None, x.get("base_v"), x.get("base_a"))
    want = rnea_derivatives(prepare(robot), *args)
    for o in fn.outputs:
        ref = getattr(want, o.name)
        err = np.max(np.abs(got[o.name].reshape(ref.shape) - ref))
        assert err <= 1e-9 * np.max(np.abs(ref)), o.name


def test_looped_fd_derivatives_give_the_straight_line_bits() -> None:
    """forward_dynamics_derivatives' pair terms in four loops that fill B, the solves'
    right-hand sides (offset by the base's rows and columns): the bits of `--no-loops`'
    straight-line B, in C; C and C++ against the oracle. The shortest chain with them
    (91 pairs + 14 joints; each build 20 s at -O1, 4 s at -O0)."""
    robot = random_tree(14, seed=4, branching=0.0, prismatic=0.3, floating=True,
                        user_frames=0)
    name = "forward_dynamics_derivatives"
    rng = np.random.default_rng(8)
    x: dict[str, Any] = {}
    got = {}
    for backend, loops in (("c", True), ("c", False), ("cpp", True)):
        ffi, lib, fns = runner.compile_library(robot, backend, [], opt="-O0", flags=STRICT,
                                               derivatives=True, only=[name], loops=loops)
        fn = fns[name]
        assert fn.product is not None
        assert [lp.output for lp in fn.loops] == [fn.product.right.name] * 4
        x = x or {a.name: rng.uniform(-1.5, 1.5, a.size) for a in fn.inputs}
        x["gravity"] = np.array([0.4, -0.3, -9.81])
        got[backend, loops] = runner.call(ffi, lib, fn, backend, sanitize(robot.name.lower()),
                                          x)
    want = aba_derivatives(prepare(robot), x["q"], x["qd"], x["tau"], x["gravity"], None,
                           x.get("base_v"))
    refs = {"base_a": want.qdd[:6], "qdd": want.qdd[6:], "dqdd_dq": want.dqdd_dq,
            "dqdd_dqd": want.dqdd_dqd, "dqdd_dtau": want.dqdd_dtau}
    for o in fn.outputs:
        assert np.array_equal(got["c", True][o.name], got["c", False][o.name]), o.name
        ref = np.asarray(refs[o.name])
        for k in (("c", True), ("cpp", True)):
            err = np.max(np.abs(got[k][o.name].reshape(ref.shape) - ref))
            assert err <= 1e-9 * np.max(np.abs(ref)), (k, o.name)


def test_the_benchmarks_limit_counts_the_printed_operations() -> None:
    """What the bench's compile limit counts (printed_ops): the straight-line code, not
    the loops' operations (the solves', the pair terms'), their scratch arrays' stores
    counted instead; a function without loops: all of its operations."""
    robot = random_tree(14, seed=4, branching=0.0, prismatic=0.3, floating=True,
                        user_frames=0)
    fns = {f.name: f for f in build_functions(
        robot, [], derivatives=True, only={"inverse_dynamics", "forward_dynamics_derivatives"})}
    rnea = fns["inverse_dynamics"]
    assert not rnea.loops and rnea.product is None
    assert printed_ops(rnea) == rnea.counts["total"]
    fd = fns["forward_dynamics_derivatives"]
    assert fd.product is not None and len(fd.loops) == 4
    solves = sum(fd.product.counts().values())
    straight = fd.counts["total"] - solves  # the loops' entries' values among them
    assert 0 < printed_ops(fd) < straight
    assert printed_ops(replace(fd, loops=())) == straight


def test_the_loop_gives_the_bits_of_the_straight_line_code(tmp_path: Path) -> None:
    """kindsl.compile's batches run the straight-line code over vector lanes, one state
    the C function with its loops: the same bits (M's, and the derivatives'), on the
    shortest chain with both in loops (16 joints: 120 pairs of M; kindsl.compile
    builds every function, and the 20-joint chain's FD derivatives take a minute)."""
    robot = random_tree(16, seed=3, branching=0.0, prismatic=0.3, user_frames=0)
    assert _m_function(robot).loops
    dyn = kindsl.compile(robot, cache=tmp_path, opt="-O0", derivatives=True)
    q, qd, qdd = np.random.default_rng(5).uniform(-3, 3, (3, 7, robot.dof))
    batch = dyn.mass_matrix(q)
    derivatives = dyn.inverse_dynamics_derivatives(q, qd, qdd)
    for i in range(7):
        assert np.array_equal(batch[i], dyn.mass_matrix(q[i])), i
        one = dyn.inverse_dynamics_derivatives(q[i], qd[i], qdd[i])
        for a, b in zip(derivatives, one, strict=True):
            assert np.array_equal(a[i], b), i


def test_no_loops_writes_straight_line_code(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    model = tmp_path / "chain20.urdf"
    model.write_text(to_urdf(ROBOTS["chain"])[0])
    for flag, looped in (([], True), (["--no-loops"], False)):
        out = tmp_path / ("plain" if flag else "looped")
        rc = main(["generate", str(model), "--target", "cpp", *flag, "-o", str(out),
                   "--quiet"])
        capsys.readouterr()
        assert rc == 0
        impl = next(out.glob("*_impl.hpp")).read_text()
        assert ("for (int dot_c" in impl) == looped


def test_a_large_sparse_m_is_zero_filled_first() -> None:
    """A big tree's M has hundreds of constant zeros: C and C++ fill it with zeros before
    the code (the runner's outputs start as NaN, so an entry left unwritten shows)."""
    robot = random_tree(30, seed=5, branching=0.5, prismatic=0.2, user_frames=0)
    fn = _m_function(robot)
    assert fn.counts["total"] >= ZERO_FILL_MIN_OPS
    assert zero_entries(fn, "M") >= ZERO_FILL_MIN
    assert "M.setZero();" in _source(robot, fn, "cpp", "_impl.hpp")
    assert f"zero_k < {robot.dof * robot.dof}; ++zero_k) M[zero_k] = 0.0;" \
        in _source(robot, fn, "c", "_dynamics.c")
    want = np.asarray(reference(robot, "jsim", {"q": [0.3] * robot.dof})["M"])
    assert np.count_nonzero(want == 0.0) >= ZERO_FILL_MIN
    rng = np.random.default_rng(6)
    for backend in ("c", "cpp"):
        _assert_m_is_the_reference(robot, backend, rng, 1)


def test_one_helper_cuts_columns_into_runs() -> None:
    """A DotLoop row's columns and a solve's columns (its mask's set bits) are cut into
    runs [lo, hi) by one helper, common._runs (the solve's was a second, over a mask)."""
    assert _runs([0, 1, 2, 5, 7, 8]) == [(0, 3), (5, 6), (7, 9)]
    assert _runs(c for c in range(8) if 0b10110 >> c & 1) == [(1, 3), (4, 5)]
    assert _runs([]) == []

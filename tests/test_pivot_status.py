"""Functions that factor M (forward dynamics, the L^T L factor, M^-1) report a pivot that
is not positive, as a joint that moves no mass makes it: a status in C and C++, an
exception in Python (one state and batches), a status output in Octave."""

from __future__ import annotations

import importlib.util
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import kindsl
from kindsl.algorithms.guards import NonFiniteResult
from kindsl.backends import runner
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.codegen.functions import build_functions

MASSLESS = Path(__file__).resolve().parent / "data" / "massless_leaf.kindsl"
UR5 = Path(__file__).resolve().parents[1] / "examples" / "ur5" / "ur5.kindsl"
MESSAGE = r"pivot 3 \(joint 'j3'\) is not positive"


def test_factorising_functions_record_their_pivots() -> None:
    fns = {fn.name: fn for fn in build_functions(kindsl.load(MASSLESS), [])}
    # before: tracing the L^T L factor divided by the constant zero pivot (a traceback)
    for name in ("forward_dynamics", "inertia_factor", "inertia_inverse",
                 "forward_dynamics_fext"):
        assert fns[name].pivots[0][0] == 3, name  # the leaf's, first
    assert not fns["joint_space_inertia"].pivots and not fns["inverse_dynamics"].pivots


@pytest.mark.parametrize("backend", ["c", "cpp"])
def test_generated_status(backend: str) -> None:
    robot = kindsl.load(MASSLESS)
    ffi, lib, fns = runner.compile_library(robot, backend, [])
    args = {"q": [0.1, 0.2, 0.3], "qd": [0.0] * 3, "tau": [0.0] * 3, "gravity": [0, 0, -9.81],
            "params": [1.0], "__param_names__": ["m2"]}
    for name in ("forward_dynamics", "inertia_inverse"):
        with pytest.raises(NonFiniteResult, match=MESSAGE):
            runner.call(ffi, lib, fns[name], backend, "massless_leaf", args, robot)
    m = runner.call(ffi, lib, fns["joint_space_inertia"], backend, "massless_leaf", args)
    assert np.isfinite(m["M"]).all()


def test_headers_document_the_status() -> None:
    robot = kindsl.load(MASSLESS)
    c = generate_files(robot, "c", GenerateOptions())
    assert "int massless_leaf_forward_dynamics(" in c["massless_leaf_dynamics.h"]
    assert "@return 0 when the factorisation's every pivot is positive" in \
        c["massless_leaf_dynamics.h"]
    cpp = generate_files(robot, "cpp", GenerateOptions())
    assert "int forward_dynamics(" in cpp["massless_leaf_dynamics.hpp"]
    oct_ = generate_files(robot, "octave", GenerateOptions())
    fd = oct_["massless_leaf_forward_dynamics.m"]
    assert fd.startswith("function [qdd, status] = massless_leaf_forward_dynamics(")
    assert "status(~(pivot(1, :) > 0)) = 3;" in fd and "%     status (1 x N): 0 when" in fd


@pytest.mark.parametrize("backend", ["c", "python"])
def test_python_raises_on_a_singular_inertia(backend: str, tmp_path: Path) -> None:
    mod: Any = kindsl.compile(MASSLESS, backend=backend, native=False, cache=tmp_path)
    q = np.array([0.1, 0.2, 0.3])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning from the batch either
        for call in (lambda: mod.forward_dynamics(q, q, q), lambda: mod.inertia_factor(q),
                     lambda: mod.inertia_inverse(q)):
            with pytest.raises(mod.SingularInertiaError, match=MESSAGE) as e:
                call()
            assert e.value.joint == "j3" and e.value.row == 3 and e.value.state is None
        with pytest.raises(mod.SingularInertiaError, match="at state 0: " + MESSAGE) as e:
            mod.forward_dynamics(np.tile(q, (9, 1)), q, q)
        assert e.value.state == 0
    assert np.isfinite(mod.joint_space_inertia(q)).all()


def test_compiled_batch_names_the_first_failing_state(tmp_path: Path) -> None:
    mod: Any = kindsl.compile(MASSLESS, native=False, cache=tmp_path)
    q = np.zeros((2, 5, 3))
    with pytest.raises(mod.SingularInertiaError) as e:
        mod.inertia_inverse(q)
    assert e.value.state == (0, 0)


def test_compiled_single_state_non_finite_result(tmp_path: Path) -> None:
    # before: tau full of NaN, returned silently
    mod: Any = kindsl.compile(UR5, native=False, cache=tmp_path)
    q, qd = np.zeros(6), np.zeros(6)
    qd[3] = 1e308
    with pytest.raises(mod.NonFiniteResultError,
                       match=r"inverse_dynamics: the result is not finite \(tau\[0\] = nan\): "
                             r"the input qd\[3\] = 1e\+308 is too large"):
        mod.inverse_dynamics(q, qd, q)
    qd[3] = np.inf
    with pytest.raises(mod.NonFiniteResultError, match=r"the input qd\[3\] = inf is not finite"):
        mod.inverse_dynamics(q, qd, q)
    tau = mod.inverse_dynamics(np.zeros((2, 6)), np.stack([qd, qd]), q)  # batch: unchecked
    assert tau.shape == (2, 6) and not np.isfinite(tau).all()


def test_compiled_finite_check_warns_nothing(tmp_path: Path) -> None:
    # before: the check summed the outputs: "overflow encountered in reduce" on a finite
    # result, "invalid value encountered in reduce" on one holding inf and -inf
    mod: Any = kindsl.compile(UR5, native=False, cache=tmp_path)
    z, huge = np.zeros(6), np.zeros(6)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        huge[2] = 1e308
        assert np.isfinite(mod.inverse_dynamics(z, z, huge)).all()
        huge[:] = [0.0, 1e308, 0.0, 0.0, 0.0, 0.0]
        with pytest.raises(mod.NonFiniteResultError, match=r"the input tau\[1\] = 1e\+308"):
            mod.forward_dynamics(z, z, huge)


def _numpy_module(how: str, tmp_path: Path) -> Any:
    """The ur5's pure-NumPy module, from kindsl.compile or written by generate."""
    if how == "compile":
        return kindsl.compile(UR5, backend="python", cache=tmp_path)
    files = generate_files(kindsl.load(UR5), "python", GenerateOptions())
    (tmp_path / "ur5_dynamics.py").write_text(files["ur5_dynamics.py"])
    spec = importlib.util.spec_from_file_location("gen_pynum_ur5", tmp_path / "ur5_dynamics.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("how", ["compile", "generate"])
def test_numpy_single_state_non_finite_result(how: str, tmp_path: Path) -> None:
    # before: q[0] = inf raised math's "ValueError: math domain error", qd[3] = 1e200 and
    # a NaN gave NaN silently
    mod = _numpy_module(how, tmp_path)
    assert "One state's result is checked" in mod.__doc__ and "A batch is not" in mod.__doc__
    z, big, inf, nan = np.zeros(6), np.zeros(6), np.zeros(6), np.zeros(6)
    big[3], inf[0], nan[3] = 1e200, np.inf, np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning, one state or a batch
        with pytest.raises(mod.NonFiniteResultError,
                           match=r"^inverse_dynamics: the result is not finite \(tau\[0\] = "
                                 r"nan\): the input qd\[3\] = 1e\+200 is too large") as e:
            mod.inverse_dynamics(z, big, z)
        assert (e.value.function, e.value.output) == ("inverse_dynamics", "tau[0] = nan")
        for call in (lambda: mod.inverse_dynamics(inf, z, z),
                     lambda: mod.forward_dynamics(inf, z, z),
                     lambda: mod.forward_kinematics(inf),
                     lambda: mod.joint_space_inertia(np.roll(inf, 1), out=np.empty((6, 6)))):
            with pytest.raises(mod.NonFiniteResultError,
                               match=r"the input q\[[01]\] = inf is not finite"):
                call()
        with pytest.raises(mod.NonFiniteResultError, match=r"the input qd\[3\] = nan is not"):
            mod.forward_dynamics(z, nan, z)
        with pytest.raises(mod.NonFiniteResultError, match=r"the input gravity\[2\] = inf"):
            mod.inverse_dynamics(z, z, z, gravity=[0.0, 0.0, np.inf])
        # a batch is not checked: NaN or inf in the bad states' rows only
        tau = mod.inverse_dynamics(np.stack([inf, z, z]), np.stack([z, big, z]), z)
        assert not np.isfinite(tau[0]).all() and not np.isfinite(tau[1]).all()
        assert np.array_equal(tau[2], mod.inverse_dynamics(z, z, z))

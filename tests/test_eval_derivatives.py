"""`kindsl eval --algo id-derivatives|fd-derivatives`: the oracle's matrices as JSON (lists of
rows), equal to the oracle called directly and to Pinocchio's analytical derivatives
(computeRNEADerivatives, computeABADerivatives; a floating base's orientation columns
mapped as tests/test_derivatives_pinocchio.py maps them); bad input a clean error."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import kindsl
from codegen_helpers import DERIVATIVE_KEYS, STRICT, load_model
from kindsl.algorithms import evaluate
from kindsl.algorithms.derivatives import (
    aba_derivatives,
    coupled_aba_derivatives,
    coupled_rnea_derivatives,
    rnea_derivatives,
)
from kindsl.algorithms.guards import NonFiniteResult
from kindsl.algorithms.prepare import prepare
from kindsl.model.coupling import coupling
from kindsl.pinocchio_bridge import PinocchioReference, to_pinocchio
from test_codegen_backends import built
from test_codegen_mimic import mimic_tree
from test_derivatives_pinocchio import assert_close, with_base_columns
from test_eval_cli import HYQ, UR5, run

MASSLESS = str(Path(__file__).resolve().parent / "data/massless_leaf.kindsl")
ID_KEYS = ("dtau_dq", "dtau_dqd", "M")
FD_KEYS = ("dqdd_dq", "dqdd_dqd", "dqdd_dtau")


def derivatives(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
                args: list[str], state: dict[str, Any]) -> dict[str, np.ndarray]:
    rc, out, err = run(monkeypatch, capsys, args, state)
    assert rc == 0 and err == "", err
    return {k: np.array(v) for k, v in out.items() if k != "joints"}


def forces(robot: Any, link: int, f: np.ndarray) -> tuple[dict[str, list[float]], list[Any]]:
    """One external force on `link`: as eval's JSON reads it, and as the algorithms do."""
    per_link: list[Any] = [None] * len(robot.links)
    per_link[link] = f
    return {robot.links[link].name: f.tolist()}, per_link


def test_fixed_base_against_the_oracle_and_pinocchio(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    robot = kindsl.load(UR5)
    rng = np.random.default_rng(19)
    q, qd, qdd, tau = rng.uniform(-1, 1, size=(4, 6))
    fe_json, fe = forces(robot, 4, rng.normal(size=6))
    st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist(),
          "f_ext": fe_json}
    md, ref = prepare(robot), PinocchioReference(to_pinocchio(robot))
    out = derivatives(monkeypatch, capsys, [UR5, "--algo", "id-derivatives"], st)
    assert set(out) == set(ID_KEYS) and out["dtau_dq"].shape == (6, 6)
    d = rnea_derivatives(md, q, qd, qdd, f_ext=fe)
    for key in ID_KEYS:
        np.testing.assert_array_equal(out[key], getattr(d, key))
    for key, want in zip(ID_KEYS, ref.rnea_derivatives(q, qd, qdd, f_ext=fe), strict=True):
        assert_close(out[key], want, key)

    out = derivatives(monkeypatch, capsys, [UR5, "--algo", "fd-derivatives"], st)
    assert set(out) == {"qdd", *FD_KEYS}
    f = aba_derivatives(md, q, qd, tau, f_ext=fe)
    for key in ("qdd", *FD_KEYS):
        np.testing.assert_array_equal(out[key], getattr(f, key))
    for key, want in zip(FD_KEYS, ref.aba_derivatives(q, qd, tau, f_ext=fe), strict=True):
        assert_close(out[key], want, key)
    _, fd, _ = run(monkeypatch, capsys, [UR5, "--algo", "fd"], st)
    assert_close(out["qdd"], np.array(fd["qdd"]), "qdd", 1e-12)


def test_floating_base_against_the_oracle_and_pinocchio(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """hyq: base rows and columns first; Pinocchio's base-orientation columns are
    dtau_dgravity @ skew(g) for ID and, for FD, [0; skew(g); 0] (gravity in base
    coordinates only shifts the base's linear acceleration)."""
    robot = kindsl.load(HYQ)
    rng = np.random.default_rng(20)
    q, qd, qdd, tau = rng.uniform(-1, 1, size=(4, 12))
    bv, ba = rng.uniform(-1, 1, size=(2, 6))
    g = np.array([0.4, -0.3, -9.81])
    fe_json, fe = forces(robot, 3, rng.normal(size=6))
    st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist(),
          "base_velocity": bv.tolist(), "base_acceleration": ba.tolist(),
          "gravity": g.tolist(), "f_ext": fe_json}
    md, ref = prepare(robot), PinocchioReference(to_pinocchio(robot), g)
    out = derivatives(monkeypatch, capsys, [HYQ, "--algo", "id-derivatives"], st)
    assert set(out) == {*ID_KEYS, "dtau_dgravity"}
    assert out["dtau_dq"].shape == (18, 12) and out["dtau_dqd"].shape == (18, 18)
    d = rnea_derivatives(md, q, qd, qdd, g, fe, bv, ba)
    for key in (*ID_KEYS, "dtau_dgravity"):
        np.testing.assert_array_equal(out[key], getattr(d, key))
    dq, dv, m = ref.rnea_derivatives(q, qd, qdd, bv, ba, fe)
    assert_close(with_base_columns(out["dtau_dq"], out["dtau_dgravity"], g), dq, "dtau_dq")
    assert_close(out["dtau_dqd"], dv, "dtau_dqd")
    assert_close(out["M"], m, "M")

    out = derivatives(monkeypatch, capsys, [HYQ, "--algo", "fd-derivatives"], st)
    assert set(out) == {"base_acceleration", "qdd", *FD_KEYS}
    f = aba_derivatives(md, q, qd, tau, g, fe, bv)
    np.testing.assert_array_equal(np.concatenate([out["base_acceleration"], out["qdd"]]), f.qdd)
    for key in FD_KEYS:
        np.testing.assert_array_equal(out[key], getattr(f, key))
    shift = np.zeros((18, 3))
    shift[3:6] = np.eye(3)
    np.testing.assert_allclose(f.dqdd_dgravity, shift, atol=1e-12)
    dq, dv, minv = ref.aba_derivatives(q, qd, tau, bv, fe)
    assert_close(with_base_columns(out["dqdd_dq"], shift, g), dq, "dqdd_dq")
    assert_close(out["dqdd_dqd"], dv, "dqdd_dqd")
    assert_close(out["dqdd_dtau"], minv[:, 6:], "dqdd_dtau")


@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_mimic_joints_over_the_independent_coordinates(floating: bool) -> None:
    robot = mimic_tree(floating)
    c, md = coupling(robot), prepare(robot)
    k, nb = len(c.independent), 6 if floating else 0
    rng = np.random.default_rng(21)
    q, qd, qdd, tau = rng.uniform(-1, 1, size=(4, k))
    st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist()}
    bv = ba = None
    if floating:
        bv, ba = rng.uniform(-1, 1, size=(2, 6))
        st |= {"base_velocity": bv.tolist(), "base_acceleration": ba.tolist()}
    out = evaluate(robot, "id-derivatives", st)
    assert len(out["joints"]) == k and np.shape(out["dtau_dq"]) == (nb + k, k)
    d = coupled_rnea_derivatives(md, c, q, qd, qdd, base_velocity=bv, base_acceleration=ba)
    for key in ID_KEYS:
        np.testing.assert_array_equal(out[key], getattr(d, key))
    out = evaluate(robot, "fd-derivatives", st)
    f = coupled_aba_derivatives(md, c, q, qd, tau, base_velocity=bv)
    for key in FD_KEYS:
        np.testing.assert_array_equal(out[key], getattr(f, key))
    np.testing.assert_array_equal(out["qdd"], f.qdd[nb:])


def test_bad_input_is_a_clean_error(monkeypatch: pytest.MonkeyPatch,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, err = run(monkeypatch, capsys, [UR5, "--algo", "id-derivatives"], {"q": [0] * 6,
                                                                                 "qd": [0] * 6})
    assert rc == 2 and out == "" and "'id-derivatives' needs 'qdd'" in err
    rc, out, err = run(monkeypatch, capsys, [UR5, "--algo", "fd-derivatives"],
                       {"q": [0] * 6, "qd": [0] * 6, "tau": [0] * 6,
                        "f_ext": {"nowhere": [0] * 6}})
    assert rc == 2 and "'f_ext': unknown link 'nowhere'" in err
    rc, out, err = run(monkeypatch, capsys, [MASSLESS, "--algo", "fd-derivatives"],
                       {"q": [0] * 3, "qd": [0] * 3, "tau": [0] * 3})
    assert rc == 1 and out == "" and "massless_leaf.kindsl:" in err and "j3" in err
    big = {"q": [0] * 6, "qd": [1e200] * 6, "qdd": [0] * 6, "tau": [0] * 6}
    for algo in ("id-derivatives", "fd-derivatives"):
        rc, out, err = run(monkeypatch, capsys, [UR5, "--algo", algo], big)
        assert rc == 1 and out == "" and f"{algo}: the result is not finite" in err
        assert "qd[0] is 1e+200, too large" in err and "Traceback" not in err


def test_a_coordinate_that_overflows_into_sin_is_a_clean_error() -> None:
    """A mimic joint's coordinate (2 q + offset) overflows to inf, which math.sin refuses
    (ValueError), plain ID's and the duals' alike: a non-finite result, not a traceback."""
    robot = mimic_tree(False)
    k = len(coupling(robot).independent)
    st = {"q": [1.7e308] * k, "qd": [0.0] * k, "qdd": [0.0] * k, "tau": [0.0] * k}
    for algo in ("id", "id-derivatives", "fd-derivatives"):
        with pytest.raises(NonFiniteResult, match=f"{algo}: the result is not finite"):
            evaluate(robot, algo, st)


@pytest.mark.parametrize(("key", "backend"), [("ur5", "cpp"), ("hyq", "c")])
def test_generated_code_agrees_with_the_reference(key: str, backend: str, tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """inverse_dynamics_derivatives[_fext] and forward_dynamics_derivatives[_fext] through
    eval's backends: the reference's keys, shapes and numbers (to 1e-9). One backend per
    robot (7-30 s each to compile on 2 loaded cores): ur5's C++ is test_codegen_backends'
    build (in one pytest process compiled once), hyq's C the suite's one build of a real
    floating robot's derivatives, with the fewest other functions."""
    from kindsl.backends.runner import evaluate as backend_evaluate

    monkeypatch.setenv("KINDSL_CACHE", str(tmp_path / "cache"))  # run alone: a build here
    if key in DERIVATIVE_KEYS:
        c = built(key, backend)
        robot, build = c["robot"], (c["requests"], c["opt"], STRICT)
    else:
        robot, build = load_model(key), ([], "-O0", ())  # values only: -O1's bits, less gcc
    rng = np.random.default_rng(22)
    n = robot.dof
    q, qd, qdd, tau = rng.uniform(-1, 1, size=(4, n))
    st: dict[str, Any] = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(),
                          "tau": tau.tolist(), "gravity": [0.3, -0.2, -9.81]}
    if robot.floating:
        st |= {"base_velocity": rng.uniform(-1, 1, 6).tolist(),
               "base_acceleration": rng.uniform(-1, 1, 6).tolist()}
    with_force = {**st, "f_ext": forces(robot, 2, rng.normal(size=6))[0]}
    for state in (st, with_force):
        for algo in ("id-derivatives", "fd-derivatives"):
            want = evaluate(robot, algo, state)
            got = backend_evaluate(robot, algo, state, None, backend, *build)
            assert list(got) == list(want) and got["joints"] == want["joints"], algo
            for key in list(want)[1:]:
                assert_close(np.array(got[key]), np.array(want[key]), f"{algo} {key}")


def test_a_robot_too_big_for_the_generated_derivatives_is_told_so() -> None:
    """Above DENSE_MAX_COORDS the derivatives are not generated: the backends say so and
    point at the reference, instead of a KeyError (here without compiling: no functions)."""
    from kindsl.algorithms.state import StateError, parse_state
    from kindsl.backends.runner import _results

    robot = kindsl.load(UR5)
    st = parse_state(robot, "id-derivatives", {"q": [0] * 6, "qd": [0] * 6, "qdd": [0] * 6})
    with pytest.raises(StateError, match=r"no inverse_dynamics_derivatives .*--backend "
                                         r"reference"):
        _results(robot, "id-derivatives", st, {}, lambda name: {})

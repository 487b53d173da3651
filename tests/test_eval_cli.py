"""`kindsl eval`: JSON in, JSON out, on the example models, checked against Pinocchio;
bad input gives a clear message and a non-zero exit code."""

from __future__ import annotations

import io
import json
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import kindsl
from kindsl.cli import main
from kindsl.loader import load_with_diagnostics
from kindsl.pinocchio_bridge import PinocchioReference, to_pinocchio

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
UR5 = str(EXAMPLES / "ur5/ur5.kindsl")
HYQ = str(EXAMPLES / "hyq/test_hyq.kindsl")
FANCY = str(EXAMPLES / "fancy/fancy.kindsl")


def run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], args: list[str],
        state: Any) -> tuple[int, Any, str]:
    text = state if isinstance(state, str) else json.dumps(state)
    monkeypatch.setattr(sys, "stdin", io.StringIO(text))
    rc = main(["eval", *args])
    out, err = capsys.readouterr()
    return rc, (json.loads(out) if rc == 0 else out), err


def close(a: Any, b: Any, rtol: float = 1e-9) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(
        np.abs(a - b).max() <= rtol * max(1.0, float(np.abs(b).max())))


@pytest.fixture
def state() -> dict[str, list[float]]:
    rng = np.random.default_rng(0)
    q, qd, qdd, tau = rng.normal(size=(4, 6)).tolist()
    return {"q": q, "qd": qd, "qdd": qdd, "tau": tau}


def test_fixed_base_algorithms(monkeypatch: pytest.MonkeyPatch,
                               capsys: pytest.CaptureFixture[str],
                               state: dict[str, list[float]]) -> None:
    robot = kindsl.load(UR5)
    ref = PinocchioReference(to_pinocchio(robot))
    q, qd, qdd, tau = (state[k] for k in ("q", "qd", "qdd", "tau"))
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "id"], state)
    assert rc == 0
    assert out["joints"] == [j.name for j in robot.joints]
    assert close(out["tau"], ref.inverse_dynamics(q, qd, qdd)[1])
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "fd"], state)
    assert close(out["qdd"], ref.forward_dynamics(q, qd, tau)[1])
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "jsim"], state)
    assert close(out["M"], ref.mass_matrix(q))
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "nonlinear"], state)
    assert close(out["tau"], ref.nonlinear(q, qd)[1])
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "gravity"], {"q": q})
    assert close(out["tau"], ref.nonlinear(q, np.zeros(6))[1])
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "fk"], {"q": q})
    assert set(out["poses"]) == set(robot.frame_names())
    for name, t in out["poses"].items():
        assert close(t, ref.frame_pose(q, name))
    frames = ["fr_shoulder", "fr_wrist_3"]
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "transform"], {"q": q, "frames": frames})
    expect = np.linalg.solve(ref.frame_pose(q, frames[0]), ref.frame_pose(q, frames[1]))
    assert close(out["X"], expect)
    rc, out, _ = run(monkeypatch, capsys, [UR5, "--algo", "jacobian"], {"q": q, "frames": frames})
    assert close(out["J"], ref.jacobian(q, *frames))


def test_gravity_input(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
                       state: dict[str, list[float]]) -> None:
    _, default, _ = run(monkeypatch, capsys, [UR5, "--algo", "id"], state)
    _, same, _ = run(monkeypatch, capsys, [UR5, "--algo", "id"],
                     {**state, "gravity": [0, 0, -9.81]})
    _, other, _ = run(monkeypatch, capsys, [UR5, "--algo", "id"],
                      {**state, "gravity": [1.0, 2.0, 3.0]})
    assert default["tau"] == same["tau"]
    ref = PinocchioReference(to_pinocchio(kindsl.load(UR5)), (1.0, 2.0, 3.0))
    assert close(other["tau"], ref.inverse_dynamics(state["q"], state["qd"], state["qdd"])[1])


def test_floating_base(monkeypatch: pytest.MonkeyPatch,
                       capsys: pytest.CaptureFixture[str]) -> None:
    robot = kindsl.load(HYQ)
    ref = PinocchioReference(to_pinocchio(robot))
    rng = np.random.default_rng(1)
    q, qd, qdd, tau = rng.normal(size=(4, 12))
    bv, ba = rng.normal(size=(2, 6))
    st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist(),
          "base_velocity": bv.tolist(), "base_acceleration": ba.tolist()}
    rc, out, _ = run(monkeypatch, capsys, [HYQ, "--algo", "id"], st)
    w, t = ref.inverse_dynamics(q, qd, qdd, bv, ba)
    assert rc == 0 and close(out["base_wrench"], w) and close(out["tau"], t)
    rc, out, _ = run(monkeypatch, capsys, [HYQ, "--algo", "jsim"], st)
    m = ref.mass_matrix(q)
    assert np.asarray(out["M"]).shape == (18, 18) and close(out["M"], m)
    rc, out, _ = run(monkeypatch, capsys, [HYQ, "--algo", "fd"], st)
    a, acc = ref.forward_dynamics(q, qd, tau, bv)
    assert close(out["base_acceleration"], a) and close(out["qdd"], acc)
    rc, out, _ = run(monkeypatch, capsys, [HYQ, "--algo", "id-hybrid"], st)
    hb, hj = ref.nonlinear(q, qd, bv)
    a = -np.linalg.solve(m[:6, :6], m[:6, 6:] @ qdd + hb)
    assert close(out["base_acceleration"], a)
    assert close(out["tau"], m[6:, :6] @ a + m[6:, 6:] @ qdd + hj)
    rc, out, _ = run(monkeypatch, capsys, [HYQ, "--algo", "nonlinear"], st)
    assert close(out["base_wrench"], hb) and close(out["tau"], hj)


def test_runtime_parameter(monkeypatch: pytest.MonkeyPatch,
                           capsys: pytest.CaptureFixture[str]) -> None:
    robot = kindsl.load(FANCY)
    st = {"q": [0.1, 0.2, 0.3, 0.4, 0.5], "qd": [0.5] * 5, "qdd": [1.0] * 5}
    _, default, _ = run(monkeypatch, capsys, [FANCY, "--algo", "id"], st)
    rc, changed, _ = run(monkeypatch, capsys, [FANCY, "--algo", "id", "--param", "m1=1.2",
                                               "--param", "ll=0.5"], st)
    assert rc == 0 and not close(default["tau"], changed["tau"], 1e-3)
    ref = PinocchioReference(to_pinocchio(robot, {"m1": 1.2, "ll": 0.5}))
    assert close(changed["tau"], ref.inverse_dynamics(st["q"], st["qd"], st["qdd"])[1])


@pytest.mark.parametrize(("args", "state", "message"), [
    ([UR5, "--algo", "id"], "{\"q\": [1, 2", "invalid JSON"),
    ([UR5, "--algo", "id"], "[1, 2]", "must be a JSON object"),
    ([UR5, "--algo", "id"], {"q": [0] * 5, "qd": [0] * 6, "qdd": [0] * 6},
     "'q' has 5 entries, expected 6"),
    ([UR5, "--algo", "id"], {"q": [0] * 6, "qd": [0] * 6}, "'id' needs 'qdd'"),
    ([UR5, "--algo", "id"], {"q": [0] * 6, "qd": [0] * 6, "qdd": [0, 0, "x", 0, 0, 0]},
     "'qdd'[2] is \"x\""),
    ([UR5, "--algo", "fk"], {"q": [0] * 6, "qdot": [0] * 6}, "unknown key 'qdot'"),
    ([UR5, "--algo", "transform"], {"q": [0] * 6, "frames": ["fr_shoulder", "fr_wrist3"]},
     "unknown frame 'fr_wrist3' (did you mean 'fr_wrist_3'?)"),
    ([UR5, "--algo", "jacobian"], {"q": [0] * 6, "frames": "fr_shoulder"},
     "'frames' must be a list of two frame names"),
    ([UR5, "--algo", "id-hybrid"], {"q": [0] * 6, "qd": [0] * 6, "qdd": [0] * 6},
     "needs a floating base"),
    ([UR5, "--algo", "fk"], {"q": [0] * 6, "base_velocity": [0] * 6}, "has a fixed base"),
    ([HYQ, "--algo", "id"], {"q": [0] * 12, "qd": [0] * 12, "qdd": [0] * 12,
                             "base_acceleration": [0] * 3},
     "'base_acceleration' has 3 entries, expected 6"),
    ([FANCY, "--algo", "fk", "--param", "m2=3"], {"q": [0] * 5}, "unknown parameter 'm2'"),
    ([FANCY, "--algo", "fk", "--param", "m1"], {"q": [0] * 5}, "expected NAME=VALUE"),
    ([FANCY, "--algo", "fk", "--param", "m1=heavy"], {"q": [0] * 5}, "is not a number"),
])
def test_bad_input(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
                   args: list[str], state: Any, message: str) -> None:
    rc, out, err = run(monkeypatch, capsys, args, state)
    assert rc != 0
    assert out == ""
    assert message in err and "Traceback" not in err


ZEROS5 = ", 0, 0, 0, 0, 0]}"


@pytest.mark.parametrize(("state", "message"), [
    ('{"q": [' + "1" * 400 + ZEROS5, "<stdin>:1:8: invalid JSON: the number 111111111111"
     "...111111 (400 characters) is too large for a double"),  # was OverflowError
    ('{"q": [' + "7" * 5000 + ZEROS5, "<stdin>:1:8: invalid JSON: the number"),  # ValueError
    ('{"q": [-1e400' + ZEROS5, "<stdin>:1:8: invalid JSON: the number -1e400 is too large"),
    ("[" * 100000, "<stdin>:1:65: invalid JSON: nested more than 64 deep"),  # RecursionError
    ('{"q":\n  ' + "[" * 63 + "]" * 63 + "}", "'q' has 1 entries, expected 6"),
    ('{"q":\n  ' + "[" * 64 + "]" * 64 + "}", "<stdin>:2:66: invalid JSON: nested more"),
    ('{"q": ["' + "[" * 100 + '"' + ZEROS5, "'q'[0] is \"[[[["),  # brackets in a string
    ('{"q": [0, "' + "[" * 100, "<stdin>:1:11: invalid JSON: Unterminated string"),
])
def test_state_json_out_of_bounds(monkeypatch: pytest.MonkeyPatch,
                                  capsys: pytest.CaptureFixture[str], state: str,
                                  message: str) -> None:
    rc, out, err = run(monkeypatch, capsys, [UR5, "--algo", "fk"], state)
    assert (rc, out) == (2, "")
    assert err.startswith("kindsl eval: error: ") and message in err, err


def test_state_not_utf8(monkeypatch: pytest.MonkeyPatch,
                        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b'{"q": [\xff]}'), "utf-8"))
    assert main(["eval", UR5, "--algo", "fk"]) == 2
    assert "<stdin>: not UTF-8 text (byte 0xff)" in capsys.readouterr().err


def test_bad_model_file(monkeypatch: pytest.MonkeyPatch,
                        capsys: pytest.CaptureFixture[str]) -> None:
    bad = str(EXAMPLES / "irb4600/testirb4600.kindsl")  # link6's impossible inertia
    rc, out, err = run(monkeypatch, capsys, [bad, "--algo", "fk"], {"q": [0] * 6})
    assert rc == 1 and out == "" and "testirb4600.kindsl:" in err and "link6" in err


def test_missing_backend(monkeypatch: pytest.MonkeyPatch,
                         capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "kindsl.backends.runner", None)  # import fails
    rc, out, err = run(monkeypatch, capsys, [UR5, "--algo", "fk", "--backend", "c"],
                       {"q": [0] * 6})
    assert rc != 0 and out == "" and "backend 'c' not available" in err


def test_command_line_end_to_end() -> None:
    """The real entry point, through a pipe."""
    proc = subprocess.run([sys.executable, "-m", "kindsl.cli", "eval", UR5, "--algo",
                           "gravity"], input=json.dumps({"q": [0.0] * 6}),
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["joints"][0] == "shoulder_pan" and len(out["tau"]) == 6
    proc = subprocess.run([sys.executable, "-m", "kindsl.cli", "eval", UR5, "--algo", "id"],
                          input="not json", capture_output=True, text=True, check=False)
    assert proc.returncode != 0 and "invalid JSON" in proc.stderr and proc.stdout == ""


def test_mimic_joints_against_pinocchio(monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    """--mimic: q holds the independent coordinates; Pinocchio's own mimic model agrees."""
    import pinocchio as pin

    from urdf_helpers import erd

    path = str(erd("panda_description/urdf/panda.urdf"))
    model = pin.buildModelFromUrdf(path, mimic=True)
    data = model.createData()
    rng = np.random.default_rng(4)
    q, qd, qdd, tau = (rng.uniform(-1, 1, model.nv) for _ in range(4))
    st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist()}
    rc, out, err = run(monkeypatch, capsys, [path, "--mimic", "--algo", "id"], st)
    assert rc == 0, err
    order = [model.idx_vs[model.getJointId(name)] for name in out["joints"]]
    assert len(order) == model.nv
    qp, vp, ap, tp = (np.zeros(model.nv) for _ in range(4))
    qp[order], vp[order], ap[order], tp[order] = q, qd, qdd, tau
    assert close(out["tau"], pin.rnea(model, data, qp, vp, ap)[order])
    _, out, _ = run(monkeypatch, capsys, [path, "--mimic", "--algo", "jsim"], st)
    m = pin.crba(model, data, qp)
    m = np.triu(m) + np.triu(m, 1).T
    assert close(out["M"], m[np.ix_(order, order)])
    _, out, _ = run(monkeypatch, capsys, [path, "--mimic", "--algo", "fd"], st)
    h = pin.nonLinearEffects(model, data, qp, vp)  # Pinocchio's ABA refuses mimic joints
    assert close(out["qdd"], np.linalg.solve(m, tp - h)[order], 1e-8)
    _, out, _ = run(monkeypatch, capsys, [path, "--mimic", "--algo", "gravity"], st)
    assert close(out["tau"], pin.computeGeneralizedGravity(model, data, qp)[order])


def test_mimic_floating_base_by_the_chain_rule() -> None:
    """A floating random tree with a coupled joint: eval's coupled results equal
    G^T (Pinocchio's uncoupled results) G, and FD, ID and id-hybrid agree."""
    import dataclasses

    from kindsl.algorithms import evaluate
    from kindsl.model import Robot
    from kindsl.model.coupling import coupling
    from kindsl.model.random_tree import random_tree
    from kindsl.model.robot import Mimic

    base = random_tree(9, seed=8, floating=True, branching=0.4, prismatic=0.3)
    joints = [dataclasses.replace(j, mimic=Mimic("joint2", -1.5, 0.2)) if j.name == "joint6"
              else j for j in base.joints]
    robot = Robot.build(base.name, base.base, list(base.links[1:]), joints, floating=True)
    c = coupling(robot)
    g6 = c.with_base()
    ref = PinocchioReference(to_pinocchio(robot))
    rng = np.random.default_rng(8)
    k = len(c.independent)
    q, qd, qdd, tau = rng.normal(size=(4, k))
    bv, ba = rng.normal(size=(2, 6))
    st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist(),
          "base_velocity": bv.tolist(), "base_acceleration": ba.tolist()}
    out = evaluate(robot, "id", st)
    assert "joint6" not in out["joints"] and len(out["joints"]) == k
    w, t = ref.inverse_dynamics(c.q_full(q), c.v_full(qd), c.v_full(qdd), bv, ba)
    assert close(out["base_wrench"] + out["tau"], g6.T @ np.concatenate([w, t]))
    m = evaluate(robot, "jsim", st)["M"]
    assert close(m, g6.T @ ref.mass_matrix(c.q_full(q)) @ g6)
    fd = evaluate(robot, "fd", st)
    back = evaluate(robot, "id", {**st, "qdd": fd["qdd"], "base_acceleration":
                                  fd["base_acceleration"]})
    assert close(back["base_wrench"], np.zeros(6), 1e-8 * max(1.0, np.abs(w).max()))
    assert close(back["tau"], tau, 1e-8)
    hyb = evaluate(robot, "id-hybrid", {**st, "qdd": fd["qdd"]})
    assert close(hyb["base_acceleration"], fd["base_acceleration"], 1e-8)
    assert close(hyb["tau"], tau, 1e-8)
    j = evaluate(robot, "jacobian", {**st, "frames": ["base", "link9"]})["J"]
    jf = ref.jacobian(c.q_full(q), "base", "link9")
    assert close(j, jf @ c.matrix)


MASSLESS = str(Path(__file__).resolve().parent / "data/massless_leaf.kindsl")
FANCY_STATE = {"q": [0.1, 0.2, 0.3, 0.4, 0.5], "qd": [0.5] * 5, "qdd": [1.0] * 5,
               "tau": [1.0] * 5}


@pytest.mark.parametrize(("value", "where", "message"), [
    ("nan", "fancy.kindsl:25:16:", "parameter 'm1' is given as nan: expected a finite number"),
    ("inf", "fancy.kindsl:25:16:", "parameter 'm1' is given as inf"),
    ("1e400", "fancy.kindsl:25:16:", "parameter 'm1' is given as inf"),
    ("-1", "fancy.kindsl:24:5:", "the mass of 'link1' is negative (-1.0), with parameter m1"),
])
def test_parameter_values_are_checked_like_the_files(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], value: str,
        where: str, message: str) -> None:
    # before: NaN in the JSON (or a silent negative mass) with exit 0
    rc, out, err = run(monkeypatch, capsys, [FANCY, "--algo", "id", "--param", f"m1={value}"],
                       FANCY_STATE)
    assert rc == 1 and out == "" and where in err and message in err, err
    assert "Traceback" not in err
    # only the negative mass is lifted by an option, and says which
    assert ("note: with --allow-nonphysical, the error above" in err) == (value == "-1")


def test_negative_mass_parameter_allowed_as_asked(monkeypatch: pytest.MonkeyPatch,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(monkeypatch, capsys, [FANCY, "--algo", "jsim", "--param", "m1=-1",
                                           "--allow-nonphysical"], FANCY_STATE)
    assert rc == 0 and np.isfinite(out["M"]).all()


@pytest.mark.parametrize("backend", ["reference", "c"])
def test_non_finite_result_is_an_error(monkeypatch: pytest.MonkeyPatch,
                                       capsys: pytest.CaptureFixture[str],
                                       backend: str) -> None:
    # before: {"tau": [NaN, ...]} with exit 0, and numpy RuntimeWarnings on stderr
    st = {"q": [0.0] * 6, "qd": [0.0, 0.0, 0.0, 1e308, 0.0, 0.0], "qdd": [0.0] * 6}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rc, out, err = run(monkeypatch, capsys, [UR5, "--algo", "id", "--backend", backend], st)
    assert rc == 1 and out == "", err
    assert "id: the result is not finite (tau[" in err
    assert "qd[3] is 1e+308, too large" in err and "Warning" not in err


def test_model_values_that_overflow(monkeypatch: pytest.MonkeyPatch,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    st = {"q": [0.1, 0.2, 0.3, 0.4, 0.5], "qd": [0.0] * 5, "qdd": [0.0] * 5}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rc, out, err = run(monkeypatch, capsys, [FANCY, "--algo", "jsim", "--param", "ll=1e200"],
                           st)
    assert rc == 1 and out == "" and "the result is not finite" in err
    assert "parameter ll is 1e+200, too large" in err


@pytest.mark.parametrize("backend", ["reference", "c"])
def test_forward_dynamics_of_a_joint_that_moves_no_mass(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        backend: str) -> None:
    # before: {"qdd": [NaN, NaN, NaN]} with exit 0 and numpy warnings
    st = {"q": [0.1, 0.2, 0.3], "qd": [0.0] * 3, "tau": [0.0] * 3}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rc, out, err = run(monkeypatch, capsys, [MASSLESS, "--algo", "fd", "--backend", backend],
                           st)
    assert rc == 1 and out == ""
    assert "massless_leaf.kindsl:48:9: error: joint 'j3' moves no mass" in err
    _, diags = load_with_diagnostics(MASSLESS)
    assert next(d.message for d in diags if d.code == "massless-joint") in err  # check's words
    rc, out, err = run(monkeypatch, capsys, [MASSLESS, "--algo", "fd", "--param", "m2=0"], st)
    assert rc == 1 and "joint 'j2' moves no mass (nor do the joints below it: j3)" in err
    rc, out, _ = run(monkeypatch, capsys, [MASSLESS, "--algo", "jsim"], st)
    assert rc == 0 and out["M"][2] == [0.0, 0.0, 0.0]

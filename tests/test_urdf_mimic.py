"""Mimic joints coupled (LoadOptions.mimic): q_mimic = multiplier * q + offset.

Against Pinocchio's own mimic support where it has it (panda, baxter), and on
talos by the chain rule against Pinocchio's uncoupled model (Pinocchio 4.1
refuses talos_full_v2 with mimic=True: its depth-first order reaches a
gripper's mimic joints before the joint they follow)."""

from __future__ import annotations

import numpy as np
import pytest

from kindsl.algorithms.aba import aba
from kindsl.algorithms.crba import crba
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea
from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from kindsl.model import Robot
from kindsl.model.coupling import coupling, reduce_matrix, reduce_vector
from urdf_helpers import UNIT_INERTIAL, assert_close, erd

TALOS = "talos_data/robots/talos_full_v2.urdf"


def coupled(robot: Robot, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray]:
    c = coupling(robot)
    md = prepare(robot)
    tau = reduce_vector(c, rnea(md, c.q_full(q), c.v_full(qd), c.v_full(qdd)))
    return tau, reduce_matrix(c, crba(md, c.q_full(q)))


@pytest.mark.parametrize("rel", ["panda_description/urdf/panda.urdf",
                                 "baxter_description/urdf/baxter.urdf"])
def test_coupled_equals_pinocchio_mimic(rel: str) -> None:
    import pinocchio as pin

    robot, ds = load_urdf(erd(rel), LoadOptions(mimic=True))
    assert robot is not None and not [d for d in ds if d.code == "urdf-mimic-independent"]
    c = coupling(robot)
    model = pin.buildModelFromUrdf(str(erd(rel)), mimic=True)
    data = model.createData()
    assert len(c.independent) == model.nv < robot.dof
    names = list(model.names)
    order = [model.idx_vs[names.index(robot.joints[i].name)] for i in c.independent]
    rng = np.random.default_rng(11)
    q, qd, qdd = (rng.uniform(-1.0, 1.0, model.nv) for _ in range(3))
    qp, vp, ap = np.zeros(model.nq), np.zeros(model.nv), np.zeros(model.nv)
    qp[order], vp[order], ap[order] = q, qd, qdd
    tau, m = coupled(robot, q, qd, qdd)
    assert_close(tau, pin.rnea(model, data, qp, vp, ap)[order], "inverse dynamics")
    mp = pin.crba(model, data, qp)
    mp = np.triu(mp) + np.triu(mp, 1).T
    assert_close(m, mp[np.ix_(order, order)], "inertia matrix")


@pytest.fixture(scope="module")
def talos() -> tuple[Robot, Robot]:
    full, _ = load_urdf(erd(TALOS), LoadOptions())
    mimic, ds = load_urdf(erd(TALOS), LoadOptions(mimic=True))
    assert full is not None and mimic is not None
    assert not [d for d in ds if d.code.startswith("urdf-mimic")]
    return full, mimic


def test_talos_coupling(talos: tuple[Robot, Robot]) -> None:
    _, robot = talos
    mimics = {j.name: j.mimic for j in robot.joints if j.mimic is not None}
    assert len(mimics) == 12 and robot.dof == 44
    m = mimics["gripper_left_fingertip_1_joint"]
    assert m is not None and (m.joint, m.multiplier, m.offset) == ("gripper_left_joint", -1.0, 0.0)
    c = coupling(robot)
    assert c.matrix.shape == (44, 32)
    j = robot.joint_index("gripper_left_fingertip_1_joint")
    assert c.matrix[j, c.independent.index(robot.joint_index("gripper_left_joint"))] == -1.0


def test_talos_coupled_equals_pinocchio_by_chain_rule(talos: tuple[Robot, Robot]) -> None:
    import pinocchio as pin

    full, robot = talos
    c = coupling(robot)
    k = len(c.independent)
    rng = np.random.default_rng(5)
    q, qd, qdd = (rng.uniform(-1.0, 1.0, k) for _ in range(3))
    tau, m = coupled(robot, q, qd, qdd)
    model = pin.buildModelFromUrdf(str(erd(TALOS)))
    data = model.createData()
    # Pinocchio's q order is ours (checked in test_urdf_import)
    qf, vf, af = c.q_full(q), c.v_full(qd), c.v_full(qdd)
    mat = c.matrix
    assert_close(tau, mat.T @ pin.rnea(model, data, qf, vf, af), "inverse dynamics")
    mp = pin.crba(model, data, qf)
    mp = np.triu(mp) + np.triu(mp, 1).T
    assert_close(m, mat.T @ mp @ mat, "inertia matrix")
    # forward dynamics of the coupled model: M qdd = tau - G^T h(q, qd)
    md = prepare(full)
    h = reduce_vector(c, rnea(md, qf, vf, np.zeros(robot.dof)))
    qdd_back = np.linalg.solve(m, tau - h)
    assert_close(qdd_back, qdd, "forward dynamics")
    # and the coupled motion solves the full dynamics when each mimic joint is driven
    # by its share: the full FD with tau_full = ID_full reproduces G qdd
    tau_full = rnea(md, qf, vf, af)
    assert_close(aba(md, qf, vf, tau_full), af, "full forward dynamics")


def test_mimic_offsets_and_chains(tmp_path) -> None:  # type: ignore[no-untyped-def]
    body = UNIT_INERTIAL
    text = f"""<robot name="m">
  <link name="b"/>
  <link name="l1">{body}</link>
  <link name="l2">{body}</link>
  <link name="l3">{body}</link>
  <joint name="a" type="continuous"><parent link="b"/><child link="l1"/></joint>
  <joint name="b2" type="continuous"><parent link="l1"/><child link="l2"/>
    <mimic joint="a" multiplier="2" offset="0.5"/></joint>
  <joint name="c" type="continuous"><parent link="l2"/><child link="l3"/>
    <mimic joint="b2" multiplier="-3" offset="0.25"/></joint>
</robot>"""
    path = tmp_path / "m.urdf"
    path.write_text(text)
    robot, _ = load_urdf(path, LoadOptions(mimic=True))
    assert robot is not None
    c = coupling(robot)
    assert c.independent == (0,)
    # c = -3 (2 a + 0.5) + 0.25 = -6 a - 1.25
    assert np.allclose(c.q_full(np.array([0.1])), [0.1, 0.7, -1.85])


def test_reference_evaluate_couples_talos(talos: tuple[Robot, Robot]) -> None:
    """`kindsl eval --mimic` on talos: the reference's coupled ID, M and FD equal
    Pinocchio's by the chain rule."""
    import pinocchio as pin

    from kindsl.algorithms import evaluate

    _, robot = talos
    c = coupling(robot)
    rng = np.random.default_rng(8)
    q, qd, qdd, tau = (rng.uniform(-1.0, 1.0, len(c.independent)) for _ in range(4))
    inputs = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "tau": tau.tolist()}
    model = pin.buildModelFromUrdf(str(erd(TALOS)))
    data = model.createData()
    qf, vf, af = c.q_full(q), c.v_full(qd), c.v_full(qdd)
    out = evaluate(robot, "id", inputs)
    assert out["joints"] == [robot.joints[i].name for i in c.independent]
    assert_close(np.array(out["tau"]), c.matrix.T @ pin.rnea(model, data, qf, vf, af), "ID")
    mp = pin.crba(model, data, qf)
    mp = np.triu(mp) + np.triu(mp, 1).T
    m = c.matrix.T @ mp @ c.matrix
    assert_close(np.array(evaluate(robot, "jsim", inputs)["M"]), m, "M")
    h = c.matrix.T @ pin.rnea(model, data, qf, vf, np.zeros(model.nv))
    assert_close(np.array(evaluate(robot, "fd", inputs)["qdd"]), np.linalg.solve(m, tau - h),
                 "FD")

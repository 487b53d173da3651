"""The reference algorithms on the real models in examples/, against Pinocchio:
every algorithm on each model (built through Pinocchio's API), and the ur5
KinDSL model against Pinocchio's own parse of the ur5 URDF."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import kindsl
from kindsl import LoadOptions
from kindsl.algorithms.crba import crba
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea
from kindsl.model import Inertia, Robot
from kindsl.pinocchio_bridge import PinocchioReference, to_pinocchio
from test_algorithms_pinocchio import assert_close, check_against_pinocchio

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
MODELS = ["hyq/test_hyq.kindsl", "ur5/ur5.kindsl", "hya/ct_HyA.kindsl", "fancy/fancy.kindsl",
          "fancy-rcg05/fancy.kindsl"]


def corrected_irb4600() -> Robot:
    """irb4600 with link6's moments read as about the CoM (which the file's
    numbers look like; about the origin they are impossible), shifted to the origin."""
    robot = kindsl.load(EXAMPLES / "irb4600/testirb4600.kindsl",
                        LoadOptions(allow_nonphysical=True))
    links = []
    for lk in robot.links[1:]:
        if lk.name == "link6":
            i = lk.inertia
            m, c = float(i.mass), np.array(i.com, dtype=float)  # type: ignore[arg-type]
            shifted = np.array(i.tensor, dtype=float) + m * (c @ c * np.eye(3) - np.outer(c, c))
            fixed = Inertia(i.mass, i.com, tuple(tuple(float(x) for x in row) for row in shifted))
            lk = dataclasses.replace(lk, inertia=fixed)
        links.append(lk)
    return Robot.build(robot.name, robot.base, links, list(robot.joints),
                       floating=robot.floating, params=robot.params, source=robot.source)


def _check(robot: Robot, params: dict[str, float] | None = None, seed: int = 0) -> None:
    rng = np.random.default_rng(seed)
    for gravity in (np.array([0.0, 0.0, -9.81]), rng.normal(size=3) * 5):
        md = prepare(robot, params)
        ref = PinocchioReference(to_pinocchio(robot, params), gravity)
        for _ in range(3):
            check_against_pinocchio(robot, md, ref, gravity, rng)


@pytest.mark.parametrize("path", MODELS)
def test_example_against_pinocchio(path: str) -> None:
    robot = kindsl.load(EXAMPLES / path)
    _check(robot)


def test_hyq_is_floating() -> None:
    robot = kindsl.load(EXAMPLES / "hyq/test_hyq.kindsl")
    assert robot.floating and robot.dof == 12
    assert crba(prepare(robot), np.zeros(12)).shape == (18, 18)


def test_irb4600_corrected_against_pinocchio() -> None:
    _check(corrected_irb4600())


@pytest.mark.parametrize("path", ["fancy/fancy.kindsl"])
def test_runtime_parameters_follow_pinocchio(path: str) -> None:
    """m1 and ll are inputs: new values change the dynamics exactly as a Pinocchio
    model built with those values says."""
    robot = kindsl.load(EXAMPLES / path)
    assert {p.name for p in robot.params} == {"m1", "ll"}
    params = {"m1": 1.2, "ll": 0.7}  # m1 > 1.338 would make link1 impossible
    _check(robot, params, seed=3)
    q, qd, qdd = np.random.default_rng(1).normal(size=(3, robot.dof))
    default, changed = rnea(prepare(robot), q, qd, qdd), rnea(prepare(robot, params), q, qd, qdd)
    assert np.abs(default - changed).max() > 1e-3
    assert_close(rnea(prepare(robot, {"m1": 1.0, "ll": 1.0}), q, qd, qdd), default)


def test_ur5_kindsl_matches_pinocchio_urdf_parser() -> None:
    """Same robot from two files: kindsl's model of ur5.kindsl against Pinocchio's
    own URDF parser on ur5.urdf (rounded to 6 decimals, so 1e-5 on ID and M)."""
    robot = kindsl.load(EXAMPLES / "ur5/ur5.kindsl")
    model = pin.buildModelFromUrdf(str(EXAMPLES / "ur5/ur5.urdf"))
    data = model.createData()
    idx = [model.idx_vs[model.getJointId(j.name)] for j in robot.joints]
    assert model.nv == robot.dof
    md = prepare(robot)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.normal(size=(3, robot.dof))
        qp, vp, ap = (np.zeros(model.nv) for _ in range(3))
        qp[idx], vp[idx], ap[idx] = q, qd, qdd
        tau_ref = pin.rnea(model, data, qp, vp, ap)[idx]
        assert_close(rnea(md, q, qd, qdd), tau_ref, 1e-5)
        m_ref = pin.crba(model, data, qp)
        m_ref = np.triu(m_ref) + np.triu(m_ref, 1).T
        assert_close(crba(md, q), m_ref[np.ix_(idx, idx)], 1e-5)

"""Every reference algorithm against Pinocchio, on random trees (fixed and floating)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba
from kindsl.algorithms.jacobian import jacobian
from kindsl.algorithms.kinematics import force_transform, homogeneous, motion_transform, poses
from kindsl.algorithms.prepare import ModelData, prepare
from kindsl.algorithms.rnea import (
    coriolis_terms,
    gravity_terms,
    nonlinear_terms,
    rnea,
    rnea_floating,
    rnea_hybrid,
)
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree
from kindsl.pinocchio_bridge import PinocchioReference, to_pinocchio

RTOL = 1e-9


def assert_close(a: object, b: object, rtol: float = RTOL) -> None:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, float(np.abs(b).max(initial=0.0)))
    err = float(np.abs(a - b).max(initial=0.0))
    assert err <= rtol * scale, f"max error {err:.3g} > {rtol:g} x {scale:.3g}"


def _swap(x: np.ndarray) -> np.ndarray:
    """[linear; angular] <-> [angular; linear] on both sides of a 6x6."""
    p = [3, 4, 5, 0, 1, 2]
    return np.asarray(x)[np.ix_(p, p)]


def check_against_pinocchio(robot: Robot, md: ModelData, ref: PinocchioReference,
                            gravity: np.ndarray, rng: np.random.Generator,
                            rtol: float = RTOL) -> None:
    """ID, gravity, C qd + g, M, FD, FK, transforms and Jacobians on one random state."""
    n = robot.dof
    q, qd, qdd, tau = rng.normal(size=(4, n))
    m_ref = ref.mass_matrix(q)
    assert_close(crba(md, q), m_ref, rtol)
    if robot.floating:
        bv, ba = rng.normal(size=(2, 6))
        w, t = rnea_floating(md, q, qd, qdd, bv, ba, gravity)
        w_ref, t_ref = ref.inverse_dynamics(q, qd, qdd, bv, ba)
        assert_close(w, w_ref, rtol)
        assert_close(t, t_ref, rtol)
        hb, hj = ref.nonlinear(q, qd, bv)
        w, t = rnea_floating(md, q, qd, np.zeros(n), bv, np.zeros(6), gravity)
        assert_close(np.concatenate([w, t]), np.concatenate([hb, hj]), rtol)
        # unactuated base: [M_bb M_bj; M_jb M_jj] [a; qdd] + h = [0; tau]
        a_ref = -np.linalg.solve(m_ref[:6, :6], m_ref[:6, 6:] @ qdd + hb)
        t_ref = m_ref[6:, :6] @ a_ref + m_ref[6:, 6:] @ qdd + hj
        a, t = rnea_hybrid(md, q, qd, qdd, bv, gravity)
        assert_close(a, a_ref, rtol)
        assert_close(t, t_ref, rtol)
        a, acc = aba_floating(md, q, qd, tau, bv, gravity)
        a_ref, acc_ref = ref.forward_dynamics(q, qd, tau, bv)
        assert_close(a, a_ref, rtol)
        assert_close(acc, acc_ref, rtol)
    else:
        assert_close(rnea(md, q, qd, qdd, gravity), ref.inverse_dynamics(q, qd, qdd)[1], rtol)
        g_ref = ref.nonlinear(q, np.zeros(n))[1]
        assert_close(gravity_terms(md, q, gravity), g_ref, rtol)
        h_ref = ref.nonlinear(q, qd)[1]
        assert_close(nonlinear_terms(md, q, qd, gravity), h_ref, rtol)
        assert_close(coriolis_terms(md, q, qd), h_ref - g_ref, rtol)
        assert_close(aba(md, q, qd, tau, gravity), ref.forward_dynamics(q, qd, tau)[1], rtol)
    ps = poses(md, q)
    for name, t4 in ps.items():
        assert_close(t4, ref.frame_pose(q, name), rtol)
    names = list(ps)
    for _ in range(4):
        a_, b_ = (names[k] for k in rng.choice(len(names), 2))
        expect = np.linalg.solve(ref.frame_pose(q, a_), ref.frame_pose(q, b_))
        assert_close(homogeneous(md, q, a_, b_), expect, rtol)
        a_m_b = pin.SE3(expect)  # Pinocchio's 6x6 actions are [linear; angular]
        assert_close(motion_transform(md, q, a_, b_), _swap(a_m_b.toActionMatrix()), rtol)
        assert_close(force_transform(md, q, a_, b_), _swap(a_m_b.toDualActionMatrix()), rtol)
        assert_close(jacobian(md, q, a_, b_), ref.jacobian(q, a_, b_), rtol)
    assert_close(jacobian(md, q, names[0], names[-1]), ref.jacobian(q, names[0], names[-1]), rtol)


# (links, seed, floating, branching, prismatic share): chains, stars, bushy trees
TREES = [(10, 1, False, 0.4, 0.3), (10, 2, True, 0.4, 0.3), (23, 3, False, 0.4, 0.3),
         (31, 4, True, 0.4, 0.3), (45, 5, False, 0.4, 0.3), (60, 6, True, 0.4, 0.3),
         (60, 7, False, 0.4, 0.3), (20, 8, False, 0.0, 0.5), (20, 9, True, 0.0, 0.0),
         (25, 10, True, 1.0, 0.3), (25, 11, False, 1.0, 0.0), (15, 12, False, 0.6, 1.0)]


@pytest.mark.parametrize(("n_links", "seed", "floating", "branching", "prismatic"), TREES)
def test_random_tree(n_links: int, seed: int, floating: bool, branching: float,
                     prismatic: float) -> None:
    robot = random_tree(n_links, seed=seed, floating=floating, branching=branching,
                        prismatic=prismatic, user_frames=4)
    rng = np.random.default_rng(seed)
    gravity = rng.normal(size=3) * 5
    md, ref = prepare(robot), PinocchioReference(to_pinocchio(robot), gravity)
    for _ in range(3):
        check_against_pinocchio(robot, md, ref, gravity, rng)


def test_joint_order_is_not_depth_first() -> None:
    """The trees above exercise the depth-first mapping: kindsl's order differs."""
    pm = to_pinocchio(random_tree(23, seed=3, branching=0.4))
    assert list(pm.idx_v) != sorted(pm.idx_v)


@pytest.mark.parametrize("floating", [False, True])
def test_external_forces(floating: bool) -> None:
    robot = random_tree(12, seed=11, floating=floating, branching=0.4, prismatic=0.3)
    rng = np.random.default_rng(11)
    n, g = robot.dof, np.array([0.0, 0.0, -9.81])
    md, pm = prepare(robot), to_pinocchio(robot)
    ref = PinocchioReference(pm, g)
    q, qd, qdd = rng.normal(size=(3, n))
    f_ext = [None if (k == 0 and not floating) else rng.normal(size=6)
             for k in range(n + 1)]
    fext = pm.forces(f_ext)  # one per joint, in its (= the link's) frame, [linear; angular]
    bv, ba = rng.normal(size=(2, 6))
    out = pin.rnea(pm.model, ref.data, pm.q(q), pm.v(qd, bv if floating else None),
                   pm.v(qdd, ba if floating else None), fext)
    w_ref, t_ref = pm.split(out)
    if floating:
        w, t = rnea_floating(md, q, qd, qdd, bv, ba, g, f_ext)
        assert_close(w, w_ref)
        # FD with the same external forces inverts it
        a, acc = aba_floating(md, q, qd, t, bv, g, f_ext)
        w2, _ = rnea_floating(md, q, qd, acc, bv, a, g, f_ext)
        assert_close(w2, np.zeros(6))
        a_h, t_h = rnea_hybrid(md, q, qd, acc, bv, g, f_ext)
        assert_close(a_h, a)
        assert_close(t_h, t)
    else:
        t = rnea(md, q, qd, qdd, g, f_ext)
        assert_close(aba(md, q, qd, t, g, f_ext), qdd)
    assert_close(t, t_ref)


def test_base_pose_does_not_matter() -> None:
    """Why the bridge may put the free flyer at the identity: with base velocity,
    acceleration and gravity all in base coordinates, Pinocchio's answers at any
    base pose (gravity rotated into the world) are the same."""
    robot = random_tree(14, seed=13, floating=True, branching=0.4, prismatic=0.3)
    rng = np.random.default_rng(13)
    n, g_base = robot.dof, np.array([0.5, -1.0, -9.0])
    md, pm = prepare(robot), to_pinocchio(robot)
    q, qd, qdd = rng.normal(size=(3, n))
    bv, ba = rng.normal(size=(2, 6))
    pose = pin.SE3.Random()
    pm.set_gravity(pose.rotation @ g_base)  # world coordinates
    qp = pm.q(q)
    qp[:7] = pin.SE3ToXYZQUAT(pose)
    data = pm.model.createData()
    w_ref, t_ref = pm.split(pin.rnea(pm.model, data, qp, pm.v(qd, bv), pm.v(qdd, ba)))
    w, t = rnea_floating(md, q, qd, qdd, bv, ba, g_base)
    assert_close(w, w_ref)
    assert_close(t, t_ref)
    m_ref = pin.crba(pm.model, data, qp)
    assert_close(crba(md, q), pm.matrix(np.triu(m_ref) + np.triu(m_ref, 1).T))

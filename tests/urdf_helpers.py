"""Shared by the URDF tests: the robots of example-robot-data, and our model's
dynamics next to Pinocchio's on the same URDF read by Pinocchio's own parser."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba
from kindsl.algorithms.kinematics import poses
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea, rnea_floating
from kindsl.io.urdf import urdf_link_frame
from kindsl.model import Robot

ERD = Path(__file__).resolve().parents[1] / (
    ".venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots")


# a link's <inertial> of unit mass and moments, for the tests' small hand-written URDFs
UNIT_INERTIAL = ('<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" '
                 'ixz="0" iyz="0"/></inertial>')


def erd(rel: str) -> Path:
    return ERD / rel


@dataclass
class Dyn:
    """One state's results, in kindsl order (a floating base first, [angular; linear])."""

    tau: np.ndarray
    qdd: np.ndarray | None
    m: np.ndarray
    poses: dict[str, np.ndarray]


def state(n: int, seed: int, floating: bool) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = {k: rng.uniform(-1.0, 1.0, n) for k in ("q", "qd", "qdd", "tau")}
    if floating:
        s |= {k: rng.uniform(-1.0, 1.0, 6) for k in ("v0", "a0", "f0")}
    return s


def ours(robot: Robot, s: dict[str, np.ndarray], with_fd: bool = True) -> Dyn:
    md = prepare(robot)
    q, qd, qdd, tau = s["q"], s["qd"], s["qdd"], s["tau"]
    if robot.floating:
        f0, t = rnea_floating(md, q, qd, qdd, s["v0"], s["a0"])
        out_tau = np.concatenate([f0, t])
        qdd_out = None
        if with_fd:
            a0, qa = aba_floating(md, q, qd, tau, s["v0"])
            qdd_out = np.concatenate([a0, qa])
    else:
        out_tau = np.asarray(rnea(md, q, qd, qdd))
        qdd_out = np.asarray(aba(md, q, qd, tau)) if with_fd else None
    m = np.asarray(crba(md, q), dtype=float)
    return Dyn(out_tau, qdd_out, m, {k: np.asarray(v, dtype=float)
                                    for k, v in poses(md, q).items()})


def pinocchio_model(path: Path, floating: bool, mimic: bool = False) -> Any:
    import pinocchio as pin

    if floating:
        return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer(), mimic=mimic)
    return pin.buildModelFromUrdf(str(path), mimic=mimic)


def theirs(model: Any, robot: Robot, s: dict[str, np.ndarray], with_fd: bool = True) -> Dyn:
    """Pinocchio on its own reading of the URDF; joints matched by name."""
    import pinocchio as pin

    data = model.createData()
    by_name = {n: i for i, n in enumerate(model.names)}  # the same names
    jids = [by_name[j.name] for j in robot.joints]
    nb = 6 if robot.floating else 0
    q = np.zeros(model.nq)
    if robot.floating:
        q[6] = 1.0  # base at the identity: world and base coordinates coincide
    vidx = [model.idx_vs[i] for i in jids]
    for k, i in enumerate(jids):
        iq = model.idx_qs[i]
        if model.nqs[i] == 2:  # continuous joint: (cos, sin)
            q[iq:iq + 2] = np.cos(s["q"][k]), np.sin(s["q"][k])
        else:
            q[iq] = s["q"][k]

    def vec(joint: np.ndarray, base: np.ndarray | None) -> np.ndarray:
        out = np.zeros(model.nv)
        if base is not None:
            out[:3], out[3:6] = base[3:], base[:3]  # Pinocchio: [linear; angular]
        out[vidx] = joint
        return out

    order = ([3, 4, 5, 0, 1, 2] if nb else []) + vidx

    def back(v: np.ndarray) -> np.ndarray:
        return np.asarray(v)[order]

    fl = robot.floating
    tau = back(pin.rnea(model, data, q, vec(s["qd"], s["v0"] if fl else None),
                        vec(s["qdd"], s["a0"] if fl else None)))
    qdd = None
    if with_fd:
        qdd = back(pin.aba(model, data, q, vec(s["qd"], s["v0"] if fl else None),
                           vec(s["tau"], np.zeros(6) if fl else None)))
    m = np.asarray(pin.crba(model, data, q))
    m = np.triu(m) + np.triu(m, 1).T
    m = m[np.ix_(order, order)]
    pin.framesForwardKinematics(model, data, q)
    out = {}
    for fid, fr in enumerate(model.frames):
        if fr.type == pin.FrameType.BODY:
            out[urdf_link_frame(robot, fr.name)] = data.oMf[fid].homogeneous.copy()
    return Dyn(tau, qdd, m, out)


def assert_close(a: np.ndarray, b: np.ndarray, what: str, rtol: float = 1e-9) -> None:
    scale = max(1.0, float(np.abs(b).max(initial=0.0)))
    err = float(np.abs(np.asarray(a) - np.asarray(b)).max(initial=0.0))
    assert err <= rtol * scale, f"{what}: max error {err:.3g} (scale {scale:.3g})"


def assert_same(a: Dyn, b: Dyn, frames: bool = True) -> None:
    assert_close(a.tau, b.tau, "inverse dynamics")
    assert_close(a.m, b.m, "inertia matrix")
    if a.qdd is not None and b.qdd is not None:
        assert_close(a.qdd, b.qdd, "forward dynamics")
    if frames:
        assert b.poses, "no frames to compare"
        for name, pose in b.poses.items():
            assert_close(a.poses[name], pose, f"pose of {name}")


def assert_same_dynamics(a: Robot, b: Robot, seed: int = 0) -> None:
    """Two models of one robot (joints matched by name, maybe in another order) agree
    on ID, FD, M and every frame pose they share."""
    assert a.floating == b.floating
    assert sorted(j.name for j in a.joints) == sorted(j.name for j in b.joints)
    perm = [a.joint_index(j.name) for j in b.joints]  # b's joint k is a's joint perm[k]
    full = ([0, 1, 2, 3, 4, 5] if a.floating else []) + [6 * a.floating + p for p in perm]
    s = state(a.dof, seed, a.floating)
    sb = {k: (v[perm] if v.shape == (a.dof,) and k in ("q", "qd", "qdd", "tau") else v)
          for k, v in s.items()}
    da, db = ours(a, s), ours(b, sb)
    assert_close(db.tau, da.tau[full], "inverse dynamics")
    assert_close(db.m, da.m[np.ix_(full, full)], "inertia matrix")
    assert da.qdd is not None and db.qdd is not None
    assert_close(db.qdd, da.qdd[full], "forward dynamics")
    shared = set(da.poses) & set(db.poses)
    assert len(shared) >= a.dof + 1
    for name in shared:
        assert_close(db.poses[name], da.poses[name], f"pose of {name}")

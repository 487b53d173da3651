"""A kindsl Robot as a Pinocchio model, built through Pinocchio's Python API.

Pinocchio (PyPI `pin`, a dev dependency) is imported lazily. Its algorithms
need each subtree's joints contiguous in the velocity vector, so joints are
added depth first; `idx_q`/`idx_v` map kindsl's joint order onto Pinocchio's.
A floating base becomes a free-flyer joint at the identity pose: its velocity
is [linear; angular] in the base frame (kindsl: [angular; linear]), and with
the identity pose, world and base coordinates coincide, so gravity in base
coordinates is Pinocchio's model.gravity.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from kindsl.algorithms.prepare import resolve_params
from kindsl.model import Joint, JointKind, Pose, Robot, evaluate
from kindsl.model.robot import Inertia


@dataclass
class PinocchioModel:
    """model: the pinocchio.Model; idx_q[i], idx_v[i]: where kindsl joint i sits in
    Pinocchio's q and v; frame_ids: every kindsl frame name -> Pinocchio frame id."""

    robot: Robot
    model: Any
    idx_q: tuple[int, ...]
    idx_v: tuple[int, ...]
    frame_ids: dict[str, int]

    @property
    def floating(self) -> bool:
        return self.robot.floating

    def set_gravity(self, gravity: Sequence[float]) -> None:
        import pinocchio as pin

        self.model.gravity = pin.Motion(np.array([*gravity, 0.0, 0.0, 0.0]))

    def q(self, q: Sequence[float], base_pose: Any = None) -> np.ndarray:
        """Pinocchio's q: the joints', and a floating base at base_pose (a pinocchio.SE3;
        default the identity, where world and base coordinates coincide)."""
        out = np.zeros(self.model.nq)
        if self.floating:
            out[6] = 1.0  # identity quaternion (x, y, z, w)
            if base_pose is not None:
                import pinocchio as pin

                out[:7] = pin.SE3ToXYZQUAT(base_pose)
        out[list(self.idx_q)] = q
        return out

    def v(self, qd: Sequence[float], base: Sequence[float] | None = None) -> np.ndarray:
        """Pinocchio's v (or a, or tau) from kindsl joint values and a base
        motion (or wrench) [angular; linear]."""
        out = np.zeros(self.model.nv)
        if self.floating:
            b = np.zeros(6) if base is None else np.asarray(base, dtype=float)
            out[:3], out[3:6] = b[3:], b[:3]
        out[list(self.idx_v)] = qd
        return out

    def split(self, vec: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
        """(base part [angular; linear] or None, joint part in kindsl order)."""
        vec = np.asarray(vec)
        base = np.concatenate([vec[3:6], vec[:3]]) if self.floating else None
        return base, vec[list(self.idx_v)]

    def forces(self, f_ext: Sequence[Sequence[float] | None]) -> Any:
        """Pinocchio's external forces (one per joint, in its frame, [linear; angular])
        from kindsl's (per link, base first: None or [torque; force] in link coordinates);
        a fixed base's goes to the universe, where it acts on nothing, as in kindsl."""
        import pinocchio as pin

        model = self.model
        out = pin.StdVec_Force()
        out.extend(pin.Force.Zero() for _ in range(model.njoints))
        for k, f in enumerate(f_ext):
            if f is None:
                continue
            jid = (1 if self.floating else 0) if k == 0 else \
                model.getJointId(self.robot.joints[k - 1].name)
            out[jid] = pin.Force(np.concatenate([f[3:], f[:3]]))
        return out

    def order(self) -> list[int]:
        """Pinocchio velocity indices in kindsl order (base [angular; linear] first)."""
        return ([3, 4, 5, 0, 1, 2] if self.floating else []) + list(self.idx_v)

    def matrix(self, m: np.ndarray) -> np.ndarray:
        """A Pinocchio nv x nv matrix in kindsl order."""
        o = self.order()
        return np.asarray(m)[np.ix_(o, o)]


def _se3(pose: Pose, env: Mapping[str, float]) -> Any:
    import pinocchio as pin

    rot = np.array([[float(evaluate(x, env)) for x in row] for row in pose.rotation])
    return pin.SE3(rot, np.array([float(evaluate(x, env)) for x in pose.translation]))


def _inertia(inertia: Inertia, env: Mapping[str, float]) -> Any:
    import pinocchio as pin

    m = float(evaluate(inertia.mass, env))
    com = np.array([float(evaluate(x, env)) for x in inertia.com])
    ic = np.array([[float(evaluate(x, env)) for x in row] for row in inertia.tensor_about_com()])
    return pin.Inertia(m, com, ic)


def to_pinocchio(robot: Robot, params: Mapping[str, float] | None = None) -> PinocchioModel:
    """Build the Pinocchio model of `robot` with these runtime parameter values."""
    import pinocchio as pin

    env = resolve_params(robot, params)
    model = pin.Model()
    model.name = robot.name
    joint_of: dict[str, int] = {}  # link name -> pinocchio joint id carrying it
    base = robot.base
    if robot.floating:
        jid = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
        model.appendBodyToJoint(jid, _inertia(base.inertia, env), pin.SE3.Identity())
        joint_of[base.name] = jid
    else:
        joint_of[base.name] = 0

    below: dict[str, list[Joint]] = {}
    for j in robot.joints:
        below.setdefault(j.parent, []).append(j)
    # depth first, a subtree before its next sibling: a stack, since a chain is deep
    stack = list(reversed(below.get(base.name, [])))
    while stack:
        j = stack.pop()
        if j.kind not in (JointKind.REVOLUTE, JointKind.PRISMATIC):
            raise ValueError(f"unsupported joint kind {j.kind!r}")
        jm = pin.JointModelRZ() if j.kind is JointKind.REVOLUTE else pin.JointModelPZ()
        jid = model.addJoint(joint_of[j.parent], jm, _se3(j.placement, env), j.name)
        model.appendBodyToJoint(jid, _inertia(robot.link(j.child).inertia, env),
                                pin.SE3.Identity())
        joint_of[j.child] = jid
        stack.extend(reversed(below.get(j.child, [])))
    frame_ids: dict[str, int] = {}
    for f in robot.frames():
        fid = model.addFrame(pin.Frame(f.name, joint_of[f.link], _se3(f.pose, env),
                                       pin.FrameType.OP_FRAME), False)
        frame_ids[f.name] = fid
    idx_q = tuple(model.idx_qs[model.getJointId(j.name)] for j in robot.joints)
    idx_v = tuple(model.idx_vs[model.getJointId(j.name)] for j in robot.joints)
    return PinocchioModel(robot, model, idx_q, idx_v, frame_ids)


class PinocchioReference:
    """Pinocchio's results in kindsl's conventions (joint order, [angular; linear],
    base first), for tests and benchmarks."""

    def __init__(self, pm: PinocchioModel, gravity: Sequence[float] = (0.0, 0.0, -9.81)):
        self.pm = pm
        pm.set_gravity(gravity)
        self.data = pm.model.createData()

    def inverse_dynamics(self, q: Sequence[float], qd: Sequence[float], qdd: Sequence[float],
                         base_velocity: Sequence[float] | None = None,
                         base_acceleration: Sequence[float] | None = None
                         ) -> tuple[np.ndarray | None, np.ndarray]:
        """(base wrench or None, tau)."""
        import pinocchio as pin

        pm = self.pm
        out = pin.rnea(pm.model, self.data, pm.q(q), pm.v(qd, base_velocity),
                       pm.v(qdd, base_acceleration))
        return pm.split(out)

    def mass_matrix(self, q: Sequence[float]) -> np.ndarray:
        import pinocchio as pin

        m = pin.crba(self.pm.model, self.data, self.pm.q(q))
        m = np.triu(m) + np.triu(m, 1).T  # Pinocchio fills the upper triangle
        return self.pm.matrix(m)

    def nonlinear(self, q: Sequence[float], qd: Sequence[float],
                  base_velocity: Sequence[float] | None = None
                  ) -> tuple[np.ndarray | None, np.ndarray]:
        import pinocchio as pin

        pm = self.pm
        return pm.split(pin.nonLinearEffects(pm.model, self.data, pm.q(q),
                                             pm.v(qd, base_velocity)))

    def forward_dynamics(self, q: Sequence[float], qd: Sequence[float], tau: Sequence[float],
                         base_velocity: Sequence[float] | None = None
                         ) -> tuple[np.ndarray | None, np.ndarray]:
        """(base acceleration or None, qdd), the base unactuated."""
        import pinocchio as pin

        pm = self.pm
        return pm.split(pin.aba(pm.model, self.data, pm.q(q), pm.v(qd, base_velocity),
                                pm.v(tau)))

    def rnea_derivatives(self, q: Sequence[float], qd: Sequence[float], qdd: Sequence[float],
                         base_velocity: Sequence[float] | None = None,
                         base_acceleration: Sequence[float] | None = None,
                         f_ext: Sequence[Sequence[float] | None] | None = None,
                         base_pose: Any = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """computeRNEADerivatives' (dtau_dq, dtau_dv, M) in kindsl order (rows and columns:
        the base [angular; linear], then the joints); dtau_dq's base columns are the
        base pose's local tangent (see kindsl.algorithms.derivatives for the mapping)."""
        import pinocchio as pin

        return self._derivatives(pin.computeRNEADerivatives, q, qd, qdd, base_velocity,
                                 base_acceleration, f_ext, base_pose)

    def aba_derivatives(self, q: Sequence[float], qd: Sequence[float], tau: Sequence[float],
                        base_velocity: Sequence[float] | None = None,
                        f_ext: Sequence[Sequence[float] | None] | None = None,
                        base_pose: Any = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """computeABADerivatives' (ddq_dq, ddq_dv, Minv) in kindsl order, the base
        unactuated (as rnea_derivatives)."""
        import pinocchio as pin

        return self._derivatives(pin.computeABADerivatives, q, qd, tau, base_velocity, None,
                                 f_ext, base_pose)

    def _derivatives(self, algorithm: Any, q: Sequence[float], qd: Sequence[float],
                     x: Sequence[float], base_velocity: Sequence[float] | None,
                     base_x: Sequence[float] | None,
                     f_ext: Sequence[Sequence[float] | None] | None,
                     base_pose: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        pm = self.pm
        args = [pm.model, self.data, pm.q(q, base_pose), pm.v(qd, base_velocity),
                pm.v(x, base_x)]
        if f_ext is not None:
            args.append(pm.forces(f_ext))
        dq, dv, third = (pm.matrix(m) for m in algorithm(*args))
        return dq, dv, third

    def frame_pose(self, q: Sequence[float], name: str) -> np.ndarray:
        """4x4 pose of a frame in the base (= world, the base at identity)."""
        import pinocchio as pin

        pm = self.pm
        pin.framesForwardKinematics(pm.model, self.data, pm.q(q))
        return np.array(self.data.oMf[pm.frame_ids[pm.robot.frame(name).name]].homogeneous)

    def jacobian(self, q: Sequence[float], a: str, b: str) -> np.ndarray:
        """A_J_B (6 x n), relative velocity of B's origin w.r.t. frame A, in A."""
        import pinocchio as pin

        pm = self.pm
        qp = pm.q(q)
        pin.computeJointJacobians(pm.model, self.data, qp)
        pin.framesForwardKinematics(pm.model, self.data, qp)
        ta, tb = self.frame_pose(q, a), self.frame_pose(q, b)

        def world(name: str) -> np.ndarray:  # [linear; angular] of the frame origin, world axes
            fid = pm.frame_ids[pm.robot.frame(name).name]
            return np.asarray(pin.getFrameJacobian(pm.model, self.data, fid,
                                                   pin.LOCAL_WORLD_ALIGNED))

        ja, jb = world(a), world(b)
        d = tb[:3, 3] - ta[:3, 3]
        ang = jb[3:] - ja[3:]
        lin = jb[:3] - ja[:3] - np.cross(ja[3:].T, d).T  # - w_A x (p_B - p_A)
        rt = ta[:3, :3].T
        j = np.vstack([rt @ ang, rt @ lin])
        return j[:, list(pm.idx_v)]

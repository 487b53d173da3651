"""The symbolic model: a robot's joints, inertias and frames over the IR, model values
folded, runtime parameters as inputs."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.inertia import Body
from kindsl.codegen.joints import JointModel, joint_model
from kindsl.codegen.turns import cos_sin
from kindsl.codegen.vec import M3, V3
from kindsl.ir import Graph
from kindsl.model import FrameData, JointKind, Pose, Robot, evaluate, find_frame
from kindsl.rounding import snap_rotation


@dataclass(frozen=True)
class JointData:
    kind: JointKind
    parent: int  # parent link index (0 = base)
    rot: M3  # R(parent <- joint frame)
    trans: V3  # joint frame origin in parent coordinates
    # cos and sin of a constant that a revolute joint's rotation adds to q: the child is
    # at rot Rz(offset + q), which lets rot be sparse (the theta of Denavit-Hartenberg)
    zoff: tuple[float, float] = (1.0, 0.0)
    model: JointModel = field(init=False, repr=False, compare=False)  # from kind, once

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", joint_model(self.kind))


@dataclass
class SymModel:
    robot: Robot
    graph: Graph
    joints: list[JointData]
    bodies: list[Body]  # inertia about the link origin, link axes
    frames: dict[str, FrameData[tuple[M3, V3]]]  # pose: (R link<-frame, translation)
    shift: list[float] = field(default_factory=list)  # link origins moved along z (dynamics)
    dyn_bodies: list[Body] | None = None  # inertial parameters for dynamics, if not regrouped
    turn: list[float] = field(default_factory=list)  # link axes turned about z (dynamics)

    def __post_init__(self) -> None:
        if not self.shift:
            self.shift = [0.0] * (len(self.joints) + 1)
        if not self.turn:
            self.turn = [0.0] * (len(self.joints) + 1)

    def local_wrench(self, b: int, fe: list[Any]) -> tuple[V3, V3]:
        """A wrench [n; f] given in link b's own frame, in the frame the dynamics use for
        it (origin slid by shift[b], axes turned by turn[b]): (moment, force)."""
        n, f = tuple(fe[:3]), tuple(fe[3:6])
        d = self.shift[b]
        if d != 0.0:  # moment about the slid origin: n - (d z) x f
            n = (n[0] + d * f[1], n[1] - d * f[0], n[2])
        if self.turn[b] != 0.0:
            c, s = cos_sin(self.turn[b])
            n, f = vec.rzt(c, s, n), vec.rzt(c, s, f)
        return n, f

    @property
    def n(self) -> int:
        return len(self.joints)

    def link_name(self, b: int) -> str:
        return self.robot.links[b].name

    def frame(self, name: str) -> FrameData[tuple[M3, V3]]:
        return find_frame(self.frames, self.robot, name)


def _pose(pose: Pose, env: dict[str, Any], ops: Any) -> tuple[M3, V3]:
    rot = pose.rotation
    r = tuple(tuple(evaluate(x, env, ops) for x in row) for row in rot)
    t = tuple(evaluate(x, env, ops) for x in pose.translation)
    return snap_rotation(r), t  # type: ignore[return-value]


def sym_model(robot: Robot, g: Graph) -> SymModel:
    """Model values as IR scalars: constants fold, parameters are inputs `params[k]`."""
    ops = g  # the graph's sin and cos: a parameter's expression traces into the IR
    env: dict[str, Any] = {p.name: g.input("params", k) for k, p in enumerate(robot.params)}
    joints = []
    for j in robot.joints:
        with g.section(j.child, "model"):
            r, t = _pose(j.placement, env, ops)
            joints.append(JointData(j.kind, robot.link_index(j.parent), r, t))
    bodies = []
    for lk in robot.links:
        with g.section(lk.name, "model"):
            m = evaluate(lk.inertia.mass, env, ops)
            c = tuple(evaluate(x, env, ops) for x in lk.inertia.com)
            tensor = tuple(tuple(evaluate(x, env, ops) for x in row) for row in lk.inertia.tensor)
            bodies.append(Body(m, vec.scale(m, c), vec.sym_m(tensor)))  # type: ignore[arg-type]
    frames = {}
    for f in robot.frames():
        frames[f.name] = FrameData(f.name, robot.link_index(f.link), _pose(f.pose, env, ops))
    return SymModel(robot, g, joints, bodies, frames)

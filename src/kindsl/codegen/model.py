"""A robot's constant data over the IR: model values folded, runtime parameters as inputs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.vec import M3, V3
from kindsl.ir import Graph
from kindsl.model import JointKind, Pose, Robot, evaluate


class _Ops:
    def __init__(self, g: Graph) -> None:
        self.sin, self.cos, self.sqrt = g.sin, g.cos, g.sqrt


@dataclass(frozen=True)
class JointData:
    kind: JointKind
    parent: int  # parent link index (0 = base)
    rot: M3  # R(parent <- joint frame)
    trans: V3  # joint frame origin in parent coordinates


@dataclass(frozen=True)
class BodyData:
    """Inertia about the link origin, link axes: mass, first moment h = m c, tensor."""

    mass: Any
    h: V3
    tensor: M3


@dataclass(frozen=True)
class FrameData:
    name: str
    link: int
    rot: M3  # R(link <- frame)
    trans: V3


@dataclass
class SymModel:
    robot: Robot
    graph: Graph
    joints: list[JointData]
    bodies: list[BodyData]
    frames: dict[str, FrameData]

    @property
    def n(self) -> int:
        return len(self.joints)

    def link_name(self, b: int) -> str:
        return self.robot.links[b].name

    def frame(self, name: str) -> FrameData:
        if name not in self.frames:
            name = self.robot.frame(name).name  # KeyError if unknown
        return self.frames[name]


def _pose(pose: Pose, env: dict[str, Any], ops: Any) -> tuple[M3, V3]:
    rot = pose.rotation
    r = tuple(tuple(evaluate(x, env, ops) for x in row) for row in rot)
    t = tuple(evaluate(x, env, ops) for x in pose.translation)
    return r, t  # type: ignore[return-value]


def sym_model(robot: Robot, g: Graph) -> SymModel:
    """Model values as IR scalars: constants fold, parameters are inputs `params[k]`."""
    ops = _Ops(g)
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
            bodies.append(BodyData(m, vec.scale(m, c), vec.sym_m(tensor)))  # type: ignore[arg-type]
    frames = {}
    for f in robot.frames():
        r, t = _pose(f.pose, env, ops)
        frames[f.name] = FrameData(f.name, robot.link_index(f.link), r, t)
    return SymModel(robot, g, joints, bodies, frames)

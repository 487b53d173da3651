"""The symbolic model: a robot's joints, inertias and frames over the IR, model values
folded, runtime parameters as inputs."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TypeAlias

from kindsl.codegen import vec
from kindsl.codegen.inertia import Body
from kindsl.codegen.joints import JointModel, joint_model
from kindsl.codegen.turns import cos_sin
from kindsl.codegen.vec import M3, V3
from kindsl.ir import Graph
from kindsl.ir.origins import model_value
from kindsl.model import FrameData, JointKind, Link, Pose, Robot, evaluate, find_frame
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
    origins: bool = True  # its constants know their origins (kindsl.ir.origins)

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


_XYZ = "xyz"
Env: TypeAlias = "tuple[dict[str, Any], Any]"  # evaluate's parameter values and operations
# a model value x as a constant of the generated code: (x, name, what it is, link) -> x
# with its origin (kindsl.ir.origins.model_value), or x as it is
Namer = Callable[[Any, str, str, str], Any]


def _plain(x: Any, name: str, about: str, link: str) -> Any:
    return x


def _pose(pose: Pose, env: Env, named: Namer, where: tuple[str, str, str]) -> tuple[M3, V3]:
    """A pose's rotation and translation, their constants named `rot_<name>_<row><col>`
    and `tr_<name>_<axis>`; where: (name, what the pose places, the link it is on)."""
    name, what, link = where
    r = snap_rotation(tuple(tuple(evaluate(x, *env) for x in row) for row in pose.rotation))
    t = tuple(evaluate(x, *env) for x in pose.translation)
    # a rotation's +-1 (a right angle's) stays plain: it folds away, and is common
    r = tuple(tuple(x if x in (1.0, -1.0) else
                    named(x, f"rot_{name}_{_XYZ[a]}{_XYZ[c]}",
                          f"row {_XYZ[a]}, column {_XYZ[c]} of {what}'s rotation", link)
                    for c, x in enumerate(row)) for a, row in enumerate(r))
    t = tuple(named(x, f"tr_{name}_{_XYZ[a]}", f"{_XYZ[a]} of {what}'s origin", link)
              for a, x in enumerate(t))
    return r, t  # type: ignore[return-value]


def _body(lk: Link, env: Env, named: Namer) -> Body:
    """A link's inertia, its constants named m_<link>, c_<link>_<axis> (the centre of
    mass) and I_<link>_<axes> (the tensor about the link's origin)."""
    name, ine = lk.name, lk.inertia
    m = named(evaluate(ine.mass, *env), f"m_{name}", f"mass of link {name}", name)
    c = tuple(named(evaluate(x, *env), f"c_{name}_{_XYZ[a]}",
                    f"{_XYZ[a]} of link {name}'s centre of mass", name)
              for a, x in enumerate(ine.com))
    tensor = tuple(tuple(named(evaluate(x, *env), f"I_{name}_{_XYZ[a]}{_XYZ[b]}",
                               f"{_XYZ[a]}{_XYZ[b]} of link {name}'s inertia about its origin",
                               name)
                         for b, x in enumerate(row)) for a, row in enumerate(ine.tensor))
    return Body(m, vec.scale(m, c), vec.sym_m(tensor))  # type: ignore[arg-type]


def sym_model(robot: Robot, g: Graph, origins: bool = True) -> SymModel:
    """Model values as IR scalars: constants fold, parameters are inputs `params[k]`;
    constants know their origins (kindsl.ir.origins: what the printed code names them
    after) unless `origins` is False (a trace only counted: plain floats are faster)."""
    # the graph's sin and cos: a parameter's expression traces into the IR
    env: Env = ({p.name: g.input("params", k) for k, p in enumerate(robot.params)}, g)
    named: Namer = model_value if origins else _plain
    joints = []
    for j in robot.joints:
        with g.section(j.child, "model"):
            r, t = _pose(j.placement, env, named, (j.child, f"link {j.child}'s joint frame",
                                                   j.child))
            joints.append(JointData(j.kind, robot.link_index(j.parent), r, t))
    bodies = []
    for lk in robot.links:
        with g.section(lk.name, "model"):
            bodies.append(_body(lk, env, named))
    frames = {}
    for f in robot.frames():
        pose = _pose(f.pose, env, named, (f.name, f"frame {f.name}", f.link))
        frames[f.name] = FrameData(f.name, robot.link_index(f.link), pose)
    return SymModel(robot, g, joints, bodies, frames, origins=origins)

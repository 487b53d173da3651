"""The robot model: an immutable, checked tree of links, joints and frames.

Conventions (those of RobCoGen's KinDSL, see examples/README.md):
- every pose is that of a child frame in its parent frame: `translation` in
  parent coordinates, `rotation` the matrix R(parent <- child), so a point
  maps as p_parent = R p_child + translation;
- a joint's placement is the pose of the joint frame in the parent link's
  frame; the joint axis is z of the joint frame; the child link's frame
  coincides with the joint frame at q = 0;
- inertia: mass in kg, CoM in link coordinates, tensor about the link
  origin in link axes (a true tensor: off-diagonal entries are -sum(m x y));
- joints (and so q) are ordered by the id of their child link.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Generic, TypeVar

from kindsl.diagnostics import SourceLoc
from kindsl.model import expr
from kindsl.model.expr import Value
from kindsl.rounding import snap

Vec3 = tuple[Value, Value, Value]
Mat3 = tuple[Vec3, Vec3, Vec3]

IDENTITY: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
ZERO3: Vec3 = (0.0, 0.0, 0.0)


class JointKind(StrEnum):
    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"


def rot_x(a: Value) -> Mat3:
    c, s = expr.cos(a), expr.sin(a)
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


def rot_y(a: Value) -> Mat3:
    c, s = expr.cos(a), expr.sin(a)
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def rot_z(a: Value) -> Mat3:
    c, s = expr.cos(a), expr.sin(a)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def matmul(a: Mat3, b: Mat3) -> Mat3:
    return tuple(  # type: ignore[return-value]
        tuple(sum((a[i][k] * b[k][j] for k in range(3)), 0.0) for j in range(3))
        for i in range(3)
    )


def matvec(a: Mat3, v: Vec3) -> Vec3:
    return tuple(sum((a[i][k] * v[k] for k in range(3)), 0.0) for i in range(3))  # type: ignore[return-value]


def transpose(a: Mat3) -> Mat3:
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))  # type: ignore[return-value]


@dataclass(frozen=True)
class Pose:
    """Pose of a frame in its parent: p_parent = rotation @ p_child + translation.

    `angles` keeps the source's intrinsic X-Y'-Z'' angles (rx, ry, rz), so that
    R = Rx(rx) Ry(ry) Rz(rz); `rotation` is that matrix, entries within
    rounding of 0 and +-1 snapped onto them.
    """

    translation: Vec3 = ZERO3
    angles: Vec3 = ZERO3

    @property
    def rotation(self) -> Mat3:
        rx, ry, rz = self.angles
        r = matmul(matmul(rot_x(rx), rot_y(ry)), rot_z(rz))
        return tuple(tuple(snap(x) if expr.is_const(x) else x for x in row)  # type: ignore[arg-type]
                     for row in r)  # type: ignore[return-value]

    @property
    def is_identity(self) -> bool:
        return self.translation == ZERO3 and self.rotation == IDENTITY


@dataclass(frozen=True)
class Inertia:
    """Rigid-body inertia in the link frame: mass, CoM, tensor about the link origin."""

    mass: Value = 0.0
    com: Vec3 = ZERO3
    tensor: Mat3 = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))

    @property
    def is_zero(self) -> bool:
        return self.mass == 0.0 and all(x == 0.0 for row in self.tensor for x in row)

    def tensor_about_com(self) -> Mat3:
        """I_c = I_o - m (|c|^2 1 - c c^T), the tensor about the CoM in link axes."""
        pa = parallel_axis(self.mass, self.com)
        return tuple(tuple(self.tensor[i][j] - pa[i][j] for j in range(3))  # type: ignore[return-value]
                     for i in range(3))


def parallel_axis(m: Value, c: Vec3) -> Mat3:
    """m (|c|^2 1 - c c^T): the tensor about the origin minus the tensor about the CoM c
    (the parallel-axis theorem), for floats or model expressions."""
    cc = sum((x * x for x in c), 0.0)
    return tuple(tuple(m * ((cc if i == j else 0.0) - c[i] * c[j]) for j in range(3))  # type: ignore[return-value]
                 for i in range(3))


@dataclass(frozen=True)
class Limits:
    """A joint's range of motion (rad or m), speed (rad/s or m/s) and effort (N m or N)."""

    lower: Value | None = None
    upper: Value | None = None
    velocity: Value | None = None
    effort: Value | None = None


@dataclass(frozen=True)
class Frame:
    """A named frame attached to a link: its pose in that link's frame."""

    name: str
    link: str
    pose: Pose = Pose()
    kind: str = "user"  # "link", "joint" or "user"
    loc: SourceLoc | None = field(default=None, compare=False)
    # no link hangs below it (a URDF fixed link with children is no leaf): a leaf user
    # frame gets a transform and Jacobian by default (kindsl.codegen.functions)
    leaf: bool = True


P = TypeVar("P")


@dataclass(frozen=True)
class FrameData(Generic[P]):
    """A named frame with its values resolved: the index of the link that carries it and
    its pose there, in the consumer's form (the reference: a spatial Transform
    frame_X_link; codegen: (R link<-frame, translation) over the IR)."""

    name: str
    link: int
    pose: P


def find_frame(frames: Mapping[str, FrameData[P]], robot: Robot, name: str) -> FrameData[P]:
    """A frame of `frames` by name; a bare link name means that link's frame (KeyError
    if unknown)."""
    if name in frames:
        return frames[name]
    return frames[robot.frame(name).name]


@dataclass(frozen=True)
class Mimic:
    """A coupling: this joint's coordinate is multiplier * q[joint] + offset.

    `joint` names an independent joint (not itself a mimic); velocities and
    accelerations follow with the multiplier alone. See kindsl.model.coupling.
    """

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Joint:
    """A 1-DoF joint: `placement` is the joint frame's pose in the parent link frame."""

    name: str
    kind: JointKind
    parent: str
    child: str
    placement: Pose = Pose()
    limits: Limits | None = None
    loc: SourceLoc | None = field(default=None, compare=False)
    mimic: Mimic | None = None  # None: an independent coordinate


@dataclass(frozen=True)
class Link:
    """A rigid body. The base has id 0 and no parent joint."""

    name: str
    id: int
    inertia: Inertia = Inertia()
    parent_joint: str | None = None
    frames: tuple[Frame, ...] = ()  # user frames attached to this link
    loc: SourceLoc | None = field(default=None, compare=False)
    inertia_loc: SourceLoc | None = field(default=None, compare=False)  # its inertia block

    @property
    def is_virtual(self) -> bool:
        return self.inertia.is_zero


@dataclass(frozen=True)
class Param:
    """A runtime parameter (`m1[1]`): stays an input of generated code, with a default."""

    name: str
    default: float
    loc: SourceLoc | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Robot:
    """A checked robot: links in topological order (base first, then by id).

    `joints[i]` moves `links[i + 1]`; q, qd, qdd and tau follow that order.
    Build one with `Robot.build`, which sorts and indexes; front ends check the
    input (and report located errors) before they build.
    """

    name: str
    links: tuple[Link, ...]
    joints: tuple[Joint, ...]
    floating: bool = False
    params: tuple[Param, ...] = ()
    source: str = ""
    _index: dict[str, int] = field(default_factory=dict, compare=False, repr=False)
    _jindex: dict[str, int] = field(default_factory=dict, compare=False, repr=False)

    @staticmethod
    def build(name: str, base: Link, links: list[Link], joints: list[Joint], *,
              floating: bool = False, params: tuple[Param, ...] = (),
              source: str = "") -> Robot:
        """Order links by id (base first) and joints like their child links.

        Ids must make a topological order (a parent's id below its children's),
        which the front ends check (importers number links depth first), and there
        is at least one joint (model.validate.check_has_joint).
        """
        if not joints:
            raise ValueError(f"robot '{name}' has no joint: nothing to generate")
        rest = sorted((lk for lk in links if lk.name != base.name), key=lambda lk: lk.id)
        ordered = [base, *rest]
        by_child = {j.child: j for j in joints}
        ordered_joints = tuple(by_child[lk.name] for lk in ordered[1:])
        robot = Robot(name, tuple(ordered), ordered_joints, floating, params, source)
        robot._index.update({lk.name: i for i, lk in enumerate(robot.links)})
        robot._jindex.update({j.name: i for i, j in enumerate(robot.joints)})
        for i, j in enumerate(robot.joints):
            if robot._index[j.parent] >= i + 1:
                raise ValueError(f"link ids are not topological: {j.parent} after {j.child}")
        return robot

    # -- sizes ---------------------------------------------------------------
    @property
    def dof(self) -> int:
        """Number of joint coordinates (excludes a floating base's 6)."""
        return len(self.joints)

    @property
    def base(self) -> Link:
        return self.links[0]

    @property
    def total_mass(self) -> Value:
        return sum((lk.inertia.mass for lk in self.links), 0.0)

    # -- lookups -------------------------------------------------------------
    def link(self, name: str) -> Link:
        return self.links[self._index[name]]

    def joint(self, name: str) -> Joint:
        return self.joints[self._jindex[name]]

    def link_index(self, name: str) -> int:
        return self._index[name]

    def joint_index(self, name: str) -> int:
        return self._jindex[name]

    def parent(self, link: str) -> str | None:
        """The parent link's name, None for the base."""
        lk = self.link(link)
        return None if lk.parent_joint is None else self.joint(lk.parent_joint).parent

    def parent_indices(self) -> tuple[int, ...]:
        """lambda(i) for every moving link i = 1..n (0 is the base), as a tuple of length n."""
        return tuple(self._index[j.parent] for j in self.joints)

    def children(self, link: str) -> tuple[str, ...]:
        return tuple(j.child for j in self.joints if j.parent == link)

    def child_joints(self, link: str) -> tuple[Joint, ...]:
        return tuple(j for j in self.joints if j.parent == link)

    def topological_order(self) -> tuple[str, ...]:
        return tuple(lk.name for lk in self.links)

    def subtree(self, link: str) -> tuple[str, ...]:
        """The link and all its descendants, in topological order."""
        inside = {link}
        for lk in self.links[self._index[link] + 1:]:
            if self.parent(lk.name) in inside:
                inside.add(lk.name)
        return tuple(lk.name for lk in self.links if lk.name in inside)

    def chain(self, frame: str) -> tuple[str, ...]:
        """Links from the base to the link that carries `frame` (both included)."""
        link = self.frame(frame).link
        out = [link]
        while (p := self.parent(out[-1])) is not None:
            out.append(p)
        return tuple(reversed(out))

    # -- frames --------------------------------------------------------------
    def frames(self) -> Iterator[Frame]:
        """Every named frame: `fr_<link>` for each link, `fr_<joint>` for each
        joint (unless a link or user frame has that name: a URDF's joint and link
        may share a name), then the user frames."""
        taken = {f.name for lk in self.links for f in lk.frames}
        taken |= {f"fr_{lk.name}" for lk in self.links}
        for lk in self.links:
            yield Frame(f"fr_{lk.name}", lk.name, Pose(), "link")
        for j in self.joints:
            if f"fr_{j.name}" not in taken:
                yield Frame(f"fr_{j.name}", j.parent, j.placement, "joint")
        for lk in self.links:
            yield from lk.frames

    def frame_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.frames())

    def frame(self, name: str) -> Frame:
        """A frame by name; a bare link name means that link's frame `fr_<link>`."""
        if name in self._index:
            name = f"fr_{name}"
        for f in self.frames():
            if f.name == name:
                return f
        raise KeyError(name)

    def has_frame(self, name: str) -> bool:
        try:
            self.frame(name)
        except KeyError:
            return False
        return True

    def param_defaults(self) -> dict[str, float]:
        return {p.name: p.default for p in self.params}

"""URDF export: any Robot as URDF text that Pinocchio and ROS read back.

Every KinDSL link becomes a URDF link with the same frame (the joint axis is
z, so every joint's axis is `0 0 1`); user frames become massless links on
fixed joints, named after the frame (`<frame>_fixed`, with a position prefix
where needed to keep a link's frames in order for readers that sort them by
joint name); a floating base becomes a `floating`
joint from a massless `world` link (Pinocchio reads it as a free flyer, and
kindsl's importer as a floating base). Runtime parameters are frozen at their
defaults, with a warning each. Numbers are written with repr(), which reads
back to the same float.
"""

from __future__ import annotations

from collections.abc import Mapping
from xml.sax.saxutils import quoteattr

import numpy as np

from kindsl.io import rotations as rot
from kindsl.model import Frame, Inertia, Joint, JointKind, Limits, Link, Pose, Robot
from kindsl.model.expr import Value, evaluate, free_params


def _num(x: float) -> str:
    return "0" if x == 0.0 else repr(float(x))


class _Writer:
    def __init__(self, robot: Robot, params: Mapping[str, float] | None) -> None:
        self.robot = robot
        self.env = {**robot.param_defaults(), **(params or {})}
        self.lines: list[str] = []
        self.warnings: list[str] = []
        self.frozen: set[str] = set()
        self.names = {lk.name for lk in robot.links} | {f.name for f in robot.frames()}
        self.joint_names = {j.name for j in robot.joints}

    def val(self, v: Value) -> float:
        for p in sorted(free_params(v) - self.frozen):
            self.frozen.add(p)
            self.warnings.append(f"runtime parameter '{p}' frozen at {self.env[p]!r}: "
                                 "URDF has no parameters")
        return float(evaluate(v, self.env))

    def vec(self, v: tuple[Value, ...]) -> str:
        return " ".join(_num(self.val(x)) for x in v)

    def origin(self, pose: Pose, indent: str) -> str:
        r = np.array([[self.val(x) for x in row] for row in pose.rotation])
        rpy = " ".join(_num(a) for a in rot.to_rpy(r))
        return f'{indent}<origin xyz="{self.vec(pose.translation)}" rpy="{rpy}"/>'

    def unique(self, name: str, pool: set[str]) -> str:
        out, i = name, 2
        while out in pool:
            out, i = f"{name}_{i}", i + 1
        pool.add(out)
        return out

    # -- elements ------------------------------------------------------------
    def link(self, lk: Link) -> None:
        inertia = lk.inertia
        if inertia.is_zero:
            self.lines.append(f"  <link name={quoteattr(lk.name)}/>")
            return
        self.lines.append(f"  <link name={quoteattr(lk.name)}>")
        self.inertial(inertia)
        self.lines.append("  </link>")

    def inertial(self, inertia: Inertia) -> None:
        ic = inertia.tensor_about_com()
        i = [[self.val(x) for x in row] for row in ic]
        self.lines += [
            "    <inertial>",
            f'      <origin xyz="{self.vec(inertia.com)}" rpy="0 0 0"/>',
            f'      <mass value="{_num(self.val(inertia.mass))}"/>',
            f'      <inertia ixx="{_num(i[0][0])}" ixy="{_num(i[0][1])}" ixz="{_num(i[0][2])}"'
            f' iyy="{_num(i[1][1])}" iyz="{_num(i[1][2])}" izz="{_num(i[2][2])}"/>',
            "    </inertial>",
        ]

    def frame_joints(self, lk: Link) -> list[str]:
        """The names of the fixed joints of lk's frames. Readers visit a link's child
        joints by name (urdfdom's map, Pinocchio, kindsl), and so order its frames: when
        the plain `<frame>_fixed` would sort otherwise, a position prefix (`0_`, `1_`)
        keeps the frames' order, and with it the FRAME_ indices, through a round trip."""
        names = [f"{f.name}_fixed" for f in lk.frames]
        if [n.encode() for n in names] != sorted(n.encode() for n in names):
            width = len(str(len(names) - 1))
            names = [f"{k:0{width}d}_{n}" for k, n in enumerate(names)]
        return [self.unique(n, self.joint_names) for n in names]

    def frame(self, f: Frame, jname: str) -> None:
        self.lines += [
            f"  <link name={quoteattr(f.name)}/>",
            f'  <joint name={quoteattr(jname)} type="fixed">',
            f"    <parent link={quoteattr(f.link)}/>",
            f"    <child link={quoteattr(f.name)}/>",
            self.origin(f.pose, "    "),
            "  </joint>",
        ]

    def joint(self, j: Joint) -> None:
        lim = j.limits or Limits()
        ranged = lim.lower is not None or lim.upper is not None
        if j.kind is JointKind.REVOLUTE:
            jtype = "revolute" if ranged else "continuous"
        elif j.kind is JointKind.PRISMATIC:
            jtype = "prismatic"
        else:
            raise ValueError(f"joint '{j.name}': no URDF type for kind {j.kind!r}")
        self.lines += [
            f"  <joint name={quoteattr(j.name)} type=\"{jtype}\">",
            f"    <parent link={quoteattr(j.parent)}/>",
            f"    <child link={quoteattr(j.child)}/>",
            self.origin(j.placement, "    "),
            '    <axis xyz="0 0 1"/>',
        ]
        attrs = []
        if jtype != "continuous":
            attrs += [f'lower="{_num(self.val(lim.lower or 0.0))}"',
                      f'upper="{_num(self.val(lim.upper or 0.0))}"']
        if jtype != "continuous" or lim.effort is not None or lim.velocity is not None:
            # urdfdom requires effort and velocity in <limit>; 0 means "not given"
            attrs += [f'effort="{_num(self.val(lim.effort or 0.0))}"',
                      f'velocity="{_num(self.val(lim.velocity or 0.0))}"']
            self.lines.append(f"    <limit {' '.join(attrs)}/>")
        if j.mimic is not None:
            m = j.mimic
            self.lines.append(f"    <mimic joint={quoteattr(m.joint)} "
                              f'multiplier="{_num(m.multiplier)}" offset="{_num(m.offset)}"/>')
        self.lines.append("  </joint>")

    def subtree(self, name: str) -> None:
        """Depth first from `name`: a link, its frames, then each child joint and subtree.

        An explicit stack, not recursion: a chain of thousands of links is valid."""
        children: dict[str, list[Joint]] = {}
        for j in self.robot.joints:
            children.setdefault(j.parent, []).append(j)
        stack: list[Joint | str] = [name]
        while stack:
            item = stack.pop()
            if isinstance(item, Joint):
                self.joint(item)
                continue
            lk = self.robot.link(item)
            self.link(lk)
            for f, jname in zip(lk.frames, self.frame_joints(lk), strict=True):
                self.frame(f, jname)
            for j in reversed(children.get(item, [])):
                stack += [j.child, j]

    def write(self) -> str:
        r = self.robot
        source = f" from {r.source}" if r.source else ""
        self.lines += ['<?xml version="1.0"?>',
                       f"<!-- URDF of robot {r.name}, written by kindsl{source} -->",
                       f"<robot name={quoteattr(r.name)}>"]
        if r.floating:
            world = self.unique("world", self.names)
            jname = self.unique(f"{r.base.name}_floating", self.joint_names)
            self.lines += [
                f"  <link name={quoteattr(world)}/>",
                f'  <joint name={quoteattr(jname)} type="floating">',
                f"    <parent link={quoteattr(world)}/>",
                f"    <child link={quoteattr(r.base.name)}/>",
                "  </joint>",
            ]
        self.subtree(r.base.name)
        self.lines.append("</robot>")
        return "\n".join(self.lines) + "\n"


def to_urdf(robot: Robot, params: Mapping[str, float] | None = None) -> tuple[str, list[str]]:
    """The URDF text of `robot` and warnings about what URDF cannot hold."""
    w = _Writer(robot, params)
    text = w.write()
    return text, w.warnings

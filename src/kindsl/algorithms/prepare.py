"""Robot (+ parameter values) -> the constant per-link data the algorithms read.

Link index 0 is the base; link b = i + 1 is moved by joint i (robot.joints
order). `tree[i]` is the joint frame's transform from its parent link,
jointframe_X_parent, as (E, r): E = R^T of the joint's placement rotation,
r its translation (in parent coordinates). The joint's own motion is applied
after it, as a second step (see kinematics.joint_transform).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from kindsl.algorithms.ops import NUMERIC
from kindsl.model import FrameData, JointKind, Pose, Robot, evaluate, find_frame
from kindsl.spatial import RigidInertia, Transform, array, matrix


@dataclass(frozen=True)
class ModelData:
    """Constant data of one robot for given parameter values (sizes: n joints, n + 1 links).

    parents[i]: link index of joint i's parent link (0 = base), < i + 1.
    kinds[i]: the joint's kind; its motion subspace is e_z angular (revolute)
      or e_z linear (prismatic), in the child link's frame.
    tree[i]: jointframe_X_parent (constant).
    inertia[b]: link b's spatial inertia in its own frame (b = 0 the base).
    frames: every named frame of the robot (`robot.frames()` order).
    """

    robot: Robot
    floating: bool
    parents: tuple[int, ...]
    kinds: tuple[JointKind, ...]
    tree: tuple[Transform, ...]
    inertia: tuple[RigidInertia, ...]
    frames: dict[str, FrameData[Transform]]  # pose: frame_X_link

    @property
    def n(self) -> int:
        return len(self.kinds)

    def frame(self, name: str) -> FrameData[Transform]:
        """A frame by name (a bare link name means that link's frame)."""
        return find_frame(self.frames, self.robot, name)


def resolve_params(robot: Robot, params: Mapping[str, Any] | None) -> dict[str, Any]:
    """The defaults, overridden by `params`; an unknown name is a ValueError."""
    env: dict[str, Any] = dict(robot.param_defaults())
    for k, v in (params or {}).items():
        if k not in env:
            known = ", ".join(sorted(env)) or "none"
            raise ValueError(f"unknown parameter '{k}' (the model's parameters: {known})")
        env[k] = v
    return env


def _pose_transform(pose: Pose, env: Mapping[str, Any], ops: Any) -> Transform:
    rot = pose.rotation
    e = matrix([[evaluate(rot[j][i], env, ops) for j in range(3)] for i in range(3)])  # R^T
    r = array(evaluate(x, env, ops) for x in pose.translation)
    return Transform(e, r)


def prepare(robot: Robot, params: Mapping[str, Any] | None = None,
            ops: Any = NUMERIC) -> ModelData:
    """Resolve every model value (runtime parameters from `params`, else defaults)."""
    env = resolve_params(robot, params)
    ix = robot.link_index
    tree = tuple(_pose_transform(j.placement, env, ops) for j in robot.joints)
    inertia = []
    for lk in robot.links:
        m = evaluate(lk.inertia.mass, env, ops)
        c = array(evaluate(x, env, ops) for x in lk.inertia.com)
        tensor = matrix([[evaluate(x, env, ops) for x in row] for row in lk.inertia.tensor])
        inertia.append(RigidInertia(m, c * m, tensor))  # array first: m may be symbolic
    frames = {f.name: FrameData(f.name, ix(f.link), _pose_transform(f.pose, env, ops))
              for f in robot.frames()}
    return ModelData(robot, robot.floating, robot.parent_indices(),
                     tuple(j.kind for j in robot.joints), tree, tuple(inertia), frames)

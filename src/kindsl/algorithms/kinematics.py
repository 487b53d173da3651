"""Forward kinematics: joint transforms, link and frame poses, transforms between frames."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from kindsl.algorithms.ops import NUMERIC, Vector
from kindsl.algorithms.prepare import ModelData
from kindsl.model import JointKind
from kindsl.spatial import Composite, Transform, matrix, rot_z, to_homogeneous, xlt_z

# Motion subspace of each joint kind in the child link's frame (jcalc's dispatch).
_S = {JointKind.REVOLUTE: np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
      JointKind.PRISMATIC: np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])}


def motion_subspace(kind: JointKind) -> np.ndarray:
    try:
        return _S[kind]
    except KeyError:
        raise ValueError(f"unsupported joint kind {kind!r}") from None


def joint_transform(md: ModelData, i: int, qi: Any, ops: Any = NUMERIC) -> Composite:
    """Xup[i] = child_X_parent of joint i at position qi: the joint's own motion
    (rotation about / translation along z) after its constant tree transform."""
    kind = md.kinds[i]
    if kind is JointKind.REVOLUTE:
        xj = rot_z(ops.cos(qi), ops.sin(qi))
    elif kind is JointKind.PRISMATIC:
        xj = xlt_z(qi)
    else:
        raise ValueError(f"unsupported joint kind {kind!r}")
    return Composite(xj, md.tree[i])


def joint_transforms(md: ModelData, q: Vector, ops: Any = NUMERIC) -> list[Composite]:
    return [joint_transform(md, i, q[i], ops) for i in range(md.n)]


def link_transforms(md: ModelData, q: Vector, ops: Any = NUMERIC) -> list[Transform]:
    """link_X_base for every link (index 0: the base, identity)."""
    out = [Transform(np.eye(3), np.zeros(3))]
    for i, x in enumerate(joint_transforms(md, q, ops)):
        out.append(x.outer.then(x.inner.then(out[md.parents[i]])))
    return out


def frame_transform(md: ModelData, links: Sequence[Transform], name: str) -> Transform:
    """frame_X_base of a named frame, given link_transforms."""
    f = md.frame(name)
    return f.pose.then(links[f.link])


def poses(md: ModelData, q: Vector, ops: Any = NUMERIC) -> dict[str, np.ndarray]:
    """Every named frame's 4x4 pose: maps that frame's coordinates to base coordinates."""
    links = link_transforms(md, q, ops)
    return {name: to_homogeneous(frame_transform(md, links, name)) for name in md.frames}


def relative_transform(md: ModelData, q: Vector, a: str, b: str,
                       ops: Any = NUMERIC) -> Transform:
    """B_X_A (motion transform from A to B coordinates); its 4x4 `to_homogeneous`
    is A_T_B, which maps B coordinates to A coordinates."""
    links = link_transforms(md, q, ops)
    xa, xb = frame_transform(md, links, a), frame_transform(md, links, b)
    return xb.then(xa.inverse())


def homogeneous(md: ModelData, q: Vector, a: str, b: str,
                ops: Any = NUMERIC) -> np.ndarray:
    """A_T_B (4x4): maps coordinates in frame B to coordinates in frame A."""
    return to_homogeneous(relative_transform(md, q, a, b, ops))


def _matrix6(md: ModelData, q: Vector, a: str, b: str, ops: Any, force: bool) -> np.ndarray:
    x = relative_transform(md, q, a, b, ops)  # B_X_A; A_X_B is its inverse
    apply = x.inv_force if force else x.inv_motion
    cols = [apply(np.eye(6)[k]) for k in range(6)]
    return matrix([[cols[k][r] for k in range(6)] for r in range(6)])


def motion_transform(md: ModelData, q: Vector, a: str, b: str,
                     ops: Any = NUMERIC) -> np.ndarray:
    """A_X_B (6x6): maps a motion vector [angular; linear] in B coordinates to A."""
    return _matrix6(md, q, a, b, ops, force=False)


def force_transform(md: ModelData, q: Vector, a: str, b: str,
                    ops: Any = NUMERIC) -> np.ndarray:
    """A_X*_B (6x6): maps a force vector [torque; force] in B coordinates to A."""
    return _matrix6(md, q, a, b, ops, force=True)

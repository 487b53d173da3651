"""Geometric Jacobians A_J_B between any two frames."""

from __future__ import annotations

from typing import Any

import numpy as np

from kindsl.algorithms.kinematics import frame_transform, link_transforms
from kindsl.algorithms.ops import NUMERIC, Vector
from kindsl.algorithms.prepare import ModelData
from kindsl.model import JointKind
from kindsl.spatial import cross3, matrix


def _chain(md: ModelData, link: int) -> list[int]:
    """Joint indices from the base to `link`."""
    out = []
    while link != 0:
        out.append(link - 1)
        link = md.parents[link - 1]
    return out[::-1]


def jacobian(md: ModelData, q: Vector, a: str, b: str,
             ops: Any = NUMERIC) -> np.ndarray:
    """A_J_B (6 x n), rows [angular; linear]: qd -> the angular velocity of frame B
    and the linear velocity of B's origin, relative to frame A, in A coordinates.

    A joint between the base and B (not A) moves B about its axis; one between
    the base and A (not B) moves A, so B moves the opposite way as seen from A;
    joints above both move them together and give zero columns."""
    links = link_transforms(md, q, ops)
    xa, xb = frame_transform(md, links, a), frame_transform(md, links, b)
    ea, pb = xa.E, xb.r
    ca, cb = _chain(md, md.frame(a).link), _chain(md, md.frame(b).link)
    cols: list[list[Any]] = [[0.0] * 6 for _ in range(md.n)]
    for i, sign in [(i, 1.0) for i in cb if i not in ca] + [(i, -1.0) for i in ca if i not in cb]:
        x = links[i + 1]
        z, p = x.E[2], x.r  # joint axis (z of the child frame) and origin, base coordinates
        if md.kinds[i] is JointKind.REVOLUTE:
            col = [*(ea @ z), *(ea @ cross3(z, pb - p))]
        else:
            col = [0.0, 0.0, 0.0, *(ea @ z)]
        cols[i] = [sign * c for c in col]
    return matrix([[cols[i][r] for i in range(md.n)] for r in range(6)])

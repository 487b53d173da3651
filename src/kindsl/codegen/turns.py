"""Constant rotations about z: a link frame turned about its axis, a revolute joint's
angle offset. Folded at generation time (floats only), snapped where rounding leaves
an exact 0 or +-1 a few ulps off."""

from __future__ import annotations

import math

from kindsl.codegen import vec
from kindsl.codegen.vec import Mat
from kindsl.ir.graph import Num
from kindsl.ir.origins import apply
from kindsl.rounding import snap


def nonzero(x: Num) -> bool:
    return not isinstance(x, float) or x != 0.0


def cos_sin(angle: float) -> tuple[float, float]:
    """The snapped cos and sin of a constant angle (of its origin, where it has one)."""
    return snap(apply("cos", math.cos, angle)), snap(apply("sin", math.sin, angle))


def turn_cols(c: float, s: float, r: Mat[float]) -> Mat[float]:
    """r Rz(a): each row's x and y turned as vec.rzt turns a vector."""
    return (vec.rzt(c, s, r[0]), vec.rzt(c, s, r[1]), vec.rzt(c, s, r[2]))


def turn_rows(c: float, s: float, r: Mat[float]) -> Mat[float]:
    """Rz(a)^T r = (r^T Rz(a))^T: r's rows seen from axes turned by a about z."""
    return vec.transpose(turn_cols(c, s, vec.transpose(r)))


def _snap_rot(r: Mat[float]) -> Mat[float]:
    """r with each entry snapped (kindsl.rounding.snap)."""
    return ((snap(r[0][0]), snap(r[0][1]), snap(r[0][2])),
            (snap(r[1][0]), snap(r[1][1]), snap(r[1][2])),
            (snap(r[2][0]), snap(r[2][1]), snap(r[2][2])))


def reframed_rotation(r: Mat[float], parent: tuple[float, float],
                      child: tuple[float, float]) -> Mat[float]:
    """Rz(a)^T r Rz(b), snapped: a constant joint rotation r with its parent's axes turned
    by a and its child's by b, given as their (cos, sin)."""
    (cp, sp), (cb, sb) = parent, child
    return _snap_rot(turn_cols(cb, sb, turn_rows(cp, sp, r)))


def absorb_z(r: Mat[float]) -> tuple[Mat[float], tuple[float, float]]:
    """r = r1 Rz(b) with r1's bottom-left entry zero (r1 = Rz(phi) Rx(alpha)): a revolute
    joint adds b to its angle and applies r1, which has two zeros more than a full
    rotation. r itself where that saves nothing."""
    def nnz(m: Mat[float]) -> int:
        return sum(map(nonzero, (x for row in m for x in row)))

    best, off = r, (1.0, 0.0)
    # the bottom-left zero; or, for an axis along the parent's z (r = Rz(phi) diag(1,
    # +-1, +-1)), r1 = diag(1, +-1, +-1)
    for b in (math.atan2(r[2][0], r[2][1]), math.atan2(r[1][0], r[0][0]),
              -math.atan2(r[1][0], r[0][0])):
        c, s = cos_sin(b)
        r1 = _snap_rot(turn_cols(c, -s, r))
        if nnz(r1) < nnz(best):
            best, off = r1, (c, s)
    return best, off

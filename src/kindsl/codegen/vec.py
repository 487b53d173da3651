"""3-vector and 3x3 helpers over any scalar (floats and IR symbols), as plain tuples.

Plain tuples, not NumPy: zero constants stay Python floats, so products with
them cost nothing to build and fold away.
"""

from __future__ import annotations

from typing import Any, TypeAlias

V3: TypeAlias = tuple[Any, Any, Any]
M3: TypeAlias = tuple[V3, V3, V3]

ZERO: V3 = (0.0, 0.0, 0.0)
EZ: V3 = (0.0, 0.0, 1.0)


def add(a: V3, b: V3) -> V3:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: V3, b: V3) -> V3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(s: Any, a: V3) -> V3:
    return (s * a[0], s * a[1], s * a[2])


def neg(a: V3) -> V3:
    return (-a[0], -a[1], -a[2])


def dot(a: V3, b: V3) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: V3, b: V3) -> V3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def mv(m: M3, v: V3) -> V3:
    return (m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2])


def mtv(m: M3, v: V3) -> V3:
    return (m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2])


def mm(a: M3, b: M3) -> M3:
    return tuple(tuple(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]
                       for j in range(3)) for i in range(3))  # type: ignore[return-value]


def transpose(a: M3) -> M3:
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))  # type: ignore[return-value]


def rz(c: Any, s: Any, v: V3) -> V3:
    """Rz(q) v: a child-frame vector into the joint frame."""
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def rzt(c: Any, s: Any, v: V3) -> V3:
    """Rz(q)^T v: a joint-frame vector into the child frame."""
    return (c * v[0] + s * v[1], c * v[1] - s * v[0], v[2])


def rz_m(c: Any, s: Any, m: M3) -> M3:
    """Rz(q) m Rz(q)^T for a symmetric m."""
    cols = tuple(rz(c, s, (m[0][j], m[1][j], m[2][j])) for j in range(3))  # Rz m, by columns
    rows = tuple(rz(c, s, (cols[0][i], cols[1][i], cols[2][i])) for i in range(3))  # (Rz m) Rz^T
    return rows  # type: ignore[return-value]


def sym_m(m: M3) -> M3:
    """The symmetric matrix from m's upper triangle (so each entry is built once)."""
    return ((m[0][0], m[0][1], m[0][2]), (m[0][1], m[1][1], m[1][2]), (m[0][2], m[1][2], m[2][2]))


def madd(a: M3, b: M3) -> M3:
    return ((a[0][0] + b[0][0], a[0][1] + b[0][1], a[0][2] + b[0][2]),
            (a[1][0] + b[1][0], a[1][1] + b[1][1], a[1][2] + b[1][2]),
            (a[2][0] + b[2][0], a[2][1] + b[2][1], a[2][2] + b[2][2]))


def msub(a: M3, b: M3) -> M3:
    return ((a[0][0] - b[0][0], a[0][1] - b[0][1], a[0][2] - b[0][2]),
            (a[1][0] - b[1][0], a[1][1] - b[1][1], a[1][2] - b[1][2]),
            (a[2][0] - b[2][0], a[2][1] - b[2][1], a[2][2] - b[2][2]))


def skew(r: V3) -> M3:
    """[r]x, so that skew(r) v = r x v."""
    return ((0.0, -r[2], r[1]), (r[2], 0.0, -r[0]), (-r[1], r[0], 0.0))


def outer(a: V3, b: V3, s: Any) -> M3:
    """(s a) b^T."""
    sa = scale(s, a)
    return ((sa[0] * b[0], sa[0] * b[1], sa[0] * b[2]),
            (sa[1] * b[0], sa[1] * b[1], sa[1] * b[2]),
            (sa[2] * b[0], sa[2] * b[1], sa[2] * b[2]))

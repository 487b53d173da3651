"""3-vector and 3x3 helpers over any scalar (floats and IR symbols), as plain tuples.

Plain tuples, not NumPy: zero constants stay Python floats, so products with
them cost nothing to build and fold away.
"""

from __future__ import annotations

from typing import TypeAlias, TypeVar

from kindsl.ir.graph import Num

# a scalar: a float (constants folded at generation time) or an IR value
S = TypeVar("S", float, Num)
Vec: TypeAlias = tuple[S, S, S]
Mat: TypeAlias = tuple[Vec[S], Vec[S], Vec[S]]
V3: TypeAlias = Vec[Num]
M3: TypeAlias = Mat[Num]

ZERO: V3 = (0.0, 0.0, 0.0)
EZ: V3 = (0.0, 0.0, 1.0)


def floats(v: V3) -> Vec[float]:
    """v typed as the constants it holds (a model without parameters, as
    kindsl.codegen.frames reframes); TypeError for an IR value."""
    x, y, z = v
    if isinstance(x, float) and isinstance(y, float) and isinstance(z, float):
        return (x, y, z)
    raise TypeError(f"not constants: {v}")


def floats_m(m: M3) -> Mat[float]:
    return (floats(m[0]), floats(m[1]), floats(m[2]))


def add(a: Vec[S], b: Vec[S]) -> Vec[S]:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Vec[S], b: Vec[S]) -> Vec[S]:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(s: S, a: Vec[S]) -> Vec[S]:
    return (s * a[0], s * a[1], s * a[2])


def neg(a: Vec[S]) -> Vec[S]:
    return (-a[0], -a[1], -a[2])


def dot(a: Vec[S], b: Vec[S]) -> S:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: Vec[S], b: Vec[S]) -> Vec[S]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def mv(m: Mat[S], v: Vec[S]) -> Vec[S]:
    return (m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
            m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2])


def mtv(m: Mat[S], v: Vec[S]) -> Vec[S]:
    return (m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2])


def mm(a: Mat[S], b: Mat[S]) -> Mat[S]:
    return tuple(tuple(a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j]
                       for j in range(3)) for i in range(3))  # type: ignore[return-value]


def transpose(a: Mat[S]) -> Mat[S]:
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))  # type: ignore[return-value]


def rz(c: S, s: S, v: Vec[S]) -> Vec[S]:
    """Rz(q) v: a child-frame vector into the joint frame."""
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def rzt(c: S, s: S, v: Vec[S]) -> Vec[S]:
    """Rz(q)^T v: a joint-frame vector into the child frame."""
    return (c * v[0] + s * v[1], c * v[1] - s * v[0], v[2])


def rz_m(c: S, s: S, m: Mat[S]) -> Mat[S]:
    """Rz(q) m Rz(q)^T for a symmetric m."""
    cols = tuple(rz(c, s, (m[0][j], m[1][j], m[2][j])) for j in range(3))  # Rz m, by columns
    rows = tuple(rz(c, s, (cols[0][i], cols[1][i], cols[2][i])) for i in range(3))  # (Rz m) Rz^T
    return rows  # type: ignore[return-value]


def sym_m(m: Mat[S]) -> Mat[S]:
    """The symmetric matrix from m's upper triangle (so each entry is built once)."""
    return ((m[0][0], m[0][1], m[0][2]), (m[0][1], m[1][1], m[1][2]), (m[0][2], m[1][2], m[2][2]))


def madd(a: Mat[S], b: Mat[S]) -> Mat[S]:
    return ((a[0][0] + b[0][0], a[0][1] + b[0][1], a[0][2] + b[0][2]),
            (a[1][0] + b[1][0], a[1][1] + b[1][1], a[1][2] + b[1][2]),
            (a[2][0] + b[2][0], a[2][1] + b[2][1], a[2][2] + b[2][2]))


def msub(a: Mat[S], b: Mat[S]) -> Mat[S]:
    return ((a[0][0] - b[0][0], a[0][1] - b[0][1], a[0][2] - b[0][2]),
            (a[1][0] - b[1][0], a[1][1] - b[1][1], a[1][2] - b[1][2]),
            (a[2][0] - b[2][0], a[2][1] - b[2][1], a[2][2] - b[2][2]))


def skew(r: Vec[S]) -> Mat[S]:
    """[r]x, so that skew(r) v = r x v."""
    return ((0.0, -r[2], r[1]), (r[2], 0.0, -r[0]), (-r[1], r[0], 0.0))


def outer(a: Vec[S], b: Vec[S], s: S) -> Mat[S]:
    """(s a) b^T."""
    sa = scale(s, a)
    return ((sa[0] * b[0], sa[0] * b[1], sa[0] * b[2]),
            (sa[1] * b[0], sa[1] * b[1], sa[1] * b[2]),
            (sa[2] * b[0], sa[2] * b[1], sa[2] * b[2]))

"""Spatial vectors, Pluecker transforms as (E, r), rigid-body inertia, cross products.

See the package docstring for conventions. Featherstone, Rigid Body Dynamics
Algorithms (2008), chapter 2 and table 2.8, with the same names.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from numbers import Real
from typing import Any, Protocol

import numpy as np

Arr = np.ndarray


def array(xs: Iterable[Any]) -> Arr:
    """A 1-D array: float64 when every entry is a number, else dtype=object."""
    items = list(xs)
    if all(isinstance(x, Real) for x in items):
        return np.array(items, dtype=float)
    out = np.empty(len(items), dtype=object)
    out[:] = items
    return out


def matrix(rows: Sequence[Sequence[Any]]) -> Arr:
    """A 2-D array from rows, float64 or dtype=object like `array`."""
    items = [list(r) for r in rows]
    if all(isinstance(x, Real) for r in items for x in r):
        return np.array(items, dtype=float).reshape(len(items), -1)
    out = np.empty((len(items), len(items[0]) if items else 0), dtype=object)
    for i, r in enumerate(items):
        for j, x in enumerate(r):
            out[i, j] = x
    return out


def cross3(a: Arr, b: Arr) -> Arr:
    return array((a[1] * b[2] - a[2] * b[1],
                  a[2] * b[0] - a[0] * b[2],
                  a[0] * b[1] - a[1] * b[0]))


def skew(a: Arr) -> Arr:
    """[a]x, so that skew(a) @ b == cross3(a, b)."""
    return matrix(((0.0, -a[2], a[1]), (a[2], 0.0, -a[0]), (-a[1], a[0], 0.0)))


def _join(a: Arr, b: Arr) -> Arr:
    return array((*a, *b))


def crm(v: Arr, m: Arr) -> Arr:
    """v x m, the motion cross product: [w x mw; w x mv + v x mw]."""
    w, u = v[:3], v[3:]
    return _join(cross3(w, m[:3]), cross3(w, m[3:]) + cross3(u, m[:3]))


def crf(v: Arr, f: Arr) -> Arr:
    """v x* f, the force cross product: [w x n + v x f; w x f]."""
    w, u = v[:3], v[3:]
    return _join(cross3(w, f[:3]) + cross3(u, f[3:]), cross3(w, f[3:]))


class SpatialTransform(Protocol):
    """What algorithms need of a transform B_X_A (child B, parent A)."""

    def motion(self, m: Arr) -> Arr: ...              # B_X_A m
    def force(self, f: Arr) -> Arr: ...               # B_X*_A f
    def inv_motion(self, m: Arr) -> Arr: ...          # A_X_B m
    def inv_force(self, f: Arr) -> Arr: ...           # A_X*_B f = (B_X_A)^T f
    def inertia_to_parent(self, i: RigidInertia) -> RigidInertia: ...  # X^T I X
    def matrix_to_parent(self, a: Arr) -> Arr: ...    # X^T A X, A a 6x6 symmetric


@dataclass(frozen=True)
class Transform:
    """B_X_A = rot(E) xlt(r): E = B_R_A, r = B's origin in A coordinates."""

    E: Arr
    r: Arr

    def motion(self, m: Arr) -> Arr:
        w = m[:3]
        return _join(self.E @ w, self.E @ (m[3:] - cross3(self.r, w)))

    def force(self, f: Arr) -> Arr:
        return _join(self.E @ (f[:3] - cross3(self.r, f[3:])), self.E @ f[3:])

    def inv_motion(self, m: Arr) -> Arr:
        w = self.E.T @ m[:3]
        return _join(w, self.E.T @ m[3:] + cross3(self.r, w))

    def inv_force(self, f: Arr) -> Arr:
        fl = self.E.T @ f[3:]
        return _join(self.E.T @ f[:3] + cross3(self.r, fl), fl)

    def inertia_to_parent(self, i: RigidInertia) -> RigidInertia:
        """The inertia, given in B, expressed in A (table 2.8 of RBDA)."""
        et = self.E.T
        h = et @ i.h
        rx, hx = skew(self.r), skew(h)
        ibar = et @ i.I @ self.E - rx @ hx - hx @ rx - (rx @ rx) * i.m
        return RigidInertia(i.m, h + self.r * i.m, ibar)

    def matrix_to_parent(self, a: Arr) -> Arr:
        # X^T A X = C X with C = X^T A; C X = (X^T C^T)^T, column by column.
        c = [self.inv_force(a[:, k]) for k in range(6)]      # columns of C
        rows = [list(self.inv_force(array(ck[j] for ck in c))) for j in range(6)]
        return matrix(rows)  # row j of C X is (X^T (row j of C))^T

    def then(self, inner: Transform) -> Transform:
        """(C_X_B = self) after (B_X_A = inner): C_X_A."""
        return Transform(self.E @ inner.E, inner.r + inner.E.T @ self.r)

    def inverse(self) -> Transform:
        """A_X_B."""
        return Transform(self.E.T, -(self.E @ self.r))


@dataclass(frozen=True)
class Composite:
    """outer after inner (C_X_A = C_X_B B_X_A), kept as two steps so that the
    zeros of a joint's own transform survive in traced code."""

    outer: Transform
    inner: Transform

    def motion(self, m: Arr) -> Arr:
        return self.outer.motion(self.inner.motion(m))

    def force(self, f: Arr) -> Arr:
        return self.outer.force(self.inner.force(f))

    def inv_motion(self, m: Arr) -> Arr:
        return self.inner.inv_motion(self.outer.inv_motion(m))

    def inv_force(self, f: Arr) -> Arr:
        return self.inner.inv_force(self.outer.inv_force(f))

    def inertia_to_parent(self, i: RigidInertia) -> RigidInertia:
        return self.inner.inertia_to_parent(self.outer.inertia_to_parent(i))

    def matrix_to_parent(self, a: Arr) -> Arr:
        return self.inner.matrix_to_parent(self.outer.matrix_to_parent(a))

    def flat(self) -> Transform:
        return self.outer.then(self.inner)


def rot_z(c: Any, s: Any) -> Transform:
    """B_X_A for B rotated by angle q about A's z (c = cos q, s = sin q): E = Rz(q)^T."""
    return Transform(matrix(((c, s, 0.0), (-s, c, 0.0), (0.0, 0.0, 1.0))),
                     np.zeros(3))


def xlt_z(d: Any) -> Transform:
    """B_X_A for B translated by d along A's z."""
    return Transform(np.eye(3), array((0.0, 0.0, d)))


@dataclass(frozen=True)
class RigidInertia:
    """Spatial inertia of a rigid body in some frame: mass m, h = m c (c the CoM),
    I the 3x3 rotational inertia about the frame's origin, all in that frame."""

    m: Any
    h: Arr
    I: Arr  # noqa: E741 (Featherstone's name)

    @staticmethod
    def zero() -> RigidInertia:
        return RigidInertia(0.0, np.zeros(3), np.zeros((3, 3)))

    def __add__(self, o: RigidInertia) -> RigidInertia:
        return RigidInertia(self.m + o.m, self.h + o.h, self.I + o.I)

    def apply(self, v: Arr) -> Arr:
        """I v = [I w + h x v; m v - h x w]."""
        w, u = v[:3], v[3:]
        return _join(self.I @ w + cross3(self.h, u), u * self.m - cross3(self.h, w))

    def to_matrix(self) -> Arr:
        """The 6x6 matrix [I, hx; hx^T, m 1]."""
        hx = skew(self.h)
        m = self.m
        top = [[*self.I[k], *hx[k]] for k in range(3)]
        bottom = [[*(-hx[k]), *(np.eye(3)[k] * m)] for k in range(3)]
        return matrix(top + bottom)


def solve_spd(a: Arr, b: Arr) -> Arr:
    """x = a^-1 b for a small symmetric positive definite a, by LDL^T without
    pivoting: divisions by the pivots only, no branches (traceable)."""
    n = len(b)
    lo = [[a[i][j] for j in range(n)] for i in range(n)]
    d: list[Any] = [0.0] * n
    for j in range(n):
        dj = lo[j][j] - sum((lo[j][k] * lo[j][k] * d[k] for k in range(j)), 0.0)
        d[j] = dj
        for i in range(j + 1, n):
            lo[i][j] = (lo[i][j] - sum((lo[i][k] * lo[j][k] * d[k] for k in range(j)), 0.0)) / dj
    y: list[Any] = [0.0] * n
    for i in range(n):
        y[i] = b[i] - sum((lo[i][k] * y[k] for k in range(i)), 0.0)
    x: list[Any] = [0.0] * n
    for i in reversed(range(n)):
        x[i] = y[i] / d[i] - sum((lo[k][i] * x[k] for k in range(i + 1, n)), 0.0)
    return array(x)


def to_homogeneous(x: Transform) -> Arr:
    """The 4x4 T = [R p; 0 1] of B_X_A mapping B coordinates to A: R = E^T, p = r."""
    rt = x.E.T
    return matrix([[*rt[0], x.r[0]], [*rt[1], x.r[1]], [*rt[2], x.r[2]],
                   [0.0, 0.0, 0.0, 1.0]])

"""Joint-space inertia matrix by the composite-rigid-body algorithm (RBDA 6.2, 9.5),
and its sparse L^T L factorisation along the tree's branches (RBDA 6.5)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from kindsl.algorithms.kinematics import joint_transforms, motion_subspace
from kindsl.algorithms.ops import NUMERIC, Vector
from kindsl.algorithms.prepare import ModelData
from kindsl.spatial import array, matrix


def crba(md: ModelData, q: Vector, ops: Any = NUMERIC) -> np.ndarray:
    """M(q): n x n for a fixed base; (6 + n) square for a floating base, the
    base's 6 rows and columns first ([angular; linear], base coordinates)."""
    xup = joint_transforms(md, q, ops)
    nb = 6 if md.floating else 0
    size = nb + md.n
    m: list[list[Any]] = [[0.0] * size for _ in range(size)]
    ic = list(md.inertia)
    for i in reversed(range(md.n)):
        p = md.parents[i]
        if p != 0 or md.floating:
            ic[p] = ic[p] + xup[i].inertia_to_parent(ic[i + 1])
    for i in range(md.n):
        f = ic[i + 1].apply(motion_subspace(md.kinds[i]))
        m[nb + i][nb + i] = motion_subspace(md.kinds[i]) @ f
        j = i
        while md.parents[j] != 0:  # up the branch: f = X^T f, one ancestor at a time
            f = xup[j].inv_force(f)
            j = md.parents[j] - 1
            m[nb + i][nb + j] = m[nb + j][nb + i] = motion_subspace(md.kinds[j]) @ f
        if md.floating:
            f = xup[j].inv_force(f)
            for k in range(6):
                m[k][nb + i] = m[nb + i][k] = f[k]
    if md.floating:
        m0 = ic[0].to_matrix()
        for r in range(6):
            m[r][:6] = list(m0[r])
    return matrix(m)


def expanded_parents(md: ModelData) -> tuple[int, ...]:
    """lambda(k) for each row k of M (-1: none). A floating base's 6 DoFs form a
    chain, and the joints on the base hang from its last one."""
    if not md.floating:
        return tuple(p - 1 for p in md.parents)
    return (-1, 0, 1, 2, 3, 4, *(5 if p == 0 else 5 + p for p in md.parents))


def ltl(m: np.ndarray, lam: Sequence[int], ops: Any = NUMERIC) -> np.ndarray:
    """L lower triangular with M = L^T L; nonzeros only at (k, ancestor of k)."""
    n = len(lam)
    a: list[list[Any]] = [[m[i][j] for j in range(n)] for i in range(n)]
    for k in reversed(range(n)):
        a[k][k] = ops.sqrt(a[k][k])
        i = lam[k]
        while i >= 0:
            a[k][i] = a[k][i] / a[k][k]
            i = lam[i]
        i = lam[k]
        while i >= 0:
            j = i
            while j >= 0:
                a[i][j] = a[i][j] - a[k][i] * a[k][j]
                j = lam[j]
            i = lam[i]
    out: list[list[Any]] = [[0.0] * n for _ in range(n)]
    for k in range(n):
        j = k
        while j >= 0:
            out[k][j] = a[k][j]
            j = lam[j]
    return matrix(out)


def ltl_solve(lo: np.ndarray, lam: Sequence[int], b: Vector) -> np.ndarray:
    """x = M^-1 b = L^-1 L^-T b, visiting only the nonzeros of L."""
    n = len(lam)
    x: list[Any] = list(b)
    for k in reversed(range(n)):  # L^T y = b
        x[k] = x[k] / lo[k][k]
        i = lam[k]
        while i >= 0:
            x[i] = x[i] - lo[k][i] * x[k]
            i = lam[i]
    for k in range(n):  # L x = y
        i = lam[k]
        while i >= 0:
            x[k] = x[k] - lo[k][i] * x[i]
            i = lam[i]
        x[k] = x[k] / lo[k][k]
    return array(x)


def ltl_inverse(lo: np.ndarray, lam: Sequence[int]) -> np.ndarray:
    """M^-1, column by column from the factor."""
    n = len(lam)
    cols = [ltl_solve(lo, lam, [1.0 if r == c else 0.0 for r in range(n)]) for c in range(n)]
    return matrix([[cols[c][r] for c in range(n)] for r in range(n)])

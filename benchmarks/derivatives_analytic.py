"""The recursive analytical derivatives of inverse dynamics, in base coordinates (the
form of Carpentier and Mansard, RSS 2018), on the reference's spatial algebra: a
prototype to count, traced into the IR (derivatives_ops.py), and checked against
the dual-number oracle. Any scalar (floats, or IR symbols through `ops`).

Everything is in base coordinates. Moving q_j turns the subtree of j rigidly about
S_j; with Psi_d_j = v_p x S_j and Psi_dd_j = a_p x S_j + v_p x Psi_d_j (p = j's
parent), IC, BC and F the composite inertia, composite "Coriolis" matrix
BC = sum D_k, D_k u = I_k (u x v_k) + u x* (I_k v_k) + v_k x* (I_k u), and force of
a subtree, for i below-or-at j's ancestors (j <= i) and j strictly below i:
    dtau_i/dq_j  = u_i . Psi_dd_j + w_i . Psi_d_j   (j <= i),  S_i . X_j   (i < j)
    dtau_i/dqd_j = 2 u_i . Psi_d_j + w_i . S_j      (j <= i),  S_i . Y_j   (i < j)
with u_i = IC_i S_i, w_i = BC_i^T S_i, X_j = IC_j Psi_dd_j + BC_j Psi_d_j + S_j x* F_j,
Y_j = 2 IC_j Psi_d_j + BC_j S_j. A floating base's wrench rows are X_j, Y_j; its
velocity columns BC_i + IC_i (v_0 x) (the base is a 6-DoF joint whose own velocity
moves every body), projected by S_i for the joints.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from kindsl.algorithms.kinematics import link_transforms, motion_subspace
from kindsl.algorithms.ops import NUMERIC
from kindsl.algorithms.prepare import ModelData
from kindsl.algorithms.rnea import gravity_acceleration
from kindsl.spatial import array, crf, crm, matrix

Vec = np.ndarray


def _dot(a: Vec, b: Vec) -> Any:
    return sum((a[k] * b[k] for k in range(6)), 0.0)


def _columns(f: Any) -> Vec:
    """The 6x6 matrix of a linear map of 6-vectors, column by column."""
    cols = [f(np.eye(6)[m]) for m in range(6)]
    return matrix([[cols[m][r] for m in range(6)] for r in range(6)])


def _mv(a: Vec, x: Vec) -> Vec:
    return array(_dot(a[r], x) for r in range(6))


def _mtv(a: Vec, x: Vec) -> Vec:
    return array(_dot(a[:, r], x) for r in range(6))


def _bodies(md: ModelData, q: Any, qd: Any, qdd: Any, v0: Vec, a0: Vec, ops: Any
            ) -> dict[str, list[Any]]:
    """Forward pass in base coordinates: S, v, a, Psi_d, Psi_dd, I (6x6), D, f per link."""
    xs = link_transforms(md, q, ops)
    out: dict[str, list[Any]] = {k: [None] * (md.n + 1) for k in
                                 ("s", "v", "a", "pd", "pdd", "i", "d", "f")}
    out["v"][0], out["a"][0] = v0, a0
    for b in range(md.n + 1):
        inertia = xs[b].inertia_to_parent(md.inertia[b])  # in base coordinates
        if b > 0:
            p, i = md.parents[b - 1], b - 1
            s = xs[b].inv_motion(motion_subspace(md.kinds[i]))
            vp, ap = out["v"][p], out["a"][p]
            out["s"][b], out["pd"][b] = s, crm(vp, s)
            out["pdd"][b] = crm(ap, s) + crm(vp, out["pd"][b])
            out["v"][b] = vp + s * qd[i]
            out["a"][b] = ap + s * qdd[i] + out["pd"][b] * qd[i]
        v, a = out["v"][b], out["a"][b]
        h = inertia.apply(v)
        out["i"][b] = inertia.to_matrix()
        out["d"][b] = _columns(lambda u, v=v, h=h, ii=inertia:
                               ii.apply(crm(u, v)) + crf(u, h) + crf(v, ii.apply(u)))
        out["f"][b] = inertia.apply(a) + crf(v, h)
    return out


def analytic_rnea_derivatives(md: ModelData, q: Any, qd: Any, qdd: Any, gravity: Any,
                              base_velocity: Sequence[Any] | None = None,
                              base_acceleration: Sequence[Any] | None = None,
                              ops: Any = NUMERIC
                              ) -> tuple[list[list[Any]], list[list[Any]], list[Any]]:
    """(dtau_dq, dtau_dqd) as nested lists, rows and columns as the oracle's
    (kindsl.algorithms.derivatives): base wrench rows and base velocity columns first;
    and the per-link 6-vectors that the pair terms dot (what a loop over pairs reads)."""
    n, nb = md.n, 6 if md.floating else 0
    v0 = array(base_velocity) if md.floating else np.zeros(6)
    a0 = (array(base_acceleration) if md.floating else np.zeros(6)) \
        - gravity_acceleration(gravity)
    bd = _bodies(md, q, qd, qdd, v0, a0, ops)
    ic, bc, fc = list(bd["i"]), list(bd["d"]), list(bd["f"])
    for i in reversed(range(n)):
        b, p = i + 1, md.parents[i]
        ic[p], bc[p], fc[p] = ic[p] + ic[b], bc[p] + bc[b], fc[p] + fc[b]
    dq = [[0.0] * n for _ in range(nb + n)]
    dv = [[0.0] * (nb + n) for _ in range(nb + n)]
    vectors: list[Any] = []
    for b in range(1, n + 1):
        s, pd, pdd = bd["s"][b], bd["pd"][b], bd["pdd"][b]
        u, w = _mv(ic[b], s), _mtv(bc[b], s)
        x = _mv(ic[b], pdd) + _mv(bc[b], pd) + crf(s, fc[b])
        y = _mv(ic[b], pd) * 2.0 + _mv(bc[b], s)
        vectors += [*s, *pd, *pdd, *u, *w, *x, *y]
        for r in range(nb):  # the base wrench: the subtree's whole force
            dq[r][b - 1], dv[r][nb + b - 1] = x[r], y[r]
        j = b
        while j > 0:  # j from b up to the root: pairs (j <= i = b) and (i = j < b)
            dq[nb + b - 1][j - 1] = _dot(u, bd["pdd"][j]) + _dot(w, bd["pd"][j])
            dv[nb + b - 1][nb + j - 1] = _dot(u, bd["pd"][j]) * 2.0 + _dot(w, bd["s"][j])
            if j != b:
                dq[nb + j - 1][b - 1] = _dot(bd["s"][j], x)
                dv[nb + j - 1][nb + b - 1] = _dot(bd["s"][j], y)
            j = md.parents[j - 1]
        if nb:
            row = w - crf(v0, u)  # w^T + u^T (v0 x), as a column
            for m in range(6):
                dv[nb + b - 1][m] = row[m]
    if nb:
        base = bc[0] + _columns(lambda e: _mv(ic[0], crm(v0, e)))
        for r in range(6):
            dv[r][:6] = list(base[r])
    return dq, dv, vectors

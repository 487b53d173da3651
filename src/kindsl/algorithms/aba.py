"""Forward dynamics by the articulated-body algorithm, fixed and floating base
(RBDA table 7.1 and table 9.6; spatial_v2 FDab, FDfb)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from kindsl.algorithms.kinematics import joint_transforms, motion_subspace
from kindsl.algorithms.ops import NUMERIC, Vector
from kindsl.algorithms.prepare import ModelData
from kindsl.algorithms.rnea import DEFAULT_GRAVITY, gravity_acceleration
from kindsl.spatial import array, crf, crm, solve_spd

Vec = np.ndarray


def _aba(md: ModelData, q: Vector, qd: Vector, tau: Vector,
         v0: Vec, a0: Vec | None, gravity: Vector,
         f_ext: Sequence[Vec | None] | None, ops: Any) -> tuple[Vec, Vec]:
    """a0 None: floating base, solved for (zero base wrench); else the base's
    fictitious acceleration (fixed: -a_g). Gravity enters only as the base's
    fictitious acceleration a_true - a_g. Returns (base's true acceleration, qdd)."""
    xup = joint_transforms(md, q, ops)
    floating = a0 is None
    v, c = [v0], [np.zeros(6)]
    ia = [inertia.to_matrix() for inertia in md.inertia]
    pa = [crf(v0, md.inertia[0].apply(v0))]
    for i in range(md.n):
        s = motion_subspace(md.kinds[i])
        vj = s * qd[i]
        v.append(xup[i].motion(v[md.parents[i]]) + vj)
        c.append(crm(v[-1], vj))
        pa.append(crf(v[-1], md.inertia[i + 1].apply(v[-1])))
    if f_ext is not None:
        pa = [p if fe is None else p - fe for p, fe in zip(pa, f_ext, strict=True)]
    u_, d_, uu = [], [], []
    for i in reversed(range(md.n)):
        b, p, s = i + 1, md.parents[i], motion_subspace(md.kinds[i])
        u = ia[b] @ s               # U = IA S
        d = s @ u                   # D = S^T U
        uu_i = tau[i] - s @ pa[b]   # u = tau - S^T pA
        u_.append(u)
        d_.append(d)
        uu.append(uu_i)
        if p != 0 or floating:
            dinv = 1.0 / d
            ia_art = ia[b] - np.outer(u, u * dinv)
            pa_art = pa[b] + ia_art @ c[b] + u * (uu_i * dinv)
            ia[p] = ia[p] + xup[i].matrix_to_parent(ia_art)
            pa[p] = pa[p] + xup[i].inv_force(pa_art)
    u_.reverse()
    d_.reverse()
    uu.reverse()
    ag = gravity_acceleration(gravity)
    base = -solve_spd(ia[0], pa[0]) if a0 is None else a0  # fictitious when floating: -a_g
    a = [base]
    qdd = []
    for i in range(md.n):
        ai = xup[i].motion(a[md.parents[i]]) + c[i + 1]
        qddi = (uu[i] - u_[i] @ ai) / d_[i]
        qdd.append(qddi)
        a.append(ai + motion_subspace(md.kinds[i]) * qddi)
    return a[0] + ag, array(qdd)


def aba(md: ModelData, q: Vector, qd: Vector, tau: Vector,
        gravity: Vector = DEFAULT_GRAVITY,
        f_ext: Sequence[Vec | None] | None = None, ops: Any = NUMERIC) -> Vec:
    """Fixed base: qdd (n) = M^-1 (tau - C qd - g + sum J^T f_ext)."""
    _, qdd = _aba(md, q, qd, tau, np.zeros(6), -gravity_acceleration(gravity), gravity,
                  f_ext, ops)
    return qdd


def aba_floating(md: ModelData, q: Vector, qd: Vector, tau: Vector,
                 base_velocity: Vector, gravity: Vector = DEFAULT_GRAVITY,
                 f_ext: Sequence[Vec | None] | None = None,
                 ops: Any = NUMERIC) -> tuple[Vec, Vec]:
    """Floating, unactuated base: (base acceleration (6), qdd (n)), base
    velocity and acceleration spatial, in base coordinates."""
    return _aba(md, q, qd, tau, array(base_velocity), None, gravity, f_ext, ops)

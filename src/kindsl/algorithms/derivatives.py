"""Partial derivatives of inverse and forward dynamics: the oracle, by dual numbers.

rnea_derivatives and aba_derivatives run rnea / rnea_floating and aba /
aba_floating once on dual numbers (kindsl.algorithms.dual) that carry a
tangent for every input coordinate, so each derivative comes from the
algorithm itself, exact to rounding, with no formula of its own to get wrong.

Layout (kindsl's conventions: no base pose in q; base velocity, acceleration
and gravity in base coordinates; spatial vectors [angular; linear]). With n
joints and nb = 6 for a floating base (else 0):
  rows of ID: tau (n); floating: [base wrench [torque; force] (6); tau (n)].
  rows of FD: qdd (n); floating: [base acceleration (6); qdd (n)].
  dtau_dq, dqdd_dq: rows x n (joint positions).
  dtau_dqd, dqdd_dqd: rows x (nb + n), columns [base velocity; qd].
  M = dtau_dqdd: (nb + n) square, columns [base acceleration; qdd] (crba's M).
  dqdd_dtau: rows x n, the joint-torque columns of M^-1 (the base is unactuated).
  dtau_dgravity, dqdd_dgravity: rows x 3 (gravity in base coordinates).

Pinocchio's free-flyer derivatives (computeRNEADerivatives,
computeABADerivatives) from these, the base at any pose, g in base
coordinates: Pinocchio orders velocities and wrenches [linear; angular], in
the base (local) frame, which is kindsl's base coordinates; reorder rows and
columns accordingly. Its q-derivative columns for the base are the base
pose's tangent (local translation, local rotation). Gravity is uniform, so the
translation columns are zero. A local rotation d(theta) of the base turns
the world's gravity, seen in base coordinates, by g -> g + g x d(theta) =
g + skew(g) d(theta) (base velocity and acceleration, being local, stay), so
the rotation columns are dtau_dgravity @ skew(g) (and dqdd_dgravity @
skew(g)); the joint columns are dtau_dq. Its dtau_dv, M, ddq_dv, Minv are
ours reordered, Minv's joint columns being dqdd_dtau.
(tests/test_derivatives_pinocchio.py checks all of it.)

Mimic joints: coupled_rnea_derivatives and coupled_aba_derivatives take the
independent coordinates (kindsl.model.coupling): ID by the chain rule,
G^T (full tree's derivatives) G; FD by the identities of M qdd = tau - h:
dqdd/dx = -M^-1 dID/dx at qdd = FD, dqdd/dtau = M^-1 (its joint columns).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.dual import DualMath, seeds, tangents, values
from kindsl.algorithms.ops import Vector
from kindsl.algorithms.prepare import ModelData
from kindsl.algorithms.rnea import DEFAULT_GRAVITY, rnea, rnea_floating
from kindsl.model.coupling import Coupling

Vec = np.ndarray


@dataclass(frozen=True)
class IDDerivatives:
    """Inverse dynamics and its partial derivatives (layout: the module docstring)."""

    tau: Vec
    dtau_dq: Vec
    dtau_dqd: Vec
    M: Vec
    dtau_dgravity: Vec


@dataclass(frozen=True)
class FDDerivatives:
    """Forward dynamics and its partial derivatives (layout: the module docstring)."""

    qdd: Vec
    dqdd_dq: Vec
    dqdd_dqd: Vec
    dqdd_dtau: Vec
    dqdd_dgravity: Vec


def _base(md: ModelData, x: Vector | None) -> list[float]:
    """A floating base's 6-vector (default zero); nothing for a fixed base."""
    if not md.floating:
        return []
    return [0.0] * 6 if x is None else [float(v) for v in x]


def _split(jac: Vec, sizes: Sequence[int]) -> list[Vec]:
    """The Jacobian's columns, group by group."""
    edges = np.cumsum([0, *sizes])
    return [jac[:, a:b] for a, b in pairwise(edges)]


def rnea_derivatives(md: ModelData, q: Vector, qd: Vector, qdd: Vector,
                     gravity: Vector = DEFAULT_GRAVITY,
                     f_ext: Sequence[Vec | None] | None = None,
                     base_velocity: Vector | None = None,
                     base_acceleration: Vector | None = None) -> IDDerivatives:
    """ID and its derivatives in q, [base velocity; qd], [base acceleration; qdd] and
    gravity; f_ext (rnea's) held constant in link coordinates. The base's vectors are
    those of a floating base (default zero), ignored for a fixed one."""
    bv, ba = _base(md, base_velocity), _base(md, base_acceleration)
    groups = [list(q), bv + list(qd), ba + list(qdd), list(gravity)]
    sq, sv, sa, sg = seeds(groups)
    nb = len(bv)
    if md.floating:
        w, tau = rnea_floating(md, sq, sv[6:], sa[6:], sv[:6], sa[:6], sg, f_ext, DualMath)
        out = [*w, *tau]
    else:
        out = list(rnea(md, sq, sv, sa, sg, f_ext, DualMath))
    dq, dv, da, dg = _split(tangents(out, sum(len(g) for g in groups)),
                            [md.n, nb + md.n, nb + md.n, 3])
    return IDDerivatives(values(out), dq, dv, da, dg)


def aba_derivatives(md: ModelData, q: Vector, qd: Vector, tau: Vector,
                    gravity: Vector = DEFAULT_GRAVITY,
                    f_ext: Sequence[Vec | None] | None = None,
                    base_velocity: Vector | None = None) -> FDDerivatives:
    """FD (ABA, a floating base unactuated) and its derivatives in q, [base velocity;
    qd], tau and gravity; f_ext held constant in link coordinates."""
    bv = _base(md, base_velocity)
    groups = [list(q), bv + list(qd), list(tau), list(gravity)]
    sq, sv, st, sg = seeds(groups)
    if md.floating:
        a, qdd = aba_floating(md, sq, sv[6:], st, sv[:6], sg, f_ext, DualMath)
        out = [*a, *qdd]
    else:
        out = list(aba(md, sq, sv, st, sg, f_ext, DualMath))
    dq, dv, dt, dg = _split(tangents(out, sum(len(g) for g in groups)),
                            [md.n, len(bv) + md.n, md.n, 3])
    return FDDerivatives(values(out), dq, dv, dt, dg)


def coupled_rnea_derivatives(md: ModelData, c: Coupling, q: Vector, qd: Vector,
                             qdd: Vector, gravity: Vector = DEFAULT_GRAVITY,
                             f_ext: Sequence[Vec | None] | None = None,
                             base_velocity: Vector | None = None,
                             base_acceleration: Vector | None = None) -> IDDerivatives:
    """rnea_derivatives over the independent coordinates of a coupling (mimic joints):
    the full tree's at q_full = G q + offset, mapped by G."""
    full = rnea_derivatives(md, c.q_full(np.asarray(q)), c.v_full(np.asarray(qd)),
                            c.v_full(np.asarray(qdd)), gravity, f_ext, base_velocity,
                            base_acceleration)
    gv = c.with_base() if md.floating else c.matrix
    return IDDerivatives(gv.T @ full.tau, gv.T @ full.dtau_dq @ c.matrix,
                         gv.T @ full.dtau_dqd @ gv, gv.T @ full.M @ gv,
                         gv.T @ full.dtau_dgravity)


def coupled_aba_derivatives(md: ModelData, c: Coupling, q: Vector, qd: Vector,
                            tau: Vector, gravity: Vector = DEFAULT_GRAVITY,
                            f_ext: Sequence[Vec | None] | None = None,
                            base_velocity: Vector | None = None) -> FDDerivatives:
    """FD over the independent coordinates and its derivatives, by the identities:
    qdd = M^-1 (tau - ID(qdd = 0)), then -M^-1 times ID's derivatives at that qdd."""
    nb, k = (6 if md.floating else 0), len(c.independent)
    rest = coupled_rnea_derivatives(md, c, q, qd, np.zeros(k), gravity, f_ext, base_velocity)
    acc = np.linalg.solve(rest.M, np.concatenate([np.zeros(nb), np.asarray(tau)]) - rest.tau)
    d = coupled_rnea_derivatives(md, c, q, qd, acc[nb:], gravity, f_ext, base_velocity,
                                 acc[:nb])
    minv = np.linalg.inv(d.M)
    return FDDerivatives(acc, -minv @ d.dtau_dq, -minv @ d.dtau_dqd, minv[:, nb:],
                         -minv @ d.dtau_dgravity)

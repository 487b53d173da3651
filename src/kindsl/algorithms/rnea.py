"""Inverse dynamics by Newton-Euler (RNEA), fixed and floating base (RBDA 5.3, 9.5).

Every spatial quantity of link b is in link b's coordinates; the base's in
base coordinates. `gravity` is the 3-vector of gravitational acceleration in
base coordinates; it enters as a fictitious base acceleration -a_g.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from kindsl.algorithms.kinematics import joint_transforms, motion_subspace
from kindsl.algorithms.ops import NUMERIC, Vector
from kindsl.algorithms.prepare import ModelData
from kindsl.spatial import Composite, array, crf, crm, solve_spd

DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
Vec = np.ndarray


def gravity_acceleration(gravity: Vector) -> Vec:
    """a_g = [0; g] as a spatial acceleration."""
    return array((0.0, 0.0, 0.0, *gravity))


def _forward_pass(md: ModelData, xup: list[Composite], qd: Vector, qdd: Vector,
                  v0: Vec, a0: Vec, f_ext: Sequence[Vec | None] | None,
                  with_base: bool) -> tuple[list, list, list]:
    """Velocities, accelerations and the net body forces f = I a + v x* I v - f_ext
    (the base's only `with_base`, else zero)."""
    i0 = md.inertia[0]
    f0 = i0.apply(a0) + crf(v0, i0.apply(v0)) if with_base else np.zeros(6)
    v, a, f = [v0], [a0], [f0]
    for i in range(md.n):
        p, s = md.parents[i], motion_subspace(md.kinds[i])
        vj = s * qd[i]
        v.append(xup[i].motion(v[p]) + vj)
        a.append(xup[i].motion(a[p]) + s * qdd[i] + crm(v[-1], vj))
        inertia = md.inertia[i + 1]
        f.append(inertia.apply(a[-1]) + crf(v[-1], inertia.apply(v[-1])))
    if f_ext is not None:
        f = [fb if fe is None else fb - fe for fb, fe in zip(f, f_ext, strict=True)]
    return v, a, f


def _backward_pass(md: ModelData, xup: list[Composite], f: list[Vec],
                   to_base: bool) -> list[Any]:
    """tau_i = S_i^T f_i while the forces accumulate towards the root."""
    tau: list[Any] = [None] * md.n
    for i in reversed(range(md.n)):
        b, p = i + 1, md.parents[i]
        tau[i] = motion_subspace(md.kinds[i]) @ f[b]
        if p != 0 or to_base:
            f[p] = f[p] + xup[i].inv_force(f[b])
    return tau


def rnea(md: ModelData, q: Vector, qd: Vector, qdd: Vector,
         gravity: Vector = DEFAULT_GRAVITY,
         f_ext: Sequence[Vec | None] | None = None, ops: Any = NUMERIC) -> Vec:
    """Fixed base: tau (n) = M qdd + C qd + g - sum J^T f_ext.

    f_ext: None, or for every link (n + 1, base first) None or the external
    spatial force on it, in that link's coordinates."""
    xup = joint_transforms(md, q, ops)
    zero = np.zeros(6)
    _, _, f = _forward_pass(md, xup, qd, qdd, zero, -gravity_acceleration(gravity), f_ext,
                            with_base=False)
    return array(_backward_pass(md, xup, f, to_base=False))


def gravity_terms(md: ModelData, q: Vector, gravity: Vector = DEFAULT_GRAVITY,
                  ops: Any = NUMERIC) -> Vec:
    """g(q) (n): the torques that hold the robot still against gravity."""
    zero = [0.0] * md.n
    return rnea(md, q, zero, zero, gravity, ops=ops)


def nonlinear_terms(md: ModelData, q: Vector, qd: Vector,
                    gravity: Vector = DEFAULT_GRAVITY, ops: Any = NUMERIC) -> Vec:
    """C(q, qd) qd + g(q) (n)."""
    return rnea(md, q, qd, [0.0] * md.n, gravity, ops=ops)


def coriolis_terms(md: ModelData, q: Vector, qd: Vector,
                   ops: Any = NUMERIC) -> Vec:
    """C(q, qd) qd (n): Coriolis and centrifugal torques."""
    return rnea(md, q, qd, [0.0] * md.n, (0.0, 0.0, 0.0), ops=ops)


def rnea_floating(md: ModelData, q: Vector, qd: Vector, qdd: Vector,
                  base_velocity: Vector, base_acceleration: Vector,
                  gravity: Vector = DEFAULT_GRAVITY,
                  f_ext: Sequence[Vec | None] | None = None,
                  ops: Any = NUMERIC) -> tuple[Vec, Vec]:
    """Floating base, base acceleration given: (base wrench (6), tau (n)).

    base_velocity, base_acceleration: spatial [angular; linear] of the base in
    base coordinates; the base wrench is the spatial force [torque; force] on
    the base, in base coordinates, that produces this motion."""
    xup = joint_transforms(md, q, ops)
    a0 = array(base_acceleration) - gravity_acceleration(gravity)
    _, _, f = _forward_pass(md, xup, qd, qdd, array(base_velocity), a0, f_ext, with_base=True)
    tau = _backward_pass(md, xup, f, to_base=True)
    return f[0], array(tau)


def rnea_hybrid(md: ModelData, q: Vector, qd: Vector, qdd: Vector,
                base_velocity: Vector, gravity: Vector = DEFAULT_GRAVITY,
                f_ext: Sequence[Vec | None] | None = None,
                ops: Any = NUMERIC) -> tuple[Vec, Vec]:
    """Floating base, unactuated (zero base wrench), joint accelerations given:
    (base acceleration (6), tau (n)) (RBDA table 9.6, spatial_v2 IDfb).

    The forward pass runs with zero base acceleration; the composite inertias
    IC and bias forces pC then give the base acceleration a0 = -IC_0^-1 pC_0
    (zero base wrench), whose effect on each joint is S^T IC_i (i_X_0 a0)."""
    xup = joint_transforms(md, q, ops)
    ag = gravity_acceleration(gravity)
    _, _, pc = _forward_pass(md, xup, qd, qdd, array(base_velocity), -ag, f_ext,
                           with_base=True)
    ic = list(md.inertia)
    for i in reversed(range(md.n)):
        b, p = i + 1, md.parents[i]
        ic[p] = ic[p] + xup[i].inertia_to_parent(ic[b])
        pc[p] = pc[p] + xup[i].inv_force(pc[b])
    a0 = -solve_spd(ic[0].to_matrix(), pc[0])  # the base's true acceleration
    a = [a0]
    tau = []
    for i in range(md.n):
        a.append(xup[i].motion(a[md.parents[i]]))
        tau.append(motion_subspace(md.kinds[i]) @ (ic[i + 1].apply(a[-1]) + pc[i + 1]))
    return a0, array(tau)

"""Identities between the algorithms, on random trees (spatial_v2's UnitTest_Dynamics,
RBDA): ID = M qdd + C qd + g, FD(ID(qdd)) = qdd, M SPD, L^T L = M, Jacobian = d(FK)/dt."""

from __future__ import annotations

import numpy as np
import pytest

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba, expanded_parents, ltl, ltl_inverse, ltl_solve
from kindsl.algorithms.jacobian import jacobian
from kindsl.algorithms.kinematics import homogeneous
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import nonlinear_terms, rnea, rnea_floating, rnea_hybrid
from kindsl.model.random_tree import random_tree

TREES = [(12, 21, False), (12, 22, True), (40, 23, False), (40, 24, True)]


def close(a: object, b: object, rtol: float = 1e-9) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(np.abs(a - b).max() <= rtol * max(1.0, float(np.abs(b).max())))


@pytest.mark.parametrize(("n_links", "seed", "floating"), TREES)
def test_identities(n_links: int, seed: int, floating: bool) -> None:
    robot = random_tree(n_links, seed=seed, floating=floating, branching=0.5, prismatic=0.3)
    md, rng, n = prepare(robot), np.random.default_rng(seed), robot.dof
    g = rng.normal(size=3) * 5
    for _ in range(2):
        q, qd, qdd = rng.normal(size=(3, n))
        m = crba(md, q)
        assert close(m, m.T, 1e-14)
        assert np.linalg.eigvalsh(m).min() > 0
        lam = expanded_parents(md)
        lo = ltl(m, lam)
        assert close(lo.T @ lo, m)
        assert np.allclose(np.triu(lo, 1), 0.0)
        for k in range(len(lam)):  # no fill-in outside the branches
            ancestors, j = set(), lam[k]
            while j >= 0:
                ancestors.add(j)
                j = lam[j]
            assert all(lo[k][j] == 0.0 for j in range(k) if j not in ancestors)
        minv = ltl_inverse(lo, lam)
        assert close(minv @ m, np.eye(len(lam)))
        b = rng.normal(size=len(lam))
        assert close(m @ ltl_solve(lo, lam, b), b)
        if floating:
            bv, ba = rng.normal(size=(2, 6))
            w, tau = rnea_floating(md, q, qd, qdd, bv, ba, g)
            hw, ht = rnea_floating(md, q, qd, np.zeros(n), bv, np.zeros(6), g)
            acc = np.concatenate([ba, qdd])
            assert close(np.concatenate([w, tau]), m @ acc + np.concatenate([hw, ht]))
            # forward dynamics of ID's torques with a free base, then back
            a, qdd2 = aba_floating(md, q, qd, tau, bv, g)
            w2, tau2 = rnea_floating(md, q, qd, qdd2, bv, a, g)
            assert close(w2, np.zeros(6), 1e-9 * max(1.0, float(np.abs(w).max())))
            assert close(tau2, tau)
            a_h, tau_h = rnea_hybrid(md, q, qd, qdd2, bv, g)
            assert close(a_h, a)
            assert close(tau_h, tau)
            a3 = -np.linalg.solve(m[:6, :6], m[:6, 6:] @ qdd + hw)
            assert close(rnea_hybrid(md, q, qd, qdd, bv, g)[0], a3)
        else:
            tau = rnea(md, q, qd, qdd, g)
            assert close(tau, m @ qdd + nonlinear_terms(md, q, qd, g))
            assert close(aba(md, q, qd, tau, g), qdd, 1e-8)
            assert close(ltl_solve(lo, lam, tau - nonlinear_terms(md, q, qd, g)), qdd, 1e-8)


@pytest.mark.parametrize("floating", [False, True])
def test_jacobian_is_the_derivative_of_the_transform(floating: bool) -> None:
    """A_J_B qd = d/dt of A_T_B: [omega]x = dR R^T, v = dp (central differences)."""
    robot = random_tree(15, seed=5, floating=floating, branching=0.5, prismatic=0.3,
                        user_frames=5)
    md, rng, n = prepare(robot), np.random.default_rng(5), robot.dof
    names = robot.frame_names()
    q, qd = rng.normal(size=(2, n))
    h = 1e-6
    for _ in range(6):
        a_, b_ = (names[k] for k in rng.choice(len(names), 2))
        tp, tm = homogeneous(md, q + h * qd, a_, b_), homogeneous(md, q - h * qd, a_, b_)
        dt = (tp - tm) / (2 * h)
        t0 = homogeneous(md, q, a_, b_)
        w = dt[:3, :3] @ t0[:3, :3].T
        twist = np.concatenate([[w[2, 1], w[0, 2], w[1, 0]], dt[:3, 3]])
        assert np.allclose(jacobian(md, q, a_, b_) @ qd, twist, atol=1e-7)

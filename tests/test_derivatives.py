"""The derivative oracle against central finite differences of kindsl's own ID and FD
(random trees: fixed, floating, prismatic joints, external forces, mimic-coupled), and
the identities dtau_dqdd == M, M dqdd_dtau == I (its joint columns), dqdd_dx ==
-M^-1 dtau_dx at qdd = FD, and a floating base's dtau_dgravity == -M[:, 3:6]."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from kindsl.algorithms import evaluate
from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba
from kindsl.algorithms.derivatives import (
    FDDerivatives,
    IDDerivatives,
    aba_derivatives,
    coupled_aba_derivatives,
    coupled_rnea_derivatives,
    rnea_derivatives,
)
from kindsl.algorithms.dual import Dual, DualMath, seeds, tangents, values
from kindsl.algorithms.prepare import ModelData, prepare
from kindsl.algorithms.rnea import rnea, rnea_floating
from kindsl.model.coupling import coupling
from kindsl.model.random_tree import random_tree
from test_codegen_mimic import mimic_tree
from test_derivatives_pinocchio import assert_close

H = 1e-6  # central differences: error ~ H^2 x third derivative, rounding ~ 1e-16 / H
FD_RTOL = 1e-7
Fn = Callable[[np.ndarray], np.ndarray]


def central(f: Fn, x: np.ndarray) -> np.ndarray:
    """d f / d x by central differences, one column per entry of x."""
    cols = [(f(x + H * e) - f(x - H * e)) / (2 * H) for e in np.eye(len(x))]
    return np.array(cols).T.reshape(len(f(x)), len(x))


def test_dual_arithmetic() -> None:
    """Each operation's tangent, against the derivative by hand, in two directions."""
    (a, b), = seeds([[0.7, -1.3]])
    cases = [(a + b * a - 2.0 / b, (1 + b.x - 0.0, a.x + 2.0 / b.x ** 2)),
             (DualMath.sin(a) * DualMath.cos(b), (math.cos(a.x) * math.cos(b.x),
                                                  -math.sin(a.x) * math.sin(b.x))),
             (DualMath.sqrt(a) / (3.0 - b), (0.5 / math.sqrt(a.x) / (3.0 - b.x),
                                             math.sqrt(a.x) / (3.0 - b.x) ** 2)),
             (-(a - b) + 1.0, (-1.0, 1.0))]
    for x, want in cases:
        assert isinstance(x, Dual)
        assert np.allclose(x.t, want, rtol=1e-15, atol=0.0)
    assert values([a, 2.0]).tolist() == [0.7, 2.0]
    assert tangents([b, 2.0], 2).tolist() == [[0.0, 1.0], [0.0, 0.0]]
    assert DualMath.sin(0.5) == math.sin(0.5)  # model constants stay floats


def id_full(md: ModelData, f_ext: list | None) -> Callable[..., np.ndarray]:
    """ID as one vector (base wrench first) of (q, [bv; qd], [ba; qdd], gravity)."""
    def f(q: np.ndarray, v: np.ndarray, a: np.ndarray, g: np.ndarray) -> np.ndarray:
        if md.floating:
            w, tau = rnea_floating(md, q, v[6:], a[6:], v[:6], a[:6], g, f_ext)
            return np.concatenate([w, tau])
        return rnea(md, q, v, a, g, f_ext)
    return f


def fd_full(md: ModelData, f_ext: list | None) -> Callable[..., np.ndarray]:
    """FD as one vector (base acceleration first) of (q, [bv; qd], tau, gravity)."""
    def f(q: np.ndarray, v: np.ndarray, tau: np.ndarray, g: np.ndarray) -> np.ndarray:
        if md.floating:
            a, qdd = aba_floating(md, q, v[6:], tau, v[:6], g, f_ext)
            return np.concatenate([a, qdd])
        return aba(md, q, v, tau, g, f_ext)
    return f


def check_partials(f: Callable[..., np.ndarray], args: list[np.ndarray],
                   got: list[np.ndarray], names: list[str]) -> None:
    """Each of got (the derivative in one argument) against central differences."""
    for k, (want_of, name) in enumerate(zip(got, names, strict=True)):
        def one(x: np.ndarray, k: int = k) -> np.ndarray:
            return f(*args[:k], x, *args[k + 1:])
        assert_close(want_of, central(one, args[k]), name, FD_RTOL)


def check_identities(md: ModelData, q: np.ndarray, d: IDDerivatives, fd: FDDerivatives,
                     at_fd: IDDerivatives) -> None:
    """M from CRBA, M^-1 from ABA, and FD's derivatives from ID's at qdd = FD."""
    nb = 6 if md.floating else 0
    m = d.M
    assert_close(m, crba(md, q), "dtau_dqdd == M")
    assert_close(m @ fd.dqdd_dtau, np.eye(nb + md.n)[:, nb:], "M dqdd_dtau == I")
    if md.floating:  # gravity is the base's fictitious acceleration -g: free from M
        assert_close(d.dtau_dgravity, -m[:, 3:6], "dtau_dgravity == -M[:, 3:6]")
    minv = np.linalg.inv(at_fd.M)
    for name, got, dtau in (("dq", fd.dqdd_dq, at_fd.dtau_dq), ("dqd", fd.dqdd_dqd,
                                                                 at_fd.dtau_dqd),
                            ("dgravity", fd.dqdd_dgravity, at_fd.dtau_dgravity)):
        assert_close(got, -minv @ dtau, f"dqdd_{name} == -M^-1 dtau_{name}")


# (links, seed, floating, branching, prismatic share): trees, a chain, a star, prismatic
# only; external forces on every third link where the seed is odd
TREES = [(7, 1, False, 0.4, 0.3), (7, 2, True, 0.4, 0.3), (8, 3, False, 0.0, 0.5),
         (8, 4, True, 1.0, 0.3), (6, 5, False, 0.6, 1.0), (6, 7, True, 0.0, 0.0)]


@pytest.mark.parametrize(("n_links", "seed", "floating", "branching", "prismatic"), TREES)
def test_random_tree(n_links: int, seed: int, floating: bool, branching: float,
                     prismatic: float) -> None:
    robot = random_tree(n_links, seed=seed, floating=floating, branching=branching,
                        prismatic=prismatic)
    md, rng, n = prepare(robot), np.random.default_rng(seed), robot.dof
    nb = 6 if floating else 0
    q, tau = rng.uniform(-1, 1, size=(2, n))
    v, a = rng.uniform(-1, 1, size=(2, nb + n))
    g = rng.normal(size=3) * 5
    fe = [rng.normal(size=6) if k % 3 == 1 else None for k in range(n + 1)] \
        if seed % 2 else None
    d = rnea_derivatives(md, q, v[nb:], a[nb:], g, fe, v[:nb], a[:nb])
    fid = id_full(md, fe)
    assert_close(d.tau, fid(q, v, a, g), "tau")
    check_partials(fid, [q, v, a, g], [d.dtau_dq, d.dtau_dqd, d.M, d.dtau_dgravity],
                   ["dtau_dq", "dtau_dqd", "M", "dtau_dgravity"])
    fd = aba_derivatives(md, q, v[nb:], tau, g, fe, v[:nb])
    ffd = fd_full(md, fe)
    assert_close(fd.qdd, ffd(q, v, tau, g), "qdd")
    check_partials(ffd, [q, v, tau, g],
                   [fd.dqdd_dq, fd.dqdd_dqd, fd.dqdd_dtau, fd.dqdd_dgravity],
                   ["dqdd_dq", "dqdd_dqd", "dqdd_dtau", "dqdd_dgravity"])
    at_fd = rnea_derivatives(md, q, v[nb:], fd.qdd[nb:], g, fe, v[:nb], fd.qdd[:nb])
    check_identities(md, q, d, fd, at_fd)


@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_mimic_coupled(floating: bool) -> None:
    """Over the independent coordinates, against central differences of evaluate()
    (the reference's own coupled ID and FD)."""
    robot = mimic_tree(floating)
    md, c, rng = prepare(robot), coupling(robot), np.random.default_rng(7)
    k, nb = len(c.independent), 6 if floating else 0
    q, qd, qdd, tau = rng.uniform(-1, 1, size=(4, k))
    bv, ba = rng.uniform(-1, 1, size=(2, nb))
    g = np.array([0.4, -0.3, -9.81])

    def run(algo: str, q: np.ndarray, v: np.ndarray, x: np.ndarray, g: np.ndarray
            ) -> np.ndarray:
        """evaluate()'s result as one vector (the base's first), x: [ba; qdd] or tau."""
        st = {"q": q.tolist(), "qd": v[nb:].tolist(), "gravity": g.tolist()}
        if algo == "id":
            st |= {"qdd": x[nb:].tolist()} | ({"base_acceleration": x[:nb].tolist()}
                                              if floating else {})
        else:
            st["tau"] = x.tolist()
        if floating:
            st["base_velocity"] = v[:nb].tolist()
        out = evaluate(robot, algo, st)
        key, base = ("tau", "base_wrench") if algo == "id" else ("qdd", "base_acceleration")
        return np.array((out[base] if floating else []) + out[key])

    v, a = np.concatenate([bv, qd]), np.concatenate([ba, qdd])
    d = coupled_rnea_derivatives(md, c, q, qd, qdd, g, None, bv, ba)
    assert_close(d.tau, run("id", q, v, a, g), "tau")
    check_partials(lambda *xs: run("id", *xs), [q, v, a, g],
                   [d.dtau_dq, d.dtau_dqd, d.M, d.dtau_dgravity],
                   ["dtau_dq", "dtau_dqd", "M", "dtau_dgravity"])
    fd = coupled_aba_derivatives(md, c, q, qd, tau, g, None, bv)
    assert_close(fd.qdd, run("fd", q, v, tau, g), "qdd")
    check_partials(lambda *xs: run("fd", *xs), [q, v, tau, g],
                   [fd.dqdd_dq, fd.dqdd_dqd, fd.dqdd_dtau, fd.dqdd_dgravity],
                   ["dqdd_dq", "dqdd_dqd", "dqdd_dtau", "dqdd_dgravity"])

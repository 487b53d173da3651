"""The derivative oracle (dual numbers through the reference RNEA and ABA) against
Pinocchio's analytical derivatives, computeRNEADerivatives and computeABADerivatives,
on every robot of the benchmark, fixed and floating, with and without external
forces, to 1e-9 relative to each matrix's largest entry; a floating base's
orientation columns by dtau_dgravity @ skew(g), at the identity and at a random pose."""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from kindsl.algorithms.derivatives import aba_derivatives, rnea_derivatives
from kindsl.algorithms.prepare import ModelData, prepare
from kindsl.bench.robots import ROBOTS, resolve
from kindsl.model import Robot
from kindsl.pinocchio_bridge import PinocchioReference, to_pinocchio
from kindsl.spatial import skew

RTOL = 1e-9
# Fixed-base arms whose base is a point mass on the first joint's axis: with a floating
# base, turning the base and counter-turning that joint moves nothing, M is singular and
# forward dynamics undefined; their floating form checks ID alone (and M's singularity).
POINT_MASS_BASE = ("ex-hya", "ex-fancy")


def assert_close(got: np.ndarray, want: np.ndarray, what: str, rtol: float = RTOL) -> None:
    """Equal to rtol relative to `want`'s largest entry (no floor: small matrices too)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape, (what, got.shape, want.shape)
    scale = float(np.abs(want).max(initial=0.0))
    err = float(np.abs(got - want).max(initial=0.0))
    assert err <= rtol * scale, f"{what}: max error {err:.3g} > {rtol:g} x {scale:.3g}"


@cache
def robot_of(name: str, floating: bool) -> Robot:
    """A benchmark robot with a fixed or a floating base (its links and joints as loaded)."""
    r = resolve(name).robot
    if r.floating == floating:
        return r
    return Robot.build(r.name, r.base, list(r.links[1:]), list(r.joints), floating=floating,
                       params=r.params)


def random_forces(robot: Robot, rng: np.random.Generator) -> list[np.ndarray | None]:
    """An external force on every other link (a fixed base's acts on nothing)."""
    return [None if k % 2 else rng.normal(size=6) for k in range(robot.dof + 1)]


def with_base_columns(dq: np.ndarray, dg: np.ndarray, gravity: np.ndarray | None
                      ) -> np.ndarray:
    """The q-derivative in Pinocchio's columns (kindsl order): a floating base's pose
    first, rotation (dg @ skew(g)) then translation (zero: gravity is uniform)."""
    if gravity is None:
        return dq
    return np.hstack([dg @ skew(gravity).astype(float), np.zeros((dq.shape[0], 3)), dq])


def compare(md: ModelData, ref: PinocchioReference, g_base: np.ndarray,
            rng: np.random.Generator, f_ext: list[Any] | None, pose: Any = None,
            with_fd: bool = True) -> None:
    n, fl = md.n, md.floating
    q, qd, qdd, tau = rng.uniform(-1, 1, size=(4, n))
    bv, ba = rng.uniform(-1, 1, size=(2, 6)) if fl else (None, None)
    g = g_base if fl else None
    d = rnea_derivatives(md, q, qd, qdd, g_base, f_ext, bv, ba)
    dq, dv, m = ref.rnea_derivatives(q, qd, qdd, bv, ba, f_ext, pose)
    assert_close(with_base_columns(d.dtau_dq, d.dtau_dgravity, g), dq, "dtau_dq")
    assert_close(d.dtau_dqd, dv, "dtau_dqd")
    assert_close(d.M, m, "M")
    if not with_fd:
        assert np.linalg.cond(d.M) > 1e15
        return
    f = aba_derivatives(md, q, qd, tau, g_base, f_ext, bv)
    dq, dv, minv = ref.aba_derivatives(q, qd, tau, bv, f_ext, pose)
    assert_close(with_base_columns(f.dqdd_dq, f.dqdd_dgravity, g), dq, "dqdd_dq")
    assert_close(f.dqdd_dqd, dv, "dqdd_dqd")
    assert_close(f.dqdd_dtau, minv[:, 6 if fl else 0:], "dqdd_dtau")


@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
@pytest.mark.parametrize("name", list(ROBOTS))
def test_benchmark_robot(name: str, floating: bool) -> None:
    robot = robot_of(name, floating)
    rng = np.random.default_rng(len(name))
    g = np.array([0.4, -0.3, -9.81])
    md, ref = prepare(robot), PinocchioReference(to_pinocchio(robot), g)
    with_fd = not (floating and name in POINT_MASS_BASE)
    compare(md, ref, g, rng, None, with_fd=with_fd)
    compare(md, ref, g, rng, random_forces(robot, rng), with_fd=with_fd)


def test_any_base_pose() -> None:
    """At a random base pose, world gravity R g: the same columns, g in base coordinates."""
    robot = robot_of("hyq", True)
    rng = np.random.default_rng(3)
    g_base = np.array([1.5, -2.0, -9.0])
    pose = pin.SE3.Random()
    md, ref = prepare(robot), PinocchioReference(to_pinocchio(robot), pose.rotation @ g_base)
    compare(md, ref, g_base, rng, random_forces(robot, rng), pose)

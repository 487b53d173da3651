"""Spatial algebra against the 6x6 matrices of Featherstone's book, built here
independently (RBDA eq. 2.24-2.28, table 2.8)."""

from __future__ import annotations

import numpy as np
import pytest

from kindsl.spatial import (
    Composite,
    RigidInertia,
    Transform,
    crf,
    crm,
    rot_z,
    skew,
    solve_spd,
    to_homogeneous,
    xlt_z,
)


def _rot(rng: np.random.Generator) -> np.ndarray:
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


def _x6(t: Transform) -> np.ndarray:
    """B_X_A = [E 0; -E rx E]."""
    e, rx = t.E, skew(t.r)
    return np.block([[e, np.zeros((3, 3))], [-e @ rx, e]])


def _crm6(v: np.ndarray) -> np.ndarray:
    wx, ux = skew(v[:3]), skew(v[3:])
    return np.block([[wx, np.zeros((3, 3))], [ux, wx]])


def _inertia(rng: np.random.Generator) -> RigidInertia:
    m = rng.uniform(0.5, 3.0)
    c = rng.normal(size=3)
    a = rng.normal(size=(3, 3))
    ic = a @ a.T + 0.1 * np.eye(3)
    return RigidInertia(m, m * c, ic + m * skew(c) @ skew(c).T)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(7)


def test_transform_motion_force_inverse(rng: np.random.Generator) -> None:
    for _ in range(5):
        t = Transform(_rot(rng), rng.normal(size=3))
        x = _x6(t)
        m, f = rng.normal(size=6), rng.normal(size=6)
        np.testing.assert_allclose(t.motion(m), x @ m, atol=1e-12)
        np.testing.assert_allclose(t.force(f), np.linalg.inv(x).T @ f, atol=1e-12)
        np.testing.assert_allclose(t.inv_motion(m), np.linalg.inv(x) @ m, atol=1e-12)
        np.testing.assert_allclose(t.inv_force(f), x.T @ f, atol=1e-12)
        np.testing.assert_allclose(_x6(t.inverse()), np.linalg.inv(x), atol=1e-12)


def test_composition_and_joint_transforms(rng: np.random.Generator) -> None:
    a, b = Transform(_rot(rng), rng.normal(size=3)), Transform(_rot(rng), rng.normal(size=3))
    np.testing.assert_allclose(_x6(a.then(b)), _x6(a) @ _x6(b), atol=1e-12)
    comp = Composite(a, b)
    m = rng.normal(size=6)
    np.testing.assert_allclose(comp.motion(m), _x6(a) @ _x6(b) @ m, atol=1e-12)
    np.testing.assert_allclose(comp.inv_force(m), (_x6(a) @ _x6(b)).T @ m, atol=1e-12)
    q = 0.7
    rz = rot_z(np.cos(q), np.sin(q))
    # the child frame is rotated by q about z: a point fixed in it maps as Rz(q) p
    rzq = np.array([[np.cos(q), -np.sin(q), 0], [np.sin(q), np.cos(q), 0], [0, 0, 1]])
    np.testing.assert_allclose(to_homogeneous(rz)[:3, :3], rzq, atol=1e-15)
    np.testing.assert_allclose(to_homogeneous(xlt_z(q))[:3, 3], [0, 0, q])


def test_cross_products(rng: np.random.Generator) -> None:
    v, m = rng.normal(size=6), rng.normal(size=6)
    np.testing.assert_allclose(crm(v, m), _crm6(v) @ m, atol=1e-12)
    np.testing.assert_allclose(crf(v, m), -_crm6(v).T @ m, atol=1e-12)


def test_inertia(rng: np.random.Generator) -> None:
    i = _inertia(rng)
    mat = i.to_matrix()
    np.testing.assert_allclose(mat, mat.T)
    assert np.all(np.linalg.eigvalsh(mat) > 0)
    v = rng.normal(size=6)
    np.testing.assert_allclose(i.apply(v), mat @ v, atol=1e-12)
    t = Transform(_rot(rng), rng.normal(size=3))
    x = _x6(t)
    np.testing.assert_allclose(t.inertia_to_parent(i).to_matrix(), x.T @ mat @ x, atol=1e-10)
    np.testing.assert_allclose(t.matrix_to_parent(mat), x.T @ mat @ x, atol=1e-10)
    comp = Composite(t, Transform(_rot(rng), rng.normal(size=3)))
    x2 = _x6(comp.flat())
    np.testing.assert_allclose(comp.matrix_to_parent(mat), x2.T @ mat @ x2, atol=1e-10)
    np.testing.assert_allclose((i + i).to_matrix(), 2 * mat)


def test_solve_spd(rng: np.random.Generator) -> None:
    a = rng.normal(size=(6, 6))
    a = a @ a.T + np.eye(6)
    b = rng.normal(size=6)
    np.testing.assert_allclose(solve_spd(a, b), np.linalg.solve(a, b), rtol=1e-10)

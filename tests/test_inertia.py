"""The parallel-axis shift: the model's (CoM form) and codegen's (first-moment form),
each against the reference's spatial algebra."""

from __future__ import annotations

import random

import numpy as np

from kindsl.codegen.inertia import shifted
from kindsl.model import parallel_axis
from kindsl.model.random_tree import random_inertia
from kindsl.spatial import RigidInertia, Transform


def test_parallel_axis_is_the_reference_shift_from_the_com() -> None:
    rng = random.Random(4)
    for _ in range(20):
        inertia = random_inertia(rng)
        m, c = inertia.mass, np.array(inertia.com)
        ic = np.array(inertia.tensor_about_com())
        about_origin = Transform(np.eye(3), c).inertia_to_parent(RigidInertia(m, np.zeros(3), ic))
        assert np.allclose(ic + np.array(parallel_axis(m, inertia.com)), about_origin.I,
                           atol=1e-14)
        assert np.allclose(np.array(inertia.tensor), about_origin.I, atol=1e-14)


def test_codegen_shift_is_the_reference_shift() -> None:
    rng = np.random.default_rng(5)
    for grouped in (False, True):
        for _ in range(10):
            m = float(rng.uniform(0.5, 3.0))
            h = rng.normal(size=3)
            a = rng.normal(size=(3, 3))
            t = a @ a.T + 3 * np.eye(3)
            r = rng.normal(size=3)
            ref = Transform(np.eye(3), r).inertia_to_parent(RigidInertia(m, h, t))
            body = shifted(m, tuple(h), tuple(map(tuple, t)), tuple(r), grouped=grouped)
            assert body.mass == m
            assert np.allclose(body.h, ref.h, atol=1e-13)
            assert np.allclose(np.array(body.tensor), ref.I, atol=1e-13)

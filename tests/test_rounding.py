"""kindsl.rounding: one tolerance for every snap onto 0 and +-1."""

from __future__ import annotations

import math

import numpy as np

from kindsl.io.rotations import from_xyz
from kindsl.model import Pose
from kindsl.rounding import EPS, ROT_SNAP_TOL, SNAP_TOL, snap, snap_rotation


def test_snap_tolerance() -> None:
    assert SNAP_TOL == 8 * EPS
    for target in (0.0, 1.0, -1.0):
        assert snap(target + SNAP_TOL) == target
        assert snap(target - SNAP_TOL / 2) == target
    assert snap(3 * SNAP_TOL) == 3 * SNAP_TOL and snap(0.3) == 0.3


def test_model_and_urdf_rotations_snap_alike() -> None:
    """A KinDSL pose and a URDF rotation of the same right angles give the same exact
    matrix (the model used 4 ulp, the URDF reader 8)."""
    angles = (10 * math.pi, -math.pi / 2, math.pi)  # sin(10 pi) is 5.5 ulp: 0 in both
    model = np.array(Pose(angles=angles).rotation, dtype=float)
    assert np.array_equal(model, from_xyz(*angles))
    assert set(np.abs(model).ravel()) == {0.0, 1.0}


def test_snap_rotation() -> None:
    near = ((0.0, -1.0 + ROT_SNAP_TOL / 2, 0.0), (1.0, 0.0, ROT_SNAP_TOL / 2), (0.0, 0.0, 1.0))
    assert snap_rotation(near) == ((0.0, -1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    off = ((0.6, -0.8, 0.0), (0.8, 0.6, 0.0), (0.0, 0.0, 1.0))
    assert snap_rotation(off) is off  # not a permutation: unchanged

"""Rotation conversions between URDF (roll-pitch-yaw) and KinDSL (X-Y'-Z'' angles).

URDF: R = Rz(yaw) Ry(pitch) Rx(roll). KinDSL: R = Rx(rx) Ry(ry) Rz(rz).
Matrices here are NumPy 3x3 arrays of floats; entries within rounding of 0
and +-1 are snapped so that exact axes stay exact (cos(pi/2) is 6e-17).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from kindsl.rounding import snap_matrix

Mat = NDArray[np.float64]


def rx(a: float) -> Mat:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def ry(a: float) -> Mat:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rz(a: float) -> Mat:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def from_rpy(roll: float, pitch: float, yaw: float) -> Mat:
    """URDF's rpy: fixed-axis X, then Y, then Z."""
    return snap_matrix(rz(yaw) @ ry(pitch) @ rx(roll))


def from_xyz(a: float, b: float, c: float) -> Mat:
    """KinDSL's rotation: intrinsic X, Y', Z''."""
    return snap_matrix(rx(a) @ ry(b) @ rz(c))


def _clean(a: float) -> float:
    """Angles that are multiples of pi/2 up to rounding become exactly so."""
    k = round(a / (math.pi / 2))
    if abs(a - k * math.pi / 2) <= 1e-15 * max(1.0, abs(a)):
        return {0: 0.0, 1: math.pi / 2, -1: -math.pi / 2, 2: math.pi, -2: -math.pi}.get(k, a)
    return a


def to_xyz(r: Mat) -> tuple[float, float, float]:
    """Angles (rx, ry, rz) with R = Rx(rx) Ry(ry) Rz(rz).

    rx first, then ry and rz from Rx(-rx) R = Ry(ry) Rz(rz): the result
    rebuilds R to rounding even near gimbal lock (ry = +-pi/2), where rx
    alone is ill-determined (and 0 at the lock itself).
    """
    a = math.atan2(-r[1, 2], r[2, 2])  # atan2(0, 0) = 0 at the lock itself
    rest = rx(-a) @ r
    b = math.atan2(rest[0, 2], rest[2, 2])
    c = math.atan2(rest[1, 0], rest[1, 1])
    return _clean(a), _clean(b), _clean(c)


def to_rpy(r: Mat) -> tuple[float, float, float]:
    """URDF (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll); yaw first, as to_xyz."""
    yaw = math.atan2(r[1, 0], r[0, 0])
    rest = rz(-yaw) @ r  # = Ry(pitch) Rx(roll)
    pitch = math.atan2(-rest[2, 0], rest[0, 0])
    roll = math.atan2(-rest[1, 2], rest[1, 1])
    return _clean(roll), _clean(pitch), _clean(yaw)


def z_onto(axis: Mat) -> Mat:
    """The smallest rotation taking the z axis onto the unit vector `axis`.

    Exact for the coordinate axes (x: Ry(pi/2), y: Rx(-pi/2), -z: Rx(pi)), so
    that the common cases stay free of rounding noise.
    """
    a = np.asarray(axis, dtype=float)
    for unit, angles in (((0.0, 0.0, 1.0), (0.0, 0.0, 0.0)),
                         ((0.0, 0.0, -1.0), (math.pi, 0.0, 0.0)),
                         ((1.0, 0.0, 0.0), (0.0, math.pi / 2, 0.0)),
                         ((-1.0, 0.0, 0.0), (0.0, -math.pi / 2, 0.0)),
                         ((0.0, 1.0, 0.0), (-math.pi / 2, 0.0, 0.0)),
                         ((0.0, -1.0, 0.0), (math.pi / 2, 0.0, 0.0))):
        if np.array_equal(a, unit):
            return from_xyz(*angles)
    z = np.array([0.0, 0.0, 1.0])
    c = float(a @ z)
    k = np.cross(z, a)
    s = float(np.linalg.norm(k))
    if s == 0.0:  # along z up to rounding of the unit vector itself
        return from_xyz(math.pi, 0.0, 0.0) if c < 0.0 else np.eye(3)
    k = k / s
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    one_minus_c = s * s / (1.0 + c) if c > 0.0 else 1.0 - c  # no cancellation near +z
    return snap_matrix(np.eye(3) + s * kx + one_minus_c * (kx @ kx))  # Rodrigues

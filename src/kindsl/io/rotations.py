"""Rotation conversions between URDF (roll-pitch-yaw) and KinDSL (X-Y'-Z'' angles).

URDF: R = Rz(yaw) Ry(pitch) Rx(roll). KinDSL: R = Rx(rx) Ry(ry) Rz(rz).
Matrices here are NumPy 3x3 arrays of floats; entries within rounding of 0
and +-1 are snapped so that exact axes stay exact (cos(pi/2) is 6e-17).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

Mat = NDArray[np.float64]

_EPS = 8 * np.finfo(float).eps


def snap(m: Mat) -> Mat:
    out = m.copy()
    for target in (0.0, 1.0, -1.0):
        out[np.abs(out - target) <= _EPS] = target
    return out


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
    return snap(rz(yaw) @ ry(pitch) @ rx(roll))


def from_xyz(a: float, b: float, c: float) -> Mat:
    """KinDSL's rotation: intrinsic X, Y', Z''."""
    return snap(rx(a) @ ry(b) @ rz(c))


def _clean(a: float) -> float:
    """Angles that are multiples of pi/2 up to rounding become exactly so."""
    k = round(a / (math.pi / 2))
    if abs(a - k * math.pi / 2) <= 1e-15 * max(1.0, abs(a)):
        return {0: 0.0, 1: math.pi / 2, -1: -math.pi / 2, 2: math.pi, -2: -math.pi}.get(k, a)
    return a


def to_xyz(r: Mat) -> tuple[float, float, float]:
    """Angles (rx, ry, rz) with R = Rx(rx) Ry(ry) Rz(rz); rz = 0 at gimbal lock."""
    sb = float(np.clip(r[0, 2], -1.0, 1.0))
    cb = math.hypot(r[0, 0], r[0, 1])
    if cb > 1e-12:
        a = math.atan2(-r[1, 2], r[2, 2])
        b = math.atan2(sb, cb)
        c = math.atan2(-r[0, 1], r[0, 0])
    else:  # ry = +-pi/2: only rx + rz (or rx - rz) is defined
        a = math.atan2(r[2, 1], r[1, 1])
        b = math.copysign(math.pi / 2, sb)
        c = 0.0
    return _clean(a), _clean(b), _clean(c)


def to_rpy(r: Mat) -> tuple[float, float, float]:
    """URDF (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll); roll = 0 at gimbal lock."""
    sp = float(np.clip(-r[2, 0], -1.0, 1.0))
    cp = math.hypot(r[0, 0], r[1, 0])
    if cp > 1e-12:
        roll = math.atan2(r[2, 1], r[2, 2])
        pitch = math.atan2(sp, cp)
        yaw = math.atan2(r[1, 0], r[0, 0])
    else:
        roll = 0.0
        pitch = math.copysign(math.pi / 2, sp)
        yaw = math.atan2(-r[0, 1], r[1, 1])
    return _clean(roll), _clean(pitch), _clean(yaw)


def z_onto(axis: Mat) -> Mat:
    """The smallest rotation taking the z axis onto the unit vector `axis`.

    Exact for the coordinate axes (x: Ry(pi/2), y: Rx(-pi/2), -z: Rx(pi)), so
    that the common cases stay free of rounding noise.
    """
    a = np.asarray(axis, dtype=float)
    z = np.array([0.0, 0.0, 1.0])
    c = float(a @ z)
    if c >= 1.0 - 1e-15:
        return np.eye(3)
    if c <= -1.0 + 1e-15:
        return from_xyz(math.pi, 0.0, 0.0)
    for unit, rot in ((np.array([1.0, 0, 0]), from_xyz(0.0, math.pi / 2, 0.0)),
                      (np.array([-1.0, 0, 0]), from_xyz(0.0, -math.pi / 2, 0.0)),
                      (np.array([0, 1.0, 0]), from_xyz(-math.pi / 2, 0.0, 0.0)),
                      (np.array([0, -1.0, 0]), from_xyz(math.pi / 2, 0.0, 0.0))):
        if np.array_equal(a, unit):
            return rot
    k = np.cross(z, a)
    s = float(np.linalg.norm(k))
    k = k / s
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return snap(np.eye(3) + s * kx + (1.0 - c) * (kx @ kx))  # Rodrigues

"""Snapping floats within rounding of 0, 1 or -1 onto them: one tolerance, one rule.

cos(pi/2) is 6e-17, not 0; a rotation built from right angles would keep such
entries, and every one costs terms in the generated code and noise in printed
models. SNAP_TOL is 8 ulp of 1: products of a few rounded sines and cosines stay
within it, and no physical value of a model is that close to 0 or +-1 without
being meant as it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

EPS = 2.220446049250313e-16  # the spacing of floats at 1.0
SNAP_TOL = 8 * EPS

# A constant rotation this close to a signed permutation is taken as one: URDF
# exporters write pi/2 to 11 digits (hyq: 4.9e-12 off), and the terms those
# near-zero entries add cost operations for a change of 1e-11 in the results.
ROT_SNAP_TOL = 1e-10

R = TypeVar("R", bound=Sequence[Sequence[Any]])


def snap(x: float, tol: float = SNAP_TOL) -> float:
    """x, or the one of 0, 1, -1 within tol of it: a float, x itself where x is one (so
    that a kindsl.ir.origins.Const keeps its origin; NumPy's floats become floats)."""
    v = float(x)
    for target in (0.0, 1.0, -1.0):
        if abs(v - target) <= tol:
            return target
    return x if isinstance(x, float) and not isinstance(x, np.floating) else v


def snap_matrix(m: NDArray[np.float64]) -> NDArray[np.float64]:
    """A float matrix with each entry snapped."""
    return np.array([[snap(x) for x in row] for row in m])


def snap_rotation(r: R) -> R:
    """A constant 3x3 rotation r itself, or the signed permutation matrix within
    ROT_SNAP_TOL of it (r with a symbolic entry: r itself)."""
    if not all(isinstance(x, float) for row in r for x in row):
        return r
    out = tuple(tuple(snap(x, ROT_SNAP_TOL) for x in row) for row in r)
    perm = all(sorted(abs(x) for x in row) == [0.0, 0.0, 1.0] for row in out) and \
        all(sum(abs(out[a][c]) for a in range(3)) == 1.0 for c in range(3))
    return out if perm else r  # type: ignore[return-value]

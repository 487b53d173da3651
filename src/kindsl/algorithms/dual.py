"""Forward-mode dual numbers with a vector of tangents: one pass, every direction.

A `Dual` is a value and the tangents d value / d x_k for all k at once (a NumPy
array): the reference algorithms run unchanged on it (their `ops` is DualMath)
and give every partial derivative in one pass. One direction per pass would
cost the algorithm's Python overhead once per direction; with the tangents in
one array each scalar operation is one small array operation, so a pass with
100 directions costs about what one with a single direction does.

Plain floats (model constants, entries that do not depend on the state) mix
with duals as constants, and stay floats where only they meet: `tangents`
reads them as zero rows.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np


class Dual:
    """x + sum_k t[k] e_k, e_k^2 = e_j e_k = 0: value x, tangents t (one per direction)."""

    __slots__ = ("t", "x")

    def __init__(self, x: float, t: np.ndarray) -> None:
        self.x = float(x)
        self.t = t

    def __add__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            return Dual(self.x + o.x, self.t + o.t)
        return Dual(self.x + o, self.t)

    __radd__ = __add__

    def __sub__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            return Dual(self.x - o.x, self.t - o.t)
        return Dual(self.x - o, self.t)

    def __rsub__(self, o: Any) -> Dual:
        return Dual(o - self.x, -self.t)

    def __mul__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            return Dual(self.x * o.x, self.t * o.x + o.t * self.x)
        return Dual(self.x * o, self.t * o)

    __rmul__ = __mul__

    def __truediv__(self, o: Any) -> Dual:
        if isinstance(o, Dual):
            x = self.x / o.x
            return Dual(x, (self.t - o.t * x) / o.x)
        return Dual(self.x / o, self.t / o)

    def __rtruediv__(self, o: Any) -> Dual:
        x = o / self.x
        return Dual(x, self.t * (-x / self.x))

    def __neg__(self) -> Dual:
        return Dual(-self.x, -self.t)

    def __repr__(self) -> str:
        return f"Dual({self.x!r}, {self.t!r})"


class DualMath:
    """The `ops` namespace of the reference algorithms for duals (and plain floats)."""

    @staticmethod
    def sin(a: Any) -> Any:
        if isinstance(a, Dual):
            return Dual(math.sin(a.x), a.t * math.cos(a.x))
        return math.sin(a)

    @staticmethod
    def cos(a: Any) -> Any:
        if isinstance(a, Dual):
            return Dual(math.cos(a.x), a.t * -math.sin(a.x))
        return math.cos(a)

    @staticmethod
    def sqrt(a: Any) -> Any:
        if isinstance(a, Dual):
            r = math.sqrt(a.x)
            return Dual(r, a.t * (0.5 / r))
        return math.sqrt(a)


def seeds(groups: Sequence[Sequence[float]]) -> list[list[Dual]]:
    """Each group's values as duals, the directions numbered through all groups in
    order: the k-th value overall has tangent e_k."""
    total = sum(len(g) for g in groups)
    eye = np.eye(total)
    out, k = [], 0
    for g in groups:
        out.append([Dual(float(x), eye[k + j]) for j, x in enumerate(g)])
        k += len(g)
    return out


def values(xs: Iterable[Any]) -> np.ndarray:
    """The values of a sequence of duals and floats."""
    return np.array([x.x if isinstance(x, Dual) else float(x) for x in xs])


def tangents(xs: Iterable[Any], directions: int) -> np.ndarray:
    """The Jacobian of a sequence of duals and floats: one row per entry, one column per
    direction (a float's row is zero)."""
    rows = [x.t if isinstance(x, Dual) else np.zeros(directions) for x in xs]
    return np.array(rows, dtype=float).reshape(len(rows), directions)

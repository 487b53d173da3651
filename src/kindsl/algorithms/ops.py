"""The scalar functions the algorithms call on state (sin, cos, sqrt): a namespace.

NUMERIC is plain math (kindsl.model.expr.Ops). Another namespace with the same
three functions runs the algorithms on other scalars: the test of
tests/test_algorithms_generic.py does, and dual numbers (dual.DualMath) through it
are the oracle for derivatives (derivatives.py).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, TypeAlias

import numpy as np

from kindsl.model.expr import Ops as NUMERIC

__all__ = ["NUMERIC", "Vector"]

# A state vector: a list, tuple or 1-D array of floats or of other scalars.
Vector: TypeAlias = "Sequence[Any] | np.ndarray"

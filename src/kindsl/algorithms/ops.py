"""The scalar functions the algorithms call on state: a namespace, swapped when tracing."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, TypeAlias

import numpy as np


class NumericOps:
    """Plain floating-point evaluation (the reference)."""

    sin: Callable[[Any], Any] = staticmethod(math.sin)
    cos: Callable[[Any], Any] = staticmethod(math.cos)
    sqrt: Callable[[Any], Any] = staticmethod(math.sqrt)


NUMERIC = NumericOps


# A state vector: a list, tuple or 1-D array of floats or symbolic scalars.
Vector: TypeAlias = "Sequence[Any] | np.ndarray"

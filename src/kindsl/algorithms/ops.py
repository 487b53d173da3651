"""The scalar functions the algorithms call on state: a namespace, swapped when tracing."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any


class NumericOps:
    """Plain floating-point evaluation (the reference)."""

    sin: Callable[[Any], Any] = staticmethod(math.sin)
    cos: Callable[[Any], Any] = staticmethod(math.cos)
    sqrt: Callable[[Any], Any] = staticmethod(math.sqrt)


NUMERIC = NumericOps

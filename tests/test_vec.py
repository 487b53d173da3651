"""codegen.vec's 3-vectors: typed on the scalar (a float or an IR value), not on Any."""

from __future__ import annotations

from typing import Any, get_args

import pytest

from kindsl.codegen import vec
from kindsl.ir import Graph
from kindsl.ir.graph import Num


def test_v3_holds_floats_or_ir_values() -> None:
    for alias in (vec.V3, *get_args(vec.M3)):
        assert Any not in get_args(alias)
        assert str(alias).count(Num) == 3, alias  # Num: "float | Sym"


def test_floats_narrows_a_constant_vector_and_refuses_an_ir_value() -> None:
    """kindsl.codegen.frames reframes models of constants only: vec.floats says so."""
    assert vec.floats((1.0, 0.0, -2.5)) == (1.0, 0.0, -2.5)
    assert vec.floats_m(((1.0, 0.0, 0.0), vec.EZ, vec.ZERO))[1] == (0.0, 0.0, 1.0)
    q = Graph().inputs("q", 1)[0]
    with pytest.raises(TypeError, match="not constants"):
        vec.floats((1.0, q, 0.0))

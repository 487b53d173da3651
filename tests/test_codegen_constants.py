"""Model constants in the generated code: the same bits as the literals they replace, each
named once per file after where it comes from (kindsl.ir.origins, kindsl.ir.constants)."""

from __future__ import annotations

import struct

from kindsl.ir.constants import base_name, describe
from kindsl.ir.origins import Const, model_value


def _bits(x: float) -> bytes:
    return struct.pack("<d", x)


def _wrist_3() -> tuple[Const, Const]:
    m = model_value(0.1879, "m_wrist_3", "mass of link wrist_3", "wrist_3")
    c = model_value(0.00116, "c_wrist_3_y", "y of link wrist_3's centre of mass", "wrist_3")
    return m, c


def test_a_folded_constant_keeps_its_bits_and_says_what_it_was_folded_from() -> None:
    m, c = _wrist_3()
    h = m * c
    assert _bits(h) == _bits(0.1879 * 0.00116)
    assert _bits(1.0 / (h - m) + 2.0) == _bits(1.0 / (0.1879 * 0.00116 - 0.1879) + 2.0)
    assert describe(h.origin) == "m_wrist_3 * c_wrist_3_y"
    assert base_name(h.origin) == "k_m_wrist_3_c_y"  # the link named once
    assert describe((-h).origin) == "-m_wrist_3 * c_wrist_3_y"
    assert describe((c - -m).origin) == "c_wrist_3_y + m_wrist_3"
    assert describe(m.origin) == "mass of link wrist_3"
    # what leaves a value as it was leaves its origin; an exact zero folds away
    assert (h + 0.0) is h and (1.0 * h) is h
    assert type(h - h) is float

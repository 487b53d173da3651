"""Model constants in the generated code: the same bits as the literals they replace, each
named once per file after where it comes from (kindsl.ir.origins, kindsl.ir.constants)."""

from __future__ import annotations

import functools
import re
import struct
from decimal import Decimal

import pytest

from codegen_helpers import PlainSyntax, load_model
from codegen_readability import long_literals
from kindsl.backends.c import sincos
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.backends.config import config_for
from kindsl.codegen.functions import build_functions
from kindsl.ir import Graph
from kindsl.ir.constants import ConstantTable, Named, base_name, describe
from kindsl.ir.function import Arg, Function, Output
from kindsl.ir.origins import Const, model_value
from kindsl.ir.schedule import schedule

# a generated C or C++ function of the robot (not the sin/cos kernel: `inline`, `static`)
FUNCTION = re.compile(r"^(?:void|int) (\w+)\(.*?^\}", re.MULTILINE | re.DOTALL)
DECLARATION = re.compile(r"^(?:static const \w+|inline constexpr double) (k_\w+) = ([^;]+);",
                         re.MULTILINE)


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


def _schedule(fn: Function, table: ConstantTable) -> list[str]:
    return [st.expr for sec in schedule(fn, PlainSyntax(), constants=table)
            for st in sec.statements]


def test_the_graph_folds_constants_with_their_origins_and_the_code_names_them() -> None:
    m, c = _wrist_3()
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    # constant factors meet and fold; 2 and 0.5 are the algorithm's, not the model's
    outs = ((m * x) * c, -(m * c) * y, 2.0 * x + 0.5 * y, m * y, m * x)
    fn = Function("f", "", "", [Arg("q", 2, "")], [Output("o", 5, 1, outs, "")], g)
    table = ConstantTable()
    exprs = _schedule(fn, table)
    assert exprs == ["k_m_wrist_3 * q[0]", "k_c_wrist_3_y_m * q[0]",
                     "-(k_c_wrist_3_y_m * q[1])", "2.0 * q[0] + 0.5 * q[1]",
                     "k_m_wrist_3 * q[1]"]
    assert table.entries == [Named("k_m_wrist_3", 0.1879, "mass of link wrist_3"),
                             Named("k_c_wrist_3_y_m", 0.1879 * 0.00116,
                                   "c_wrist_3_y * m_wrist_3")]
    # a second function reuses the file's names; a long constant of no origin is named too
    g2 = Graph()
    z = g2.input("q", 0)
    fn2 = Function("g", "", "", [Arg("q", 1, "")],
                   [Output("o", 2, 1, (0.1879 * z, (0.1 + 0.2) * z), "")], g2)
    assert _schedule(fn2, table) == ["k_m_wrist_3 * q[0]", "k_1 * q[0]"]
    assert table.entries[-1] == Named("k_1", 0.1 + 0.2, "folded at generation")


@functools.cache
def _generated(model: str, target: str, scalar: str = "double") -> dict[str, str]:
    robot = load_model(model)
    config = config_for("c", scalar=scalar) if target == "c" else None
    return generate_files(robot, target, GenerateOptions(config=config),
                          functions=_functions(model))


@functools.cache
def _functions(model: str) -> list[Function]:
    return build_functions(load_model(model))


def _source(files: dict[str, str], target: str) -> str:
    ending = ".c" if target == "c" else "_impl.hpp"
    return next(text for name, text in files.items() if name.endswith(ending))


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_no_function_has_a_literal_nobody_can_trace(model: str, target: str) -> None:
    """Before the named constants, ur5's C functions held 499 literals of 13 to 17
    digits (0.00021796400000000002) and hyq's 1501; now none: each is a constant. Nor
    has the sin/cos kernel (its 22: 1.5 2^52, 64/pi, pi/64's three parts, the series'
    coefficients) nor anything else in the file."""
    text = _source(_generated(model, target), target)
    bodies = {m.group(1): m.group() for m in FUNCTION.finditer(text)}
    assert len(bodies) == len(_functions(model))
    assert {name: n for name, body in bodies.items() if (n := long_literals(body))} == {}
    assert long_literals(text) == 0


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_each_constant_declared_once_and_read(model: str, target: str) -> None:
    """One declaration per value, each read by a function (C warns of an unused one)."""
    text = _source(_generated(model, target), target)
    decls = DECLARATION.findall(text)
    assert decls, "no named constants"
    names = [name for name, _ in decls]
    values = [float(v) for _, v in decls]
    assert len(set(names)) == len(names) and len(set(values)) == len(values)
    code = "\n".join(m.group() for m in FUNCTION.finditer(text))
    assert [n for n in names if not re.search(rf"\b{n}\b", code)] == []


def test_ur5_constants_in_every_target() -> None:
    line = "k_m_wrist_3_c_y = 0.00021796400000000002"
    c = _source(_generated("ur5", "c"), "c")
    assert f"/* m_wrist_3 * c_wrist_3_y */\nstatic const ur5_real {line};\n" in c
    assert "f_wrist_3_x = k_m_wrist_3_c_y * " in c
    cpp = _source(_generated("ur5", "cpp"), "cpp")
    assert f"// m_wrist_3 * c_wrist_3_y\ninline constexpr double {line};\n" in cpp
    assert "f_wrist_3_x = Scalar(k_m_wrist_3_c_y) * " in cpp
    c_float = _source(_generated("ur5", "c", "float"), "c")
    assert f"static const ur5_real {line}f;" in c_float  # the literal it replaces
    py = _generated("ur5", "python")["ur5_dynamics.py"]
    assert f"\n# m_wrist_3 * c_wrist_3_y\n{line}\n" in py
    assert py.count("0.00021796400000000002") == 1
    octave = _generated("ur5", "octave")["ur5_inverse_dynamics.m"]
    assert f"  % m_wrist_3 * c_wrist_3_y\n  {line};\n" in octave
    assert octave.count("0.00021796400000000002") == 1


def test_the_sincos_kernel_names_its_numbers_and_says_what_they_are() -> None:
    """Each declared once under its origin, read by name; the values are what the
    comments say (fdlibm's e_rem_pio2.c parts, 1/n! correctly rounded)."""
    text = sincos.scalar_helper()
    assert "/* 64/pi, correctly rounded */\n" \
           "static const double kindsl_64_over_pi = 20.371832715762604;\n" in text
    assert "const double t = a * kindsl_64_over_pi + kindsl_round;" in text
    assert [text.count(f"static const double {n.name} = ") for n in sincos.NUMBERS] == [1] * 11
    pi = Decimal("3.14159265358979323846264338327950288419716939937510582097494459")
    assert (sincos.ROUND.value, sincos.SIXTY_FOUR_OVER_PI.value) == (1.5 * 2.0**52, float(64 / pi))
    fdlibm = (1.57079632673412561417e+00, 6.07710050630396597660e-11,
              2.02226624879595063154e-21)  # pio2_1, pio2_2, pio2_2t
    assert [n.value for n in sincos.PI64] == [x / 32 for x in fdlibm]
    series = [n.value for n in (*sincos.SIN, *sincos.COS)]
    assert series == [-1 / 6, 1 / 120, -1 / 5040, -1 / 2, 1 / 24, -1 / 720]

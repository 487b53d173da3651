"""The scheduler's trig statements: the angles whose sin and cos the C, C++ and lane
backends compute at once."""

from __future__ import annotations

from codegen_helpers import PlainSyntax
from kindsl.ir import Graph
from kindsl.ir.function import Arg, Function, Output
from kindsl.ir.schedule import schedule


def _statements(values: list) -> dict[str, tuple[str, str, str]]:
    """expr -> (kind, func, angle) of each temporary that schedules `values`."""
    g = values[0].g
    fn = Function("f", "", "", [Arg("q", 3, "")], [Output("o", len(values), 1,
                                                         tuple(values), "")], g)
    return {st.expr: (st.kind, st.func, st.angle) for sec in schedule(fn, PlainSyntax())
            for st in sec.statements if st.temporary}


def test_sin_and_cos_of_an_angle_are_trig_statements() -> None:
    g = Graph()
    q0, q1, q2 = g.input("q", 0), g.input("q", 1), g.input("q", 2)
    found = _statements([g.sin(q0) * q1, g.cos(q0 + 0.5) * q2, g.sin(q1 - 0.25) * q0])
    assert found["sin(q[0])"] == ("trig", "sin", "q[0]")
    assert found["cos(q[0] + 0.5)"] == ("trig", "cos", "q[0] + 0.5")
    assert found["sin(q[1] - 0.25)"] == ("trig", "sin", "q[1] - 0.25")


def test_other_arguments_stay_plain_temporaries() -> None:
    g = Graph()
    q0, q1 = g.input("q", 0), g.input("q", 1)
    # a product (a mimic joint's angle), a constant minus the input, a sum of inputs
    found = _statements([g.sin(2.0 * q0) * q1, g.cos(0.5 - q1) * q0, g.sin(q0 + q1) * q1])
    assert {kind for kind, _, _ in found.values()} == {"temp"}


"""The IR core: folding rules, hash-consing, provenance, dead code, op counts, schedule."""

import math

from codegen_helpers import PlainSyntax
from kindsl.ir import Graph, op_counts
from kindsl.ir.function import Arg, Function, Output
from kindsl.ir.schedule import schedule
from kindsl.names import sanitize
from kindsl.rounding import snap


def test_folding_rules() -> None:
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    assert x * 0.0 == 0.0 and 0.0 * x == 0.0
    assert (x * 1.0) is x or x * 1.0 == x
    assert x + 0.0 == x and 0.0 + x == x
    minus_x = -x
    assert -minus_x == x
    assert x - x == 0.0
    assert 2.0 * (3.0 * x) == 6.0 * x == x * 6.0
    assert (1.0 + (2.0 + x)) == 3.0 + x
    assert x + (-y) == x - y
    assert -(x - y) == y - x
    assert (-x) * y == -(x * y)
    assert x * math.cos(math.pi / 2) == 0.0  # 6e-17 snaps to zero
    assert snap(1.0 + 1e-16) == 1.0 and snap(0.3) == 0.3


def test_constants_of_a_sum_meet() -> None:
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    c = 0.41 * g.cos(x)
    assert 0.2755 - c - 0.2755 == -c  # the Jacobian line of issue 16, item 24
    assert (0.5 + y) - 0.25 == 0.25 + y
    assert (y - 0.5) - 0.25 == y - 0.75
    assert 1.0 - (0.25 - y) == 0.75 + y
    assert 1.0 - (0.25 + y) == 0.75 - y
    assert (0.3 - y) + 0.2 == (0.3 + 0.2) - y  # one constant, added at generation
    assert 0.1 + (y - 0.3) == y - (0.3 - 0.1)
    with g.exact():  # as written: two constants stay two
        kept = (y - 0.5) - 0.25
    assert g.op[kept.i] == "sub" and g.op[kept.args_first()] == "sub"


def test_hash_consing_and_commutativity() -> None:
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    a, b = x * y, y * x
    assert a == b and a.i == b.i
    n = len(g)
    _ = g.sin(x) + g.sin(x)
    assert len(g) == n + 2  # one sin, one add


def test_provenance_tags() -> None:
    g = Graph()
    x = g.input("q", 0)
    with g.section(link="upperarm", step="forward pass"):
        y = x * x
    assert g.tag[y.i] == ("upperarm", "forward pass")
    assert g.tag[(y + 1.0).i] == ("", "")


def test_dead_code_and_counts() -> None:
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    keep = g.sin(x) * y + y
    _dead = x / y - g.sqrt(y)
    c = op_counts(g, [keep])
    assert c == {"mul": 1, "add": 1, "div": 0, "sincos": 1, "sqrt": 0, "neg": 0, "total": 3}
    # sin and cos of one angle: one sincos evaluation
    assert op_counts(g, [g.sin(x) + g.cos(x)])["sincos"] == 1
    assert op_counts(g, [g.sin(x) + g.cos(y)])["sincos"] == 2
    assert g.evaluate([keep], {"q": [0.5, 2.0]}) == [math.sin(0.5) * 2.0 + 2.0]


def test_schedule_straight_line() -> None:
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    with g.section("l1", "pass"):
        s = g.sin(x)
        g.label(s, "s_j1")
        shared = s * y
    out = Function("f", "", "", [Arg("q", 2, "")],
                   [Output("o", 2, 1, (shared + 1.0, shared - 2.0 * x), "")], g)
    secs = schedule(out, PlainSyntax())
    lines = [(st.kind, st.target, st.expr) for sec in secs for st in sec.statements]
    assert ("trig", "s_j1", "sin(q[0])") in lines  # a temporary: sin of an angle
    # read outside its section (the outputs'), no hint: named after the output it is
    # part of (was p_l1_t1: its step's initials, link and number)
    assert ("temp", "o_0_part", "q[1] * s_j1") in lines
    assert ("store", "o", "o_0_part + 1.0") in lines
    assert ("store", "o", "o_0_part - 2.0 * q[0]") in lines
    assert secs[0].link == "l1"


def test_sanitize() -> None:
    assert sanitize("int") == "int_"
    assert sanitize("my-link.2") == "my_link_2"
    assert sanitize("3d") == "n3d"
    assert sanitize("_Foo") == "u_Foo"

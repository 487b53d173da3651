"""model.validate: tree checks and physical checks, independent of any front end."""

from __future__ import annotations

import numpy as np
import pytest

from kindsl.diagnostics import DiagnosticSink, Severity, SourceLoc
from kindsl.model import Inertia, Limits, expr
from kindsl.model.validate import (
    Edge,
    check_inertia,
    check_limits,
    check_tree,
    check_unique,
    physically_valid_about_com,
)


def L(line: int) -> SourceLoc:
    return SourceLoc("f", line, 1)


def codes(sink: DiagnosticSink) -> list[tuple[str, int]]:
    return [(d.code, d.loc.line) for d in sink.items]


def tensor(ix: float, iy: float, iz: float) -> tuple:
    return ((ix, 0.0, 0.0), (0.0, iy, 0.0), (0.0, 0.0, iz))


# -- tree ------------------------------------------------------------------------------
def test_good_tree_returns_parents() -> None:
    sink = DiagnosticSink()
    links = {"b": L(1), "x": L(2), "y": L(3)}
    parents = check_tree("b", links, [Edge("b", "x", "j1", L(4)), Edge("x", "y", "j2", L(5))],
                         sink, {"j1": L(6), "j2": L(7)})
    assert not sink.items and {c: e.parent for c, e in parents.items()} == {"x": "b", "y": "x"}


def test_tree_errors_each_once() -> None:
    sink = DiagnosticSink()
    links = {"b": L(1), "x": L(2), "p": L(3), "q": L(4), "r": L(5), "o": L(6), "o2": L(7)}
    edges = [Edge("b", "x", "j1", L(10)), Edge("x", "b", "j2", L(11)),     # base as child
             Edge("p", "q", "j3", L(12)), Edge("q", "p", "j4", L(13)),     # loop p <-> q
             Edge("q", "r", "j5", L(14)), Edge("b", "r", "j6", L(15)),     # r: two parents
             Edge("b", "x", "j1", L(16)), Edge("o", "o2", "j7", L(17))]    # j1 again; orphan o
    check_tree("b", links, edges, sink, {f"j{i}": L(20 + i) for i in range(1, 9)})
    assert codes(sink) == [("base-is-child", 11), ("two-parents", 15), ("joint-reused", 16),
                           ("loop", 3), ("unreachable", 5), ("unreachable", 6),
                           ("joint-unused", 28)]
    assert [d.severity for d in sink.items][-1] is Severity.WARNING
    assert "'q' is in a loop" in sink.items[4].message  # r's first parent is in the loop
    assert "nor the 1 link below it" in sink.items[5].message


def test_check_unique() -> None:
    sink = DiagnosticSink()
    first = check_unique([("a", L(1)), ("b", L(2)), ("a", L(3))], "link", sink)
    assert codes(sink) == [("duplicate-name", 3)] and first["a"] == L(1)


# -- inertia -----------------------------------------------------------------------------
def test_valid_inertias_pass() -> None:
    sink = DiagnosticSink()
    # a unit-mass solid box 1 x 2 x 3 about its CoM, then moved by the parallel axis
    m, (a, b, c) = 1.0, (1.0, 2.0, 3.0)
    ic = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * m / 12
    com = np.array([0.3, -0.2, 0.5])
    io = ic + m * (com @ com * np.eye(3) - np.outer(com, com))
    check_inertia(Inertia(m, tuple(com), tuple(map(tuple, io))), "box", L(1), sink)
    check_inertia(Inertia(), "virtual", L(2), sink)  # zero inertia: a virtual link
    # a thin rod: the triangle inequality holds with equality, within rounding
    check_inertia(Inertia(2.0, (0.0, 0.0, 0.0), tensor(0.5, 0.5, 1.0 + 1e-9)), "rod", L(3), sink)
    assert not sink.items


def test_negative_mass() -> None:
    sink = DiagnosticSink()
    check_inertia(Inertia(-1.0, (0.0, 0.0, 0.0), tensor(1, 1, 1)), "l", L(4), sink)
    assert codes(sink) == [("negative-mass", 4)] and sink.has_errors


def test_not_psd_about_com_explained_as_moments_about_com() -> None:
    # irb4600's link6: small moments, a CoM far from the origin
    inertia = Inertia(5.0, (0.081, -0.091, 0.232), tensor(0.014, 0.014, 0.028))
    sink = DiagnosticSink()
    check_inertia(inertia, "link6", L(5), sink)
    (d,) = sink.items
    assert d.code == "inertia-not-psd" and d.is_error
    # the claims of the message, checked on the numbers themselves
    ic = np.array(inertia.tensor_about_com(), dtype=float)
    assert np.linalg.eigvalsh(ic)[0] < -0.3
    assert 0.014 < 5.0 * (0.091**2 + 0.232**2)
    assert physically_valid_about_com(np.array(inertia.tensor, dtype=float), 1e-12)
    assert "Ix = 0.014 < m (y^2 + z^2) = 0.3105" in d.message
    assert "look like moments about the CoM" in d.hint


def test_not_psd_without_the_com_hint() -> None:
    # impossible about the CoM too: no hint that they would be valid there
    sink = DiagnosticSink()
    check_inertia(Inertia(1.0, (0.0, 0.0, 0.5), tensor(-0.1, 0.3, 0.3)), "l", L(6), sink)
    (d,) = sink.items
    assert d.code == "inertia-not-psd" and d.hint == ""


def test_urdf_wording_and_allow_nonphysical() -> None:
    sink = DiagnosticSink(strict=True)
    check_inertia(Inertia(1.0, (0.0, 0.0, 0.0), tensor(-1.0, 1.0, 1.0)), "l", L(7), sink,
                  given_about="com", allow_nonphysical=True)
    (d,) = sink.items
    assert d.severity is Severity.WARNING and "about its CoM is not positive" in d.message


def test_triangle_inequality() -> None:
    sink = DiagnosticSink()
    check_inertia(Inertia(1.0, (0.0, 0.0, 0.0), tensor(0.1, 0.1, 0.3)), "l", L(8), sink)
    assert codes(sink) == [("inertia-triangle", 8)]
    assert sink.items[0].severity is Severity.WARNING
    strict = DiagnosticSink(strict=True)
    check_inertia(Inertia(1.0, (0.0, 0.0, 0.0), tensor(0.1, 0.1, 0.3)), "l", L(8), strict)
    assert strict.has_errors


def test_rounding_is_not_flagged() -> None:
    # moments printed to 6 decimals: a perfect rod about its end, rounded
    sink = DiagnosticSink()
    m, length = 0.881, 0.33
    i_end = round(m * length**2 / 3, 6)
    check_inertia(Inertia(m, (length / 2, 0.0, 0.0), tensor(0.0, i_end, i_end)), "rod", L(9),
                  sink)
    assert not sink.items


def test_parameters_evaluated_at_defaults() -> None:
    sink = DiagnosticSink()
    m = expr.param("m")
    check_inertia(Inertia(m, (0.0, 0.0, 0.0), tensor(1, 1, 1)), "l", L(10), sink, env={"m": -2})
    assert codes(sink) == [("negative-mass", 10)]


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_not_finite(bad: float) -> None:
    sink = DiagnosticSink()
    check_inertia(Inertia(1.0, (bad, 0.0, 0.0), tensor(1, 1, 1)), "l", L(11), sink)
    assert codes(sink) == [("not-finite", 11)]


def test_limits() -> None:
    sink = DiagnosticSink()
    check_limits(Limits(1.0, -1.0, -2.0, 3.0), "j", L(12), sink)
    check_limits(Limits(-1.0, 1.0, None, -1.0), "k", L(13), sink)
    check_limits(Limits(), "z", L(14), sink)
    assert codes(sink) == [("limits-order", 12), ("limits-negative", 12),
                           ("limits-negative", 13)]


def test_rounding_allowance_given_by_the_front_end() -> None:
    bad = Inertia(1.0, (0.0, 0.0, 0.0), tensor(0.1, 0.1, 0.2003))
    sink = DiagnosticSink()
    check_inertia(bad, "l", L(15), sink)
    assert codes(sink) == [("inertia-triangle", 15)]
    sink = DiagnosticSink()
    check_inertia(bad, "l", L(15), sink, rounding=5e-4)  # numbers given to 3 decimals
    assert not sink.items

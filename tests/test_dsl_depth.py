"""Long and deep values: they read, check, print and generate, or get a located error;
never a RecursionError (flat sums and products, walks with explicit stacks)."""

from __future__ import annotations

from pathlib import Path

import pytest

from kindsl.cli import main
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.parser import MAX_NESTING, MAX_VALUE_TOKENS
from kindsl.dsl.source import SourceText
from kindsl.dsl.values import MAX_DEPTH
from kindsl.loader import LoadOptions
from kindsl.model import expr

PREFIX = ("Robot R {\nRobotBase b { children { l via j } }\n"
          "link l { id = 1 inertia_params { mass = x[0.001] CoM = (0.5, 0.0, 0.0)\n Ix = ")


def model(ix: str) -> str:
    return (PREFIX + ix + "\n Iy = 1.0 Iz = 1.0 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 } }\n"
            "r_joint j { ref_frame { translation = (0.0, 0.0, 0.0) "
            "rotation = (0.0, 0.0, 0.0) } }\n}\n")


def ix_of(text: str) -> expr.Value:
    robot, diags = parse_kindsl(SourceText("d.kindsl", text), LoadOptions(allow_nonphysical=True))
    assert robot is not None, [(d.code, d.message) for d in diags]
    return robot.links[1].inertia.tensor[0][0]


def error_of(text: str) -> tuple[str, int, int]:
    robot, diags = parse_kindsl(SourceText("d.kindsl", text))
    assert robot is None
    (d,) = [d for d in diags if d.is_error]
    return d.code, d.loc.line, d.loc.col


@pytest.mark.parametrize(("ix", "value"), [
    (" + ".join(["x"] * 5000), 5000 * 1.5),
    (" - ".join(["x"] * 600), -598 * 1.5),
    (" * ".join(["x"] * 600), 1.5 ** 600),
    (" * ".join(["2.0 x"] * 300) + " / x" * 299, 2.0 ** 300 * 1.5),
    ("-(" * (MAX_NESTING - 1) + "x" + ")" * (MAX_NESTING - 1), -1.5),
    ("(" * MAX_NESTING + "x + 1.0" + ")" * MAX_NESTING, 2.5),
])
def test_long_values_are_flat_and_exact(ix: str, value: float) -> None:
    v = ix_of(model(ix))
    assert expr.depth(v) <= 4
    assert expr.evaluate(v, {"x": 1.5}) == pytest.approx(value, rel=1e-12)


def test_a_long_sum_checks_prints_and_generates(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    text = model(" + ".join(["x"] * 600) + " - " + " * ".join(["x"] * 600))
    path = tmp_path / "long.kindsl"
    path.write_text(text)
    assert main(["check", str(path)]) == 0
    capsys.readouterr()
    assert main(["format", str(path)]) == 0
    printed = capsys.readouterr().out
    assert ix_of(printed) == ix_of(text)
    assert main(["generate", "--target", "c", "-o", str(tmp_path / "c"), str(path)]) == 0
    assert "sqrt" in (tmp_path / "c" / "r_dynamics.c").read_text()


def _at(text: str, needle: str, nth: int = 0, shift: int = 0) -> tuple[int, int]:
    """Line and column of the nth needle in the value of Ix, `shift` characters on."""
    offset = text.index("Ix = ") + 4
    for _ in range(nth + 1):
        offset = text.index(needle, offset + 1)
    loc = SourceText("d.kindsl", text).loc(offset + shift)
    return loc.line, loc.col


@pytest.mark.parametrize(("ix", "needle", "nth"), [
    ("(" * 3000 + "x" + ")" * 3000, "(", MAX_NESTING),
    ("".join(f"p{i}[" for i in range(600)) + "1.0" + "]" * 600, "[", MAX_NESTING),
    ("".join(f"<c{i}=" for i in range(600)) + "1.0" + ">" * 600, "<", MAX_NESTING),
    ("sin(" * 100 + "x" + ")" * 100, "(", MAX_NESTING),
    ("-(" * 100 + "x" + ")" * 100, "(", MAX_NESTING),
])
def test_deep_nesting_is_a_located_error(ix: str, needle: str, nth: int) -> None:
    text = model(ix)
    assert error_of(text) == ("too-deep", *_at(text, needle, nth))


def test_brackets_in_comments_do_not_count() -> None:
    ix = "// " + "(" * 100 + "\n /* " + "[" * 100 + " */ 2.0"
    assert ix_of(model(ix)) == 2.0


def test_a_value_too_long_to_parse_is_a_located_error() -> None:
    text = model(" + ".join(["x"] * 100000))
    assert error_of(text) == ("too-long", *_at(text, "x", 0, 2 * MAX_VALUE_TOKENS))


@pytest.mark.parametrize("inner", ["<k=0.25>", "d[<k=0.25>]", "(<k=0.25>)"])
def test_named_constants_do_not_cut_a_long_value_short(inner: str) -> None:
    # Each `<k=0.25>` holds an `=`; the length is counted over the whole value all the
    # same, or this one (6 tokens a term) reaches textX and takes a minute to parse.
    text = model(" + ".join(["x", inner] * 20000))
    code, line, _ = error_of(text)
    assert (code, line) == ("too-long", 4)


def test_an_unclosed_bracket_does_not_hide_a_long_value() -> None:
    assert error_of(model("(" + " + ".join(["x"] * 30000)))[0] == "too-long"


def test_divisions_between_products_nest_up_to_a_limit() -> None:
    ok = " * x / x" * (MAX_DEPTH // 2 - 1)
    assert expr.depth(ix_of(model("x" + ok))) == MAX_DEPTH - 1
    text = model("x" + " * x / x" * 300)
    assert error_of(text) == ("too-deep", *_at(text, "x"))


def test_values_built_in_code_are_walked_without_recursion() -> None:
    v: expr.Value = expr.param("x")
    for _ in range(100000):
        v = expr.Expr("+", (v, expr.param("y")))  # deep: not flattened
    assert expr.evaluate(v, {"x": 1.0, "y": 2.0}) == 200001.0
    assert v.params() == {"x", "y"} and expr.depth(v) == 100001


def test_operators_flatten_left_to_right() -> None:
    x, y = expr.param("x"), expr.param("y")
    s = x + y + 2.0 + x
    assert isinstance(s, expr.Expr) and s.op == "+" and len(s.args) == 4
    assert expr.add(x, y + x) == expr.Expr("+", (x, expr.Expr("+", (y, x))))  # (y + x) kept
    assert expr.mul_all([x, -1.0, y, -1.0, -1.0]) == expr.neg(expr.Expr("*", (x, y)))
    assert expr.mul_all([x, y, 0.0, x]) == 0.0
    assert expr.div(expr.div(x, y), 3.0) == expr.Expr("/", (x, y, 3.0))

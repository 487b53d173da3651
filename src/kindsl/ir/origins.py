"""Model constants that remember where they come from: a float with an origin.

Tracing folds every model value into floats at generation time. A `Const` is such
a float that also knows its origin: the model value it is (`m_wrist_3`, the mass of
link wrist_3) or the expression of model values it was folded from
(`m_wrist_3 * c_wrist_3_x`). Its arithmetic is float arithmetic, so the folded
values keep their bits; an origin is a tree, built in constant time per operation,
whose text is made only for the constants the generated code names
(kindsl.ir.constants), and cut short where it outgrows a comment.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

TEXT_MAX = 72  # longer origins are summarised by the model values they read
_DEPTH_MAX = 12
_PREC = {"add": 1, "sub": 1, "mul": 2, "div": 2, "neg": 3}
_SYMBOLS = {"add": "+", "sub": "-", "mul": "*", "div": "/"}


@dataclass(frozen=True, eq=False, slots=True)
class Origin:
    """A leaf, 'name' (a model value: `text` its name, `about` what it is, `link` its
    link) or 'num' (a plain number, `value`), or an operation on `args` ('add', 'sub',
    'mul', 'div', 'neg', or a function's name: 'cos', 'atan2')."""

    op: str
    args: tuple[Origin, ...] = ()
    text: str = ""
    about: str = ""
    link: str = ""
    value: float = 0.0


class Const(float):
    """A float folded from model values, with its origin."""

    __slots__ = ("origin",)
    origin: Origin

    def __new__(cls, value: float, origin: Origin) -> Const:
        c = float.__new__(cls, value)
        c.origin = origin
        return c

    def __add__(self, o: Any) -> Any:
        return _fold("add", self, o, float.__add__(self, o))

    def __radd__(self, o: Any) -> Any:
        return _fold("add", o, self, float.__radd__(self, o))

    def __sub__(self, o: Any) -> Any:
        return _fold("sub", self, o, float.__sub__(self, o))

    def __rsub__(self, o: Any) -> Any:
        return _fold("sub", o, self, float.__rsub__(self, o))

    def __mul__(self, o: Any) -> Any:
        return _fold("mul", self, o, float.__mul__(self, o))

    def __rmul__(self, o: Any) -> Any:
        return _fold("mul", o, self, float.__rmul__(self, o))

    def __truediv__(self, o: Any) -> Any:
        return _fold("div", self, o, float.__truediv__(self, o))

    def __rtruediv__(self, o: Any) -> Any:
        return _fold("div", o, self, float.__rtruediv__(self, o))

    def __neg__(self) -> Const:
        o = self.origin
        return Const(-float(self), o.args[0] if o.op == "neg" else Origin("neg", (o,)))

    def __pos__(self) -> Const:
        return self


def _leaf(x: Any) -> Origin:
    """x's origin: its own, or a plain number's."""
    return x.origin if isinstance(x, Const) else Origin("num", value=float(x))


def _fold(op: str, a: Any, b: Any, value: Any) -> Any:
    """a op b's value with the origin op(a, b); an exact zero is a plain 0 (it folds
    away), and a Const that a plain number leaves as it was (x + 0, x * 1) keeps its
    own origin."""
    if value is NotImplemented or value == 0.0:  # NotImplemented: a symbol or an array
        return value
    if isinstance(a, Const) and isinstance(b, Const):
        return Const(value, Origin(op, (a.origin, b.origin)))
    x, other = (a, b) if isinstance(a, Const) else (b, a)
    if not isinstance(other, (int, float)):
        return value
    if value == x:
        return x
    if op == "mul" and other == -1.0:
        return -x
    return Const(value, Origin(op, (_leaf(a), _leaf(b))))


def model_value(x: Any, name: str, about: str, link: str = "") -> Any:
    """x named as a model value (a Const), where it is a float other than 0 (which
    folds away); x itself otherwise (a symbol: a runtime parameter's)."""
    if not isinstance(x, float) or x == 0.0:
        return x
    return Const(x, Origin("name", text=name, about=about, link=link))


def apply(name: str, f: Callable[..., float], *args: Any) -> Any:
    """f(*args), with the origin name(args...) where an argument is a Const."""
    value = f(*args)
    if not any(isinstance(a, Const) for a in args):
        return value
    return Const(value, Origin(name, tuple(_leaf(a) for a in args)))


def origin_of(x: Any) -> Origin | None:
    return x.origin if isinstance(x, Const) else None


def number_text(c: float) -> str:
    """A plain number as an origin reads it: 2, not 2.0."""
    if math.isfinite(c) and c == int(c) and abs(c) < 1e15:
        return str(int(c))
    return repr(c)


# -- reading an origin ----------------------------------------------------------------

class _TooLong(Exception):
    pass


def origin_text(o: Origin) -> str | None:
    """The origin as an expression of model names (`m_a * c_a_x`), or None where it is
    longer than TEXT_MAX."""
    try:
        return _text(o, 0)[0]
    except _TooLong:
        return None


def _text(o: Origin, depth: int) -> tuple[str, int]:
    """(text, precedence) of o; _TooLong past the limits, so a huge tree costs little."""
    if depth > _DEPTH_MAX:
        raise _TooLong
    if o.op == "name":
        return o.text, 9
    if o.op == "num":
        text = number_text(o.value)
        return text, 3 if text.startswith("-") else 9
    args, op = o.args, o.op
    flipped = _negated(args[1]) if op in ("add", "sub") else None
    if flipped is not None:  # a + -b reads a - b
        op, args = ("sub" if op == "add" else "add"), (args[0], flipped)
    parts = [_text(a, depth + 1) for a in args]
    if op in _SYMBOLS:
        text, prec = _binary_text(op, parts, args)
    elif o.op == "neg":
        inner, p = parts[0]
        text, prec = ("-" + (inner if p >= 2 else f"({inner})")), 3
    else:
        text, prec = f"{o.op}({', '.join(t for t, _ in parts)})", 9
    if len(text) > TEXT_MAX:
        raise _TooLong
    return text, prec


def _negated(o: Origin) -> Origin | None:
    """x where o is -x (a negation, or a negative number), else None."""
    if o.op == "neg":
        return o.args[0]
    if o.op == "num" and o.value < 0.0:
        return Origin("num", value=-o.value)
    return None


def _binary_text(op: str, parts: list[tuple[str, int]], args: tuple[Origin, ...]
                 ) -> tuple[str, int]:
    (left, pl), (right, pr) = parts
    prec = _PREC[op]
    if pl < prec:
        left = f"({left})"
    # a right operand of the same precedence keeps its parentheses but under a + or *
    # of its own kind: a - (b - c), a * (b / c), a + b + c
    if pr < prec or (pr == prec and (op in ("sub", "div") or args[1].op != op)):
        right = f"({right})"
    return f"{left} {_SYMBOLS[op]} {right}", prec


def origin_names(o: Origin, limit: int = 4096) -> list[Origin]:
    """The model values (name leaves) an origin reads, first seen first, each once; at
    most `limit` nodes of the tree visited."""
    out: list[Origin] = []
    seen_names: set[str] = set()
    seen: set[int] = set()
    stack = [o]
    while stack and len(seen) < limit:
        x = stack.pop()
        if id(x) in seen:
            continue
        seen.add(id(x))
        if x.op == "name" and x.text not in seen_names:
            seen_names.add(x.text)
            out.append(x)
        stack.extend(reversed(x.args))
    return out

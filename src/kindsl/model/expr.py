"""Values of the robot model: plain floats, or small expressions of runtime parameters.

Most model numbers are constants. A few (the fancy model's `m1[1]`, `ll[1.0]`)
are runtime parameters that stay symbolic until evaluation or code generation.
An `Expr` folds constants as it is built, so a model without parameters holds
floats only, and `evaluate` maps a value onto any scalar type (float, NumPy,
or the code generator's symbols) given the parameters' values.

Sums, products and quotients are n-ary and read left to right (`a + b + c` is
one node, computed as `(a + b) + c`), so a long sum in a file makes a flat node,
not a deep tree; walks over values use explicit stacks, never recursion.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any, TypeAlias

from kindsl.rounding import snap

Value: TypeAlias = "float | Expr"


@dataclass(frozen=True)
class Expr:
    """A node: op is 'param', '+', '*', '/' (n-ary, left to right), 'neg', 'sin', 'cos'."""

    op: str
    args: tuple[Value, ...] = ()
    name: str = ""  # for 'param'

    def __add__(self, o: Value) -> Value:
        return add(self, o)

    def __radd__(self, o: Value) -> Value:
        return add(o, self)

    def __sub__(self, o: Value) -> Value:
        return add(self, neg(o))

    def __rsub__(self, o: Value) -> Value:
        return add(o, neg(self))

    def __mul__(self, o: Value) -> Value:
        return mul(self, o)

    def __rmul__(self, o: Value) -> Value:
        return mul(o, self)

    def __truediv__(self, o: Value) -> Value:
        return div(self, o)

    def __rtruediv__(self, o: Value) -> Value:
        return div(o, self)

    def __neg__(self) -> Value:
        return neg(self)

    def params(self) -> set[str]:
        return {n.name for n in nodes(self) if n.op == "param"}

    def __str__(self) -> str:
        if self.op == "param":
            return self.name
        if self.op == "neg":
            return f"-{_str(self.args[0])}"
        if self.op in ("sin", "cos"):
            return f"{self.op}({_str(self.args[0])})"
        return "(" + f" {self.op} ".join(_str(a) for a in self.args) + ")"


def _str(v: Value) -> str:
    return repr(float(v)) if not isinstance(v, Expr) else str(v)


def param(name: str) -> Expr:
    return Expr("param", (), name)


def add(a: Value, b: Value) -> Value:
    if not isinstance(a, Expr) and not isinstance(b, Expr):
        return float(a) + float(b)
    if not isinstance(a, Expr) and a == 0.0:
        return b
    if not isinstance(b, Expr) and b == 0.0:
        return a
    return _append("+", a, b)


def add_all(values: Iterable[Value]) -> Value:
    """`add` folded over values left to right, in linear time: one flat sum."""
    it = iter(values)
    acc = next(it)
    rest: list[Value] = []
    for v in it:
        if not isinstance(acc, Expr):
            acc = add(acc, v)
        elif isinstance(v, Expr) or v != 0.0:
            rest.append(v)
    return _extend("+", acc, rest)


def mul(a: Value, b: Value) -> Value:
    if not isinstance(a, Expr) and not isinstance(b, Expr):
        return float(a) * float(b)
    for x, y in ((a, b), (b, a)):
        if not isinstance(x, Expr):
            if x == 0.0:
                return 0.0
            if x == 1.0:
                return y
            if x == -1.0:
                return neg(y)
    return _append("*", a, b)


def mul_all(values: Iterable[Value]) -> Value:
    """`mul` folded over values left to right, in linear time: one flat product.

    A factor -1 after the first expression negates the whole product once, at the
    end: the same number, as rounding is symmetric about zero.
    """
    it = iter(values)
    acc = next(it)
    rest: list[Value] = []
    negate = False
    for v in it:
        if not isinstance(acc, Expr):
            acc = mul(acc, v)
        elif isinstance(v, Expr) or v not in (0.0, 1.0, -1.0):
            rest.append(v)
        elif v == 0.0:
            acc, rest, negate = 0.0, [], False
        elif v == -1.0:
            negate = not negate
    out = _extend("*", acc, rest)
    return neg(out) if negate else out


def _append(op: str, a: Value, b: Value) -> Expr:
    """a op b as one node: a's own arguments taken in when it is an `op` node already."""
    return Expr(op, (*_head(op, a), b))


def _extend(op: str, a: Value, rest: list[Value]) -> Value:
    return Expr(op, (*_head(op, a), *rest)) if rest else a


def _head(op: str, a: Value) -> tuple[Value, ...]:
    return a.args if isinstance(a, Expr) and a.op == op else (a,)


def neg(a: Value) -> Value:
    if not isinstance(a, Expr):
        return -float(a)
    if a.op == "neg":
        return a.args[0]
    return Expr("neg", (a,))


def div(a: Value, b: Value) -> Value:
    if not isinstance(a, Expr) and not isinstance(b, Expr):
        return float(a) / float(b)
    if not isinstance(b, Expr) and b == 1.0:
        return a
    return _append("/", a, b)


def sin(a: Value) -> Value:
    return snap(math.sin(a)) if not isinstance(a, Expr) else Expr("sin", (a,))


def cos(a: Value) -> Value:
    return snap(math.cos(a)) if not isinstance(a, Expr) else Expr("cos", (a,))


def is_const(v: Value) -> bool:
    return not isinstance(v, Expr)


def free_params(*values: Any) -> set[str]:
    """The parameter names that any of these values (or nested tuples of them) use."""
    out: set[str] = set()
    for v in values:
        if isinstance(v, Expr):
            out |= v.params()
        elif isinstance(v, tuple | list):
            out |= free_params(*v)
    return out


class Ops:
    """Plain `math`: the scalar functions that evaluate() and the reference algorithms
    (kindsl.algorithms.ops) call; any object with these methods stands in for another
    scalar (the IR's Graph, dual numbers)."""

    sin: Callable[[Any], Any] = staticmethod(math.sin)
    cos: Callable[[Any], Any] = staticmethod(math.cos)
    sqrt: Callable[[Any], Any] = staticmethod(math.sqrt)


def nodes(v: Value) -> Iterator[Expr]:
    """Every expression node of v, v first, with an explicit stack (no recursion)."""
    todo = [v]
    while todo:
        n = todo.pop()
        if isinstance(n, Expr):
            yield n
            todo.extend(n.args)


def depth(v: Value) -> int:
    """How many nodes deep v is (a float: 0)."""
    deepest = 0
    todo = [(v, 1)]
    while todo:
        n, d = todo.pop()
        if isinstance(n, Expr):
            deepest = max(deepest, d)
            todo.extend((a, d + 1) for a in n.args)
    return deepest


def evaluate(v: Value, env: Mapping[str, Any], ops: Any = Ops) -> Any:
    """Evaluate a model value with parameter values from `env` (any scalar type).

    Arguments are computed left to right, depth first, as a recursive walk would,
    so that tracing code generation sees the same operations in the same order.
    """
    if not isinstance(v, Expr):
        return v
    done: list[Any] = []
    todo: list[tuple[Value, bool]] = [(v, False)]
    while todo:
        n, ready = todo.pop()
        if not isinstance(n, Expr):
            done.append(n)
        elif n.op == "param":
            done.append(env[n.name])
        elif not ready:
            todo.append((n, True))
            todo.extend((a, False) for a in reversed(n.args))
        else:
            k = len(done) - len(n.args)
            args = done[k:]
            del done[k:]
            done.append(_apply(n.op, args, ops))
    return done[0]


def _apply(op: str, args: list[Any], ops: Any) -> Any:
    acc = args[0]
    match op:
        case "+":
            for a in args[1:]:
                acc = acc + a
            return acc
        case "*":
            for a in args[1:]:
                acc = acc * a
            return acc
        case "/":
            for a in args[1:]:
                acc = acc / a
            return acc
        case "neg":
            return -acc
        case "sin":
            return ops.sin(acc)
        case "cos":
            return ops.cos(acc)
    raise ValueError(f"unknown expression op {op!r}")

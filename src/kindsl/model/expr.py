"""Values of the robot model: plain floats, or small expressions of runtime parameters.

Most model numbers are constants. A few (the fancy model's `m1[1]`, `ll[1.0]`)
are runtime parameters that stay symbolic until evaluation or code generation.
An `Expr` folds constants as it is built, so a model without parameters holds
floats only, and `evaluate` maps a value onto any scalar type (float, NumPy,
or the code generator's symbols) given the parameters' values.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, TypeAlias

Value: TypeAlias = "float | Expr"


@dataclass(frozen=True)
class Expr:
    """A node: op is 'param', '+', '*', 'neg', '/', 'sin', 'cos'."""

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
        if self.op == "param":
            return {self.name}
        out: set[str] = set()
        for a in self.args:
            if isinstance(a, Expr):
                out |= a.params()
        return out

    def __str__(self) -> str:
        if self.op == "param":
            return self.name
        if self.op == "neg":
            return f"-{_str(self.args[0])}"
        if self.op in ("sin", "cos"):
            return f"{self.op}({_str(self.args[0])})"
        return f"({_str(self.args[0])} {self.op} {_str(self.args[1])})"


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
    return Expr("+", (a, b))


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
    return Expr("*", (a, b))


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
    return Expr("/", (a, b))


def sin(a: Value) -> Value:
    return snap(math.sin(a)) if not isinstance(a, Expr) else Expr("sin", (a,))


def cos(a: Value) -> Value:
    return snap(math.cos(a)) if not isinstance(a, Expr) else Expr("cos", (a,))


def snap(x: float, tol: float = 4 * 2.220446049250313e-16) -> float:
    """Snap a float within rounding of 0, 1 or -1 onto it (cos(PI/2) is 6e-17, not 0)."""
    for target in (0.0, 1.0, -1.0):
        if abs(x - target) <= tol:
            return target
    return x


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
    """The scalar functions an evaluation needs; the default is plain `math`."""

    sin: Callable[[Any], Any] = staticmethod(math.sin)
    cos: Callable[[Any], Any] = staticmethod(math.cos)


def evaluate(v: Value, env: Mapping[str, Any], ops: Any = Ops) -> Any:
    """Evaluate a model value with parameter values from `env` (any scalar type)."""
    if not isinstance(v, Expr):
        return v
    if v.op == "param":
        return env[v.name]
    args = [evaluate(a, env, ops) for a in v.args]
    match v.op:
        case "+":
            return args[0] + args[1]
        case "*":
            return args[0] * args[1]
        case "/":
            return args[0] / args[1]
        case "neg":
            return -args[0]
        case "sin":
            return ops.sin(args[0])
        case "cos":
            return ops.cos(args[0])
    raise ValueError(f"unknown expression op {v.op!r}")

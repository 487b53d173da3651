"""The expression graph: symbolic scalars that fold, hash-cons and remember where they came from.

A `Sym` is a handle on a node of a `Graph`; constants stay Python floats until
they meet a symbol (a model value is a `kindsl.ir.origins.Const`: what it folds
into and its constant node keep its origin, which names it in the printed code).
Every operation folds what it can (constants, x*0, x*1, x+0, -(-x), constants of a
sum added into one, negations pushed into subtractions) and is looked up in a table
keyed by (op, args), so an expression built twice exists once. Nodes are created
after their arguments, so node order is a topological order and no traversal needs
recursion.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any, TypeAlias

from kindsl.ir.origins import Const, Origin, apply
from kindsl.rounding import snap

Num: TypeAlias = "float | Sym"

COMMUTATIVE = frozenset(("add", "mul"))
FUNCS = ("sin", "cos", "sqrt")
FACTOR = True  # c*x + c*y -> c*(x + y) while building


def _num(x: Num) -> float:
    """A constant as a float, keeping a Const's origin (an int becomes a float)."""
    return x if isinstance(x, float) else float(x)  # type: ignore[arg-type]


class Sym:
    """A symbolic scalar: a node index into its graph, with Python's arithmetic operators."""

    __slots__ = ("g", "i")

    def __init__(self, g: Graph, i: int) -> None:
        self.g = g
        self.i = i

    def __add__(self, o: Num) -> Num:
        return self.g.add(self, o)

    def __radd__(self, o: Num) -> Num:
        return self.g.add(o, self)

    def __sub__(self, o: Num) -> Num:
        return self.g.sub(self, o)

    def __rsub__(self, o: Num) -> Num:
        return self.g.sub(o, self)

    def __mul__(self, o: Num) -> Num:
        return self.g.mul(self, o)

    def __rmul__(self, o: Num) -> Num:
        return self.g.mul(o, self)

    def __truediv__(self, o: Num) -> Num:
        return self.g.div(self, o)

    def __rtruediv__(self, o: Num) -> Num:
        return self.g.div(o, self)

    def __neg__(self) -> Num:
        return self.g.neg(self)

    def __pos__(self) -> Sym:
        return self

    def args_first(self) -> int:
        return self.g.args[self.i][0]

    def __hash__(self) -> int:
        return self.i

    def __eq__(self, o: object) -> bool:  # identity of nodes, not numeric equality
        return isinstance(o, Sym) and o.i == self.i and o.g is self.g

    def __repr__(self) -> str:
        return f"Sym({self.g.describe(self.i)})"


class Graph:
    """Nodes in creation order: op, argument indices, payload and provenance tag.

    ops: 'const' (payload float), 'in' (payload (array, index)), 'add', 'sub',
    'mul', 'div', 'neg', 'sin', 'cos', 'sqrt'.
    """

    def __init__(self) -> None:
        self.op: list[str] = []
        self.args: list[tuple[int, ...]] = []
        self.payload: list[Any] = []
        self.tag: list[tuple[str, str]] = []
        self.labels: dict[int, str] = {}
        # a constant node's origin: the model values it was folded from (the first
        # origin its value comes with: one node per value, as the table is keyed)
        self.origins: dict[int, Origin] = {}
        self.hints: dict[int, str] = {}  # names for nodes that are temporaries anyway
        self._table: dict[tuple[Any, ...], int] = {}
        self._section: tuple[str, str] = ("", "")
        self._exact = 0  # > 0: no rewriting that rounds differently (see exact)
        self._inputs: dict[tuple[str, int], Sym] = {}
        # (1-based row of the matrix, value) of every pivot a factorisation divides by,
        # in the order computed: the generated code's status (see pivot)
        self.pivots: list[tuple[int, Num]] = []

    # -- provenance -----------------------------------------------------------
    @contextmanager
    def section(self, link: str = "", step: str = "") -> Iterator[None]:
        """Tag every node created inside with (link, step), for sectioned, named code."""
        saved = self._section
        self._section = (link, step)
        try:
            yield
        finally:
            self._section = saved

    @contextmanager
    def exact(self) -> Iterator[None]:
        """Build expressions as written, up to exact folds (x*0, x*1, x+0, signs): no
        factoring, no moving of constants, so that code computing them another way (a
        loop) gets the same bits."""
        self._exact += 1
        try:
            yield
        finally:
            self._exact -= 1

    def label(self, x: Any, name: str) -> None:
        """Suggest a variable name for x's node (the first suggestion wins); it becomes a
        temporary. A negation's operand is hinted `name_neg`: the negation itself folds
        into its readers, so the operand is the value the code holds."""
        if isinstance(x, Sym) and self.op[x.i] not in ("const", "in") and x.i not in self.labels:
            self.labels[x.i] = name
            if self.op[x.i] == "neg":
                self.hint(x, name)

    def hint(self, x: Any, name: str) -> None:
        """A name for x's node should the scheduler make it a temporary for other reasons
        (the first hint wins); unlike label, it does not make one. A negation's operand is
        hinted `name_neg`."""
        if not isinstance(x, Sym) or self.op[x.i] in ("const", "in"):
            return
        if self.op[x.i] == "neg":
            self.hint(self._sym(self.args[x.i][0]), f"{name}_neg")
        else:
            self.hints.setdefault(x.i, name)

    # -- node creation ----------------------------------------------------------
    def _node(self, op: str, args: tuple[int, ...], payload: Any = None) -> int:
        key = (op, args, payload)
        i = self._table.get(key)
        if i is None:
            i = len(self.op)
            self.op.append(op)
            self.args.append(args)
            self.payload.append(payload)
            self.tag.append(self._section)
            self._table[key] = i
        return i

    def input(self, array: str, index: int = 0) -> Sym:
        s = self._inputs.get((array, index))
        if s is None:
            s = Sym(self, self._node("in", (), (array, index)))
            self._inputs[(array, index)] = s
        return s

    def inputs(self, array: str, size: int) -> list[Sym]:
        return [self.input(array, k) for k in range(size)]

    def _const_id(self, c: float) -> int:
        i = self._node("const", (), float(c))
        if isinstance(c, Const):
            self.origins.setdefault(i, c.origin)
        return i

    def constant(self, i: int) -> float:
        """A constant node's value, with its origin where it has one (a Const)."""
        o = self.origins.get(i)
        v = float(self.payload[i])
        return v if o is None else Const(v, o)

    def _id(self, x: Num) -> int:
        if isinstance(x, Sym):
            return x.i
        return self._const_id(snap(x))

    def _is_const(self, x: Num) -> bool:
        return not isinstance(x, Sym)

    def _sym(self, i: int) -> Num:
        if self.op[i] == "const":
            return self.constant(i)
        return Sym(self, i)

    def _op(self, x: Num) -> str:
        return self.op[x.i] if isinstance(x, Sym) else "const"

    def _arg(self, x: Any, k: int) -> Any:
        return self._sym(self.args[x.i][k])

    def _binary(self, op: str, a: Num, b: Num) -> Sym:
        ia, ib = self._id(a), self._id(b)
        if op in COMMUTATIVE:
            # constants first, then by creation order: a*b and b*a are one node
            ka = (self.op[ia] != "const", ia)
            kb = (self.op[ib] != "const", ib)
            if kb < ka:
                ia, ib = ib, ia
        return Sym(self, self._node(op, (ia, ib)))

    # -- arithmetic with folding ------------------------------------------------
    def add(self, a: Num, b: Num) -> Num:
        if not isinstance(a, Sym) and not isinstance(b, Sym):
            return snap(_num(a) + _num(b))
        if not isinstance(a, Sym):
            a = snap(a)
            if a == 0.0:
                return b
        if not isinstance(b, Sym):
            b = snap(b)
            if b == 0.0:
                return a
        if not isinstance(a, Sym) and a < 0.0:
            return self.sub(b, -a)
        if not isinstance(b, Sym) and b < 0.0:
            return self.sub(a, -b)
        if self._op(b) == "neg":
            return self.sub(a, self._arg(b, 0))
        if self._op(a) == "neg":
            return self.sub(b, self._arg(a, 0))
        if self._exact:
            return self._binary("add", a, b)
        if not isinstance(a, Sym) or not isinstance(b, Sym):
            c: Any = a if not isinstance(a, Sym) else b
            x: Any = b if not isinstance(a, Sym) else a
            folded = self._meet_constant(_num(c), x, 1.0)
            if folded is not None:
                return folded
        f = self._factor(a, b)
        if f is not None:
            return self.mul(f[0], self.add(f[1], f[2]))
        like = self._like_terms(a, b, 1.0)
        if like is not None:
            return like
        return self._binary("add", a, b)

    def _const_term(self, x: Sym) -> tuple[float, Any, float] | None:
        """x as k + s*y (a sum with a constant term k, s = +-1): (k, y, s), else None."""
        op, args = self.op[x.i], self.args[x.i]
        if op not in ("add", "sub"):
            return None
        if self.op[args[0]] == "const":  # c + y (constants sort first) or c - y
            return self.constant(args[0]), self._sym(args[1]), 1.0 if op == "add" else -1.0
        if op == "sub" and self.op[args[1]] == "const":  # y - c
            return -self.constant(args[1]), self._sym(args[0]), 1.0
        return None

    def _meet_constant(self, c: float, x: Sym, sign: float) -> Num | None:
        """c + sign*x where x = k + s*y: (c + sign*k) + sign*s*y, the two constants added
        at generation (one rounding, as c + k at run time), or None where x has no
        constant term."""
        if self._exact:
            return None
        t = self._const_term(x)
        if t is None:
            return None
        k, y, s = t
        return self.add(c + sign * k, y) if sign * s > 0 else self.sub(c + sign * k, y)

    def _factor(self, a: Any, b: Any) -> tuple[float, Any, Any] | None:
        """c*x and c*y with the same constant c: (c, x, y), so that c*(x + y) saves a product."""
        if not FACTOR or not isinstance(a, Sym) or not isinstance(b, Sym) \
                or self.op[a.i] != "mul" or self.op[b.i] != "mul":
            return None
        ca, cb = self.args[a.i][0], self.args[b.i][0]
        if ca == cb and self.op[ca] == "const":
            return self.constant(ca), self._arg(a, 1), self._arg(b, 1)
        return None

    def _like_terms(self, a: Any, b: Any, sign: float) -> Num | None:
        """c1*x + c2*x -> (c1 + c2)*x (x*x counts as 1*(x*x))."""
        if not FACTOR or not isinstance(a, Sym) or not isinstance(b, Sym):
            return None
        ka, xa = self._coef(a)
        kb, xb = self._coef(b)
        if xa == xb and (ka >= 0 or kb >= 0):  # a constant factor is never 1 (folded)
            return self.mul(self._factor_of(ka) + sign * self._factor_of(kb), self._sym(xa))
        return None

    def _coef(self, a: Sym) -> tuple[int, int]:
        """a as c*x: (c's node, or -1 for c = 1, x's node)."""
        if self.op[a.i] == "mul" and self.op[a.args_first()] == "const":
            return a.args_first(), self.args[a.i][1]
        return -1, a.i

    def _factor_of(self, k: int) -> float:
        return 1.0 if k < 0 else self.constant(k)

    def sub(self, a: Num, b: Num) -> Num:
        if not isinstance(a, Sym) and not isinstance(b, Sym):
            return snap(_num(a) - _num(b))
        if not isinstance(b, Sym):
            b = snap(b)
            if b == 0.0:
                return a
            if b < 0.0:
                return self.add(a, -b)
            assert isinstance(a, Sym)  # two constants returned above
            folded = self._meet_constant(-b, a, 1.0)
            return self._binary("sub", a, b) if folded is None else folded
        if not isinstance(a, Sym):
            if snap(a) == 0.0:
                return self.neg(b)
            folded = self._meet_constant(_num(a), b, -1.0)
            if folded is not None:
                return folded
        if isinstance(a, Sym) and a.i == b.i:
            return 0.0
        if self._op(b) == "neg":
            return self.add(a, self._arg(b, 0))
        if self._op(a) == "neg":
            return self.neg(self.add(self._arg(a, 0), b))
        if isinstance(a, Sym) and not self._exact:
            f = self._factor(a, b)
            if f is not None:
                return self.mul(f[0], self.sub(f[1], f[2]))
            like = self._like_terms(a, b, -1.0)
            if like is not None:
                return like
            if a.i > b.i:  # one node for x - y and y - x: -(y - x)
                return self.neg(self._binary("sub", b, a))
        return self._binary("sub", a, b)

    def mul(self, a: Num, b: Num) -> Num:
        if not isinstance(a, Sym) and not isinstance(b, Sym):
            return snap(_num(a) * _num(b))
        if not isinstance(b, Sym):
            a, b = b, a
        if not isinstance(a, Sym):
            c = snap(a)
            assert isinstance(b, Sym)
            if c == 0.0:
                return 0.0
            if c == 1.0:
                return b
            if c == -1.0:
                return self.neg(b)
            ob = self.op[b.i]
            if ob == "neg":
                return self.mul(-c, self._arg(b, 0))
            if c < 0.0:  # constants in products stay positive; the sign folds into a sum
                return self.neg(self.mul(-c, b))
            if ob == "mul" and self.op[b.args_first()] == "const" and not self._exact:
                return self.mul(c * self.constant(b.args_first()), self._arg(b, 1))
            return self._binary("mul", c, b)
        if self._op(a) == "neg":
            return self.neg(self.mul(self._arg(a, 0), b))
        if self._op(b) == "neg":
            return self.neg(self.mul(a, self._arg(b, 0)))
        # pull constant factors out: (c*x)*y -> c*(x*y), so constants meet and fold
        pairs: tuple[tuple[Any, Any], ...] = () if self._exact else ((a, b), (b, a))
        for u, w in pairs:
            if self.op[u.i] == "mul" and self.op[u.args_first()] == "const":
                return self.mul(self.constant(u.args_first()), self.mul(self._arg(u, 1), w))
        return self._binary("mul", a, b)

    def div(self, a: Num, b: Num) -> Num:
        if not isinstance(b, Sym):
            b = snap(b)
            if b == 0.0:
                raise ZeroDivisionError("division by a constant zero while tracing")
            if not isinstance(a, Sym):
                return snap(_num(a) / b)
            return self.mul(1.0 / b, a)
        if not isinstance(a, Sym) and snap(a) == 0.0:
            return 0.0
        if self._op(a) == "neg":
            return self.neg(self.div(self._arg(a, 0), b))
        if self._op(b) == "neg":
            return self.neg(self.div(a, self._arg(b, 0)))
        return self._binary("div", a, b)

    def neg(self, a: Num) -> Num:
        if not isinstance(a, Sym):
            return snap(-_num(a))
        op = self.op[a.i]
        if op == "neg":
            return self._arg(a, 0)
        if op == "sub" and self.args[a.i][1] < self.args[a.i][0]:
            return self.sub(self._arg(a, 1), self._arg(a, 0))
        return Sym(self, self._node("neg", (a.i,)))

    def func(self, name: str, a: Num) -> Num:
        if not isinstance(a, Sym):
            return snap(apply(name, getattr(math, name), _num(a)))
        return Sym(self, self._node(name, (a.i,)))

    def sin(self, a: Num) -> Num:
        return self.func("sin", a)

    def cos(self, a: Num) -> Num:
        return self.func("cos", a)

    def sqrt(self, a: Num) -> Num:
        return self.func("sqrt", a)

    def pivot(self, row: int, x: Num) -> Num:
        """Record a pivot that must be positive (M's diagonal in L^T L, ABA's D); returns
        what to trace with: x, or 1.0 for a constant that is not positive (a joint that
        moves no mass), so the code exists and its status reports the row."""
        self.pivots.append((row, x))
        if not isinstance(x, Sym) and not float(x) > 0.0:
            return 1.0
        return x

    # -- queries ----------------------------------------------------------------
    def __len__(self) -> int:
        return len(self.op)

    def describe(self, i: int) -> str:
        op = self.op[i]
        if op == "const":
            return repr(self.payload[i])
        if op == "in":
            a, k = self.payload[i]
            return f"{a}[{k}]"
        return f"{op}{self.args[i]}"

    def reachable(self, roots: Iterable[Num]) -> list[int]:
        """Indices of the nodes the roots depend on, in topological (creation) order."""
        seen: set[int] = set()
        stack = [r.i for r in roots if isinstance(r, Sym)]
        while stack:
            i = stack.pop()
            if i in seen:
                continue
            seen.add(i)
            stack.extend(a for a in self.args[i] if a not in seen)
        return sorted(seen)

    def evaluate(self, roots: Sequence[Num], inputs: Mapping[str, Sequence[float]]) -> list[float]:
        """Evaluate roots numerically (the IR's own oracle, used by tests)."""
        val: dict[int, float] = {}
        for i in self.reachable(roots):
            op, a = self.op[i], self.args[i]
            if op == "const":
                v = float(self.payload[i])
            elif op == "in":
                name, k = self.payload[i]
                v = float(inputs[name][k])
            elif op == "add":
                v = val[a[0]] + val[a[1]]
            elif op == "sub":
                v = val[a[0]] - val[a[1]]
            elif op == "mul":
                v = val[a[0]] * val[a[1]]
            elif op == "div":
                v = val[a[0]] / val[a[1]]
            elif op == "neg":
                v = -val[a[0]]
            else:
                v = getattr(math, op)(val[a[0]])
            val[i] = v
        return [val[r.i] if isinstance(r, Sym) else float(r) for r in roots]


"""Values of a KinDSL file: numbers, PI, products, runtime parameters, constants.

`m1[1]` declares the runtime parameter m1 with default 1 (any later `m1` is
the same parameter); `<c=1.0>` declares a constant, folded to a float, and
`<c>` refers back to it. Results are model values (`kindsl.model.expr`).
"""

from __future__ import annotations

import math
from typing import Any

from textx import get_children

from kindsl.diagnostics import DiagnosticSink, did_you_mean
from kindsl.dsl.source import SourceText
from kindsl.model import expr
from kindsl.model.expr import Value
from kindsl.model.robot import Param

# Divisions between products nest (a * b / c * d is ((a * b) / c) * d); values this
# deep are refused, so that walks over them (printing, comparing) stay shallow.
MAX_DEPTH = 200


class _Invalid(Exception):
    """A value that could not be evaluated; its diagnostic is already reported."""


class Values:
    """Evaluates the value trees of one parsed file, reporting errors located."""

    def __init__(self, tree: Any, src: SourceText, sink: DiagnosticSink) -> None:
        self.src, self.sink = src, sink
        self._const_decls: dict[str, Any] = {}
        self._consts: dict[str, float] = {}
        self._busy: set[str] = set()
        self._bad: set[str] = set()
        self._params: dict[str, Param] = {}
        self._collect(tree)

    @property
    def params(self) -> tuple[Param, ...]:
        return tuple(self._params.values())

    def defaults(self) -> dict[str, float]:
        return {p.name: p.default for p in self._params.values()}

    # -- declarations --------------------------------------------------------
    def _collect(self, tree: Any) -> None:
        if "<" not in self.src.text and "[" not in self.src.text:
            return  # no `<c=...>` nor `m[...]` anywhere: skip walking a big tree
        # one walk of the tree for both kinds of declaration: big models have many nodes
        found = get_children(lambda n: type(n).__name__ in ("ConstDecl", "ParamDecl"), tree)
        decls = sorted((n for n in found if type(n).__name__ == "ConstDecl"),
                       key=lambda n: n._tx_position)
        again = []
        for d in decls:
            if self._const_decls.setdefault(d.name, d) is not d:
                again.append(d)
        # Parameters first: a default may use a constant, which is evaluated on demand.
        pdecls = sorted((n for n in found if type(n).__name__ == "ParamDecl"),
                        key=lambda n: n._tx_position)
        for d in pdecls:
            try:
                default = self._constant(d.default, f"the default of parameter '{d.name}'")
            except _Invalid:
                continue
            old = self._params.get(d.name)
            if old is None:
                self._params[d.name] = Param(d.name, default, self.src.node_loc(d))
            elif old.default != default:
                self.sink.error(self.src.node_loc(d), "param-redeclared",
                                f"parameter '{d.name}' declared again with another default "
                                f"({default!r}, first {old.default!r} at {old.loc})")
        for name, d in self._const_decls.items():
            try:
                self._const(name, d)
            except _Invalid:
                self._bad.add(name)  # reported once, not again at every use
        for d in again:
            try:
                b = self._constant(d.value, f"constant '{d.name}'")
            except _Invalid:
                continue
            a = self._consts.get(d.name)
            if a is not None and a != b:
                self.sink.error(self.src.node_loc(d), "const-redeclared",
                                f"constant '{d.name}' declared again with another value "
                                f"({b!r}, first {a!r} at "
                                f"{self.src.node_loc(self._const_decls[d.name])})")

    def _const(self, name: str, at: Any) -> float:
        if name in self._consts:
            return self._consts[name]
        if name in self._bad:
            raise _Invalid
        decl = self._const_decls.get(name)
        if decl is None:
            self.sink.error(self.src.node_loc(at), "unknown-constant",
                            f"unknown constant '<{name}>'",
                            did_you_mean(name, self._const_decls))
            raise _Invalid
        if name in self._busy:
            self.sink.error(self.src.node_loc(at), "const-cycle",
                            f"constant '{name}' is defined in terms of itself")
            raise _Invalid
        self._busy.add(name)
        try:
            value = self._constant(decl.value, f"constant '{name}'")
        finally:
            self._busy.discard(name)
        self._consts[name] = value
        return value

    def _constant(self, node: Any, what: str) -> float:
        v = self._eval(node)
        if isinstance(v, expr.Expr):
            self.sink.error(self.src.node_loc(node), "not-constant",
                            f"{what} must be a number, not an expression of parameters")
            raise _Invalid
        return self._finite(v, node)

    # -- evaluation ----------------------------------------------------------
    def value(self, node: Any) -> Value | None:
        """The model value of an `Expr` node, or None (error reported)."""
        try:
            v = self._eval(node)
            if isinstance(v, expr.Expr):
                self._shallow(v, node)
                self._finite(float(expr.evaluate(v, self.defaults())), node)
            else:
                self._finite(v, node)
        except _Invalid:
            return None
        except KeyError:  # a parameter whose declaration was reported as wrong
            return None
        except (ZeroDivisionError, OverflowError, ValueError):
            self.sink.error(self.src.node_loc(node), "bad-value",
                            "the value cannot be computed with the parameters' defaults")
            return None
        return v

    def _shallow(self, v: expr.Expr, node: Any) -> None:
        if expr.depth(v) > MAX_DEPTH:
            self.sink.error(self.src.node_loc(node), "too-deep",
                            f"the value nests operations more than {MAX_DEPTH} deep")
            raise _Invalid

    def _finite(self, v: float, node: Any, skip: int = 0) -> float:
        """`v`, or an error at `node` (`skip` characters into it) when it is not finite."""
        if not math.isfinite(v):
            at = self.src.loc(int(getattr(node, "_tx_position", 0)) + skip)
            self.sink.error(at, "not-finite",
                            f"the value is not a finite number ({v!r})")
            raise _Invalid
        return v

    def _eval(self, node: Any) -> Value:
        kind = type(node).__name__
        if kind == "Expr":  # one flat sum, however many terms
            if node.num:  # the grammar's fast path: a plain signed number
                # located like the general rule's Number: after the sign
                return self._finite(float(node.num), node, skip=node.num[0] in "+-")
            terms = [self._eval(node.terms[0])]
            for op, term in zip(node.ops, node.terms[1:], strict=True):
                t = self._eval(term)
                terms.append(t if op == "+" else expr.neg(t))
            return expr.add_all(terms)
        if kind == "Term":  # a flat product between divisions
            run = [self._eval(node.first)]
            for tail in node.rest:
                f = self._eval(tail.factor)
                if tail.op == "/":
                    if not isinstance(f, expr.Expr) and f == 0.0:
                        self.sink.error(self.src.node_loc(tail.factor), "division-by-zero",
                                        "division by zero")
                        raise _Invalid
                    run = [expr.div(expr.mul_all(run), f)]
                else:
                    run.append(f)
            return expr.mul_all(run)
        if kind in ("Factor", "Bare"):
            v = self._eval(node.atom)
            return expr.neg(v) if getattr(node, "sign", "") == "-" else v
        if kind == "Number":
            return self._finite(float(node.text), node)
        if kind == "Pi":
            return math.pi
        if kind == "Func":
            a = self._eval(node.arg)
            return expr.sin(a) if node.fn == "sin" else expr.cos(a)
        if kind == "ConstDecl":
            return self._const(node.name, node)
        if kind == "ConstRef":
            return self._const(node.name, node)
        if kind == "ParamRef" and node.name not in self._params:
            self.sink.error(self.src.node_loc(node), "unknown-parameter",
                            f"unknown parameter '{node.name}': declare it once "
                            f"with a default, as {node.name}[1.0]",
                            did_you_mean(node.name, self._params))
            raise _Invalid
        if kind in ("ParamDecl", "ParamRef"):
            # a declaration not (yet) registered is still a parameter: inside a default
            # or a constant that makes a "not a number" error, elsewhere it was reported
            return expr.param(node.name)
        if kind == "Paren":
            return self._eval(node.expr)
        raise AssertionError(f"unknown value node {kind}")

"""Straight-line code from a function: which nodes become named temporaries, in which order.

Language-neutral: a backend gives a `Syntax` (how to spell literals, inputs,
calls, temporaries and stores) and gets statements grouped into sections named
after the link and algorithm step that made them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Protocol

from kindsl.ir.function import Function
from kindsl.ir.graph import FUNCS, Graph, Sym

MAX_INLINE_DEPTH = 6
_PREC = {"add": 1, "sub": 1, "mul": 2, "div": 2, "neg": 3}
_SYMBOL = {"add": "+", "sub": "-", "mul": "*", "div": "/"}


class Syntax(Protocol):
    def literal(self, c: float) -> str: ...
    def input(self, array: str, index: int) -> str: ...
    def call(self, func: str, arg: str) -> str: ...


@dataclass(frozen=True)
class Statement:
    kind: str  # "temp" or "store"
    target: str  # temporary's name, or (output name, flat index) spelled by the backend
    index: int  # flat output index for stores
    expr: str


@dataclass(frozen=True)
class Section:
    link: str
    step: str
    statements: tuple[Statement, ...]

    @property
    def title(self) -> str:
        if self.link and self.step:
            return f"{self.step}, link {self.link}"
        return self.step or self.link or "outputs"


_KEYWORD_TEXT = """
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class compl concept const consteval constexpr constinit const_cast continue co_await
co_return co_yield decltype default delete do double dynamic_cast else enum explicit export
extern false float for friend goto if inline int long mutable namespace new noexcept not not_eq
nullptr operator or or_eq private protected public register reinterpret_cast requires restrict
return short signed sizeof static static_assert static_cast struct switch template this
thread_local throw true try typedef typeid typename union unsigned using virtual void volatile
wchar_t while xor xor_eq _Bool _Complex _Imaginary _Alignas _Alignof _Atomic _Generic _Noreturn
_Static_assert _Thread_local main errno assert NULL EOF sin cos sqrt sinf cosf sqrtf fabs std
Eigen Scalar Matrix Vector
"""
KEYWORDS = frozenset(_KEYWORD_TEXT.split())


def sanitize(name: str) -> str:
    """A C and C++ identifier from a model name: illegal characters to '_', keywords suffixed."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name)
    s = re.sub(r"__+", "_", s)
    if not s or s[0].isdigit():
        s = "n" + s
    if s[0] == "_":
        s = "u" + s
    if s in KEYWORDS:
        s += "_"
    return s


def _uses(g: Graph, order: list[int], fn: Function) -> dict[int, int]:
    uses = dict.fromkeys(order, 0)
    for i in order:
        for a in g.args[i]:
            uses[a] += 1
    for o in fn.outputs:
        for v in o.values:
            if isinstance(v, Sym):
                uses[v.i] += 1
    return uses


def schedule(fn: Function, syn: Syntax, reserved: frozenset[str] = frozenset()) -> list[Section]:
    """Statements that compute every output of fn, in sections by provenance."""
    g = fn.graph
    order = g.reachable(fn.roots())
    uses = _uses(g, order, fn)
    text: dict[int, str] = {}  # spelled expression (inlined) or temporary name
    prec: dict[int, int] = {}
    depth: dict[int, int] = {}
    names: set[str] = set(reserved)
    counter = 0
    items: list[tuple[float, tuple[str, str], Statement]] = []

    stores: dict[int, list[tuple[str, int]]] = {}
    const_stores: list[tuple[str, int, float | Sym]] = []
    for o in fn.outputs:
        for k, v in enumerate(o.values):
            if isinstance(v, Sym) and g.op[v.i] not in ("in", "const"):
                stores.setdefault(v.i, []).append((o.name, k))
            else:
                const_stores.append((o.name, k, v))

    def fresh(base: str) -> str:
        nonlocal counter
        if base:
            base = sanitize(base)
            name, k = base, 2
            while name in names:
                name, k = f"{base}_{k}", k + 1
        else:
            while True:
                counter += 1
                name = f"t{counter}"
                if name not in names:
                    break
        names.add(name)
        return name

    def operand(a: int, min_prec: int) -> str:
        return f"({text[a]})" if prec[a] < min_prec else text[a]

    for i in order:
        op = g.op[i]
        if op == "const":
            c = float(g.payload[i])
            text[i] = syn.literal(c)
            prec[i] = 2 if c < 0 else 9  # a negative literal behaves like a product
            depth[i] = 0
            continue
        if op == "in":
            text[i] = syn.input(*g.payload[i])
            prec[i], depth[i] = 9, 0
            continue
        a = g.args[i]
        if op == "add" and g.op[a[0]] == "const":
            a = (a[1], a[0])  # x + 0.5 reads better than 0.5 + x
        if op in _SYMBOL:
            p = _PREC[op]
            left = operand(a[0], p)
            # right operand of - and / (and of + and *, to keep the graph's order) needs
            # parentheses at the same level
            right = operand(a[1], p + 1)
            if op in ("add", "mul") and prec[a[1]] == p and g.op[a[1]] == op:
                right = f"({text[a[1]]})"
            sym = _SYMBOL[op]
            expr = f"{left} {sym} {right}" if p == 1 else f"{left}{sym}{right}"
        elif op == "neg":
            p = 3
            expr = "-" + operand(a[0], 4)
        elif op in FUNCS:
            p = 9
            expr = syn.call(op, text[a[0]])
        else:
            raise ValueError(f"unknown node op {op!r}")
        d = 1 + max((depth[x] for x in a), default=0)
        is_store = i in stores
        make_temp = (uses[i] > 1 and not (is_store and uses[i] == len(stores[i]) == 1)) \
            or op in FUNCS or i in g.labels or d > MAX_INLINE_DEPTH
        if is_store and uses[i] == len(stores[i]) == 1:
            make_temp = False
        tag = g.tag[i]
        if make_temp:
            name = fresh(g.labels.get(i, ""))
            items.append((i, tag, Statement("temp", name, -1, expr)))
            text[i], prec[i], depth[i] = name, 9, 0
        else:
            text[i], prec[i], depth[i] = expr, p, d
        for out, k in stores.get(i, []):
            items.append((i + 0.5, tag, Statement("store", out, k, text[i])))
    for out, k, v in const_stores:
        spelled = text[v.i] if isinstance(v, Sym) else syn.literal(float(v))
        items.append((len(g) + 1.0, ("", "outputs"), Statement("store", out, k, spelled)))
    items.sort(key=lambda t: t[0])
    sections: list[Section] = []
    cur: list[Statement] = []
    cur_tag: tuple[str, str] | None = None
    for _, tag, st in items:
        if tag != cur_tag and cur:
            assert cur_tag is not None
            sections.append(Section(cur_tag[0], cur_tag[1], tuple(cur)))
            cur = []
        cur_tag = tag
        cur.append(st)
    if cur:
        assert cur_tag is not None
        sections.append(Section(cur_tag[0], cur_tag[1], tuple(cur)))
    return sections

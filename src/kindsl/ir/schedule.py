"""Straight-line code from a function: which nodes become named temporaries, in which order.

Language-neutral: a backend gives a `Syntax` (how to spell literals, inputs,
calls, temporaries and stores) and gets statements grouped into sections named
after the link and algorithm step that made them.
"""

from __future__ import annotations

import heapq
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol, cast

from kindsl.ir.function import Function
from kindsl.ir.graph import FUNCS, Graph, Sym
from kindsl.ir.names import sanitize
from kindsl.ir.pairs import Pair

MAX_INLINE_DEPTH = 6
_PREC = {"add": 1, "sub": 1, "mul": 2, "div": 2, "neg": 3}
SYMBOLS = {"add": "+", "sub": "-", "mul": "*", "div": "/"}


class Syntax(Protocol):
    def literal(self, c: float) -> str: ...
    def input(self, array: str, index: int) -> str: ...
    def call(self, func: str, arg: str) -> str: ...


class PairSyntax(Syntax, Protocol):
    """A syntax that also spells two-lane values (for schedule's pairs)."""

    def pack(self, a: str, b: str) -> str: ...
    def lane(self, name: str, k: int) -> str: ...
    def pair_op(self, op: str, a: str, b: str | None) -> str: ...


@dataclass(frozen=True)
class Statement:
    kind: str  # "temp", "pair" (a two-lane temporary) or "store"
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


def _is_zero(g: Graph, v: float | Sym | None) -> bool:
    if isinstance(v, Sym):
        return g.op[v.i] == "const" and float(g.payload[v.i]) == 0.0
    return v is not None and float(v) == 0.0


def zero_entries(fn: Function, name: str) -> int:
    """How many of an output's values are the constant 0."""
    return sum(_is_zero(fn.graph, v) for v in fn.output(name).values)


def schedule(fn: Function, syn: Syntax, reserved: frozenset[str] = frozenset(),
             pairs: Mapping[int, Pair] | None = None,
             zeroed: frozenset[str] = frozenset()) -> list[Section]:
    """Statements that compute every output of fn, in sections by provenance.

    zeroed: outputs the caller fills with zeros first; their constant zeros get no store.

    pairs (kindsl.ir.pairs): lane-0 node -> its Pair (lane-1 node, operands); each
    pair becomes one "pair" statement of a two-lane temporary (syn.pack builds one
    from two scalars, syn.lane reads one back), in an order where both lanes'
    arguments come first."""
    g = fn.graph
    order = g.reachable(fn.roots())
    angles = _offset_angles(g, order, fn)
    # an offset angle stays a scalar expression, for kindsl_sincos's argument list
    pairs = {u: p for u, p in (pairs or {}).items() if u not in angles and p.partner not in angles}
    psyn = cast(PairSyntax, syn)  # only used when there are pairs
    units = _unit_order(g, order, pairs) if pairs else order
    lane = {p.partner: 1 for p in pairs.values()} | dict.fromkeys(pairs, 0)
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
            if v is None:  # computed elsewhere (Function.looped)
                continue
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

    def scalar(i: int, n: int) -> None:
        op = g.op[i]
        if op == "const":
            c = float(g.payload[i])
            text[i] = syn.literal(c)
            prec[i] = 2 if c < 0 else 9  # a negative literal behaves like a product
            depth[i] = 0
            return
        if op == "in":
            text[i] = syn.input(*g.payload[i])
            prec[i], depth[i] = 9, 0
            return
        a = g.args[i]
        if op == "add" and g.op[a[0]] == "const":
            a = (a[1], a[0])  # x + 0.5 reads better than 0.5 + x
        if op in SYMBOLS:
            p = _PREC[op]
            left = operand(a[0], p)
            # right operand of - and / (and of + and *, to keep the graph's order) needs
            # parentheses at the same level
            right = operand(a[1], p + 1)
            if op in ("add", "mul") and prec[a[1]] == p and g.op[a[1]] == op:
                right = f"({text[a[1]]})"
            sym = SYMBOLS[op]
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
        make_temp = (uses[i] > 1 and not (is_store and uses[i] == len(stores[i]) == 1)
                     and i not in angles) \
            or op in FUNCS or i in g.labels or d > MAX_INLINE_DEPTH
        if is_store and uses[i] == len(stores[i]) == 1:
            make_temp = False
        tag = g.tag[i]
        if make_temp:
            name = fresh(g.labels.get(i, ""))
            items.append((n, tag, Statement("temp", name, -1, expr)))
            text[i], prec[i], depth[i] = name, 9, 0
        else:
            text[i], prec[i], depth[i] = expr, p, d
        for out, k in stores.get(i, []):
            items.append((n + 0.5, tag, Statement("store", out, k, text[i])))

    def vector(a: int, b: int) -> str:
        """Two arguments as one two-lane operand."""
        if a in pair_text and pairs[a].partner == b:
            packed_used.add(pair_text[a])
            return pair_text[a]
        return psyn.pack(text[a], text[b])

    def pair_expr(u: int, pair: Pair) -> str:
        ops = [vector(a, b) for a, b in pair.operands]
        if g.op[u] == "neg":
            return psyn.pair_op("neg", ops[0], None)
        if pair.flip:  # lane 1 is the other of + and -
            signs = psyn.pack(syn.literal(1.0), syn.literal(-1.0))
            ops[1] = psyn.pair_op("mul", ops[1], signs)
        return psyn.pair_op(g.op[u], ops[0], ops[1])

    pair_text: dict[int, str] = {}  # lane-0 node -> the pair temporary's name
    packed_used: set[str] = set()  # pair temporaries read as pairs
    packed_only: set[str] = set()  # pairs of sin/cos/sqrt: read as pairs or not at all
    for n, i in enumerate(units):
        if i in pairs:
            v = pairs[i].partner
            if g.op[i] in FUNCS:  # computed lane by lane, then packed
                for x in (i, v):
                    scalar(x, n)
                expr = psyn.pack(text[i], text[v])
            else:
                expr = pair_expr(i, pairs[i])
            label = g.labels.get(i, "")
            name = fresh(f"p_{label}" if label else "")
            items.append((n, (f"{g.tag[i][0]} | {g.tag[v][0]}", g.tag[i][1]),
                          Statement("pair", name, -1, expr)))
            pair_text[i] = name
            if g.op[i] in FUNCS:
                packed_only.add(name)
            for x in (i, v):
                if g.op[x] in FUNCS:  # its scalar temporary and stores are made
                    continue
                text[x], prec[x], depth[x] = psyn.lane(name, lane[x]), 9, 0
                for out, k in stores.get(x, []):
                    items.append((n + 0.5, g.tag[x], Statement("store", out, k, text[x])))
            continue
        scalar(i, n)
    for out, k, v in const_stores:
        if out in zeroed and _is_zero(g, v):
            continue
        spelled = text[v.i] if isinstance(v, Sym) else syn.literal(float(v))
        items.append((len(g) + 1.0, ("", "outputs"), Statement("store", out, k, spelled)))
    unused = packed_only - packed_used  # their lanes are read as the scalars they are
    items = [it for it in items if it[2].kind != "pair" or it[2].target not in unused]
    return _sections(items)


def _offset_angles(g: Graph, order: list[int], fn: Function) -> set[int]:
    """Input + constant nodes read only by sin and cos (a joint angle and its offset):
    spelled inside each call, sin(q[3] + 0.5), not as a temporary, so that the backends'
    kindsl_sincos takes them as its angles."""
    out = {i for i in order if g.op[i] in ("add", "sub")
           and sorted(g.op[a] for a in g.args[i]) == ["const", "in"]}
    for i in order:
        if g.op[i] not in ("sin", "cos"):
            out.difference_update(g.args[i])
    for o in fn.outputs:
        out.difference_update(v.i for v in o.values if isinstance(v, Sym))
    return out


def _unit_order(g: Graph, order: list[int], pairs: dict[int, Pair]) -> list[int]:
    """Nodes (a pair as its lane-0 node) in an order where every argument of both lanes
    comes first, as near the graph's order as that allows. A pair whose lanes depend on
    each other (through other pairs) is split first, into its scalar nodes."""
    while True:
        head = {u: u for u in pairs} | {p.partner: u for u, p in pairs.items()}
        unit_of = {i: head.get(i, i) for i in order}
        users: dict[int, set[int]] = {}
        deps: dict[int, set[int]] = {}
        for i in order:
            ui = unit_of[i]
            for a in g.args[i]:
                ua = unit_of[a]
                users.setdefault(ua, set()).add(ui)  # ua == ui: a lane needs the other
                deps.setdefault(ui, set()).add(ua)
        cyclic = _cyclic(list(dict.fromkeys(unit_of.values())), users)
        split = [u for u in cyclic if u in pairs]
        if not split:
            break
        for u in split:
            del pairs[u]
    key = {u: max(u, pairs[u].partner) if u in pairs else u for u in set(unit_of.values())}
    waiting = {u: len(deps.get(u, ())) for u in key}
    ready = [(key[u], u) for u, n in waiting.items() if n == 0]
    heapq.heapify(ready)
    out: list[int] = []
    while ready:
        _, u = heapq.heappop(ready)
        out.append(u)
        for w in users.get(u, ()):
            waiting[w] -= 1
            if waiting[w] == 0:
                heapq.heappush(ready, (key[w], w))
    assert len(out) == len(key), "unit graph has a cycle"
    return out


def _cyclic(nodes: list[int], succ: dict[int, set[int]]) -> set[int]:
    """The nodes on a cycle (in a strongly connected component of two or more, or with a
    loop): Tarjan's algorithm, without recursion."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    out: set[int] = set()
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(succ.get(root, ())))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(succ.get(nxt, ()))))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    x = stack.pop()
                    on_stack.discard(x)
                    comp.append(x)
                    if x == node:
                        break
                if len(comp) > 1 or node in succ.get(node, ()):
                    out.update(comp)
    return out


def _sections(items: list[tuple[float, tuple[str, str], Statement]]) -> list[Section]:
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

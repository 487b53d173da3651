"""Straight-line code from a function: which nodes become named temporaries, in which order.

Language-neutral: a backend gives a `Syntax` (how to spell literals, inputs,
calls, temporaries and stores) and gets statements grouped into sections named
after the link and algorithm step that made them.
"""

from __future__ import annotations

import heapq
import re
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Protocol, cast

from kindsl.ir.constants import ConstantTable
from kindsl.ir.function import Function
from kindsl.ir.graph import FUNCS, Graph, Sym
from kindsl.ir.names import identifier
from kindsl.ir.origins import Origin, origin_of
from kindsl.ir.pairs import Pair
from kindsl.scc import strongly_connected

MAX_INLINE_DEPTH = 6
_PART_STEPS = 32  # how far part_name looks for a named reader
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
    # "temp", "trig" (a temporary: sin or cos of an angle), "pair" (a two-lane
    # temporary) or "store"
    kind: str
    target: str  # temporary's name, or (output name, flat index) spelled by the backend
    index: int  # flat output index for stores
    expr: str
    func: str = ""  # trig: "sin" or "cos"
    angle: str = ""  # trig: the spelled angle (expr is func of it, syn.call's spelling)

    @property
    def temporary(self) -> bool:
        """A named scalar temporary (temp or trig)."""
        return self.kind in ("temp", "trig")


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
             zeroed: frozenset[str] = frozenset(),
             constants: ConstantTable | None = None) -> list[Section]:
    """Statements that compute every output of fn, in sections by provenance.

    zeroed: outputs the caller fills with zeros first; their constant zeros get no store.

    constants: the file's named constants (kindsl.ir.constants), which spells each
    constant of a model origin by its name; without, every constant is a literal.

    pairs (kindsl.ir.pairs): lane-0 node -> its Pair (lane-1 node, operands); each
    pair becomes one "pair" statement of a two-lane temporary (syn.pack builds one
    from two scalars, syn.lane reads one back), in an order where both lanes'
    arguments come first.

    The sin or cos of an angle (an input, or an input plus a constant: a joint's
    position and its offset) is a "trig" statement that names the function and the
    angle, so that a backend can compute every angle's sin and cos at once."""
    return _Scheduler(fn, syn, reserved, pairs or {}, zeroed, constants).run()


class _Scheduler:
    """One function's scheduling: the spelled text of every node so far, the names
    taken, and the statements made, each with its sort key and section tag."""

    def __init__(self, fn: Function, syn: Syntax, reserved: frozenset[str],
                 pairs: Mapping[int, Pair], zeroed: frozenset[str],
                 constants: ConstantTable | None) -> None:
        self.fn, self.g, self.syn, self.zeroed = fn, fn.graph, syn, zeroed
        self.constants = constants
        self.order = self.g.reachable(fn.roots())
        self.angles = _offset_angles(self.g, self.order, fn)
        # an offset angle stays a scalar expression, for kindsl_sincos's argument list
        self.pairs = {u: p for u, p in pairs.items()
                      if u not in self.angles and p.partner not in self.angles}
        self.psyn = cast(PairSyntax, syn)  # only used when there are pairs
        self.tags = _pair_tags(self.g, self.pairs)
        self.lane = {p.partner: 1 for p in self.pairs.values()} | dict.fromkeys(self.pairs, 0)
        self.uses = _uses(self.g, self.order, fn)
        self.text: dict[int, str] = {}  # spelled expression (inlined) or temporary name
        self.prec: dict[int, int] = {}
        self.depth: dict[int, int] = {}
        self.names: set[str] = set(reserved)
        self.counter = 0
        self.anon: dict[str, int] = {}  # anonymous temporary (tN) -> its node
        self.items: list[tuple[float, tuple[str, str], Statement]] = []
        self.pair_text: dict[int, str] = {}  # lane-0 node -> the pair temporary's name
        self.packed_used: set[str] = set()  # pair temporaries read as pairs
        self.packed_only: set[str] = set()  # pairs of sin/cos/sqrt: read as pairs or not
        self._users: dict[int, list[int]] | None = None  # see users
        self.stores: dict[int, list[tuple[str, int]]] = {}
        self.const_stores: list[tuple[str, int, float | Sym]] = []
        for o in fn.outputs:
            for k, v in enumerate(o.values):
                if v is None:  # computed elsewhere (Function.looped)
                    continue
                if isinstance(v, Sym) and self.g.op[v.i] not in ("in", "const"):
                    self.stores.setdefault(v.i, []).append((o.name, k))
                else:
                    self.const_stores.append((o.name, k, v))

    def run(self) -> list[Section]:
        g = self.g
        units = _unit_order(g, self.order, self.pairs) if self.pairs else self.order
        for n, i in enumerate(units):
            if i in self.pairs:
                self.pair(i, n)
            else:
                self.scalar(i, n)
        for out, k, v in self.const_stores:
            if out in self.zeroed and _is_zero(g, v):
                continue
            spelled = self.text[v.i] if isinstance(v, Sym) \
                else self.constant(float(v), origin_of(v))
            st = Statement("store", out, k, spelled)
            self.items.append((len(g) + 1.0, ("", "outputs"), st))
        unused = self.packed_only - self.packed_used  # their lanes are read as the scalars
        sections = _sections([it for it in self.items
                              if it[2].kind != "pair" or it[2].target not in unused])
        return self.name_crossing(sections)

    def name_crossing(self, sections: list[Section]) -> list[Section]:
        """Name every anonymous temporary that a section other than its own reads: short
        names stay where a reader sees their use."""
        rename: dict[str, str] = {}
        pairs = set(self.pair_text.values())
        for name in sorted(_crossing(sections, self.anon), key=self.anon.__getitem__):
            rename[name] = self.fresh(self.crossing_name(self.anon[name], name, name in pairs))
        if not rename:
            return sections
        def sub(text: str) -> str:
            return _TEMP.sub(lambda m: rename.get(m.group(), m.group()), text)
        return [replace(sec, statements=tuple(
                    replace(st, target=sub(st.target), expr=sub(st.expr))
                    for st in sec.statements)) for sec in sections]

    def crossing_name(self, i: int, name: str, pair: bool) -> str:
        """The name of node i's temporary (pair: a two-lane one) that other sections read:
        the graph's hint, else what it is part of (part_name), else its step's initials,
        its link and its number."""
        hint = self.g.hints.get(i, "") or self.part_name(i)
        if hint:
            return f"p_{hint}" if pair else hint
        link, step = self.g.tag[i]
        words = [w[0] for w in re.findall(r"[A-Za-z]+", step)]
        return "_".join(x for x in ("p" if pair else "", "".join(words), link, name) if x)

    def part_name(self, i: int) -> str:
        """A name for node i after the output it is (`<output>_<index>`), else after
        what it is part of, a term of a sum or a factor of a product that no quantity of
        its own names: `<name>_part` after the nearest value that reads it (the fewest
        steps away, then the first made) and has a name (label or hint), else
        `<output>_<index>_part` after the nearest output stored from it; '' where none
        is within _PART_STEPS."""
        if self.stores.get(i):
            return "{}_{}".format(*self.stores[i][0])
        users = self.users()
        level, seen = [i], {i}
        for _ in range(_PART_STEPS):
            level = sorted({u for x in level for u in users.get(x, ()) if u not in seen})
            seen.update(level)
            for u in level:
                name = self.g.labels.get(u) or self.g.hints.get(u)
                if name:
                    return f"{name}_part"
            stored = [st for u in level for st in self.stores.get(u, ())]
            if stored:
                return f"{stored[0][0]}_{stored[0][1]}_part"
        return ""

    def users(self) -> dict[int, list[int]]:
        """Each node's readers among the function's nodes, made at the first call."""
        if self._users is None:
            self._users = {}
            for u in self.order:
                for a in self.g.args[u]:
                    self._users.setdefault(a, []).append(u)
        return self._users

    def tag_of(self, i: int) -> tuple[str, str]:
        """Node i's section: its (link, step), or its pair of links' in a paired step."""
        return self.tags.get(self.g.tag[i], self.g.tag[i])

    def fresh(self, base: str) -> str:
        if base:
            base = identifier(base)
            name, k = base, 2
            while name in self.names:
                name, k = f"{base}_{k}", k + 1
        else:
            while True:
                self.counter += 1
                name = f"t{self.counter}"
                if name not in self.names:
                    break
        self.names.add(name)
        return name

    def constant(self, c: float, origin: Origin | None) -> str:
        """A constant's text: its name in the file's table, else a literal."""
        named = None if self.constants is None else self.constants.spell(c, origin)
        return self.syn.literal(c) if named is None else named

    def operand(self, a: int, min_prec: int) -> str:
        return f"({self.text[a]})" if self.prec[a] < min_prec else self.text[a]

    def spell(self, i: int) -> tuple[str, int]:
        """Node i's expression over its arguments' text, and its precedence."""
        g, op = self.g, self.g.op[i]
        a = g.args[i]
        if op == "add" and g.op[a[0]] == "const":
            a = (a[1], a[0])  # x + 0.5 reads better than 0.5 + x
        if op in SYMBOLS:
            p = _PREC[op]
            left = self.operand(a[0], p)
            # right operand of - and / (and of + and *, to keep the graph's order) needs
            # parentheses at the same level
            right = self.operand(a[1], p + 1)
            if op in ("add", "mul") and self.prec[a[1]] == p and g.op[a[1]] == op:
                right = f"({self.text[a[1]]})"
            sym = SYMBOLS[op]
            return f"{left} {sym} {right}", p
        if op == "neg":
            return "-" + self.operand(a[0], 4), 3
        if op in FUNCS:
            return self.syn.call(op, self.text[a[0]]), 9
        raise ValueError(f"unknown node op {op!r}")

    def angle(self, i: int) -> str:
        """The spelled angle when node i is the sin or cos of an input or of an offset
        angle spelled in place, input first (q[3] + 0.5); else ''."""
        g = self.g
        if g.op[i] not in ("sin", "cos"):
            return ""
        x = g.args[i][0]
        if g.op[x] == "in":
            return self.text[x]
        offset = x in self.angles and x not in g.labels \
            and (g.op[x] == "add" or g.op[g.args[x][0]] == "in")
        return self.text[x] if offset else ""

    def leaf(self, i: int) -> bool:
        """Spell a constant or an input in place; whether node i was one."""
        op = self.g.op[i]
        if op == "const":
            c = float(self.g.payload[i])
            self.text[i] = self.constant(c, self.g.origins.get(i))
            self.prec[i] = 2 if c < 0 else 9  # a negative literal behaves like a product
        elif op == "in":
            self.text[i] = self.syn.input(*self.g.payload[i])
            self.prec[i] = 9
        else:
            return False
        self.depth[i] = 0
        return True

    def scalar(self, i: int, n: int) -> None:
        if self.leaf(i):
            return
        g = self.g
        expr, p = self.spell(i)
        d = 1 + max((self.depth[x] for x in g.args[i]), default=0)
        stores = self.stores.get(i, [])
        only_stored = self.uses[i] == len(stores) == 1
        make_temp = (self.uses[i] > 1 and not only_stored and i not in self.angles) \
            or g.op[i] in FUNCS or i in g.labels or d > MAX_INLINE_DEPTH
        if stores and only_stored:
            make_temp = False
        tag = self.tag_of(i)
        if make_temp:
            name = self.fresh(g.labels.get(i, ""))
            if i not in g.labels:
                self.anon[name] = i
            angle = self.angle(i)
            st = Statement("trig", name, -1, expr, g.op[i], angle) if angle \
                else Statement("temp", name, -1, expr)
            self.items.append((n, tag, st))
            self.text[i], self.prec[i], self.depth[i] = name, 9, 0
        else:
            self.text[i], self.prec[i], self.depth[i] = expr, p, d
        for out, k in stores:
            self.items.append((n + 0.5, tag, Statement("store", out, k, self.text[i])))

    def vector(self, a: int, b: int) -> str:
        """Two arguments as one two-lane operand."""
        if a in self.pair_text and self.pairs[a].partner == b:
            self.packed_used.add(self.pair_text[a])
            return self.pair_text[a]
        return self.psyn.pack(self.text[a], self.text[b])

    def pair_expr(self, u: int, pair: Pair) -> str:
        ops = [self.vector(a, b) for a, b in pair.operands]
        if self.g.op[u] == "neg":
            return self.psyn.pair_op("neg", ops[0], None)
        if pair.flip:  # lane 1 is the other of + and -
            signs = self.psyn.pack(self.syn.literal(1.0), self.syn.literal(-1.0))
            ops[1] = self.psyn.pair_op("mul", ops[1], signs)
        return self.psyn.pair_op(self.g.op[u], ops[0], ops[1])

    def pair(self, i: int, n: int) -> None:
        """The pair statement of lane-0 node i and its partner; the lanes' stores."""
        g = self.g
        v = self.pairs[i].partner
        if g.op[i] in FUNCS:  # computed lane by lane, then packed
            for x in (i, v):
                self.scalar(x, n)
            expr = self.psyn.pack(self.text[i], self.text[v])
        else:
            expr = self.pair_expr(i, self.pairs[i])
        label = g.labels.get(i, "")
        name = self.fresh(f"p_{label}" if label else "")
        if not label:
            self.anon[name] = i
        self.items.append((n, self.tag_of(i), Statement("pair", name, -1, expr)))
        self.pair_text[i] = name
        if g.op[i] in FUNCS:
            self.packed_only.add(name)
        for x in (i, v):
            if g.op[x] in FUNCS:  # its scalar temporary and stores are made
                continue
            self.text[x], self.prec[x], self.depth[x] = self.psyn.lane(name, self.lane[x]), 9, 0
            for out, k in self.stores.get(x, []):
                self.items.append((n + 0.5, self.tag_of(x),
                                   Statement("store", out, k, self.text[x])))


def _pair_tags(g: Graph, pairs: Mapping[int, Pair]) -> dict[tuple[str, str], tuple[str, str]]:
    """(link, step) -> ("link | mirror", step) for both links of each paired step: one
    section holds both limbs' lines, the pairs' and the rest."""
    out: dict[tuple[str, str], tuple[str, str]] = {}
    for u, p in pairs.items():
        a, b = g.tag[u], g.tag[p.partner]
        if a not in out and a[1] == b[1]:
            out[a] = out[b] = (f"{a[0]} | {b[0]}", a[1])
    return out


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
    """The nodes on a cycle: in a strongly connected component of two or more, or with
    a loop."""
    return {x for comp in strongly_connected(nodes, succ)
            if len(comp) > 1 or comp[0] in succ.get(comp[0], ()) for x in comp}


_TEMP = re.compile(r"\bt\d+\b")
_WORD = re.compile(r"\b[A-Za-z_]\w*\b")


def _crossing(sections: list[Section], anon: Mapping[str, int]) -> set[str]:
    """The anonymous temporaries read in a section other than the one that defines them."""
    home = {st.target: k for k, sec in enumerate(sections) for st in sec.statements
            if st.kind != "store" and st.target in anon}
    return {name for k, sec in enumerate(sections) for st in sec.statements
            for name in _TEMP.findall(st.expr) if home.get(name, k) != k}


def _sections(items: list[tuple[float, tuple[str, str], Statement]]) -> list[Section]:
    """Statements in sections: each joins the last section of its tag when what it reads
    is defined by then (so that one step of one link reads as one block), else opens one."""
    items.sort(key=lambda t: t[0])
    blocks: list[tuple[tuple[str, str], list[Statement]]] = []
    last: dict[tuple[str, str], int] = {}  # tag -> its last block
    home: dict[str, int] = {}  # temporary -> the block that defines it
    for _, tag, st in items:
        k = last.get(tag)
        if k is not None and k != len(blocks) - 1 and any(
                home.get(w, -1) > k for w in _WORD.findall(st.expr)):
            k = None
        if k is None:
            blocks.append((tag, []))
            k = last[tag] = len(blocks) - 1
        blocks[k][1].append(st)
        if st.kind != "store":
            home[st.target] = k
    return [Section(tag[0], tag[1], tuple(sts)) for tag, sts in blocks]

"""Mirrored limbs computed two at a time: pairs of like nodes for SSE2's packed doubles.

A quadruped's legs and a humanoid's arms are subtrees of the same shape, so the
dynamics code of one is, node for node, the code of the other with other
constants. Given such links, matched by name (kindsl.model.mirror.link_pairs: the
model's business, handed over as plain data), `pair_nodes` matches the nodes each
link's code made (same operation, arguments that are
themselves pairs, the same node, constants or inputs), so that the scheduler
can spell both as one two-lane operation: half the instructions, the same bits.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

from kindsl.ir.function import Function
from kindsl.ir.graph import FUNCS

ARITH = ("add", "sub", "mul", "div", "neg")
_WINDOW = 8  # how far ahead in the other link's nodes a partner is looked for


class Pair(NamedTuple):
    """Lane 1 of a pair (lane 0 is the key of pair_nodes's map) and how to compute both."""

    partner: int
    operands: tuple[tuple[int, int], ...]  # (lane 0's argument, lane 1's), per operand
    flip: bool = False  # lane 1 is the other of + and -: its second operand times -1


def pair_nodes(fn: Function, links: Mapping[str, str]) -> dict[int, Pair]:
    """Lane-0 node -> its Pair: like nodes of mirrored links, two at a time.

    Only arithmetic and sin/cos/sqrt nodes of paired links pair, in the same step
    of the algorithm; a pair is taken when its arguments cost no more than they
    save (at most one operand of two that is neither a pair, one node, two
    constants nor two inputs). A sum in one limb may be a difference in its mirror
    (a constant of the other sign, folded): the pair then multiplies lane 1's
    second operand by -1, which is exact."""
    g = fn.graph
    pairable = [i for i in g.reachable(fn.roots()) if g.op[i] in ARITH or g.op[i] in FUNCS]
    by_tag: dict[tuple[str, str], list[int]] = {}
    for i in pairable:
        by_tag.setdefault(g.tag[i], []).append(i)
    lane1 = set(links.values())
    pos = dict.fromkeys(by_tag, 0)
    partner: dict[int, int] = {}
    out: dict[int, Pair] = {}

    def arg_score(a: int, b: int) -> int:
        if partner.get(a) == b and a in out:
            return 2
        if a == b:
            return 1
        oa, ob = g.op[a], g.op[b]
        return 1 if (oa == ob == "const") or (oa == ob == "in") else 0

    def options(u: int, v: int) -> list[tuple[tuple[tuple[int, int], ...], bool]]:
        """The ways to line up u's and v's arguments: (operand pairs, flip)."""
        ou, ov = g.op[u], g.op[v]
        au, av = g.args[u], g.args[v]
        if ou == ov:
            ways = [(tuple(zip(au, av, strict=True)), False)]
            if ou in ("add", "mul"):
                ways.append((((au[0], av[1]), (au[1], av[0])), False))
            return ways
        if {ou, ov} == {"add", "sub"}:
            # a + b with c - d (or a - b with c + d): the sum's terms in either order
            if ou == "add":
                return [(((au[0], av[0]), (au[1], av[1])), True),
                        (((au[1], av[0]), (au[0], av[1])), True)]
            return [(((au[0], av[0]), (au[1], av[1])), True),
                    (((au[0], av[1]), (au[1], av[0])), True)]
        return []

    for u in pairable:
        link, step = g.tag[u]
        if link not in links or link in lane1 or u in partner:
            continue
        op = g.op[u]
        cands = by_tag.get((links[link], step), [])
        start = pos.get((links[link], step), 0)
        need = len(g.args[u])
        best: tuple[int, int, tuple[tuple[int, int], ...], bool, int] | None = None
        for k in range(start, min(start + _WINDOW, len(cands))):
            v = cands[k]
            if v in partner:
                continue
            for operands, flip in options(u, v):
                score = sum(arg_score(a, b) for a, b in operands)
                if op in FUNCS:
                    score = 2 if score > 0 else 0
                score -= flip  # the -1 costs a product
                if score >= need and (best is None or score > best[4]):
                    best = (k, v, operands, flip, score)
            if best is not None and best[4] == 2 * need:
                break
        if best is not None:
            k, v, operands, flip, _ = best
            partner[u], partner[v] = v, u
            out[u] = Pair(v, operands, flip)
            pos[(links[link], step)] = k + 1
    return out

"""Operation counts of a function: what its straight-line code costs."""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from kindsl.ir.graph import Graph, Num

# How node ops are reported. sin and cos of one angle count as one "sincos": compilers
# emit a single sincos call for the pair (nm shows it in the C objects). Negations are
# listed but left out of the total: they fold into the neighbouring addition, and the
# textbook counts (multiplications and additions only) have none.
KINDS = {"add": "add", "sub": "add", "mul": "mul", "div": "div",
         "sin": "sincos", "cos": "sincos", "sqrt": "sqrt", "neg": "neg"}
TOTAL_KINDS = ("mul", "add", "div", "sincos", "sqrt")


def _counted(g: Graph, roots: Iterable[Num]) -> Iterator[tuple[int, str]]:
    """(node, kind) of each operation the roots need: one sincos per angle."""
    angles: set[int] = set()
    for i in g.reachable(roots):
        kind = KINDS.get(g.op[i])
        if kind == "sincos":
            if g.args[i][0] in angles:
                continue
            angles.add(g.args[i][0])
        if kind is not None:
            yield i, kind


def op_counts(g: Graph, roots: Iterable[Num]) -> dict[str, int]:
    """Counts by kind (mul, add, div, sincos, sqrt, neg) and `total` (all but neg)."""
    out = {k: 0 for k in (*TOTAL_KINDS, "neg")}
    for _, kind in _counted(g, roots):
        out[kind] += 1
    out["total"] = sum(out[k] for k in TOTAL_KINDS)
    return out


def section_counts(g: Graph, roots: Iterable[Num]) -> dict[tuple[str, str], int]:
    """op_counts' total by the section (link, step) each operation was made in
    (Graph.section): where a function's operations are."""
    out: dict[tuple[str, str], int] = {}
    for i, kind in _counted(g, roots):
        if kind in TOTAL_KINDS:
            out[g.tag[i]] = out.get(g.tag[i], 0) + 1
    return out

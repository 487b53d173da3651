"""Operation counts of a function: what its straight-line code costs."""

from __future__ import annotations

from collections.abc import Iterable

from kindsl.ir.graph import Graph, Num

# How node ops are reported. sin and cos of one angle count as one "sincos": compilers
# emit a single sincos call for the pair (nm shows it in the C objects). Negations are
# listed but left out of the total: they fold into the neighbouring addition, and the
# textbook counts (multiplications and additions only) have none.
KINDS = {"add": "add", "sub": "add", "mul": "mul", "div": "div",
         "sin": "sincos", "cos": "sincos", "sqrt": "sqrt", "neg": "neg"}
TOTAL_KINDS = ("mul", "add", "div", "sincos", "sqrt")


def op_counts(g: Graph, roots: Iterable[Num]) -> dict[str, int]:
    """Counts by kind (mul, add, div, sincos, sqrt, neg) and `total` (all but neg)."""
    out = {k: 0 for k in (*TOTAL_KINDS, "neg")}
    angles: set[int] = set()
    for i in g.reachable(roots):
        kind = KINDS.get(g.op[i])
        if kind == "sincos":
            angles.add(g.args[i][0])
        elif kind is not None:
            out[kind] += 1
    out["sincos"] = len(angles)
    out["total"] = sum(out[k] for k in TOTAL_KINDS)
    return out

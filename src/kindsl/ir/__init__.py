"""The intermediate representation: a folded, hash-consed expression graph with op counts."""

from kindsl.ir.counts import op_counts
from kindsl.ir.graph import Graph, Num, Sym

__all__ = ["Graph", "Num", "Sym", "op_counts"]

"""A generated function: named, documented input and output arrays over one graph."""

from __future__ import annotations

from dataclasses import dataclass, field

from kindsl.ir.counts import op_counts
from kindsl.ir.graph import Graph, Num


@dataclass(frozen=True)
class Arg:
    """An input array: `size` scalars (q, qd, ...) or, with kind 'params', the params struct."""

    name: str
    size: int
    doc: str
    kind: str = "array"  # "array" or "params"


@dataclass(frozen=True)
class Output:
    """An output array, row-major when `cols` > 1: values[r * cols + c]."""

    name: str
    rows: int
    cols: int
    values: tuple[Num, ...]
    doc: str

    @property
    def size(self) -> int:
        return self.rows * self.cols


@dataclass
class Function:
    """One function of the generated code, with its documentation and op counts."""

    name: str
    brief: str
    doc: str
    inputs: list[Arg]
    outputs: list[Output]
    graph: Graph
    counts: dict[str, int] = field(default_factory=dict)

    def roots(self) -> list[Num]:
        return [v for o in self.outputs for v in o.values]

    def count(self) -> dict[str, int]:
        self.counts = op_counts(self.graph, self.roots())
        return self.counts

    def output(self, name: str) -> Output:
        for o in self.outputs:
            if o.name == name:
                return o
        raise KeyError(name)

    def input(self, name: str) -> Arg:
        for a in self.inputs:
            if a.name == name:
                return a
        raise KeyError(name)

    def uses_params(self) -> bool:
        g = self.graph
        return any(g.op[i] == "in" and g.payload[i][0] == "params"
                   for i in g.reachable(self.roots()))

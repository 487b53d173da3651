"""A generated function: named, documented input and output arrays over one graph."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from kindsl.ir.counts import op_counts
from kindsl.ir.graph import Graph, Num
from kindsl.ir.names import identifier

PIVOT = "pivot"  # the local array of with_pivots
# The generated code's short argument names that kindsl eval's JSON and the Python
# modules spell in full (C, C++ and Octave keep the short ones, mapped in their docs).
FULL_NAMES = {"base_v": "base_velocity", "base_a": "base_acceleration"}


def full_name(name: str) -> str:
    """The JSON and Python name of an argument or output of the generated code."""
    return FULL_NAMES.get(name, name)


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


@dataclass(frozen=True)
class DotLoop:
    """Entries of an output that C and C++ compute in a loop instead of as straight-line
    code (which, past the instruction caches, runs at half speed): for each (a, b) in
    `entries`, left[b] . right[:, a] (w-vectors, w = left.cols: a row of one scratch
    array, n x w, the first w rows of a column of the other), stored as out[a][b]
    (`transposed`: out[b][a]) and, `symmetric`, out[b][a] too; a counted from `offset`
    in out's rows, b from `col_offset` (default: `offset`) in its columns (the other way
    round when transposed).
    The output keeps those entries' straight-line values, for the backends without
    loops; the loop sums in the straight-line order, ((0 + 1) + 2) + ((3 + 4) + 5) (and
    + ((6 + 7) + 8) for w = 9), so both give the same bits."""

    output: str
    offset: int
    entries: tuple[tuple[int, int], ...]  # (column a, row b), b an ancestor joint of a
    left: Output  # n x w: row b is joint b's motion axis S (M's)
    right: Output  # >= w x n: column a is column a's force F (M's)
    symmetric: bool = True
    transposed: bool = False
    col_offset: int | None = None
    title: str = "M's entries S_b . F_a for each joint b above joint a, in a loop"

    def cell(self, a: int, b: int) -> tuple[int, int]:
        """The (row, column) of out that entry (a, b) stores (its mirror: reversed)."""
        co = self.offset if self.col_offset is None else self.col_offset
        return (b + self.offset, a + co) if self.transposed else (a + self.offset, b + co)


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
    loops: tuple[DotLoop, ...] = ()
    # (1-based row of M, value) of each pivot its factorisation divides by, in the order
    # computed: the function returns the row of the first that is not > 0 (0: none)
    pivots: tuple[tuple[int, Num], ...] = ()
    request: tuple[str, str, str] | None = None  # (kind, frame A, frame B) of a request
    ident: str = ""  # in generated code: unique among the robot's (kindsl.names)

    def __post_init__(self) -> None:
        self.ident = self.ident or identifier(self.name)

    def roots(self) -> list[Num]:
        return [v for o in self.outputs for v in o.values if v is not None]

    def looped(self) -> Function:
        """The function to schedule when its DotLoops run as loops: the loops' entries
        left out (None), their scratch arrays (each once) computed and stored instead."""
        if not self.loops:
            return self
        vals: dict[str, list[Num | None]] = {}
        scratch: dict[str, Output] = {}
        for lp in self.loops:
            out = self.output(lp.output)
            v = vals.setdefault(out.name, list(out.values))
            for a, b in lp.entries:
                r, c = lp.cell(a, b)
                v[r * out.cols + c] = None
                if lp.symmetric:
                    v[c * out.cols + r] = None
            for o in (lp.left, lp.right):
                scratch.setdefault(o.name, o)
        outputs = [replace(o, values=tuple(vals[o.name]))  # type: ignore[arg-type]
                   if o.name in vals else o for o in self.outputs]
        return replace(self, outputs=[*outputs, *scratch.values()], loops=())

    def with_pivots(self) -> Function:
        """The function to schedule when the code checks its pivots: an output `pivot`
        (one value per pivot, in check order) that the backends keep local."""
        if not self.pivots:
            return self
        piv = Output(PIVOT, len(self.pivots), 1, tuple(v for _, v in self.pivots),
                     "the factorisation's pivots")
        return replace(self, outputs=[*self.outputs, piv], pivots=())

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

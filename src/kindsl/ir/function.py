"""A generated function: named, documented input and output arrays over one graph."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from kindsl.ir.counts import op_counts
from kindsl.ir.graph import Graph, Num, Sym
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
    (`transposed`: out[b][a]) and, `symmetric`, out[b][a] too (out: an output, or the
    function's ProductLoop's B, Function.loop_target); a counted from `offset` in out's
    rows, b from `col_offset` (default: `offset`) in its columns (the other way round
    when transposed).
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


# the share of a solve's multiply-adds that skipping B's zeros must save (ur5's L^T Z = B
# 10%, 13% slower; talos' 25%)
SKIP_MIN = 0.15


@dataclass(frozen=True)
class ProductLoop:
    """Outputs that are -A^-1 B, A = L^T L given by its factor: every backend computes
    them from scratch arrays of straight-line values (L, the inverses of its diagonal,
    B) by two triangular solves, L^T Z = B from the last row up, then L X = Z. C and
    C++ run them in place over B's rows, each nonzero of L below its diagonal
    subtracting a multiple of one row from another (a run of consecutive doubles that
    the compiler vectorises) and skipping L's zeros (the tree's); NumPy and Octave do
    the same a row at a time, over all the columns (and states) at once. The outputs
    hold no straight-line values (None): the solves are O(nnz(L) cols) operations, a
    humanoid's 150k, past the instruction cache and any file size that reads.
    B's columns are split among the outputs in order, each with L's rows."""

    outputs: tuple[tuple[str, int], ...]  # (name, columns) of each, in B's column order
    factor: Output  # L, lower triangular, row-major
    inverses: Output  # 1 / L_kk of each row k
    right: Output  # B, L's rows x the outputs' columns together, row-major

    def spans(self) -> list[tuple[str, int, int]]:
        """(output, its first column in B, its columns) of each output."""
        out, lo = [], 0
        for name, cols in self.outputs:
            out.append((name, lo, cols))
            lo += cols
        return out

    def nonzeros(self) -> list[tuple[int, int]]:
        """(row, column) of L's entries below the diagonal that are not the constant 0,
        row by row."""
        n = self.factor.cols
        return [(r, c) for r in range(n) for c in range(r)
                if _nonzero(self.factor.values[r * n + c])]

    def active(self) -> tuple[list[int], list[int]]:
        """Per row, a bit mask of the columns that each solve can make nonzero (L^T Z = B's,
        then L X = Z's): B's nonzeros spread to the rows above in the first (z_r reads
        the z_k of L's column r below it: a tree's ancestors), to the rows below in the
        second (x_r reads the x_k of L's row r). The other entries stay B's zeros: the
        solves skip them, except in a solve where that saves under SKIP_MIN of its
        multiply-adds (there every mask is full: the runs' tables and tails cost more;
        ur5 13% slower for 9%)."""
        n, cols, b = self.factor.rows, self.right.cols, self.right.values
        z = [sum(1 << c for c in range(cols) if _nonzero(b[r * cols + c])) for r in range(n)]
        nz = self.nonzeros()
        for r, c in reversed(nz):  # row-major: every z_r below c is final before c's
            z[c] |= z[r]
        x = list(z)
        for r, c in nz:
            x[r] |= x[c]
        full = (1 << cols) - 1
        out = []
        for masks, by in ((z, 1), (x, 0)):  # by: which end of a nonzero updates its row
            work = [1] * n
            for e in nz:
                work[e[by]] += 1
            dense = cols * sum(work)
            kept = sum(w * m.bit_count() for w, m in zip(work, masks, strict=True))
            out.append(masks if kept <= (1 - SKIP_MIN) * dense else [full] * n)
        return out[0], out[1]

    def packed(self) -> Output:
        """The values of nonzeros(), in order: the loop's operand."""
        vals, n = self.factor.values, self.factor.cols
        return Output(self.factor.name, len(self.nonzeros()), 1,
                      tuple(vals[r * n + c] for r, c in self.nonzeros()),
                      self.factor.doc + ", its nonzeros below the diagonal row by row")

    def operands(self, packed: bool) -> list[Output]:
        """The scratch arrays, flat: L (packed: its nonzeros below the diagonal, the
        loop's form), the inverses, B."""
        lo = self.packed() if packed else self.factor
        return [Output(o.name, o.size, 1, o.values, o.doc)
                for o in (lo, self.inverses, self.right)]

    def counts(self) -> dict[str, int]:
        """The solves' operations: per nonzero (r, c) of L below the diagonal and column
        active (active()) in the row it updates (c in L^T Z = B, r in L X = Z), a
        multiply and an add; per row and active column, a multiply in each solve."""
        z, x = self.active()
        k = sum(z[c].bit_count() + x[r].bit_count() for r, c in self.nonzeros())
        return {"mul": k + sum(m.bit_count() for m in (*z, *x)), "add": k}


def _nonzero(v: Num | None) -> bool:
    """Whether a traced value is not the constant 0 (None: a loop's, computed)."""
    return v is None or isinstance(v, Sym) or float(v) != 0.0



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
    product: ProductLoop | None = None
    # (1-based row of M, value) of each pivot its factorisation divides by, in the order
    # computed: the function returns the row of the first that is not > 0 (0: none)
    pivots: tuple[tuple[int, Num], ...] = ()
    request: tuple[str, str, str] | None = None  # (kind, frame A, frame B) of a request
    ident: str = ""  # in generated code: unique among the robot's (kindsl.names)

    def __post_init__(self) -> None:
        self.ident = self.ident or identifier(self.name)

    def roots(self) -> list[Num]:
        """Every value the function computes: its outputs' and its product's operands'."""
        outs = self.outputs if self.product is None else [
            *self.outputs, *self.product.operands(packed=False)]
        return [v for o in outs for v in o.values if v is not None]

    def with_product(self, packed: bool) -> Function:
        """The function to schedule when its ProductLoop's outputs are left to the
        solves: its operands computed and stored instead (ProductLoop.operands)."""
        pr = self.product
        if pr is None:
            return self
        return replace(self, outputs=[*self.outputs, *pr.operands(packed)], product=None)

    def looped(self) -> Function:
        """The function to schedule when its DotLoops run as loops: the loops' entries
        left out (None), their scratch arrays (each once) computed and stored instead."""
        if not self.loops:
            return self
        vals: dict[str, list[Num | None]] = {}
        scratch: dict[str, Output] = {}
        for lp in self.loops:
            out = self.loop_target(lp)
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
        pr = self.product
        if pr is not None and pr.right.name in vals:
            right = tuple(vals[pr.right.name])
            pr = replace(pr, right=replace(pr.right, values=right))  # type: ignore[arg-type]
        return replace(self, outputs=[*outputs, *scratch.values()], loops=(), product=pr)

    def loop_target(self, lp: DotLoop) -> Output:
        """The array a DotLoop stores into: an output, or its ProductLoop's B (a scratch
        array the solves read: the FD derivatives' pair terms)."""
        if self.product is not None and lp.output == self.product.right.name:
            return self.product.right
        return self.output(lp.output)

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
        if self.product is not None:
            for kind, k in self.product.counts().items():
                self.counts[kind] += k
                self.counts["total"] += k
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

"""Coupled mimic joints in the generated code: the functions of the independent coordinates.

The coupling strategy (kindsl.codegen.coupling) the function builder
(kindsl.codegen.functions) is given for such a robot: every function takes the
k independent q, qd, qdd, tau (mimic joints left out) and expands them first,
q_full = G q + offset, qd_full = G qd, qdd_full = G qdd (kindsl.model.coupling;
G's entries are constants, so a multiplier of 1 or -1 costs nothing). The traced
algorithms then run on the full tree unchanged and the outputs reduce by the chain
rule (virtual work):
    tau = G^T tau_full,   M = G^T M_full G,   J = J_full G,
    forward dynamics: M qdd = tau - G^T h_full, solved as a k x k system.
Coupling two sibling joints breaks the tree sparsity of M, so the L^T L
factor, the inverse and forward dynamics use a dense factor of the reduced M
(the same branch-free L^T L code: only constant zeros are skipped). Poses and
transforms only need q_full. A floating base's six coordinates map to
themselves.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from kindsl.codegen.coupling import Direct, Out, Space
from kindsl.codegen.dynamics import crba_rhs, ltl, ltl_solve
from kindsl.ir import Graph
from kindsl.ir.function import Output
from kindsl.ir.graph import Num
from kindsl.model import Robot
from kindsl.model.coupling import Coupling, coupling

_SECTION = "mimic coupling"


def _num(x: float) -> str:
    """Short where that is exact (1, -1, 0.5), else every digit."""
    return f"{x:g}" if float(f"{x:g}") == x else repr(x)


def mimic_notes(robot: Robot) -> list[str]:
    """One line per mimic joint, for the generated files' documentation."""
    out = []
    for j in robot.joints:
        m = j.mimic
        if m is not None:
            off = f" {'+' if m.offset >= 0 else '-'} {_num(abs(m.offset))}" if m.offset else ""
            out.append(f"{j.name} = {_num(m.multiplier)} * {m.joint}{off}")
    return out


class MimicCoupling(Direct):
    """The coordinates of a robot with coupled mimic joints (see the module's doc): the
    builder's inputs are expanded (`expand`), its outputs reduced by their space
    (`reduce`), and forward dynamics solved on the reduced inertia matrix (`solve`)."""

    keeps_tree = False
    factor_doc = "dense (mimic couplings break the tree's sparsity)"
    factor_word = "dense "
    fd_how = ("the reduced M = G^T M_full G and its dense L^T L factor (mimic couplings "
              "break the tree's sparsity)")

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.n = robot.dof
        self.coupling: Coupling = coupling(robot)  # ValueError: a mimic of a mimic
        self.k = len(self.coupling.independent)
        self.kv = self.k + (6 if robot.floating else 0)
        off = 6 if robot.floating else 0
        # G with the base block (identity), nv x kv: each row's and each column's nonzeros
        self.coupling_rows: list[list[tuple[int, float]]] = [[(r, 1.0)] for r in range(off)]
        for i in range(self.n):
            self.coupling_rows.append([(c + off, float(self.coupling.matrix[i, c]))
                                for c in range(self.k) if self.coupling.matrix[i, c] != 0.0])
        self.coupling_cols: list[list[tuple[int, float]]] = [[] for _ in range(self.kv)]
        for r, entries in enumerate(self.coupling_rows):
            for c, w in entries:
                self.coupling_cols[c].append((r, w))

    def _joint_rows(self) -> list[list[tuple[int, float]]]:
        """G without the base block (n x k)."""
        off = self.kv - self.k
        return [[(c - off, w) for c, w in row] for row in self.coupling_rows[off:]]

    def coordinate_doc(self, doc: str) -> str:
        return doc.replace("in joint order", "independent joints in order (mimic joints "
                                             "follow them)")

    def expand(self, g: Graph, x: list[Num], offset: bool) -> list[Num]:
        """G x (+ offset): the full joint coordinates from the independent ones."""
        out = []
        with g.section("", _SECTION):
            for i, row in enumerate(self._joint_rows()):
                (col, w), = row  # one independent coordinate per joint
                v = w * x[col]
                off = float(self.coupling.offset[i])
                if offset and off != 0.0:
                    v = v + off
                if offset and self.robot.joints[i].mimic is not None:
                    g.label(v, f"q_{self.robot.joints[i].name}")
                out.append(v)
        return out

    def reduce_vector(self, g: Graph, v: Sequence[Num]) -> list[Num]:
        """G^T v for v over the full coordinates (a floating base's 6 first if len is nv)."""
        joints = len(v) == self.n
        rows = self._joint_rows() if joints else self.coupling_rows
        out: list[Num] = [0.0] * (self.k if joints else self.kv)
        with g.section("", _SECTION):
            for r, entries in enumerate(rows):
                for c, w in entries:
                    out[c] = out[c] + w * v[r]
        return out

    def reduce_matrix(self, g: Graph, m: list[list[Num]]) -> list[list[Num]]:
        """G^T M G (M nv x nv), each entry built once (symmetric)."""
        kv = self.kv
        out: list[list[Num]] = [[0.0] * kv for _ in range(kv)]
        with g.section("", _SECTION):
            for a in range(kv):
                for b in range(a, kv):
                    acc: Any = 0.0
                    for r, wa in self.coupling_cols[a]:
                        for c, wb in self.coupling_cols[b]:
                            acc = acc + wa * wb * m[r][c]
                    out[a][b] = out[b][a] = acc
        return out

    def reduce_columns(self, g: Graph, rows: Sequence[Sequence[Num]]) -> list[list[Num]]:
        """J G for a 6 x n Jacobian (joint columns only)."""
        out: list[list[Num]] = []
        with g.section("", _SECTION):
            for row in rows:
                acc: list[Num] = [0.0] * self.k
                for i, entries in enumerate(self._joint_rows()):
                    for c, w in entries:
                        acc[c] = acc[c] + row[i] * w
                out.append(acc)
        return out

    def _space_rows(self, space: Space) -> list[list[tuple[int, float]]] | None:
        """G's rows for the entries of a space (with the base block for COORD); None for
        the spaces that are not reduced."""
        if space is Space.COORD:
            return self.coupling_rows
        return self._joint_rows() if space is Space.JOINT else None

    def reduce_general(self, g: Graph, out: Output, rows: Space, cols: Space) -> Output:
        """G_rows^T A G_cols for a matrix A over the full coordinates (no symmetry)."""
        a = [list(out.values[r * out.cols:(r + 1) * out.cols]) for r in range(out.rows)]
        with g.section("", _SECTION):
            for side, space in ((0, rows), (1, cols)):
                gm = self._space_rows(space)
                if gm is None:
                    continue
                k = self.kv if space is Space.COORD else self.k
                lines = a if side == 1 else [list(col) for col in zip(*a, strict=True)]
                red = []
                for line in lines:  # G^T applied to each row (or column) of A
                    acc: list[Num] = [0.0] * k
                    for r, entries in enumerate(gm):
                        for c, w in entries:
                            acc[c] = acc[c] + w * line[r]
                    red.append(acc)
                a = red if side == 1 else [list(col) for col in zip(*red, strict=True)]
        ncols = len(a[0]) if a else 0
        return Output(out.name, len(a), ncols, tuple(x for r in a for x in r), out.doc)

    def reduce(self, g: Graph, fn_name: str, o: Out) -> Output:
        """By the chain rule, as the output's spaces say: G^T v, G^T M G, J G; a general
        matrix G^T A G by each side's space."""
        out, spaces = o.output, (o.rows, o.cols)
        plain = (Space.FRAME, Space.REDUCED)
        if o.rows in plain and o.cols in plain:
            return out  # frames and base quantities, or already over the independent ones
        if o.general:
            return self.reduce_general(g, out, o.rows, o.cols)
        if spaces in ((Space.JOINT, Space.FRAME), (Space.COORD, Space.FRAME)):
            v = self.reduce_vector(g, out.values)
            return Output(out.name, len(v), 1, tuple(v), out.doc)
        if spaces == (Space.COORD, Space.COORD):
            nv = out.rows
            rows = [list(out.values[r * nv:(r + 1) * nv]) for r in range(nv)]
            m = self.reduce_matrix(g, rows)
            return Output(out.name, self.kv, self.kv, tuple(x for r in m for x in r), out.doc)
        if spaces == (Space.FRAME, Space.JOINT):
            rows = [list(out.values[r * self.n:(r + 1) * self.n]) for r in range(out.rows)]
            j = self.reduce_columns(g, rows)
            return Output(out.name, out.rows, self.k, tuple(x for r in j for x in r), out.doc)
        # a new kind of output: refuse rather than emit full-coordinate values
        raise ValueError(f"{fn_name}: no mimic-joint reduction for output '{out.name}' "
                         f"({o.rows.value} x {o.cols.value}); load the URDF without --mimic")

    def rhs(self, g: Graph, h: list[Num], tau: list[Num], wrench: list[Num] | None
            ) -> list[Num]:
        return crba_rhs(tau, self.reduce_vector(g, h), wrench)

    def solve(self, g: Graph, m: list[list[Num]], h: list[Num], tau: list[Num],
              wrench: list[Num] | None) -> list[Num]:
        mr = self.reduce_matrix(g, m)  # before the right-hand side: the code's order
        rhs = self.rhs(g, h, tau, wrench)
        return ltl_solve(ltl(mr, g), rhs, g)

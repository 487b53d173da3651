"""Coupled mimic joints in the generated code: the functions of the independent coordinates.

A thin layer over the tracing functions (kindsl.codegen.functions): every
function takes the k independent q, qd, qdd, tau (mimic joints left out) and
expands them first, q_full = G q + offset, qd_full = G qd, qdd_full = G qdd
(kindsl.model.coupling; G's entries are constants, so a multiplier of 1 or -1
costs nothing). The traced algorithms then run on the full tree unchanged and
the outputs reduce by the chain rule (virtual work):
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

from kindsl.codegen.dynamics import (
    State,
    inverse_dynamics,
    joint_space_inertia,
    ltl,
    ltl_inverse,
    ltl_solve,
)
from kindsl.codegen.functions import _Builder
from kindsl.ir import Graph
from kindsl.ir.function import Arg, Function, Output
from kindsl.model import Robot
from kindsl.model.coupling import Coupling, coupling

COORDINATES = ("q", "qd", "qdd", "tau")  # arguments with one entry per independent coordinate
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


class CoupledBuilder(_Builder):
    """The functions of a robot with coupled mimic joints (see the module's doc).

    Each of _Builder's functions is traced with expanded inputs (`state`) and
    its outputs are reduced where it builds the Function (`function`); the
    inertia factor, its inverse and forward dynamics are traced here, on the
    reduced inertia matrix.
    """

    def __init__(self, robot: Robot) -> None:
        super().__init__(robot)
        self.coupling: Coupling = coupling(robot)  # ValueError: a mimic of a mimic
        self.k = len(self.coupling.independent)
        self.kv = self.k + (6 if self.floating else 0)
        off = 6 if self.floating else 0
        # G with the base block (identity), nv x kv: each row's and each column's nonzeros
        self.coupling_rows: list[list[tuple[int, float]]] = [[(r, 1.0)] for r in range(off)]
        for i in range(self.n):
            self.coupling_rows.append([(c + off, float(self.coupling.matrix[i, c]))
                                for c in range(self.k) if self.coupling.matrix[i, c] != 0.0])
        self.g_cols: list[list[tuple[int, float]]] = [[] for _ in range(self.kv)]
        for r, entries in enumerate(self.coupling_rows):
            for c, w in entries:
                self.g_cols[c].append((r, w))

    def _joint_rows(self) -> list[list[tuple[int, float]]]:
        """G without the base block (n x k)."""
        off = self.kv - self.k
        return [[(c - off, w) for c, w in row] for row in self.coupling_rows[off:]]

    # -- inputs: independent coordinates, expanded to the full tree -------------------
    def arg(self, g: Graph, name: str) -> tuple[Arg, list[Any]]:
        if name not in COORDINATES:
            return super().arg(g, name)
        full, _ = super().arg(Graph(), name)  # the documentation, on a throwaway graph
        doc = full.doc.replace("in joint order", "independent joints in order (mimic joints "
                                                 "follow them)")
        return Arg(name, self.k, doc, full.kind), g.inputs(name, self.k)

    def expand(self, g: Graph, x: Sequence[Any], offset: bool) -> list[Any]:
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

    def state(self, g: Graph, names: Sequence[str]) -> tuple[list[Arg], State]:
        args, st = super().state(g, names)
        st.q = self.expand(g, st.q, True)
        if st.qd is not None:
            st.qd = self.expand(g, st.qd, False)
        if st.qdd is not None:
            st.qdd = self.expand(g, st.qdd, False)
        return args, st  # tau (forward dynamics) stays independent: it is already reduced

    # -- outputs: reduced by the chain rule -------------------------------------------------
    def reduce_vector(self, g: Graph, v: Sequence[Any]) -> list[Any]:
        """G^T v for v over the full coordinates (a floating base's 6 first if len is nv)."""
        joints = len(v) == self.n
        rows = self._joint_rows() if joints else self.coupling_rows
        out: list[Any] = [0.0] * (self.k if joints else self.kv)
        with g.section("", _SECTION):
            for r, entries in enumerate(rows):
                for c, w in entries:
                    out[c] = out[c] + w * v[r]
        return out

    def reduce_matrix(self, g: Graph, m: Sequence[Sequence[Any]]) -> list[list[Any]]:
        """G^T M G (M nv x nv), each entry built once (symmetric)."""
        kv = self.kv
        out: list[list[Any]] = [[0.0] * kv for _ in range(kv)]
        with g.section("", _SECTION):
            for a in range(kv):
                for b in range(a, kv):
                    acc: Any = 0.0
                    for r, wa in self.g_cols[a]:
                        for c, wb in self.g_cols[b]:
                            acc = acc + wa * wb * m[r][c]
                    out[a][b] = out[b][a] = acc
        return out

    def reduce_columns(self, g: Graph, rows: Sequence[Sequence[Any]]) -> list[list[Any]]:
        """J G for a 6 x n Jacobian (joint columns only)."""
        out: list[list[Any]] = []
        with g.section("", _SECTION):
            for row in rows:
                acc: list[Any] = [0.0] * self.k
                for i, entries in enumerate(self._joint_rows()):
                    for c, w in entries:
                        acc[c] = acc[c] + row[i] * w
                out.append(acc)
        return out

    def reduce_output(self, g: Graph, fn_name: str, o: Output) -> Output:
        if o.name in ("poses", "T", "base_wrench", "base_a", "qdd", "L", "Minv"):
            return o  # frames and base quantities, or already over the independent coordinates
        if o.name == "tau" and o.size == self.n:
            return Output(o.name, self.k, 1, tuple(self.reduce_vector(g, o.values)), o.doc)
        if o.name in ("g", "c") and o.size == self.nv:
            return Output(o.name, self.kv, 1, tuple(self.reduce_vector(g, o.values)), o.doc)
        if o.name == "M" and o.rows == o.cols == self.nv:
            rows = [list(o.values[r * self.nv:(r + 1) * self.nv]) for r in range(self.nv)]
            m = self.reduce_matrix(g, rows)
            return Output(o.name, self.kv, self.kv, tuple(x for r in m for x in r), o.doc)
        if o.name == "J" and o.rows == 6 and o.cols == self.n:
            rows = [list(o.values[r * self.n:(r + 1) * self.n]) for r in range(6)]
            j = self.reduce_columns(g, rows)
            return Output(o.name, 6, self.k, tuple(x for r in j for x in r), o.doc)
        # a new function of the generator: refuse rather than emit full-coordinate outputs
        raise ValueError(f"{fn_name}: no mimic-joint reduction for output '{o.name}' "
                         f"({o.rows} x {o.cols}); load the URDF without --mimic")

    def function(self, name: str, brief: str, doc: str, g: Graph, args: Sequence[Arg],
                 outputs: Sequence[Output]) -> Function:
        outs = [self.reduce_output(g, name, o) for o in outputs]
        doc = doc.replace(f"6 x {self.n} ", f"6 x {self.k} ")  # a Jacobian's columns
        return super().function(name, brief, doc, g, args, outs)

    # -- traced here: the reduced inertia's dense factor -------------------------------------
    def inertia(self, which: str) -> Function:
        if which == "M":
            return super().inertia("M")  # reduced by `function`
        g, sm = self.start()
        args, st = self.state(g, ["q"])
        m = self.reduce_matrix(g, joint_space_inertia(sm, st.q, self.floating))
        lm = ltl(m, g)
        kv = self.kv
        base = " The base's 6 coordinates come first, [angular; linear]." if self.floating else ""
        if which == "L":
            return self.function("inertia_factor", "L^T L factor of M(q)",
                                 "Lower-triangular L with L^T L = M, dense (mimic couplings "
                                 f"break the tree's sparsity); row-major.{base}", g, args,
                                 [Output("L", kv, kv, tuple(x for r in lm for x in r),
                                         "L, row-major")])
        inv = ltl_inverse(lm, g)
        return self.function("inertia_inverse", "Inverse of M(q)",
                             f"M(q)^-1 from its dense L^T L factor, row-major.{base}", g, args,
                             [Output("Minv", kv, kv, tuple(x for r in inv for x in r),
                                     "M(q)^-1, row-major")])

    def fd(self, fext: bool = False) -> Function:
        g, sm = self.start()
        names = ["q", "qd", *(["base_v"] if self.floating else []), "tau", "gravity",
                 *(["f_ext"] if fext else [])]
        args, st = self.state(g, names)
        tau_in = st.__dict__.pop("tau")
        if self.floating:
            st.base_a = [0.0] * 6
        wrench, h = inverse_dynamics(sm, st)
        m = self.reduce_matrix(g, joint_space_inertia(sm, st.q, self.floating))
        hr = self.reduce_vector(g, h)
        rhs = [tj - hj for tj, hj in zip(tau_in, hr, strict=True)]
        if self.floating:
            rhs = [-x for x in wrench] + rhs
        x = ltl_solve(ltl(m, g), rhs, g)
        outs = [Output("qdd", self.k, 1, tuple(x[-self.k:] if self.k else ()),
                       "joint accelerations (rad/s^2 or m/s^2)")]
        if self.floating:
            outs.insert(0, Output("base_a", 6, 1, tuple(x[:6]), "base spatial acceleration "
                                  "[angular; linear], base coordinates"))
        return self.function("forward_dynamics" + ("_fext" if fext else ""), "Forward dynamics",
                             "Accelerations from the applied joint forces: M qdd = tau - C qd - g"
                             + (" (free-floating base, no wrench on it)" if self.floating
                                else "") + ", by the reduced M = G^T M_full G and its dense "
                             "L^T L factor (mimic couplings break the tree's sparsity).",
                             g, args, outs)

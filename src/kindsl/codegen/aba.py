"""Forward dynamics by the articulated-body algorithm (RBDA table 7.1), for tracing.

Spatial vectors are pairs of 3-vectors (angular, linear); a spatial inertia is
three blocks (A, B, C) of [[A, B], [B^T, C]], so the joint-axis zeros of every
product fold away block by block. Gravity is a fictitious base acceleration;
a floating base's true acceleration is the free-fall one plus gravity.
"""

from __future__ import annotations

from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.dynamics import dynamic_bodies, hint_vector, ltl, ltl_solve
from kindsl.codegen.inertia import Blocks
from kindsl.codegen.kinematics import Kin
from kindsl.codegen.symbolic import SymModel
from kindsl.codegen.vec import V3, ZERO
from kindsl.ir.graph import Graph, Num, Sym


def _to_parent(kin: Kin, i: int, blk: Blocks) -> Blocks:
    a = kin.matrix_to_parent(i, blk[0], True)
    b = kin.matrix_to_parent(i, blk[1], False)
    c = kin.matrix_to_parent(i, blk[2], True)
    rx = vec.skew(kin.origin(i))
    brx = vec.mm(b, rx)
    rxc = vec.mm(rx, c)
    a_p = vec.msub(vec.msub(a, brx), vec.transpose(brx))  # - B rx + rx B^T = -(B rx + ..)
    a_p = vec.msub(a_p, vec.mm(rxc, rx))
    return vec.sym_m(a_p), vec.madd(b, rxc), vec.sym_m(c)


def _hint_blocks(g: Graph, link: str, blk: Blocks, prefix: str = "IA",
                 unless: Blocks | None = None) -> None:
    """Hint an articulated inertia's blocks after what they couple: IAww_<link>_xy
    (angular, symmetric: its upper triangle), IAwv_<link>_xy (angular-linear),
    IAvv_<link>_xy (linear, symmetric); not the entries that are `unless`'s too."""
    for k, (name, sym) in enumerate(((f"{prefix}ww", True), (f"{prefix}wv", False),
                                     (f"{prefix}vv", True))):
        for r in range(3):
            for c in range(r if sym else 0, 3):
                x = blk[k][r][c]
                y = None if unless is None else unless[k][r][c]
                if not (isinstance(x, Sym) and isinstance(y, Sym) and x.i == y.i):
                    g.hint(x, f"{name}_{link}_{'xyz'[r]}{'xyz'[c]}")


def _apply(blk: Blocks, w: V3, v: V3) -> tuple[V3, V3]:
    a, b, c = blk
    return vec.add(vec.mv(a, w), vec.mv(b, v)), vec.add(vec.mtv(b, w), vec.mv(c, v))


def forward_dynamics_aba(sm: SymModel, q: list[Num], qd: list[Num], tau: list[Num],
                         gravity: V3, base_v: list[Num] | None = None,
                         fext: list[list[Num]] | None = None) -> tuple[list[Num], list[Num]]:
    """(base spatial acceleration (floating; else []), qdd)."""
    aba = _Aba(sm, q, fext, base_v is not None)
    if base_v is not None:
        aba.w[0], aba.v[0] = (base_v[0], base_v[1], base_v[2]), (base_v[3], base_v[4], base_v[5])
        with sm.graph.section(sm.link_name(0), "articulated bias"):
            aba.bias(0)
    for i in range(sm.n):
        aba.velocities(i, qd[i])
    for i in reversed(range(sm.n)):
        aba.articulated(i, tau[i])
    base_a = aba.base_acceleration(gravity)
    return base_a, [aba.acceleration(i) for i in range(sm.n)]


def _hint_projection(g: Graph, link: str, ua: tuple[V3, V3], d: Num, dinv: Num,
                     u: Num) -> None:
    """Hint U = IA S (UAn_<link>_x: its moment, UAf_: its force), D = S^T U, 1 / D and
    u = tau - S^T pA: the acceleration pass reads them."""
    hint_vector(g, f"UAn_{link}", ua[0])
    hint_vector(g, f"UAf_{link}", ua[1])
    g.hint(d, f"D_{link}")
    g.hint(dinv, f"Dinv_{link}")
    g.hint(u, f"u_{link}")


class _Aba:
    """One trace of forward_dynamics_aba: the per-link values of its three passes (index
    0: the base), in link frames."""

    def __init__(self, sm: SymModel, q: list[Num], fext: list[list[Num]] | None,
                 floating: bool) -> None:
        n = sm.n
        self.sm, self.g, self.fext, self.floating = sm, sm.graph, fext, floating
        self.kin = Kin(sm, q)
        self.w: list[V3] = [ZERO] * (n + 1)
        self.v: list[V3] = [ZERO] * (n + 1)
        self.cw: list[V3] = [ZERO] * (n + 1)
        self.cv: list[V3] = [ZERO] * (n + 1)
        self.ia: list[Blocks] = [bd.blocks() for bd in dynamic_bodies(sm)]
        self.pn: list[V3] = [ZERO] * (n + 1)
        self.pf: list[V3] = [ZERO] * (n + 1)
        self.un: list[V3] = [ZERO] * (n + 1)
        self.uf: list[V3] = [ZERO] * (n + 1)
        self.dinv: list[Num] = [0.0] * (n + 1)
        self.u: list[Num] = [0.0] * (n + 1)
        self.aw: list[V3] = [ZERO] * (n + 1)
        self.av: list[V3] = [ZERO] * (n + 1)

    def bias(self, b: int) -> None:
        w, v = self.w[b], self.v[b]
        hn, hf = _apply(self.ia[b], w, v)
        link = self.sm.link_name(b)
        hint_vector(self.g, f"hn_{link}", hn)  # the momentum's angular part, its linear
        hint_vector(self.g, f"hf_{link}", hf)
        self.pn[b] = vec.add(vec.cross(w, hn), vec.cross(v, hf))
        self.pf[b] = vec.cross(w, hf)
        if self.fext is not None:
            fn, ff = self.sm.local_wrench(b, self.fext[b])
            self.pn[b] = vec.sub(self.pn[b], fn)
            self.pf[b] = vec.sub(self.pf[b], ff)
        hint_vector(self.g, f"pAn_{link}", self.pn[b])  # the bias force's moment, its force
        hint_vector(self.g, f"pAf_{link}", self.pf[b])

    def velocities(self, i: int, qd: Any) -> None:
        jd, kin, w, v = self.sm.joints[i], self.kin, self.w, self.v
        b, p = i + 1, jd.parent
        with self.g.section(self.sm.link_name(b), "ABA velocities"):
            r = kin.origin(i)
            wb = kin.to_child(i, w[p])
            vb = kin.to_child(i, vec.sub(v[p], vec.cross(r, w[p])))
            w[b], v[b], self.cw[b], self.cv[b] = jd.model.aba_rates(wb, vb, qd)
            link = self.sm.link_name(b)
            for name, x in (("w", w[b]), ("v", v[b]), ("cw", self.cw[b]), ("cv", self.cv[b])):
                hint_vector(self.g, f"{name}_{link}", x)
            self.bias(b)

    def articulated(self, i: int, tau: Any) -> None:
        jd, kin, g = self.sm.joints[i], self.kin, self.g
        b, p = i + 1, jd.parent
        un, uf, pn, pf, ia = self.un, self.uf, self.pn, self.pf, self.ia
        link = self.sm.link_name(b)
        with g.section(link, "articulated inertia"):
            a_, b_, c_ = ia[b]
            _hint_blocks(g, link, ia[b])  # complete: every child has added its part
            un[b], uf[b], d, s_p = jd.model.aba_project(ia[b], pn[b], pf[b])
            self.dinv[b] = dinv = 1.0 / g.pivot(i + 1 + (6 if self.floating else 0), d)  # M's row
            self.u[b] = tau - s_p
            _hint_projection(g, link, (un[b], uf[b]), d, dinv, self.u[b])
            if p == 0 and not self.floating:
                return
            ka = (vec.msub(a_, vec.outer(un[b], un[b], dinv)),
                  vec.msub(b_, vec.outer(un[b], uf[b], dinv)),
                  vec.msub(c_, vec.outer(uf[b], uf[b], dinv)))
            ka = jd.model.null_axis(ka)
            an, af = _apply(ka, self.cw[b], self.cv[b])
            ud = self.u[b] * dinv
            qn = vec.add(vec.add(pn[b], an), vec.scale(ud, un[b]))
            qf = vec.add(vec.add(pf[b], af), vec.scale(ud, uf[b]))
            tp = _to_parent(kin, i, ka)
            ia[p] = (vec.sym_m(vec.madd(ia[p][0], tp[0])), vec.madd(ia[p][1], tp[1]),
                     vec.sym_m(vec.madd(ia[p][2], tp[2])))
            # the part it adds to its parent's, where that is not the parent's whole IA
            _hint_blocks(g, link, tp, "IAp", unless=ia[p])
            fp = kin.to_parent(i, qf)
            pf[p] = vec.add(pf[p], fp)
            pn[p] = vec.add(pn[p], vec.add(kin.to_parent(i, qn), vec.cross(kin.origin(i), fp)))

    def base_acceleration(self, gravity: V3) -> list[Num]:
        """The floating base's spatial acceleration ([] for a fixed base, whose fictitious
        acceleration is -gravity)."""
        g = self.g
        if not self.floating:
            self.av[0] = vec.neg(gravity)
            return []
        with g.section(self.sm.link_name(0), "base acceleration"):
            a_, b_, c_ = self.ia[0]
            _hint_blocks(g, self.sm.link_name(0), self.ia[0])
            mat = [[*a_[r], *b_[r]] for r in range(3)] + \
                [[b_[0][r], b_[1][r], b_[2][r], *c_[r]] for r in range(3)]
            sol = ltl_solve(ltl(mat, g), [-x for x in (*self.pn[0], *self.pf[0])], g)
            self.aw[0], self.av[0] = (sol[0], sol[1], sol[2]), (sol[3], sol[4], sol[5])
            return [*self.aw[0], *vec.add(self.av[0], gravity)]

    def acceleration(self, i: int) -> Any:
        """qdd of joint i (its parent's acceleration known), and its link's."""
        jd, kin, aw, av = self.sm.joints[i], self.kin, self.aw, self.av
        b, p = i + 1, jd.parent
        with self.g.section(self.sm.link_name(b), "ABA accelerations"):
            r = kin.origin(i)
            a_w = vec.add(kin.to_child(i, aw[p]), self.cw[b])
            a_v = vec.add(kin.to_child(i, vec.sub(av[p], vec.cross(r, aw[p]))), self.cv[b])
            qdd = (self.u[b] - vec.dot(self.un[b], a_w) - vec.dot(self.uf[b], a_v)) * self.dinv[b]
            aw[b], av[b] = jd.model.add_rate(a_w, a_v, qdd)
            hint_vector(self.g, f"wd_{self.sm.link_name(b)}", aw[b])  # as inverse dynamics'
            hint_vector(self.g, f"a_{self.sm.link_name(b)}", av[b])
        return qdd

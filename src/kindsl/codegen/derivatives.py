"""The partial derivatives of inverse dynamics, traced: the recursive analytical form of
Carpentier and Mansard (RSS 2018) in base coordinates (benchmarks/DERIVATIVES.md has
the measured choice, benchmarks/derivatives_analytic.py the 6D prototype).

Everything is in base coordinates, about the base origin; a motion or force is a pair
(angular, linear) of 3-vectors. Moving q_j turns the subtree of j rigidly about S_j;
with p = j's parent, Psi_d_j = v_p x S_j and Psi_dd_j = a_p x S_j + v_p x Psi_d_j.
IC_i, F_i are the composite inertia and force of joint i's subtree and BC_i its
"Coriolis" matrix, the sum over the subtree of D_k u = I_k (u x v_k) + u x* h_k +
v_k x* (I_k u) (h_k = I_k v_k). Worked out, D_k = [[B_k, 0], [-2 [h_k,lin]x, 0]] with
B_k = sym_k - [h_k,ang]x, sym_k = W T + (W T)^T - (vl c^T + c vl^T) + 2 (vl . c) 1
(W = [w_k]x, T, c the body's tensor and first moment, vl its linear velocity; a point
mass, a prismatic leaf's regrouped body, in closed form: _point_mass): BC only
reads a motion's angular part, so BC_i^T S_i is angular only, and the composites are
a symmetric 3x3, the momentum and the force. For j an ancestor of i or i itself:
    dtau_i/dq_j  = u_i . Psi_dd_j + w_i . Psi_d_j,    dtau_j/dq_i  = S_j . X_i (j != i)
    dtau_i/dqd_j = u_i . 2 Psi_d_j + w_i . S_j,       dtau_j/dqd_i = S_j . Y_i (j != i)
    M_ij = u_i . S_j
with u_i = IC_i S_i, w_i = BC_i^T S_i, X_i = IC_i Psi_dd_i + BC_i Psi_d_i + S_i x* F_i,
Y_i = IC_i 2 Psi_d_i + BC_i S_i. A floating base is a 6-DoF joint above every joint:
its wrench rows are X_i, Y_i and u_i (M), its velocity columns BC_0 + IC_0 (v_0 x) and,
for the joints, w_i - v_0 x* u_i; gravity is the base's acceleration negated, so
dtau_dgravity = -M[:, 3:6].
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextlib import nullcontext
from dataclasses import dataclass, field

from kindsl.codegen import vec
from kindsl.codegen.dynamics import (
    State,
    base_frame_axes,
    dynamic_bodies,
    hint_body,
    hint_vector,
    loop_safe,
)
from kindsl.codegen.inertia import Body
from kindsl.codegen.kinematics import Kin
from kindsl.codegen.symbolic import SymModel
from kindsl.codegen.vec import M3, V3, ZERO
from kindsl.ir.graph import Graph, Num

Motion = tuple[V3, V3]  # (angular, linear): a spatial motion or force, base coordinates
NOTHING: Motion = (ZERO, ZERO)


def crm(v: Motion, u: Motion) -> Motion:
    """v x u, the motion cross product."""
    return vec.cross(v[0], u[0]), vec.add(vec.cross(v[0], u[1]), vec.cross(v[1], u[0]))


def crf(v: Motion, f: Motion) -> Motion:
    """v x* f, the force cross product."""
    return vec.add(vec.cross(v[0], f[0]), vec.cross(v[1], f[1])), vec.cross(v[0], f[1])


def hint_motion(g: Graph, name: str, link: str, m: Motion, parts: str = "wv") -> None:
    """Hint a spatial vector's components name<w>_<link>_x ... (parts: the letters of
    its angular and linear halves, "wv" for a motion, "nf" for a force)."""
    hint_vector(g, f"{name}{parts[0]}_{link}", m[0])
    hint_vector(g, f"{name}{parts[1]}_{link}", m[1])


def hint_sym(g: Graph, name: str, m: M3) -> None:
    """Hint a symmetric 3x3's upper triangle name_xy."""
    for r in range(3):
        for c in range(r, 3):
            g.hint(m[r][c], f"{name}_{'xyz'[r]}{'xyz'[c]}")


def add(a: Motion, b: Motion) -> Motion:
    return vec.add(a[0], b[0]), vec.add(a[1], b[1])


def scaled(s: Num, a: Motion) -> Motion:
    return vec.scale(s, a[0]), vec.scale(s, a[1])


@dataclass
class PairOperands:
    """Per joint (index i = joint), the 6-vectors (w: 3) the pair terms dot, in base
    coordinates: what a loop over the pairs reads. Row terms (joint i's row, ancestor
    j's column): u_i . pdd_j + w_i . pd_j (dq), u_i . pd2_j + w_i . s_j (dqd), u_i . s_j
    (M); column terms (ancestor j's row, joint i's column): s_j . x_i, s_j . y_i."""

    s: list[Motion] = field(default_factory=list)
    pd: list[Motion] = field(default_factory=list)
    pd2: list[Motion] = field(default_factory=list)  # 2 Psi_d
    pdd: list[Motion] = field(default_factory=list)
    u: list[Motion] = field(default_factory=list)
    w: list[V3] = field(default_factory=list)  # BC^T S: angular only
    x: list[Motion] = field(default_factory=list)
    y: list[Motion] = field(default_factory=list)


@dataclass
class IdDerivatives:
    """The traced partial derivatives of inverse dynamics at the state's (q, qd, qdd).

    Row-major flat lists. With n joints and nb = 6 for a floating base (else 0), rows
    are [base wrench [torque; force] (nb); tau (n)] (N m or N), as
    kindsl.algorithms.derivatives lays them out (its rnea_derivatives: the oracle):
      dtau_dq: (nb + n) x n, columns the joint positions;
      dtau_dqd: (nb + n) x (nb + n), columns [base velocity [angular; linear]; qd];
      M: (nb + n) x (nb + n) = dtau_dqdd, columns [base acceleration; qdd] (crba's M);
      dtau_dgravity: (nb + n) x 3, columns gravity's x, y, z in base coordinates: for a
        floating base -M[:, 3:6]; for a fixed one the same rows of the joints, -(IC_i
        S_i)'s linear part.
    The joints are the traced tree's (mimic joints included: the function builder's
    coupling reduces them). `pairs` lists (joint i, joint j) for j = i and each
    ancestor joint j of i, in the order traced; `operands` their vectors; `looped`, when
    traced for loops, the pairs of each kind of pair term (LOOP_KINDS) whose operands
    are loop-safe, traced as a loop sums them (dynamics.loop_safe)."""

    n: int
    nb: int
    dtau_dq: list[Num]
    dtau_dqd: list[Num]
    M: list[Num]
    dtau_dgravity: list[Num]
    pairs: list[tuple[int, int]]
    operands: PairOperands
    looped: dict[str, list[tuple[int, int]]] | None = None


# The pair terms by kind: (output, whether it is joint i's row (else ancestor j's),
# joint j's operand, joint i's operand) as 6- or 9-vectors, the operand of the ancestor
# first (a loop holds it in registers while it runs over the descendants).
Operand = Callable[[PairOperands, int], list[Num]]
LOOP_KINDS: dict[str, tuple[str, bool, Operand, Operand]] = {
    "dq": ("dtau_dq", True, lambda o, j: [*o.pdd[j][0], *o.pdd[j][1], *o.pd[j][0]],
           lambda o, i: [*o.u[i][0], *o.u[i][1], *o.w[i]]),
    "dqd": ("dtau_dqd", True, lambda o, j: [*o.pd2[j][0], *o.pd2[j][1], *o.s[j][0]],
            lambda o, i: [*o.u[i][0], *o.u[i][1], *o.w[i]]),
    "M": ("M", True, lambda o, j: [*o.s[j][0], *o.s[j][1]],
          lambda o, i: [*o.u[i][0], *o.u[i][1]]),
    "dq_up": ("dtau_dq", False, lambda o, j: [*o.s[j][0], *o.s[j][1]],
              lambda o, i: [*o.x[i][0], *o.x[i][1]]),
    "dqd_up": ("dtau_dqd", False, lambda o, j: [*o.s[j][0], *o.s[j][1]],
               lambda o, i: [*o.y[i][0], *o.y[i][1]]),
}


def _dot(a: list[Num], b: list[Num]) -> Num:
    """The pair terms' sum order: 3 at a time, ((0 + 1) + 2), the groups left to right
    (u . pdd + w . pd for 9: (u_ang . pdd_ang + u_lin . pdd_lin) + w . pd_ang)."""
    acc: Num = vec.dot((a[0], a[1], a[2]), (b[0], b[1], b[2]))
    for k in range(3, len(a), 3):
        acc = acc + vec.dot((a[k], a[k + 1], a[k + 2]), (b[k], b[k + 1], b[k + 2]))
    return acc


class _Pass:
    """One trace: per link (index 0: the base) the base-coordinate values the recursion
    shares; after `backward`, body, sym, mom and force are the subtree composites."""

    def __init__(self, sm: SymModel, st: State) -> None:
        self.sm, self.g, n = sm, sm.graph, sm.n
        self.kin = Kin(sm, st.q)
        self.qd = st.qd if st.qd is not None else [0.0] * n
        self.qdd = st.qdd if st.qdd is not None else [0.0] * n
        self.rot, self.pos, axes = base_frame_axes(sm, self.kin)
        self.s: list[Motion] = axes
        grav = st.gravity if st.gravity is not None else ZERO
        v0 = _motion(st.base_v) if st.base_v is not None else NOTHING
        a0 = _motion(st.base_a) if st.base_a is not None else NOTHING
        self.v: list[Motion] = [v0] + [NOTHING] * n
        self.a: list[Motion] = [(a0[0], vec.sub(a0[1], grav))] + [NOTHING] * n
        self.pd: list[Motion] = [NOTHING] * (n + 1)
        self.pdd: list[Motion] = [NOTHING] * (n + 1)
        self.body: list[Body] = []
        self.sym: list[M3] = []
        self.mom: list[Motion] = []
        self.force: list[Motion] = []
        self.fext = st.fext
        self.bodies = dynamic_bodies(sm)

    def forward(self, b: int) -> None:
        """Link b's velocity, acceleration, Psi_d, Psi_dd, and its body's inertia,
        momentum, force and BC block, all in base coordinates."""
        g = self.g
        with g.section(self.sm.link_name(b), "derivatives: forward pass"):
            if b > 0:
                i, p = b - 1, self.sm.joints[b - 1].parent
                s, vp, ap = self.s[b], self.v[p], self.a[p]
                self.pd[b] = crm(vp, s)
                self.pdd[b] = add(crm(ap, s), crm(vp, self.pd[b]))
                self.v[b] = add(vp, scaled(self.qd[i], s))
                self.a[b] = add(add(ap, scaled(self.qdd[i], s)), scaled(self.qd[i], self.pd[b]))
            bd, h, f, sym = self._body_terms(b)
            if self.fext is not None:
                fe = self._wrench(b)
                f = vec.sub(f[0], fe[0]), vec.sub(f[1], fe[1])
            self._hint_link(b, bd, h, f, sym)
            self.body.append(bd)
            self.sym.append(sym)
            self.mom.append(h)
            self.force.append(f)

    def _body_terms(self, b: int) -> tuple[Body, Motion, Motion, M3]:
        """Link b's body in base coordinates, its momentum h, force f (no f_ext) and BC
        block sym_k; a point mass at the link's origin (a prismatic leaf's regrouped
        body) in the closed forms of _point_mass."""
        bd, v, a = self.bodies[b], self.v[b], self.a[b]
        if b > 0 and _is_point_mass(bd):
            return _point_mass(bd.mass, self.pos[b], v, a)
        if b > 0:
            bd = bd.rotated(self.rot[b]).translated(self.pos[b])
        return _moving_body(bd, v, a)

    def _hint_link(self, b: int, bd: Body, h: Motion, f: Motion, sym: M3) -> None:
        """Names of link b's values that later sections read (base coordinates)."""
        g, link = self.g, self.sm.link_name(b)
        if b > 0:
            hint_motion(g, "S", link, self.s[b])
            hint_motion(g, "Psid", link, self.pd[b])
            hint_motion(g, "Psidd", link, self.pdd[b])
            for r in range(3):
                hint_vector(g, f"R_{link}_{'xyz'[r]}", self.rot[b][r])
            hint_vector(g, f"r_{link}", self.pos[b])
        hint_motion(g, "V", link, self.v[b])
        hint_motion(g, "A", link, self.a[b])
        hint_body(g, f"Ib_{link}", bd)
        hint_motion(g, "H", link, h, "nf")
        hint_motion(g, "F", link, f, "nf")
        hint_sym(g, f"B_{link}", sym)

    def _wrench(self, b: int) -> Motion:
        """The external wrench on link b in base coordinates, about the base origin."""
        assert self.fext is not None
        n, f = self.sm.local_wrench(b, self.fext[b])
        if b == 0:
            return n, f
        fw = vec.mv(self.rot[b], f)
        return vec.add(vec.mv(self.rot[b], n), vec.cross(self.pos[b], fw)), fw

    def backward(self) -> None:
        """The subtree composites, leaf to root."""
        for i in reversed(range(self.sm.n)):
            b, p = i + 1, self.sm.joints[i].parent
            with self.g.section(self.sm.link_name(b), "derivatives: composites"):
                self.body[p] = self.body[p] + self.body[b]
                self.sym[p] = vec.sym_m(vec.madd(self.sym[p], self.sym[b]))
                self.mom[p] = add(self.mom[p], self.mom[b])
                self.force[p] = add(self.force[p], self.force[b])
                parent = self.sm.link_name(p)
                hint_body(self.g, f"IC_{parent}", self.body[p])
                hint_sym(self.g, f"BC_{parent}", self.sym[p])
                hint_motion(self.g, "HC", parent, self.mom[p], "nf")
                hint_motion(self.g, "FC", parent, self.force[p], "nf")

    def bc(self, b: int, m: Motion) -> Motion:
        """BC_b m: [[sym - [h_ang]x, 0], [-2 [h_lin]x, 0]] m (m's angular part only)."""
        hn = self.mom[b][0]
        ang = vec.sub(vec.mv(self.sym[b], m[0]), vec.cross(hn, m[0]))
        return ang, vec.cross(m[0], self.hf2(b))

    def bct(self, b: int, s: Motion) -> V3:
        """BC_b^T s: its angular part (the linear one is zero)."""
        hn = self.mom[b][0]
        return vec.add(vec.add(vec.mv(self.sym[b], s[0]), vec.cross(hn, s[0])),
                       vec.cross(self.hf2(b), s[1]))

    def hf2(self, b: int) -> V3:
        """2 h_lin of b's subtree (made once: the graph shares it)."""
        return vec.scale(2.0, self.mom[b][1])

    def operands(self, b: int, ops: PairOperands) -> None:
        """Joint b - 1's vectors of the pair terms."""
        with self.g.section(self.sm.link_name(b), "derivatives: joint terms"):
            s, pd, ic = self.s[b], self.pd[b], self.body[b]
            pd2 = scaled(2.0, pd)
            sf = crf(s, self.force[b])
            ops.s.append(s)
            ops.pd.append(pd)
            ops.pd2.append(pd2)
            ops.pdd.append(self.pdd[b])
            ops.u.append(ic.apply(*s))
            ops.w.append(self.bct(b, s))
            ops.x.append(add(add(ic.apply(*self.pdd[b]), self.bc(b, pd)), sf))
            ops.y.append(add(ic.apply(*pd2), self.bc(b, s)))
            link = self.sm.link_name(b)
            hint_motion(self.g, "Psid2", link, pd2)
            hint_motion(self.g, "u", link, ops.u[-1], "nf")
            hint_vector(self.g, f"wS_{link}", ops.w[-1])
            hint_motion(self.g, "X", link, ops.x[-1], "nf")
            hint_motion(self.g, "Y", link, ops.y[-1], "nf")


def _moving_body(bd: Body, v: Motion, a: Motion) -> tuple[Body, Motion, Motion, M3]:
    """A body (base coordinates) moving with v, a: itself, its momentum h = I v, force
    f = I a + v x* h and BC block sym_k (the module's doc)."""
    (w, vl) = v
    h = bd.apply(w, vl)
    f = add(bd.apply(*a), crf(v, h))
    wt = vec.mm(vec.skew(w), bd.tensor)
    vc = vec.dot(vl, bd.h)
    sym = vec.sym_m(tuple(tuple(  # type: ignore[arg-type]
        wt[r][c] + wt[c][r] - (vl[r] * bd.h[c] + bd.h[r] * vl[c])
        + (2.0 * vc if r == c else 0.0) for c in range(3)) for r in range(3)))
    return bd, h, f, sym


def _is_point_mass(bd: Body) -> bool:
    """No tensor and no first moment about the link's origin (constants)."""
    return all(isinstance(x, float) and x == 0.0 for x in (*bd.h, *bd.tensor[0],
                                                           *bd.tensor[1], *bd.tensor[2]))


def _point_mass(m: Num, r: V3, v: Motion, a: Motion) -> tuple[Body, Motion, Motion, M3]:
    """A point mass m at r (base coordinates) moving with v, a: its body, h, f and sym_k
    from the point's velocity p = v_l + w x r and classical acceleration
    a_r = a_l + wd x r + w x p: h = (r x m p, m p), f = (r x m a_r, m a_r) and, with
    T = m (r.r 1 - r r^T) and c = m r, sym_k = 2 (m p . r) 1 - m p r^T - r (m p)^T
    (W T + (W T)^T = -m ((w x r) r^T + r (w x r)^T) and v_l . r = p . r).

    A specialisation of _moving_body (the general path: the point's zero inertia moved
    to r and applied), for fewer operations: panda's finger 117 instead of 215, its
    inverse dynamics derivatives 6199 instead of 6395; test_codegen_id_derivatives_ops
    checks that the two give the same values."""
    (w, vl), (wd, al) = v, a
    pv = vec.add(vl, vec.cross(w, r))
    mp = vec.scale(m, pv)
    ma = vec.scale(m, vec.add(vec.add(al, vec.cross(wd, r)), vec.cross(w, pv)))
    mr = vec.scale(m, r)
    e = [mp[k] * r[k] for k in range(3)]
    sq = [mr[k] * r[k] for k in range(3)]

    def others(x: list[Num], k: int) -> Num:
        return x[(k + 1) % 3] + x[(k + 2) % 3]

    tensor = vec.sym_m(tuple(tuple(  # type: ignore[arg-type]
        others(sq, k) if k == c else -(mr[k] * r[c]) for c in range(3)) for k in range(3)))
    sym = vec.sym_m(tuple(tuple(  # type: ignore[arg-type]
        2.0 * others(e, k) if k == c else -(mp[k] * r[c] + r[k] * mp[c])
        for c in range(3)) for k in range(3)))
    return Body(m, mr, tensor), (vec.cross(r, mp), mp), (vec.cross(r, ma), ma), sym


def _motion(x: Sequence[Num]) -> Motion:
    return (x[0], x[1], x[2]), (x[3], x[4], x[5])


def id_derivatives(sm: SymModel, st: State, loops: bool = False) -> IdDerivatives:
    """dtau_dq, dtau_dqd, M and dtau_dgravity (IdDerivatives) traced into sm's graph at
    st's q, qd, qdd (any of them IR nodes: forward dynamics passes its qdd), gravity,
    base velocity and acceleration (both given: a floating base; neither: a fixed one)
    and f_ext (st.fext, or none); `loops`: the pair terms traced for loops (`looped`)."""
    n, nb = sm.n, 6 if st.base_v is not None else 0
    ps = _Pass(sm, st)
    for b in range(n + 1):
        ps.forward(b)
    ps.backward()
    ops = PairOperands()
    for b in range(1, n + 1):
        ps.operands(b, ops)
    d = IdDerivatives(n, nb, [0.0] * ((nb + n) * n), [0.0] * (nb + n) ** 2,
                      [0.0] * (nb + n) ** 2, [0.0] * ((nb + n) * 3), [], ops,
                      {k: [] for k in LOOP_KINDS} if loops else None)
    for i in range(n):
        _pair_terms(sm, d, i)
    if nb:
        _base_terms(ps, d)
    _gravity_terms(d)
    return d


def _pair_terms(sm: SymModel, d: IdDerivatives, i: int) -> None:
    """Joint i's row and column entries with each joint j from i up to the root."""
    g, nb, n = sm.graph, d.nb, d.n
    nv = nb + n
    sizes = {"dtau_dq": n, "dtau_dqd": nv, "M": nv}
    targets = {"dtau_dq": d.dtau_dq, "dtau_dqd": d.dtau_dqd, "M": d.M}
    offsets = {"dtau_dq": 0, "dtau_dqd": nb, "M": nb}
    j = i
    with g.section(sm.link_name(i + 1), "derivatives: pair terms"):
        while j >= 0:
            d.pairs.append((i, j))
            for kind, (out, row_i, left, right) in LOOP_KINDS.items():
                if not row_i and j == i:
                    continue
                lv, rv = left(d.operands, j), right(d.operands, i)
                entries = None if d.looped is None else d.looped[kind]
                looped = entries is not None and loop_safe(lv, rv)
                if entries is not None and looped:
                    entries.append((i, j))
                with g.exact() if looped else nullcontext():
                    x = _dot(rv, lv)
                r, c = (i, j) if row_i else (j, i)
                r, c = nb + r, offsets[out] + c
                targets[out][r * sizes[out] + c] = x
                if out == "M":
                    targets[out][c * nv + r] = x
            j = sm.joints[j].parent - 1


def _base_terms(ps: _Pass, d: IdDerivatives) -> None:
    """A floating base's rows (its wrench), velocity columns and block of M."""
    g, ops, n, nv = ps.g, d.operands, d.n, d.nb + d.n
    v0 = ps.v[0]
    with g.section(ps.sm.link_name(0), "derivatives: base terms"):
        for i in range(n):
            x, y, u = (*ops.x[i][0], *ops.x[i][1]), (*ops.y[i][0], *ops.y[i][1]), \
                (*ops.u[i][0], *ops.u[i][1])
            for r in range(6):
                d.dtau_dq[r * n + i] = x[r]
                d.dtau_dqd[r * nv + 6 + i] = y[r]
                d.M[r * nv + 6 + i] = d.M[(6 + i) * nv + r] = u[r]
            vu = crf(v0, ops.u[i])
            row = (*vec.sub(ops.w[i], vu[0]), *vec.neg(vu[1]))
            for m in range(6):
                d.dtau_dqd[(6 + i) * nv + m] = row[m]
        mb = ps.body[0].matrix()
        for c in range(6):
            e = _motion([1.0 if k == c else 0.0 for k in range(6)])
            col = add(ps.bc(0, e), ps.body[0].apply(*crm(v0, e)))
            for r, v in enumerate((*col[0], *col[1])):
                d.dtau_dqd[r * nv + c] = v
            for r in range(6):
                d.M[r * nv + c] = mb[r][c]


def _gravity_terms(d: IdDerivatives) -> None:
    """dtau_dgravity: gravity is the base's linear acceleration negated, so -M[:, 3:6]
    (a joint's row: its composite force u's linear part, a fixed base's too)."""
    nv = d.nb + d.n
    for r in range(nv):
        for k in range(3):
            x = d.M[r * nv + 3 + k] if r < d.nb else d.operands.u[r - d.nb][1][k]
            d.dtau_dgravity[r * 3 + k] = -x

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
(W = [w_k]x, T, c the body's tensor and first moment, vl its linear velocity): BC only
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

from dataclasses import dataclass, field

from kindsl.codegen import vec
from kindsl.codegen.dynamics import State, base_frame_axes, dynamic_bodies
from kindsl.codegen.inertia import Body
from kindsl.codegen.kinematics import Kin
from kindsl.codegen.symbolic import SymModel
from kindsl.codegen.vec import M3, V3, ZERO
from kindsl.ir.graph import Num

Motion = tuple[V3, V3]  # (angular, linear): a spatial motion or force, base coordinates
NOTHING: Motion = (ZERO, ZERO)


def crm(v: Motion, u: Motion) -> Motion:
    """v x u, the motion cross product."""
    return vec.cross(v[0], u[0]), vec.add(vec.cross(v[0], u[1]), vec.cross(v[1], u[0]))


def crf(v: Motion, f: Motion) -> Motion:
    """v x* f, the force cross product."""
    return vec.add(vec.cross(v[0], f[0]), vec.cross(v[1], f[1])), vec.cross(v[0], f[1])


def add(a: Motion, b: Motion) -> Motion:
    return vec.add(a[0], b[0]), vec.add(a[1], b[1])


def scaled(s: Num, a: Motion) -> Motion:
    return vec.scale(s, a[0]), vec.scale(s, a[1])


def dot6(a: Motion, b: Motion) -> Num:
    """a . b as the pair terms sum it: (angular) + (linear), each in order."""
    return vec.dot(a[0], b[0]) + vec.dot(a[1], b[1])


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
      dtau_dgravity: (nb + n) x 3 = -M[:, nb - 3:nb] for a floating base (gravity in base
        coordinates); for a fixed base, the same from the joints' composite forces.
    The joints are the traced tree's (mimic joints included: the function builder's
    coupling reduces them). `pairs` lists (joint i, joint j) for j = i and each
    ancestor joint j of i, in the order traced; `operands` their vectors."""

    n: int
    nb: int
    dtau_dq: list[Num]
    dtau_dqd: list[Num]
    M: list[Num]
    dtau_dgravity: list[Num]
    pairs: list[tuple[int, int]]
    operands: PairOperands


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
            bd = self.bodies[b]
            if b > 0:
                bd = bd.rotated(self.rot[b]).translated(self.pos[b])
            (w, vl), a = self.v[b], self.a[b]
            h = bd.apply(w, vl)
            f = add(bd.apply(*a), crf(self.v[b], h))
            if self.fext is not None:
                fe = self._wrench(b)
                f = vec.sub(f[0], fe[0]), vec.sub(f[1], fe[1])
            wt = vec.mm(vec.skew(w), bd.tensor)
            vc = vec.dot(vl, bd.h)
            sym = vec.sym_m(tuple(tuple(  # type: ignore[arg-type]
                wt[r][c] + wt[c][r] - (vl[r] * bd.h[c] + bd.h[r] * vl[c])
                + (2.0 * vc if r == c else 0.0) for c in range(3)) for r in range(3)))
            self.body.append(bd)
            self.sym.append(sym)
            self.mom.append(h)
            self.force.append(f)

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

    def bc(self, b: int, m: Motion) -> Motion:
        """BC_b m: [[sym - [h_ang]x, 0], [-2 [h_lin]x, 0]] m (m's angular part only)."""
        hn, hf = self.mom[b]
        ang = vec.sub(vec.mv(self.sym[b], m[0]), vec.cross(hn, m[0]))
        return ang, vec.scale(-2.0, vec.cross(hf, m[0]))

    def bct(self, b: int, s: Motion) -> V3:
        """BC_b^T s: its angular part (the linear one is zero)."""
        hn, hf = self.mom[b]
        return vec.add(vec.add(vec.mv(self.sym[b], s[0]), vec.cross(hn, s[0])),
                       vec.scale(2.0, vec.cross(hf, s[1])))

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


def _motion(x: list[Num]) -> Motion:
    return (x[0], x[1], x[2]), (x[3], x[4], x[5])


def id_derivatives(sm: SymModel, st: State) -> IdDerivatives:
    """dtau_dq, dtau_dqd, M and dtau_dgravity (IdDerivatives) traced into sm's graph at
    st's q, qd, qdd (any of them IR nodes: forward dynamics passes its qdd), gravity,
    base velocity and acceleration (both given: a floating base; neither: a fixed one)
    and f_ext (st.fext, or none)."""
    n, nb = sm.n, 6 if st.base_v is not None else 0
    ps = _Pass(sm, st)
    for b in range(n + 1):
        ps.forward(b)
    ps.backward()
    ops = PairOperands()
    for b in range(1, n + 1):
        ps.operands(b, ops)
    d = IdDerivatives(n, nb, [0.0] * ((nb + n) * n), [0.0] * (nb + n) ** 2,
                      [0.0] * (nb + n) ** 2, [0.0] * ((nb + n) * 3), [], ops)
    for i in range(n):
        _pair_terms(sm, d, i)
    if nb:
        _base_terms(ps, d)
    _gravity_terms(d)
    return d


def _pair_terms(sm: SymModel, d: IdDerivatives, i: int) -> None:
    """Joint i's row and column entries with each joint j from i up to the root."""
    g, ops, nb, n = sm.graph, d.operands, d.nb, d.n
    nv = nb + n
    u, w = ops.u[i], ops.w[i]
    j = i
    with g.section(sm.link_name(i + 1), "derivatives: pair terms"):
        while j >= 0:
            d.pairs.append((i, j))
            r, c = nb + i, nb + j
            d.dtau_dq[r * n + j] = dot6(u, ops.pdd[j]) + vec.dot(w, ops.pd[j][0])
            d.dtau_dqd[r * nv + c] = dot6(u, ops.pd2[j]) + vec.dot(w, ops.s[j][0])
            d.M[r * nv + c] = d.M[c * nv + r] = dot6(u, ops.s[j])
            if j != i:
                d.dtau_dq[c * n + i] = dot6(ops.s[j], ops.x[i])
                d.dtau_dqd[c * nv + r] = dot6(ops.s[j], ops.y[i])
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
            e = [0.0] * 6
            e[c] = 1.0
            col = add(ps.bc(0, _motion(e)), ps.body[0].apply(*crm(v0, _motion(e))))
            for r, x in enumerate((*col[0], *col[1])):
                d.dtau_dqd[r * nv + c] = x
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

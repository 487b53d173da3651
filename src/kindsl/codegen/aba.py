"""Forward dynamics by the articulated-body algorithm (RBDA table 7.1), for tracing.

Spatial vectors are pairs of 3-vectors (angular, linear); a spatial inertia is
three blocks (A, B, C) of [[A, B], [B^T, C]], so the joint-axis zeros of every
product fold away block by block. Gravity is a fictitious base acceleration;
a floating base's true acceleration is the free-fall one plus gravity.
"""

from __future__ import annotations

from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.dynamics import REV, Kin, dynamic_bodies, ltl, ltl_solve
from kindsl.codegen.inertia import Body
from kindsl.codegen.model import SymModel
from kindsl.codegen.vec import M3, V3, ZERO

Blocks = tuple[M3, M3, M3]


def _skew(r: V3) -> M3:
    return ((0.0, -r[2], r[1]), (r[2], 0.0, -r[0]), (-r[1], r[0], 0.0))


def _madd(a: M3, b: M3, sign: float = 1.0) -> M3:
    """a + b, or a - b with sign -1."""
    if sign == 1.0:
        return tuple(tuple(a[i][j] + b[i][j] for j in range(3))  # type: ignore[return-value]
                     for i in range(3))
    return tuple(tuple(a[i][j] - b[i][j] for j in range(3))  # type: ignore[return-value]
                 for i in range(3))


def _outer(a: V3, b: V3, s: Any) -> M3:
    sa = vec.scale(s, a)
    return tuple(tuple(sa[i] * b[j] for j in range(3)) for i in range(3))  # type: ignore[return-value]


def _rot(kin: Kin, i: int, m: M3, sym: bool) -> M3:
    """Q m Q^T with Q = R(parent <- child) = R Rz(q)."""
    jd = kin.sm.joints[i]
    if jd.kind is REV:
        c, s = kin.cs[i]
        if sym:
            m = vec.rz_m(c, s, m)
        else:
            cols = tuple(vec.rz(c, s, (m[0][j], m[1][j], m[2][j])) for j in range(3))
            m = tuple(vec.rz(c, s, (cols[0][k], cols[1][k], cols[2][k]))  # type: ignore[assignment]
                      for k in range(3))
    out = vec.mm(vec.mm(jd.rot, m), vec.transpose(jd.rot))
    return vec.sym_m(out) if sym else out


def _to_parent(kin: Kin, i: int, blk: Blocks) -> Blocks:
    a, b, c = _rot(kin, i, blk[0], True), _rot(kin, i, blk[1], False), _rot(kin, i, blk[2], True)
    rx = _skew(kin.origin(i))
    brx = vec.mm(b, rx)
    rxc = vec.mm(rx, c)
    a_p = _madd(_madd(a, brx, -1.0), vec.transpose(brx), -1.0)  # - B rx + rx B^T = -(B rx + ..)
    a_p = _madd(a_p, vec.mm(rxc, rx), -1.0)
    return vec.sym_m(a_p), _madd(b, rxc), vec.sym_m(c)


def _apply(blk: Blocks, w: V3, v: V3) -> tuple[V3, V3]:
    a, b, c = blk
    return vec.add(vec.mv(a, w), vec.mv(b, v)), vec.add(vec.mtv(b, w), vec.mv(c, v))


def _null_axis(ka: Blocks, revolute: bool) -> Blocks:
    """The projected inertia Ia - U U^T / D with its joint-axis row and column set to the
    exact zeros they are: (Ia - U U^T / D) S = U - U (S^T U) / D = 0, as S^T U = D.
    Traced, they would be rounding noise (D - D D / D) that every transform to the
    parent carries; as zeros they fold away."""
    a, b, c = ka

    def cut(m: M3) -> M3:  # row and column 2 zeroed
        return ((m[0][0], m[0][1], 0.0), (m[1][0], m[1][1], 0.0), (0.0, 0.0, 0.0))

    if revolute:  # S = angular z: A's row and column 2, B's row 2
        a, b = cut(a), (b[0], b[1], (0.0, 0.0, 0.0))
    else:  # S = linear z: B's column 2, C's row and column 2
        b = ((b[0][0], b[0][1], 0.0), (b[1][0], b[1][1], 0.0), (b[2][0], b[2][1], 0.0))
        c = cut(c)
    return vec.sym_m(a), b, vec.sym_m(c)


def _blocks(bd: Body) -> Blocks:
    m = bd.mass
    return bd.tensor, _skew(bd.h), ((m, 0.0, 0.0), (0.0, m, 0.0), (0.0, 0.0, m))


def forward_dynamics_aba(sm: SymModel, q: list[Any], qd: list[Any], tau: list[Any],
                         gravity: V3, base_v: list[Any] | None = None,
                         fext: list[list[Any]] | None = None) -> tuple[list[Any], list[Any]]:
    """(base spatial acceleration (floating; else []), qdd)."""
    g = sm.graph
    n = sm.n
    kin = Kin(sm, q)
    floating = base_v is not None
    bodies = dynamic_bodies(sm)
    w: list[V3] = [ZERO] * (n + 1)
    v: list[V3] = [ZERO] * (n + 1)
    cw: list[V3] = [ZERO] * (n + 1)
    cv: list[V3] = [ZERO] * (n + 1)
    ia: list[Blocks] = [_blocks(bd) for bd in bodies]
    pn: list[V3] = [ZERO] * (n + 1)
    pf: list[V3] = [ZERO] * (n + 1)

    def bias(b: int) -> None:
        hn, hf = _apply(ia[b], w[b], v[b])
        pn[b] = vec.add(vec.cross(w[b], hn), vec.cross(v[b], hf))
        pf[b] = vec.cross(w[b], hf)
        if fext is not None:
            fn, ff = sm.local_wrench(b, fext[b])
            pn[b] = vec.sub(pn[b], fn)
            pf[b] = vec.sub(pf[b], ff)

    if floating:
        assert base_v is not None
        w[0], v[0] = tuple(base_v[:3]), tuple(base_v[3:])
        with g.section(sm.link_name(0), "articulated bias"):
            bias(0)
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        with g.section(sm.link_name(b), "ABA velocities"):
            r = kin.origin(i)
            wb = kin.to_child(i, w[p])
            vb = kin.to_child(i, vec.sub(v[p], vec.cross(r, w[p])))
            z = (0.0, 0.0, qd[i])
            if jd.kind is REV:
                w[b] = vec.add(wb, z)
                v[b] = vb
                cw[b], cv[b] = vec.cross(w[b], z), vec.cross(v[b], z)
            else:
                w[b] = wb
                v[b] = vec.add(vb, z)
                cw[b], cv[b] = ZERO, vec.cross(w[b], z)
            bias(b)
    un: list[V3] = [ZERO] * (n + 1)
    uf: list[V3] = [ZERO] * (n + 1)
    dinv: list[Any] = [0.0] * (n + 1)
    u: list[Any] = [0.0] * (n + 1)
    for i in reversed(range(n)):
        b, p = i + 1, sm.joints[i].parent
        with g.section(sm.link_name(b), "articulated inertia"):
            a_, b_, c_ = ia[b]
            if sm.joints[i].kind is REV:
                un[b] = (a_[0][2], a_[1][2], a_[2][2])
                uf[b] = (b_[2][0], b_[2][1], b_[2][2])
                d, s_p = a_[2][2], pn[b][2]
            else:
                un[b] = (b_[0][2], b_[1][2], b_[2][2])
                uf[b] = (c_[0][2], c_[1][2], c_[2][2])
                d, s_p = c_[2][2], pf[b][2]
            dinv[b] = 1.0 / g.pivot(i + 1 + (6 if floating else 0), d)  # M's row
            u[b] = tau[i] - s_p
            if p == 0 and not floating:
                continue
            ka = (_madd(a_, _outer(un[b], un[b], dinv[b]), -1.0),
                  _madd(b_, _outer(un[b], uf[b], dinv[b]), -1.0),
                  _madd(c_, _outer(uf[b], uf[b], dinv[b]), -1.0))
            ka = _null_axis(ka, sm.joints[i].kind is REV)
            an, af = _apply(ka, cw[b], cv[b])
            ud = u[b] * dinv[b]
            qn = vec.add(vec.add(pn[b], an), vec.scale(ud, un[b]))
            qf = vec.add(vec.add(pf[b], af), vec.scale(ud, uf[b]))
            tp = _to_parent(kin, i, ka)
            ia[p] = (vec.sym_m(_madd(ia[p][0], tp[0])), _madd(ia[p][1], tp[1]),
                     vec.sym_m(_madd(ia[p][2], tp[2])))
            fp = kin.to_parent(i, qf)
            pf[p] = vec.add(pf[p], fp)
            pn[p] = vec.add(pn[p], vec.add(kin.to_parent(i, qn), vec.cross(kin.origin(i), fp)))
    aw: list[V3] = [ZERO] * (n + 1)
    av: list[V3] = [ZERO] * (n + 1)
    base_a: list[Any] = []
    if floating:
        with g.section(sm.link_name(0), "base acceleration"):
            a_, b_, c_ = ia[0]
            mat = [[*a_[r], *b_[r]] for r in range(3)] + \
                [[b_[0][r], b_[1][r], b_[2][r], *c_[r]] for r in range(3)]
            sol = ltl_solve(ltl(mat, g), [-x for x in (*pn[0], *pf[0])], g)
            aw[0], av[0] = tuple(sol[:3]), tuple(sol[3:])
            base_a = [*aw[0], *vec.add(av[0], gravity)]
    else:
        av[0] = vec.neg(gravity)
    qdd: list[Any] = [0.0] * n
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        with g.section(sm.link_name(b), "ABA accelerations"):
            r = kin.origin(i)
            a_w = vec.add(kin.to_child(i, aw[p]), cw[b])
            a_v = vec.add(kin.to_child(i, vec.sub(av[p], vec.cross(r, aw[p]))), cv[b])
            qdd[i] = (u[b] - vec.dot(un[b], a_w) - vec.dot(uf[b], a_v)) * dinv[b]
            if jd.kind is REV:
                a_w = (a_w[0], a_w[1], a_w[2] + qdd[i])
            else:
                a_v = (a_v[0], a_v[1], a_v[2] + qdd[i])
            aw[b], av[b] = a_w, a_v
    return base_a, qdd

"""The dynamics algorithms written for tracing: 3-vector Newton-Euler, CRBA, L^T L.

Same conventions and results as kindsl.algorithms (the reference, checked in
tests), organised for few operations once traced: the constant tree rotation
and the joint's own rotation about z are applied one after the other; the
Newton-Euler recursion uses classical accelerations (no linear velocities
needed for revolute joints) and the matrix U = [w']x + [w]x[w]x once per
link; every zero is a Python 0.0 that folds away.

Vectors of a link are in that link's frame; spatial vectors are [angular;
linear]; a floating base's velocity and acceleration are in base coordinates.
"""

from __future__ import annotations

from contextlib import nullcontext
from dataclasses import dataclass
from functools import partial
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.inertia import Body
from kindsl.codegen.kinematics import Kin
from kindsl.codegen.symbolic import JointData, SymModel
from kindsl.codegen.vec import M3, V3, ZERO
from kindsl.ir import Graph
from kindsl.ir.graph import Num

REGROUP = True  # regroup inertial parameters (see regrouped_bodies); False: the plain form
JOINT_FRAME_LEAVES = True  # axisymmetric revolute leaves in their joint frame


@dataclass
class State:
    """The symbolic inputs of one function (None where the function has none)."""

    q: list[Num]
    qd: list[Num] | None = None
    qdd: list[Num] | None = None
    tau: list[Num] | None = None  # joint forces: an input of forward dynamics only
    gravity: V3 | None = None
    base_v: list[Num] | None = None  # [w; v] of the floating base, base coordinates
    base_a: list[Num] | None = None  # its spatial acceleration
    fext: list[list[Num]] | None = None  # per link (base first), [n; f] in link coordinates


def _u_matrix(w: V3, wd: V3) -> M3:
    """U = [wd]x + [w]x[w]x, so that U r = wd x r + w x (w x r)."""
    w00, w11, w22 = w[0] * w[0], w[1] * w[1], w[2] * w[2]
    w01, w02, w12 = w[0] * w[1], w[0] * w[2], w[1] * w[2]
    return ((-(w11 + w22), w01 - wd[2], w02 + wd[1]),
            (w01 + wd[2], -(w00 + w22), w12 - wd[0]),
            (w02 - wd[1], w12 + wd[0], -(w00 + w11)))


def hint_vector(g: Graph, prefix: str, v: V3, suffix: str = "") -> None:
    """Hint a 3-vector's components prefix_x, prefix_y, prefix_z (see Graph.hint)."""
    for k, comp in enumerate("xyz"):
        g.hint(v[k], f"{prefix}_{comp}{suffix}")


def _hint_u(g: Graph, link: str, w: V3, u: M3) -> None:
    """Hint U's entries and the products w_i w_j that U and w x (I w) share: the child's
    forward pass and the backward pass read them too."""
    for r in range(3):  # the products first: an entry that is one is named as one
        for c in range(r, 3):
            g.hint(w[r] * w[c], f"ww_{link}_{'xyz'[r]}{'xyz'[c]}")
    for r in range(3):
        for c in range(3):
            g.hint(u[r][c], f"U_{link}_{'xyz'[r]}{'xyz'[c]}")


def hint_body(g: Graph, prefix: str, bd: Body) -> None:
    """Hint an inertia's mass prefix_m, first moment prefix_h_x and tensor prefix_xy."""
    g.hint(bd.mass, f"{prefix}_m")
    hint_vector(g, f"{prefix}_h", bd.h)
    for r in range(3):
        for c in range(r, 3):
            g.hint(bd.tensor[r][c], f"{prefix}_{'xyz'[r]}{'xyz'[c]}")


def _gyro(t: M3, w: V3) -> V3:
    """w x (I w) as combinations of the products w_i w_j, which U already needs."""
    w00, w11, w22 = w[0] * w[0], w[1] * w[1], w[2] * w[2]
    w01, w02, w12 = w[0] * w[1], w[0] * w[2], w[1] * w[2]
    return (t[0][2] * w01 - t[0][1] * w02 + (t[2][2] - t[1][1]) * w12 + t[1][2] * (w11 - w22),
            t[0][1] * w12 - t[1][2] * w01 + (t[0][0] - t[2][2]) * w02 + t[0][2] * (w22 - w00),
            t[1][2] * w02 - t[0][2] * w12 + (t[1][1] - t[0][0]) * w01 + t[0][1] * (w00 - w11))


def _axisymmetric(bd: Body) -> bool:
    """Inertia that a rotation about z leaves unchanged (constants only)."""
    t = bd.tensor
    vals = (t[0][0], t[1][1], t[0][1], t[0][2], t[1][2])
    if not all(isinstance(x, float) for x in vals):
        return False
    return t[0][0] == t[1][1] and t[0][1] == t[0][2] == t[1][2] == 0.0


def dynamic_bodies(sm: SymModel) -> list[Body]:
    """The inertial parameters the dynamics functions use (see regrouped_bodies)."""
    if sm.dyn_bodies is not None:
        return sm.dyn_bodies
    return regrouped_bodies(sm) if REGROUP else list(sm.bodies)


def inverse_dynamics(sm: SymModel, st: State, bodies: list[Body] | None = None
                     ) -> tuple[list[Num], list[Num]]:
    """Newton-Euler: (base wrench [n; f] in base coordinates, joint forces tau).

    The base wrench is that of the base body plus everything it carries, for a
    floating base moving with st.base_v, st.base_a (fixed base: at rest).
    """
    ne = _NewtonEuler(sm, st, dynamic_bodies(sm) if bodies is None else bodies)
    ne.base()
    for i, jd in enumerate(sm.joints):
        ne.forward(i, jd)
    tau = ne.backward()
    return [*ne.nn[0], *ne.f[0]], tau


class _NewtonEuler:
    """One trace of inverse_dynamics: the per-link values its passes share (index 0: the
    base). Vectors of a link are in its frame."""

    def __init__(self, sm: SymModel, st: State, bodies: list[Body]) -> None:
        n = sm.n
        self.sm, self.st, self.g, self.bodies = sm, st, sm.graph, bodies
        self.kin = Kin(sm, st.q)
        self.qd = st.qd if st.qd is not None else [0.0] * n
        self.qdd = st.qdd if st.qdd is not None else [0.0] * n
        self.w: list[V3] = [ZERO] * (n + 1)
        self.wd: list[V3] = [ZERO] * (n + 1)
        self.ad: list[V3] = [ZERO] * (n + 1)  # classical acceleration of the origin, minus g
        # body forces in link frames: F = m a + U h, N = I wd + w x (I w) + h x a, each made
        # right after its link's velocities (which then die early: fewer values live at once)
        self.f: list[V3] = [ZERO] * (n + 1)
        self.nn: list[V3] = [ZERO] * (n + 1)
        # A rotating leaf is evaluated in its joint frame (before the joint's rotation): its
        # velocities need no rotation and its forces reach the parent through R alone; its
        # inertia turns instead, which costs nothing when it is symmetric about the axis.
        parents = {jd.parent for jd in sm.joints}
        self.jf = [b > 0 and b not in parents and sm.joints[b - 1].model.rotates
                   and JOINT_FRAME_LEAVES and _axisymmetric(bodies[b]) for b in range(n + 1)]

    def body_force(self, b: int) -> None:
        bd, w, wd, ad, st = self.bodies[b], self.w, self.wd, self.ad, self.st
        with self.g.section(self.sm.link_name(b), "body force"):
            if self.jf[b]:  # in the joint frame: the body turned back by the joint
                jm, cs = self.sm.joints[b - 1].model, self.kin.cs[b - 1]
                bd = Body(bd.mass, jm.to_joint(cs, bd.h), bd.tensor)
            u = _u_matrix(w[b], wd[b])
            link = self.sm.link_name(b)
            _hint_u(self.g, link, w[b], u)
            self.f[b] = vec.add(vec.scale(bd.mass, ad[b]), vec.mv(u, bd.h))
            self.nn[b] = vec.add(vec.add(vec.mv(bd.tensor, wd[b]), _gyro(bd.tensor, w[b])),
                                 vec.cross(bd.h, ad[b]))
            hint_vector(self.g, f"f_{link}", self.f[b], "_body")
            hint_vector(self.g, f"n_{link}", self.nn[b], "_body")
            if st.fext is not None:
                fn, ff = self.sm.local_wrench(b, st.fext[b])
                if self.jf[b]:
                    fn, ff = jm.to_joint(cs, fn), jm.to_joint(cs, ff)
                self.nn[b] = vec.sub(self.nn[b], fn)
                self.f[b] = vec.sub(self.f[b], ff)

    def base(self) -> None:
        st, vl0 = self.st, ZERO
        grav = st.gravity if st.gravity is not None else ZERO
        with self.g.section(self.sm.link_name(0), "forward pass"):
            if st.base_v is not None:
                self.w[0], vl0 = _split(st.base_v)
            if st.base_a is not None:
                self.wd[0], self.ad[0] = _split(st.base_a)
            wxv = vec.cross(self.w[0], vl0)
            hint_vector(self.g, f"wxv_{self.sm.link_name(0)}", wxv)
            self.ad[0] = vec.add(self.ad[0], wxv)  # spatial to classical
            self.ad[0] = vec.sub(self.ad[0], grav)
        if st.base_v is not None or st.base_a is not None:
            self.body_force(0)

    def forward(self, i: int, jd: JointData) -> None:
        b, p = i + 1, jd.parent
        name = self.sm.link_name(b)
        kin, w, wd, ad, g = self.kin, self.w, self.wd, self.ad, self.g
        with g.section(name, "forward pass"):
            r = kin.origin(i)
            to_b = kin.to_joint if self.jf[b] else kin.to_child
            wp = to_b(i, w[p])
            w[b], wd[b] = jd.model.rnea_rates(wp, partial(to_b, i, wd[p]), self.qd[i],
                                              self.qdd[i])
            u = _u_matrix(w[p], wd[p])
            ur = vec.mv(u, r)  # what the parent's rotation adds at the origin
            at_origin = vec.add(ad[p], ur)  # the parent's frame
            hint_vector(g, f"a_{name}", at_origin, f"_{self.sm.link_name(p)}")
            hint_vector(g, f"Ur_{name}", ur)
            a = to_b(i, at_origin)
            ad[b] = jd.model.rnea_accel(a, w[b], self.qd[i], self.qdd[i])
            for nm, x in (("w", w[b]), ("wd", wd[b]), ("a", ad[b])):
                for k, comp in enumerate("xyz"):
                    g.label(x[k], f"{nm}_{name}_{comp}")
        self.body_force(b)

    def backward(self) -> list[Num]:
        sm, kin, f, nn, st = self.sm, self.kin, self.f, self.nn, self.st
        tau: list[Num] = [0.0] * sm.n
        last: dict[int, int] = {}  # parent -> its child added last (the first in order)
        for i in reversed(range(sm.n)):
            last[sm.joints[i].parent] = i + 1
        for i in reversed(range(sm.n)):
            b, p = i + 1, sm.joints[i].parent
            name = sm.link_name(b)
            with self.g.section(name, "backward pass"):
                for k, comp in enumerate("xyz"):
                    self.g.label(f[b][k], f"f_{name}_{comp}")
                    self.g.label(nn[b][k], f"n_{name}_{comp}")
                tau[i] = sm.joints[i].model.project(nn[b], f[b])
                if p == 0 and st.base_v is None and st.base_a is None:
                    continue
                up = kin.from_joint if self.jf[b] else kin.to_parent
                fp = up(i, f[b])
                np_ = vec.add(up(i, nn[b]), vec.cross(kin.origin(i), fp))
                parent = sm.link_name(p)  # the child's wrench in its parent's frame
                hint_vector(self.g, f"f_{name}", fp, f"_{parent}")
                hint_vector(self.g, f"n_{name}", np_, f"_{parent}")
                f[p] = vec.add(f[p], fp)
                nn[p] = vec.add(nn[p], np_)
                # the parent's wrench so far: its body's and its children's from the last
                # one down to this one (the first added last: the whole)
                more = "" if last[p] == b else f"_with_{name}"
                hint_vector(self.g, f"f_{parent}", f[p], more)
                hint_vector(self.g, f"n_{parent}", nn[p], more)
        return tau


def _split(x: list[Num]) -> tuple[V3, V3]:
    """A spatial 6-vector's (angular, linear) parts."""
    return (x[0], x[1], x[2]), (x[3], x[4], x[5])


def free_base_dynamics(sm: SymModel, st: State) -> tuple[list[Num], list[Num]]:
    """Inverse dynamics with no wrench on a floating base: (the base acceleration the
    joints' motion causes, the joint forces)."""
    g = sm.graph
    p0, tau0 = inverse_dynamics(sm, st)
    kin = Kin(sm, st.q)
    ic = composite_bodies(sm, kin)
    with g.section(sm.link_name(0), "base acceleration"):
        a0 = ic[0].solve([-x for x in p0])
    # the base's acceleration seen by each link, and what its subtree needs for it
    w0, v0 = _split(a0)
    aw: list[V3] = [w0] + [ZERO] * sm.n
    av: list[V3] = [v0] + [ZERO] * sm.n
    tau = []
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        with g.section(sm.link_name(b), "joint force"):
            aw[b] = kin.to_child(i, aw[p])
            av[b] = kin.to_child(i, vec.sub(av[p], vec.cross(kin.origin(i), aw[p])))
            hint_vector(g, f"wd0_{sm.link_name(b)}", aw[b])  # the base's, at the link
            hint_vector(g, f"a0_{sm.link_name(b)}", av[b])
            fn, ff = ic[b].apply(aw[b], av[b])
            tau.append(tau0[i] + jd.model.project(fn, ff))
    return a0, tau


def crba_rhs(tau: list[Num], h: list[Num], wrench: list[Num] | None) -> list[Num]:
    """M x = rhs for forward dynamics: tau - h, a floating base's -wrench first."""
    rhs = [tj - hj for tj, hj in zip(tau, h, strict=True)]
    return rhs if wrench is None else [-x for x in wrench] + rhs


def composite_bodies(sm: SymModel, kin: Kin) -> list[Body]:
    """Composite inertia of each link's subtree, in that link's frame (index 0: the base)."""
    g = sm.graph
    bodies = dynamic_bodies(sm)
    ic = list(bodies)
    for i in reversed(range(sm.n)):
        b, p = i + 1, sm.joints[i].parent
        with g.section(sm.link_name(b), "composite inertia"):
            moved = kin.body_to_parent(i, ic[b])
            ic[p] = ic[p] + moved
            hint_body(g, f"Ic_{sm.link_name(p)}", ic[p])
            hint_body(g, f"Icp_{sm.link_name(b)}", moved)  # its part, where not the whole
    return ic


def joint_space_inertia(sm: SymModel, q: list[Num], floating: bool) -> list[list[Num]]:
    """CRBA: M (n x n), or (6 + n) x (6 + n) with the base first ([angular; linear])."""
    g, n = sm.graph, sm.n
    kin, ic, off, m = _crba_start(sm, q, floating)
    for i in range(n):
        b = i + 1
        with g.section(sm.link_name(b), "joint-space inertia"):
            fn, ff = _crba_column(sm, ic, m, i, off)
            col = i + off
            j = i
            while True:
                p = sm.joints[j].parent
                if p == 0 and not floating:
                    break
                ff2 = kin.to_parent(j, ff)
                fn = vec.add(kin.to_parent(j, fn), vec.cross(kin.origin(j), ff2))
                ff = ff2
                if p == 0:
                    for k, x in enumerate((*fn, *ff)):
                        _set_m(g, m, k, col, x)
                    break
                j = p - 1
                _set_m(g, m, j + off, col, sm.joints[j].model.project(fn, ff))
    if floating:
        _crba_base_block(sm, ic, m)
    return m


def _crba_start(sm: SymModel, q: list[Num], floating: bool
                ) -> tuple[Kin, list[Body], int, list[list[Num]]]:
    """Both CRBA forms' start: kinematics, composite inertias, the base's offset in M and
    M itself, zero."""
    kin = Kin(sm, q)
    ic = composite_bodies(sm, kin)
    off = 6 if floating else 0
    size = sm.n + off
    return kin, ic, off, [[0.0] * size for _ in range(size)]


def _crba_column(sm: SymModel, ic: list[Body], m: list[list[Num]], i: int, off: int
                 ) -> tuple[Any, Any]:
    """Joint i's composite force (moment, force) in its link's frame; M's diagonal entry."""
    jm = sm.joints[i].model
    fn, ff = ic[i + 1].apply(*jm.axis)
    _set_m(sm.graph, m, i + off, i + off, jm.project(fn, ff))
    return fn, ff


def _set_m(g: Graph, m: list[list[Num]], r: int, c: int, x: Num) -> None:
    """M's entries (r, c) and (c, r), hinted M_r_c (1-based, lower triangle, as L's)."""
    m[r][c] = m[c][r] = x
    g.hint(x, f"M_{max(r, c) + 1}_{min(r, c) + 1}")


def _crba_base_block(sm: SymModel, ic: list[Body], m: list[list[Num]]) -> None:
    """A floating base's 6 x 6 block: the whole robot's composite inertia."""
    with sm.graph.section(sm.link_name(0), "joint-space inertia"):
        mb = ic[0].matrix()
        for a in range(6):
            for c in range(6):
                m[a][c] = mb[a][c]
                sm.graph.hint(m[a][c], f"M_{max(a, c) + 1}_{min(a, c) + 1}")


@dataclass
class DotRows:
    """What joint_space_inertia_base's dot products read, for a loop over them
    (kindsl.ir.function.DotLoop): each joint's S and each column's F in base
    coordinates, 6 values each, and the entries (column, ancestor) whose operands are
    loop-safe: symbols, or 0 and +-1 (the constants the graph drops or folds exactly)."""

    axes: list[list[Num]]
    forces: list[list[Num]]
    entries: list[tuple[int, int]]


def loop_safe(s: list[Num], f: list[Num]) -> bool:
    """Whether a loop's ((s0 f0 + s1 f1) + s2 f2) + (...) gives the bits of the traced dot
    product: constants only 0 or +-1 (dropped or folded exactly), no constant product
    (which the graph would fold into other constants)."""
    def const(x: Any) -> bool:
        return isinstance(x, float)

    return all(not const(x) or x in (0.0, 1.0, -1.0) for x in (*s, *f)) and \
        not any(const(a) and const(b) and a * b != 0.0 for a, b in zip(s, f, strict=True))


def base_frame_axes(sm: SymModel, kin: Kin
                    ) -> tuple[list[M3], list[V3], list[tuple[V3, V3]]]:
    """Each link's rotation and origin in base coordinates, and its joint's motion axis
    S there ((angular, linear) about the base origin), per link (index 0: the base)."""
    g, n = sm.graph, sm.n
    eye: M3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    rot: list[M3] = [eye] * (n + 1)
    pos: list[V3] = [ZERO] * (n + 1)
    axis: list[tuple[V3, V3]] = [(ZERO, ZERO)] * (n + 1)  # S of joint b-1, base coordinates
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        with g.section(sm.link_name(b), "base-frame pose"):
            rot[b] = vec.mm(rot[p], kin.rot_to_parent(i))
            pos[b] = vec.add(pos[p], vec.mv(rot[p], kin.origin(i)))
            z: V3 = (rot[b][0][2], rot[b][1][2], rot[b][2][2])
            axis[b] = jd.model.base_axis(z, pos[b])
    return rot, pos, axis


def joint_space_inertia_base(sm: SymModel, q: list[Num], floating: bool,
                             rows: DotRows | None = None) -> list[list[Num]]:
    """CRBA with each column's force in base coordinates: M_ij = S_i . F_j with both in
    the base frame, a dot product per entry instead of a transform per step up the tree
    (fewer operations for long chains; joint_space_inertia's for short ones). `rows`,
    if given, receives the dot products' operands."""
    g, n = sm.graph, sm.n
    kin, ic, off, m = _crba_start(sm, q, floating)
    rot, pos, axis = base_frame_axes(sm, kin)
    if rows is not None:
        rows.axes[:] = [[*axis[b][0], *axis[b][1]] for b in range(1, n + 1)]
    for i in range(n):
        b = i + 1
        jd = sm.joints[i]
        with g.section(sm.link_name(b), "joint-space inertia"):
            fn, ff = _crba_column(sm, ic, m, i, off)
            col = i + off
            if jd.parent == 0 and not floating:
                continue
            fw = vec.mv(rot[b], ff)
            nw = vec.add(vec.mv(rot[b], fn), vec.cross(pos[b], fw))
            if rows is not None:
                rows.forces[i] = [*nw, *fw]
            j = jd.parent - 1
            while j >= 0:
                sa, sl = axis[j + 1]
                looped = rows is not None and loop_safe([*sa, *sl], [*nw, *fw])
                if rows is not None and looped:
                    rows.entries.append((i, j))
                # a looped entry is traced as the loop sums it, for the same bits
                with g.exact() if looped else nullcontext():
                    x = vec.dot(sa, nw) + vec.dot(sl, fw)
                _set_m(g, m, j + off, col, x)
                j = sm.joints[j].parent - 1
            if floating:
                for k, v in enumerate((*nw, *fw)):
                    _set_m(g, m, k, col, v)
    if floating:
        _crba_base_block(sm, ic, m)
    return m


def ltl(m: list[list[Num]], g: Graph) -> list[list[Num]]:
    """M = L^T L with L lower triangular; tree sparsity is kept by the zeros folding away.
    Each pivot (the diagonal before its square root) is recorded as row k + 1 (g.pivot)."""
    size = len(m)
    h = [row[:] for row in m]
    for k in reversed(range(size)):
        with g.section("", "L^T L factorisation"):
            d = g.sqrt(g.pivot(k + 1, h[k][k]))
            h[k][k] = d
            inv = 1.0 / d
            g.hint(inv, f"Linv_{k + 1}")  # the solve and the inverse read it too
            for i in range(k):
                h[k][i] = h[k][i] * inv
            for i in range(k):
                lki = h[k][i]
                if isinstance(lki, float) and lki == 0.0:
                    continue
                for j in range(i + 1):
                    h[i][j] = h[i][j] - lki * h[k][j]
    _hint_factor(g, h)
    return [[h[i][j] if j <= i else 0.0 for j in range(size)] for i in range(size)]


def _hint_factor(g: Graph, h: list[list[Num]]) -> None:
    """Hint L's entries L_r_c (1-based, as the pivots' rows are): the solve and the
    inverse read them in sections of their own."""
    for i, row in enumerate(h):
        for j in range(i + 1):
            g.hint(row[j], f"L_{i + 1}_{j + 1}")


def ltl_solve(lm: list[list[Num]], rhs: list[Num], g: Graph) -> list[Num]:
    """x with L^T L x = rhs."""
    size = len(lm)
    with g.section("", "L^T L solve"):
        inv = [1.0 / lm[k][k] for k in range(size)]
        z = list(rhs)
        for k in reversed(range(size)):
            z[k] = z[k] * inv[k]
            for i in range(k):
                z[i] = z[i] - lm[k][i] * z[k]
        x = z
        for k in range(size):
            for j in range(k):
                x[k] = x[k] - lm[k][j] * x[j]
            x[k] = x[k] * inv[k]
    return x


def ltl_inverse(lm: list[list[Num]], g: Graph) -> list[list[Num]]:
    """M^-1 = L^-1 L^-T from the factor."""
    size = len(lm)
    with g.section("", "inverse from L"):
        li: list[list[Num]] = [[0.0] * size for _ in range(size)]
        for k in range(size):
            inv = 1.0 / lm[k][k]
            li[k][k] = inv
            for j in range(k):
                acc: Any = 0.0
                for t in range(j, k):
                    acc = acc + lm[k][t] * li[t][j]
                li[k][j] = -acc * inv
        out: list[list[Num]] = [[0.0] * size for _ in range(size)]
        for i in range(size):
            for j in range(i + 1):
                acc = 0.0
                for t in range(j + 1):
                    acc = acc + li[i][t] * li[j][t]
                out[i][j] = out[j][i] = acc
    return out


def regrouped_bodies(sm: SymModel) -> list[Body]:
    """Inertial parameters regrouped onto parents, leaving the same dynamics with fewer terms.

    The part of a body that its joint's motion cannot change (JointModel.regroup:
    across a revolute joint its mass, its first moment along the axis and an
    axis-symmetric tensor; across a prismatic one its tensor) moves as if
    rigidly attached to the parent. Newton-Euler is
    linear in the parameters, so every force the parent feels and every joint
    force stay exact (Khalil and Dombre's base inertial parameters). What
    reaches a fixed base is dropped: nothing is computed for it.
    """
    bodies = list(sm.bodies)
    g = sm.graph
    for i in reversed(range(sm.n)):
        b, p = i + 1, sm.joints[i].parent
        jd = sm.joints[i]
        bd = bodies[b]
        with g.section(sm.link_name(b), "regrouped inertia"):
            moved, rest = jd.model.regroup(bd)
            bodies[b] = rest
            bodies[p] = bodies[p] + moved.placed(jd.rot, jd.trans)
    return bodies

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

import math
from contextlib import nullcontext
from dataclasses import dataclass
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.inertia import Body, shifted
from kindsl.codegen.model import SymModel
from kindsl.codegen.vec import EZ, M3, V3, ZERO
from kindsl.model import JointKind

REV = JointKind.REVOLUTE
REGROUP = True  # regroup inertial parameters (see regrouped_bodies); False: the plain form
JOINT_FRAME_LEAVES = True  # axisymmetric revolute leaves in their joint frame


@dataclass
class State:
    """The symbolic inputs of one function (None where the function has none)."""

    q: list[Any]
    qd: list[Any] | None = None
    qdd: list[Any] | None = None
    gravity: V3 | None = None
    base_v: list[Any] | None = None  # [w; v] of the floating base, base coordinates
    base_a: list[Any] | None = None  # its spatial acceleration
    fext: list[list[Any]] | None = None  # per link (base first), [n; f] in link coordinates


class Kin:
    """Per-joint sin/cos and transforms between parent and child links."""

    def __init__(self, sm: SymModel, q: list[Any]) -> None:
        self.sm, self.q = sm, q
        self.cs = _JointTrig(sm, q)

    def to_child(self, i: int, x: V3) -> V3:
        jd = self.sm.joints[i]
        y = vec.mtv(jd.rot, x)
        return vec.rzt(*self.cs[i], y) if jd.kind is REV else y

    def to_joint(self, i: int, x: V3) -> V3:
        """A parent-frame vector in joint i's frame (before the joint's own motion)."""
        return vec.mtv(self.sm.joints[i].rot, x)

    def from_joint(self, i: int, x: V3) -> V3:
        return vec.mv(self.sm.joints[i].rot, x)

    def to_parent(self, i: int, x: V3) -> V3:
        jd = self.sm.joints[i]
        y = vec.rz(*self.cs[i], x) if jd.kind is REV else x
        return vec.mv(jd.rot, y)

    def rot_to_parent(self, i: int) -> M3:
        """R(parent <- child) as a matrix."""
        jd = self.sm.joints[i]
        if jd.kind is not REV:
            return jd.rot
        c, s = self.cs[i]
        return vec.mm(jd.rot, ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))

    def origin(self, i: int) -> V3:
        """The child's origin in parent coordinates."""
        jd = self.sm.joints[i]
        if jd.kind is REV:
            return jd.trans
        return vec.add(jd.trans, vec.scale(self.q[i], (jd.rot[0][2], jd.rot[1][2], jd.rot[2][2])))


class _JointTrig:
    """Joint i's (cos, sin) of its angle, made at its first use: an offset's angle addition
    then sits beside the code that reads it, not all at the top."""

    def __init__(self, sm: SymModel, q: list[Any]) -> None:
        self.sm, self.q = sm, q
        self._made: dict[int, tuple[Any, Any]] = {}

    def __getitem__(self, i: int) -> tuple[Any, Any]:
        if i not in self._made:
            self._made[i] = self._make(i)
        return self._made[i]

    def _make(self, i: int) -> tuple[Any, Any]:
        sm, jd = self.sm, self.sm.joints[i]
        if jd.kind is not REV:
            return (1.0, 0.0)
        g = sm.graph
        name = sm.robot.joints[i].name
        co, so = jd.zoff
        right_angle = co * so == 0.0  # 0, +-pi/2 or pi: an exact, folded angle addition
        with g.section(sm.link_name(i + 1), "joint sin/cos"):
            # any other offset goes into the angle: one addition in kindsl_sincos's argument
            angle = self.q[i] if right_angle else self.q[i] + math.atan2(so, co)
            c, s = g.cos(angle), g.sin(angle)
            g.label(c, f"c_{name}")
            g.label(s, f"s_{name}")
            if right_angle:
                c, s = c * co - s * so, s * co + c * so
        return (c, s)


def _u_matrix(w: V3, wd: V3) -> M3:
    """U = [wd]x + [w]x[w]x, so that U r = wd x r + w x (w x r)."""
    w00, w11, w22 = w[0] * w[0], w[1] * w[1], w[2] * w[2]
    w01, w02, w12 = w[0] * w[1], w[0] * w[2], w[1] * w[2]
    return ((-(w11 + w22), w01 - wd[2], w02 + wd[1]),
            (w01 + wd[2], -(w00 + w22), w12 - wd[0]),
            (w02 - wd[1], w12 + wd[0], -(w00 + w11)))


def _gyro(t: M3, w: V3) -> V3:
    """w x (I w) as combinations of the products w_i w_j, which U already needs."""
    w00, w11, w22 = w[0] * w[0], w[1] * w[1], w[2] * w[2]
    w01, w02, w12 = w[0] * w[1], w[0] * w[2], w[1] * w[2]
    return (t[0][2] * w01 - t[0][1] * w02 + (t[2][2] - t[1][1]) * w12 + t[1][2] * (w11 - w22),
            t[0][1] * w12 - t[1][2] * w01 + (t[0][0] - t[2][2]) * w02 + t[0][2] * (w22 - w00),
            t[1][2] * w02 - t[0][2] * w12 + (t[1][1] - t[0][0]) * w01 + t[0][1] * (w00 - w11))


def _axisymmetric(bd: Any) -> bool:
    """Inertia that a rotation about z leaves unchanged (constants only)."""
    t = bd.tensor
    vals = (t[0][0], t[1][1], t[0][1], t[0][2], t[1][2])
    if not all(isinstance(x, float) for x in vals):
        return False
    return t[0][0] == t[1][1] and t[0][1] == t[0][2] == t[1][2] == 0.0


def dynamic_bodies(sm: SymModel) -> list[Any]:
    """The inertial parameters the dynamics functions use (see regrouped_bodies)."""
    if sm.dyn_bodies is not None:
        return sm.dyn_bodies
    return regrouped_bodies(sm) if REGROUP else list(sm.bodies)


def inverse_dynamics(sm: SymModel, st: State, bodies: list[Any] | None = None
                     ) -> tuple[list[Any], list[Any]]:
    """Newton-Euler: (base wrench [n; f] in base coordinates, joint forces tau).

    The base wrench is that of the base body plus everything it carries, for a
    floating base moving with st.base_v, st.base_a (fixed base: at rest).
    """
    g = sm.graph
    n = sm.n
    kin = Kin(sm, st.q)
    qd = st.qd if st.qd is not None else [0.0] * n
    qdd = st.qdd if st.qdd is not None else [0.0] * n
    grav = st.gravity if st.gravity is not None else ZERO
    w: list[V3] = [ZERO] * (n + 1)
    wd: list[V3] = [ZERO] * (n + 1)
    ad: list[V3] = [ZERO] * (n + 1)  # classical acceleration of the origin, minus gravity
    vl0: V3 = ZERO
    if bodies is None:
        bodies = dynamic_bodies(sm)
    # A revolute leaf is evaluated in its joint frame (before the joint's rotation): its
    # velocities need no rotation and its forces reach the parent through R alone; its
    # inertia turns instead, which costs nothing when it is symmetric about the axis.
    parents = {jd.parent for jd in sm.joints}
    jf = [b > 0 and b not in parents and sm.joints[b - 1].kind is REV and JOINT_FRAME_LEAVES
          and _axisymmetric(bodies[b]) for b in range(n + 1)]
    # body forces in link frames: F = m a + U h, N = I wd + w x (I w) + h x a, each made
    # right after its link's velocities (which then die early: fewer values live at once)
    f: list[V3] = [ZERO] * (n + 1)
    nn: list[V3] = [ZERO] * (n + 1)

    def body_force(b: int) -> None:
        bd = bodies[b]
        with g.section(sm.link_name(b), "body force"):
            if jf[b]:
                c, s = kin.cs[b - 1]
                bd = Body(bd.mass, vec.rz(c, s, bd.h), bd.tensor)
            u = _u_matrix(w[b], wd[b])
            f[b] = vec.add(vec.scale(bd.mass, ad[b]), vec.mv(u, bd.h))
            nn[b] = vec.add(vec.add(vec.mv(bd.tensor, wd[b]), _gyro(bd.tensor, w[b])),
                            vec.cross(bd.h, ad[b]))
            if st.fext is not None:
                fn, ff = sm.local_wrench(b, st.fext[b])
                if jf[b]:
                    fn, ff = vec.rz(c, s, fn), vec.rz(c, s, ff)
                nn[b] = vec.sub(nn[b], fn)
                f[b] = vec.sub(f[b], ff)

    base = sm.link_name(0)
    with g.section(base, "forward pass"):
        if st.base_v is not None:
            w[0] = tuple(st.base_v[:3])
            vl0 = tuple(st.base_v[3:])
        if st.base_a is not None:
            wd[0] = tuple(st.base_a[:3])
            ad[0] = tuple(st.base_a[3:])
        ad[0] = vec.add(ad[0], vec.cross(w[0], vl0))  # spatial to classical acceleration
        ad[0] = vec.sub(ad[0], grav)
    if st.base_v is not None or st.base_a is not None:
        body_force(0)
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        name = sm.link_name(b)
        with g.section(name, "forward pass"):
            r = kin.origin(i)
            to_b = kin.to_joint if jf[b] else kin.to_child
            wp = to_b(i, w[p])
            if jd.kind is REV:
                w[b] = (wp[0], wp[1], wp[2] + qd[i])
                wdp = to_b(i, wd[p])
                wd[b] = (wdp[0] + wp[1] * qd[i], wdp[1] - wp[0] * qd[i], wdp[2] + qdd[i])
            else:
                w[b] = wp
                wd[b] = kin.to_child(i, wd[p])
            u = _u_matrix(w[p], wd[p])
            a = to_b(i, vec.add(ad[p], vec.mv(u, r)))
            if jd.kind is not REV:  # Coriolis 2 w x (z qd) and the joint's own acceleration
                a = (a[0] + 2.0 * w[b][1] * qd[i], a[1] - 2.0 * w[b][0] * qd[i], a[2] + qdd[i])
            ad[b] = a
            for nm, x in (("w", w[b]), ("wd", wd[b]), ("a", ad[b])):
                for k, comp in enumerate("xyz"):
                    g.label(x[k], f"{nm}_{name}_{comp}")
        body_force(b)
    tau: list[Any] = [0.0] * n
    for i in reversed(range(n)):
        b, p = i + 1, sm.joints[i].parent
        name = sm.link_name(b)
        with g.section(name, "backward pass"):
            for k, comp in enumerate("xyz"):
                g.label(f[b][k], f"f_{name}_{comp}")
                g.label(nn[b][k], f"n_{name}_{comp}")
            tau[i] = nn[b][2] if sm.joints[i].kind is REV else f[b][2]
            if p == 0 and st.base_v is None and st.base_a is None:
                continue
            up = kin.from_joint if jf[b] else kin.to_parent
            fp = up(i, f[b])
            np_ = vec.add(up(i, nn[b]), vec.cross(kin.origin(i), fp))
            f[p] = vec.add(f[p], fp)
            nn[p] = vec.add(nn[p], np_)
    return [*nn[0], *f[0]], tau


def body_to_parent(body: Body, kin: Kin, i: int) -> Body:
    """The same body, expressed in the parent frame of joint i."""
    jd = kin.sm.joints[i]
    if jd.kind is REV:
        c, s = kin.cs[i]
        t = vec.rz_m(c, s, body.tensor)
        h = vec.rz(c, s, body.h)
    else:
        t, h = body.tensor, body.h
    t = vec.mm(vec.mm(jd.rot, t), vec.transpose(jd.rot))
    h = vec.mv(jd.rot, h)
    return shifted(body.mass, h, t, kin.origin(i), grouped=True)


def composite_bodies(sm: SymModel, kin: Kin) -> list[Body]:
    """Composite inertia of each link's subtree, in that link's frame (index 0: the base)."""
    g = sm.graph
    bodies = dynamic_bodies(sm)
    ic = [Body(bd.mass, bd.h, bd.tensor) for bd in bodies]
    for i in reversed(range(sm.n)):
        b, p = i + 1, sm.joints[i].parent
        with g.section(sm.link_name(b), "composite inertia"):
            ic[p] = ic[p] + body_to_parent(ic[b], kin, i)
    return ic


def joint_space_inertia(sm: SymModel, q: list[Any], floating: bool) -> list[list[Any]]:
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
                        m[k][col] = m[col][k] = x
                    break
                j = p - 1
                pj = sm.joints[j]
                x = fn[2] if pj.kind is REV else ff[2]
                m[j + off][col] = m[col][j + off] = x
    if floating:
        _crba_base_block(sm, ic, m)
    return m


def _crba_start(sm: SymModel, q: list[Any], floating: bool
                ) -> tuple[Kin, list[Body], int, list[list[Any]]]:
    """Both CRBA forms' start: kinematics, composite inertias, the base's offset in M and
    M itself, zero."""
    kin = Kin(sm, q)
    ic = composite_bodies(sm, kin)
    off = 6 if floating else 0
    size = sm.n + off
    return kin, ic, off, [[0.0] * size for _ in range(size)]


def _crba_column(sm: SymModel, ic: list[Body], m: list[list[Any]], i: int, off: int
                 ) -> tuple[Any, Any]:
    """Joint i's composite force (moment, force) in its link's frame; M's diagonal entry."""
    jd = sm.joints[i]
    fn, ff = ic[i + 1].apply(EZ, ZERO) if jd.kind is REV else ic[i + 1].apply(ZERO, EZ)
    m[i + off][i + off] = fn[2] if jd.kind is REV else ff[2]
    return fn, ff


def _crba_base_block(sm: SymModel, ic: list[Body], m: list[list[Any]]) -> None:
    """A floating base's 6 x 6 block: the whole robot's composite inertia."""
    with sm.graph.section(sm.link_name(0), "joint-space inertia"):
        mb = ic[0].matrix()
        for a in range(6):
            for c in range(6):
                m[a][c] = mb[a][c]


@dataclass
class DotRows:
    """What joint_space_inertia_base's dot products read, for a loop over them
    (kindsl.ir.function.DotLoop): each joint's S and each column's F in base
    coordinates, 6 values each, and the entries (column, ancestor) whose operands are
    loop-safe: symbols, or 0 and +-1 (the constants the graph drops or folds exactly)."""

    axes: list[list[Any]]
    forces: list[list[Any]]
    entries: list[tuple[int, int]]


def _loop_safe(s: list[Any], f: list[Any]) -> bool:
    """Whether a loop's ((s0 f0 + s1 f1) + s2 f2) + (...) gives the bits of the traced dot
    product: constants only 0 or +-1 (dropped or folded exactly), no constant product
    (which the graph would fold into other constants)."""
    def const(x: Any) -> bool:
        return isinstance(x, float)

    return all(not const(x) or x in (0.0, 1.0, -1.0) for x in (*s, *f)) and \
        not any(const(a) and const(b) and a * b != 0.0 for a, b in zip(s, f, strict=True))


def joint_space_inertia_base(sm: SymModel, q: list[Any], floating: bool,
                             rows: DotRows | None = None) -> list[list[Any]]:
    """CRBA with each column's force in base coordinates: M_ij = S_i . F_j with both in
    the base frame, a dot product per entry instead of a transform per step up the tree
    (fewer operations for long chains; joint_space_inertia's for short ones). `rows`,
    if given, receives the dot products' operands."""
    g, n = sm.graph, sm.n
    kin, ic, off, m = _crba_start(sm, q, floating)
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
            axis[b] = (z, vec.cross(pos[b], z)) if jd.kind is REV else (ZERO, z)
            if rows is not None:
                rows.axes[i] = [*axis[b][0], *axis[b][1]]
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
                looped = rows is not None and _loop_safe([*sa, *sl], [*nw, *fw])
                if rows is not None and looped:
                    rows.entries.append((i, j))
                # a looped entry is traced as the loop sums it, for the same bits
                with g.exact() if looped else nullcontext():
                    x = vec.dot(sa, nw) + vec.dot(sl, fw)
                m[j + off][col] = m[col][j + off] = x
                j = sm.joints[j].parent - 1
            if floating:
                for k, v in enumerate((*nw, *fw)):
                    m[k][col] = m[col][k] = v
    if floating:
        _crba_base_block(sm, ic, m)
    return m


def ltl(m: list[list[Any]], g: Any) -> list[list[Any]]:
    """M = L^T L with L lower triangular; tree sparsity is kept by the zeros folding away.
    Each pivot (the diagonal before its square root) is recorded as row k + 1 (g.pivot)."""
    size = len(m)
    h = [row[:] for row in m]
    for k in reversed(range(size)):
        with g.section("", "L^T L factorisation"):
            d = g.sqrt(g.pivot(k + 1, h[k][k]))
            h[k][k] = d
            inv = 1.0 / d
            for i in range(k):
                h[k][i] = h[k][i] * inv
            for i in range(k):
                lki = h[k][i]
                if isinstance(lki, float) and lki == 0.0:
                    continue
                for j in range(i + 1):
                    h[i][j] = h[i][j] - lki * h[k][j]
    return [[h[i][j] if j <= i else 0.0 for j in range(size)] for i in range(size)]


def ltl_solve(lm: list[list[Any]], rhs: list[Any], g: Any) -> list[Any]:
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


def ltl_inverse(lm: list[list[Any]], g: Any) -> list[list[Any]]:
    """M^-1 = L^-1 L^-T from the factor."""
    size = len(lm)
    with g.section("", "inverse from L"):
        li: list[list[Any]] = [[0.0] * size for _ in range(size)]
        for k in range(size):
            inv = 1.0 / lm[k][k]
            li[k][k] = inv
            for j in range(k):
                acc: Any = 0.0
                for t in range(j, k):
                    acc = acc + lm[k][t] * li[t][j]
                li[k][j] = -acc * inv
        out: list[list[Any]] = [[0.0] * size for _ in range(size)]
        for i in range(size):
            for j in range(i + 1):
                acc = 0.0
                for t in range(j + 1):
                    acc = acc + li[i][t] * li[j][t]
                out[i][j] = out[j][i] = acc
    return out


def _body_to_parent_const(body: Body, rot: M3, trans: V3) -> Body:
    """A body given in a joint frame, expressed in the parent link (constant placement)."""
    t = vec.mm(vec.mm(rot, body.tensor), vec.transpose(rot))
    h = vec.mv(rot, body.h)
    return shifted(body.mass, h, t, trans, grouped=False)


def regrouped_bodies(sm: SymModel) -> list[Body]:
    """Inertial parameters regrouped onto parents, leaving the same dynamics with fewer terms.

    Across a revolute joint, the part of a body that a rotation about the
    joint axis cannot change (its mass, its first moment along the axis and an
    axis-symmetric tensor diag(Iyy, Iyy, 0): a rod on the axis) moves as if
    rigidly attached to the parent; across a prismatic joint, the tensor (a
    pure rotational inertia, unchanged by translation) does. Newton-Euler is
    linear in the parameters, so every force the parent feels and every joint
    force stay exact (Khalil and Dombre's base inertial parameters). What
    reaches a fixed base is dropped: nothing is computed for it.
    """
    bodies = [Body(bd.mass, bd.h, bd.tensor) for bd in sm.bodies]
    g = sm.graph
    for i in reversed(range(sm.n)):
        b, p = i + 1, sm.joints[i].parent
        jd = sm.joints[i]
        bd = bodies[b]
        with g.section(sm.link_name(b), "regrouped inertia"):
            if jd.kind is REV:
                a = bd.tensor[1][1]
                moved = Body(bd.mass, (0.0, 0.0, bd.h[2]),
                             ((a, 0.0, 0.0), (0.0, a, 0.0), (0.0, 0.0, 0.0)))
                t = bd.tensor
                rest = Body(0.0, (bd.h[0], bd.h[1], 0.0),
                            ((t[0][0] - a, t[0][1], t[0][2]), (t[0][1], t[1][1] - a, t[1][2]),
                             (t[0][2], t[1][2], t[2][2])))
            else:
                moved = Body(0.0, ZERO, bd.tensor)
                rest = Body(bd.mass, bd.h, (ZERO, ZERO, ZERO))
            bodies[b] = rest
            bodies[p] = bodies[p] + _body_to_parent_const(moved, jd.rot, jd.trans)
    return bodies

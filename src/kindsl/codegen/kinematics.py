"""Kinematics for tracing: each joint's transform between parent and child (Kin), and
poses and Jacobians along chains walked from the nearest common ancestor link."""

from __future__ import annotations

from kindsl.codegen import vec
from kindsl.codegen.inertia import Body
from kindsl.codegen.joints import CosSin
from kindsl.codegen.symbolic import SymModel
from kindsl.codegen.vec import M3, V3, ZERO
from kindsl.ir.graph import Graph, Num

I3: M3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
Pose = tuple[M3, V3]  # (R(ref <- frame), origin in ref coordinates)


class Kin:
    """Per-joint sin/cos and transforms between parent and child links."""

    def __init__(self, sm: SymModel, q: list[Num]) -> None:
        self.sm, self.q = sm, q
        self.cs = _JointTrig(sm, q)

    def to_child(self, i: int, x: V3) -> V3:
        jd = self.sm.joints[i]
        y = vec.mtv(jd.rot, x)
        return jd.model.to_child(self.cs[i], y)

    def to_joint(self, i: int, x: V3) -> V3:
        """A parent-frame vector in joint i's frame (before the joint's own motion)."""
        return vec.mtv(self.sm.joints[i].rot, x)

    def from_joint(self, i: int, x: V3) -> V3:
        return vec.mv(self.sm.joints[i].rot, x)

    def to_parent(self, i: int, x: V3) -> V3:
        jd = self.sm.joints[i]
        return vec.mv(jd.rot, jd.model.to_joint(self.cs[i], x))

    def rot_to_parent(self, i: int) -> M3:
        """R(parent <- child) as a matrix."""
        jd = self.sm.joints[i]
        return jd.model.rotation(jd.rot, self.cs[i])

    def origin(self, i: int) -> V3:
        """The child's origin in parent coordinates."""
        jd = self.sm.joints[i]
        return jd.model.origin(jd.rot, jd.trans, self.q[i])

    def body_to_parent(self, i: int, body: Body) -> Body:
        """A body given in joint i's child frame, expressed in its parent's frame."""
        jd = self.sm.joints[i]
        cs = self.cs[i]
        t = jd.model.to_joint_matrix(cs, body.tensor)
        h = jd.model.to_joint(cs, body.h)
        return Body(body.mass, h, t).rotated(jd.rot).translated(self.origin(i))

    def matrix_to_parent(self, i: int, m: M3, sym: bool) -> M3:
        """Q m Q^T with Q = R(parent <- child); `sym`: m symmetric, built from one triangle."""
        jd = self.sm.joints[i]
        m = jd.model.to_joint_matrix(self.cs[i], m)
        out = vec.mm(vec.mm(jd.rot, m), vec.transpose(jd.rot))
        return vec.sym_m(out) if sym else out


class _JointTrig:
    """Joint i's (cos, sin) of its angle, made at its first use: an offset's angle addition
    then sits beside the code that reads it, not all at the top."""

    def __init__(self, sm: SymModel, q: list[Num]) -> None:
        self.sm, self.q = sm, q
        self._made: dict[int, CosSin] = {}

    def __getitem__(self, i: int) -> CosSin:
        if i not in self._made:
            sm, jd = self.sm, self.sm.joints[i]
            self._made[i] = jd.model.cos_sin(sm.graph, self.q[i], jd.zoff, sm.link_name(i + 1),
                                             sm.robot.joints[i].name)
        return self._made[i]


class Chains:
    """Link poses relative to an ancestor link, each built once."""

    def __init__(self, kin: Kin) -> None:
        self.kin = kin
        self.sm = kin.sm
        self._cache: dict[tuple[int, int], Pose] = {}

    def ancestors(self, b: int) -> list[int]:
        """b, its parent, ..., the base (0)."""
        out = [b]
        while out[-1] != 0:
            out.append(self.sm.joints[out[-1] - 1].parent)
        return out

    def common(self, a: int, b: int) -> int:
        anc = set(self.ancestors(a))
        return next(x for x in self.ancestors(b) if x in anc)

    def link_pose(self, ref: int, b: int) -> Pose:
        """Pose of link b in link ref's frame (ref an ancestor of b)."""
        # the links below the nearest known pose, made top down: a loop, as deep as the chain
        path: list[int] = []
        while b != ref and (ref, b) not in self._cache:
            path.append(b)
            b = self.sm.joints[b - 1].parent
        rp, pp = self._cache.get((ref, b), (I3, ZERO))
        g = self.sm.graph
        for b in reversed(path):
            i = b - 1
            with g.section(self.sm.link_name(b), f"pose in {self.sm.link_name(ref)}"):
                jd = self.sm.joints[i]
                rc = jd.model.rotation(vec.mm(rp, jd.rot), self.kin.cs[i])
                pc = vec.add(pp, vec.mv(rp, self.kin.origin(i)))
                _hint_pose(g, self.sm.link_name(b), self.sm.link_name(ref) if ref else "",
                           (rc, pc))
            rp, pp = self._cache[(ref, b)] = rc, pc
        return rp, pp

    def frame_pose(self, ref: int, name: str) -> Pose:
        fd = self.sm.frame(name)
        rl, pl = self.link_pose(ref, fd.link)
        rot, trans = fd.pose
        return vec.mm(rl, rot), vec.add(pl, vec.mv(rl, trans))

    def transform(self, a: str, b: str) -> Pose:
        """A_T_B: maps B coordinates to A coordinates."""
        la, lb = self.sm.frame(a).link, self.sm.frame(b).link
        ref = self.common(la, lb)
        ra, pa = self.frame_pose(ref, a)
        rb, pb = self.frame_pose(ref, b)
        return vec.mm(vec.transpose(ra), rb), vec.mtv(ra, vec.sub(pb, pa))

    def jacobian(self, a: str, b: str) -> list[list[Num]]:
        """A_J_B (6 x n): rows [angular; linear] of frame B's origin relative to frame A,
        in A coordinates (kindsl.algorithms.jacobian): a joint above B only moves B about
        its axis, one above A only moves A (B the opposite way as seen from A), joints
        above both give zero columns."""
        la, lb = self.sm.frame(a).link, self.sm.frame(b).link
        ref = self.common(la, lb)
        ra, _ = self.frame_pose(ref, a)
        _, pb = self.frame_pose(ref, b)
        n = self.sm.n
        cols: list[list[Num]] = [[0.0] * 6 for _ in range(n)]
        for sign, link in ((1.0, lb), (-1.0, la)):  # B's chain, then A's
            path = self.ancestors(link)
            for c in path[: path.index(ref)]:
                i = c - 1
                rc, pc = self.link_pose(ref, c)
                z = (rc[0][2], rc[1][2], rc[2][2])
                ang, lin = self.sm.joints[i].model.jacobian_column(z, pb, pc)
                cols[i] = [*vec.mtv(ra, ang), *vec.mtv(ra, lin)]
                if sign < 0.0:  # a constant zero stays +0.0
                    cols[i] = [x if isinstance(x, float) and x == 0.0 else -x for x in cols[i]]
        return [[cols[j][r] for j in range(n)] for r in range(6)]


def _hint_pose(g: Graph, link: str, ref: str, pose: Pose) -> None:
    """Hint a link's pose entries R_link_xy and r_link_x (R_link_ref_xy relative to
    another link than the base): the sections below it read them."""
    tail = f"{link}_{ref}" if ref else link
    for r in range(3):
        g.hint(pose[1][r], f"r_{tail}_{'xyz'[r]}")
        for c in range(3):
            g.hint(pose[0][r][c], f"R_{tail}_{'xyz'[r]}{'xyz'[c]}")


def homogeneous(p: Pose) -> list[Num]:
    """Row-major 4x4 of a pose."""
    r, t = p
    return [r[0][0], r[0][1], r[0][2], t[0], r[1][0], r[1][1], r[1][2], t[1],
            r[2][0], r[2][1], r[2][2], t[2], 0.0, 0.0, 0.0, 1.0]

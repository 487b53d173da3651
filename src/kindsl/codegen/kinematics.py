"""Poses and Jacobians for tracing: chains walked from the nearest common ancestor link."""

from __future__ import annotations

from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.dynamics import REV, Kin
from kindsl.codegen.vec import M3, V3, ZERO

I3: M3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
Pose = tuple[M3, V3]  # (R(ref <- frame), origin in ref coordinates)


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
                rc = vec.mm(rp, jd.rot)
                if jd.kind is REV:
                    c, s = self.kin.cs[i]
                    rc = vec.mm(rc, ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))
                pc = vec.add(pp, vec.mv(rp, self.kin.origin(i)))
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

    def jacobian(self, a: str, b: str) -> list[list[Any]]:
        """A_J_B (6 x n): rows [angular; linear] of frame B's origin relative to frame A,
        in A coordinates (kindsl.algorithms.jacobian): a joint above B only moves B about
        its axis, one above A only moves A (B the opposite way as seen from A), joints
        above both give zero columns."""
        la, lb = self.sm.frame(a).link, self.sm.frame(b).link
        ref = self.common(la, lb)
        ra, _ = self.frame_pose(ref, a)
        _, pb = self.frame_pose(ref, b)
        n = self.sm.n
        cols: list[list[Any]] = [[0.0] * 6 for _ in range(n)]
        for sign, link in ((1.0, lb), (-1.0, la)):  # B's chain, then A's
            path = self.ancestors(link)
            for c in path[: path.index(ref)]:
                i = c - 1
                rc, pc = self.link_pose(ref, c)
                z = (rc[0][2], rc[1][2], rc[2][2])
                if self.sm.joints[i].kind is REV:
                    col = (*z, *vec.cross(z, vec.sub(pb, pc)))
                else:
                    col = (0.0, 0.0, 0.0, *z)
                cols[i] = [*vec.mtv(ra, col[:3]), *vec.mtv(ra, col[3:])]
                if sign < 0.0:  # a constant zero stays +0.0
                    cols[i] = [x if isinstance(x, float) and x == 0.0 else -x for x in cols[i]]
        return [[cols[j][r] for j in range(n)] for r in range(6)]


def homogeneous(p: Pose) -> list[Any]:
    """Row-major 4x4 of a pose."""
    r, t = p
    return [r[0][0], r[0][1], r[0][2], t[0], r[1][0], r[1][1], r[1][2], t[1],
            r[2][0], r[2][1], r[2][2], t[2], 0.0, 0.0, 0.0, 1.0]

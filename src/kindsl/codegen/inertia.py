"""A rigid body's inertia over the IR (codegen's form): mass, first moment h = m c and
the tensor about the frame's origin, moved between frames (the shift of its origin:
`shifted`), added, applied to motions and solved.

The reference's spatial inertia is kindsl.spatial.RigidInertia (NumPy arrays,
RBDA's notation); this one holds IR scalars in tuples, so that every zero is a
Python 0.0 that folds away.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.vec import M3, V3

Blocks = tuple[M3, M3, M3]  # a spatial inertia [[A, B], [B^T, C]] as its three blocks


@dataclass(frozen=True)
class Body:
    """A rigid-body inertia in some frame: mass, first moment h = m c, tensor about the origin."""

    mass: Any
    h: V3
    tensor: M3

    def rotated(self, rot: M3) -> Body:
        """The same body seen from axes rot maps its own into: R I R^T, R h."""
        t = vec.mm(vec.mm(rot, self.tensor), vec.transpose(rot))
        return Body(self.mass, vec.mv(rot, self.h), t)

    def translated(self, r: V3) -> Body:
        """The same body about an origin moved by -r (the parallel-axis theorem): r is the
        body's origin in the new frame; the shift added as one term (`shifted`, grouped)."""
        return shifted(self.mass, self.h, self.tensor, r, grouped=True)

    def placed(self, rot: M3, trans: V3) -> Body:
        """The body in a parent frame that places its own by a constant (rot, trans): the
        parallel-axis sum term by term (`shifted`, not grouped: the form the regrouping
        traces)."""
        b = self.rotated(rot)
        return shifted(b.mass, b.h, b.tensor, trans, grouped=False)

    def __add__(self, o: Body) -> Body:
        return Body(self.mass + o.mass, vec.add(self.h, o.h),
                    vec.sym_m(vec.madd(self.tensor, o.tensor)))

    def apply(self, w: V3, v: V3) -> tuple[V3, V3]:
        """The spatial inertia times the motion [w; v]: ([n], [f])."""
        return (vec.add(vec.mv(self.tensor, w), vec.cross(self.h, v)),
                vec.sub(vec.scale(self.mass, v), vec.cross(self.h, w)))

    def matrix(self) -> list[list[Any]]:
        hx = ((0.0, -self.h[2], self.h[1]), (self.h[2], 0.0, -self.h[0]),
              (-self.h[1], self.h[0], 0.0))
        m = self.mass
        top = [[*self.tensor[a], *hx[a]] for a in range(3)]
        bot = [[-hx[a][0], -hx[a][1], -hx[a][2], *(m if a == c else 0.0 for c in range(3))]
               for a in range(3)]
        return top + bot

    def blocks(self) -> Blocks:
        m = self.mass
        return self.tensor, vec.skew(self.h), ((m, 0.0, 0.0), (0.0, m, 0.0), (0.0, 0.0, m))

    def solve(self, wrench: list[Any]) -> list[Any]:
        """[wd; a] with I [wd; a] = wrench (about its CoM, in closed form)."""
        m, h, t = self.mass, self.h, self.tensor
        inv_m = 1.0 / m
        hh = vec.dot(h, h)
        ic = vec.sym_m(tuple(tuple(t[a][c] - ((hh if a == c else 0.0) - h[a] * h[c]) * inv_m  # type: ignore[arg-type]
                                   for c in range(3)) for a in range(3)))
        nt: V3 = (wrench[0], wrench[1], wrench[2])
        f: V3 = (wrench[3], wrench[4], wrench[5])
        rhs = vec.sub(nt, vec.scale(inv_m, vec.cross(h, f)))
        wd = _solve3(ic, rhs)
        a = vec.scale(inv_m, vec.add(f, vec.cross(h, wd)))
        return [*wd, *a]


def _solve3(a: M3, b: V3) -> V3:
    c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1]
    c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2]
    c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0]
    inv_det = 1.0 / (a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02)
    c11 = a[0][0] * a[2][2] - a[0][2] * a[2][0]
    c12 = a[0][1] * a[2][0] - a[0][0] * a[2][1]
    c22 = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    adj = ((c00, c01, c02), (c01, c11, c12), (c02, c12, c22))  # symmetric a: cofactors symmetric
    return vec.scale(inv_det, vec.mv(adj, b))


def shifted(m: Any, h: V3, t: M3, r: V3, *, grouped: bool) -> Body:
    """The body (m, h, t) about the origin O, expressed about O' with r = O - O' (the
    parallel-axis theorem with a first moment): h + m r and
    t + (m r.r + 2 r.h) 1 - m r r^T - r h^T - h r^T.

    `grouped` adds the shift to t as one term, t + (...), as the composite inertia of
    CRBA does; else term by term. The two orders give different bits (and IR nodes),
    and the generated code is fixed by them.
    """
    mr = vec.scale(m, r)
    rr, rh = vec.dot(r, r), vec.dot(r, h)
    if grouped:
        shift = tuple(tuple((m * rr + 2.0 * rh if a == c else 0.0) - mr[a] * r[c]
                            - r[a] * h[c] - h[a] * r[c] for c in range(3)) for a in range(3))
        tensor = vec.sym_m(tuple(tuple(t[a][c] + shift[a][c] for c in range(3))  # type: ignore[arg-type]
                                 for a in range(3)))
    else:
        tensor = vec.sym_m(tuple(tuple(t[a][c] + (m * rr + 2.0 * rh if a == c else 0.0)  # type: ignore[arg-type]
                                       - mr[a] * r[c] - r[a] * h[c] - h[a] * r[c]
                                       for c in range(3)) for a in range(3)))
    return Body(m, vec.add(h, mr), tensor)

"""A rigid body's inertia over the IR (codegen's form), and the shift of its origin.

The reference's spatial inertia is kindsl.spatial.RigidInertia (NumPy arrays,
RBDA's notation); this one holds IR scalars in tuples, so that every zero is a
Python 0.0 that folds away.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.vec import M3, V3


@dataclass(frozen=True)
class Body:
    """A rigid-body inertia in some frame: mass, first moment h = m c, tensor about the origin."""

    mass: Any
    h: V3
    tensor: M3

    def __add__(self, o: Body) -> Body:
        return Body(self.mass + o.mass, vec.add(self.h, o.h),
                    vec.sym_m(tuple(tuple(self.tensor[a][c] + o.tensor[a][c]  # type: ignore[arg-type]
                                          for c in range(3)) for a in range(3))))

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

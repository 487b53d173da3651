"""Each joint kind's model for tracing, chosen once per joint (joint_model).

A joint places its child at the parent's constant joint frame (rot, trans) moved by
q along or about that frame's z axis. What the motion does (to vectors, inertias,
rates and forces: jcalc in spatial_v2, JointModel in Pinocchio) is its kind's class
here; the algorithms call these methods and never test a kind. A new kind is a class
here and an entry in KINDS.

`cs` is the joint's (cos, sin) of its angle (kinematics.Kin.cs); a kind without an
angle ignores it. Vectors and matrices are tuples of floats and IR nodes (vec); a
motion or force is a pair (angular, linear) of 3-vectors.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable

from kindsl.codegen import vec
from kindsl.codegen.inertia import Blocks, Body
from kindsl.codegen.turns import absorb_z
from kindsl.codegen.vec import EZ, M3, V3, ZERO, Mat
from kindsl.ir import Graph
from kindsl.ir.graph import Num
from kindsl.ir.origins import model_value
from kindsl.model import JointKind

CosSin = tuple[Num, Num]


def _cut(m: M3) -> M3:
    """m with its row and column 2 zeroed."""
    return ((m[0][0], m[0][1], 0.0), (m[1][0], m[1][1], 0.0), (0.0, 0.0, 0.0))


def _col2(m: M3) -> V3:
    return (m[0][2], m[1][2], m[2][2])


class JointModel(ABC):
    """What every kind defines (abstract: a kind gets no behaviour it does not state)."""

    rotates: bool  # the child turns with q: a leaf can be traced in its joint frame
    axis: tuple[V3, V3]  # S, the motion subspace (angular, linear), in the child frame

    @abstractmethod
    def cos_sin(self, g: Graph, q: Num, zoff: tuple[float, float], link: str,
                name: str) -> CosSin:
        """The (cos, sin) of the joint's angle q plus its offset zoff, traced into g (in
        link's section, labelled by the joint's name); (1, 0) for a kind without one."""

    @abstractmethod
    def split_rotation(self, rot: Mat[float]) -> tuple[Mat[float], tuple[float, float]]:
        """The joint's constant rotation and the constant angle offset it hands to q."""

    @abstractmethod
    def to_child(self, cs: CosSin, v: V3) -> V3:
        """A joint-frame vector in the child frame."""

    @abstractmethod
    def to_joint(self, cs: CosSin, v: V3) -> V3:
        """A child-frame vector in the joint frame."""

    @abstractmethod
    def to_joint_matrix(self, cs: CosSin, m: M3) -> M3:
        """X m X^T for X = R(joint <- child)."""

    @abstractmethod
    def rotation(self, m: M3, cs: CosSin) -> M3:
        """m R(joint <- child)."""

    @abstractmethod
    def origin(self, rot: M3, trans: V3, q: Num) -> V3:
        """The child's origin in parent coordinates."""

    @abstractmethod
    def project(self, n: V3, f: V3) -> Num:
        """S^T [n; f]: the joint's share of a force in the child frame."""

    @abstractmethod
    def rnea_rates(self, wp: V3, wdp: Callable[[], V3], qd: Num, qdd: Num) -> tuple[V3, V3]:
        """The child's angular velocity and acceleration from the parent's (in the child
        frame; wdp made when asked, after the velocity)."""

    @abstractmethod
    def rnea_accel(self, a: V3, w: V3, qd: Num, qdd: Num) -> V3:
        """The child origin's classical acceleration: the parent's carried over (a) plus
        the joint's own terms, w the child's angular velocity."""

    @abstractmethod
    def aba_rates(self, w: V3, v: V3, qd: Num) -> tuple[V3, V3, V3, V3]:
        """Spatial velocity [w; v] plus S qd, and the bias c = [w; v] x S qd."""

    @abstractmethod
    def aba_project(self, ia: Blocks, pn: V3, pf: V3) -> tuple[V3, V3, Num, Num]:
        """U = IA S (angular, linear), D = S^T U and S^T p for the bias force p."""

    @abstractmethod
    def null_axis(self, ka: Blocks) -> Blocks:
        """The projected inertia Ia - U U^T / D with the exact zeros it has along S
        ((Ia - U U^T / D) S = U - U (S^T U) / D = 0): traced, they would be rounding noise
        that every transform to the parent carries; as zeros they fold away."""

    @abstractmethod
    def add_rate(self, w: V3, v: V3, x: Num) -> tuple[V3, V3]:
        """[w; v] + S x."""

    @abstractmethod
    def base_axis(self, z: V3, pos: V3) -> tuple[V3, V3]:
        """S in base coordinates, for the joint's z axis z through the point pos."""

    @abstractmethod
    def jacobian_column(self, z: V3, pb: V3, pc: V3) -> tuple[V3, V3]:
        """The velocity [angular; linear] of point pb from a unit rate, z the axis through pc."""

    @abstractmethod
    def regroup(self, bd: Body) -> tuple[Body, Body]:
        """(the part of bd that moves as if fixed to the parent, the rest): what the joint's
        motion cannot change (Khalil and Dombre's base inertial parameters)."""


class Prismatic(JointModel):
    """A translation q along z."""

    rotates = False
    axis = (ZERO, EZ)

    def cos_sin(self, g: Graph, q: Num, zoff: tuple[float, float], link: str,
                name: str) -> CosSin:
        return (1.0, 0.0)

    def split_rotation(self, rot: Mat[float]) -> tuple[Mat[float], tuple[float, float]]:
        return rot, (1.0, 0.0)

    def to_child(self, cs: CosSin, v: V3) -> V3:
        return v

    def to_joint(self, cs: CosSin, v: V3) -> V3:
        return v

    def to_joint_matrix(self, cs: CosSin, m: M3) -> M3:
        return m

    def rotation(self, m: M3, cs: CosSin) -> M3:
        return m

    def origin(self, rot: M3, trans: V3, q: Num) -> V3:
        return vec.add(trans, vec.scale(q, _col2(rot)))

    def project(self, n: V3, f: V3) -> Num:
        return f[2]

    def rnea_rates(self, wp: V3, wdp: Callable[[], V3], qd: Num, qdd: Num) -> tuple[V3, V3]:
        return wp, wdp()

    def rnea_accel(self, a: V3, w: V3, qd: Num, qdd: Num) -> V3:
        return (a[0] + 2.0 * w[1] * qd, a[1] - 2.0 * w[0] * qd, a[2] + qdd)  # Coriolis, qdd

    def aba_rates(self, w: V3, v: V3, qd: Num) -> tuple[V3, V3, V3, V3]:
        z = (0.0, 0.0, qd)
        return w, vec.add(v, z), ZERO, vec.cross(w, z)

    def aba_project(self, ia: Blocks, pn: V3, pf: V3) -> tuple[V3, V3, Num, Num]:
        _, b, c = ia
        return _col2(b), _col2(c), c[2][2], pf[2]

    def null_axis(self, ka: Blocks) -> Blocks:
        a, b, c = ka  # S = linear z: B's column 2, C's row and column 2
        b = ((b[0][0], b[0][1], 0.0), (b[1][0], b[1][1], 0.0), (b[2][0], b[2][1], 0.0))
        return vec.sym_m(a), b, vec.sym_m(_cut(c))

    def add_rate(self, w: V3, v: V3, x: Num) -> tuple[V3, V3]:
        return w, (v[0], v[1], v[2] + x)

    def base_axis(self, z: V3, pos: V3) -> tuple[V3, V3]:
        return ZERO, z

    def jacobian_column(self, z: V3, pb: V3, pc: V3) -> tuple[V3, V3]:
        return ZERO, z

    def regroup(self, bd: Body) -> tuple[Body, Body]:
        """A translation leaves the tensor alone: it moves with the parent."""
        return Body(0.0, ZERO, bd.tensor), Body(bd.mass, bd.h, (ZERO, ZERO, ZERO))


class Revolute(JointModel):
    """A rotation Rz(q) about z."""

    rotates = True
    axis = (EZ, ZERO)

    def cos_sin(self, g: Graph, q: Num, zoff: tuple[float, float], link: str,
                name: str) -> CosSin:
        co, so = zoff
        right_angle = co * so == 0.0  # 0, +-pi/2 or pi: an exact, folded angle addition
        with g.section(link, "joint sin/cos"):
            # any other offset goes into the angle: one addition in kindsl_sincos's argument
            angle = q if right_angle else q + model_value(
                math.atan2(so, co), f"q0_{name}",
                f"angle offset of joint {name} (its frame's turn about z)", link)
            c, s = g.cos(angle), g.sin(angle)
            g.label(c, f"c_{name}")
            g.label(s, f"s_{name}")
            if right_angle:
                c, s = c * co - s * so, s * co + c * so
        return (c, s)

    def split_rotation(self, rot: Mat[float]) -> tuple[Mat[float], tuple[float, float]]:
        return absorb_z(rot)

    def to_child(self, cs: CosSin, v: V3) -> V3:
        return vec.rzt(*cs, v)

    def to_joint(self, cs: CosSin, v: V3) -> V3:
        return vec.rz(*cs, v)

    def to_joint_matrix(self, cs: CosSin, m: M3) -> M3:
        return vec.rz_m(*cs, m)

    def rotation(self, m: M3, cs: CosSin) -> M3:
        c, s = cs
        return vec.mm(m, ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0)))

    def origin(self, rot: M3, trans: V3, q: Num) -> V3:
        return trans

    def project(self, n: V3, f: V3) -> Num:
        return n[2]

    def rnea_rates(self, wp: V3, wdp: Callable[[], V3], qd: Num, qdd: Num) -> tuple[V3, V3]:
        w = (wp[0], wp[1], wp[2] + qd)
        wd = wdp()
        return w, (wd[0] + wp[1] * qd, wd[1] - wp[0] * qd, wd[2] + qdd)

    def rnea_accel(self, a: V3, w: V3, qd: Num, qdd: Num) -> V3:
        return a

    def aba_rates(self, w: V3, v: V3, qd: Num) -> tuple[V3, V3, V3, V3]:
        z = (0.0, 0.0, qd)
        wb = vec.add(w, z)
        return wb, v, vec.cross(wb, z), vec.cross(v, z)

    def aba_project(self, ia: Blocks, pn: V3, pf: V3) -> tuple[V3, V3, Num, Num]:
        a, b, _ = ia
        return _col2(a), (b[2][0], b[2][1], b[2][2]), a[2][2], pn[2]

    def null_axis(self, ka: Blocks) -> Blocks:
        a, b, c = ka  # S = angular z: A's row and column 2, B's row 2
        return vec.sym_m(_cut(a)), (b[0], b[1], (0.0, 0.0, 0.0)), vec.sym_m(c)

    def add_rate(self, w: V3, v: V3, x: Num) -> tuple[V3, V3]:
        return (w[0], w[1], w[2] + x), v

    def base_axis(self, z: V3, pos: V3) -> tuple[V3, V3]:
        return z, vec.cross(pos, z)

    def jacobian_column(self, z: V3, pb: V3, pc: V3) -> tuple[V3, V3]:
        return z, vec.cross(z, vec.sub(pb, pc))

    def regroup(self, bd: Body) -> tuple[Body, Body]:
        """The mass, the first moment along the axis and an axisymmetric tensor diag(Iyy,
        Iyy, 0) (a rod on the axis) move with the parent."""
        a = bd.tensor[1][1]
        moved = Body(bd.mass, (0.0, 0.0, bd.h[2]),
                     ((a, 0.0, 0.0), (0.0, a, 0.0), (0.0, 0.0, 0.0)))
        t = bd.tensor
        rest = Body(0.0, (bd.h[0], bd.h[1], 0.0),
                    ((t[0][0] - a, t[0][1], t[0][2]), (t[0][1], t[1][1] - a, t[1][2]),
                     (t[0][2], t[1][2], t[2][2])))
        return moved, rest


KINDS: dict[JointKind, JointModel] = {JointKind.REVOLUTE: Revolute(),
                                      JointKind.PRISMATIC: Prismatic()}


def joint_model(kind: JointKind) -> JointModel:
    """The model of a joint kind; ValueError for a kind codegen does not know."""
    model = KINDS.get(kind)
    if model is None:
        raise ValueError(f"joint kind '{kind}': the code generator has no model for it "
                         f"(known: {', '.join(str(k) for k in KINDS)})")
    return model

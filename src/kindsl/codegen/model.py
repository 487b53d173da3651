"""A robot's constant data over the IR: model values folded, runtime parameters as inputs."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from typing import Any

from kindsl.codegen import vec
from kindsl.codegen.vec import M3, V3
from kindsl.ir import Graph, snap
from kindsl.model import JointKind, Pose, Robot, evaluate


class _Ops:
    def __init__(self, g: Graph) -> None:
        self.sin, self.cos, self.sqrt = g.sin, g.cos, g.sqrt


@dataclass(frozen=True)
class JointData:
    kind: JointKind
    parent: int  # parent link index (0 = base)
    rot: M3  # R(parent <- joint frame)
    trans: V3  # joint frame origin in parent coordinates


@dataclass(frozen=True)
class BodyData:
    """Inertia about the link origin, link axes: mass, first moment h = m c, tensor."""

    mass: Any
    h: V3
    tensor: M3


@dataclass(frozen=True)
class FrameData:
    name: str
    link: int
    rot: M3  # R(link <- frame)
    trans: V3


@dataclass
class SymModel:
    robot: Robot
    graph: Graph
    joints: list[JointData]
    bodies: list[BodyData]
    frames: dict[str, FrameData]
    shift: list[float] = field(default_factory=list)  # link origins moved along z (dynamics)
    dyn_bodies: list[Any] | None = None  # inertial parameters for dynamics, if not regrouped

    def __post_init__(self) -> None:
        if not self.shift:
            self.shift = [0.0] * (len(self.joints) + 1)

    @property
    def n(self) -> int:
        return len(self.joints)

    def link_name(self, b: int) -> str:
        return self.robot.links[b].name

    def frame(self, name: str) -> FrameData:
        if name not in self.frames:
            name = self.robot.frame(name).name  # KeyError if unknown
        return self.frames[name]


# A constant rotation this close to a signed permutation is taken as one: URDF
# exporters write pi/2 to 11 digits (hyq: 4.9e-12 off), and the terms those
# near-zero entries add cost operations for a change of 1e-11 in the results.
ROT_SNAP_TOL = 1e-10


def snap_rotation(r: M3) -> M3:
    """r itself, or the signed permutation matrix within ROT_SNAP_TOL of it."""
    if not all(isinstance(x, float) for row in r for x in row):
        return r
    out = tuple(tuple(0.0 if abs(x) <= ROT_SNAP_TOL else (1.0 if abs(x - 1.0) <= ROT_SNAP_TOL
                      else (-1.0 if abs(x + 1.0) <= ROT_SNAP_TOL else x)) for x in row)
                for row in r)
    perm = all(sorted(abs(x) for x in row) == [0.0, 0.0, 1.0] for row in out) and \
        all(sum(abs(out[a][c]) for a in range(3)) == 1.0 for c in range(3))
    return out if perm else r  # type: ignore[return-value]


def _pose(pose: Pose, env: dict[str, Any], ops: Any) -> tuple[M3, V3]:
    rot = pose.rotation
    r = tuple(tuple(evaluate(x, env, ops) for x in row) for row in rot)
    t = tuple(evaluate(x, env, ops) for x in pose.translation)
    return snap_rotation(r), t  # type: ignore[arg-type]


def sym_model(robot: Robot, g: Graph) -> SymModel:
    """Model values as IR scalars: constants fold, parameters are inputs `params[k]`."""
    ops = _Ops(g)
    env: dict[str, Any] = {p.name: g.input("params", k) for k, p in enumerate(robot.params)}
    joints = []
    for j in robot.joints:
        with g.section(j.child, "model"):
            r, t = _pose(j.placement, env, ops)
            joints.append(JointData(j.kind, robot.link_index(j.parent), r, t))
    bodies = []
    for lk in robot.links:
        with g.section(lk.name, "model"):
            m = evaluate(lk.inertia.mass, env, ops)
            c = tuple(evaluate(x, env, ops) for x in lk.inertia.com)
            tensor = tuple(tuple(evaluate(x, env, ops) for x in row) for row in lk.inertia.tensor)
            bodies.append(BodyData(m, vec.scale(m, c), vec.sym_m(tensor)))  # type: ignore[arg-type]
    frames = {}
    for f in robot.frames():
        r, t = _pose(f.pose, env, ops)
        frames[f.name] = FrameData(f.name, robot.link_index(f.link), r, t)
    return SymModel(robot, g, joints, bodies, frames)


def _nonzero(x: Any) -> bool:
    return not isinstance(x, float) or x != 0.0


def _placements(sm: SymModel, d: list[float]) -> list[V3]:
    """Joint translations when link b's origin moves by d[b] along its z axis."""
    out = []
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        t = list(jd.trans)
        t[2] = t[2] - d[p]
        for k in range(3):
            t[k] = t[k] + d[b] * jd.rot[k][2]
        out.append(tuple(snap(x) if isinstance(x, float) else x for x in t))
    return out  # type: ignore[return-value]


class _NoGraph:
    """Provenance calls that do nothing, for models of plain floats."""

    @contextmanager
    def section(self, link: str = "", step: str = "") -> Iterator[None]:
        yield


def _shifted(sm: SymModel, d: list[float]) -> SymModel:
    ts = _placements(sm, d)
    joints = [replace(jd, trans=ts[i]) for i, jd in enumerate(sm.joints)]
    bodies = list(sm.bodies)
    for b in range(1, sm.n + 1):
        if d[b] != 0.0:
            bd = bodies[b]
            m, h, t, z = bd.mass, bd.h, bd.tensor, -d[b]
            # tensor about the new origin O' = O + d e_z: r = -d e_z from O' to O
            rh = z * h[2]
            mr = (0.0, 0.0, m * z)
            r = (0.0, 0.0, z)
            tensor = tuple(tuple(snap(t[a][c] + (m * z * z + 2.0 * rh if a == c else 0.0)
                                      - mr[a] * r[c] - r[a] * h[c] - h[a] * r[c])
                                 for c in range(3)) for a in range(3))
            bodies[b] = BodyData(m, (h[0], h[1], snap(h[2] + m * z)), tensor)  # type: ignore[arg-type]
    return SymModel(sm.robot, sm.graph, joints, bodies, sm.frames, d)


def _cost(sm: SymModel, d: list[float]) -> int:
    """Non-zero joint offsets (weight 2: a cross product term each way) and non-zero
    inertial parameters once regrouped."""
    from kindsl.codegen.dynamics import regrouped_bodies

    shifted = _shifted(sm, d)
    cost = 2 * sum(_nonzero(x) for jd in shifted.joints for x in jd.trans)
    probe = SymModel(sm.robot, _NoGraph(), shifted.joints, shifted.bodies,  # type: ignore[arg-type]
                     sm.frames, d)
    for bd in regrouped_bodies(probe)[1:]:
        t = bd.tensor
        cost += sum(_nonzero(x) for x in (bd.mass, *bd.h, t[0][0], t[0][1], t[0][2], t[1][1],
                                          t[1][2], t[2][2]))
    return cost


def shifted_for_dynamics(sm: SymModel, d: list[float] | None = None) -> SymModel:
    """The same robot with each link's origin slid along its joint axis where that
    zeroes joint offsets (the freedom Denavit-Hartenberg frames use): fewer terms in
    every cross product with an offset. Joint-space results do not change; the base
    never moves (its wrench and accelerations are outputs), and frames keep theirs."""
    if d is not None:
        return _shifted(sm, d) if any(d) else sm
    n = sm.n
    if sm.robot.params or any(not isinstance(x, float) for jd in sm.joints
                              for x in (*jd.trans, *(v for row in jd.rot for v in row))):
        return sm  # offsets that depend on runtime parameters stay where they are
    d = [0.0] * (n + 1)
    best = _cost(sm, d)
    for _ in range(3):
        improved = False
        for b in range(1, n + 1):
            cands: set[float] = {0.0}
            d0 = d[:]
            d0[b] = 0.0
            ts = _placements(sm, d0)
            jd = sm.joints[b - 1]
            for k in range(3):
                tk = ts[b - 1][k]
                rk = jd.rot[k][2]
                # an axis component within rounding of 0 (1e-12 from rpy) would ask for a
                # slide of 1e8 m, whose m d^2 terms cancel catastrophically (talos' grippers)
                if isinstance(tk, float) and isinstance(rk, float) and abs(rk) > 1e-6 \
                        and tk != 0.0:
                    cands.add(-tk / rk)
            for i, cj in enumerate(sm.joints):
                if cj.parent == b and isinstance(ts[i][2], float) and ts[i][2] != 0.0:
                    cands.add(ts[i][2])
            for c in sorted(cands):
                if c == d[b]:
                    continue
                trial = d0[:]
                trial[b] = c
                cost = _cost(sm, trial)
                if cost < best:
                    best, d, improved = cost, trial, True
        if not improved:
            break
    if not any(d):
        return sm
    return _shifted(sm, d)


def choose_shifts(robot: Robot, count: Any, exhaustive_up_to: int = 12) -> list[float]:
    """Origin shifts for the dynamics: the offset heuristic above, then (for small
    trees) each link's shift undone where that lowers `count(shifts)`, the op count
    of inverse dynamics: count after every idea and keep what pays."""
    from kindsl.ir import Graph

    sm = shifted_for_dynamics(sym_model(robot, Graph()))
    d = list(sm.shift)
    if robot.dof > exhaustive_up_to or not any(d):
        return d
    best = count(d)
    for b in range(1, robot.dof + 1):
        if d[b] != 0.0:
            trial = d[:]
            trial[b] = 0.0
            c = count(trial)
            if c < best:
                best, d = c, trial
    return d

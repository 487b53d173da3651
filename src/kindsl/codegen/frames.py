"""Link frames for the dynamics, chosen per link for sparse joint placements.

Joint-space results (joint forces, M, joint accelerations) do not depend on where a
link's frame sits on its joint axis or how it is turned about it: the two freedoms
Denavit-Hartenberg frames use. The dynamics choose both per link for sparse joint
placements: fewer terms in every transform. The base never moves (its wrench and
accelerations are outputs in its frame), and named frames keep their links' frames.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace

from kindsl.codegen import vec
from kindsl.codegen.dynamics import regrouped_bodies
from kindsl.codegen.inertia import Body
from kindsl.codegen.symbolic import JointData, SymModel, sym_model
from kindsl.codegen.turns import cos_sin, nonzero, reframed_rotation
from kindsl.codegen.vec import Mat, Vec
from kindsl.ir import Graph
from kindsl.ir.origins import model_value
from kindsl.model import Robot
from kindsl.model.mirror import link_pairs
from kindsl.rounding import snap

Counter = Callable[["LinkFrames"], int]  # an op count of a function traced in these frames


@dataclass(frozen=True)
class LinkFrames:
    """Each link's frame for the dynamics: its origin slid shift[b] along its z axis, its
    axes turned turn[b] about it (base first; the base's are 0)."""

    shift: tuple[float, ...]
    turn: tuple[float, ...]

    @staticmethod
    def none(n: int) -> LinkFrames:
        return LinkFrames((0.0,) * (n + 1), (0.0,) * (n + 1))

    def slid(self, shift: list[float]) -> LinkFrames:
        return LinkFrames(tuple(shift), self.turn)


def _tidy(v: tuple[float, ...]) -> tuple[float, ...]:
    """Rounding left by a turn (1e-17 where a zero was made) set back to 0."""
    top = max((abs(x) for x in v), default=0.0)
    return tuple(0.0 if abs(x) <= 1e-13 * top else x for x in v)


def _placements(sm: SymModel, d: tuple[float, ...]) -> list[Vec[float]]:
    """Joint translations when link b's origin moves by d[b] along its z axis."""
    out = []
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        t, rot = list(vec.floats(jd.trans)), vec.floats_m(jd.rot)
        t[2] = t[2] - d[p]
        for k in range(3):
            t[k] = t[k] + d[b] * rot[k][2]
        out.append((snap(t[0]), snap(t[1]), snap(t[2])))
    return out


class _NoGraph:
    """Provenance calls that do nothing, for models of plain floats."""

    @contextmanager
    def section(self, link: str = "", step: str = "") -> Iterator[None]:
        yield


def _named(sm: SymModel, fr: LinkFrames) -> LinkFrames:
    """The frames' slides and turns as model values (kindsl.ir.origins), d_<link> and
    th_<link>, for a model whose constants know their origins: what the constants they
    fold into were folded from."""
    if not sm.origins:
        return fr
    names = [sm.link_name(b) for b in range(sm.n + 1)]
    why = "of the dynamics' frame of link"
    return LinkFrames(
        tuple(model_value(d, f"d_{nm}", f"slide along z {why} {nm}", nm)
              for d, nm in zip(fr.shift, names, strict=True)),
        tuple(model_value(a, f"th_{nm}", f"turn about z {why} {nm}", nm)
              for a, nm in zip(fr.turn, names, strict=True)))


def _reframed(sm: SymModel, fr: LinkFrames) -> SymModel:
    """The model with every link in the frame `fr` gives it (constants only)."""
    fr = _named(sm, fr)
    ts = _placements(sm, fr.shift)
    cs = [cos_sin(a) for a in fr.turn]
    joints = []
    for i, jd in enumerate(sm.joints):
        b, p = i + 1, jd.parent
        tr = _tidy(vec.rzt(*cs[p], ts[i]))
        rot, zoff = _joint_rotation(jd, cs[p], cs[b])
        joints.append(replace(jd, rot=rot, trans=tr, zoff=zoff))  # type: ignore[arg-type]
    bodies = [sm.bodies[0], *(_body_in_frame(sm.bodies[b], fr.shift[b], fr.turn[b])
                              for b in range(1, sm.n + 1))]
    return SymModel(sm.robot, sm.graph, joints, bodies, sm.frames, list(fr.shift),
                    turn=list(fr.turn), origins=sm.origins)


def _joint_rotation(jd: JointData, parent: tuple[float, float], child: tuple[float, float]
                    ) -> tuple[Mat[float], tuple[float, float]]:
    """A joint's constant rotation and angle offset (zoff) with its parent's and its
    child's axes turned by these (cos, sin)."""
    rot = reframed_rotation(vec.floats_m(jd.rot), parent, child)
    return jd.model.split_rotation(rot)


def _body_in_frame(bd: Body, shift: float, turn: float) -> Body:
    """A link's inertia with its origin slid `shift` along z and its axes turned `turn`
    about it (bd itself where both are 0).

    The slide is codegen.inertia.shifted for r = (0, 0, -shift), written out: its
    (m z) z, not m (z z), and its snapped entries set the bits of the constants that
    the generated code prints."""
    m = bd.mass
    h, t = vec.floats(bd.h), vec.floats_m(bd.tensor)
    if shift != 0.0:
        z = -shift
        # tensor about the new origin O' = O + d e_z: r = -d e_z from O' to O
        rh = z * h[2]
        mr = (0.0, 0.0, m * z)
        r = (0.0, 0.0, z)
        t = tuple(tuple(snap(t[a][c] + (m * z * z + 2.0 * rh if a == c else 0.0)
                             - mr[a] * r[c] - r[a] * h[c] - h[a] * r[c])
                        for c in range(3)) for a in range(3))  # type: ignore[assignment]
        h = (h[0], h[1], snap(h[2] + m * z))
    if turn != 0.0:
        c, s = cos_sin(turn)
        h = _tidy(vec.rzt(c, s, h))  # type: ignore[assignment]
        flat = _tidy(tuple(x for row in vec.rz_m(c, -s, t) for x in row))
        t = vec.sym_m((flat[0:3], flat[3:6], flat[6:9]))  # type: ignore[arg-type]
    return bd if (m, h, t) == (bd.mass, bd.h, bd.tensor) else Body(m, h, t)


def _cost(sm: SymModel, fr: LinkFrames) -> int:
    """Non-zero joint offsets (weight 2: a cross product term each way), rotation entries
    (2, or 1 for +-1: each is a term in every transform), angle offsets off the right
    angles (2) and non-zero inertial parameters once regrouped."""
    moved = _reframed(sm, fr)
    cost = 2 * sum(nonzero(x) for jd in moved.joints for x in jd.trans)
    for jd in moved.joints:
        cost += sum(0 if x == 0.0 else (1 if abs(x) == 1.0 else 2)
                    for row in vec.floats_m(jd.rot) for x in row)
        cost += 2 * (jd.zoff[0] * jd.zoff[1] != 0.0)
    probe = SymModel(sm.robot, _NoGraph(), moved.joints, moved.bodies,  # type: ignore[arg-type]
                     sm.frames)
    for bd in regrouped_bodies(probe)[1:]:
        t = bd.tensor
        cost += sum(nonzero(x) for x in (bd.mass, *bd.h, t[0][0], t[0][1], t[0][2], t[1][1],
                                          t[1][2], t[2][2]))
    return cost


def _constant(sm: SymModel) -> bool:
    return not sm.robot.params and all(isinstance(x, float) for jd in sm.joints
                                       for x in (*jd.trans, *(v for row in jd.rot for v in row)))


def _search_shifts(sm: SymModel, turn: tuple[float, ...]) -> LinkFrames:
    """Link origins slid along their axes where that zeroes joint offsets, the axes turned
    by `turn`: coordinate descent on _cost."""
    n = sm.n
    fr = LinkFrames((0.0,) * (n + 1), turn)
    d = [0.0] * (n + 1)
    best = _cost(sm, fr)
    cs = [cos_sin(a) for a in turn]
    for _ in range(3):
        improved = False
        for b in range(1, n + 1):
            cands: set[float] = {0.0}
            d0 = d[:]
            d0[b] = 0.0
            ts = _placements(sm, tuple(d0))
            jd = sm.joints[b - 1]
            # the turned parent sees the offset and the axis turned alike
            tb = vec.rzt(*cs[jd.parent], ts[b - 1])
            axis = vec.rzt(*cs[jd.parent], (jd.rot[0][2], jd.rot[1][2], jd.rot[2][2]))
            for k in range(3):
                tk, rk = tb[k], axis[k]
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
                cost = _cost(sm, fr.slid(trial))
                if cost < best:
                    best, d, improved = cost, trial, True
        if not improved:
            break
    return fr.slid(d)


def _unshifted(sm: SymModel, turn: tuple[float, ...]) -> LinkFrames:
    """Link origins where they are, axes turned by `turn` (no search)."""
    return LinkFrames((0.0,) * (sm.n + 1), turn)


def _dh_turns(sm: SymModel) -> tuple[float, ...]:
    """Each link turned about its axis so that its main child's axis (the child with the
    largest subtree) has no x component: that joint's rotation is then Rx(alpha), the
    rest of it going into the child's angle. An axis parallel to the link's turns it so
    that the child's offset has no y component."""
    n = sm.n
    size = [1] * (n + 1)
    for i in reversed(range(n)):
        size[sm.joints[i].parent] += size[i + 1]
    main: dict[int, int] = {}
    for i, jd in enumerate(sm.joints):
        p = jd.parent
        if p > 0 and (p not in main or size[i + 1] > size[main[p] + 1]):
            main[p] = i
    turn = [0.0] * (n + 1)
    for p, i in main.items():
        jd = sm.joints[i]
        (_, _, ux), (_, _, uy), _ = vec.floats_m(jd.rot)
        tx, ty, _ = vec.floats(jd.trans)
        if math.hypot(ux, uy) > 1e-9:
            turn[p] = math.atan2(-ux, uy)
        elif math.hypot(tx, ty) > 1e-12:
            turn[p] = math.atan2(ty, tx)
    return tuple(turn)


def reframed_for_dynamics(sm: SymModel, fr: LinkFrames) -> SymModel:
    """The same robot with each link's frame as `fr` (from choose_frames) gives it.
    Models whose placements depend on runtime parameters stay as they are."""
    return _reframed(sm, fr) if _constant(sm) else sm


def _leaf_turn_candidates(sm: SymModel, fr: LinkFrames, b: int) -> dict[str, float]:
    """Turns of leaf b about its axis that zero one of its inertial parameters, by the
    parameter: h_x, h_y, I_xz or I_yz (each a cos + b sin of the turn), or I_xy (of
    twice the turn)."""
    def entries(phi: float) -> tuple[list[float], float]:
        bd = _body_in_frame(sm.bodies[b], fr.shift[b], phi)
        h, t = vec.floats(bd.h), vec.floats_m(bd.tensor)
        return [h[0], h[1], t[0][2], t[1][2]], t[0][1]

    p0 = fr.turn[b]
    (e0, x0), (e1, _), (_, x1) = (entries(p0 + d) for d in (0.0, math.pi / 2, math.pi / 4))
    cands = {k: p0 + math.atan2(-a, c)
             for k, a, c in zip(("hx", "hy", "ixz", "iyz"), e0, e1, strict=True)
             if (a, c) != (0.0, 0.0)}
    if (x0, x1) != (0.0, 0.0):
        cands["ixy"] = p0 + 0.5 * math.atan2(-x0, x1)
    return cands


def _leaf_groups(sm: SymModel) -> list[tuple[int, ...]]:
    """The leaves to turn, a mirrored limb's leaf (kindsl.model.mirror.link_pairs) with its
    mirror: turned alike they keep one shape, so that their code still pairs. A leaf
    paired with a link that is not one stays as it is: its pairs save more than a
    turn's few operations."""
    parents = {jd.parent for jd in sm.joints}
    leaves = [b for b in range(1, sm.n + 1) if b not in parents]
    index = sm.robot.link_index
    mirror: dict[int, int] = {}
    for a, m in link_pairs(sm.robot).items():
        mirror[index(a)], mirror[index(m)] = index(m), index(a)
    groups: list[tuple[int, ...]] = []
    seen: set[int] = set()
    for b in leaves:
        if b in seen or (b in mirror and mirror[b] in parents):
            continue
        group: tuple[int, ...] = (b, mirror[b]) if b in mirror else (b,)
        seen.update(group)
        groups.append(group)
    return groups


def _turn_leaves(sm: SymModel, fr: LinkFrames, best: int, count: Counter,
                 guard: Counter) -> LinkFrames:
    """A leaf's turn about its axis moves no other link: each leaf (with its mirror, as
    one) tries the turns that zero one of its inertial parameters, kept where `count`
    goes down and `guard` does not go up."""
    bound = guard(fr)
    for group in _leaf_groups(sm):
        cands = [_leaf_turn_candidates(sm, fr, b) for b in group]
        for kind in cands[0]:
            if any(kind not in c for c in cands):
                continue
            turn = list(fr.turn)
            for b, c in zip(group, cands, strict=True):
                turn[b] = c[kind]
            trial = LinkFrames(fr.shift, tuple(turn))
            if len(group) == 2:
                trial = _mirror_offset(sm, trial, *group)
            n = count(trial)
            if n >= best:
                continue
            guarded = guard(trial)
            if guarded <= bound:
                best, bound, fr = n, guarded, trial
    return fr


def _mirror_offset(sm: SymModel, fr: LinkFrames, b: int, m: int) -> LinkFrames:
    """Leaf m, the mirror of leaf b, turned half a turn more where that gives its joint
    angle an offset of b's sign (q + a beside q + c, not q - c): the parameter a turn
    zeroes stays zero, and the two limbs' code keeps one shape, which pairs."""
    def sign(f: LinkFrames, k: int) -> float:
        jd = sm.joints[k - 1]
        _, (co, so) = _joint_rotation(jd, cos_sin(f.turn[jd.parent]), cos_sin(f.turn[k]))
        return math.copysign(1.0, math.atan2(so, co)) if co * so != 0.0 else 0.0

    want = sign(fr, b)
    if sign(fr, m) == want:
        return fr
    turn = list(fr.turn)
    turn[m] += math.pi
    other = LinkFrames(fr.shift, tuple(turn))
    return other if sign(other, m) == want else fr


def _no_guard(fr: LinkFrames) -> int:
    return 0


# The shift search reframes the whole model for every candidate: quadratic in the joints
# (170 s of a 250-joint chain's generation). Above this, link origins stay where they are.
SHIFT_SEARCH_UP_TO = 100


def choose_frames(robot: Robot, count: Counter, exhaustive_up_to: int = 12,
                  guard: Counter = _no_guard, leaf_turns_up_to: int = 50,
                  shift_search_up_to: int = SHIFT_SEARCH_UP_TO) -> LinkFrames:
    """Link frames for the dynamics: the shift heuristic with and without the
    Denavit-Hartenberg turns, whichever gives `count(frames)` (the op count of inverse
    dynamics) fewer; then, for small trees, each link's shift undone where that lowers
    the count; and, up to `leaf_turns_up_to` joints, each leaf turned where that does
    without raising `guard(frames)` (another function's count): count after every idea
    and keep what pays. The leaf turns cost a count per candidate, a few per cent fewer
    operations for seconds of generation on a large tree, hence their bound. Above
    `shift_search_up_to` joints only the turns are tried, shifts all 0."""
    sm = sym_model(robot, Graph(), origins=False)  # a search: the frames, not the code
    if not _constant(sm):
        return LinkFrames.none(robot.dof)
    search = _search_shifts if robot.dof <= shift_search_up_to else _unshifted
    fr = search(sm, (0.0,) * (robot.dof + 1))
    best = count(fr)
    turn = _dh_turns(sm)
    if any(turn):
        trial = search(sm, turn)
        c = count(trial)
        if c < best:
            best, fr = c, trial
    if robot.dof <= exhaustive_up_to:
        d = list(fr.shift)
        for b in range(1, robot.dof + 1):
            if d[b] != 0.0:
                trial_d = d[:]
                trial_d[b] = 0.0
                c = count(fr.slid(trial_d))
                if c < best:
                    best, d = c, trial_d
        fr = fr.slid(d)
    if robot.dof > leaf_turns_up_to:
        return fr
    return _turn_leaves(sm, fr, best, count, guard)

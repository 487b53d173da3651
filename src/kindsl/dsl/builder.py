"""From a KinDSL parse tree to a checked Robot, reporting every semantic error.

The grammar accepts items in any order and number; here each block is checked
(missing, repeated, unknown items), names are resolved (with "did you mean"),
the tree is checked (model.validate), inertias are converted to the model's
convention and checked physically, and only an error-free file gives a Robot.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from kindsl.diagnostics import DiagnosticSink, SourceLoc, did_you_mean
from kindsl.dsl.source import SourceText
from kindsl.dsl.values import Values
from kindsl.model import expr
from kindsl.model.expr import Value
from kindsl.model.robot import (
    Frame,
    Inertia,
    Joint,
    JointKind,
    Limits,
    Link,
    Mat3,
    Mimic,
    Pose,
    Robot,
    Vec3,
    matmul,
    matvec,
    parallel_axis,
    transpose,
)
from kindsl.model.validate import (
    Edge,
    check_has_joint,
    check_inertia,
    check_limits,
    check_mimic,
    check_translation,
    check_tree,
    check_unique,
)

MOMENTS = ("Ix", "Iy", "Iz", "Ixy", "Ixz", "Iyz")
INERTIA_KEYS = ("mass", "CoM", *MOMENTS, "ref_frame")
LIMIT_KEYS = ("lower", "upper", "velocity", "effort")
POSE_KEYS = ("translation", "rotation")


@dataclass
class _Decl:
    """A link's or a joint's block: its node, name and place, and its id if it has one."""

    node: Any
    name: str
    loc: SourceLoc
    id: int | None = None
    id_loc: SourceLoc | None = None


@dataclass(kw_only=True)
class _LinkDecl(_Decl):
    is_base: bool
    inertia_node: Any = None
    children: list[Any] = field(default_factory=list)
    frames: list[Frame] = field(default_factory=list)


@dataclass(kw_only=True)
class _JointDecl(_Decl):
    kind: JointKind
    placement: Pose | None = None
    limits: Limits | None = None
    mimic: Mimic | None = None
    mimic_loc: SourceLoc | None = None


@dataclass(frozen=True)
class BuildOptions:
    allow_nonphysical: bool = False


class Builder:
    """One file's semantic pass; `build()` returns the Robot or None on errors."""

    def __init__(self, tree: Any, src: SourceText, sink: DiagnosticSink,
                 options: BuildOptions = BuildOptions()) -> None:
        self.tree, self.src, self.sink, self.options = tree, src, sink, options
        self.values = Values(tree, src, sink)
        self._links: dict[str, _LinkDecl] = {}
        self._mass_locs: dict[str, SourceLoc] = {}

    # -- helpers -------------------------------------------------------------
    def loc(self, node: Any) -> SourceLoc:
        return self.src.node_loc(node)

    def _value(self, node: Any) -> Value | None:
        return self.values.value(node)

    def _vec(self, node: Any) -> Vec3 | None:
        xs = [self._value(node.x), self._value(node.y), self._value(node.z)]
        if any(x is None for x in xs):
            return None
        return (xs[0], xs[1], xs[2])  # type: ignore[return-value]

    def _int(self, node: Any, what: str) -> int | None:
        v = self._value(node)
        if v is None:
            return None
        if isinstance(v, expr.Expr) or v != int(v):
            self.sink.error(self.loc(node), "bad-id", f"{what} must be an integer")
            return None
        return int(v)

    def _unknown_key(self, item: Any, known: tuple[str, ...], block: str) -> None:
        self.sink.error(self.loc(item), "unknown-key", f"unknown item '{item.key}' in {block}",
                        did_you_mean(item.key, known))

    def _pose(self, items: list[Any], where: str, at: Any) -> Pose | None:
        got: dict[str, Vec3 | None] = {}
        for it in items:
            if it.key not in POSE_KEYS:
                self._unknown_key(it, POSE_KEYS, where)
                continue
            if it.key in got:
                self.sink.error(self.loc(it), "duplicate-item",
                                f"'{it.key}' given twice in {where}")
                continue
            got[it.key] = self._vec(it.vec)
        for key in POSE_KEYS:
            if key not in got:
                self.sink.error(self.loc(at), "missing-item", f"{where} has no '{key}'")
        t, r = got.get("translation"), got.get("rotation")
        if t is None or r is None:
            return None
        pose = Pose(t, r)
        check_translation(pose, where, self.loc(at), self.sink, self.values.defaults())
        return pose

    # -- declarations --------------------------------------------------------
    def _link(self, node: Any, is_base: bool) -> _LinkDecl:
        d = _LinkDecl(node, node.name, self.src.name_loc(node, node.name), is_base=is_base)
        what = "the robot base" if is_base else f"link '{d.name}'"
        seen: dict[str, Any] = {}
        for it in node.items:
            kind = type(it).__name__
            if kind in ("IdItem", "InertiaBlock", "Children") and kind in seen:
                label = {"IdItem": "an id", "InertiaBlock": "an inertia block",
                         "Children": "a children block"}[kind]
                self.sink.error(self.loc(it), "duplicate-item",
                                f"{what} already has {label} (at {self.loc(seen[kind])})")
                continue
            seen.setdefault(kind, it)
            if kind == "IdItem":
                d.id, d.id_loc = self._int(it.value, f"the id of {what}"), self.loc(it)
            elif kind == "InertiaBlock":
                d.inertia_node = it
            elif kind == "Children":
                d.children = list(it.children)
            elif kind == "FramesBlock":
                for f in it.frames:
                    pose = self._pose(f.items, f"frame '{f.name}'", f)
                    if pose is not None:
                        d.frames.append(Frame(f.name, d.name, pose, "user",
                                              self.src.name_loc(f, f.name)))
        if is_base:
            if d.id is not None and d.id != 0:
                self.sink.error(d.id_loc or d.loc, "bad-id",
                                f"the robot base has id 0, not {d.id}")
            d.id = 0
        elif "IdItem" not in seen:
            self.sink.error(d.loc, "missing-id", f"{what} has no id (write `id = N`, N >= 1)")
        elif d.id is not None and d.id < 1:
            self.sink.error(d.id_loc or d.loc, "bad-id",
                            f"the id of {what} must be 1 or more (0 is the base), not {d.id}")
        if d.inertia_node is None and not (is_base and not node.floating):
            self.sink.error(d.loc, "missing-inertia",
                            f"{what} has no inertia block (a virtual link has an all-zero one)")
        return d

    def _joint(self, node: Any) -> _JointDecl:
        kind = JointKind.REVOLUTE if node.kind == "r_joint" else JointKind.PRISMATIC
        d = _JointDecl(node, node.name, self.src.name_loc(node, node.name), kind=kind)
        seen: dict[str, Any] = {}
        for it in node.items:
            k = type(it).__name__
            if k in seen:
                self.sink.error(self.loc(it), "duplicate-item",
                                f"joint '{d.name}' already has this block (at "
                                f"{self.loc(seen[k])})")
                continue
            seen[k] = it
            if k == "IdItem":
                d.id, d.id_loc = self._int(it.value, f"the id of joint '{d.name}'"), self.loc(it)
            elif k == "RefFrameBlock":
                d.placement = self._pose(it.items, f"the ref_frame of joint '{d.name}'", it)
            elif k == "LimitsBlock":
                d.limits = self._limits(it, d.name)
            elif k == "MimicBlock":
                d.mimic, d.mimic_loc = self._mimic(it, d.name), self.loc(it)
        if "RefFrameBlock" not in seen:
            self.sink.error(d.loc, "missing-item",
                            f"joint '{d.name}' has no ref_frame (its placement in the parent)")
        return d

    def _limits(self, node: Any, joint: str) -> Limits | None:
        got: dict[str, Value | None] = {}
        for it in node.items:
            if it.key not in LIMIT_KEYS:
                self._unknown_key(it, LIMIT_KEYS, f"the limits of joint '{joint}'")
            elif it.key in got:
                self.sink.error(self.loc(it), "duplicate-item", f"'{it.key}' given twice")
            else:
                got[it.key] = self._value(it.value)
        if any(v is None for v in got.values()):
            return None
        limits = Limits(**got)
        check_limits(limits, joint, self.loc(node), self.sink, self.values.defaults())
        return limits

    def _mimic(self, node: Any, joint: str) -> Mimic | None:
        target: str | None = None
        got: dict[str, float] = {}
        ok = True
        for it in node.items:
            key = "joint" if type(it).__name__ == "MimicJoint" else it.key
            if key not in ("joint", "multiplier", "offset"):
                self._unknown_key(it, ("joint", "multiplier", "offset"),
                                  f"the mimic of joint '{joint}'")
                ok = False
            elif key in got or (key == "joint" and target is not None):
                self.sink.error(self.loc(it), "duplicate-item", f"'{key}' given twice")
                ok = False
            elif key == "joint":
                if type(it).__name__ != "MimicJoint":
                    self.sink.error(self.loc(it), "bad-value", "'joint' must name a joint")
                    ok = False
                    continue
                target = it.joint.name
            else:
                v = self._value(it.value)
                if isinstance(v, expr.Expr):
                    self.sink.error(self.loc(it), "not-constant",
                                    f"the mimic {key} must be a number")
                    v = None
                ok = ok and v is not None
                if v is not None:
                    got[key] = float(v)
        if target is None:
            self.sink.error(self.loc(node), "missing-item",
                            f"the mimic of joint '{joint}' has no `joint = NAME`")
            return None
        if not ok:
            return None
        mimic = Mimic(target, got.get("multiplier", 1.0), got.get("offset", 0.0))
        return mimic if check_mimic(mimic, joint, self.loc(node), self.sink) else None

    def _check_mimics(self, joints: Mapping[str, _JointDecl]) -> None:
        for j in joints.values():
            if j.mimic is None:
                continue
            loc = j.mimic_loc or j.loc
            t = joints.get(j.mimic.joint)
            if t is None:
                self.sink.error(loc, "unknown-joint", f"joint '{j.name}' mimics unknown joint "
                                f"'{j.mimic.joint}'", did_you_mean(j.mimic.joint, joints))
            elif t is j or t.mimic is not None:
                self.sink.error(loc, "mimic-chain", f"joint '{j.name}' mimics '{t.name}', "
                                "which is not an independent joint")

    # -- inertia -------------------------------------------------------------
    def _inertia(self, d: _LinkDecl) -> Inertia | None:
        node = d.inertia_node
        what = "the robot base" if d.is_base else f"link '{d.name}'"
        if node is None:
            return Inertia()
        got: dict[str, Any] = {}
        ref: Any = None
        ok = True
        for it in node.items:
            kind = type(it).__name__
            key = "ref_frame" if kind == "InertiaRefFrame" else it.key
            if key not in INERTIA_KEYS:
                self._unknown_key(it, INERTIA_KEYS, f"the inertia of {what}")
                ok = False
                continue
            if key in got or (key == "ref_frame" and ref is not None):
                self.sink.error(self.loc(it), "duplicate-item", f"'{key}' given twice")
                ok = False
                continue
            if key == "ref_frame":
                if kind != "InertiaRefFrame":
                    self.sink.error(self.loc(it), "bad-value",
                                    "'ref_frame' must name a frame of the link")
                    ok = False
                    continue
                ref = it.frame
                continue
            is_vec = kind == "VecItem"
            if (key == "CoM") != is_vec:
                shape = "a vector (x, y, z)" if key == "CoM" else "a single value"
                self.sink.error(self.loc(it), "bad-value", f"'{key}' must be {shape}")
                ok = False
                continue
            v = self._vec(it.vec) if is_vec else self._value(it.value)
            if key == "mass":
                self._mass_locs[d.name] = self.loc(it.value)
            got[key] = v
            ok = ok and v is not None
        for key in ("mass", "CoM", *MOMENTS):
            if key not in got:
                self.sink.error(self.loc(node), "missing-item",
                                f"the inertia of {what} has no '{key}'")
                ok = False
        if not ok:
            return None
        m, c = got["mass"], got["CoM"]
        ix, iy, iz, ixy, ixz, iyz = (got[k] for k in MOMENTS)
        # KinDSL's Ixy is the product of inertia (sum m x y): the tensor entry is -Ixy.
        tensor: Mat3 = ((ix, -ixy, -ixz), (-ixy, iy, -iyz), (-ixz, -iyz, iz))
        if ref is not None:
            pose = self._ref_frame_pose(d, ref)
            if pose is None:
                return None
            return _express_in_link(m, c, tensor, pose)
        return Inertia(m, c, tensor)

    def _ref_frame_pose(self, d: _LinkDecl, ref: Any) -> Pose | None:
        if ref.name == f"fr_{d.name}":
            return Pose()
        for f in d.frames:
            if f.name == ref.name:
                return f.pose
        own = [f.name for f in d.frames] + [f"fr_{d.name}"]
        elsewhere = [lk.name for lk in self._links.values()
                     if any(f.name == ref.name for f in lk.frames)]
        why = (f": it is a frame of link '{elsewhere[0]}'; the inertia of a link is given in "
               "one of its own frames") if elsewhere else ""
        self.sink.error(self.loc(ref), "unknown-frame",
                        f"unknown frame '{ref.name}' of link '{d.name}'{why}",
                        "" if elsewhere else did_you_mean(ref.name, own))
        return None

    # -- the whole file ------------------------------------------------------
    def build(self) -> Robot | None:
        tree, sink = self.tree, self.sink
        bases = [e for e in tree.elements if type(e).__name__ == "RobotBase"]
        if not bases:
            sink.error(self.src.name_loc(tree, tree.name), "missing-base",
                       f"robot '{tree.name}' has no RobotBase")
        for extra in bases[1:]:
            sink.error(self.src.name_loc(extra, extra.name), "two-bases",
                       f"a second RobotBase '{extra.name}' (the base is "
                       f"'{bases[0].name}'); other links are declared with `link`")
        decls = [self._link(e, type(e).__name__ == "RobotBase") for e in tree.elements
                 if type(e).__name__ in ("RobotBase", "Link")]
        jdecls = [self._joint(e) for e in tree.elements if type(e).__name__ == "Joint"]
        check_unique(((d.name, d.loc) for d in decls), "link", sink)
        check_unique(((d.name, d.loc) for d in jdecls), "joint", sink)
        for d in decls:
            self._links.setdefault(d.name, d)
        joints: dict[str, _JointDecl] = {}
        for j in jdecls:
            joints.setdefault(j.name, j)
        base = bases[0].name if bases else None

        edges = self._edges(joints)
        parents: dict[str, Edge] = {}
        if base is not None:
            # A joint named in a broken children entry is not "unused": that entry has an error.
            named = {ch.joint.name for d in self._links.values() for ch in d.children}
            in_edges = {e.joint for e in edges}
            used_or_unnamed = {n: j.loc for n, j in joints.items()
                               if n not in named or n in in_edges}
            parents = check_tree(base, {n: d.loc for n, d in self._links.items()}, edges, sink,
                                 used_or_unnamed)
            if not edges:  # a broken children entry has its own error
                check_has_joint(0, base, self._links[base].loc, sink,
                                floating=bool(bases[0].floating))
        self._check_ids(parents, joints)
        self._check_frames(joints, parents)
        self._check_mimics(joints)

        inertias: dict[str, Inertia | None] = {}
        env = self.values.defaults()
        for name, d in self._links.items():
            inertias[name] = inertia = self._inertia(d)
            if inertia is not None and d.inertia_node is not None:
                check_inertia(inertia, name, self.loc(d.inertia_node), sink,
                              allow_nonphysical=self.options.allow_nonphysical, env=env,
                              mass_loc=self._mass_locs.get(name))
        if sink.has_errors or base is None:
            return None

        links = []
        for name, d in self._links.items():
            if name != base and name not in parents:
                continue
            inertia = inertias[name]
            assert inertia is not None and d.id is not None
            pj = parents[name].joint if name in parents else None
            links.append(Link(name, d.id, inertia, pj, tuple(d.frames), d.loc,
                              self.loc(d.inertia_node) if d.inertia_node is not None else None))
        model_joints = []
        for child, e in parents.items():
            j = joints[e.joint]
            assert j.placement is not None
            model_joints.append(Joint(j.name, j.kind, e.parent, child, j.placement, j.limits,
                                      j.loc, j.mimic))
        base_link = next(lk for lk in links if lk.name == base)
        try:
            return Robot.build(tree.name, base_link, links, model_joints,
                               floating=bool(bases[0].floating), params=self.values.params,
                               source=self.src.file)
        except (ValueError, KeyError) as e:  # checked above; a guard, not a path
            sink.error(self.src.name_loc(tree, tree.name), "internal", str(e))
            return None

    def _edges(self, joints: Mapping[str, _JointDecl]) -> list[Edge]:
        edges = []
        for d in self._links.values():
            for ch in d.children:
                ok = True
                if ch.link.name not in self._links:
                    self.sink.error(self.loc(ch.link), "unknown-link",
                                    f"unknown link '{ch.link.name}'",
                                    did_you_mean(ch.link.name, self._links))
                    ok = False
                if ch.joint.name not in joints:
                    self.sink.error(self.loc(ch.joint), "unknown-joint",
                                    f"unknown joint '{ch.joint.name}'",
                                    did_you_mean(ch.joint.name, joints))
                    ok = False
                if ok:
                    edges.append(Edge(d.name, ch.link.name, ch.joint.name, self.loc(ch)))
        return edges

    def _check_ids(self, parents: Mapping[str, Edge], joints: Mapping[str, _JointDecl]) -> None:
        seen: dict[int, _LinkDecl] = {}
        for d in self._links.values():
            if d.id is None or d.is_base:
                continue
            if d.id in seen:
                self.sink.error(d.id_loc or d.loc, "duplicate-id",
                                f"id {d.id} of link '{d.name}' is already the id of "
                                f"'{seen[d.id].name}' (at {seen[d.id].id_loc})")
            else:
                seen[d.id] = d
        for child, e in parents.items():
            c, p = self._links[child], self._links[e.parent]
            if c.id is not None and p.id is not None and c.id < p.id:
                self.sink.error(c.id_loc or c.loc, "id-order",
                                f"link '{child}' has id {c.id}, below the id {p.id} of its "
                                f"parent '{e.parent}': ids must grow from the base outwards")
        jseen: dict[int, _JointDecl] = {}
        for j in joints.values():
            if j.id is None:
                continue
            if j.id in jseen:
                self.sink.error(j.id_loc or j.loc, "duplicate-id",
                                f"id {j.id} of joint '{j.name}' is already the id of joint "
                                f"'{jseen[j.id].name}'")
                continue
            jseen[j.id] = j
        for child, e in parents.items():
            j, c = joints[e.joint], self._links[child]
            if j.id is not None and c.id is not None and j.id != c.id:
                self.sink.warning(j.id_loc or j.loc, "joint-id",
                                  f"joint '{j.name}' has id {j.id} but moves link '{child}' "
                                  f"with id {c.id}; joints are numbered by the link they move")

    def _check_frames(self, joints: Mapping[str, _JointDecl],
                      parents: Mapping[str, Edge]) -> None:
        names: list[tuple[str, SourceLoc]] = [(f"fr_{d.name}", d.loc) for d in self._links.values()]
        names += [(f.name, f.loc or d.loc) for d in self._links.values() for f in d.frames]
        check_unique(names, "frame", self.sink)
        link_frames = {f"fr_{n}" for n in self._links}
        joint_parent = {e.joint: e.parent for e in parents.values()}
        user_frames: dict[str, list[tuple[_LinkDecl, Any]]] = {}
        for d in self._links.values():
            for f in d.frames:
                user_frames.setdefault(f.name, []).append((d, f))
        for j in joints.values():
            frame = f"fr_{j.name}"
            if frame in link_frames:
                self.sink.error(j.loc, "duplicate-name",
                                f"joint '{j.name}' and link '{j.name}' would both have the "
                                f"frame '{frame}'")
                continue
            if j.name not in joint_parent or j.placement is None:
                continue
            for d, f in user_frames.get(frame, []):
                same = (d.name == joint_parent[j.name]
                        and _close(f.pose, j.placement, self.values.defaults()))
                if not same:
                    self.sink.warning(f.loc or d.loc, "frame-hides-joint-frame",
                                      f"user frame '{frame}' of link '{d.name}' hides the "
                                      f"frame of joint '{j.name}', which is elsewhere")


def _close(a: Pose, b: Pose, env: Mapping[str, float], tol: float = 1e-9) -> bool:
    ra, rb = a.rotation, b.rotation
    xs = [(a.translation[i], b.translation[i]) for i in range(3)]
    xs += [(ra[i][k], rb[i][k]) for i in range(3) for k in range(3)]
    try:
        return all(abs(float(expr.evaluate(x, env)) - float(expr.evaluate(y, env))) <= tol
                   for x, y in xs)
    except (ZeroDivisionError, OverflowError, ValueError):
        return False


def _express_in_link(m: Value, c_f: Vec3, i_f: Mat3, pose: Pose) -> Inertia:
    """Inertia given in frame F (CoM in F, tensor about F's origin in F axes) to the link frame.

    I_c = I_F - m (|c|^2 1 - c c^T) about the CoM, rotated by R (link <- F), then
    moved to the link origin with the CoM c_L = R c_F + p.
    """
    r = pose.rotation
    ic_f = Inertia(m, c_f, i_f).tensor_about_com()
    ic_l = matmul(matmul(r, ic_f), transpose(r))
    rc = matvec(r, c_f)
    c_l: Vec3 = (rc[0] + pose.translation[0], rc[1] + pose.translation[1],
                 rc[2] + pose.translation[2])
    pa = parallel_axis(m, c_l)
    tensor = tuple(tuple(ic_l[i][j] + pa[i][j] for j in range(3)) for i in range(3))
    return Inertia(m, c_l, tensor)  # type: ignore[arg-type]

"""URDF import: a URDF file becomes a checked Robot, with located diagnostics.

How a URDF maps onto the KinDSL model (see also examples/README.md):
- links are numbered depth first from the root, siblings in the order of
  their joints' names: the order of urdfdom and so of Pinocchio's parser,
  so q, qd and tau are ordered as Pinocchio orders them;
- the root link is fixed to the world (as Pinocchio and ROS read URDF),
  unless its only joint is `floating` or `LoadOptions.floating_base` is set:
  then it is a floating base;
- a moving joint's frame has its axis on z (the KinDSL convention): its
  placement is the URDF origin composed with the smallest rotation that
  takes z onto the URDF axis, and the child link's KinDSL frame `fr_<link>`
  is that joint frame. Where this differs from the URDF link frame (any
  axis but +z), the URDF link frame is kept as the user frame `urdf_<link>`;
- a fixed joint merges its child into the parent (inertia added, rotated
  and shifted) and the child's URDF frame becomes a user frame named after
  the child link (so `tool0`, `imu_link`, ... stay reachable by name);
- mimic joints are independent joints with a warning (as Pinocchio's parser
  does by default), or couplings (`LoadOptions.mimic`, see Joint.mimic);
- names stay the URDF's (`LFoot/FSR`, `joint_0.0`) in the model and at every API
  (eval's JSON, kindsl.compile's JOINTS and frame names, info); generated code
  spells them as identifiers (kindsl.ir.names), `kindsl convert` as KinDSL ones;
  names with characters that generated code cannot quote (control characters,
  quotes, backslashes, `/*`, `*/`) are refused;
- a joint whose frame `fr_<joint>` would be a link's frame has no frame of its own
  (the link's wins, with a warning).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from kindsl.diagnostics import (
    Diagnostic,
    DiagnosticSink,
    KindslError,
    Severity,
    SourceLoc,
    and_more,
    did_you_mean,
)
from kindsl.io import rotations as rot
from kindsl.io.rotations import Mat
from kindsl.io.xml_tree import Element, parse_xml
from kindsl.ir.names import name_problem
from kindsl.model import (
    Frame,
    Inertia,
    Joint,
    JointKind,
    Limits,
    Link,
    Mimic,
    Pose,
    Robot,
    parallel_axis,
)
from kindsl.model.validate import (
    check_has_joint,
    check_inertia,
    check_magnitudes,
    check_mimic,
    check_moving_mass,
    inertia_quantities,
)
from kindsl.rounding import snap_matrix

if TYPE_CHECKING:
    from kindsl.loader import LoadOptions

MOVING = {"revolute": JointKind.REVOLUTE, "continuous": JointKind.REVOLUTE,
          "prismatic": JointKind.PRISMATIC}
KNOWN_TYPES = {*MOVING, "fixed", "floating", "planar"}
URDF_FRAME_PREFIX = "urdf_"


def urdf_link_frame(robot: Robot, urdf_link: str) -> str:
    """The name of the frame that is the URDF frame of `urdf_link` in an imported robot."""
    name = urdf_link
    if name in robot._index:
        shifted = URDF_FRAME_PREFIX + name
        return shifted if robot.has_frame(shifted) else f"fr_{name}"
    return name


def _tidy(x: float) -> float:
    """15 significant digits: drops the last-bit noise of the parallel-axis and frame
    products (0.0127095089, not 0.012709508900000001) for people reading the KinDSL."""
    return float(f"{float(x):.15g}") + 0.0  # + 0.0 turns -0.0 into 0.0


@dataclass
class _Tf:
    """A rigid transform (R, p): p_outer = R p_inner + p."""

    r: Mat = field(default_factory=lambda: np.eye(3))
    p: Mat = field(default_factory=lambda: np.zeros(3))

    def __mul__(self, o: _Tf) -> _Tf:
        return _Tf(snap_matrix(self.r @ o.r), self.r @ o.p + self.p)

    @property
    def is_identity(self) -> bool:
        return bool(np.array_equal(self.r, np.eye(3)) and not self.p.any())

    def pose(self) -> Pose:
        t = tuple(_tidy(x) for x in self.p)
        return Pose((t[0], t[1], t[2]), rot.to_xyz(self.r))


@dataclass
class _Body:
    """A KinDSL link under construction: URDF links merged into it, inertia so far."""

    name: str
    urdf: str
    mass: float = 0.0
    first_moment: Mat = field(default_factory=lambda: np.zeros(3))  # sum m c
    tensor: Mat = field(default_factory=lambda: np.zeros((3, 3)))  # about the origin
    has_inertial: bool = False
    frames: list[Frame] = field(default_factory=list)
    loc: SourceLoc | None = None

    def inertia(self) -> Inertia:
        com = self.first_moment / self.mass if self.mass > 0.0 else np.zeros(3)
        c = (_tidy(com[0]), _tidy(com[1]), _tidy(com[2]))
        t = tuple(tuple(_tidy(x) for x in row) for row in self.tensor)
        return Inertia(_tidy(self.mass), c, t)  # type: ignore[arg-type]


def load_urdf(path: Path, options: LoadOptions) -> tuple[Robot | None, list[Diagnostic]]:
    """Read a URDF file: the robot (None if there were errors) and every diagnostic."""
    file = str(path)
    try:
        root = parse_xml(path.read_bytes(), file)
    except KindslError as e:
        return None, e.diagnostics
    except OSError as e:
        return None, [Diagnostic(SourceLoc(file), Severity.ERROR, "file-unreadable", str(e))]
    return parse_urdf(root, file, options)


def parse_urdf(root: Element, file: str, options: LoadOptions, source: str = ""
               ) -> tuple[Robot | None, list[Diagnostic]]:
    """The robot of a parsed URDF document (None on errors) and every diagnostic;
    `source`, the robot's (default `file`), names the file a xacro one came from."""
    sink = DiagnosticSink(strict=options.strict)
    robot = _Importer(root, file, options, sink, source or file).run()
    if robot is not None:
        check_moving_mass(robot, sink)
    return (None if sink.has_errors else robot), sink.sorted()


class _Importer:
    def __init__(self, root: Element, file: str, options: LoadOptions,
                 sink: DiagnosticSink, source: str) -> None:
        self.root, self.file, self.opt, self.sink = root, file, options, sink
        self.source = source
        self.bodies: dict[str, _Body] = {}  # KinDSL link name -> body
        self.joints: list[Joint] = []
        self._reached: set[str] = set()  # URDF links visited from the root

    # -- entry ---------------------------------------------------------------
    def run(self) -> Robot | None:
        if self.root.tag != "robot":
            self.sink.error(self.root.loc, "urdf-root",
                            f"expected <robot> as the root element, found <{self.root.tag}>")
            return None
        bad = name_problem(self.root.get("name") or "")
        if bad is not None:
            self.sink.error(self.root.loc, "urdf-robot-name",
                            f"robot name {self.root.get('name')!r}: {bad}")
        links = self._unique(self.root.findall("link"), "link")
        if not links and not self.sink.has_errors:
            self.sink.error(self.root.loc, "urdf-no-link", "the robot has no <link>")
            return None
        joints = self._unique(self.root.findall("joint"), "joint")
        parent_of: dict[str, Element] = {}
        children: dict[str, list[Element]] = {name: [] for name in links}
        for jname, j in joints.items():
            jtype = j.get("type") or ""
            if jtype not in KNOWN_TYPES:
                self.sink.error(j.loc, "urdf-joint-type",
                                f"joint '{jname}' has unknown type '{jtype}'",
                                did_you_mean(jtype, KNOWN_TYPES))
                continue
            p, c = self._link_ref(j, "parent", links), self._link_ref(j, "child", links)
            if p is None or c is None:
                continue
            if c in parent_of:
                other = parent_of[c].get("name")
                self.sink.error(j.loc, "urdf-closed-loop",
                                f"link '{c}' is the child of joint '{other}' and of joint "
                                f"'{jname}': closed loops cannot be expressed in a tree")
                continue
            parent_of[c] = j
            children[p].append(j)
        if self.sink.has_errors:
            return None
        roots = [name for name in links if name not in parent_of]
        if not roots:
            self.sink.error(self.root.loc, "urdf-no-root",
                            "no root link: every link has a parent (the joints form a cycle)")
            return None
        if len(roots) > 1:
            for name in roots[1:]:
                self.sink.error(links[name].loc, "urdf-two-roots",
                                f"link '{name}' is not connected to the tree rooted at "
                                f"'{roots[0]}': a URDF must have one root link")
            return None
        for kids in children.values():
            kids.sort(key=lambda j: (j.get("name") or "").encode())  # urdfdom's std::map order
        base, floating = self._base(roots[0], links, children)
        if base is None:
            return None
        self._walk(base, links, children, floating)
        if not self.sink.has_errors:
            fixed = any(j.get("type") == "fixed" for j in joints.values())
            check_has_joint(len(self.joints), base, links[base].loc, self.sink,
                            floating=floating,
                            why=" that moves (fixed joints merge its links into one body)"
                            if fixed else "")
        unreached = [n for n in links if n not in self._reached]
        for n in unreached:  # only a cycle detached from the root gets here
            self.sink.error(links[n].loc, "urdf-closed-loop",
                            f"link '{n}' is on a cycle of joints, not reachable from the root")
        if self.sink.has_errors:
            return None
        self._apply_mimic(joints)
        self._note_friction(joints)
        self._check_masses(links, floating)
        if self.sink.has_errors:
            return None
        return self._build(floating)

    # -- structure -----------------------------------------------------------
    def _unique(self, elems: list[Element], what: str) -> dict[str, Element]:
        out: dict[str, Element] = {}
        for e in elems:
            name = e.get("name")
            if not name:
                self.sink.error(e.loc, f"urdf-{what}-name", f"<{what}> without a name")
            elif (bad := name_problem(name)) is not None:
                self.sink.error(e.loc, f"urdf-{what}-name", f"{what} name {name!r}: {bad}")
            elif name in out:
                self.sink.error(e.loc, f"urdf-duplicate-{what}",
                                f"{what} '{name}' is defined twice (first at line "
                                f"{out[name].loc.line})")
            else:
                out[name] = e
        return out

    def _link_ref(self, j: Element, role: str, links: dict[str, Element]) -> str | None:
        e = j.find(role)
        name = e.get("link") if e is not None else None
        where = e.loc if e is not None else j.loc
        if not name:
            self.sink.error(where, "urdf-joint-link",
                            f"joint '{j.get('name')}' has no <{role} link=...>")
            return None
        if name not in links:
            self.sink.error(where, "urdf-unknown-link",
                            f"joint '{j.get('name')}': unknown {role} link '{name}'",
                            did_you_mean(name, links))
            return None
        return name

    def _base(self, root: str, links: dict[str, Element], children: dict[str, list[Element]]
              ) -> tuple[str | None, bool]:
        kids = children[root]
        if any(j.get("type") == "floating" for j in kids):
            if len(kids) != 1:
                j = next(j for j in kids if j.get("type") == "floating")
                self.sink.error(j.loc, "urdf-floating-joint",
                                f"floating joint '{j.get('name')}' at a root link with other "
                                "children: only a root link with one floating joint is a "
                                "floating base")
                return None, False
            j = kids[0]
            if links[root].find("inertial") is not None:
                self.sink.warning(links[root].loc, "urdf-world-inertia",
                                  f"root link '{root}' is fixed in the world: its inertia "
                                  "does not act on the robot and is dropped")
            origin = self._origin(j)
            if not origin.is_identity:
                self.sink.warning(j.loc, "urdf-floating-origin",
                                  f"the origin of floating joint '{j.get('name')}' is dropped: "
                                  "the floating base's pose is that of its link's frame")
            self._reached = {root}
            child = j.find("child")
            assert child is not None
            return child.get("link"), True
        self._reached = set()
        return root, self.opt.floating_base

    def _walk(self, base: str, links: dict[str, Element],
              children: dict[str, list[Element]], floating: bool) -> None:
        body = _Body(base, base, loc=links[base].loc)
        self.bodies[base] = body
        self._reached.add(base)
        self._add_link(body, links[base], _Tf(), own=True)
        # depth first over joints, as Pinocchio's parser: (joint, parent's body, pose of
        # the parent's URDF frame in that body's frame)
        stack = [(j, body, _Tf()) for j in reversed(children[base])]
        while stack:
            j, body, a = stack.pop()
            child_el = j.find("child")
            assert child_el is not None
            child = child_el.get("link") or ""
            self._reached.add(child)
            jtype = j.get("type") or ""
            origin = a * self._origin(j)
            if jtype == "fixed":
                self._add_link(body, links[child], origin, own=False)
                stack.extend((k, body, origin) for k in reversed(children[child]))
                continue
            if jtype in ("floating", "planar"):
                where = "inside the tree" if jtype == "floating" else "(3 DoF)"
                self.sink.error(j.loc, f"urdf-{jtype}-joint",
                                f"{jtype} joint '{j.get('name')}' {where}: KinDSL joints have "
                                "one degree of freedom (a floating joint is allowed only as "
                                "the root link's single joint)")
                continue
            align = _Tf(rot.z_onto(self._axis(j)))
            cname = child
            cbody = _Body(cname, child, loc=links[child].loc)
            self.bodies[cname] = cbody
            inv = _Tf(align.r.T.copy())
            self._add_link(cbody, links[child], inv, own=True)
            jname = j.get("name") or ""
            self.joints.append(Joint(jname, MOVING[jtype], body.name, cname,
                                     (origin * align).pose(), self._limits(j, jtype), j.loc))
            stack.extend((k, cbody, inv) for k in reversed(children[child]))

    # -- elements ------------------------------------------------------------
    def _floats(self, e: Element, key: str, n: int, default: tuple[float, ...]
                ) -> tuple[float, ...]:
        text = e.get(key)
        if text is None:
            return default
        try:
            vals = tuple(float(x) for x in text.split())
        except ValueError:
            vals = ()
        if len(vals) != n or not all(math.isfinite(v) for v in vals):
            self.sink.error(e.loc, "urdf-number",
                            f"<{e.tag} {key}=\"{text}\">: expected {n} finite number(s)")
            return default
        return vals

    def _origin(self, e: Element) -> _Tf:
        o = e.find("origin")
        if o is None:
            return _Tf()
        xyz = self._floats(o, "xyz", 3, (0.0, 0.0, 0.0))
        rpy = self._floats(o, "rpy", 3, (0.0, 0.0, 0.0))
        owner = f"{e.tag} '{e.get('name')}'" if e.get("name") else f"this <{e.tag}>"
        if not check_magnitudes(self.sink, o.loc, f"the origin of {owner}", [("xyz", xyz, "m")]):
            xyz = (0.0, 0.0, 0.0)
        return _Tf(rot.from_rpy(*rpy), np.array(xyz, dtype=float))

    def _axis(self, j: Element) -> Mat:
        e = j.find("axis")
        if e is None:
            return np.array([1.0, 0.0, 0.0])  # the URDF default
        a = np.array(self._floats(e, "xyz", 3, (1.0, 0.0, 0.0)), dtype=float)
        big = float(np.abs(a).max())
        if big == 0.0:
            self.sink.error(e.loc, "urdf-axis", f"joint '{j.get('name')}' has a zero axis")
            return np.array([0.0, 0.0, 1.0])
        if 1e-150 < big < 1e150:  # |a|^2 neither overflows nor underflows
            length = float(np.linalg.norm(a))
            unit = a if length == 1.0 else a / length
        else:  # scaled first: |a|^2 of 1e300 overflowed (the axis became z), of 1e-300
            # underflowed (a "zero axis")
            n = float(np.linalg.norm(a / big))
            length, unit = big * n, a / big / n  # the length may overflow: only shown
        if abs(length - 1.0) > 1e-6:
            shown = f"{length:g}" if math.isfinite(length) else f"over {big:g}"
            self.sink.warning(e.loc, "urdf-axis-norm",
                              f"joint '{j.get('name')}': axis of length {shown} normalised")
        return unit

    def _limits(self, j: Element, jtype: str) -> Limits | None:
        e = j.find("limit")
        if e is None:
            if jtype != "continuous":
                self.sink.warning(j.loc, "urdf-no-limit",
                                  f"{jtype} joint '{j.get('name')}' has no <limit>")
            return None

        def get(key: str) -> float | None:
            if e.get(key) is None:
                return None
            return self._floats(e, key, 1, (0.0,))[0]

        lower, upper = (None, None) if jtype == "continuous" else (get("lower"), get("upper"))
        return Limits(lower, upper, get("velocity"), get("effort"))

    def _add_link(self, body: _Body, link: Element, a: _Tf, own: bool) -> None:
        """Merge a URDF link (its URDF frame at pose `a` in the body) into `body`."""
        name = link.get("name") or ""
        if own:
            if not a.is_identity:
                self._frame(body, URDF_FRAME_PREFIX + name, a, link.loc)
        else:
            self._frame(body, name, a, link.loc)
        inertial = link.find("inertial")
        if inertial is None:
            return
        body.has_inertial = True
        m, ic = self._inertial(inertial, name)
        if m == 0.0 and not ic.any():
            return
        tf = a * self._origin(inertial)
        c = tf.p
        ic_k = tf.r @ ic @ tf.r.T
        with np.errstate(over="ignore", invalid="ignore"):  # check_magnitudes reports it
            tensor = body.tensor + ic_k + np.array(parallel_axis(m, tuple(c)))
            first_moment = body.first_moment + m * c
        mass = body.mass + m
        com = first_moment / mass if mass > 0.0 else np.zeros(3)
        if check_magnitudes(self.sink, inertial.loc, f"the inertia of '{name}'",
                            inertia_quantities(mass, com, tensor)):
            body.mass, body.first_moment, body.tensor = mass, first_moment, tensor

    def _frame(self, body: _Body, name: str, a: _Tf, loc: SourceLoc) -> None:
        body.frames.append(Frame(name, body.name, a.pose(), "user", loc))

    def _inertial(self, e: Element, link: str) -> tuple[float, Mat]:
        mass_el = e.find("mass")
        m = self._floats(mass_el, "value", 1, (0.0,))[0] if mass_el is not None else 0.0
        if mass_el is None:
            self.sink.warning(e.loc, "urdf-no-mass", f"link '{link}': <inertial> without <mass>")
        ie = e.find("inertia")
        ic = np.zeros((3, 3))
        if ie is not None:
            v = {k: self._floats(ie, k, 1, (0.0,))[0]
                 for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
            ic = np.array([[v["ixx"], v["ixy"], v["ixz"]],
                           [v["ixy"], v["iyy"], v["iyz"]],
                           [v["ixz"], v["iyz"], v["izz"]]])
        if not self._check_physical(m, ic, ie.loc if ie is not None else e.loc, link,
                                    mass_el.loc if mass_el is not None else None):
            return 0.0, np.zeros((3, 3))  # reported; kept out of the sums
        return m, ic

    def _check_physical(self, m: float, ic: Mat, loc: SourceLoc, link: str,
                        mass_loc: SourceLoc | None) -> bool:
        """The checks of KinDSL input (kindsl.model.validate), on the URDF's numbers (a
        negative mass located at its <mass>); False when they found an error."""
        t = tuple(tuple(float(x) for x in row) for row in ic)
        before = len(self.sink.items)
        check_inertia(Inertia(m, (0.0, 0.0, 0.0), t), link, loc, self.sink,  # type: ignore[arg-type]
                      allow_nonphysical=self.opt.allow_nonphysical, given_about="com",
                      mass_loc=mass_loc)
        return not any(d.is_error for d in self.sink.items[before:])

    # -- mimic ---------------------------------------------------------------
    def _apply_mimic(self, urdf_joints: dict[str, Element]) -> None:
        by_urdf = {}
        for j in self.joints:
            assert j.loc is not None
            by_urdf[j.loc] = j
        moving = {name: by_urdf[e.loc] for name, e in urdf_joints.items() if e.loc in by_urdf}
        coupled: dict[str, tuple[str, float, float]] = {}
        independent: list[tuple[str, str, Element]] = []  # (joint, target, <mimic>)
        on_fixed: list[tuple[str, Element]] = []
        for name, e in urdf_joints.items():
            mim = e.find("mimic")
            if mim is None:
                continue
            if name not in moving:
                if e.get("type") == "fixed":
                    on_fixed.append((name, mim))
                continue
            target = mim.get("joint") or ""
            if target not in moving:
                self.sink.warning(mim.loc, "urdf-mimic-target",
                                  f"joint '{name}' mimics '{target}', which is not a moving "
                                  "joint: imported as an independent joint",
                                  did_you_mean(target, moving))
                continue
            if not self.opt.mimic:
                independent.append((name, target, mim))
                continue
            mult = self._floats(mim, "multiplier", 1, (1.0,))[0]
            off = self._floats(mim, "offset", 1, (0.0,))[0]
            coupled[name] = (target, mult, off)
        self._warn_uncoupled(on_fixed, independent)
        # resolve chains (a mimics b mimics c) onto independent joints
        resolved: dict[str, Mimic] = {}
        for name in coupled:
            target, mult, off = coupled[name]
            seen = {name}
            while target in coupled:
                if target in seen:
                    self.sink.error(urdf_joints[name].loc, "urdf-mimic-cycle",
                                    f"mimic joints form a cycle through '{name}'")
                    break
                seen.add(target)
                t2, m2, o2 = coupled[target]
                target, mult, off = t2, mult * m2, mult * o2 + off
            mimic = Mimic(moving[target].name, mult, off)
            mim = urdf_joints[name].find("mimic")
            assert mim is not None
            if check_mimic(mimic, name, mim.loc, self.sink):  # a chain multiplies them
                resolved[moving[name].name] = mimic
        if resolved:
            self.joints = [Joint(j.name, j.kind, j.parent, j.child, j.placement, j.limits,
                                 j.loc, resolved.get(j.name)) for j in self.joints]

    def _warn_uncoupled(self, on_fixed: list[tuple[str, Element]],
                        independent: list[tuple[str, str, Element]]) -> None:
        """One warning for the mimics on fixed joints, one for those left independent."""
        if on_fixed:
            name, mim = on_fixed[0]
            more = and_more([n for n, _ in on_fixed[1:]], "fixed joints")
            self.sink.warning(mim.loc, "urdf-mimic-fixed",
                              f"mimic on fixed joint '{name}'{more} has no effect: ignored")
        if independent:
            name, target, mim = independent[0]
            more = and_more([n for n, _, _ in independent[1:]], "mimic joints")
            them = "independent joints" if more else "an independent joint"
            self.sink.warning(mim.loc, "urdf-mimic-independent",
                              f"joint '{name}' mimics '{target}'{more}: imported as {them}, "
                              "as Pinocchio's parser does",
                              f"--mimic couples {'them' if more else 'it'} "
                              "(q = multiplier * q_target + offset)")

    def _note_friction(self, urdf_joints: dict[str, Element]) -> None:
        """Joint damping and friction are not rigid-body dynamics: say once that they go."""
        lossy = []
        for name, e in urdf_joints.items():
            d = e.find("dynamics")
            if d is None or e.get("type") == "fixed":
                continue
            values = [self._floats(d, k, 1, (0.0,))[0] for k in ("damping", "friction")]
            if any(values):
                lossy.append((name, d))
        if lossy:
            name, d = lossy[0]
            more = and_more([n for n, _ in lossy[1:]])
            self.sink.warning(d.loc, "urdf-joint-friction",
                              f"joint '{name}'{more}: <dynamics> damping and friction are "
                              "ignored: the model holds rigid-body dynamics only, as "
                              "Pinocchio's algorithms")

    # -- mass checks -----------------------------------------------------------
    def _check_masses(self, links: dict[str, Element], floating: bool) -> None:
        parent = {j.child: j for j in self.joints}
        for name, body in self.bodies.items():
            if name in parent and not body.has_inertial:
                self.sink.warning(links[body.urdf].loc, "urdf-no-inertial",
                                  f"moving link '{body.urdf}' has no <inertial>: taken as "
                                  "massless")
        # joints that move no mass: check_moving_mass, on the built robot
        if floating:
            base = next(iter(self.bodies.values()))
            if sum(b.mass for b in self.bodies.values()) == 0.0:
                self.sink.error(base.loc or SourceLoc(self.file), "urdf-massless-robot",
                                "a floating-base robot without mass has no dynamics")

    # -- result ----------------------------------------------------------------
    def _build(self, floating: bool) -> Robot | None:
        names = set(self.bodies) | {f"fr_{n}" for n in self.bodies}
        for j in self.joints:
            if f"fr_{j.name}" in names and j.loc is not None:
                self.sink.warning(j.loc, "urdf-frame-clash",
                                  f"joint '{j.name}' has the name of a link: its frame "
                                  f"'fr_{j.name}' is the link's")
        names |= {f"fr_{j.name}" for j in self.joints}
        bodies = list(self.bodies.values())
        for b in bodies:
            kept = []
            for f in b.frames:
                if f.name in names:
                    assert f.loc is not None
                    self.sink.warning(f.loc, "urdf-frame-clash",
                                      f"frame '{f.name}' clashes with another name: dropped")
                    continue
                names.add(f.name)
                kept.append(f)
            b.frames = kept
        parent_joint = {j.child: j.name for j in self.joints}
        lks = [Link(b.name, i, b.inertia(), parent_joint.get(b.name), tuple(b.frames), b.loc)
               for i, b in enumerate(bodies)]
        name = self.root.get("name") or Path(self.source).stem
        return Robot.build(name, lks[0], lks[1:], self.joints, floating=floating,
                           source=self.source)

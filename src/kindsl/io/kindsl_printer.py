"""Canonical KinDSL text of any Robot (from a .kindsl, a URDF, or built in code).

One block per link in tree order (base first, then by id), then the joints in
the same order. Numbers are printed so that reading the text back gives the
very same floats (shortest repr; exact multiples of PI as `PI/2.0` and the
like); runtime parameters as `name[default]` at their first use and `name`
after. Names that KinDSL cannot spell (URDF allows any) are made identifiers,
with a comment that lists the renames.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator

from kindsl.model import expr
from kindsl.model.expr import Expr, Value
from kindsl.model.robot import Frame, Inertia, Joint, JointKind, Link, Pose, Robot, Vec3

_ID = re.compile(r"[^\d\W]\w*")
# Words the grammar reads as something else where a parameter name would stand.
_RESERVED = re.compile(r"(?i)pi|sin|cos")
INDENT = "    "


def _pi_multiples() -> dict[float, str]:
    """Exact floats of simple multiples of PI, each with the text that reads back as it."""
    out: dict[float, str] = {}
    for n in (1, 2, 3, 4, 6, 8, 12):
        for k in range(1, 2 * n + 1):
            if math.gcd(k, n) != 1:
                continue
            text = ("" if k == 1 else f"{k:.1f} * ") + "PI" + ("" if n == 1 else f"/{n:.1f}")
            value = math.pi if k == 1 else k * math.pi
            value = value if n == 1 else value / n
            out.setdefault(value, text)
            out.setdefault(-value, "-" + text)
    return out


_PI_TEXT = _pi_multiples()


def format_float(x: float) -> str:
    """Shortest text that reads back as exactly x."""
    x = float(x)
    if x in _PI_TEXT and x != 0.0:
        return _PI_TEXT[x]
    if x == int(x) and abs(x) < 1e16:
        return f"{x:.1f}"
    return repr(x)


def _product(entry: Value) -> Value:
    """KinDSL's product of inertia from a tensor entry; a zero prints as 0.0, not -0.0."""
    p = expr.neg(entry)
    return 0.0 if not isinstance(p, Expr) and p == 0.0 else p


class KindslPrinter:
    """Prints one Robot; a printer keeps track of parameters already declared."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self._declared: set[str] = set()
        self._defaults = robot.param_defaults()
        self.renames: dict[str, str] = {}
        self._names: dict[tuple[str, str], str] = {}
        self._taken: set[tuple[str, str]] = set()

    # -- names ---------------------------------------------------------------
    def name(self, kind: str, name: str) -> str:
        """An identifier for a link, joint, frame or parameter, stable and unique per kind."""
        key = (kind, name)
        if key in self._names:
            return self._names[key]
        out = name
        if not _ID.fullmatch(out) or (kind == "param" and _RESERVED.fullmatch(out)):
            out = re.sub(r"\W", "_", out) or "_"
            if out[0].isdigit():
                out = "_" + out
            if kind == "param" and _RESERVED.fullmatch(out):
                out += "_"
        base, i = out, 2
        while self._clash(kind, out):
            out, i = f"{base}_{i}", i + 1
        if out != name:
            self.renames[f"{kind} '{name}'"] = out
        self._taken.add((kind, out))
        if kind == "link":  # link and user frames share one namespace
            self._taken.add(("frame", f"fr_{out}"))
            self._taken.add(("link frame", f"fr_{out}"))
        self._names[key] = out
        return out

    def _clash(self, kind: str, out: str) -> bool:
        """Whether a name is taken; a joint's frame fr_<joint> must not be a link's (a
        URDF's joint and link may share a name, KinDSL's may not; a user frame may hide a
        joint's)."""
        return (kind, out) in self._taken or (kind == "joint"
                                               and ("link frame", f"fr_{out}") in self._taken)

    # -- values --------------------------------------------------------------
    def value(self, v: Value) -> str:
        return self._expr(v, 0)

    def _expr(self, v: Value, prec: int) -> str:
        """Text of v; `prec` is the binding of the context (0 sum, 1 product, 2 factor)."""
        if not isinstance(v, Expr):
            text = format_float(v)
            # A signed number or a PI multiple is a factor of its own only at sum level.
            needs = prec >= 2 and (text.startswith("-") or " " in text or "/" in text)
            return f"({text})" if needs else text
        if v.op == "param":
            name = self.name("param", v.name)
            if v.name in self._declared:
                return name
            self._declared.add(v.name)
            return f"{name}[{format_float(self._defaults.get(v.name, 0.0))}]"
        if v.op == "neg":
            inner = self._expr(v.args[0], 3)
            return f"-{inner}" if prec < 3 else f"(-{inner})"
        if v.op in ("sin", "cos"):
            return f"{v.op}({self._expr(v.args[0], 0)})"
        first, rest = v.args[0], v.args[1:]
        if v.op == "+":
            text = self._expr(first, 0) + "".join(
                f" - {self._expr(b.args[0], 1)}" if isinstance(b, Expr) and b.op == "neg"
                else f" + {self._expr(b, 1)}" for b in rest)
            return f"({text})" if prec >= 1 else text
        if v.op in ("*", "/"):
            text = self._expr(first, 1) + "".join(f" {v.op} {self._expr(b, 2)}" for b in rest)
            return f"({text})" if prec >= 2 else text
        raise ValueError(f"unknown expression op {v.op!r}")

    def vec(self, v: Vec3) -> str:
        return "(" + ", ".join(self.value(x) for x in v) + ")"

    # -- blocks --------------------------------------------------------------
    def text(self) -> str:
        r = self.robot
        for lk in r.links:  # links, then user frames, claim their names before joints
            self.name("link", lk.name)
        for f in (f for lk in r.links for f in lk.frames):
            self.name("frame", f.name)
        body: list[str] = []
        for lk in r.links:
            body += ["", *self._link(lk)]
        for j in r.joints:
            body += ["", *self._joint(j)]
        head = [f"Robot {self.name('robot', r.name)} {{"]
        if self.renames:
            head.append("// names changed to KinDSL identifiers:")
            head += [f"//   {old} -> {new}" for old, new in sorted(self.renames.items())]
        return "\n".join([*head, *body, "", "}", ""])

    def _link(self, lk: Link) -> Iterator[str]:
        r = self.robot
        if lk.name == r.base.name:
            floating = " floating" if r.floating else ""
            yield f"RobotBase {self.name('link', lk.name)}{floating} {{"
        else:
            yield f"link {self.name('link', lk.name)} {{"
            yield f"{INDENT}id = {lk.id}"
        yield from (INDENT + x for x in self._inertia(lk.inertia))
        kids = r.child_joints(lk.name)
        yield f"{INDENT}children {{" + ("" if kids else "}")
        for j in kids:
            yield f"{INDENT * 2}{self.name('link', j.child)} via {self.name('joint', j.name)}"
        if kids:
            yield f"{INDENT}}}"
        if lk.frames:
            yield f"{INDENT}frames {{"
            for f in lk.frames:
                yield from (INDENT * 2 + x for x in self._frame(f))
            yield f"{INDENT}}}"
        yield "}"

    def _inertia(self, inertia: Inertia) -> Iterator[str]:
        t = inertia.tensor
        # KinDSL's products of inertia are sums of m x y: minus the tensor's entries.
        moments = (("Ix", t[0][0]), ("Iy", t[1][1]), ("Iz", t[2][2]),
                   ("Ixy", _product(t[0][1])), ("Ixz", _product(t[0][2])),
                   ("Iyz", _product(t[1][2])))
        yield "inertia_properties {"
        yield f"{INDENT}mass = {self.value(inertia.mass)}"
        yield f"{INDENT}CoM = {self.vec(inertia.com)}"
        for key, v in moments:
            yield f"{INDENT}{key} = {self.value(v)}"
        yield "}"

    def _pose(self, pose: Pose) -> Iterator[str]:
        yield f"translation = {self.vec(pose.translation)}"
        yield f"rotation = {self.vec(pose.angles)}"

    def _frame(self, f: Frame) -> Iterator[str]:
        yield f"{self.name('frame', f.name)} {{"
        yield from (INDENT + x for x in self._pose(f.pose))
        yield "}"

    def _joint(self, j: Joint) -> Iterator[str]:
        kw = "r_joint" if j.kind is JointKind.REVOLUTE else "p_joint"
        yield f"{kw} {self.name('joint', j.name)} {{"
        yield f"{INDENT}ref_frame {{"
        yield from (INDENT * 2 + x for x in self._pose(j.placement))
        yield f"{INDENT}}}"
        if j.limits is not None:
            items = [(k, getattr(j.limits, k)) for k in ("lower", "upper", "velocity", "effort")]
            inner = " ".join(f"{k} = {self.value(v)}" for k, v in items if v is not None)
            yield f"{INDENT}limits {{ {inner} }}" if inner else f"{INDENT}limits {{ }}"
        mimic = j.mimic
        if mimic is not None:
            yield (f"{INDENT}mimic {{ joint = {self.name('joint', mimic.joint)} "
                   f"multiplier = {format_float(mimic.multiplier)} "
                   f"offset = {format_float(mimic.offset)} }}")
        yield "}"


def to_kindsl(robot: Robot) -> str:
    """The canonical KinDSL text of a robot."""
    return KindslPrinter(robot).text()

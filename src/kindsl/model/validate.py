"""Semantic and physical checks of a robot description, for any front end.

Each check reports located diagnostics into a DiagnosticSink and returns
nothing: the front end decides where each thing is in its file. Physical
checks evaluate parameters at their defaults.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from kindsl.diagnostics import Diagnostic, DiagnosticSink, Severity, SourceLoc, and_more
from kindsl.model import expr
from kindsl.model.robot import Inertia, Joint, JointKind, Limits, Mat3, Mimic, Pose, Robot

# Rounding allowance of the physical checks, relative to the body's largest
# moment: files give moments to about 6 significant digits.
PHYSICAL_RTOL = 1e-6
PHYSICAL_ATOL = 1e-12
# The largest magnitude of a physical quantity in SI units (kg, m, kg m, kg m^2): far
# above any robot, and low enough that the checks' and the dynamics' products of a few
# such numbers (m |c|^2, m |p|^2 qd^2, ...) stay finite in double precision.
LARGEST_PHYSICAL = 1e100


@dataclass(frozen=True)
class Edge:
    """`child` hangs from `parent` through `joint`; `loc` is where the file says so."""

    parent: str
    child: str
    joint: str
    loc: SourceLoc


def report_physical(sink: DiagnosticSink, loc: SourceLoc, code: str, message: str,
                    hint: str = "", *, allow_nonphysical: bool = False) -> None:
    """A physical-consistency error, or a warning that even --strict keeps when
    the user asked for non-physical models explicitly."""
    if allow_nonphysical:
        sink.items.append(Diagnostic(loc, Severity.WARNING, code,
                                     message + " (allowed by --allow-nonphysical)", hint))
    else:
        sink.add(Diagnostic(loc, Severity.ERROR, code, message, hint,
                            lifted_by="allow_nonphysical=True"))


# -- tree ------------------------------------------------------------------------
def check_tree(base: str, links: Mapping[str, SourceLoc], edges: Sequence[Edge],
               sink: DiagnosticSink,
               joints: Mapping[str, SourceLoc] | None = None) -> dict[str, Edge]:
    """Check that the edges make a tree rooted at `base` that holds every link.

    Reports: a joint used twice, the base as a child, a link that is the child
    of two links, loops, links not reachable from the base, and (a warning)
    joints that no edge uses. Returns the parent edge of every reachable link.
    """
    parent: dict[str, Edge] = {}
    used: dict[str, Edge] = {}
    for e in edges:
        if e.joint in used:
            sink.error(e.loc, "joint-reused",
                       f"joint '{e.joint}' already connects '{used[e.joint].parent}' to "
                       f"'{used[e.joint].child}' (at {used[e.joint].loc}); a joint moves "
                       "one link")
            continue
        used[e.joint] = e
        if e.child == base:
            sink.error(e.loc, "base-is-child",
                       f"'{base}' is the robot base: it cannot be a child of '{e.parent}'")
            continue
        if e.child in parent:
            first = parent[e.child]
            sink.error(e.loc, "two-parents",
                       f"link '{e.child}' is already a child of '{first.parent}' (at "
                       f"{first.loc}); a link has one parent in a tree")
            continue
        parent[e.child] = e

    reachable = {base}
    children: dict[str, list[str]] = {}
    for e in parent.values():
        children.setdefault(e.parent, []).append(e.child)
    stack = [base]
    while stack:
        for c in children.get(stack.pop(), []):
            if c not in reachable:
                reachable.add(c)
                stack.append(c)

    in_loop: set[str] = set()
    for name in links:
        if name in reachable or name in in_loop:
            continue
        path, cur = [name], name
        while cur in parent and parent[cur].parent not in reachable:
            cur = parent[cur].parent
            if cur in in_loop:
                break
            if cur in path:
                cycle = path[path.index(cur):]
                in_loop.update(cycle)
                shown = " -> ".join(reversed([*cycle, cycle[0]]))
                head = min(cycle, key=lambda n: (links[n].line, links[n].col))
                sink.error(links[head], "loop",
                           f"links {shown} form a loop: a kinematic tree has none")
                break
            path.append(cur)
    # Report the root of each unreachable subtree once, not every link below it.
    for name, loc in links.items():
        if name in reachable or name in in_loop:
            continue
        if name in parent and parent[name].parent not in in_loop:
            continue
        below = _count_below(name, children, reachable | in_loop)
        more = f" (nor the {below} link{'s' if below > 1 else ''} below it)" if below else ""
        why = (f"its parent '{parent[name].parent}' is in a loop" if name in parent
               else "no link lists it among its children")
        sink.error(loc, "unreachable",
                   f"link '{name}' is not reachable from the base '{base}'{more}: {why}")

    for name, loc in (joints or {}).items():
        if name not in used:
            sink.warning(loc, "joint-unused",
                         f"joint '{name}' is declared but no link uses it (ignored)")
    return {c: e for c, e in parent.items() if c in reachable}


def check_has_joint(n_joints: int, base: str, loc: SourceLoc, sink: DiagnosticSink, *,
                    floating: bool = False, why: str = "") -> None:
    """Refuse a model without joints: its dynamics would be arrays of size 0, which
    neither C nor the reference's matrices hold (a floating base alone included)."""
    if n_joints == 0:
        alone = " (a floating base alone is one rigid body)" if floating else ""
        sink.error(loc, "no-joint",
                   f"the robot has no joint{why}{alone}: a model needs at least one revolute "
                   f"or prismatic joint moving a link from the base '{base}'")


def _count_below(link: str, children: Mapping[str, list[str]], skip: set[str]) -> int:
    seen, stack = {link}, [link]
    while stack:
        for c in children.get(stack.pop(), []):
            if c not in seen and c not in skip:
                seen.add(c)
                stack.append(c)
    return len(seen) - 1


def check_unique(names: Iterable[tuple[str, SourceLoc]], what: str,
                 sink: DiagnosticSink) -> dict[str, SourceLoc]:
    """Report every repeated name; returns the first location of each name."""
    first: dict[str, SourceLoc] = {}
    for name, loc in names:
        if name in first:
            sink.error(loc, "duplicate-name",
                       f"duplicate {what} name '{name}' (first declared at {first[name]})")
        else:
            first[name] = loc
    return first


# -- physics -----------------------------------------------------------------------
def _num(v: expr.Value, env: Mapping[str, float]) -> float:
    return float(expr.evaluate(v, env))


def _matrix(m: Mat3, env: Mapping[str, float]) -> np.ndarray:
    return np.array([[_num(x, env) for x in row] for row in m], dtype=float)


def check_magnitudes(sink: DiagnosticSink, loc: SourceLoc, what: str,
                     quantities: Iterable[tuple[str, object, str]]) -> bool:
    """Error `too-large` for the first quantity (label, number or array, unit) that is
    not finite or above LARGEST_PHYSICAL in magnitude; True when all are within."""
    for label, value, unit in quantities:
        with np.errstate(over="ignore", invalid="ignore"):
            biggest = float(np.max(np.abs(np.asarray(value, dtype=float))))
        if not biggest <= LARGEST_PHYSICAL:  # also NaN, from inf - inf
            size = f"{biggest:.3g} {unit}".rstrip() if math.isfinite(biggest) else "an overflow"
            sink.error(loc, "too-large",
                       f"{what} is too large to be physical: {label} reaches {size} "
                       f"(at most {LARGEST_PHYSICAL:g} in SI units)")
            return False
    return True


def check_translation(pose: Pose, what: str, loc: SourceLoc, sink: DiagnosticSink,
                      env: Mapping[str, float] | None = None) -> bool:
    """check_magnitudes on a pose's translation, evaluated with `env`."""
    try:
        t = [_num(x, env or {}) for x in pose.translation]
    except (ZeroDivisionError, OverflowError, ValueError, KeyError):
        return True  # the value's own check reports it
    return check_magnitudes(sink, loc, what, [("the translation", t, "m")])


def check_mimic(mimic: Mimic, joint: str, loc: SourceLoc, sink: DiagnosticSink) -> bool:
    """check_magnitudes on a mimic's multiplier and offset (M is G^T M G, G holding
    the multipliers)."""
    return check_magnitudes(sink, loc, f"the mimic of joint '{joint}'",
                            [("the multiplier", mimic.multiplier, ""),
                             ("the offset", mimic.offset, "m or rad")])


def inertia_quantities(m: float, c: np.ndarray, tensor: np.ndarray, about: str = "link origin"
                       ) -> list[tuple[str, object, str]]:
    """What check_magnitudes bounds in one body's inertia (its products computed here):
    `tensor` is about `about`."""
    with np.errstate(over="ignore", invalid="ignore"):
        return [("the mass", m, "kg"), ("the CoM", c, "m"),
                (f"a moment about the {about}", tensor, "kg m^2"),
                ("m |c|^2", m * float(c @ c), "kg m^2")]


def physically_valid_about_com(tensor: np.ndarray, tol: float) -> bool:
    """Positive semi-definite with principal moments that satisfy the triangle inequality."""
    eig = np.linalg.eigvalsh((tensor + tensor.T) / 2)
    return bool(eig[0] >= -tol and eig[0] + eig[1] >= eig[2] - tol)


def check_inertia(inertia: Inertia, name: str, loc: SourceLoc, sink: DiagnosticSink, *,
                  allow_nonphysical: bool = False, given_about: str = "origin",
                  env: Mapping[str, float] | None = None, rounding: float = 0.0,
                  mass_loc: SourceLoc | None = None) -> None:
    """Physical consistency of one body's inertia.

    Errors: a non-finite value, negative mass, a value or product too large to be
    physical (check_magnitudes), a tensor about the CoM that is not positive
    semi-definite. Warning: principal moments about the CoM that
    violate the triangle inequality by more than rounding. `given_about` says
    what the source gave ("origin": KinDSL, moments about the link origin;
    "com": URDF), to explain an impossible tensor in the source's terms.
    `rounding` (kg m^2) widens the tolerance by what the source's number of
    decimals can explain. `mass_loc`, where given, locates a negative mass.
    """
    env = env or {}
    try:
        m = _num(inertia.mass, env)
        c = np.array([_num(x, env) for x in inertia.com])
        io = _matrix(inertia.tensor, env)
    except (ZeroDivisionError, OverflowError, ValueError, KeyError):
        sink.error(loc, "bad-value", f"the inertia of '{name}' cannot be evaluated")
        return
    if not (math.isfinite(m) and np.isfinite(c).all() and np.isfinite(io).all()):
        sink.error(loc, "not-finite", f"the inertia of '{name}' has a value that is not finite")
        return
    if m < 0:
        report_physical(sink, mass_loc or loc, "negative-mass",
                        f"the mass of '{name}' is negative ({m!r})",
                        allow_nonphysical=allow_nonphysical)
        return
    about = "link origin" if given_about == "origin" else "CoM"
    if not check_magnitudes(sink, loc, f"the inertia of '{name}'",
                            inertia_quantities(m, c, io, about)):
        return
    # bounded now, so the shift to the CoM cannot overflow (nor eigvalsh fail)
    ic = _matrix(inertia.tensor_about_com(), env)
    scale = max(float(np.abs(io).max()), float(np.abs(ic).max()), m * float(c @ c))
    tol = PHYSICAL_RTOL * scale + PHYSICAL_ATOL + rounding
    eig = np.linalg.eigvalsh((ic + ic.T) / 2)
    if eig[0] < -tol:
        report_physical(sink, loc, "inertia-not-psd", _not_psd_message(name, m, c, io, eig[0],
                                                                       given_about),
                        _not_psd_hint(io, tol, given_about),
                        allow_nonphysical=allow_nonphysical)
        return
    a, b, cc = (float(x) for x in eig)
    if a + b < cc - tol:
        sink.warning(loc, "inertia-triangle",
                     f"the principal moments of '{name}' about its CoM ({a:.6g}, {b:.6g}, "
                     f"{cc:.6g}) violate the triangle inequality: {a:.6g} + {b:.6g} < {cc:.6g}",
                     "no rigid body has these moments; check the numbers")


def _not_psd_message(name: str, m: float, c: np.ndarray, io: np.ndarray, lowest: float,
                     given_about: str) -> str:
    if given_about != "origin":
        return (f"the inertia tensor of '{name}' about its CoM is not positive semi-definite "
                f"(principal moment {lowest:.4g} kg m^2): no body has it")
    # Evidence in the file's own numbers: a diagonal moment below its parallel-axis term.
    axes = ("x", "y", "z")
    evidence = ""
    for i in range(3):
        others = [j for j in range(3) if j != i]
        pa = m * sum(float(c[j]) ** 2 for j in others)
        if io[i, i] < pa:
            terms = " + ".join(f"{axes[j]}^2" for j in others)
            evidence = (f": I{axes[i]} = {io[i, i]:.6g} < m ({terms}) = {pa:.4g}, the part "
                        "that the CoM offset alone contributes")
            break
    return (f"the moments of inertia of '{name}' are impossible about the link origin"
            f"{evidence} (about the CoM they leave a principal moment of {lowest:.4g} kg m^2)")


def _not_psd_hint(io: np.ndarray, tol: float, given_about: str) -> str:
    if given_about == "origin" and physically_valid_about_com(io, tol):
        return ("they look like moments about the CoM (about the CoM they would be "
                "physically valid); KinDSL wants Ix..Iyz about the link origin, or give "
                "them in a frame at the CoM with `ref_frame = ...`")
    return ""


def check_limits(limits: Limits, joint: str, loc: SourceLoc, sink: DiagnosticSink,
                 env: Mapping[str, float] | None = None) -> None:
    """lower <= upper; velocity and effort not negative."""
    env = env or {}
    vals = {k: None if v is None else _num(v, env)
            for k, v in (("lower", limits.lower), ("upper", limits.upper),
                         ("velocity", limits.velocity), ("effort", limits.effort))}
    lo, up = vals["lower"], vals["upper"]
    if lo is not None and up is not None and lo > up:
        sink.error(loc, "limits-order",
                   f"joint '{joint}': lower limit {lo!r} is above upper limit {up!r}")
    for key in ("velocity", "effort"):
        v = vals[key]
        if v is not None and v < 0:
            sink.error(loc, "limits-negative", f"joint '{joint}': {key} limit {v!r} is negative")


# -- runtime parameters and the whole tree ---------------------------------------------
def check_param_values(robot: Robot, params: Mapping[str, float], sink: DiagnosticSink, *,
                       allow_nonphysical: bool = False) -> None:
    """Values given for runtime parameters (`--param`, a Python call) get the checks that
    the file's own values got: finite, then every inertia and limit that uses one of them,
    evaluated with them. Names must be the model's (see prepare.resolve_params)."""
    declared = {p.name: p for p in robot.params}
    bad = False
    for name, value in params.items():
        if name in declared and not math.isfinite(value):
            loc = declared[name].loc or SourceLoc(robot.source)
            sink.error(loc, "not-finite", f"parameter '{name}' is given as {value!r}: "
                       "expected a finite number")
            bad = True
    if bad or not params:
        return
    env = {**robot.param_defaults(), **params}
    given = set(params)
    with_what = ", ".join(f"{k} = {params[k]!r}" for k in params)
    with_what = ("parameters " if len(params) > 1 else "parameter ") + with_what
    inner = DiagnosticSink()
    for lk in robot.links:
        inertia = lk.inertia
        if expr.free_params(inertia.mass, inertia.com, inertia.tensor) & given:
            loc = lk.inertia_loc or lk.loc or SourceLoc(robot.source)
            check_inertia(inertia, lk.name, loc, inner, allow_nonphysical=allow_nonphysical,
                          env=env)
    for j in robot.joints:
        lim = j.limits
        if lim is not None and expr.free_params(lim.lower, lim.upper, lim.velocity,
                                                lim.effort) & given:
            check_limits(lim, j.name, j.loc or SourceLoc(robot.source), inner, env)
    for d in inner.items:
        sink.add(dataclasses.replace(d, message=f"{d.message}, with {with_what}"))


def massless_joints(robot: Robot, env: Mapping[str, float] | None = None
                    ) -> list[tuple[Joint, list[str]]]:
    """Joints that move no mass at any q: a prismatic joint whose subtree has no mass, a
    revolute one whose subtree has no mass and no rotational inertia. M(q) then has a
    zero row and column. Each (joint, the joints below it), topmost joints only."""
    env = env or robot.param_defaults()
    n = robot.dof
    mass = [0.0] * (n + 1)  # per link b = i + 1: its subtree's mass and |tensor|
    spin = [0.0] * (n + 1)
    for b, lk in enumerate(robot.links):
        with np.errstate(all="ignore"):
            mass[b] = abs(_num(lk.inertia.mass, env))
            spin[b] = float(np.abs(_matrix(lk.inertia.tensor, env)).sum())
    parents = robot.parent_indices()
    for i in reversed(range(n)):  # children after parents: accumulate upwards
        mass[parents[i]] += mass[i + 1]
        spin[parents[i]] += spin[i + 1]
    dead = [mass[i + 1] == 0.0 and (spin[i + 1] == 0.0 or robot.joints[i].kind
                                     is JointKind.PRISMATIC) for i in range(n)]
    out = []
    for i, j in enumerate(robot.joints):
        above = parents[i] - 1
        if dead[i] and not (above >= 0 and dead[above]):
            inside = set(robot.subtree(j.child)[1:])
            out.append((j, [k.name for k in robot.joints if k.child in inside]))
    return out


def massless_message(joint: str, below: Sequence[str], others: Sequence[str] = ()) -> str:
    more = f" (nor do the joints below it: {', '.join(below)})" if below else ""
    return (f"joint '{joint}' moves no mass{more}{and_more(others, 'such joints')}: the "
            "joint-space inertia matrix M(q) is singular, so forward dynamics and M^-1 are "
            "undefined")


def massless_diagnostic(robot: Robot, found: Sequence[tuple[Joint, Sequence[str]]],
                        severity: Severity) -> Diagnostic:
    """One diagnostic for every joint of `found` (massless_joints), at the first in the
    file."""
    found = sorted(found, key=lambda f: (f[0].loc.line, f[0].loc.col) if f[0].loc else (0, 0))
    (j, below), others = found[0], [k.name for k, _ in found[1:]]
    return Diagnostic(j.loc or SourceLoc(robot.source), severity, "massless-joint",
                      massless_message(j.name, below, others),
                      "give the links they move a mass, or make them fixed" if others else
                      "give the links it moves a mass, or make the joint fixed")


def check_moving_mass(robot: Robot, sink: DiagnosticSink,
                      env: Mapping[str, float] | None = None) -> None:
    """One warning for the topmost joints that move no mass (massless_joints)."""
    found = massless_joints(robot, env)
    if found:
        sink.add(massless_diagnostic(robot, found, Severity.WARNING))

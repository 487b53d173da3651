"""Which functions a robot gets, each traced into the IR with its documented arguments."""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass
from typing import Any

from kindsl.codegen.aba import forward_dynamics_aba
from kindsl.codegen.coupling import Direct, Out, Space
from kindsl.codegen.derivatives import LOOP_KINDS, IdDerivatives, id_derivatives
from kindsl.codegen.dynamics import (
    DotRows,
    State,
    free_base_dynamics,
    inverse_dynamics,
    joint_space_inertia,
    joint_space_inertia_base,
    ltl,
    ltl_inverse,
)
from kindsl.codegen.fd_derivatives import traced_fd_derivatives
from kindsl.codegen.frames import LinkFrames, choose_frames, reframed_for_dynamics
from kindsl.codegen.kinematics import Chains, Kin, homogeneous
from kindsl.codegen.mimic import MimicCoupling
from kindsl.codegen.symbolic import SymModel, sym_model
from kindsl.diagnostics import did_you_mean
from kindsl.ir import Graph, Num, op_counts
from kindsl.ir.function import Arg, DotLoop, Function, Output, ProductLoop
from kindsl.model import Robot
from kindsl.names import unique_identifiers

JOINT, COORD, REDUCED = Space.JOINT, Space.COORD, Space.REDUCED
COORDINATES = ("q", "qd", "qdd", "tau")  # arguments with one entry per coordinate

# M's dot products in base coordinates become a loop (C, C++) from this many entries
# on: a 25-joint chain's 300 are half of its CRBA code, which then outgrows the caches
LOOP_MIN_ENTRIES = 100

# Above this many coordinates the O(n^3) straight-line functions are not generated:
# inertia_factor and inertia_inverse (a 250-joint chain's would be 15 and 35 million
# operations), nor forward dynamics by CRBA + L^T L (ABA is O(n)); M is traced in base
# coordinates only (its loop form), not also link by link. Coupled (mimic) models,
# whose forward dynamics need the dense factor, are refused above it.
DENSE_MAX_COORDS = 100
DENSE_FUNCTIONS = ("inertia_factor", "inertia_inverse")

# Generated only when asked for (build_functions(..., derivatives=True), `kindsl generate
# --derivatives`, kindsl.compile(robot, derivatives=True)), up to DENSE_MAX_COORDS: they
# are most of a robot's code (talos's inverse_dynamics_derivatives alone: 1 MiB of C,
# 23 s of gcc -O3), which a 1 kHz loop that never calls them should not pay for.
DERIVATIVE_FUNCTIONS = ("inverse_dynamics_derivatives", "inverse_dynamics_derivatives_fext",
                        "forward_dynamics_derivatives", "forward_dynamics_derivatives_fext")


def dense_skipped(robot: Robot) -> bool:
    """Whether the robot is too big for the O(n^3) functions (see DENSE_MAX_COORDS)."""
    return robot.dof + (6 if robot.floating else 0) > DENSE_MAX_COORDS


REQUEST_KINDS = ("transform", "jacobian")


@dataclass(frozen=True)
class Request:
    """A transform or Jacobian to generate, frames by name: `Request("transform", A, B)` is
    A_T_B (B coordinates to A), `Request("jacobian", A, B)` A_J_B (B's origin, in A).
    Exported as kindsl.Request: kindsl.compile(robot, requests=[...]) adds them to the
    defaults (default_requests)."""

    kind: str  # "transform" or "jacobian"
    a: str
    b: str

    def __post_init__(self) -> None:
        if self.kind not in REQUEST_KINDS:
            raise ValueError(f"Request kind '{self.kind}': expected one of "
                             f"{', '.join(REQUEST_KINDS)}")

    @property
    def name(self) -> str:
        return f"{self.kind}_{self.a}_{self.b}"


# Above this many joints the default transforms and Jacobians are the leaves' only:
# one per link is quadratic code (a 500-joint chain's Jacobians: 7.5 million operations).
DEFAULT_REQUESTS_UP_TO = 100


def default_requests(robot: Robot) -> list[Request]:
    """Transforms and Jacobians relative to the base of every link frame (above
    DEFAULT_REQUESTS_UP_TO joints, of the leaf links only: forward_kinematics still gives
    every frame's pose), then of every leaf user frame (Frame.leaf: tools, feet)."""
    base = f"fr_{robot.base.name}"
    links = robot.links[1:]
    if robot.dof > DEFAULT_REQUESTS_UP_TO:
        parents = {j.parent for j in robot.joints}
        links = tuple(lk for lk in links if lk.name not in parents)
    names = [f"fr_{lk.name}" for lk in links]
    names += [f.name for lk in robot.links for f in lk.frames if f.leaf]
    out = []
    for kind in REQUEST_KINDS:
        out += [Request(kind, base, name) for name in dict.fromkeys(names)]
    return out


def check_requests(robot: Robot, requests: Sequence[Request]) -> None:
    """ValueError naming a request's frame that the robot does not have (did you mean)."""
    for rq in requests:
        for name in (rq.a, rq.b):
            if not robot.has_frame(name):
                hint = did_you_mean(name, robot.frame_names())
                hint = f" ({hint})" if hint else ""
                raise ValueError(f"{rq.kind} {rq.a}:{rq.b}: robot {robot.name} has no frame "
                                 f"'{name}'{hint}")


def with_defaults(robot: Robot, requests: Sequence[Request] | None, defaults: bool
                  ) -> tuple[Request, ...] | None:
    """What to generate: the defaults (None, as build_functions reads it) and then the
    requests, or the requests alone; every frame checked (check_requests)."""
    extra = tuple(requests or ())
    check_requests(robot, extra)
    if defaults and not extra:
        return None
    return tuple(dict.fromkeys([*(default_requests(robot) if defaults else ()), *extra]))


def coupling_for(robot: Robot) -> Direct:
    """The coordinates of the robot's functions: the independent ones where joints mimic
    others (ValueError above DENSE_MAX_COORDS: its forward dynamics need the dense
    factor), else the joints."""
    if not any(j.mimic is not None for j in robot.joints):
        return Direct(robot)
    if dense_skipped(robot):
        raise ValueError(f"robot {robot.name} has mimic joints and more than "
                         f"{DENSE_MAX_COORDS} coordinates: its forward dynamics need "
                         "the dense L^T L factor, generated only up to that size")
    return MimicCoupling(robot)


class _Builder:
    """Traces each function of the robot over the coordinates its coupling gives."""

    def __init__(self, robot: Robot, coupling: Direct | None = None) -> None:
        self.robot = robot
        self.coupling = coupling if coupling is not None else Direct(robot)
        self.n = robot.dof
        self.floating = robot.floating
        self.nv = self.n + (6 if robot.floating else 0)
        self._frames: LinkFrames | None = None
        self._constants: dict[bool, SymModel] = {}

    def model(self, g: Graph, origins: bool = True) -> SymModel:
        """sym_model over g, its constants with their origins (kindsl.ir.origins) unless
        only counted. Without parameters it holds constants only, no node of any graph:
        built once, not once per function (a big robot has a thousand)."""
        if self.robot.params:
            return sym_model(self.robot, g, origins)
        c = self._constants.get(origins)
        if c is None:
            c = self._constants[origins] = sym_model(self.robot, Graph(), origins)
        return SymModel(self.robot, g, list(c.joints), list(c.bodies), dict(c.frames))

    def start(self, shifted: bool = True) -> tuple[Graph, SymModel]:
        """A graph and the model over it; `shifted` (joint-space outputs only) slides and
        turns link frames about their axes for fewer terms."""
        g = Graph()
        sm = self.model(g)
        if not shifted:
            return g, sm
        if self._frames is None:
            self._frames = choose_frames(self.robot, self._id_count, guard=self._m_count)
        return g, reframed_for_dynamics(sm, self._frames)

    def _trial(self, frames: LinkFrames, names: list[str]) -> tuple[Graph, SymModel, State]:
        """A fresh graph, the model in trial frames and the named inputs, for a count."""
        g = Graph()
        sm = reframed_for_dynamics(self.model(g, origins=False), frames)
        _, st = self.state(g, names)
        return g, sm, st

    def _id_count(self, frames: LinkFrames) -> int:
        names = ["q", "qd", "qdd", *(["base_v", "base_a"] if self.floating else []), "gravity"]
        g, sm, st = self._trial(frames, names)
        wrench, tau = inverse_dynamics(sm, st)
        return op_counts(g, [*wrench, *tau] if self.floating else tau)["total"]

    def _m_count(self, frames: LinkFrames) -> int:
        """M's op count in these frames, the fewer of the two CRBA forms (as inertia)."""
        counts = []
        for crba in (joint_space_inertia, joint_space_inertia_base):
            g, sm, st = self._trial(frames, ["q"])
            m = crba(sm, st.q, self.floating)
            counts.append(op_counts(g, [x for row in m for x in row])["total"])
        return min(counts)

    # -- arguments --------------------------------------------------------------
    def arg(self, g: Graph, name: str) -> tuple[Arg, list[Any]]:
        n = self.n
        docs = {
            "q": (n, "joint positions (rad or m), in joint order"),
            "qd": (n, "joint velocities (rad/s or m/s)"),
            "qdd": (n, "joint accelerations (rad/s^2 or m/s^2)"),
            "tau": (n, "joint forces (N m or N)"),
            "gravity": (3, "gravity acceleration in base coordinates (m/s^2), e.g. {0, 0, -9.81}"),
            "base_v": (6, "base spatial velocity [angular (rad/s); linear (m/s)], "
                          "base coordinates"),
            "base_a": (6, "base spatial acceleration [angular (rad/s^2); linear (m/s^2)], "
                          "base coordinates"),
            "f_ext": (6 * (n + 1), "external spatial force on each link, [torque (N m); force "
                                   "(N)] in that link's coordinates, 6 per link, base first"),
        }
        size, doc = docs[name]
        if name in COORDINATES:
            size, doc = self.coupling.k, self.coupling.coordinate_doc(doc)
        return Arg(name, size, doc), g.inputs(name, size)

    def params_arg(self) -> list[Arg]:
        if not self.robot.params:
            return []
        names = ", ".join(f"{p.name} (default {p.default:g})" for p in self.robot.params)
        return [Arg("params", len(self.robot.params), f"runtime parameters: {names}", "params")]

    def function(self, name: str, brief: str, doc: str, g: Graph, args: Sequence[Arg],
                 outputs: Sequence[Out], product: ProductLoop | None = None) -> Function:
        outs = [self.coupling.reduce(g, name, o) for o in outputs]
        if any(a.name == "f_ext" for a in args):  # its title apart from the plain function's
            brief += " with external forces"
        fn = Function(name, brief, doc, [*args, *self.params_arg()], outs, g,
                      product=product, pivots=tuple(g.pivots))
        fn.count()
        return fn

    def state(self, g: Graph, names: Sequence[str]) -> tuple[list[Arg], State]:
        """The arguments and their values; q, qd and qdd expanded to the tree's joints
        (tau stays over the function's coordinates: forward dynamics reads it so)."""
        args: list[Arg] = []
        vals: dict[str, list[Any]] = {}
        for nm in names:
            a, vals[nm] = self.arg(g, nm)
            args.append(a)
        grav, fext = vals.get("gravity"), vals.get("f_ext")
        st = State(q=vals.get("q", []), qd=vals.get("qd"), qdd=vals.get("qdd"),
                   tau=vals.get("tau"), base_v=vals.get("base_v"), base_a=vals.get("base_a"),
                   gravity=None if grav is None else (grav[0], grav[1], grav[2]),
                   fext=None if fext is None else [fext[6 * b:6 * b + 6]
                                                   for b in range(self.n + 1)])
        st.q = self.coupling.expand(g, st.q, True)
        if st.qd is not None:
            st.qd = self.coupling.expand(g, st.qd, False)
        if st.qdd is not None:
            st.qdd = self.coupling.expand(g, st.qdd, False)
        return args, st

    # -- the functions ------------------------------------------------------------
    def id_fixed(self, fext: bool = False) -> Function:
        g, sm = self.start()
        args, st = self.state(g, ["q", "qd", "qdd", "gravity", *_fx(fext)])
        _, tau = inverse_dynamics(sm, st)
        return self.function("inverse_dynamics" + _sx(fext), "Inverse dynamics (Newton-Euler)",
                             "tau = M(q) qdd + C(q, qd) qd + g(q)"
                             + (" - sum of J^T f_ext" if fext else ""), g, args,
                             [Out(Output("tau", self.n, 1, tuple(tau), "joint forces (N m or N)"),
                                  JOINT)])

    def id_floating(self, fext: bool = False) -> Function:
        g, sm = self.start()
        args, st = self.state(g, ["q", "qd", "qdd", "base_v", "base_a", "gravity", *_fx(fext)])
        wrench, tau = inverse_dynamics(sm, st)
        return self.function(
            "inverse_dynamics" + _sx(fext), "Inverse dynamics with the base acceleration given",
            "The wrench on the base and the joint forces that produce the given motion.",
            g, args, [Out(Output("base_wrench", 6, 1, tuple(wrench),
                                 "wrench on the base [torque (N m); force (N)], base "
                                 "coordinates, about the base origin")),
                      Out(Output("tau", self.n, 1, tuple(tau), "joint forces (N m or N)"),
                          JOINT)])

    def id_floating_free(self, fext: bool = False) -> Function:
        """The base unactuated: its acceleration follows from the joints' motion."""
        g, sm = self.start()
        args, st = self.state(g, ["q", "qd", "qdd", "base_v", "gravity", *_fx(fext)])
        a0, tau = free_base_dynamics(sm, st)
        return self.function(
            "inverse_dynamics_free_base" + _sx(fext), "Inverse dynamics of the free-floating robot",
            "With no wrench on the base: the base acceleration that the joint accelerations "
            "cause, and the joint forces that produce them.",
            g, args, [Out(Output("base_a", 6, 1, tuple(a0), "base spatial acceleration "
                                 "[angular (rad/s^2); linear (m/s^2)], base coordinates")),
                      Out(Output("tau", self.n, 1, tuple(tau), "joint forces (N m or N)"),
                          JOINT)])

    def bias(self, kind: str) -> Function:
        g, sm = self.start()
        names = ["q", "gravity"] if kind == "gravity" else ["q", "qd"]
        if kind != "gravity" and self.floating:
            names.append("base_v")
        args, st = self.state(g, names)
        if self.floating and st.base_v is None:
            st.base_a = [0.0] * 6
        if self.floating and st.base_a is None:
            st.base_a = [0.0] * 6
        wrench, tau = inverse_dynamics(sm, st)
        vals = [*wrench, *tau] if self.floating else tau
        what, doc = ("Gravity terms g(q)", "The generalised forces that hold the robot still "
                     "against gravity: tau for qd = qdd = 0") if kind == "gravity" else (
            "Coriolis and centrifugal terms C(q, qd) qd", "The generalised forces of the "
            "velocities alone: tau for qdd = 0, without gravity")
        base = (", the base not accelerating. Base rows first: [torque; force] in base "
                "coordinates." if self.floating else ".")
        return self.function(f"{kind}_terms", what, doc + base,
                             g, args, [Out(Output(kind[0] if kind == "gravity" else "c",
                                                  self.nv, 1, tuple(vals),
                                                  "generalised forces (N m or N)"), COORD)])

    def inertia(self, which: str) -> Function:
        if which == "M" and dense_skipped(self.robot):  # big: the base form (a loop)
            return self._inertia(which, joint_space_inertia_base)
        if which == "M":  # both CRBA forms: the one with fewer operations
            local = self._inertia(which, joint_space_inertia)
            in_base = self._inertia(which, joint_space_inertia_base)
            return in_base if in_base.counts["total"] < local.counts["total"] else local
        return self._inertia(which, joint_space_inertia)

    def _ancestor_pairs(self) -> int:
        """M's entries between a joint and a joint above it."""
        depth = [0] * (self.n + 1)
        for k, j in enumerate(self.robot.joints):
            depth[k + 1] = depth[self.robot.link_index(j.parent)] + 1
        return sum(d - 1 for d in depth[1:])

    def _inertia(self, which: str, crba: Callable[..., list[list[Any]]]) -> Function:
        g, sm = self.start()
        args, st = self.state(g, ["q"])
        rows = None
        if which == "M" and crba is joint_space_inertia_base and \
                self._ancestor_pairs() >= LOOP_MIN_ENTRIES:
            rows = DotRows([[0.0] * 6] * self.n, [[0.0] * 6] * self.n, [])
            m = crba(sm, st.q, self.floating, rows)
        else:
            m = crba(sm, st.q, self.floating)
        nv = self.nv
        base = " The base's 6 coordinates come first, [angular; linear]." if self.floating else ""
        if which == "M":
            out = [x for row in m for x in row]
            fn = self.function("joint_space_inertia", "Joint-space inertia matrix M(q) (CRBA)",
                               f"Symmetric positive definite, row-major.{base}", g, args,
                               [Out(Output("M", nv, nv, tuple(out), "M(q), row-major"),
                                    COORD, COORD)])
            if rows is not None and len(rows.entries) >= LOOP_MIN_ENTRIES:
                fn.loops = (DotLoop(
                    "M", nv - self.n, tuple(rows.entries),
                    Output("dot_axes", self.n, 6, tuple(x for r in rows.axes for x in r),
                           "each joint's motion axis, base coordinates"),
                    # component by component (F_0 of every column, then F_1, ...): a
                    # row's run of columns reads each component from consecutive
                    # doubles, which the compiler vectorises
                    Output("dot_forces", 6, self.n,
                           tuple(r[k] for k in range(6) for r in rows.forces),
                           "each column's composite force, base coordinates, one row per "
                           "component")),)
            return fn
        c = self.coupling
        lm = ltl(c.reduce_matrix(g, m), g)
        if which == "L":
            out = [x for row in lm for x in row]
            return self.function("inertia_factor", "L^T L factor of M(q)",
                                 f"Lower-triangular L with L^T L = M, {c.factor_doc}; "
                                 f"row-major.{base}", g, args,
                                 [Out(Output("L", c.kv, c.kv, tuple(out), "L, row-major"),
                                      REDUCED, REDUCED)])
        inv = ltl_inverse(lm, g)
        out = [x for row in inv for x in row]
        return self.function("inertia_inverse", "Inverse of M(q)",
                             f"M(q)^-1 from its {c.factor_word}L^T L factor, row-major.{base}",
                             g, args, [Out(Output("Minv", c.kv, c.kv, tuple(out),
                                                  "M(q)^-1, row-major"), REDUCED, REDUCED)])

    def fd(self, fext: bool = False) -> Function:
        """Forward dynamics both ways, CRBA + L^T L and ABA: the one with fewer operations
        (by the reduced M alone where the coupling breaks the tree)."""
        if not self.coupling.keeps_tree:
            return self._fd(fext, aba=False)
        aba = self._fd(fext, aba=True)
        if dense_skipped(self.robot):
            return aba
        crba = self._fd(fext, aba=False)
        return aba if aba.counts["total"] < crba.counts["total"] else crba

    def _fd(self, fext: bool, aba: bool) -> Function:
        g, sm = self.start()
        names = ["q", "qd", *(["base_v"] if self.floating else []), "tau", "gravity",
                 *_fx(fext)]
        args, st = self.state(g, names)
        assert st.tau is not None and st.gravity is not None and st.qd is not None
        if aba:
            base_a, qdd = forward_dynamics_aba(sm, st.q, st.qd, st.tau, st.gravity, st.base_v,
                                               st.fext)
            x = [*base_a, *qdd]
            how = "the articulated-body algorithm"
        else:
            if self.floating:
                st.base_a = [0.0] * 6
            wrench, h = inverse_dynamics(sm, st)
            m = joint_space_inertia(sm, st.q, self.floating)
            x = self.coupling.solve(g, m, h, st.tau, wrench if self.floating else None)
            how = self.coupling.fd_how
        k = self.coupling.k
        outs = [Out(Output("qdd", k, 1, tuple(x[-k:] if k else ()),
                           "joint accelerations (rad/s^2 or m/s^2)"), REDUCED)]
        if self.floating:
            outs.insert(0, Out(Output("base_a", 6, 1, tuple(x[:6]), "base spatial "
                                      "acceleration [angular; linear], base coordinates")))
        return self.function("forward_dynamics" + _sx(fext), "Forward dynamics",
                             "Accelerations from the applied joint forces: M qdd = tau - C qd - g"
                             + (" (free-floating base, no wrench on it)" if self.floating
                                else "") + f", by {how}.", g, args, outs)

    def id_derivatives(self, fext: bool = False) -> Function:
        """dtau_dq, dtau_dqd, M (and a floating base's dtau_dgravity), one pass."""
        g, sm = self.start()
        fl = self.floating
        args, st = self.state(g, ["q", "qd", "qdd", *(["base_v", "base_a"] if fl else []),
                                  "gravity", *_fx(fext)])
        d = id_derivatives(sm, st, self._pair_loops())
        nv, n = self.nv, self.n
        rows = ("rows [base wrench [torque; force] (6); joint forces]" if fl
                else "rows the joint forces")
        vel = "[base velocity [angular; linear] (6); qd]" if fl else "qd"
        unit = "(N m or N per rad or m)"
        outs = [Out(Output("dtau_dq", nv, n, tuple(d.dtau_dq),
                           f"d tau / d q {unit}: {rows}, one column per joint position, "
                           "row-major"), COORD, JOINT, general=True),
                Out(Output("dtau_dqd", nv, nv, tuple(d.dtau_dqd),
                           f"d tau / d {vel} (N m s or N s per rad or m): {rows}, columns "
                           f"{vel}, row-major"), COORD, COORD, general=True),
                Out(Output("M", nv, nv, tuple(d.M), "M(q) = d tau / d qdd, as "
                           "joint_space_inertia's, row-major"), COORD, COORD)]
        if fl:
            outs.append(Out(Output("dtau_dgravity", nv, 3, tuple(d.dtau_dgravity),
                                   f"d tau / d gravity (kg m or kg): {rows}, columns x, y, "
                                   "z of gravity in base coordinates; -M[:, 3:6], row-major"),
                            COORD, general=True))
        fn = self.function(
            "inverse_dynamics_derivatives" + _sx(fext), "Partial derivatives of inverse dynamics",
            "The Jacobians of inverse_dynamics" + (" with f_ext (held fixed in link "
                                                   "coordinates)" if fext else "")
            + " at (q, qd, qdd): dtau_dq, dtau_dqd and M = dtau_dqdd from one pass (the "
            "recursive analytical derivatives of Carpentier and Mansard, in base "
            "coordinates)." + (" Base rows and columns first, [angular; linear]; the base "
                               "pose is not in q (a free-flyer's orientation columns are "
                               "dtau_dgravity @ skew(g))." if fl else ""),
            g, args, outs)
        if d.looped is not None:
            fn.loops = _derivative_loops(d, {"dtau_dq": ("dtau_dq", 0),
                                             "dtau_dqd": ("dtau_dqd", nv - n), "M": ("M", nv - n)})
        return fn

    def _pair_loops(self) -> bool:
        """Whether the ID derivatives' pair terms run as loops: where there are many; not
        over a coupling's reduced outputs."""
        return self.coupling.keeps_tree and self._ancestor_pairs() + self.n >= LOOP_MIN_ENTRIES

    def fd_derivatives(self, fext: bool = False) -> Function:
        """qdd, dqdd_dq, dqdd_dqd and dqdd_dtau (kindsl.codegen.fd_derivatives); the
        derivatives -M^-1 [dtau_dq dtau_dqd -E] by the factor's solves, a ProductLoop."""
        g, sm = self.start()
        fl = self.floating
        args, st = self.state(g, ["q", "qd", *(["base_v"] if fl else []), "tau", "gravity",
                                  *_fx(fext)])
        t = traced_fd_derivatives(sm, st, self.coupling, self._pair_loops())
        k, kv = self.coupling.k, self.coupling.kv
        nb = kv - k
        rows = ("rows [base acceleration [angular; linear] (6); qdd]" if fl else "rows qdd")
        vel = "[base velocity [angular; linear] (6); qd]" if fl else "qd"
        none: tuple[Num, ...] = (None,) * (kv * kv)  # type: ignore[assignment]
        outs = [Output("qdd", k, 1, tuple(t.acc[nb:]), "joint accelerations (rad/s^2 or "
                       "m/s^2)"),
                Output("dqdd_dq", kv, k, none[:kv * k], f"d qdd / d q: {rows}, one column "
                       "per joint position, row-major"),
                Output("dqdd_dqd", kv, kv, none, f"d qdd / d {vel}: {rows}, columns {vel}, "
                       "row-major"),
                Output("dqdd_dtau", kv, k, none[:kv * k], f"d qdd / d tau = M^-1's "
                       f"joint-torque columns: {rows}, row-major")]
        if fl:
            outs.insert(0, Output("base_a", 6, 1, tuple(t.acc[:6]), "base spatial "
                                  "acceleration [angular; linear], base coordinates"))
        product = ProductLoop(
            (("dqdd_dq", k), ("dqdd_dqd", kv), ("dqdd_dtau", k)),
            Output("prod_l", kv, kv, tuple(t.factor), "L, L^T L = M, row-major"),
            Output("prod_linv", kv, 1, tuple(t.inverses), "1 / L's diagonal"),
            Output("prod_b", kv, 2 * k + kv, tuple(t.rhs), "[dtau_dq dtau_dqd -E] at qdd = FD "
                   "(E: the identity's joint columns), row-major"))
        fn = self.function(
            "forward_dynamics_derivatives" + _sx(fext), "Partial derivatives of forward dynamics",
            "The Jacobians of forward_dynamics" + (" with f_ext (held fixed in link "
                                                   "coordinates)" if fext else "")
            + " at (q, qd, tau), and qdd itself: -M^-1 times the ID derivatives at qdd = FD, "
            "by two triangular solves with the L^T L factor (GRiD's composition)." + (
                " Base rows and columns first, [angular; linear]; the base pose is not in q "
                "and the base is unactuated. A free-flyer's orientation columns (Pinocchio's "
                "ddq_dq) are skew(g) in the base's linear-acceleration rows, zero elsewhere."
                if fl else ""),
            g, args, [Out(o, REDUCED, REDUCED) for o in outs], product)
        if t.ids.looped is not None:  # the pair terms into B's blocks (the coupling's k = n)
            fn.loops = _derivative_loops(t.ids, {"dtau_dq": ("prod_b", 0),
                                                 "dtau_dqd": ("prod_b", k + nb)})
        return fn

    def fk(self) -> Function:
        g, sm = self.start(shifted=False)
        args, st = self.state(g, ["q"])
        ch = Chains(Kin(sm, st.q))
        vals: list[Any] = []
        names = self.robot.frame_names()
        for nm in names:
            vals += homogeneous(ch.frame_pose(0, nm))
        return self.function("forward_kinematics", "Poses of every frame in the base frame",
                             "poses[16 k .. 16 k + 15]: 4x4 row-major base_T_frame of frame k "
                             "(the FRAME_ constants), mapping frame to base coordinates.",
                             g, args, [Out(Output("poses", len(names), 16, tuple(vals),
                                                  "homogeneous transforms, one per frame"))])

    def request(self, rq: Request) -> Function:
        g, sm = self.start(shifted=False)
        args, st = self.state(g, ["q"])
        ch = Chains(Kin(sm, st.q))
        if rq.kind == "transform":
            vals = homogeneous(ch.transform(rq.a, rq.b))
            fn = self.function(rq.name, f"Transform {rq.a}_T_{rq.b}",
                               f"4x4 row-major homogeneous transform mapping {rq.b} "
                               f"coordinates to {rq.a} coordinates.", g, args,
                               [Out(Output("T", 4, 4, tuple(vals), "homogeneous transform"))])
        else:
            jac = ch.jacobian(rq.a, rq.b)
            fn = self.function(rq.name, f"Jacobian {rq.a}_J_{rq.b}",
                               f"6 x {self.coupling.k} geometric Jacobian, rows [angular; "
                               f"linear] of the origin of {rq.b}, expressed in {rq.a}, "
                               "row-major.", g, args,
                               [Out(Output("J", 6, self.n, tuple(x for row in jac for x in row),
                                           "geometric Jacobian"), cols=JOINT)])
        fn.request = (rq.kind, rq.a, rq.b)
        return fn


# the derivatives' loop operands, by LOOP_KINDS' kind: (ancestor's array, descendant's)
_OPERANDS = {"dq": ("dot_pdd", "dot_uw"), "dqd": ("dot_pd2", "dot_uw"),
             "M": ("dot_axes", "dot_uw"), "dq_up": ("dot_axes", "dot_x"),
             "dqd_up": ("dot_axes", "dot_y")}
_OPERAND_DOCS = {"dot_pdd": "each joint's [Psi_dd; Psi_d angular]",
                 "dot_pd2": "each joint's [2 Psi_d; S angular]",
                 "dot_axes": "each joint's motion axis S",
                 "dot_uw": "each joint's [IC S; BC^T S angular], one row per component",
                 "dot_x": "each joint's X, one row per component",
                 "dot_y": "each joint's Y, one row per component"}
_TITLES = {"dq": "dtau_dq's entries of joint a's row, each joint b above or at a",
           "dqd": "dtau_dqd's entries of joint a's row, each joint b above or at a",
           "M": "M's entries of joint a's row, each joint b above or at a",
           "dq_up": "dtau_dq's entries of joint a's column, each joint b above a",
           "dqd_up": "dtau_dqd's entries of joint a's column, each joint b above a"}


def _derivative_loops(d: IdDerivatives, places: dict[str, tuple[str, int]]
                      ) -> tuple[DotLoop, ...]:
    """The derivatives' pair terms as DotLoops (each kind with its loop-safe pairs): the
    ancestor's operands n x w, row by row; the descendant's w x n, component by
    component (consecutive columns: the compiler vectorises the loop). `places`: the
    array each ID output's entries go to and its first joint column there, by output
    (the kinds of the others left straight-line)."""
    assert d.looped is not None
    arrays: dict[str, Output] = {}
    out = []
    for kind, (name, row_i, left, right) in LOOP_KINDS.items():
        if not d.looped[kind] or name not in places:
            continue
        target, col = places[name]
        ln, rn = _OPERANDS[kind]
        lv = [left(d.operands, j) for j in range(d.n)]
        rv = [right(d.operands, i) for i in range(d.n)]
        if ln not in arrays:
            arrays[ln] = Output(ln, d.n, len(lv[0]), tuple(x for r in lv for x in r),
                                _OPERAND_DOCS[ln])
        if rn not in arrays:
            arrays[rn] = Output(rn, len(rv[0]), d.n, tuple(r[k] for k in range(len(rv[0]))
                                                           for r in rv), _OPERAND_DOCS[rn])
        out.append(DotLoop(target, d.nb, tuple(d.looped[kind]), arrays[ln], arrays[rn],
                           symmetric=name == "M", transposed=not row_i, col_offset=col,
                           title=_TITLES[kind] + ("" if target == name else f", in {target}")))
    return tuple(out)


def _fx(fext: bool) -> list[str]:
    return ["f_ext"] if fext else []


def _sx(fext: bool) -> str:
    return "_fext" if fext else ""


def build_functions(robot: Robot, requests: Sequence[Request] | None = None,
                    progress: Callable[[str], None] | None = None,
                    derivatives: bool = False,
                    only: Collection[str] | None = None) -> list[Function]:
    """Every function of the robot's generated code, traced and counted; `derivatives`:
    DERIVATIVE_FUNCTIONS too (opt-in, see there); `only`: just those of these names, the
    others not traced (the bench's, a test's), each as in the whole library."""
    steps = _steps(robot, requests, derivatives)
    # frames `a_b`:`c` and `a`:`b_c` both make transform_a_b_c: identifiers made unique,
    # over every function's name, so that a function's does not depend on `only`
    idents = unique_identifiers([name for name, _ in steps])
    out = []
    for (name, make), ident in zip(steps, idents, strict=True):
        if only is not None and name not in only:
            continue
        if progress is not None:
            progress(name)
        fn = make()
        fn.ident = ident
        out.append(fn)
    return out


def count_functions(robot: Robot, requests: Sequence[Request] | None = None,
                    progress: Callable[[str], None] | None = None,
                    derivatives: bool = False) -> dict[str, dict[str, int]]:
    """Each function's op counts, as build_functions gives them, one graph alive at a time
    (a big model's graphs together outgrow the memory)."""
    out = {}
    for name, make in _steps(robot, requests, derivatives):
        if progress is not None:
            progress(name)
        fn = make()
        out[fn.name] = fn.counts
    return out


def _steps(robot: Robot, requests: Sequence[Request] | None, derivatives: bool = False
           ) -> list[tuple[str, Callable[[], Function]]]:
    """Each function's name and how to trace it, in the order of the generated code."""
    b = _Builder(robot, coupling_for(robot))
    dense = not dense_skipped(robot)
    steps: list[tuple[str, Callable[[], Function]]] = [("inverse_dynamics",
                                                       b.id_floating if b.floating else b.id_fixed)]
    if b.floating:
        steps.append(("inverse_dynamics_free_base", b.id_floating_free))
    steps += [("gravity_terms", lambda: b.bias("gravity")),
              ("coriolis_terms", lambda: b.bias("coriolis")),
              ("joint_space_inertia", lambda: b.inertia("M"))]
    if dense:
        steps += [("inertia_factor", lambda: b.inertia("L")),
                  ("inertia_inverse", lambda: b.inertia("inv"))]
    steps += [("forward_dynamics", b.fd),
              ("forward_kinematics", b.fk),
              ("inverse_dynamics_fext",
               lambda: (b.id_floating if b.floating else b.id_fixed)(True))]
    if b.floating:
        steps.append(("inverse_dynamics_free_base_fext", lambda: b.id_floating_free(True)))
    steps.append(("forward_dynamics_fext", lambda: b.fd(True)))
    if derivatives and dense:  # O(n^2) outputs (and M^-1): as the dense functions
        steps += zip(DERIVATIVE_FUNCTIONS, (b.id_derivatives, lambda: b.id_derivatives(True),
                                            b.fd_derivatives, lambda: b.fd_derivatives(True)),
                     strict=True)
    reqs = default_requests(robot) if requests is None else list(requests)
    for rq in dict.fromkeys(reqs):
        steps.append((rq.name, lambda rq=rq: b.request(rq)))  # type: ignore[misc]
    return steps

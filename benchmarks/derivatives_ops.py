"""Issue 19, before choosing a method for generated ID / FD derivatives: operation
counts of the candidates, traced into the IR (the numbers of benchmarks/DERIVATIVES.md).

Forward mode through the IR: the generator's own traced function (inverse_dynamics,
forward_dynamics by ABA), and for each input direction a tangent per node, built with
the graph's own folding operations (so zero tangents vanish, x*1 folds, and tangents
that two directions share are hash-consed into one node). Counted with ir.counts over
the function's outputs and every tangent together, as one generated function would be.

    PYTHONPATH=src python benchmarks/derivatives_ops.py [ur5 hyq:fixed hyq ...]

(about 40 s for the default robots; it prints the two tables of DERIVATIVES.md)
"""

from __future__ import annotations

import sys
import time
from typing import Any

import numpy as np
from derivatives_analytic import analytic_rnea_derivatives

from kindsl.algorithms.derivatives import rnea_derivatives
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea, rnea_floating
from kindsl.bench.robots import resolve
from kindsl.codegen.dynamics import joint_space_inertia, ltl, ltl_inverse, ltl_solve
from kindsl.codegen.functions import _Builder, coupling_for
from kindsl.ir import Graph, Num, Sym, op_counts
from kindsl.model import Robot

BYTES_PER_OP = 11  # object code per operation of the big dynamics functions (RESULTS.md)


def node(g: Graph, i: int) -> Num:
    return float(g.payload[i]) if g.op[i] == "const" else Sym(g, i)


def _tangent(g: Graph, i: int, t: list[Num]) -> Num:
    """d node_i from its arguments' tangents t (0.0 where constant)."""
    op, a = g.op[i], [node(g, k) for k in g.args[i]]
    if op in ("add", "sub"):
        return g.add(t[0], t[1]) if op == "add" else g.sub(t[0], t[1])
    if op == "neg":
        return g.neg(t[0])
    if op == "mul":
        return g.add(g.mul(t[0], a[1]), g.mul(a[0], t[1]))
    if op == "div":  # (da - x db) / b, x = a / b
        return g.div(g.sub(t[0], g.mul(node(g, i), t[1])), a[1])
    if op == "sin":
        return g.mul(g.cos(a[0]), t[0])
    if op == "cos":
        return g.neg(g.mul(g.sin(a[0]), t[0]))
    if op == "sqrt":
        return g.div(g.mul(0.5, t[0]), node(g, i))
    raise ValueError(op)


def tangents(g: Graph, roots: list[Num], direction: Sym) -> list[Num]:
    """d roots / d direction (an input node), forward through the graph's nodes."""
    tan: dict[int, Num] = {direction.i: 1.0}
    for i in g.reachable(roots):
        if g.op[i] in ("in", "const"):
            continue
        t = [tan.get(k, 0.0) for k in g.args[i]]
        if all(not isinstance(x, Sym) and x == 0.0 for x in t):
            continue
        d = _tangent(g, i, t)
        if isinstance(d, Sym) or d != 0.0:
            tan[i] = d
    return [tan.get(r.i, 0.0) if isinstance(r, Sym) else 0.0 for r in roots]


def forward_mode(g: Graph, roots: list[Num], names: list[tuple[str, int]]) -> list[Num]:
    out: list[Num] = []
    for name, size in names:
        for k in range(size):
            out += tangents(g, roots, g.input(name, k))
    return out


def total(g: Graph, roots: list[Num]) -> int:
    return op_counts(g, roots)["total"]


def solves(robot: Robot, columns: int) -> tuple[int, int]:
    """L^T L of M (traced as the generator does, M included) with M^-1 from it; and
    `columns` right-hand sides solved with it on top (-M^-1 dtau/dx): both counts."""
    b = _Builder(robot, coupling_for(robot))
    g, sm = b.start()
    q = g.inputs("q", robot.dof)
    lm = ltl(joint_space_inertia(sm, q, robot.floating), g)
    roots: list[Num] = [x for row in ltl_inverse(lm, g) for x in row]
    factor = total(g, roots)
    for c in range(columns):
        roots += ltl_solve(lm, g.inputs(f"rhs{c}", len(lm)), g)
    return factor, total(g, roots) - factor


def check(robot: Robot, g: Graph, got: list[Num], want: Any, what: str) -> None:
    """Traced derivatives, evaluated at a random state, equal the oracle's
    (kindsl.algorithms.derivatives): `want` maps its result to the same entries."""
    n = robot.dof
    rng = np.random.default_rng(0)
    x = {k: rng.uniform(-1, 1, size) for k, size in
         (("q", n), ("qd", n), ("qdd", n), ("base_v", 6), ("base_a", 6))}
    x["gravity"] = np.array([0.4, -0.3, -9.81])
    d = rnea_derivatives(prepare(robot), x["q"], x["qd"], x["qdd"], x["gravity"],
                         base_velocity=x["base_v"], base_acceleration=x["base_a"])
    ref = np.ravel(want(d))
    val = np.array(g.evaluate(got, {k: list(v) for k, v in x.items()}))
    err = np.abs(val - ref).max() / np.abs(ref).max()
    assert err < 1e-9, f"{robot.name}: {what} off by {err:.3g}"


def by_direction(nb: int, with_gravity: bool) -> Any:
    """The oracle's derivatives in forward_mode's order: direction by direction."""
    def want(d: Any) -> np.ndarray:
        cols = [d.dtau_dq, d.dtau_dqd[:, nb:], d.dtau_dqd[:, :nb]]
        return np.hstack(cols + ([d.dtau_dgravity] if with_gravity else [])).T
    return want


def counts(robot: Robot) -> dict[str, Any]:
    """Operation counts (ir.counts totals) of each candidate for one robot."""
    n, fl = robot.dof, robot.floating
    b = _Builder(robot, coupling_for(robot))
    idf = b.id_floating() if fl else b.id_fixed()
    g, tau = idf.graph, idf.roots()
    velocity = [("q", n), ("qd", n), *([("base_v", 6)] if fl else [])]
    dqv = forward_mode(g, tau, velocity)
    dg = forward_mode(g, tau, [("gravity", 3)] if fl else [])
    check(robot, g, dqv + dg, by_direction(6 if fl else 0, fl), "forward-mode tangents")
    dm = forward_mode(g, tau, [("qdd", n), *([("base_a", 6)] if fl else [])])
    crba = b.inertia("M").counts["total"]
    # dtau_dgravity = -M's base-linear columns (gravity is the base's -acceleration): free
    id_fwd = total(g, tau + dqv)
    fd = b._fd(False, aba=True)
    ga, qdd = fd.graph, fd.roots()
    fd_fwd = total(ga, qdd + forward_mode(ga, qdd, [*velocity, ("tau", n)]))
    nv = n + (6 if fl else 0)
    cols = 2 * n + (6 if fl else 0)  # dtau_dq, dtau_dqd (+ base velocity)
    factor, solve = solves(robot, cols)
    return {"robot": robot.name, "n": n, "floating": fl, "rnea": idf.counts["total"],
            "crba": crba, "aba": fd.counts["total"],
            "id_fwd_q_qd": id_fwd, "id_fwd_q_qd_g": total(g, tau + dqv + dg),
            "id_fwd_all_with_M": total(g, tau + dqv + dg + dm),
            "id_fwd_plus_crba": id_fwd + crba,
            "fd_fwd_through_aba": fd_fwd, "ltl_and_inverse": factor, "solves": solve,
            "fd_grid": fd.counts["total"] + id_fwd + factor + solve,
            "dense_product": 2 * nv * nv * cols,
            "outputs_id": nv * (n + nv + nv), "outputs_fd": nv * (n + nv + n)}


def reference_counts(robot: Robot) -> dict[str, int]:
    """The same footing for both methods: the reference's RNEA (6D spatial algebra)
    traced, forward mode through it, and the analytical algorithm on that algebra."""
    n, fl = robot.dof, robot.floating
    g = Graph()
    md = prepare(robot)
    q, qd, qdd, grav = (g.inputs(k, s) for k, s in (("q", n), ("qd", n), ("qdd", n),
                                                      ("gravity", 3)))
    bv, ba = g.inputs("base_v", 6), g.inputs("base_a", 6)
    if fl:
        w, t = rnea_floating(md, q, qd, qdd, bv, ba, grav, ops=g)
        tau: list[Num] = [*w, *t]
    else:
        tau = list(rnea(md, q, qd, qdd, grav, ops=g))
    fwd = forward_mode(g, tau, [("q", n), ("qd", n), *([("base_v", 6)] if fl else [])])
    ga = Graph()
    dq, dv, vectors = analytic_rnea_derivatives(
        md, ga.inputs("q", n), ga.inputs("qd", n), ga.inputs("qdd", n), ga.inputs("gravity", 3),
        ga.inputs("base_v", 6), ga.inputs("base_a", 6), ops=ga)
    entries = [x for rows in (dq, dv) for row in rows for x in row]
    check(robot, ga, entries, lambda d: np.concatenate([np.ravel(d.dtau_dq),
                                                        np.ravel(d.dtau_dqd)]), "analytic")
    return {"ref_rnea": total(g, tau), "ref_fwd": total(g, tau + fwd),
            "ref_analytic": total(ga, entries), "ref_analytic_vectors": total(ga, vectors)}


def load(spec: str) -> Robot:
    """A benchmark robot (kindsl.bench.robots); `NAME:fixed` with its base fixed."""
    name, _, how = spec.partition(":")
    r = resolve(name).robot
    if how == "fixed" and r.floating:
        r = Robot.build(r.name, r.base, list(r.links[1:]), list(r.joints), params=r.params)
    return r


def pairs(robot: Robot) -> int:
    """(ancestor, descendant) joint pairs, each joint its own ancestor, a floating base's
    six coordinates ancestors of every joint: the O(n d) terms of either method."""
    depth = [0] * (robot.dof + 1)
    for k, j in enumerate(robot.joints):
        depth[k + 1] = depth[robot.link_index(j.parent)] + 1
    return sum(depth) + (6 * robot.dof if robot.floating else 0)


ID_COLUMNS = ("rnea", "id_fwd_q_qd", "ref_rnea", "ref_fwd", "ref_analytic",
              "ref_analytic_vectors", "analytic_est")
FD_COLUMNS = ("aba", "fd_fwd_through_aba", "ltl_and_inverse", "solves", "fd_grid",
              "dense_product")


def main(specs: list[str]) -> None:
    rows = []
    for spec in specs:
        robot = load(spec)
        t0 = time.perf_counter()
        c = counts(robot) | reference_counts(robot)
        # the analytical form at the generator's quality: forward mode's count there,
        # scaled by the two methods' ratio on the reference's footing
        c["analytic_est"] = round(c["id_fwd_q_qd"] * c["ref_analytic"] / c["ref_fwd"])
        c["spec"], c["pairs"] = spec, pairs(robot)
        c["seconds"] = round(time.perf_counter() - t0, 1)
        rows.append(c)
    for cols in (("spec", "n", "pairs", *ID_COLUMNS), ("spec", "n", *FD_COLUMNS)):
        print("| " + " | ".join(cols) + " |")
        print("|" + "---|" * len(cols))
        for c in rows:
            print("| " + " | ".join(str(c[k]) for k in cols) + " |")
        print()
    print(f"code size at {BYTES_PER_OP} B/op: KiB = ops * {BYTES_PER_OP} / 1024; seconds:",
          {c["spec"]: c["seconds"] for c in rows})


if __name__ == "__main__":
    main(sys.argv[1:] or ["ur5", "hyq:fixed", "hyq", "panda", "solo12", "talos"])

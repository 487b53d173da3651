"""Issue 19, a rough figure only: forward-mode ID derivatives (derivatives_ops.py), or
with --analytic the generated inverse_dynamics_derivatives (codegen/derivatives.py),
printed by the C backend, compiled with -O3 -DNDEBUG, timed by a small C loop, and
Pinocchio's computeRNEADerivatives timed from Python (its call overhead included,
so Pinocchio looks slower than it is: compare with the issue's C++ figures).

    PYTHONPATH=src python benchmarks/derivatives_proto.py [--analytic] ur5 [hyq ...]

The compiled function's outputs for one state are checked against the oracle.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pinocchio as pin
from derivatives_ops import forward_mode, load

from kindsl.algorithms.derivatives import rnea_derivatives
from kindsl.algorithms.prepare import prepare
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.codegen.functions import _Builder, coupling_for
from kindsl.ir import Num
from kindsl.ir.function import Function, Output
from kindsl.model import Robot
from kindsl.pinocchio_bridge import PinocchioReference, to_pinocchio

DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "%(header)s"
#define S 1000
#define R 20
static double rnd(void) { return 2.0 * rand() / (double)RAND_MAX - 1.0; }
static double now(void) {
  struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec;
}
static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y);
}
static double q[S][%(n)d], qd[S][%(n)d], qdd[S][%(n)d], bv[S][6], ba[S][6];
static double w[6], tau[%(n)d], dq[%(rows)d * %(n)d], dv[%(rows)d * %(rows)d];
static double m[%(rows)d * %(rows)d], dg[%(rows)d * 3];
static double g[3] = {0.4, -0.3, -9.81}, t[R];
int main(void) {
  double sink = 0;
  srand(1);
  for (int s = 0; s < S; s++) {
    for (int k = 0; k < %(n)d; k++) { q[s][k] = rnd(); qd[s][k] = rnd(); qdd[s][k] = rnd(); }
    for (int k = 0; k < 6; k++) { bv[s][k] = rnd(); ba[s][k] = rnd(); }
  }
  for (int r = -1; r < R; r++) {
    double t0 = now();
    for (int s = 0; s < S; s++) { %(call)s; sink += dq[s %% (%(rows)d * %(n)d)]; }
    if (r >= 0) t[r] = (now() - t0) / S;
  }
  qsort(t, R, sizeof t[0], cmp);
  int s = 0;
  %(call)s;
  for (int k = 0; k < %(n)d; k++) printf("%%.17g %%.17g %%.17g\n", q[0][k], qd[0][k], qdd[0][k]);
  for (int k = 0; k < 6; k++) printf("%%.17g %%.17g\n", bv[0][k], ba[0][k]);
  for (int k = 0; k < %(rows)d * %(n)d; k++) printf("%%.17g\n", dq[k]);
  for (int k = 0; k < %(rows)d * %(rows)d; k++) printf("%%.17g\n", dv[k]);
  fprintf(stderr, "%%.1f %%.1f %%g\n", t[R / 2], t[0], sink);
  return 0;
}
"""


def derivative_function(robot: Robot) -> Function:
    """inverse_dynamics with dtau_dq and dtau_dqd ([base_v; qd] columns) added."""
    n, nb = robot.dof, 6 if robot.floating else 0
    b = _Builder(robot, coupling_for(robot))
    fn = b.id_floating() if robot.floating else b.id_fixed()
    g, tau = fn.graph, fn.roots()
    dq = forward_mode(g, tau, [("q", n)])
    dv = forward_mode(g, tau, [*([("base_v", 6)] if nb else []), ("qd", n)])
    rows = nb + n

    def row_major(vals: list[Num], cols: int) -> tuple[Num, ...]:  # vals: by direction
        return tuple(vals[d * rows + r] for r in range(rows) for d in range(cols))

    outs = [*fn.outputs, Output("dtau_dq", rows, n, row_major(dq, n), "d tau / d q"),
            Output("dtau_dqd", rows, rows, row_major(dv, rows), "d tau / d [base_v; qd]")]
    out = replace(fn, name="id_derivatives", ident="id_derivatives", outputs=outs)
    out.count()
    return out


def analytic_function(robot: Robot) -> Function:
    """The generated inverse_dynamics_derivatives (dtau_dq, dtau_dqd, M[, dtau_dgravity])."""
    return _Builder(robot, coupling_for(robot)).id_derivatives()


def run_c(robot: Robot, fn: Function, tmp: Path) -> tuple[str, str]:
    files = generate_files(robot, "c", GenerateOptions(), functions=[fn])
    for name, text in files.items():
        (tmp / name).write_text(text)
    header = next(k for k in files if k.endswith(".h"))
    prefix = header[:-len("_dynamics.h")]
    args = "q[s], qd[s], qdd[s], bv[s], ba[s], g, w, tau, dq, dv" if robot.floating \
        else "q[s], qd[s], qdd[s], g, tau, dq, dv"
    if fn.name == "inverse_dynamics_derivatives":
        args = "q[s], qd[s], qdd[s], bv[s], ba[s], g, dq, dv, m, dg" if robot.floating \
            else "q[s], qd[s], qdd[s], g, dq, dv, m"
    rows = robot.dof + (6 if robot.floating else 0)
    (tmp / "driver.c").write_text(DRIVER % {"header": header, "n": robot.dof, "rows": rows,
                                            "call": f"{prefix}_{fn.ident}({args})"})
    t0 = time.perf_counter()
    subprocess.run(["gcc", "-O3", "-DNDEBUG", "-o", str(tmp / "driver"), str(tmp / "driver.c"),
                    str(tmp / header.replace(".h", ".c")), "-lm"], check=True)
    print(f"  compile {time.perf_counter() - t0:.1f} s; {header.replace('.h', '.c')} "
          f"{(tmp / header.replace('.h', '.c')).stat().st_size // 1024} KiB of C; "
          f"{(tmp / 'driver').stat().st_size // 1024} KiB driver")
    done = subprocess.run([str(tmp / "driver")], check=True, capture_output=True, text=True)
    return done.stdout, done.stderr


def check(robot: Robot, stdout: str) -> float:
    n, nb = robot.dof, 6 if robot.floating else 0
    lines = [[float(x) for x in ln.split()] for ln in stdout.splitlines()]
    q, qd, qdd = np.array(lines[:n]).T
    bv, ba = np.array(lines[n:n + 6]).T
    rest = np.array([v[0] for v in lines[n + 6:]])
    d = rnea_derivatives(prepare(robot), q, qd, qdd, (0.4, -0.3, -9.81), None, bv, ba)
    rows = nb + n
    got = (rest[:rows * n].reshape(rows, n), rest[rows * n:].reshape(rows, rows))
    return max(float(np.abs(a - b).max() / np.abs(b).max())
               for a, b in zip(got, (d.dtau_dq, d.dtau_dqd), strict=True))


def pinocchio_ns(robot: Robot) -> float:
    pm = to_pinocchio(robot)
    ref = PinocchioReference(pm, (0.4, -0.3, -9.81))
    rng = np.random.default_rng(0)
    n, fl = robot.dof, robot.floating
    states = [(pm.q(rng.uniform(-1, 1, n)),
               pm.v(rng.uniform(-1, 1, n), rng.uniform(-1, 1, 6) if fl else None),
               pm.v(rng.uniform(-1, 1, n), rng.uniform(-1, 1, 6) if fl else None))
              for _ in range(1000)]
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        for st in states:
            pin.computeRNEADerivatives(pm.model, ref.data, *st)
        times.append((time.perf_counter() - t0) / len(states) * 1e9)
    return sorted(times)[len(times) // 2]


def main(specs: list[str]) -> None:
    analytic = "--analytic" in specs
    for spec in [s for s in specs if s != "--analytic"] or ["ur5", "hyq"]:
        robot = load(spec)
        fn = analytic_function(robot) if analytic else derivative_function(robot)
        print(f"{spec}: {fn.counts['total']} operations")
        with tempfile.TemporaryDirectory() as d:
            out, timing = run_c(robot, fn, Path(d))
        median, best, _ = timing.split()
        print(f"  error vs the oracle {check(robot, out):.2g}; ours {median} ns "
              f"(min {best}); Pinocchio from Python {pinocchio_ns(robot):.0f} ns")


if __name__ == "__main__":
    main(sys.argv[1:])

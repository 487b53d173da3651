"""Issue 19, before choosing: the FD derivatives' product -M^-1 [dtau_dq dtau_dqd] as a
C loop, two ways, timed alone (benchmarks/DERIVATIVES.md, "the product loop").

- dense: out = -Minv @ B over Minv's nonzeros, row by row (a row of out accumulated
  in a local array; each nonzero adds a multiple of one of B's rows);
- solve: L^T Z = B, then L X = Z, in place over the nonzeros of the L^T L factor
  (its tree sparsity), each step a multiple of one row of Z added to another;
- solve+: the same with M^-1's joint columns solved too (B's last n columns the
  identity's, negated), so that M^-1 needs no straight-line code of its own.

Both read their operands from arrays filled at a random state (the robot's real M,
so the real sparsity; B random, kv x (n + kv)), compiled with gcc -O3 -DNDEBUG
(the benchmark's flags, no -march=native), checked against NumPy, timed over 1000
calls per pass: the fastest of 30 passes and the median.

    PYTHONPATH=src:benchmarks python benchmarks/fd_product_proto.py ur5 hyq [talos]

With --function, the generated forward_dynamics_derivatives itself instead (C backend,
the same flags, 1000 random states, fastest of 20 passes, one state checked against
the dual-number oracle), with its op counts, code size and build times.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from derivatives_ops import load

from kindsl.algorithms.crba import crba, expanded_parents, ltl
from kindsl.algorithms.derivatives import aba_derivatives
from kindsl.algorithms.prepare import prepare
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.codegen.functions import _Builder, coupling_for

DRIVER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#define R %(rows)d
#define C %(cols)d
#define P 30
#define S 1000
static double now(void) {
  struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec;
}
static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y);
}
static const double A[%(na)d] = {%(a)s};
static const double D[R] = {%(d)s};
static const double B[R * C] = {%(b)s};
__attribute__((noinline)) static void product(const double *restrict prod_a,
    const double *restrict prod_d, const double *restrict prod_in, double *restrict out) {
%(body)s
}
int main(void) {
  static double out[R * C];
  double t[P], sink = 0;
  for (int p = -1; p < P; p++) {
    double t0 = now();
    for (int s = 0; s < S; s++) { product(A, D, B, out); sink += out[s %% (R * C)]; }
    if (p >= 0) t[p] = (now() - t0) / S;
  }
  qsort(t, P, sizeof t[0], cmp);
  product(A, D, B, out);
  for (int k = 0; k < R * C; k++) printf("%%.17g\n", out[k]);
  fprintf(stderr, "%%.1f %%.1f %%g\n", t[0], t[P / 2], sink);
  return 0;
}
"""

DENSE = r"""
  static const unsigned short start[R + 1] = {%(start)s};
  static const unsigned short idx[%(nnz)d] = {%(idx)s};
  for (int r = 0; r < R; ++r) {
    double acc[C];
    for (int c = 0; c < C; ++c) acc[c] = 0.0;
    for (int p = start[r]; p < start[r + 1]; ++p) {
      const double x = prod_a[p];
      const double *row = prod_in + C * idx[p];
      for (int c = 0; c < C; ++c) acc[c] += x * row[c];
    }
    for (int c = 0; c < C; ++c) out[C * r + c] = -acc[c];
  }
"""

SOLVE = r"""
  static const unsigned short start[R + 1] = {%(start)s};
  static const unsigned short idx[%(nnz)d] = {%(idx)s};
  double z[R * C];
  for (int k = 0; k < R * C; ++k) z[k] = prod_in[k];
  for (int k = R - 1; k >= 0; --k) {
    const double d = prod_d[k];
    for (int c = 0; c < C; ++c) z[C * k + c] *= d;
    for (int p = start[k]; p < start[k + 1]; ++p) {
      const double x = prod_a[p];
      const int i = idx[p];
      for (int c = 0; c < C; ++c) z[C * i + c] -= x * z[C * k + c];
    }
  }
  for (int k = 0; k < R; ++k) {
    for (int p = start[k]; p < start[k + 1]; ++p) {
      const double x = prod_a[p];
      const int j = idx[p];
      for (int c = 0; c < C; ++c) z[C * k + c] -= x * z[C * j + c];
    }
    const double d = prod_d[k];
    for (int c = 0; c < C; ++c) z[C * k + c] *= d;
    for (int c = 0; c < C; ++c) out[C * k + c] = -z[C * k + c];
  }
"""


def _table(m: np.ndarray, lower: bool) -> tuple[list[int], list[int], list[float]]:
    """Row starts, column indices and values of m's nonzeros (lower: strictly below the
    diagonal only)."""
    start, idx, vals = [0], [], []
    for r in range(len(m)):
        for c in range(r if lower else len(m)):
            if m[r, c] != 0.0:
                idx.append(c)
                vals.append(float(m[r, c]))
        start.append(len(idx))
    return start, idx, vals


def _join(xs: list[float] | list[int]) -> str:
    return ", ".join(str(x) if isinstance(x, int) else repr(float(x)) for x in xs)


def run(spec: str, how: str, tmp: Path) -> tuple[float, float, float, int]:
    """(fastest ns, median ns, error vs NumPy, multiply-adds) of one form for a robot."""
    robot = load(spec)
    md = prepare(robot)
    rng = np.random.default_rng(0)
    m = crba(md, rng.uniform(-1, 1, robot.dof))
    lam = expanded_parents(md)
    lo = ltl(m, lam)
    kv = len(m)
    cols = robot.dof + kv
    b = rng.uniform(-1, 1, (kv, cols))
    if how == "solve+":
        b = np.hstack([b, -np.eye(kv)[:, kv - robot.dof:]])
        cols += robot.dof
    if how == "dense":
        # M^-1's zeros: the tree's (a fixed base's separate branches)
        minv = np.where(_structural(lam), np.linalg.inv(m), 0.0)
        start, idx, vals = _table(minv, lower=False)
        body, madds = DENSE, len(idx) * cols
    else:
        start, idx, vals = _table(lo, lower=True)
        body, madds = SOLVE, 2 * len(idx) * cols + kv * cols
    src = DRIVER % {"rows": kv, "cols": cols, "na": max(1, len(vals)), "a": _join(vals or [0.0]),
                    "d": _join([1.0 / lo[k, k] for k in range(kv)]),
                    "b": _join(list(b.ravel())),
                    "body": body % {"start": _join(start), "nnz": max(1, len(idx)),
                                    "idx": _join(idx or [0])}}
    (tmp / f"{how}.c").write_text(src)
    exe = tmp / how
    subprocess.run(["gcc", "-O3", "-DNDEBUG", "-o", str(exe), str(tmp / f"{how}.c")],
                   check=True)
    done = subprocess.run([str(exe)], check=True, capture_output=True, text=True)
    got = np.array([float(x) for x in done.stdout.split()]).reshape(kv, cols)
    want = -np.linalg.solve(m, b)
    err = float(np.abs(got - want).max() / np.abs(want).max())
    best, median, _ = done.stderr.split()
    return float(best), float(median), err, madds


def _structural(lam: tuple[int, ...]) -> np.ndarray:
    """Where M^-1 = L^-1 L^-T can be nonzero: rows i, j with a common ancestor (each
    coordinate its own ancestor)."""
    n = len(lam)
    anc = []
    for k in range(n):
        s, j = set(), k
        while j >= 0:
            s.add(j)
            j = lam[j]
        anc.append(s)
    return np.array([[bool(anc[i] & anc[j]) for j in range(n)] for i in range(n)])


TIMER = r"""
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "%(header)s"
#define S 1000
#define P 20
static double rnd(void) { return 2.0 * rand() / (double)RAND_MAX - 1.0; }
static double now(void) {
  struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec * 1e9 + t.tv_nsec;
}
static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y);
}
static double q[S][%(n)d], qd[S][%(n)d], tau[S][%(n)d], bv[S][6];
static double acc[%(kv)d], dq[%(kv)d * %(n)d], dv[%(kv)d * %(kv)d], dt[%(kv)d * %(n)d];
static double g[3] = {0.4, -0.3, -9.81}, t[P];
int main(void) {
  double sink = 0;
  srand(1);
  for (int s = 0; s < S; s++) {
    for (int k = 0; k < %(n)d; k++) { q[s][k] = rnd(); qd[s][k] = rnd(); tau[s][k] = 5 * rnd(); }
    for (int k = 0; k < 6; k++) bv[s][k] = rnd();
  }
  for (int p = -1; p < P; p++) {
    double t0 = now();
    for (int s = 0; s < S; s++) { %(call)s; sink += dq[s %% (%(kv)d * %(n)d)]; }
    if (p >= 0) t[p] = (now() - t0) / S;
  }
  qsort(t, P, sizeof t[0], cmp);
  int s = 0;
  %(call)s;
  for (int k = 0; k < %(n)d; k++) printf("%%.17g %%.17g %%.17g\n", q[0][k], qd[0][k], tau[0][k]);
  for (int k = 0; k < 6; k++) printf("%%.17g\n", bv[0][k]);
  for (int k = 0; k < %(kv)d; k++) printf("%%.17g\n", acc[k]);
  for (int k = 0; k < %(kv)d * %(n)d; k++) printf("%%.17g\n", dq[k]);
  for (int k = 0; k < %(kv)d * %(kv)d; k++) printf("%%.17g\n", dv[k]);
  for (int k = 0; k < %(kv)d * %(n)d; k++) printf("%%.17g\n", dt[k]);
  fprintf(stderr, "%%.1f %%.1f %%g\n", t[0], t[P / 2], sink);
  return 0;
}
"""


def time_function(spec: str, tmp: Path) -> None:
    """The generated forward_dynamics_derivatives of a robot, timed and checked."""
    robot = load(spec)
    n, kv = robot.dof, robot.dof + (6 if robot.floating else 0)
    t0 = time.perf_counter()
    fn = _Builder(robot, coupling_for(robot)).fd_derivatives()
    files = generate_files(robot, "c", GenerateOptions(requests=()), functions=[fn])
    t_gen = time.perf_counter() - t0
    for name, text in files.items():
        (tmp / name).write_text(text)
    header = next(k for k in files if k.endswith("_dynamics.h"))
    prefix = header[:-len("_dynamics.h")]
    outs = "acc, acc + 6, dq, dv, dt" if robot.floating else "acc, dq, dv, dt"
    args = f"q[s], qd[s], {'bv[s], ' if robot.floating else ''}tau[s], g, {outs}"
    (tmp / "timer.c").write_text(TIMER % {"header": header, "n": n, "kv": kv,
                                         "call": f"{prefix}_forward_dynamics_derivatives({args})"})
    source = tmp / header.replace(".h", ".c")
    t0 = time.perf_counter()
    subprocess.run(["gcc", "-O3", "-DNDEBUG", "-c", "-o", str(tmp / "fd.o"), str(source)],
                   check=True)
    t_cc = time.perf_counter() - t0
    subprocess.run(["gcc", "-O3", "-DNDEBUG", "-o", str(tmp / "timer"), str(tmp / "timer.c"),
                    str(tmp / "fd.o"), "-lm"], check=True)
    done = subprocess.run([str(tmp / "timer")], check=True, capture_output=True, text=True)
    vals = [[float(x) for x in ln.split()] for ln in done.stdout.splitlines()]
    q, qd, tau = np.array(vals[:n]).T
    rest = np.array([v[0] for v in vals[n:]])
    bv, rest = rest[:6], rest[6:]
    d = aba_derivatives(prepare(robot), q, qd, tau, (0.4, -0.3, -9.81), None,
                        bv if robot.floating else None)
    err = 0.0
    for want in (d.qdd, d.dqdd_dq, d.dqdd_dqd, d.dqdd_dtau):
        got, rest = rest[:want.size].reshape(want.shape), rest[want.size:]
        err = max(err, float(np.abs(got - want).max() / np.abs(want).max()))
    best, median, _ = done.stderr.split()
    c = fn.counts
    size = subprocess.run(["size", str(tmp / "fd.o")], check=True, capture_output=True,
                          text=True).stdout.splitlines()[1].split()[0]
    print(f"{spec:8s} fastest {float(best):9.1f} ns  median {float(median):9.1f} ns  "
          f"{c['total']} ops ({c['mul']} mul, {c['add']} add), text {int(size) // 1024} KiB, "
          f"C {source.stat().st_size // 1024} KiB; trace+print {t_gen:.1f} s, gcc -O3 "
          f"{t_cc:.1f} s; error {err:.1g}")


def main(specs: list[str]) -> None:
    function = "--function" in specs
    specs = [s for s in specs if s != "--function"] or ["ur5", "hyq"]
    with tempfile.TemporaryDirectory() as d:
        for spec in specs:
            if function:
                time_function(spec, Path(d))
                continue
            for how in ("dense", "solve", "solve+"):
                best, median, err, madds = run(spec, how, Path(d))
                print(f"{spec:8s} {how:6s} {madds:7d} mul-adds  fastest {best:8.1f} ns  "
                      f"median {median:8.1f} ns  error {err:.1g}")


if __name__ == "__main__":
    main(sys.argv[1:])

"""Python benchmark: kindsl.compile (and the pure-NumPy module) against Pinocchio's Python.

For each robot: one state per call (N = 1, a loop in Python, as a controller or a
notebook calls), and a batch of N states (default 10^5): one call of ours, looped
in C with the GIL released, against Pinocchio's Python loop over the states. The
outputs are checked against Pinocchio's on the first states before anything is timed.

    python -m kindsl.bench.python_bench [hyq talos ...] [--states N] [--markdown FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

ALGORITHMS = ("inverse_dynamics", "joint_space_inertia", "forward_dynamics",
              "inverse_dynamics_derivatives", "forward_dynamics_derivatives")
# Pinocchio's function for each, and the state it reads after q and v (None: q only).
PINOCCHIO = {"inverse_dynamics": ("rnea", "pin_a"), "joint_space_inertia": ("crba", None),
             "forward_dynamics": ("aba", "pin_tau"),
             "inverse_dynamics_derivatives": ("computeRNEADerivatives", "pin_a"),
             "forward_dynamics_derivatives": ("computeABADerivatives", "pin_tau")}
# The derivatives compared with the three matrices Pinocchio returns (in kindsl order):
# (our output's index, whether with the joint columns only: of a q derivative, without
# the base pose's, and of Minv, without the unactuated base's).
COMPARED = {"inverse_dynamics_derivatives": ((0, True), (1, False), (2, False)),
            "forward_dynamics_derivatives": ((-3, True), (-2, False), (-1, True))}
DEFAULT_ROBOTS = ("hyq", "talos")


@dataclass
class Row:
    robot: str
    dof: int
    algorithm: str
    times: dict[str, dict[str, float]] = field(default_factory=dict)  # who -> {"1", "N"} s


def _best(fn: Callable[[], Any], reps: int, clock: Callable[[], float] = time.process_time
          ) -> float:
    """The shortest of `reps` runs: CPU time of this process by default (robust to other
    load on the machine; one thread), wall-clock time for the threaded runs."""
    best = float("inf")
    for _ in range(reps):
        t = clock()
        fn()
        best = min(best, clock() - t)
    return best


class Case:
    """One robot: our modules, Pinocchio's model and data, and the states in both forms."""

    def __init__(self, spec: str, count: int, cache: Path | None) -> None:
        import pinocchio as pin

        import kindsl
        from kindsl.bench.robots import resolve
        from kindsl.bench.states import random_states
        from kindsl.pinocchio_bridge import to_pinocchio

        self.pin = pin
        br = resolve(spec)
        self.label, self.robot = br.label, br.robot
        self.pm = to_pinocchio(self.robot)
        self.data = self.pm.model.createData()
        self.st = random_states(self.robot, self.pm, count, seed=0)
        # the derivative functions (opt-in) are among the timed ones
        self.mods: dict[str, ModuleType] = {
            "kindsl": kindsl.compile(self.robot, defaults=False, derivatives=True, cache=cache),
            "kindsl-numpy": kindsl.compile(self.robot, defaults=False, derivatives=True,
                                           backend="python", cache=cache)}

        self.pm.set_gravity((0.0, 0.0, -9.81))  # world; ours get it in base coordinates

    def pinocchio_loop(self, algo: str, count: int) -> Callable[[], Any]:
        """Pinocchio's Python loop over the first `count` states (arguments made beforehand,
        as for ours)."""
        m, d, s = self.pm.model, self.data, self.st
        name, third = PINOCCHIO[algo]
        fn = getattr(self.pin, name)
        x = None if third is None else getattr(s, third)
        calls = [(m, d, s.pin_q[i]) if x is None else (m, d, s.pin_q[i], s.pin_v[i], x[i])
                 for i in range(count)]
        return lambda: [fn(*c) for c in calls]

    def pinocchio(self, algo: str, i: int) -> Any:
        """Pinocchio's result on state i, copied out of its Data (a tuple: each)."""
        out = self.pinocchio_loop(algo, i + 1)()[i]
        return tuple(x.copy() for x in out) if isinstance(out, tuple) else out.copy()

    def args(self, algo: str, rows: slice | int) -> tuple[list[Any], dict[str, Any]]:
        """Our arguments for the states `rows` (an index: one state)."""
        s, fl = self.st, self.robot.floating
        kw: dict[str, Any] = {}
        if algo == "joint_space_inertia":
            return [s.q[rows]], kw
        kw["gravity"] = s.gravity[rows]
        if fl:
            kw["base_velocity"] = s.base_v[rows]
        if algo.startswith("inverse_dynamics"):
            if fl:
                kw["base_acceleration"] = s.base_a[rows]
            return [s.q[rows], s.qd[rows], s.qdd[rows]], kw
        return [s.q[rows], s.qd[rows], s.tau[rows]], kw

    def ours(self, who: str, algo: str, rows: slice | int) -> Any:
        a, kw = self.args(algo, rows)
        return getattr(self.mods[who], algo)(*a, **kw)

    def ours_loop(self, who: str, algo: str, count: int) -> Callable[[], Any]:
        """Our Python loop over the first `count` states, like Pinocchio's."""
        fn = getattr(self.mods[who], algo)
        calls = [self.args(algo, i) for i in range(count)]
        return lambda: [fn(*a, **kw) for a, kw in calls]

    def batch(self, who: str, algo: str, count: int, reuse: bool = False) -> Callable[[], Any]:
        """One call on `count` states; `reuse`: into preallocated outputs (out=), as
        Pinocchio's loop writes into its Data."""
        a, kw = self.args(algo, slice(0, count))
        fn = getattr(self.mods[who], algo)
        if reuse:
            first = fn(*a, **kw)
            kw["out"] = tuple(np.empty_like(x) for x in first) if isinstance(first, tuple) \
                else np.empty_like(first)
        return lambda: fn(*a, **kw)

    def check(self, algo: str, states: int = 10) -> None:
        """Ours (both modules, batched) equal Pinocchio's on the first states."""
        fl = self.robot.floating
        for who in self.mods:
            got = self.ours(who, algo, slice(0, states))
            for i in range(states):
                want = self.pinocchio(algo, i)
                for g, mine in self._pairs(algo, got, i, want, fl):
                    err = float(np.max(np.abs(g - mine))) / max(1.0, float(np.max(np.abs(mine))))
                    if err > 1e-8:
                        raise AssertionError(f"{self.label} {algo} ({who}) differs from "
                                             f"Pinocchio on state {i}: relative error {err:.3g}")

    def _pairs(self, algo: str, got: Any, i: int, want: Any, fl: bool
               ) -> list[tuple[np.ndarray, np.ndarray]]:
        """(ours on state i, Pinocchio's in our layout) for each output compared."""
        if algo in COMPARED:
            nb = 6 if fl else 0
            return [(got[k][i], self.pm.matrix(w)[:, nb if joints_only else 0:])
                    for (k, joints_only), w in zip(COMPARED[algo], want, strict=True)]
        if algo == "joint_space_inertia":
            return [(got[i], self.pm.matrix(np.triu(want) + np.triu(want, 1).T))]
        base, joints = self.pm.split(want)
        mine = np.concatenate([base, joints]) if fl and base is not None else joints
        return [(np.concatenate([got[0][i], got[1][i]]) if fl else got[i], mine)]


def run(specs: Sequence[str], count: int, single: int, cache: Path | None,
        log: Callable[[str], None]) -> list[Row]:
    rows = []
    for spec in specs:
        log(f"{spec}: compiling and drawing {count} states")
        case = Case(spec, count, cache)
        threads = case.mods["kindsl"].THREADS
        for algo in ALGORITHMS:
            case.check(algo)
            row = Row(case.label, case.robot.dof, algo)
            n1 = min(single, count)
            for who in case.mods:
                k = n1 if who == "kindsl" else max(1, n1 // 10)
                t1 = _best(case.ours_loop(who, algo, k), 3) / k
                if who == "kindsl":
                    case.mods[who].set_threads(1)
                    row.times["kindsl-1thread"] = {"1": t1,
                                                   "N": _best(case.batch(who, algo, count), 3)}
                    row.times["kindsl-1thread-out"] = {
                        "1": t1, "N": _best(case.batch(who, algo, count, True), 3)}
                    case.mods[who].set_threads(threads)
                    row.times["kindsl-out"] = {
                        "1": t1, "N": _best(case.batch(who, algo, count, True), 3,
                                            time.perf_counter)}
                tn = _best(case.batch(who, algo, count), 3)
                row.times[who] = {"1": t1, "N": tn}
            t1 = _best(case.pinocchio_loop(algo, n1), 3) / n1
            # best of 3 as ours: one run of a second-long loop took the load of the
            # moment (talos's ID batch: 486 ms in one make bench, 755 ms in the next)
            tn = _best(case.pinocchio_loop(algo, count), 3)
            row.times["pinocchio"] = {"1": t1, "N": tn}
            log(f"  {algo}: " + ", ".join(f"{w} {t['1'] * 1e6:.2f} us/call, N: {t['N']:.3f} s"
                                          for w, t in row.times.items()))
            rows.append(row)
    return rows


def markdown(rows: list[Row], count: int, threads: int) -> str:
    lines = [f"Python API. N = 1: a Python loop calling one state at a time (µs per call). "
             f"N = {count}: one call of ours on the whole batch, returning new arrays or "
             f"filling preallocated ones (out=), on 1 or {threads} threads, against "
             "Pinocchio's Python loop over the states (ms for all). Speed-up: Pinocchio's "
             "time over kindsl's (one thread; batched: out=). CPU time of the process, "
             f"except the {threads}-thread column (wall clock); each time the best of 3 "
             "runs. Pinocchio's Python module calls the wheel's precompiled algorithms, "
             "whose crba is 9-43% slower than the same code built with the C++ "
             "benchmark's flags (benchmarks/README.md): the M rows flatter us by that "
             "much.", "",
             "| robot | DoF | function | kindsl | NumPy | Pinocchio | speed-up "
             f"| kindsl | kindsl out= | kindsl out=, {threads} threads | NumPy | Pinocchio "
             "| speed-up |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
             "| | | | N=1 µs | N=1 µs | N=1 µs | N=1 | all, ms | all, ms | all, ms | all, ms "
             "| all, ms | all |"]
    for r in rows:
        t = r.times
        k1, kn, ko, kt = t["kindsl"]["1"], t["kindsl-1thread"]["N"], \
            t["kindsl-1thread-out"]["N"], t["kindsl-out"]["N"]
        npy, p = t["kindsl-numpy"], t["pinocchio"]
        lines.append(
            f"| {r.robot} | {r.dof} | {r.algorithm} | {k1 * 1e6:.2f} | {npy['1'] * 1e6:.1f} | "
            f"{p['1'] * 1e6:.2f} | {p['1'] / k1:.1f}x | {kn * 1e3:.1f} | {ko * 1e3:.1f} | "
            f"{kt * 1e3:.1f} | {npy['N'] * 1e3:.0f} | {p['N'] * 1e3:.0f} | {p['N'] / ko:.1f}x |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m kindsl.bench.python_bench",
                                 description=__doc__.split("\n\n")[0] if __doc__ else None)
    ap.add_argument("robots", nargs="*", default=list(DEFAULT_ROBOTS),
                    help="bench specs (kindsl bench's names, files, chain-N, tree-N)")
    ap.add_argument("--states", type=int, default=100_000, help="batch size N (default 1e5)")
    ap.add_argument("--single", type=int, default=2000,
                    help="calls timed one state at a time (default 2000)")
    ap.add_argument("--cache", metavar="DIR", help="kindsl.compile's cache (default its own)")
    ap.add_argument("--markdown", metavar="FILE", help="write the table to FILE")
    ap.add_argument("--json", metavar="FILE", help="write the times (seconds) as JSON")
    args = ap.parse_args(argv)
    from kindsl.bench.extras import missing_extra

    problem = missing_extra()
    if problem:
        print(f"python_bench: error: {problem}", file=sys.stderr)
        return 2
    if args.states < 10 or args.single < 1:
        print("python_bench: error: --states must be at least 10, --single at least 1",
              file=sys.stderr)
        return 2
    rows = run(args.robots, args.states, args.single,
               Path(args.cache) if args.cache else None,
               lambda m: print(m, file=sys.stderr, flush=True))
    import os

    text = markdown(rows, args.states, min(os.cpu_count() or 1, 8))
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text + "\n", encoding="utf-8")
    if args.json:
        Path(args.json).write_text(json.dumps([r.__dict__ for r in rows], indent=1) + "\n",
                                   encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

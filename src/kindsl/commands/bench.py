"""`kindsl bench MODEL...`: our generated code against Pinocchio, checked, then timed."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    from kindsl.bench.codegen import ALGORITHMS
    from kindsl.bench.robots import DEFAULT_SPECS

    p = subparsers.add_parser(
        "bench", help="benchmark the generated code against Pinocchio",
        description="For each robot: generate C and C++ code, build one timing program with "
                    "Pinocchio's C++ (CMake, from the pin wheel), check that every output "
                    "equals Pinocchio's on the same random states, then time inverse "
                    "dynamics, the inertia matrix, forward dynamics, forward kinematics, a "
                    "Jacobian and the derivatives of inverse and forward dynamics. Prints a "
                    "Markdown table.",
        epilog="MODEL: a .kindsl/.urdf file, chain-N or tree-N (synthetic), or a name: "
               + ", ".join(DEFAULT_SPECS[:9]) + ". Without MODEL: all of " + " ".join(
                   DEFAULT_SPECS) + ".")
    p.add_argument("models", nargs="*", metavar="MODEL", help="robots (default: all)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON")
    p.add_argument("--plot", metavar="FILE", help="write a PNG: time of 1e5 calls against DoF")
    p.add_argument("--markdown", metavar="FILE", help="write the Markdown table to FILE")
    p.add_argument("--results", metavar="FILE",
                   help="write the README's benchmark section (e.g. benchmarks/RESULTS.md)")
    p.add_argument("--quick", action="store_true",
                   help="100 states, 5 repetitions, no -march=native build (a smoke run)")
    p.add_argument("--states", type=int, default=None, help="random states (default 1000)")
    p.add_argument("--reps", type=int, default=None, help="timed passes (default 20)")
    p.add_argument("--rounds", type=int, default=None,
                   help="runs of each robot's program, all robots once per round; the table "
                        "takes each robot's run where Pinocchio was fastest (default 5; 1 "
                        "with --quick)")
    p.add_argument("--functions", metavar="LIST",
                   help=f"time only these, comma-separated, of {', '.join(ALGORITHMS)} "
                        "(default all); Pinocchio's side is compiled for these only")
    p.add_argument("--no-native", action="store_true", help="skip the -march=native build")
    p.add_argument("--no-c", action="store_true", help="skip the C backend")
    p.add_argument("--compile-timeout", type=float, default=300.0, metavar="S",
                   help="give up on a generated file that takes longer to compile (default "
                        "300 s); its function is reported as not built")
    p.add_argument("--max-ops", type=int, default=120_000, metavar="N",
                   help="do not compile generated functions of more operations (default "
                        "120000: GCC takes minutes on them); reported as not built")
    p.add_argument("-j", "--jobs", type=int, default=2, help="parallel compiles (default 2)")
    p.add_argument("--out", metavar="DIR", default="bench-out",
                   help="work folder, kept between runs (default bench-out)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from kindsl.bench.extras import NEEDED, missing_extra

    problem = missing_extra((*NEEDED, "matplotlib") if args.plot else NEEDED)
    if problem:
        print(f"kindsl bench: error: {problem}", file=sys.stderr)
        return 2
    from kindsl.bench import report
    from kindsl.bench.build import BuildError
    from kindsl.bench.codegen import ALGORITHMS
    from kindsl.bench.driver import BenchOptions, run_bench
    from kindsl.bench.robots import DEFAULT_SPECS

    specs = list(args.models) or list(DEFAULT_SPECS)
    states = args.states if args.states is not None else (100 if args.quick else 1000)
    reps = args.reps if args.reps is not None else (5 if args.quick else 20)
    rounds = args.rounds if args.rounds is not None else (1 if args.quick else 5)
    if states < 1 or reps < 1 or rounds < 1:
        print("kindsl bench: error: --states, --reps and --rounds must be at least 1",
              file=sys.stderr)
        return 2
    algorithms = _functions(args.functions)
    if algorithms is None:
        print(f"kindsl bench: error: --functions '{args.functions}': give a comma-separated "
              f"list of {', '.join(ALGORITHMS)}", file=sys.stderr)
        return 2
    impls = ["cpp"]
    if not args.no_c:
        impls.append("c")
    if not (args.no_native or args.quick):
        impls.append("cpp-native")
    opts = BenchOptions(states=states, reps=reps, rounds=rounds, out_dir=Path(args.out),
                        impls=tuple(impls), algorithms=algorithms,
                        jobs=max(1, args.jobs), compile_timeout=args.compile_timeout,
                        max_ops=args.max_ops)
    try:
        summary = run_bench(specs, opts, lambda m: print(m, file=sys.stderr, flush=True))
    except BuildError as e:
        print(f"kindsl bench: error: {e}", file=sys.stderr)
        return 1
    text = report.markdown(summary)
    print(text)
    if args.markdown:
        Path(args.markdown).write_text(text + "\n", encoding="utf-8")
    if args.results:
        cmd = "make bench" if not args.models else "kindsl bench " + " ".join(args.models)
        plot = ""
        if args.plot:  # as the README (at the repository's root) links it
            plot = os.path.relpath(Path(args.plot).resolve(), Path.cwd())
        Path(args.results).write_text(report.results_markdown(summary, cmd, plot) + "\n",
                                      encoding="utf-8")
    if args.json:
        report.write_json(summary, Path(args.json))
    if args.plot:
        report.plot(summary, Path(args.plot))
    failed = [(r["robot"], a, i) for r in summary["robots"] for a, f in r["functions"].items()
              for i, c in f["check"].items() if not c["ok"]]
    failed += [(r["robot"], "run", r["error"]) for r in summary["robots"] if r["error"]]
    for robot, alg, impl in failed:
        print(f"kindsl bench: {robot} {alg} {impl}: does not match Pinocchio or was not built; "
              "no speed reported", file=sys.stderr)
    return 1 if failed else 0


def _functions(text: str | None) -> tuple[str, ...] | None:
    """--functions' names in table order (all without it), or None where one is unknown."""
    from kindsl.bench.codegen import ALGORITHMS

    if text is None:
        return ALGORITHMS
    names = {n.strip() for n in text.split(",")}
    if not names <= set(ALGORITHMS):
        return None
    return tuple(a for a in ALGORITHMS if a in names)

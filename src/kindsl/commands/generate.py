"""`kindsl generate MODEL --target c|cpp -o DIR`: straight-line dynamics code for one robot."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from kindsl.commands._options import add_model_options, load_options_from_args


def register(subparsers: Any) -> None:
    from kindsl.codegen.functions import DENSE_MAX_COORDS

    p = subparsers.add_parser(
        "generate", help="generate C or C++ dynamics code for a robot",
        description="Trace the robot's dynamics into straight-line code: inverse dynamics, "
                    "gravity and Coriolis terms, the joint-space inertia matrix, its L^T L "
                    "factor and inverse, forward dynamics, forward kinematics, and the "
                    "transforms and Jacobians relative to the base of every link and of every "
                    "leaf frame (a tool, a foot: no link below it), and those asked for; "
                    "with --derivatives, the derivatives of inverse and forward dynamics.")
    p.add_argument("model", help=".kindsl or .urdf file")
    p.add_argument("--target", choices=("c", "cpp", "python", "octave"), default="c",
                   help="language (default c): C99, C++17, pure-NumPy Python, Octave/MATLAB")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="output folder (created); it holds one generation: files of another "
                        "target or robot there are refused by name, unless --force")
    p.add_argument("--dtdsl", metavar="FILE", help="a .dtdsl file naming transforms and Jacobians")
    p.add_argument("--transform", action="append", default=[], metavar="A:B",
                   help="generate A_T_B (B coordinates to A); repeatable")
    p.add_argument("--jacobian", action="append", default=[], metavar="A:B",
                   help="generate A_J_B (frame B's origin, in A); repeatable")
    p.add_argument("--only-requested", action="store_true",
                   help="only the transforms and Jacobians that --dtdsl, --transform and "
                        "--jacobian ask for, not the defaults")
    p.add_argument("--derivatives", action="store_true",
                   help="also the partial derivatives of inverse and forward dynamics "
                        "(inverse_dynamics_derivatives, forward_dynamics_derivatives and "
                        f"their _fext forms; up to {DENSE_MAX_COORDS} coordinates): O(n^2) "
                        "outputs, most of the code and of its compile time, so off by "
                        "default")
    p.add_argument("--float", action="store_true", help="C: use float instead of double")
    p.add_argument("--no-pairs", action="store_true",
                   help="C, C++: scalar code only, no mirrored limbs computed two at a "
                        "time (easier to read; the same results, bit for bit)")
    p.add_argument("--no-loops", action="store_true",
                   help="C, C++: a large M's dot products as straight-line code too, not "
                        "a loop (the same results, bit for bit)")
    p.add_argument("--stats", action="store_true",
                   help="print each function's operation counts")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="--stats output: a table or JSON {function: {kind: count}}")
    p.add_argument("--force", action="store_true",
                   help="replace files in DIR that kindsl did not write, and remove the code "
                        "an earlier generation left there that this one does not write "
                        "(never follows a symbolic link)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress display, no list of the files written")
    add_model_options(p)
    p.set_defaults(func=run)


def _error(msg: str) -> int:
    print(f"kindsl generate: error: {msg}", file=sys.stderr)
    return 2


def _requests(args: argparse.Namespace, robot: Any) -> tuple[Any, ...] | None:
    """The defaults (unless --only-requested), then --dtdsl's, --transform's and
    --jacobian's pairs."""
    from kindsl.codegen.functions import Request, with_defaults
    from kindsl.diagnostics import KindslError

    out: list[Request] = []
    if args.dtdsl:
        from kindsl.dsl import load_dtdsl

        spec, diags = load_dtdsl(Path(args.dtdsl), robot)
        if spec is None:
            raise KindslError(diags)
        out += [Request("transform", t.base, t.target) for t in spec.transforms]
        out += [Request("jacobian", t.base, t.target) for t in spec.jacobians]
    for kind, items in (("transform", args.transform), ("jacobian", args.jacobian)):
        for item in items:
            a, sep, b = item.partition(":")
            if not sep or not a or not b:
                raise ValueError(f"--{kind} '{item}': expected A:B (two frame names)")
            out.append(Request(kind, a, b))
    return with_defaults(robot, out, not args.only_requested)


def big_model_note(robot: Any, default_requests: bool, derivatives: bool = False) -> str:
    """What a big model's code leaves out (kindsl.codegen.functions' size limits), or ''."""
    from kindsl.codegen.functions import (
        DEFAULT_REQUESTS_UP_TO,
        DENSE_MAX_COORDS,
        dense_skipped,
    )

    left = []
    if dense_skipped(robot):
        nor = (", nor inverse_dynamics_derivatives and forward_dynamics_derivatives "
               "(O(n^2) outputs)," if derivatives else "")
        left.append(f"above {DENSE_MAX_COORDS} coordinates inertia_factor and "
                    f"inertia_inverse are not generated (O(n^3) code){nor} and forward "
                    "dynamics is by the articulated-body algorithm")
    if default_requests and robot.dof > DEFAULT_REQUESTS_UP_TO:
        left.append(f"above {DEFAULT_REQUESTS_UP_TO} joints the default transforms and "
                    "Jacobians are the leaf links' and leaf frames' only (ask for others "
                    "with --transform, --jacobian or --dtdsl)")
    if not left:
        return ""
    return f"robot {robot.name} has {robot.dof} joints: " + "; ".join(left)


def stats_table(counts: dict[str, dict[str, int]]) -> str:
    """One row of op counts per function."""
    from kindsl.ir.counts import TOTAL_KINDS

    kinds = [*TOTAL_KINDS, "total", "neg"]
    width = max(len(name) for name in counts)
    lines = [f"{'function':<{width}}  " + " ".join(f"{k:>7}" for k in kinds)]
    for name, c in counts.items():
        lines.append(f"{name:<{width}}  " + " ".join(f"{c[k]:>7}" for k in kinds))
    return "\n".join(lines)


def _report(done: Any, args: argparse.Namespace) -> None:
    """Which files were written and removed (on stderr when stdout holds the --stats)."""
    out = sys.stderr if args.stats else sys.stdout
    print(f"wrote {len(done.written)} files to {args.output}", file=out)
    if not args.quiet:
        for p in done.written:
            print(f"  {p.name}", file=out)
    if done.removed:
        print(f"removed {len(done.removed)} files an earlier generation left (--force): "
              + ", ".join(p.name for p in done.removed), file=out)


def _settings(args: argparse.Namespace) -> dict[str, Any]:
    """The backend options the flags set (kindsl.backends.config: each backend's Config)."""
    flags = {"scalar": "float" if args.float else None,
             "pairs": False if args.no_pairs else None,
             "loops": False if args.no_loops else None}
    return {k: v for k, v in flags.items() if v is not None}


def run(args: argparse.Namespace) -> int:
    from kindsl.backends.common import GenerateOptions, generate_files
    from kindsl.backends.config import ConfigError, config_for
    from kindsl.codegen.functions import build_functions, count_functions
    from kindsl.diagnostics import KindslError
    from kindsl.loader import load
    from kindsl.outputs import OutputError, write_folder
    from kindsl.progress import Progress

    if not args.output and not args.stats:
        return _error("give an output folder (-o DIR) or --stats")
    try:  # the backend's Config refuses the options it does not have
        config = config_for(args.target, **_settings(args))
    except ConfigError as e:
        return _error(str(e))
    robot = load(args.model, load_options_from_args(args))  # KindslError: reported by the CLI
    try:
        requests = _requests(args, robot)
    except ValueError as e:
        return _error(str(e))
    note = big_model_note(robot, not args.only_requested, args.derivatives)
    if note:
        print(f"kindsl generate: note: {note}", file=sys.stderr)
    progress = Progress(not args.quiet)
    try:
        files = None
        if not args.output:  # counts only: no graph kept
            counts = count_functions(robot, requests, progress, args.derivatives)
        else:
            functions = build_functions(robot, requests, progress, args.derivatives)
            counts = {f.name: f.counts for f in functions}
            options = GenerateOptions(requests=requests, model_path=args.model,
                                      config=config, derivatives=args.derivatives)
            files = generate_files(robot, args.target, options, progress, functions)
    except ValueError as e:  # a request the generator cannot make: a message
        progress.done()
        return _error(str(e))
    except KindslError:
        progress.done()
        raise
    progress.done()
    if files is not None:
        try:
            done = write_folder(files, Path(args.output), args.force)
        except OutputError as e:
            return _error(str(e))
        _report(done, args)
    if args.stats:
        if args.format == "json":
            json.dump(counts, sys.stdout, indent=1)
            sys.stdout.write("\n")
        else:
            print(stats_table(counts))
    return 0

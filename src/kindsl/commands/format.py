"""`kindsl format FILE`: the canonical KinDSL text of a model."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from kindsl.commands._common import load_model, print_diagnostics
from kindsl.commands._options import add_model_options, load_options_from_args
from kindsl.io.kindsl_printer import to_kindsl


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "format", help="print the canonical KinDSL text of a model",
        description="Print the model as canonical KinDSL: one block per link in tree order, "
                    "then the joints; inertia in the link frame about its origin. Reading "
                    "the output back gives the same model.")
    p.add_argument("file", metavar="FILE", help=".kindsl or .urdf model")
    p.add_argument("-o", "--output", metavar="OUT", help="write to OUT instead of stdout")
    add_model_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    robot, diags = load_model(args.file, load_options_from_args(args))
    print_diagnostics(diags)
    if robot is None:
        return 1
    text = to_kindsl(robot)
    if args.output:
        out = Path(args.output)
        tmp = out.with_name(out.name + ".tmp")
        try:
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(out)  # never a half-written output
        except OSError as e:
            print(f"kindsl format: error: cannot write {out}: {e.strerror or e}",
                  file=sys.stderr)
            return 1
    else:
        sys.stdout.write(text)
    return 0

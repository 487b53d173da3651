"""`kindsl format FILE`: the canonical KinDSL text of a model."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from kindsl.commands._options import add_model_options, load_reported
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.outputs import OutputError, write_file


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "format", help="print the canonical KinDSL text of a model",
        description="Print the model as canonical KinDSL: one block per link in tree order, "
                    "then the joints; inertia in the link frame about its origin. Reading "
                    "the output back gives the same model.")
    p.add_argument("file", metavar="FILE", help=".kindsl or .urdf model")
    p.add_argument("-o", "--output", metavar="OUT",
                   help="write to OUT instead of stdout; an existing OUT only with --force "
                        "(the canonical text keeps no comments)")
    p.add_argument("--force", action="store_true",
                   help="replace an existing OUT (a symbolic link is replaced itself, never "
                        "what it points to)")
    add_model_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    robot = load_reported(args)
    if robot is None:
        return 1
    text = to_kindsl(robot)
    if args.output:
        try:
            write_file(Path(args.output), text, args.force)
        except OutputError as e:
            print(f"kindsl format: error: {e}", file=sys.stderr)
            return 2
    else:
        sys.stdout.write(text)
    return 0

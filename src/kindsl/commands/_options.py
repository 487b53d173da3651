"""Model-loading options for every command that reads a model (check, info, eval,
generate, bench, convert): `add_model_options(parser)` adds the flags,
`load_options_from_args(args)` turns them into LoadOptions and `load_reported(args)`
loads args.file with them.

They extend _common.add_load_options (--strict, --allow-nonphysical,
--floating-base) with --mimic, which couples URDF mimic joints, and the xacro
inputs' --xacro-arg and --package-path.
"""

from __future__ import annotations

import argparse
import dataclasses

from kindsl.commands._common import add_load_options, load_model, load_options, print_diagnostics
from kindsl.io.packages import ROS_PACKAGE_PATH
from kindsl.loader import LoadOptions
from kindsl.model import Robot


def add_model_options(p: argparse.ArgumentParser) -> None:
    add_load_options(p)
    p.add_argument("--mimic", action="store_true",
                   help="URDF: couple mimic joints (q = multiplier * q_target + offset) "
                        "instead of reading them as independent joints, as Pinocchio does")
    p.add_argument("--xacro-arg", action="append", default=[], type=_xacro_arg,
                   metavar="NAME:=VALUE", help="xacro: set an argument (repeatable)")
    p.add_argument("--package-path", action="append", default=[], metavar="DIR",
                   help="xacro: where $(find pkg) looks for package folders, before "
                        f"${ROS_PACKAGE_PATH} (repeatable)")


def _xacro_arg(text: str) -> tuple[str, str]:
    from kindsl.io.xacro_input import parse_xacro_arg

    try:
        return parse_xacro_arg(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def load_options_from_args(args: argparse.Namespace) -> LoadOptions:
    return dataclasses.replace(load_options(args), mimic=bool(getattr(args, "mimic", False)),
                               xacro_args=tuple(getattr(args, "xacro_arg", ())),
                               package_path=tuple(getattr(args, "package_path", ())))


def load_reported(args: argparse.Namespace) -> Robot | None:
    """The model args.file names, loaded with the flags' options, its diagnostics printed
    (stderr); None where it has errors (the command then exits 1)."""
    robot, diags = load_model(args.file, load_options_from_args(args))
    print_diagnostics(diags)
    return robot

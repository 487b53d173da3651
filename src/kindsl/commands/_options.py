"""Model-loading options for every command that reads a model (check, info, eval,
generate, bench, convert): `add_model_options(parser)` adds the flags and
`load_options_from_args(args)` turns them into LoadOptions.

They extend _common.add_load_options (--strict, --allow-nonphysical,
--floating-base) with --mimic, which couples URDF mimic joints.
"""

from __future__ import annotations

import argparse
import dataclasses

from kindsl.commands._common import add_load_options, load_options
from kindsl.loader import LoadOptions


def add_model_options(p: argparse.ArgumentParser) -> None:
    add_load_options(p)
    p.add_argument("--mimic", action="store_true",
                   help="URDF: couple mimic joints (q = multiplier * q_target + offset) "
                        "instead of reading them as independent joints, as Pinocchio does")


def load_options_from_args(args: argparse.Namespace) -> LoadOptions:
    return dataclasses.replace(load_options(args), mimic=bool(getattr(args, "mimic", False)))

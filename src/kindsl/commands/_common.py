"""Options and helpers shared by the front-end commands (check, info, format)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable
from pathlib import Path

from kindsl.diagnostics import Diagnostic, KindslError, render_all
from kindsl.loader import LoadOptions, load_with_diagnostics
from kindsl.model import Robot


def add_load_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--strict", action="store_true", help="treat warnings as errors")
    p.add_argument("--allow-nonphysical", action="store_true",
                   help="report physically impossible inertias as warnings, not errors")
    p.add_argument("--floating-base", action="store_true",
                   help="URDF: make the root link a floating base")


def load_options(args: argparse.Namespace) -> LoadOptions:
    return LoadOptions(strict=bool(getattr(args, "strict", False)),
                       allow_nonphysical=bool(getattr(args, "allow_nonphysical", False)),
                       floating_base=bool(getattr(args, "floating_base", False)))


def load_model(path: str | Path, options: LoadOptions) -> tuple[Robot | None, list[Diagnostic]]:
    """Like loader.load_with_diagnostics, but every user error comes back as diagnostics."""
    try:
        return load_with_diagnostics(path, options)
    except KindslError as e:
        return None, e.diagnostics


def print_diagnostics(diags: Iterable[Diagnostic]) -> None:
    diags = list(diags)
    if diags:
        print(render_all(diags), file=sys.stderr)

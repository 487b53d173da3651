"""The `kindsl` command line.

Each subcommand lives in kindsl/commands/<name>.py and exposes
`register(subparsers)`, which adds its parser and sets `func`.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import os
import sys

from kindsl._version import __version__
from kindsl.diagnostics import KindslError, render_all

# Module names under kindsl.commands; a module missing here is simply not offered.
COMMANDS = ("check", "info", "format", "eval", "generate", "convert", "bench")
SIGPIPE_EXIT = 128 + 13  # the shell's status of a program killed by SIGPIPE


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="kindsl",
        description="Check robot models (KinDSL or URDF) and generate fast dynamics code.")
    parser.add_argument("--version", action="version", version=f"kindsl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"kindsl.commands.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"kindsl.commands.{name}":
                continue
            raise
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        rc: int = args.func(args)
    except KindslError as e:
        fmt = getattr(args, "format", "text")
        print(render_all(e.diagnostics, "json" if fmt == "json" else "text"), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    return rc


def run() -> None:
    """The `kindsl` program: main, then exit without the final collection of cycles (a
    big model's parse leaves hundreds of thousands, about 1 s for 2000 links).
    A reader that closes our stdout early (`| head`) ends us quietly, as SIGPIPE would."""
    try:
        rc = main()
        sys.stdout.flush()  # a closed pipe shows here, not in the interpreter's exit
    except BrokenPipeError:
        # Python's documented recipe: stdout to devnull, so the exit's flush is silent
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        rc = SIGPIPE_EXIT
    gc.freeze()
    sys.exit(rc)


if __name__ == "__main__":
    run()

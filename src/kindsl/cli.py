"""The `kindsl` command line.

Each subcommand lives in kindsl/commands/<name>.py and exposes
`register(subparsers)`, which adds its parser and sets `func`.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import sys

from kindsl.diagnostics import KindslError, render_all

# Module names under kindsl.commands; a module missing here is simply not offered.
COMMANDS = ("check", "info", "format", "eval", "generate", "convert", "bench")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="kindsl",
        description="Check robot models (KinDSL or URDF) and generate fast dynamics code.")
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
    big model's parse leaves hundreds of thousands, about 1 s for 2000 links)."""
    rc = main()
    gc.freeze()
    sys.exit(rc)


if __name__ == "__main__":
    run()

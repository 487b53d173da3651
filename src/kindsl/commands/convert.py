"""`kindsl convert IN -o OUT`: a model from KinDSL to URDF, or from URDF to KinDSL."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from kindsl.commands._options import add_model_options, load_reported
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.io.urdf import URDF_FRAME_PREFIX
from kindsl.io.urdf_export import to_urdf
from kindsl.model import Robot
from kindsl.outputs import OutputError, write_file

FORMATS = ("urdf", "kindsl")


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "convert", help="convert a model between KinDSL and URDF",
        description="Read a .kindsl or .urdf model and write it as URDF or KinDSL. The "
                    "output format is OUT's extension, or --to when printing to stdout. "
                    "KinDSL output has one block per link in tree order; URDF output keeps "
                    "every KinDSL frame as a link on a fixed joint.")
    p.add_argument("file", metavar="IN", help=".kindsl or .urdf model")
    p.add_argument("-o", "--output", metavar="OUT", help="output file (.urdf or .kindsl)")
    p.add_argument("--to", choices=FORMATS, help="output format (default: OUT's extension)")
    p.add_argument("--force", action="store_true",
                   help="replace OUT even if kindsl did not write it (a symbolic link is "
                        "replaced itself, never what it points to)")
    add_model_options(p)
    p.set_defaults(func=run)


def _fail(message: str) -> int:
    print(f"kindsl convert: error: {message}", file=sys.stderr)
    return 1


def convert_text(robot: Robot, fmt: str) -> tuple[str, list[str]]:
    """The text of `robot` in format `fmt` and the warnings of the conversion."""
    if fmt == "urdf":
        return to_urdf(robot)
    source = f" from {robot.source}" if robot.source else ""
    head = f"// KinDSL of robot {robot.name}, converted by kindsl{source}\n"
    text = to_kindsl(robot)
    if robot.source.lower().endswith(".urdf"):
        head += ("// URDF conventions: a link's frame fr_<link> has its joint axis on z;\n"
                 "// frame urdf_<link> is the URDF link frame where it differs; links\n"
                 "// fixed to their parent are merged and kept as frames of their name.\n")
        text = _annotate_links(robot, text)
    return head + text, []


def _annotate_links(robot: Robot, text: str) -> str:
    """A comment above each link block that says which URDF links it holds."""
    notes: dict[str, str] = {}
    for lk in robot.links:
        merged = [f.name for f in lk.frames
                  if not f.name.startswith(URDF_FRAME_PREFIX) and f.loc is not None
                  and f.loc.file == robot.source]
        line = lk.loc.line if lk.loc is not None else 0
        note = f"// URDF link {lk.name} (line {line})" if line else f"// URDF link {lk.name}"
        if merged:
            note += ", with the links fixed to it merged in: " + ", ".join(merged)
        notes[lk.name] = note
    out = []
    for ln in text.splitlines(keepends=True):
        words = ln.split()
        if len(words) >= 2 and words[0] in ("link", "RobotBase") and words[1] in notes:
            out.append(notes[words[1]] + "\n")
        out.append(ln)
    return "".join(out)


def run(args: argparse.Namespace) -> int:
    out = Path(args.output) if args.output else None
    fmt = args.to or (out.suffix.lower().lstrip(".") if out is not None else "")
    if fmt not in FORMATS:
        return _fail("say the output format: -o OUT.urdf, -o OUT.kindsl or --to urdf|kindsl")
    robot = load_reported(args)
    if robot is None:
        return 1
    try:
        text, warnings = convert_text(robot, fmt)
    except ValueError as e:
        return _fail(str(e))
    for w in warnings:
        print(f"{args.file}: warning: {w}", file=sys.stderr)
    if out is None:
        sys.stdout.write(text)
        return 0
    try:
        write_file(out, text, args.force)
    except OutputError as e:
        print(f"kindsl convert: error: {e}", file=sys.stderr)
        return 2
    return 0

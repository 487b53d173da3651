"""`kindsl check FILE...`: parse and check models (.kindsl, .urdf) and .dtdsl files."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

from kindsl.commands._common import load_model
from kindsl.commands._options import add_model_options, load_options_from_args
from kindsl.diagnostics import Diagnostic, Severity, SourceLoc, render_all, strict_error
from kindsl.loader import LoadOptions
from kindsl.model import Robot


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "check", help="check models and .dtdsl files, reporting every error located",
        description="Parse and check each FILE (.kindsl, .urdf or .dtdsl). Diagnostics go to "
                    "stderr as file:line:col: severity: message (or to stdout as JSON with "
                    "--format json). Exit status: 0 no errors, 1 errors, 2 usage.")
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="json: one object per diagnostic (file, line, column, severity, "
                        "code, message), as an array on stdout")
    p.add_argument("--model", metavar="MODEL",
                   help="the .kindsl a .dtdsl is checked against (default: the .kindsl of "
                        "the same robot beside it)")
    add_model_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    options = load_options_from_args(args)
    every: list[Diagnostic] = []
    summaries: list[str] = []
    for file in args.files:
        path = Path(file)
        if path.suffix.lower() == ".dtdsl":
            diags, summary = check_dtdsl(path, Path(args.model) if args.model else None,
                                         options)
        else:
            robot, diags = load_model(path, options)
            summary = (f"{file}: ok: robot {robot.name}, {robot.dof} joints, "
                       f"{len(robot.links)} links{_coupled(robot)}") if robot is not None else ""
        every += diags
        if summary and not any(d.is_error for d in diags):
            summaries.append(summary)
    if args.format == "json":
        print(render_all(every, "json"))
    else:
        if every:
            print(render_all(every), file=sys.stderr)
        for s in summaries:
            print(s)
    return 1 if any(d.is_error for d in every) else 0


def _coupled(robot: Robot) -> str:
    n = sum(j.mimic is not None for j in robot.joints)
    return f" ({n} of them coupled mimic joints)" if n else ""


def check_dtdsl(path: Path, model: Path | None, options: LoadOptions
                ) -> tuple[list[Diagnostic], str]:
    """Check a .dtdsl against its robot's model (found beside it unless given)."""
    from kindsl.dsl import load_dtdsl
    from kindsl.dsl.dtdsl import DtdslSpec

    spec: DtdslSpec | None
    spec, diags = load_dtdsl(path, None)
    if spec is None:
        return diags, ""
    here = SourceLoc(str(path), 1, 1)
    if model is None:
        model = find_model(path, spec.robot)
        if model is None:
            return [*diags, Diagnostic(here, Severity.ERROR, "model-not-found",
                                       f"no .kindsl of robot '{spec.robot}' beside this file",
                                       "name it with --model FILE")], ""
    # The model's own physics is not this file's business: `check` the model for that.
    model_opts = LoadOptions(allow_nonphysical=True, floating_base=options.floating_base)
    robot, model_diags = load_model(model, model_opts)
    if robot is None:
        errors = [d for d in model_diags if d.is_error]
        return [Diagnostic(here, Severity.ERROR, "model-has-errors",
                           f"the model {model} has errors; this file cannot be checked "
                           "against it"), *errors], ""
    spec, diags = load_dtdsl(path, robot)
    if options.strict:
        diags = [strict_error(d) for d in diags]
    ok = spec is not None and not any(d.is_error for d in diags)
    summary = (f"{path}: ok: {len(spec.transforms)} transforms, {len(spec.jacobians)} "
               f"Jacobians of robot {robot.name} ({model})") if ok and spec else ""
    return diags, summary


_ROBOT = re.compile(r"\bRobot\s+(\w+)")
_COMMENTS = re.compile(r"//[^\n]*|/\*[\s\S]*?\*/")


def find_model(dtdsl: Path, robot: str) -> Path | None:
    """The .kindsl beside `dtdsl` whose `Robot NAME` is `robot`."""
    for p in sorted(dtdsl.parent.glob("*.kindsl")):
        try:
            text = _COMMENTS.sub(" ", p.read_text(encoding="utf-8", errors="replace"))
        except OSError:
            continue
        m = _ROBOT.search(text)
        if m and m.group(1) == robot:
            return p
    return None

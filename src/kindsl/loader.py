"""One entry point to read any robot description: `.kindsl`, `.urdf` or `.xacro`."""

from __future__ import annotations

from pathlib import Path

from kindsl.diagnostics import Diagnostic, KindslError, SourceLoc, not_a_file
from kindsl.model import Robot
from kindsl.options import LoadOptions

__all__ = ["LoadOptions", "load", "load_with_diagnostics"]


def load_with_diagnostics(path: str | Path,
                          options: LoadOptions = LoadOptions()
                          ) -> tuple[Robot | None, list[Diagnostic]]:
    """Read a model; returns it (None on errors) and every diagnostic found."""
    p = Path(path)
    suffix = p.suffix.lower()
    problem = not_a_file(p, "a model file (.kindsl or .urdf)")
    if problem is not None:
        raise KindslError([problem])
    if suffix == ".kindsl":
        from kindsl.dsl import load_kindsl

        return load_kindsl(p, options)
    if suffix == ".urdf":
        from kindsl.io.urdf import load_urdf

        return load_urdf(p, options)
    if suffix == ".xacro":
        from kindsl.io.xacro_input import load_xacro

        return load_xacro(p, options)
    raise KindslError.single(SourceLoc(str(path)), "unknown-format",
                             f"unknown model format '{suffix}': expected .kindsl, .urdf "
                             "or .xacro")


def load(path: str | Path, options: LoadOptions = LoadOptions()) -> Robot:
    """Read a model or raise KindslError with its diagnostics."""
    robot, diags = load_with_diagnostics(path, options)
    if robot is None:
        raise KindslError(diags)
    return robot

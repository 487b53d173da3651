"""xacro input: a `.xacro` file is expanded to URDF by the PyPI `xacro` package, then read
as any URDF is (kindsl.io.urdf).

- arguments (`<xacro:arg>`) come from LoadOptions.xacro_args (`--xacro-arg name:=value`);
- `$(find pkg)` is answered by kindsl.io.packages (`--package-path`, then
  ROS_PACKAGE_PATH), not by ROS's ament index, which a pip install lacks;
- xacro's errors (a missing include, an undefined argument, bad XML) become
  located diagnostics, and what it prints as warnings becomes warnings;
- diagnostics about the expanded URDF name the file `<file> (expanded by xacro)`:
  their lines are those of xacro's output (`xacro FILE` prints it), as xacro
  keeps no map back to its sources.
"""

from __future__ import annotations

import contextlib
import io
import re
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any
from xml.parsers.expat import ExpatError

from kindsl.diagnostics import Diagnostic, KindslError, Severity, SourceLoc
from kindsl.io.packages import ROS_PACKAGE_PATH, find_package, search_path
from kindsl.io.urdf import parse_urdf
from kindsl.io.xml_tree import parse_xml
from kindsl.model import Robot

if TYPE_CHECKING:
    from kindsl.options import LoadOptions

_ARG = re.compile(r"^([A-Za-z_][\w.-]*):=(.*)$", re.DOTALL)


def parse_xacro_arg(text: str) -> tuple[str, str]:
    """`name:=value` as (name, value); ValueError otherwise."""
    m = _ARG.match(text)
    if m is None:
        raise ValueError(f"expected name:=value, got '{text}'")
    return m.group(1), m.group(2)


def load_xacro(path: Path, options: LoadOptions) -> tuple[Robot | None, list[Diagnostic]]:
    """Expand a xacro file and read the result as URDF (robot or None, and diagnostics)."""
    try:
        text, warnings = expand(path, dict(options.xacro_args),
                                search_path(options.package_path))
    except KindslError as e:
        return None, e.diagnostics
    label = f"{path} (expanded by xacro)"
    try:
        root = parse_xml(text.encode(), label)
    except KindslError as e:
        return None, [*warnings, *e.diagnostics]
    robot, diags = parse_urdf(root, label, options, source=str(path))
    return robot, [*warnings, *diags]


def expand(path: Path, args: dict[str, str], roots: Sequence[Path]
           ) -> tuple[str, list[Diagnostic]]:
    """xacro's URDF text for `path` and its warnings; a failure raises KindslError."""
    import xacro

    printed = io.StringIO()
    try:
        with _find_from(roots), contextlib.redirect_stderr(printed), \
                contextlib.redirect_stdout(printed):
            doc = xacro.process_file(str(path), mappings=args, verbosity=0)
    except ExpatError as e:
        loc = SourceLoc(_current_file(xacro, path), e.lineno, e.offset + 1)
        raise KindslError.single(loc, "xacro-xml", f"malformed XML: {_expat_message(e)}") from None
    except Exception as e:  # xacro raises its own, NameError, ValueError, ... for bad input
        raise KindslError.single(*_located(xacro, path, e)) from None
    lines = [ln.strip() for ln in printed.getvalue().splitlines() if ln.strip()]
    warnings = [Diagnostic(SourceLoc(str(path)), Severity.WARNING, "xacro-warning",
                           f"xacro: {ln.removeprefix('warning: ')}")
                for ln in lines if not ln.startswith(("when ", "in file", "included from"))]
    return doc.toprettyxml(indent="  "), warnings


@contextlib.contextmanager
def _find_from(roots: Sequence[Path]) -> Iterator[None]:
    """Answer xacro's `$(find pkg)` from `roots` while expanding."""
    from xacro import substitution_args as subst

    def find(pkg: str) -> str:
        folder = find_package(pkg, roots)
        if folder is None:
            raise _PackageNotFound(pkg, roots)
        return str(folder)

    saved = subst._eval_find, subst._eval_dict["find"]
    subst._eval_find = subst._eval_dict["find"] = find
    try:
        yield
    finally:
        subst._eval_find, subst._eval_dict["find"] = saved


class _PackageNotFound(Exception):
    def __init__(self, pkg: str, roots: Sequence[Path]) -> None:
        where = (f"searched {', '.join(str(r) for r in roots)}" if roots else
                 f"no --package-path given and {ROS_PACKAGE_PATH} is empty")
        super().__init__(f"package '{pkg}' not found ({where})")
        self.pkg = pkg


def _current_file(xacro: Any, path: Path) -> str:
    stack = [f for f in (xacro.filestack or []) if f]
    return str(stack[-1]) if stack else str(path)


def _expat_message(e: ExpatError) -> str:
    from xml.parsers.expat import ErrorString

    return ErrorString(e.code) if e.code is not None else str(e)


def _located(xacro: Any, path: Path, e: Exception) -> tuple[SourceLoc, str, str, str]:
    """(where, code, message, hint) for a xacro failure; the line is that of the
    text the failure names (a missing file, an argument, a package, a name) where found."""
    from xacro.substitution_args import ArgException

    file = _current_file(xacro, path)
    cause = getattr(e, "exc", None) or e  # xacro wraps what failed in XacroException
    if isinstance(cause, _PackageNotFound):
        return (_locate(file, f"find {cause.pkg}"), "xacro-package", str(cause),
                f"name a folder that holds it with --package-path DIR or in {ROS_PACKAGE_PATH}")
    if isinstance(cause, OSError) and cause.filename:
        return (_locate(file, Path(cause.filename).name), "xacro-include",
                f"cannot include '{cause.filename}': {cause.strerror}", "")
    if isinstance(cause, ArgException):
        name = cause.args[0]
        return (_locate(file, f"arg {name}"), "xacro-arg", f"undefined xacro argument '{name}'",
                f"give it with --xacro-arg {name}:=VALUE")
    needle = getattr(cause, "name", None) if isinstance(cause, NameError) else None
    loc = _locate(file, needle) if needle else SourceLoc(file)
    return loc, "xacro-error", "xacro: " + " ".join(str(e).split()), ""


def _locate(file: str, needle: str) -> SourceLoc:
    """The first place `needle` appears in `file` (the file alone if nowhere)."""
    try:
        lines = Path(file).read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return SourceLoc(file)
    for n, line in enumerate(lines, 1):
        col = line.find(needle)
        if col >= 0:
            return SourceLoc(file, n, col + 1)
    return SourceLoc(file)

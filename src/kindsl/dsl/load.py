"""Entry points of the KinDSL front end: a file or a text to a Robot and diagnostics."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from kindsl.diagnostics import Diagnostic, DiagnosticSink
from kindsl.dsl.builder import Builder, BuildOptions
from kindsl.dsl.parser import parse
from kindsl.dsl.source import SourceText, read_source
from kindsl.model import Robot
from kindsl.model.validate import check_moving_mass

if TYPE_CHECKING:
    from kindsl.options import LoadOptions


def parse_kindsl(src: SourceText, options: LoadOptions | None = None
                 ) -> tuple[Robot | None, list[Diagnostic]]:
    """Parse and check KinDSL text; the Robot is None when there is any error."""
    strict = bool(options and options.strict)
    allow = bool(options and options.allow_nonphysical)
    sink = DiagnosticSink(strict=strict)
    with _collector_paused():
        tree, diags = parse(src, "kindsl.tx")
        for d in diags:
            sink.add(d)
        if tree is None:
            return None, sink.sorted()
        robot = Builder(tree, src, sink, BuildOptions(allow_nonphysical=allow)).build()
    if robot is not None:
        check_moving_mass(robot, sink)
    return (None if sink.has_errors else robot), sink.sorted()


def load_kindsl(path: Path, options: LoadOptions | None = None
                ) -> tuple[Robot | None, list[Diagnostic]]:
    """Read a .kindsl file: the Robot (None on errors) and every diagnostic, sorted."""
    src, diags = read_source(Path(path), "a .kindsl file")
    if src is None:
        return None, diags
    return parse_kindsl(src, options)


@contextmanager
def _collector_paused() -> Iterator[None]:
    """No passes over the old generations while textX builds its model: it allocates
    about 300 objects a link, none of them garbage yet, and the collector walked them
    again and again (a fifth of a 2000-link file's check, benchmarks/scaling.py). The
    young generation is still collected: the parser's failed alternatives leave cycles
    (exceptions and their frames) that must go at once, or a long value's parse slows
    tenfold."""
    was = gc.get_threshold()
    gc.set_threshold(was[0], 1000, 1000)
    try:
        yield
    finally:
        gc.set_threshold(*was)

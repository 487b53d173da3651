"""Mutated real files (deleted tokens, swapped names, random bytes, pieces of syntax):
kindsl answers with diagnostics, never with an exception, and whatever model comes out
prints and reads back."""

from __future__ import annotations

import dataclasses
import re
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kindsl.diagnostics import render_all
from kindsl.dsl import load_dtdsl, load_kindsl
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.source import SourceText
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.loader import LoadOptions

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FILES = sorted(EXAMPLES.glob("*/*.kindsl")) + sorted(EXAMPLES.glob("*/*.dtdsl"))
TEXTS = {p: p.read_bytes() for p in FILES}
TOKEN = re.compile(rb"\w+|[^\w\s]")
NAME = re.compile(rb"[A-Za-z_]\w*")
# Pieces of the language, so that insertions reach deep into the grammar and the builder.
SNIPPETS = [b"<c=1.0>", b"<c>", b"<c=<c>>", b"m1[1.0]", b"m1[m2[1]]", b"m1", b"PI", b"/0.0",
            b"* 2", b"sin(", b"(", b")", b"{", b"}", b"=", b",", b"-", b"1e999", b"ref_frame = x",
            b"ref_frame = 1", b" limits { lower = 1 upper = 0 velocity = -1 }",
            b" mimic { joint = jA }", b" mimic { joint = 1 }", b" id = 3", b" id = 0.5",
            b"frames { f { translation = (0,0,0) rotation = (0,0,0) } }", b"children { x via y }",
            b"link", b"r_joint", b"p_joint", b"RobotBase", b"floating", b"via", b"->", b"<-",
            b"base=", b"target=", b"Frames {", b"Jacobians {"]


@st.composite
def mutated(draw: st.DrawFn) -> tuple[Path, bytes]:
    path = draw(st.sampled_from(FILES))
    data = TEXTS[path]
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["delete", "swap", "bytes", "snippet", "line", "duplicate"]))
        if kind == "delete":
            toks = list(TOKEN.finditer(data))
            t = toks[draw(st.integers(0, len(toks) - 1))]
            data = data[:t.start()] + data[t.end():]
        elif kind == "swap":
            names = list(NAME.finditer(data))
            i, j = sorted(draw(st.lists(st.integers(0, len(names) - 1), min_size=2,
                                        max_size=2, unique=True)))
            a, b = names[i], names[j]
            data = (data[:a.start()] + b.group() + data[a.end():b.start()] + a.group()
                    + data[b.end():])
        elif kind in ("bytes", "snippet"):
            at = draw(st.integers(0, len(data)))
            piece = (draw(st.binary(min_size=1, max_size=6)) if kind == "bytes"
                     else b" " + draw(st.sampled_from(SNIPPETS)) + b" ")
            data = data[:at] + piece + data[at:]
        else:
            lines = data.split(b"\n")
            k = draw(st.integers(0, len(lines) - 1))
            if kind == "line":
                del lines[k]
            else:
                lines.insert(k, lines[k])
            data = b"\n".join(lines)
    return path, data


def _check(path: Path, data: bytes, tmp: Path) -> None:
    target = tmp / path.name
    target.write_bytes(data)
    if path.suffix == ".dtdsl":
        model, _ = load_kindsl(path.with_name(next(path.parent.glob("*.kindsl")).name),
                               LoadOptions(allow_nonphysical=True))
        spec, diags = load_dtdsl(target, model)
        assert (spec is None) == any(d.is_error for d in diags)
    else:
        robot, diags = load_kindsl(target, LoadOptions())
        assert (robot is None) == any(d.is_error for d in diags)
        if robot is not None:
            again, more = parse_kindsl(SourceText("again", to_kindsl(robot)), LoadOptions())
            assert again is not None, more
            assert dataclasses.replace(again, source="") == dataclasses.replace(robot, source="")
    for d in diags:
        assert d.loc.file == str(target) and d.loc.line >= 1 and d.loc.col >= 1, d
        assert d.message and d.code
    render_all(diags)
    render_all(diags, "json")


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_files_give_only_diagnostics(case: tuple[Path, bytes]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        _check(*case, Path(tmp))


@settings(max_examples=60, deadline=None)
@given(st.binary(max_size=300))
def test_random_bytes(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        _check(EXAMPLES / "ur5/ur5.kindsl", data, Path(tmp))

"""The .dtdsl transforms file: which transforms and Jacobians a user wants, checked
against the robot's frames."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from kindsl.diagnostics import Diagnostic, DiagnosticSink, Severity, SourceLoc, did_you_mean
from kindsl.dsl.parser import parse
from kindsl.dsl.source import SourceText, read_source
from kindsl.model import Robot

_KEY_PAIRS = {("base", "target"): False, ("target", "base"): True,
              ("left", "right"): False, ("right", "left"): True}


@dataclass(frozen=True)
class TransformSpec:
    """The transform base_X_target (coordinates in `target` to `base`), or the
    Jacobian of `target`'s origin expressed in `base`."""

    base: str
    target: str
    loc: SourceLoc | None = field(default=None, compare=False)


@dataclass(frozen=True)
class DtdslSpec:
    """What a .dtdsl file asks for, in file order, duplicates removed."""

    robot: str
    frames: tuple[str, ...] = ()
    transforms: tuple[TransformSpec, ...] = ()
    jacobians: tuple[TransformSpec, ...] = ()
    source: str = ""


def load_dtdsl(path: Path, robot: Robot | None) -> tuple[DtdslSpec | None, list[Diagnostic]]:
    """Read a .dtdsl; with a robot, check its name and every frame named."""
    src, diags = read_source(Path(path), "a .dtdsl file")
    if src is None:
        return None, diags
    return parse_dtdsl(src, robot)


def parse_dtdsl(src: SourceText, robot: Robot | None
                ) -> tuple[DtdslSpec | None, list[Diagnostic]]:
    sink = DiagnosticSink()
    tree, diags = parse(src, "dtdsl.tx")
    if tree is None:
        return None, diags
    if robot is not None and tree.robot.name != robot.name:
        sink.error(src.node_loc(tree.robot), "robot-mismatch",
                   f"this file is for robot '{tree.robot.name}', but the model "
                   f"{robot.source or ''} is robot '{robot.name}'".replace("  ", " "))
    known = robot.frame_names() if robot is not None else ()
    frames: dict[str, None] = {}
    sections: dict[str, dict[tuple[str, str], TransformSpec]] = {"Transforms": {},
                                                                 "Jacobians": {}}
    for sec in tree.sections:
        if type(sec).__name__ == "FramesSection":
            for ref in sec.frames:
                if ref.name in frames:
                    sink.add(Diagnostic(src.node_loc(ref), Severity.NOTE, "frame-listed-twice",
                                        f"frame '{ref.name}' is listed twice"))
                    continue
                frames[ref.name] = None
                if robot is not None and not robot.has_frame(ref.name):
                    sink.warning(src.node_loc(ref), "unknown-frame-listed",
                                 f"robot '{robot.name}' has no frame '{ref.name}' (listed "
                                 "but not used by any transform)"
                                 if not _used(tree, ref.name) else
                                 f"robot '{robot.name}' has no frame '{ref.name}'",
                                 did_you_mean(ref.name, known))
            continue
        out = sections[sec.kind]
        for pair in sec.pairs:
            spec = _pair(pair, src, sink)
            if spec is None:
                continue
            for ref in (pair.first, pair.second):
                if robot is not None and not robot.has_frame(ref.name):
                    sink.error(src.node_loc(ref), "unknown-frame",
                               f"robot '{robot.name}' has no frame '{ref.name}'",
                               did_you_mean(ref.name, known))
            key = (spec.base, spec.target)
            if key in out:
                sink.add(Diagnostic(src.node_loc(pair), Severity.NOTE, "pair-twice",
                                    f"{sec.kind[:-1].lower()} {spec.base} -> {spec.target} "
                                    f"is asked for twice (first at {out[key].loc})"))
                continue
            out[key] = spec
    result = DtdslSpec(tree.robot.name, tuple(frames), tuple(sections["Transforms"].values()),
                       tuple(sections["Jacobians"].values()), src.file)
    return (None if sink.has_errors else result), sink.sorted()


def _used(tree: Any, name: str) -> bool:
    return any(p.first.name == name or p.second.name == name
               for sec in tree.sections if type(sec).__name__ == "PairsSection"
               for p in sec.pairs)


def _pair(pair: Any, src: SourceText, sink: DiagnosticSink) -> TransformSpec | None:
    loc = src.node_loc(pair)
    if type(pair).__name__ == "ArrowPair":
        a, b = pair.first.name, pair.second.name
        return TransformSpec(a, b, loc) if pair.arrow == "->" else TransformSpec(b, a, loc)
    swapped = _KEY_PAIRS.get((pair.key1, pair.key2))
    if swapped is None:
        sink.error(loc, "bad-pair",
                   f"expected `base=A, target=B` or `left=A, right=B`, found "
                   f"`{pair.key1}=..., {pair.key2}=...`")
        return None
    a, b = pair.first.name, pair.second.name
    return TransformSpec(b, a, loc) if swapped else TransformSpec(a, b, loc)

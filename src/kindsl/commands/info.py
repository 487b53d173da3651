"""`kindsl info FILE`: the robot's tree as indented text, with joints, DoF, masses, frames."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterator
from typing import Any

from kindsl.commands._options import add_model_options, load_reported
from kindsl.model import Robot, evaluate
from kindsl.model.expr import Value, free_params


def register(subparsers: Any) -> None:
    p = subparsers.add_parser("info", help="print the robot's tree, DoF, masses and frames",
                              description="Print the kinematic tree of a model as indented "
                                          "text: joints and their types, DoF, masses, frames.")
    p.add_argument("file", metavar="FILE", help=".kindsl or .urdf model")
    add_model_options(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    robot = load_reported(args)
    if robot is None:
        return 1
    sys.stdout.write(describe(robot))
    return 0


def _num(v: Value, env: dict[str, float]) -> str:
    x = float(evaluate(v, env))
    text = f"{x:.6g}"
    return text + "*" if free_params(v) else text


def describe(robot: Robot) -> str:
    return "\n".join(_lines(robot)) + "\n"


def _lines(r: Robot) -> Iterator[str]:
    env = r.param_defaults()
    kinds = [j.kind.value for j in r.joints]
    counts = ", ".join(f"{kinds.count(k)} {k}" for k in sorted(set(kinds)))
    base = "floating" if r.floating else "fixed"
    nq = sum(j.mimic is None for j in r.joints)  # coupled mimic joints (--mimic) follow others
    dof = f"{nq}" + (f" (+6 of the floating base = {nq + 6})" if r.floating else "")
    if nq < r.dof:
        dof += f" ({r.dof - nq} coupled mimic joints follow others)"
    moving = sum((lk.inertia.mass for lk in r.links[1:]), 0.0)
    yield f"robot {r.name}  ({r.source})" if r.source else f"robot {r.name}"
    yield f"  base:       {r.base.name} ({base})"
    yield f"  joints:     {r.dof}" + (f" ({counts})" if counts else "")
    yield f"  DoF:        {dof}"
    yield (f"  total mass: {_num(r.total_mass, env)} kg (base {_num(r.base.inertia.mass, env)}"
           f" kg, moving links {_num(moving, env)} kg)")
    virtual = [lk.name for lk in r.links if lk.is_virtual]
    if virtual:
        yield f"  virtual:    {', '.join(virtual)} (no inertia)"
    if r.params:
        yield "  parameters: " + ", ".join(f"{p.name} = {p.default:g}" for p in r.params)
        yield "  (* : value at the parameters' defaults)"
    yield ""
    yield "tree (joint (type) -> link [id], mass; frames):"
    yield from _tree(r, env)
    kinds = [f.kind for f in r.frames()]  # a joint's frame may be hidden by another
    yield ""
    yield (f"frames: {len(kinds)} ({kinds.count('link')} link, {kinds.count('joint')} joint, "
           f"{kinds.count('user')} user)")


def _tree(r: Robot, env: dict[str, float]) -> Iterator[str]:
    """Every link from the base, depth first (a stack: a chain is as deep as it is long)."""
    children: dict[str, list[str]] = {}
    for j in r.joints:
        children.setdefault(j.parent, []).append(j.child)
    stack = [(r.base.name, 1)]
    while stack:
        link, depth = stack.pop()
        yield from _link_lines(r, link, depth, env)
        stack.extend((c, depth + 1) for c in reversed(children.get(link, [])))


def _link_lines(r: Robot, link: str, depth: int, env: dict[str, float]) -> Iterator[str]:
    lk = r.link(link)
    pad = "  " * depth
    mass = "virtual" if lk.is_virtual else f"m = {_num(lk.inertia.mass, env)} kg"
    if lk.parent_joint is None:
        kind = "floating base" if r.floating else "fixed base"
        yield f"{pad}{lk.name} [{kind}], {mass}"
    else:
        j = r.joint(lk.parent_joint)
        yield f"{pad}{j.name} ({j.kind.value}) -> {lk.name} [{lk.id}], {mass}"
        if j.limits is not None:
            lim = j.limits
            parts = [f"{k} {_num(getattr(lim, k), env)}"
                     for k in ("lower", "upper", "velocity", "effort")
                     if getattr(lim, k) is not None]
            yield f"{pad}    limits: {', '.join(parts) or 'none given'}"
        if j.mimic is not None:
            m = j.mimic
            yield f"{pad}    mimics {m.joint}: q = {m.multiplier:g} q_{m.joint} + {m.offset:g}"
    if lk.frames:
        yield f"{pad}    frames: {', '.join(f.name for f in lk.frames)}"

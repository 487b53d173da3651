"""Checks around one evaluation (`kindsl eval`, kindsl.algorithms.evaluate, every backend):
the parameter values before, a singular M for forward dynamics, and finite numbers after.

The computations themselves stay check-free; these run once per call, on the
values and on the result, and raise with a message for the user.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from kindsl.algorithms.prepare import prepare, resolve_params
from kindsl.algorithms.state import State, StateError, coordinate_names
from kindsl.diagnostics import DiagnosticSink, KindslError, Severity
from kindsl.model import Robot
from kindsl.model.validate import check_param_values, massless_diagnostic, massless_joints

# The state entries each algorithm reads (q always).
USES: dict[str, tuple[str, ...]] = {
    "id": ("q", "qd", "qdd", "gravity", "base_velocity", "base_acceleration", "f_ext"),
    "id-hybrid": ("q", "qd", "qdd", "gravity", "base_velocity", "f_ext"),
    "fd": ("q", "qd", "tau", "gravity", "base_velocity", "f_ext"),
    "jsim": ("q",), "gravity": ("q", "gravity"),
    "nonlinear": ("q", "qd", "gravity", "base_velocity"),
    "fk": ("q",), "transform": ("q",), "jacobian": ("q",),
    "id-derivatives": ("q", "qd", "qdd", "gravity", "base_velocity", "base_acceleration",
                       "f_ext"),
    "fd-derivatives": ("q", "qd", "tau", "gravity", "base_velocity", "f_ext"),
}
# The algorithms that solve with M: forward dynamics needs every joint to move mass.
FORWARD = ("fd", "fd-derivatives")
# Above this, a value's square overflows double precision (sqrt of DBL_MAX is 1.3e154):
# the likely cause of a non-finite result.
HUGE = 1e150


class NonFiniteResult(StateError):
    """The computation gave inf or NaN from finite inputs: the message names the cause."""


def checked_params(robot: Robot, params: Mapping[str, float] | None, *,
                   allow_nonphysical: bool = False) -> dict[str, float]:
    """Every parameter's value (the defaults, overridden by `params`). StateError on an
    unknown name; KindslError (located at the parameter, or at the link it makes
    impossible) on a value that is not finite or not physical, as the file's own."""
    try:
        env = resolve_params(robot, params)
    except ValueError as e:
        raise StateError(str(e)) from None
    sink = DiagnosticSink()
    check_param_values(robot, dict(params or {}), sink, allow_nonphysical=allow_nonphysical)
    if sink.has_errors:
        raise KindslError([d for d in sink.sorted() if d.is_error])
    return env


def check_fd_defined(robot: Robot, env: Mapping[str, float]) -> None:
    """KindslError at each joint that moves no mass (M is singular): the same message as
    `check`'s massless-joint warning."""
    coupled = {j.name for j in robot.joints if j.mimic is not None}
    coupled |= {j.mimic.joint for j in robot.joints if j.mimic is not None}
    dead = [(j, below) for j, below in massless_joints(robot, env) if j.name not in coupled]
    if dead:
        raise KindslError([massless_diagnostic(robot, dead, Severity.ERROR)])


def row_name(robot: Robot, row: int) -> str:
    """M's 1-based row in words: a base coordinate, or the joint whose coordinate it is."""
    off = 6 if robot.floating else 0
    names = coordinate_names(robot)
    if row <= off:
        return f"base coordinate {row} of 6"
    return f"joint '{names[row - off - 1]}'" if row - off <= len(names) else f"row {row}"


def singular_message(robot: Robot | None, function: str, row: int) -> str:
    """What a generated function's nonzero status means (backends.common.STATUS_DOC)."""
    where = f" ({row_name(robot, row)})" if robot is not None else ""
    return (f"{function}: the joint-space inertia matrix is not positive definite: pivot "
            f"{row}{where} is not positive (a joint that moves no mass, or a q that is not "
            "finite)")


def _entries(x: Any, path: str) -> Iterator[tuple[str, float]]:
    """Every number of a JSON-ready result, with its path (`qdd[2]`, `poses.fr_a[0][3]`)."""
    if isinstance(x, dict):
        for k, v in x.items():
            yield from _entries(v, f"{path}.{k}" if path else str(k))
    elif isinstance(x, list | tuple):
        for k, v in enumerate(x):
            yield from _entries(v, f"{path}[{k}]")
    elif isinstance(x, float | int) and not isinstance(x, bool):
        yield path, float(x)


def check_finite(robot: Robot, algo: str, st: State, env: Mapping[str, float],
                 result: Mapping[str, Any]) -> None:
    """NonFiniteResult naming the first non-finite output and the likely cause."""
    bad = next(((p, v) for p, v in _entries({k: v for k, v in result.items()
                                             if k != "joints"}, "") if not math.isfinite(v)),
               None)
    if bad is None:
        return
    raise NonFiniteResult(f"{algo}: the result is not finite ({bad[0]} = {bad[1]!r}): "
                          f"{non_finite_cause(robot, algo, st, env)}")


def non_finite_cause(robot: Robot, algo: str, st: State, env: Mapping[str, float]) -> str:
    """Why a computation from finite inputs overflowed: a value too large, or a singular M."""
    what, value = _largest(robot, algo, st, env)
    if abs(value) > HUGE:
        return f"{what} is {value:.6g}, too large: the computation overflows double precision"
    if algo in (*FORWARD, "id-hybrid"):
        return "the joint-space inertia matrix is singular at this state"
    return f"the computation overflows (the largest value in play is {what} = {value:.6g})"


def _largest(robot: Robot, algo: str, st: State, env: Mapping[str, float]
             ) -> tuple[str, float]:
    """The input, parameter or model value of largest magnitude, and what it is."""
    cands: list[tuple[str, float]] = []
    for key in USES[algo]:
        if key == "f_ext":
            cands += [(f"f_ext.{k}[{i}]", float(x)) for k, v in st.f_ext.items()
                      for i, x in enumerate(v)]
        elif key != "base_velocity" or robot.floating:
            vals = getattr(st, key)
            cands += [(f"{key}[{i}]", float(x)) for i, x in enumerate(vals)]
    cands += [(f"parameter {k}", float(v)) for k, v in env.items()]
    with np.errstate(all="ignore"):
        md = prepare(robot, env)
        for b, lk in enumerate(robot.links):
            ri = md.inertia[b]
            vals = np.concatenate([[ri.m], ri.h, np.ravel(ri.I)]).astype(float)
            if b > 0:
                vals = np.concatenate([vals, md.tree[b - 1].r.astype(float)])
            cands.append((f"the inertia or placement of link '{lk.name}'",
                          float(np.nanmax(np.abs(vals)))))
    return max(cands, key=lambda c: abs(c[1]))

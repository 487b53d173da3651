"""The JSON state that `kindsl eval` (and every backend) reads, checked once.

Keys: q, qd, qdd, tau (n each, robot.joints order, mimic joints left out:
they follow the joint they mimic); gravity (3, base
coordinates, default (0, 0, -9.81)); base_velocity, base_acceleration (6,
[angular; linear], base coordinates, floating base only, default zero);
frames ([A, B], for transform and jacobian); f_ext ({link: 6-vector spatial
force [torque; force] in that link's coordinates}, for WITH_F_EXT: id, id-hybrid,
fd and their derivatives, held constant in link coordinates).
A key that an algorithm does not use is ignored; an unknown key is an error.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from kindsl.diagnostics import did_you_mean
from kindsl.model import Robot

ALGORITHMS = ("id", "fd", "jsim", "gravity", "nonlinear", "fk", "transform", "jacobian",
              "id-hybrid", "id-derivatives", "fd-derivatives")
FLOATING_ONLY = ("id-hybrid",)
WITH_F_EXT = ("id", "id-hybrid", "fd", "id-derivatives", "fd-derivatives")

# What each algorithm needs (beyond q, which all need); others default to zero.
REQUIRED: dict[str, tuple[str, ...]] = {
    "id": ("q", "qd", "qdd"), "id-hybrid": ("q", "qd", "qdd"), "fd": ("q", "qd", "tau"),
    "jsim": ("q",), "gravity": ("q",), "nonlinear": ("q", "qd"), "fk": ("q",),
    "transform": ("q", "frames"), "jacobian": ("q", "frames"),
    "id-derivatives": ("q", "qd", "qdd"), "fd-derivatives": ("q", "qd", "tau"),
}
KEYS = ("q", "qd", "qdd", "tau", "gravity", "base_velocity", "base_acceleration", "frames",
        "f_ext")


def coordinate_names(robot: Robot) -> list[str]:
    """The joints whose coordinates make up q (mimic joints follow others)."""
    return [j.name for j in robot.joints if j.mimic is None]


class StateError(ValueError):
    """A state that does not fit the model or the algorithm: the message says why."""


@dataclass(frozen=True)
class State:
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    gravity: np.ndarray
    base_velocity: np.ndarray
    base_acceleration: np.ndarray
    frames: tuple[str, str] | None = None
    f_ext: dict[str, np.ndarray] = field(default_factory=dict)

    def f_ext_list(self, robot: Robot) -> list[np.ndarray | None] | None:
        """Per link (base first), as the algorithms take it."""
        if not self.f_ext:
            return None
        return [self.f_ext.get(lk.name) for lk in robot.links]


def _vector(inputs: Mapping[str, Any], key: str, size: int, what: str) -> np.ndarray:
    value = inputs[key]
    if not isinstance(value, list):
        raise StateError(f"'{key}' must be a list of {size} numbers ({what}), "
                         f"got {type(value).__name__}")
    if len(value) != size:
        raise StateError(f"'{key}' has {len(value)} entries, expected {size} ({what})")
    for k, x in enumerate(value):
        if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
            raise StateError(f"'{key}'[{k}] is {json_repr(x)}: expected a finite number")
    return np.array(value, dtype=float)


def json_repr(x: Any) -> str:
    import json

    try:
        return json.dumps(x)
    except (TypeError, ValueError):
        return repr(x)


def parse_state(robot: Robot, algo: str, inputs: Any) -> State:
    """Check `inputs` (parsed JSON) against the robot and the algorithm."""
    if algo not in ALGORITHMS:
        raise StateError(f"unknown algorithm '{algo}' (one of: {', '.join(ALGORITHMS)})")
    if algo in FLOATING_ONLY and not robot.floating:
        raise StateError(f"'{algo}' needs a floating base; {robot.name} has a fixed base")
    if not isinstance(inputs, dict):
        raise StateError(f"the state must be a JSON object, got {type(inputs).__name__}")
    unknown = sorted(set(inputs) - set(KEYS))
    if unknown:
        raise StateError(f"unknown key '{unknown[0]}' in the state (known: {', '.join(KEYS)})")
    missing = [k for k in REQUIRED[algo] if k not in inputs]
    if missing:
        raise StateError(f"'{algo}' needs '{missing[0]}' in the state")
    if not robot.floating:
        for k in ("base_velocity", "base_acceleration"):
            if k in inputs:
                raise StateError(f"'{k}' given, but {robot.name} has a fixed base")
    names = coordinate_names(robot)
    n = len(names)
    order = f"joints {', '.join(names)}" if n else "no joints"

    def vec(key: str, size: int, what: str, default: Any) -> np.ndarray:
        if key in inputs:
            return _vector(inputs, key, size, what)
        return np.array(default, dtype=float)

    frames = None
    if "frames" in inputs and algo in ("transform", "jacobian"):
        fr = inputs["frames"]
        if (not isinstance(fr, list) or len(fr) != 2
                or not all(isinstance(x, str) for x in fr)):
            raise StateError("'frames' must be a list of two frame names [A, B]")
        for name in fr:
            if not robot.has_frame(name):
                hint = did_you_mean(name, robot.frame_names())
                raise StateError(f"unknown frame '{name}'" + (f" ({hint})" if hint else ""))
        frames = (fr[0], fr[1])
    f_ext: dict[str, np.ndarray] = {}
    if "f_ext" in inputs and algo in WITH_F_EXT:
        fe = inputs["f_ext"]
        if not isinstance(fe, dict):
            raise StateError("'f_ext' must be an object {link name: [6 numbers]}")
        links = {lk.name for lk in robot.links}
        for link in fe:
            if link not in links:
                raise StateError(f"'f_ext': unknown link '{link}'")
            f_ext[link] = _vector(fe, link, 6, f"spatial force on {link} [torque; force]")
    zeros = np.zeros(n)
    return State(
        q=vec("q", n, order, zeros), qd=vec("qd", n, order, zeros),
        qdd=vec("qdd", n, order, zeros), tau=vec("tau", n, order, zeros),
        gravity=vec("gravity", 3, "base coordinates", (0.0, 0.0, -9.81)),
        base_velocity=vec("base_velocity", 6, "[angular; linear]", np.zeros(6)),
        base_acceleration=vec("base_acceleration", 6, "[angular; linear]", np.zeros(6)),
        frames=frames, f_ext=f_ext)

"""One entry point from a robot, an algorithm name and a JSON state to JSON numbers.

Outputs (always `joints`, the joint names in order):
  id         tau; floating: base_wrench (6, [torque; force], base coordinates) and
             tau, for the given base_acceleration
  id-hybrid  floating only, base unactuated: base_acceleration (6) and tau
  fd         qdd; floating (base unactuated): base_acceleration and qdd
  jsim       M (rows): n x n, floating (6 + n) square with the base first
  gravity    tau = g(q); floating: base_wrench and tau at rest
  nonlinear  tau = C(q, qd) qd + g(q); floating: base_wrench and tau with
             base_velocity and zero accelerations
  fk         poses: frame -> 4x4 mapping that frame's coordinates to base coordinates
  transform  X: 4x4 mapping B coordinates to A coordinates (frames = [A, B])
  jacobian   J: 6 x n, rows [angular; linear], B's origin relative to A, in A
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba
from kindsl.algorithms.jacobian import jacobian
from kindsl.algorithms.kinematics import homogeneous, poses
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea, rnea_floating, rnea_hybrid
from kindsl.algorithms.state import State, StateError, parse_state
from kindsl.model import Robot


def _out(x: Any) -> Any:
    return np.asarray(x, dtype=float).tolist()


def evaluate(robot: Robot, algo: str, inputs: Any,
             params: Mapping[str, float] | None = None) -> dict[str, Any]:
    """The reference result of `algo` on the JSON state `inputs` (see
    kindsl.algorithms.state for keys), as a JSON-ready dict. Raises StateError
    (a ValueError) on bad input, with a message for the user."""
    st = parse_state(robot, algo, inputs)
    try:
        md = prepare(robot, params)
    except ValueError as e:  # unknown parameter name
        raise StateError(str(e)) from None
    return {"joints": [j.name for j in robot.joints], **_run(robot, md, algo, st)}


def _run(robot: Robot, md: Any, algo: str, st: State) -> dict[str, Any]:
    g, fl, fext = st.gravity, robot.floating, st.f_ext_list(robot)
    zero = np.zeros(robot.dof)
    if algo == "id":
        if fl:
            w, tau = rnea_floating(md, st.q, st.qd, st.qdd, st.base_velocity,
                                   st.base_acceleration, g, fext)
            return {"base_wrench": _out(w), "tau": _out(tau)}
        return {"tau": _out(rnea(md, st.q, st.qd, st.qdd, g, fext))}
    if algo == "id-hybrid":
        a, tau = rnea_hybrid(md, st.q, st.qd, st.qdd, st.base_velocity, g, fext)
        return {"base_acceleration": _out(a), "tau": _out(tau)}
    if algo in ("gravity", "nonlinear"):
        qd = st.qd if algo == "nonlinear" else zero
        if fl:
            bv = st.base_velocity if algo == "nonlinear" else np.zeros(6)
            w, tau = rnea_floating(md, st.q, qd, zero, bv, np.zeros(6), g)
            return {"base_wrench": _out(w), "tau": _out(tau)}
        return {"tau": _out(rnea(md, st.q, qd, zero, g))}
    if algo == "fd":
        if fl:
            a, qdd = aba_floating(md, st.q, st.qd, st.tau, st.base_velocity, g, fext)
            return {"base_acceleration": _out(a), "qdd": _out(qdd)}
        return {"qdd": _out(aba(md, st.q, st.qd, st.tau, g, fext))}
    if algo == "jsim":
        return {"M": _out(crba(md, st.q))}
    if algo == "fk":
        return {"poses": {k: _out(v) for k, v in poses(md, st.q).items()}}
    assert st.frames is not None  # parse_state requires frames for these
    a_, b_ = st.frames
    if algo == "transform":
        return {"X": _out(homogeneous(md, st.q, a_, b_))}
    if algo == "jacobian":
        return {"J": _out(jacobian(md, st.q, a_, b_))}
    raise StateError(f"unknown algorithm '{algo}'")

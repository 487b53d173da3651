"""The reference (kindsl.algorithms) value of every generated function, for the Python and
Octave tests: random inputs by argument name (in full, as Python and JSON spell them:
base_velocity), and the outputs the reference algorithms give."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba, expanded_parents, ltl
from kindsl.algorithms.derivatives import (
    aba_derivatives,
    coupled_aba_derivatives,
    coupled_rnea_derivatives,
    rnea_derivatives,
)
from kindsl.algorithms.jacobian import jacobian
from kindsl.algorithms.kinematics import homogeneous, poses
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import coriolis_terms, gravity_terms, rnea, rnea_floating, rnea_hybrid
from kindsl.model import Robot
from kindsl.model.coupling import coupling

SIZES = {"gravity": 3, "base_velocity": 6, "base_acceleration": 6}
SCALE = {"q": 1.5, "qd": 1.5, "qdd": 1.5, "tau": 5.0, "base_velocity": 1.0,
         "base_acceleration": 1.0, "f_ext": 3.0}


def random_inputs(robot: Robot, names: list[str], rng: np.random.Generator,
                  batch: tuple[int, ...] = ()) -> dict[str, np.ndarray]:
    """Arrays for the named arguments (params: the defaults, perturbed by up to 10%)."""
    n = robot.dof
    out = {}
    for name in names:
        if name == "gravity":
            out[name] = np.array([0.4, -0.3, -9.81]) + rng.uniform(-0.1, 0.1, (*batch, 3))
        elif name == "params":
            d = np.array([p.default for p in robot.params])
            out[name] = d * (1.0 + rng.uniform(-0.1, 0.1, (*batch, d.size)))
        else:
            size = {"f_ext": 6 * (n + 1)}.get(name, SIZES.get(name, n))
            out[name] = rng.uniform(-SCALE[name], SCALE[name], (*batch, size))
    return out


def reference(robot: Robot, fname: str, x: Mapping[str, Any],
              frames: Mapping[str, tuple[str, str]]) -> tuple[np.ndarray, ...]:
    """The outputs of generated function `fname` for one state (its arguments `x`).

    frames: function name -> (A, B) for the generated transforms and Jacobians."""
    md = prepare(robot, None if "params" not in x else
                 {p.name: float(v) for p, v in zip(robot.params, x["params"], strict=True)})
    n, fl = robot.dof, robot.floating
    q, g = x["q"], x.get("gravity")
    fext = None
    if "f_ext" in x:
        fext = [np.asarray(x["f_ext"][6 * b:6 * b + 6]) for b in range(n + 1)]
    base = fname.removesuffix("_fext")
    z6, zn = np.zeros(6), np.zeros(n)
    if base == "inverse_dynamics_derivatives":
        return id_derivatives_reference(robot, x, fext)
    if base == "forward_dynamics_derivatives":
        return fd_derivatives_reference(robot, x, fext)
    if base == "inverse_dynamics":
        if fl:
            return rnea_floating(md, q, x["qd"], x["qdd"], x["base_velocity"],
                                 x["base_acceleration"], g, fext)
        return (rnea(md, q, x["qd"], x["qdd"], g, fext),)
    if base == "inverse_dynamics_free_base":
        return rnea_hybrid(md, q, x["qd"], x["qdd"], x["base_velocity"], g, fext)
    if base == "gravity_terms":
        if fl:
            return (np.concatenate(rnea_floating(md, q, zn, zn, z6, z6, g)),)
        return (gravity_terms(md, q, g),)
    if base == "coriolis_terms":
        if fl:
            return (np.concatenate(rnea_floating(md, q, x["qd"], zn, x["base_velocity"], z6,
                                                 (0.0, 0.0, 0.0))),)
        return (coriolis_terms(md, q, x["qd"]),)
    if base in ("joint_space_inertia", "inertia_factor", "inertia_inverse"):
        m = crba(md, q)
        if base == "joint_space_inertia":
            return (m,)
        if base == "inertia_factor":
            return (ltl(m, expanded_parents(md)),)
        return (np.linalg.inv(m),)
    if base == "forward_dynamics":
        if fl:
            return aba_floating(md, q, x["qd"], x["tau"], x["base_velocity"], g, fext)
        return (aba(md, q, x["qd"], x["tau"], g, fext),)
    if base == "forward_kinematics":
        p = poses(md, q)
        return (np.array([p[name] for name in robot.frame_names()]),)
    a, b = frames[fname]
    if fname.startswith("transform_"):
        return (homogeneous(md, q, a, b),)
    return (jacobian(md, q, a, b),)


def id_derivatives_reference(robot: Robot, x: Mapping[str, Any],
                             fext: list[np.ndarray] | None) -> tuple[np.ndarray, ...]:
    """inverse_dynamics_derivatives' outputs by the dual-number oracle: dtau_dq,
    dtau_dqd, M (and a floating base's dtau_dgravity), over the independent coordinates
    where joints mimic others; fext per link of the full tree, base first."""
    md = prepare(robot, None if "params" not in x else
                 {p.name: float(v) for p, v in zip(robot.params, x["params"], strict=True)})
    args = (x["q"], x["qd"], x["qdd"], x["gravity"], fext, x.get("base_velocity"),
            x.get("base_acceleration"))
    if any(j.mimic is not None for j in robot.joints):
        d = coupled_rnea_derivatives(md, coupling(robot), *args)
    else:
        d = rnea_derivatives(md, *args)
    return (d.dtau_dq, d.dtau_dqd, d.M, *([d.dtau_dgravity] if robot.floating else []))


def fd_derivatives_reference(robot: Robot, x: Mapping[str, Any],
                             fext: list[np.ndarray] | None) -> tuple[np.ndarray, ...]:
    """forward_dynamics_derivatives' outputs by the dual-number oracle: (a floating
    base's acceleration,) qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, over the independent
    coordinates where joints mimic others; fext per link of the full tree, base first."""
    md = prepare(robot, None if "params" not in x else
                 {p.name: float(v) for p, v in zip(robot.params, x["params"], strict=True)})
    args = (x["q"], x["qd"], x["tau"], x["gravity"], fext, x.get("base_velocity"))
    if any(j.mimic is not None for j in robot.joints):
        d = coupled_aba_derivatives(md, coupling(robot), *args)
    else:
        d = aba_derivatives(md, *args)
    acc = (d.qdd[:6], d.qdd[6:]) if robot.floating else (d.qdd,)
    return (*acc, d.dqdd_dq, d.dqdd_dqd, d.dqdd_dtau)

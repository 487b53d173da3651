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
  id-derivatives  dtau_dq, dtau_dqd, M (= dtau_dqdd); floating: also dtau_dgravity
             (6 + n) x 3; rows [base wrench; tau], columns: q, [base velocity; qd],
             [base acceleration; qdd], gravity (kindsl.algorithms.derivatives)
  fd-derivatives  qdd (floating: base_acceleration and qdd, as fd), dqdd_dq,
             dqdd_dqd, dqdd_dtau (= M^-1's joint-torque columns); rows [base
             acceleration; qdd], columns as id-derivatives'
Matrices are lists of rows.

With mimic joints (Joint.mimic), q, qd, qdd, tau and every result are those
of the independent coordinates (kindsl.model.coupling): the algorithms run on
the full tree and the results are mapped by the chain rule.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba
from kindsl.algorithms.derivatives import (
    FDDerivatives,
    IDDerivatives,
    aba_derivatives,
    coupled_aba_derivatives,
    coupled_rnea_derivatives,
    rnea_derivatives,
)
from kindsl.algorithms.guards import (
    FORWARD,
    NonFiniteResult,
    check_fd_defined,
    check_finite,
    checked_params,
    non_finite_cause,
)
from kindsl.algorithms.jacobian import jacobian
from kindsl.algorithms.kinematics import homogeneous, poses
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea, rnea_floating, rnea_hybrid
from kindsl.algorithms.state import State, StateError, coordinate_names, parse_state
from kindsl.model import Robot
from kindsl.model.coupling import Coupling, coupling, reduce_matrix, reduce_vector


def _out(x: Any) -> Any:
    return np.asarray(x, dtype=float).tolist()


def evaluate(robot: Robot, algo: str, inputs: Any,
             params: Mapping[str, float] | None = None, *,
             allow_nonphysical: bool = False) -> dict[str, Any]:
    """The reference result of `algo` on the JSON state `inputs` (see
    kindsl.algorithms.state for keys), as a JSON-ready dict. Raises StateError
    (a ValueError) on bad input, with a message for the user: NonFiniteResult when
    the numbers overflow; KindslError for a parameter value that the file could not
    hold (not finite, not physical unless `allow_nonphysical`) and for forward
    dynamics of a model with a joint that moves no mass (kindsl.algorithms.guards)."""
    st = parse_state(robot, algo, inputs)
    env = checked_params(robot, params, allow_nonphysical=allow_nonphysical)
    if algo in FORWARD:
        check_fd_defined(robot, env)
    names = coordinate_names(robot)
    with np.errstate(all="ignore"):  # a non-finite result is reported below, not warned
        md = prepare(robot, env)
        try:
            if len(names) < robot.dof:
                result = _run_coupled(robot, md, algo, st, _coupling(robot))
            else:
                result = _run(robot, md, algo, st)
        except np.linalg.LinAlgError:
            raise NonFiniteResult(f"{algo}: the joint-space inertia matrix is singular "
                                  "at this state") from None
        except StateError:
            raise
        except (ArithmeticError, ValueError) as e:
            # math's functions and Python floats (the duals') raise where NumPy's would
            # give inf or NaN: sin of an overflowed mimic coordinate, a zero pivot
            raise NonFiniteResult(f"{algo}: the result is not finite ({e}): "
                                  f"{non_finite_cause(robot, algo, st, env)}") from None
    check_finite(robot, algo, st, env, result)
    return {"joints": names, **result}


def _coupling(robot: Robot) -> Coupling:
    try:
        return coupling(robot)
    except ValueError as e:
        raise StateError(str(e)) from None


def _derivatives(md: Any, algo: str, st: State, fext: Any, c: Coupling | None
                 ) -> dict[str, Any]:
    """id-derivatives or fd-derivatives by the dual-number oracle (over the independent
    coordinates of `c`, where given)."""
    args = (st.q, st.qd, st.qdd if algo == "id-derivatives" else st.tau, st.gravity, fext,
            st.base_velocity)
    if algo == "id-derivatives":
        d = (rnea_derivatives(md, *args, st.base_acceleration) if c is None
             else coupled_rnea_derivatives(md, c, *args, st.base_acceleration))
        return _id_derivatives_json(d, md.floating)
    f = aba_derivatives(md, *args) if c is None else coupled_aba_derivatives(md, c, *args)
    return _fd_derivatives_json(f, md.floating)


def _id_derivatives_json(d: IDDerivatives, floating: bool) -> dict[str, Any]:
    out = {"dtau_dq": _out(d.dtau_dq), "dtau_dqd": _out(d.dtau_dqd), "M": _out(d.M)}
    return {**out, "dtau_dgravity": _out(d.dtau_dgravity)} if floating else out


def _fd_derivatives_json(d: FDDerivatives, floating: bool) -> dict[str, Any]:
    acc = {"base_acceleration": _out(d.qdd[:6]), "qdd": _out(d.qdd[6:])} if floating \
        else {"qdd": _out(d.qdd)}
    return {**acc, "dqdd_dq": _out(d.dqdd_dq), "dqdd_dqd": _out(d.dqdd_dqd),
            "dqdd_dtau": _out(d.dqdd_dtau)}


def _run(robot: Robot, md: Any, algo: str, st: State) -> dict[str, Any]:
    gravity, fl, fext = st.gravity, robot.floating, st.f_ext_list(robot)
    zero = np.zeros(robot.dof)
    if algo in ("id-derivatives", "fd-derivatives"):
        return _derivatives(md, algo, st, fext, None)
    if algo == "id":
        if fl:
            w, tau = rnea_floating(md, st.q, st.qd, st.qdd, st.base_velocity,
                                   st.base_acceleration, gravity, fext)
            return {"base_wrench": _out(w), "tau": _out(tau)}
        return {"tau": _out(rnea(md, st.q, st.qd, st.qdd, gravity, fext))}
    if algo == "id-hybrid":
        a, tau = rnea_hybrid(md, st.q, st.qd, st.qdd, st.base_velocity, gravity, fext)
        return {"base_acceleration": _out(a), "tau": _out(tau)}
    if algo in ("gravity", "nonlinear"):
        qd = st.qd if algo == "nonlinear" else zero
        if fl:
            bv = st.base_velocity if algo == "nonlinear" else np.zeros(6)
            w, tau = rnea_floating(md, st.q, qd, zero, bv, np.zeros(6), gravity)
            return {"base_wrench": _out(w), "tau": _out(tau)}
        return {"tau": _out(rnea(md, st.q, qd, zero, gravity))}
    if algo == "fd":
        if fl:
            a, qdd = aba_floating(md, st.q, st.qd, st.tau, st.base_velocity, gravity, fext)
            return {"base_acceleration": _out(a), "qdd": _out(qdd)}
        return {"qdd": _out(aba(md, st.q, st.qd, st.tau, gravity, fext))}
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


def _run_coupled(robot: Robot, md: Any, algo: str, st: State, c: Coupling) -> dict[str, Any]:
    """Mimic joints: full coordinates q_f = G q + offset, qd_f = G qd; generalised
    forces G^T tau_f, inertia G^T M_f G (the base, if floating, maps to itself)."""
    fl, gravity, fext = robot.floating, st.gravity, st.f_ext_list(robot)
    q, qd, qdd = c.q_full(st.q), c.v_full(st.qd), c.v_full(st.qdd)
    zero = np.zeros(robot.dof)
    if algo in ("id-derivatives", "fd-derivatives"):
        return _derivatives(md, algo, st, fext, c)
    if algo in ("fk", "transform"):
        return _run(robot, md, algo, dataclasses.replace(st, q=q))
    if algo == "jacobian":
        assert st.frames is not None
        return {"J": _out(jacobian(md, q, *st.frames) @ c.matrix)}

    def forces(qd_f: np.ndarray, qdd_f: np.ndarray, bv: np.ndarray, ba: np.ndarray,
               with_ext: bool) -> np.ndarray:
        """G^T of the full generalised forces, base wrench first when floating."""
        fe = fext if with_ext else None
        if fl:
            w, tau = rnea_floating(md, q, qd_f, qdd_f, bv, ba, gravity, fe)
            return reduce_vector(c, np.concatenate([w, tau]), floating=True)
        return reduce_vector(c, rnea(md, q, qd_f, qdd_f, gravity, fe))

    def split(x: np.ndarray, key: str, base_key: str) -> dict[str, Any]:
        return {base_key: _out(x[:6]), key: _out(x[6:])} if fl else {key: _out(x)}

    z6 = np.zeros(6)
    if algo == "id":
        return split(forces(qd, qdd, st.base_velocity, st.base_acceleration, True),
                     "tau", "base_wrench")
    if algo == "gravity":
        return split(forces(zero, zero, z6, z6, False), "tau", "base_wrench")
    if algo == "nonlinear":
        return split(forces(qd, zero, st.base_velocity, z6, False), "tau", "base_wrench")
    m = reduce_matrix(c, crba(md, q), floating=fl)
    if algo == "jsim":
        return {"M": _out(m)}
    h = forces(qd, zero, st.base_velocity, z6, True)
    if algo == "fd":
        rhs = np.concatenate([z6, st.tau]) if fl else st.tau
        return split(np.linalg.solve(m, rhs - h), "qdd", "base_acceleration")
    if algo == "id-hybrid":
        a = -np.linalg.solve(m[:6, :6], m[:6, 6:] @ st.qdd + h[:6])
        return {"base_acceleration": _out(a), "tau": _out(m[6:, :6] @ a + m[6:, 6:] @ st.qdd
                                                          + h[6:])}
    raise StateError(f"unknown algorithm '{algo}'")

"""The partial derivatives of forward dynamics, traced: GRiD's composition.

M(q) qdd = tau - h(q, qd) (a floating base's row unactuated: its wrench zero), so at
qdd = FD(q, qd, tau), with ID(q, qd, qdd) = M qdd + h:
    dqdd/dq = -M^-1 dID/dq,  dqdd/d[base_v; qd] = -M^-1 dID/d[base_v; qd],
    dqdd/dtau = M^-1's joint-torque columns
(kindsl.algorithms.derivatives' coupled_aba_derivatives, the oracle for mimic joints,
by the same identities). Traced here:
  1. M from the ID derivatives' own pass (kindsl.codegen.derivatives; its entries do not
     depend on qdd, so the second pass below shares their nodes), its L^T L factor;
  2. qdd by the factor: h = ID(q, qd, 0), then the solve (the factor serves M^-1 too,
     which ABA would not give);
  3. the ID derivatives at that qdd (and base acceleration), over the function's
     coordinates (mimic joints: G^T ... G by the coupling);
  4. M^-1 from the factor.
The product -M^-1 [dtau_dq dtau_dqd], O(kv^2 (n + kv)), is the caller's ProductLoop
(kindsl.ir.function): a loop in C and C++, a matrix product in NumPy and Octave.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from kindsl.codegen.coupling import Direct, Out, Space
from kindsl.codegen.derivatives import id_derivatives
from kindsl.codegen.dynamics import State, inverse_dynamics, ltl_inverse, ltl_solve
from kindsl.codegen.symbolic import SymModel
from kindsl.ir.function import Output
from kindsl.ir.graph import Num


@dataclass
class TracedFD:
    """What forward_dynamics_derivatives computes straight-line, over the function's
    coordinates (kv: a floating base's 6, then the k joint coordinates)."""

    acc: list[Num]  # [base acceleration (6, floating); qdd (k)]
    minv: list[Num]  # M^-1, kv x kv, row-major
    dtau: list[Num]  # [dtau_dq dtau_dqd] at qdd = FD, kv x (k + kv), row-major


def traced_fd_derivatives(sm: SymModel, st: State, c: Direct) -> TracedFD:
    """Steps 1-4 of the module's doc: st holds q, qd, tau, gravity, a floating base's
    base_v and f_ext (st.q, st.qd over the tree, expanded; tau over the coordinates)."""
    assert st.qd is not None and st.tau is not None
    g, fl = sm.graph, st.base_v is not None
    zero6 = [0.0] * 6 if fl else None
    m = id_derivatives(sm, replace(st, qdd=None, base_a=zero6)).M
    nv = len(st.qd) + (6 if fl else 0)
    lm = c.factor(g, [list(m[r * nv:(r + 1) * nv]) for r in range(nv)])
    wrench, h = inverse_dynamics(sm, replace(st, qdd=None, base_a=zero6))
    acc = ltl_solve(lm, c.rhs(g, h, st.tau, wrench if fl else None), g)
    base_a = acc[:6] if fl else None
    d = id_derivatives(sm, replace(st, qdd=c.expand(g, acc[len(acc) - c.k:], False),
                                   base_a=base_a))
    n = len(st.qd)
    dq = c.reduce(g, "forward_dynamics_derivatives",
                  Out(Output("dtau_dq", nv, n, tuple(d.dtau_dq), ""), Space.COORD, Space.JOINT,
                      general=True))
    dv = c.reduce(g, "forward_dynamics_derivatives",
                  Out(Output("dtau_dqd", nv, nv, tuple(d.dtau_dqd), ""), Space.COORD,
                      Space.COORD, general=True))
    kv = c.kv
    dtau = [x for r in range(kv) for x in (*dq.values[r * dq.cols:(r + 1) * dq.cols],
                                           *dv.values[r * kv:(r + 1) * kv])]
    minv = [x for row in ltl_inverse(lm, g) for x in row]
    return TracedFD(acc, minv, dtau)

"""The partial derivatives of forward dynamics, traced: GRiD's composition.

M(q) qdd = tau - h(q, qd) (a floating base's row unactuated: its wrench zero), so at
qdd = FD(q, qd, tau), with ID(q, qd, qdd) = M qdd + h:
    dqdd/dq = -M^-1 dID/dq,  dqdd/d[base_v; qd] = -M^-1 dID/d[base_v; qd],
    dqdd/dtau = M^-1's joint-torque columns
(kindsl.algorithms.derivatives' coupled_aba_derivatives, the oracle for mimic joints,
by the same identities). Traced here:
  1. M from the ID derivatives' own pass (kindsl.codegen.derivatives; its entries do not
     depend on qdd, so the second pass below shares their nodes), its L^T L factor;
  2. qdd by the factor: h = ID(q, qd, 0), then the solve (the factor serves the
     derivatives too, which ABA would not give);
  3. the ID derivatives at that qdd (and base acceleration), over the function's
     coordinates (mimic joints: G^T ... G by the coupling).
The rest, -M^-1 [dtau_dq dtau_dqd -E] (E: the identity's joint columns, so that the
last block is dqdd_dtau, with no straight-line M^-1), is the caller's ProductLoop
(kindsl.ir.function): two triangular solves with the factor, O(nnz(L) (2n + kv)),
looped in every target.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from kindsl.codegen.coupling import Direct, Out, Space
from kindsl.codegen.derivatives import IdDerivatives, id_derivatives
from kindsl.codegen.dynamics import State, inverse_dynamics, ltl_solve
from kindsl.codegen.symbolic import SymModel
from kindsl.ir.function import Output
from kindsl.ir.graph import Num


@dataclass
class TracedFD:
    """What forward_dynamics_derivatives computes straight-line, over the function's
    coordinates (kv: a floating base's 6, then the k joint coordinates)."""

    acc: list[Num]  # [base acceleration (6, floating); qdd (k)]
    factor: list[Num]  # L with L^T L = M, kv x kv, row-major
    inverses: list[Num]  # 1 / L_kk
    rhs: list[Num]  # [dtau_dq dtau_dqd -E] at qdd = FD, kv x (2k + kv), row-major
    ids: IdDerivatives  # step 3's pass (its `looped` pairs: DotLoops into rhs)


def traced_fd_derivatives(sm: SymModel, st: State, c: Direct, loops: bool = False
                          ) -> TracedFD:
    """Steps 1-3 of the module's doc: st holds q, qd, tau, gravity, a floating base's
    base_v and f_ext (st.q, st.qd over the tree, expanded; tau over the coordinates);
    `loops`: step 3's pair terms traced for loops (id_derivatives')."""
    assert st.qd is not None and st.tau is not None
    g, fl = sm.graph, st.base_v is not None
    zero6: list[Num] | None = [0.0] * 6 if fl else None
    m = id_derivatives(sm, replace(st, qdd=None, base_a=zero6)).M
    nv = len(st.qd) + (6 if fl else 0)
    lm = c.factor(g, [list(m[r * nv:(r + 1) * nv]) for r in range(nv)])
    wrench, h = inverse_dynamics(sm, replace(st, qdd=None, base_a=zero6))
    acc = ltl_solve(lm, c.rhs(g, h, st.tau, wrench if fl else None), g)
    base_a = acc[:6] if fl else None
    d = id_derivatives(sm, replace(st, qdd=c.expand(g, acc[len(acc) - c.k:], False),
                                   base_a=base_a), loops)
    n = len(st.qd)
    dq = c.reduce(g, "forward_dynamics_derivatives",
                  Out(Output("dtau_dq", nv, n, tuple(d.dtau_dq), ""), Space.COORD, Space.JOINT,
                      general=True))
    dv = c.reduce(g, "forward_dynamics_derivatives",
                  Out(Output("dtau_dqd", nv, nv, tuple(d.dtau_dqd), ""), Space.COORD,
                      Space.COORD, general=True))
    kv, k = c.kv, c.k
    rhs = [x for r in range(kv) for x in (*dq.values[r * k:(r + 1) * k],
                                          *dv.values[r * kv:(r + 1) * kv],
                                          *(-1.0 if r == kv - k + j else 0.0 for j in range(k)))]
    return TracedFD(acc, [x for row in lm for x in row], [1.0 / lm[r][r] for r in range(kv)],
                    rhs, d)

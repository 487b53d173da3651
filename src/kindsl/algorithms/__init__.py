"""The reference dynamics: the textbook oracle that kindsl eval and the tests use.

Every algorithm has two implementations, on purpose: this one, short and in the
notation of Featherstone's RBDA (6D spatial algebra, kindsl.spatial), and the
production one in kindsl.codegen, formulated for few operations once traced
into the IR (3-vector Newton-Euler, regrouped inertias, slid link frames). The
tests compare the two, and both against Pinocchio; the code generator never
runs this package.

Conventions: spatial vectors [angular; linear]; link b's quantities in link b
coordinates; link 0 is the base, link b = i + 1 is moved by joint i
(robot.joints order, which is also the order of q, qd, qdd, tau). A floating
base's velocity and acceleration are spatial vectors in base coordinates;
`gravity` is a 3-vector in base coordinates (default (0, 0, -9.81)).

Scalars: state arguments are sequences of floats or of other scalars that
overload + - * / and unary minus; trigonometry and sqrt come from the `ops`
namespace (sin, cos, sqrt; default `ops.NUMERIC`, plain math), so that dual
numbers can run through the same code as an oracle for derivatives. No algorithm
branches on a value or calls NumPy math on state; divisions only in ABA's
D^-1, the L^T L pivots and the 6x6 base solves. Results are NumPy arrays,
float64 or dtype=object. A product of a scalar and an array is written
array * scalar (NumPy then calls the scalar's __rmul__ per entry); entries
that do not depend on the state stay floats (a leaf's M_ii, say), so ops
functions and other scalars must accept plain floats too.

Mimic joints (Joint.mimic): the algorithms treat every joint as independent;
`evaluate` maps to the independent coordinates (kindsl.model.coupling).

Step 1, constants (prepare.py):
    md = prepare(robot, params=None, ops=NUMERIC) -> ModelData
        params: runtime parameter values by name (defaults from the model;
        floats, or other scalars). ModelData: parents (n, link index
        of each joint's parent), kinds (n), tree (n Transform: jointframe_X_parent
        as (E, r)), inertia (n + 1 RigidInertia, in link coordinates),
        frames (name -> FrameData: link, pose = frame_X_link; kindsl.model).

Step 2, algorithms over md + state (each returns arrays):
  kinematics.py
    joint_transforms(md, q, ops) -> [Composite] (n): child_X_parent, the
        joint's rotation about / translation along z applied after the tree
        transform (two steps, so the zeros of Rz survive).
    link_transforms(md, q, ops) -> [Transform] (n + 1): link_X_base.
    poses(md, q, ops) -> {frame: 4x4}: maps frame coordinates to base coordinates.
    relative_transform(md, q, a, b, ops) -> Transform B_X_A;
    homogeneous(md, q, a, b, ops) -> 4x4 A_T_B (maps B coordinates to A).
    motion_transform(md, q, a, b, ops) -> 6x6 A_X_B (motion, B coordinates to A);
    force_transform(md, q, a, b, ops) -> 6x6 A_X*_B (force, B coordinates to A).
  jacobian.py
    jacobian(md, q, a, b, ops) -> 6 x n A_J_B: rows [angular; linear]; the
        velocity of frame B's origin relative to frame A, in A coordinates
        (joints between A and B only; for A = base the geometric Jacobian).
  rnea.py
    rnea(md, q, qd, qdd, gravity, f_ext=None, ops) -> tau (n), fixed base.
        f_ext: None or per link (n + 1) None | spatial force in link coordinates.
    gravity_terms(md, q, gravity, ops) -> g (n)
    nonlinear_terms(md, q, qd, gravity, ops) -> C qd + g (n)
    coriolis_terms(md, q, qd, ops) -> C qd (n)
    rnea_floating(md, q, qd, qdd, base_velocity, base_acceleration, gravity,
        f_ext=None, ops) -> (base_wrench (6), tau (n))
    rnea_hybrid(md, q, qd, qdd, base_velocity, gravity, f_ext=None, ops)
        -> (base_acceleration (6), tau (n)): unactuated base.
  crba.py
    crba(md, q, ops) -> M: n x n fixed; (6 + n) square floating, base first.
    expanded_parents(md) -> lambda (size of M): the tree's parent of each
        row of M (-1 for the root), base DoFs as a chain.
    ltl(M, lam, ops) -> L: lower triangular with M = L^T L, fill-in only
        along the tree's branches (RBDA 6.5).
    ltl_solve(L, lam, b) -> M^-1 b;   ltl_inverse(L, lam) -> M^-1.
  aba.py
    aba(md, q, qd, tau, gravity, f_ext=None, ops) -> qdd (n), fixed base.
    aba_floating(md, q, qd, tau, base_velocity, gravity, f_ext=None, ops)
        -> (base_acceleration (6), qdd (n)), zero base wrench.
  derivatives.py (dual numbers, dual.py, through rnea and aba: the oracle)
    rnea_derivatives(md, q, qd, qdd, gravity, f_ext, base_velocity,
        base_acceleration) -> IDDerivatives: tau, dtau_dq, dtau_dqd, M,
        dtau_dgravity (floating: base wrench rows first, base velocity columns
        first; the layout and Pinocchio's free-flyer columns: the module docstring).
    aba_derivatives(md, q, qd, tau, gravity, f_ext, base_velocity)
        -> FDDerivatives: qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, dqdd_dgravity.
    coupled_rnea_derivatives, coupled_aba_derivatives(md, coupling, ...): the
        same over the independent coordinates of mimic joints.

Step 3, the numbers `kindsl eval` prints: evaluate(robot, algo, inputs, params)
(reference.py); parse_state(robot, algo, inputs) validates a JSON state.
"""

from kindsl.algorithms.reference import evaluate
from kindsl.algorithms.state import ALGORITHMS, State, StateError, parse_state

__all__ = ["ALGORITHMS", "State", "StateError", "evaluate", "parse_state"]

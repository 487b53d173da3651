"""Mimic couplings as a linear map onto the independent coordinates.

With mimic joints (Joint.mimic), the full coordinates follow the independent
ones: q_full = G q + offset, qd_full = G qd, qdd_full = G qdd, where G (n x k)
has one 1 per independent joint and the multiplier in a mimic joint's row.
By the chain rule (virtual work), the coupled dynamics are
    tau = G^T ID(q_full, qd_full, qdd_full),     M = G^T M_full G,
    qdd = M^-1 (tau - G^T ID(q_full, qd_full, 0)).
A floating base's six coordinates come first and are their own (identity).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kindsl.model.robot import Robot


@dataclass(frozen=True)
class Coupling:
    """independent: full joint index of each independent coordinate (k); matrix: G, n x k;
    offset: n. Joint coordinates only (no floating base)."""

    independent: tuple[int, ...]
    matrix: np.ndarray
    offset: np.ndarray

    def q_full(self, q: np.ndarray) -> np.ndarray:
        return self.matrix @ np.asarray(q, dtype=float) + self.offset

    def v_full(self, v: np.ndarray) -> np.ndarray:
        return self.matrix @ np.asarray(v, dtype=float)

    def with_base(self) -> np.ndarray:
        """G of the floating-base coordinates (6 + n) x (6 + k), base block identity."""
        n, k = self.matrix.shape
        out = np.zeros((6 + n, 6 + k))
        out[:6, :6] = np.eye(6)
        out[6:, 6:] = self.matrix
        return out


def coupling(robot: Robot) -> Coupling:
    """The coupling of a robot's mimic joints (the identity when it has none)."""
    indep = tuple(i for i, j in enumerate(robot.joints) if j.mimic is None)
    col = {i: c for c, i in enumerate(indep)}
    mat = np.zeros((robot.dof, len(indep)))
    offset = np.zeros(robot.dof)
    for i, j in enumerate(robot.joints):
        if j.mimic is None:
            mat[i, col[i]] = 1.0
        else:
            target = robot.joint_index(j.mimic.joint)
            if robot.joints[target].mimic is not None:
                raise ValueError(f"joint '{j.name}' mimics '{j.mimic.joint}', itself a mimic")
            mat[i, col[target]] = j.mimic.multiplier
            offset[i] = j.mimic.offset
    return Coupling(indep, mat, offset)


def reduce_vector(c: Coupling, tau_full: np.ndarray, floating: bool = False) -> np.ndarray:
    """G^T tau: generalised forces of the full coordinates onto the independent ones."""
    mat = c.with_base() if floating else c.matrix
    return mat.T @ np.asarray(tau_full, dtype=float)


def reduce_matrix(c: Coupling, m_full: np.ndarray, floating: bool = False) -> np.ndarray:
    """G^T M G: the inertia matrix of the independent coordinates."""
    mat = c.with_base() if floating else c.matrix
    return mat.T @ np.asarray(m_full, dtype=float) @ mat

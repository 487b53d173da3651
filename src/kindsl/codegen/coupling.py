"""How a generated function's coordinates relate to the traced tree's: the strategy the
function builder (kindsl.codegen.functions) is given, and the space of each output that
says how the strategy reduces it.

Direct: the function's coordinates are the tree's joints (nothing to expand or reduce).
kindsl.codegen.mimic.MimicCoupling: independent coordinates that mimic joints follow.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from kindsl.codegen.dynamics import crba_rhs, ltl, ltl_solve
from kindsl.ir import Graph
from kindsl.ir.function import Output
from kindsl.ir.graph import Num
from kindsl.model import Robot


class Space(Enum):
    """What an output's rows or columns run over."""

    FRAME = "frame"  # none of the coordinates: a pose's, a wrench's, a base quantity's entries
    JOINT = "joint"  # the tree's joints, one each (tau, a Jacobian's columns)
    COORD = "coord"  # a floating base's 6 coordinates, then the joints (g, c, M)
    REDUCED = "reduced"  # the function's own coordinates, already (qdd, L, Minv)


@dataclass(frozen=True)
class Out:
    """A traced output and the spaces of its rows and columns."""

    output: Output
    rows: Space = Space.FRAME
    cols: Space = Space.FRAME
    # a matrix reduced on each side by its space, G_rows^T A G_cols, no symmetry assumed
    # (a derivative's); else a vector, a symmetric M or a Jacobian, as its spaces say
    general: bool = False


class Direct:
    """The function's coordinates are the tree's joints."""

    keeps_tree = True  # M keeps the tree's sparsity: ABA and the sparse factor apply
    factor_doc = "keeping the tree's sparsity"
    factor_word = ""
    fd_how = "M and its L^T L factor"

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.k = robot.dof  # coordinates of the function's q, qd, qdd, tau
        self.kv = self.k + (6 if robot.floating else 0)

    def coordinate_doc(self, doc: str) -> str:
        return doc

    def expand(self, g: Graph, x: list[Num], offset: bool) -> list[Num]:
        """The tree's joint coordinates from the function's (offset: positions)."""
        return x

    def reduce_matrix(self, g: Graph, m: list[list[Num]]) -> list[list[Num]]:
        """M over the function's coordinates from M over the tree's."""
        return m

    def reduce(self, g: Graph, fn_name: str, o: Out) -> Output:
        """The output over the function's coordinates."""
        return o.output

    def factor(self, g: Graph, m: list[list[Num]]) -> list[list[Num]]:
        """The L^T L factor of M over the function's coordinates, M over the tree's."""
        return ltl(self.reduce_matrix(g, m), g)

    def rhs(self, g: Graph, h: list[Num], tau: list[Num], wrench: list[Num] | None
            ) -> list[Num]:
        """The right-hand side of forward dynamics over the function's coordinates,
        tau - h (a floating base's -wrench first), h over the tree."""
        return crba_rhs(tau, h, wrench)

    def solve(self, g: Graph, m: list[list[Num]], h: list[Num], tau: list[Num],
              wrench: list[Num] | None) -> list[Num]:
        """Forward dynamics by M: x with M x = tau - h (a floating base's -wrench first),
        M and h over the tree, tau over the function's coordinates."""
        lm = self.factor(g, m)
        return ltl_solve(lm, self.rhs(g, h, tau, wrench), g)

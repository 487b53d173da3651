"""The reference algorithms run unchanged on non-float scalars through their `ops`
namespace (dual numbers will, for derivatives): no float conversion, no NumPy math, no
branch on a value."""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from kindsl.algorithms.aba import aba, aba_floating
from kindsl.algorithms.crba import crba, expanded_parents, ltl
from kindsl.algorithms.jacobian import jacobian
from kindsl.algorithms.kinematics import homogeneous
from kindsl.algorithms.prepare import prepare
from kindsl.algorithms.rnea import rnea, rnea_floating, rnea_hybrid
from kindsl.model import Inertia, Joint, JointKind, Link, Param, Pose, Robot, expr
from kindsl.model.random_tree import random_tree


class Num:
    """A scalar that only does + - * / and negation; any other use fails."""

    __slots__ = ("x",)

    def __init__(self, x: float) -> None:
        self.x = float(x)

    @staticmethod
    def _v(o: Any) -> float:
        if isinstance(o, Num):
            return o.x
        if isinstance(o, int | float):
            return float(o)
        raise TypeError(f"unexpected operand {type(o)}")

    def __add__(self, o: Any) -> Num: return Num(self.x + self._v(o))
    def __radd__(self, o: Any) -> Num: return Num(self._v(o) + self.x)
    def __sub__(self, o: Any) -> Num: return Num(self.x - self._v(o))
    def __rsub__(self, o: Any) -> Num: return Num(self._v(o) - self.x)
    def __mul__(self, o: Any) -> Num: return Num(self.x * self._v(o))
    def __rmul__(self, o: Any) -> Num: return Num(self._v(o) * self.x)
    def __truediv__(self, o: Any) -> Num: return Num(self.x / self._v(o))
    def __rtruediv__(self, o: Any) -> Num: return Num(self._v(o) / self.x)
    def __neg__(self) -> Num: return Num(-self.x)

    def __bool__(self) -> bool:
        raise TypeError("branch on a traced value")

    def __float__(self) -> float:
        raise TypeError("float() of a traced value")

    def __lt__(self, o: Any) -> bool:
        raise TypeError("comparison of a traced value")

    __gt__ = __le__ = __ge__ = __lt__


class NumOps:
    calls: ClassVar[list[str]] = []

    @staticmethod
    def sin(a: Any) -> Num:
        NumOps.calls.append("sin")
        return Num(math.sin(Num._v(a)))  # constants too (a leaf's M_ii)

    @staticmethod
    def cos(a: Any) -> Num:
        NumOps.calls.append("cos")
        return Num(math.cos(Num._v(a)))  # constants too (a leaf's M_ii)

    @staticmethod
    def sqrt(a: Any) -> Num:
        NumOps.calls.append("sqrt")
        return Num(math.sqrt(Num._v(a)))  # constants too (a leaf's M_ii)


def _val(a: Any) -> np.ndarray:
    return np.vectorize(lambda v: v.x if isinstance(v, Num) else float(v),
                        otypes=[float])(np.asarray(a, dtype=object))


def _box(a: np.ndarray) -> list[Num]:
    return [Num(x) for x in a]


def test_same_numbers_with_traced_scalars() -> None:
    for floating in (False, True):
        robot = random_tree(8, seed=3, floating=floating, branching=0.5, prismatic=0.3)
        md, rng, n = prepare(robot), np.random.default_rng(3), robot.dof
        q, qd, qdd = rng.normal(size=(3, n))
        g = (0.1, 0.2, -9.8)
        sq, sqd, sqdd = _box(q), _box(qd), _box(qdd)
        ops = NumOps
        names = robot.frame_names()
        m = crba(md, sq, ops)
        assert np.allclose(_val(m), crba(md, q))
        assert np.allclose(_val(ltl(m, expanded_parents(md), ops)), ltl(crba(md, q),
                                                                       expanded_parents(md)))
        assert np.allclose(_val(homogeneous(md, sq, names[1], names[-1], ops)),
                           homogeneous(md, q, names[1], names[-1]))
        assert np.allclose(_val(jacobian(md, sq, names[1], names[-1], ops)),
                           jacobian(md, q, names[1], names[-1]))
        if floating:
            bv, ba = rng.normal(size=(2, 6))
            for sym, num in ((rnea_floating(md, sq, sqd, sqdd, _box(bv), _box(ba), g, ops=ops),
                              rnea_floating(md, q, qd, qdd, bv, ba, g)),
                             (rnea_hybrid(md, sq, sqd, sqdd, _box(bv), g, ops=ops),
                              rnea_hybrid(md, q, qd, qdd, bv, g)),
                             (aba_floating(md, sq, sqd, sqdd, _box(bv), g, ops=ops),
                              aba_floating(md, q, qd, qdd, bv, g))):
                assert np.allclose(_val(sym[0]), num[0])
                assert np.allclose(_val(sym[1]), num[1])
        else:
            assert np.allclose(_val(rnea(md, sq, sqd, sqdd, g, ops=ops)), rnea(md, q, qd, qdd, g))
            assert np.allclose(_val(aba(md, sq, sqd, sqdd, g, ops=ops)), aba(md, q, qd, qdd, g))
    assert {"sin", "cos", "sqrt"} <= set(NumOps.calls)


def test_runtime_parameters_are_inputs() -> None:
    """A model value that is an expression of a parameter takes the value given
    to prepare (floats here, symbols when traced) and its default otherwise."""
    m1, ll = expr.param("m1"), expr.param("ll")
    base = Link("base", 0)
    links = [Link("a", 1, Inertia(m1, (0.5, 0.0, 0.0), ((0.01, 0, 0), (0, 0.3, 0), (0, 0, 0.3))),
                  "ja"),
             Link("b", 2, Inertia(1.0, (0.0, 0.0, 0.5), ((0.3, 0, 0), (0, 0.3, 0), (0, 0, 0.01))),
                  "jb")]
    joints = [Joint("ja", JointKind.REVOLUTE, "base", "a"),
              Joint("jb", JointKind.PRISMATIC, "a", "b",
                    Pose((ll, 0.0, 0.0), (-math.pi / 2, 0, 0)))]
    robot = Robot.build("p", base, links, joints,
                        params=(Param("m1", 1.0), Param("ll", 1.0)))
    q = [0.3, 0.2]
    g = (0.0, -9.81, 0.0)
    default = rnea(prepare(robot), q, [0, 0], [1, 1], g)
    assert np.allclose(default, rnea(prepare(robot, {"m1": 1.0, "ll": 1.0}), q, [0, 0], [1, 1], g))
    heavier = rnea(prepare(robot, {"m1": 2.0}), q, [0, 0], [1, 1], g)
    assert not np.allclose(default, heavier)
    traced = rnea(prepare(robot, {"m1": Num(2.0), "ll": Num(1.0)}, NumOps), _box(np.array(q)),
                  _box(np.zeros(2)), _box(np.ones(2)), g, ops=NumOps)
    assert np.allclose(_val(traced), heavier)

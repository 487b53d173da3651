"""The robot model that every later stage consumes."""

from kindsl.model.expr import Expr, Value, evaluate
from kindsl.model.robot import (
    Frame,
    Inertia,
    Joint,
    JointKind,
    Limits,
    Link,
    Mimic,
    Param,
    Pose,
    Robot,
)

__all__ = [
    "Expr", "Frame", "Inertia", "Joint", "JointKind", "Limits", "Link", "Mimic", "Param",
    "Pose", "Robot", "Value", "evaluate",
]

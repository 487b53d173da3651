"""The robot model that every later stage consumes."""

from kindsl.model.expr import Expr, Value, evaluate
from kindsl.model.robot import (
    Frame,
    FrameData,
    Inertia,
    Joint,
    JointKind,
    Limits,
    Link,
    Mimic,
    Param,
    Pose,
    Robot,
    find_frame,
    parallel_axis,
)

__all__ = [
    "Expr", "Frame", "FrameData", "Inertia", "Joint", "JointKind", "Limits", "Link", "Mimic",
    "Param", "Pose", "Robot", "Value", "evaluate", "find_frame", "parallel_axis",
]

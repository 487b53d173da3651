"""Every URDF of example-robot-data: our model's reference dynamics (ID, FD, M,
frame poses) equal Pinocchio's on the same file read by Pinocchio's own
parser, fixed base and floating base, to 1e-9 relative."""

from __future__ import annotations

from pathlib import Path

import pytest

from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from urdf_helpers import ERD, assert_same, ours, pinocchio_model, state, theirs

ALL = sorted(str(p.relative_to(ERD)) for p in ERD.rglob("*.urdf"))

# Robots not compared, and why (each reason is checked below, so it cannot go stale).
SKIPPED = {
    "ur_description/urdf/ur3.urdf": "an empty <robot> without links or a name: "
                                    "Pinocchio refuses it too",
}
# One rigid body (every joint fixed): refused with `no-joint`, as every model without joints.
NO_JOINT = ("hector_description/robots/quadrotor_base.urdf",
            "iris_description/robots/iris_simple.urdf")
# Real files with a body that no rigid body has (a negative principal moment
# about the CoM): read with allow_nonphysical, after checking that the error is reported.
NONPHYSICAL = {
    "tiago_description/robots/tiago.urdf": "base_antenna_left_link",
    "tiago_description/robots/tiago_dual.urdf": "base_antenna_left_link",
    "tiago_description/robots/tiago_no_hand.urdf": "base_antenna_left_link",
    "romeo_description/urdf/romeo_laas_small.urdf": "body",
}
REQUIRED = ("ur5_robot", "panda", "solo12", "hyq_no_sensors", "anymal", "talos_full_v2",
            "icub", "baxter", "tiago", "romeo")


def test_required_robots_are_compared() -> None:
    stems = {Path(p).stem for p in ALL if p not in SKIPPED}
    assert set(REQUIRED) <= stems


@pytest.mark.parametrize("rel", sorted(SKIPPED))
def test_skipped_robot_is_refused(rel: str) -> None:
    robot, diags = load_urdf(ERD / rel, LoadOptions())
    assert robot is None and any(d.is_error for d in diags)


@pytest.mark.parametrize("rel", NO_JOINT)
@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_robot_without_joints_is_refused(rel: str, floating: bool) -> None:
    robot, diags = load_urdf(ERD / rel, LoadOptions(floating_base=floating))
    assert robot is None and [d.code for d in diags if d.is_error] == ["no-joint"]


@pytest.mark.parametrize("rel", [p for p in ALL if p not in SKIPPED and p not in NO_JOINT])
@pytest.mark.parametrize("floating", [False, True], ids=["fixed", "floating"])
def test_dynamics_equal_pinocchio(rel: str, floating: bool) -> None:
    path = ERD / rel
    if rel in NONPHYSICAL:
        robot, diags = load_urdf(path, LoadOptions(floating_base=floating))
        assert robot is None
        assert any(d.code == "inertia-not-psd" and NONPHYSICAL[rel] in d.message
                   for d in diags)
    robot, diags = load_urdf(path, LoadOptions(floating_base=floating,
                                               allow_nonphysical=rel in NONPHYSICAL))
    assert robot is not None, [str(d.loc) + " " + d.message for d in diags if d.is_error]
    assert robot.floating == floating
    # A joint that moves only massless links makes M singular: no forward dynamics.
    with_fd = not any(d.code == "massless-joint" for d in diags)
    s = state(robot.dof, seed=len(rel), floating=floating)
    a = ours(robot, s, with_fd)
    b = theirs(pinocchio_model(path, floating), robot, s, with_fd)
    assert_same(a, b)

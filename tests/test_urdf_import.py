"""URDF import details: angle conversions, joint axes onto z, frames kept by name,
fixed-joint merging, limits, floating roots, names; checked against Pinocchio's
own URDF parser where it has an opinion."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kindsl
from kindsl.io import rotations as rot
from kindsl.io.urdf import load_urdf, urdf_link_frame
from kindsl.loader import LoadOptions
from urdf_helpers import assert_close, assert_same, erd, ours, pinocchio_model, state, theirs

DATA = Path(__file__).parent / "data" / "urdf"
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

angle = st.floats(-4.0, 4.0)
near_lock = st.floats(-1e-6, 1e-6).map(lambda e: math.pi / 2 + e)


@settings(max_examples=300, deadline=None)
@given(angle, st.one_of(angle, near_lock, st.just(math.pi / 2), st.just(-math.pi / 2)), angle)
def test_angle_conversions_rebuild_the_matrix(a: float, b: float, c: float) -> None:
    r = rot.from_xyz(a, b, c)
    assert np.abs(rot.from_xyz(*rot.to_xyz(r)) - r).max() < 1e-14
    r = rot.from_rpy(a, b, c)
    assert np.abs(rot.from_rpy(*rot.to_rpy(r)) - r).max() < 1e-14


def test_rpy_is_fixed_axis_xyz() -> None:
    r = rot.from_rpy(0.1, 0.2, 0.3)
    assert np.allclose(r, rot.rz(0.3) @ rot.ry(0.2) @ rot.rx(0.1))


@pytest.mark.parametrize("axis", [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1),
                                  (0, 0, -1), (0.36, -0.48, 0.8), (-0.6, 0.0, 0.8),
                                  (0.0, 1e-9, -1.0)])
def test_z_onto_axis(axis: tuple[float, float, float]) -> None:
    a = np.array(axis, dtype=float) / np.linalg.norm(axis)
    r = rot.z_onto(a)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-15)
    assert np.allclose(r @ [0.0, 0.0, 1.0], a, atol=1e-15)
    if sorted(np.abs(axis)) == [0, 0, 1]:
        assert set(r.flatten()) <= {0.0, 1.0, -1.0}  # exact for coordinate axes


@pytest.mark.parametrize("floating", [False, True])
def test_skewed_and_negative_axes_equal_pinocchio(floating: bool) -> None:
    path = DATA / "axes.urdf"
    robot, ds = load_urdf(path, LoadOptions(floating_base=floating))
    assert robot is not None and not [d for d in ds if d.is_error]
    s = state(robot.dof, 3, floating)
    assert_same(ours(robot, s), theirs(pinocchio_model(path, floating), robot, s))


def test_frames_and_merging() -> None:
    robot, _ = load_urdf(DATA / "axes.urdf", LoadOptions())
    assert robot is not None
    assert [j.name for j in robot.joints] == ["skewed", "negative_z", "default_axis",
                                              "negative_y", "slide"]
    # every joint axis is z: the child link frame is the joint frame
    for j in robot.joints:
        assert robot.link(j.child).parent_joint == j.name
    # URDF link frames: fr_<link> where the axis was +z, urdf_<link> elsewhere
    user = {f.name: f.link for lk in robot.links for f in lk.frames}
    assert user == {"urdf_l1": "l1", "urdf_l2": "l2", "l2_tool": "l2", "l2_tool_tip": "l2",
                    "urdf_l3": "l3", "urdf_l4": "l4", "urdf_l5": "l5"}
    assert urdf_link_frame(robot, "base") == "fr_base"
    assert urdf_link_frame(robot, "l2_tool_tip") == "l2_tool_tip"
    # fixed joints merged: the mass of l2_tool sits in l2
    assert robot.link("l2").inertia.mass == pytest.approx(1.5)
    assert robot.total_mass == pytest.approx(2 + 1.5 + 1.2 + 0.3 + 0.8 + 0.5 + 0.4)
    # limits carried over; a continuous joint has none
    lim = robot.joint("skewed").limits
    assert lim is not None and (lim.lower, lim.upper, lim.effort, lim.velocity) == (
        -1.5, 1.5, 10.0, 2.0)
    assert robot.joint("default_axis").limits is None
    assert robot.joint("slide").kind.value == "prismatic"


def test_floating_root_joint() -> None:
    path = DATA / "floating_root.urdf"
    robot, ds = load_urdf(path, LoadOptions())
    assert robot is not None and robot.floating and robot.base.name == "trunk"
    assert robot.dof == 1 and not ds
    s = state(robot.dof, 5, True)
    # Pinocchio reads a root `floating` joint as a free flyer of its own
    theirs_ = theirs(pinocchio_model(path, False), robot, s)
    del theirs_.poses["world"]  # the world link: kindsl has no frame outside the robot
    assert_same(ours(robot, s), theirs_)


def test_joint_order_is_pinocchios() -> None:
    import pinocchio as pin

    for rel in ("talos_data/robots/talos_full_v2.urdf", "tiago_description/robots/tiago.urdf"):
        robot, _ = load_urdf(erd(rel), LoadOptions(allow_nonphysical=True))
        assert robot is not None
        model = pin.buildModelFromUrdf(str(erd(rel)))
        assert [j.name for j in robot.joints] == list(model.names)[1:]


def test_names_that_are_not_identifiers() -> None:
    rel = "romeo_description/urdf/romeo_laas_small.urdf"
    robot, _ = load_urdf(erd(rel), LoadOptions(allow_nonphysical=True))
    assert robot is not None
    assert robot.has_frame("LFoot/FSR/CenterFront_sensor")  # the URDF's own name
    assert urdf_link_frame(robot, "LFoot/FSR/CenterFront_sensor") == \
        "LFoot/FSR/CenterFront_sensor"


def test_ur5_urdf_equals_ur5_kindsl() -> None:
    """The same robot in both formats (the URDF rounded to 6 digits): ID and M at 1e-5."""
    a = kindsl.load(EXAMPLES / "ur5" / "ur5.urdf")
    b = kindsl.load(EXAMPLES / "ur5" / "ur5.kindsl")
    assert [j.name for j in a.joints] == [j.name for j in b.joints]
    s = state(6, 7, False)
    da, db = ours(a, s, with_fd=False), ours(b, s, with_fd=False)
    assert_close(da.tau, db.tau, "inverse dynamics", rtol=1e-5)
    assert_close(da.m, db.m, "inertia matrix", rtol=1e-5)


@pytest.mark.parametrize(("axis", "unit"), [
    ("0.36e300 -0.48e300 0.8e300", "0.36 -0.48 0.8"),  # |a|^2 overflowed: turned about z
    ("1e300 1e300 0", "1 1 0"), ("1.7e308 0 -1.7e308", "1 0 -1"),
    ("0.36e-300 -0.48e-300 0.8e-300", "0.36 -0.48 0.8"),  # |a|^2 underflowed: "zero axis"
    ("5e-324 0 0", "1 0 0"),
])
def test_huge_and_tiny_axes_are_normalised(axis: str, unit: str, tmp_path: Path) -> None:
    text = (DATA / "axes.urdf").read_text()
    rotation, diags = {}, {}
    for xyz in (axis, unit):
        path = tmp_path / "a.urdf"
        path.write_text(text.replace('<axis xyz="0.36 -0.48 0.8"/>', f'<axis xyz="{xyz}"/>'))
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no RuntimeWarning
            robot, diags[xyz] = load_urdf(path, LoadOptions())
        assert robot is not None, diags[xyz]
        rotation[xyz] = np.array(robot.joint("skewed").placement.rotation, dtype=float)
    assert np.abs(rotation[axis] - rotation[unit]).max() < 1e-15
    [d] = [d for d in diags[axis] if d.code == "urdf-axis-norm"]
    assert (d.loc.line, d.loc.col) == (14, 5) and "normalised" in d.message


@pytest.mark.parametrize("axis", ["nan 0 1", "1e400 0 0", "inf 0 0", "0 0 0"])
def test_non_finite_and_zero_axes_are_errors(axis: str, tmp_path: Path) -> None:
    text = (DATA / "axes.urdf").read_text()
    path = tmp_path / "a.urdf"
    path.write_text(text.replace('<axis xyz="0.36 -0.48 0.8"/>', f'<axis xyz="{axis}"/>'))
    robot, ds = load_urdf(path, LoadOptions())
    assert robot is None
    [d] = [d for d in ds if d.is_error]
    assert d.code in ("urdf-number", "urdf-axis") and (d.loc.line, d.loc.col) == (14, 5)

"""The conventions of examples/README.md, on the ur5 pair: the same robot as KinDSL and URDF.

The URDF is read here with a few lines of xml.etree (a test-only reader; the
real importer is kindsl.io.urdf): every joint frame and every inertia must
agree, up to the URDF's rounding to 6 decimals.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

import kindsl
from kindsl.model import Pose

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TOL = 2e-6


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    """URDF: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def floats(text: str | None) -> list[float]:
    return [float(x) for x in (text or "0 0 0").split()]


def urdf_ur5() -> tuple[dict, dict]:
    root = ET.parse(EXAMPLES / "ur5/ur5.urdf").getroot()
    joints = {}
    for j in root.findall("joint"):
        o = j.find("origin")
        assert o is not None
        joints[j.get("name")] = (j.find("parent").get("link"), j.find("child").get("link"),  # type: ignore[union-attr]
                                 np.array(floats(o.get("xyz"))),
                                 rpy_matrix(*floats(o.get("rpy"))),
                                 np.array(floats(j.find("axis").get("xyz"))))  # type: ignore[union-attr]
    links = {}
    for lk in root.findall("link"):
        inertial = lk.find("inertial")
        assert inertial is not None
        i = inertial.find("inertia").attrib  # type: ignore[union-attr]
        t = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]],
                      [i["ixz"], i["iyz"], i["izz"]]], dtype=float)
        links[lk.get("name")] = (float(inertial.find("mass").get("value")),  # type: ignore[union-attr,arg-type]
                                 np.array(floats(inertial.find("origin").get("xyz"))), t)  # type: ignore[union-attr]
    return joints, links


def test_ur5_joint_frames_agree() -> None:
    robot = kindsl.load(EXAMPLES / "ur5/ur5.kindsl")
    joints, _ = urdf_ur5()
    assert set(joints) == {j.name for j in robot.joints}
    for j in robot.joints:
        parent, child, xyz, rot, axis = joints[j.name]
        assert (j.parent, j.child) == (parent, child)
        assert np.allclose(np.array(j.placement.translation, dtype=float), xyz, atol=TOL)
        assert np.allclose(np.array(j.placement.rotation, dtype=float), rot, atol=TOL)
        assert list(axis) == [0, 0, 1]  # the joint axis is z of the joint frame


def test_ur5_inertias_agree() -> None:
    robot = kindsl.load(EXAMPLES / "ur5/ur5.kindsl")
    _, links = urdf_ur5()
    assert set(links) == {lk.name for lk in robot.links}
    for lk in robot.links:
        m, com, t_com = links[lk.name]
        assert lk.inertia.mass == m
        assert np.allclose(np.array(lk.inertia.com, dtype=float), com, atol=1e-12)
        # KinDSL: about the link origin, Ixy a product of inertia; URDF: about the CoM
        assert np.allclose(np.array(lk.inertia.tensor_about_com(), dtype=float), t_com,
                           atol=TOL), lk.name


def test_rotation_convention_is_intrinsic_xyz() -> None:
    # R = Rx(rx) Ry(ry) Rz(rz): rotating (1, 0, 0) by rz = PI/2 after ry = PI/2
    r = np.array(Pose(angles=(0.0, math.pi / 2, math.pi / 2)).rotation, dtype=float)
    assert np.allclose(r @ [1, 0, 0], [0, 1, 0])
    assert np.allclose(r @ [0, 0, 1], [1, 0, 0])


def test_ref_frame_inertia_is_converted_to_the_link_frame() -> None:
    # irb4600's link1: mass 120 at com1 = (0.09, 0, 0.25), moments about com1
    robot = kindsl.load(EXAMPLES / "irb4600/testirb4600.kindsl",
                        kindsl.LoadOptions(allow_nonphysical=True))
    inertia = robot.link("link1").inertia
    assert np.allclose(np.array(inertia.com, dtype=float), [0.09, 0.0, 0.25])
    assert np.allclose(np.array(inertia.tensor_about_com(), dtype=float),
                       np.diag([2.52, 2.52, 1.8]))
    # hya: a rotated frame, fr_EFE = Ry(-PI/2) at (0, 0, 0.304) in Humerus_R
    hya = kindsl.load(EXAMPLES / "hya/ct_HyA.kindsl").link("Humerus_R").inertia
    r = np.array(Pose(angles=(0.0, -math.pi / 2, 0.0)).rotation, dtype=float)
    c_f = np.array([-0.025544, 0.006180, 0.002390])
    assert np.allclose(np.array(hya.com, dtype=float), r @ c_f + [0, 0, 0.304])
    i_f = np.array([[0.010330, 0.000572, 0.013406], [0.000572, 0.030957, -0.000054],
                    [0.013406, -0.000054, 0.023452]])
    m = 2.327
    ic_f = i_f - m * (c_f @ c_f * np.eye(3) - np.outer(c_f, c_f))
    assert np.allclose(np.array(hya.tensor_about_com(), dtype=float), r @ ic_f @ r.T)

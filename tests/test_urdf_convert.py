"""`kindsl convert`: round trips urdf -> kindsl -> urdf and kindsl -> urdf -> kindsl
keep the dynamics (and Pinocchio reads our URDF as it reads the original)."""

from __future__ import annotations

from pathlib import Path

import pytest

import kindsl
from kindsl.cli import main
from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from kindsl.model.coupling import coupling
from urdf_helpers import (
    assert_same,
    assert_same_dynamics,
    erd,
    ours,
    pinocchio_model,
    state,
    theirs,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
KINDSL = ["ur5/ur5.kindsl", "hyq/test_hyq.kindsl", "fancy/fancy.kindsl",
          "fancy-rcg05/fancy.kindsl", "hya/ct_HyA.kindsl", "irb4600/testirb4600.kindsl"]
URDF = ["ur_description/urdf/ur5_robot.urdf", "panda_description/urdf/panda.urdf",
        "solo_description/robots/solo12.urdf", "hyq_description/robots/hyq_no_sensors.urdf",
        "anymal_b_simple_description/robots/anymal.urdf", "talos_data/robots/talos_full_v2.urdf",
        "icub_description/robots/icub.urdf", "baxter_description/urdf/baxter.urdf",
        "tiago_description/robots/tiago.urdf", "romeo_description/urdf/romeo_small.urdf"]
OPTS = ["--allow-nonphysical"]  # irb4600's link6 and tiago's antennas are impossible bodies


def convert(src: Path, dst: Path, *extra: str) -> None:
    assert main(["convert", str(src), "-o", str(dst), *OPTS, *extra]) == 0
    assert dst.is_file()


@pytest.mark.parametrize("rel", KINDSL)
def test_kindsl_urdf_kindsl(rel: str, tmp_path: Path) -> None:
    src = EXAMPLES / rel
    convert(src, tmp_path / "a.urdf")
    convert(tmp_path / "a.urdf", tmp_path / "b.kindsl")
    opts = LoadOptions(allow_nonphysical=True)
    a = kindsl.load(src, opts)
    assert_same_dynamics(a, kindsl.load(tmp_path / "a.urdf", opts))
    assert_same_dynamics(a, kindsl.load(tmp_path / "b.kindsl", opts))


@pytest.mark.parametrize("rel", URDF)
def test_urdf_kindsl_urdf(rel: str, tmp_path: Path) -> None:
    src = erd(rel)
    convert(src, tmp_path / "a.kindsl")
    convert(tmp_path / "a.kindsl", tmp_path / "b.urdf")
    opts = LoadOptions(allow_nonphysical=True)
    a = kindsl.load(src, opts)
    k = kindsl.load(tmp_path / "a.kindsl", opts)
    b = kindsl.load(tmp_path / "b.urdf", opts)
    assert_same_dynamics(a, k)
    assert_same_dynamics(a, b)
    # the frames in the same order, so the same FRAME_ indices, after the round trip
    assert a.frame_names() == k.frame_names() == b.frame_names()
    # Pinocchio reads the exported URDF as the robot it read from the original
    s = state(b.dof, 2, False)
    with_fd = "romeo" not in rel  # romeo's hands are massless: M is singular
    assert_same(ours(b, s, with_fd), theirs(pinocchio_model(tmp_path / "b.urdf", False), b, s,
                                            with_fd), frames=False)


def test_floating_base_survives(tmp_path: Path) -> None:
    convert(EXAMPLES / "hyq" / "test_hyq.kindsl", tmp_path / "hyq.urdf")
    assert 'type="floating"' in (tmp_path / "hyq.urdf").read_text()
    robot = kindsl.load(tmp_path / "hyq.urdf")
    assert robot.floating and robot.base.name == "trunk"
    convert(erd("solo_description/robots/solo12.urdf"), tmp_path / "solo.kindsl",
            "--floating-base")
    assert kindsl.load(tmp_path / "solo.kindsl").floating


def test_mimic_survives(tmp_path: Path) -> None:
    convert(erd(URDF[1]), tmp_path / "panda.kindsl", "--mimic")
    convert(tmp_path / "panda.kindsl", tmp_path / "panda.urdf")
    for p in (tmp_path / "panda.kindsl", tmp_path / "panda.urdf"):
        robot = kindsl.load(p, LoadOptions(mimic=True))
        assert len(coupling(robot).independent) == 8 and robot.dof == 9
        m = robot.joint("panda_finger_joint2").mimic
        assert m is not None and m.joint == "panda_finger_joint1"


def test_kindsl_output_for_people(tmp_path: Path) -> None:
    src = erd(URDF[1])
    convert(src, tmp_path / "a.kindsl")
    convert(src, tmp_path / "b.kindsl")
    text = (tmp_path / "a.kindsl").read_text()
    assert text == (tmp_path / "b.kindsl").read_text()  # deterministic
    assert text.startswith("// KinDSL of robot panda, converted by kindsl from ")
    assert str(src) in text.splitlines()[0]
    robot, _ = load_urdf(src, LoadOptions())
    assert robot is not None
    blocks = [ln.split()[1] for ln in text.splitlines() if ln.startswith(("link ", "RobotBase "))]
    assert blocks == [lk.name for lk in robot.links]  # one block per link, tree order


def test_urdf_output_is_deterministic_and_says_its_source(tmp_path: Path) -> None:
    src = EXAMPLES / "ur5" / "ur5.kindsl"
    convert(src, tmp_path / "a.urdf")
    convert(src, tmp_path / "b.urdf")
    text = (tmp_path / "a.urdf").read_text()
    assert text == (tmp_path / "b.urdf").read_text()
    assert f"written by kindsl from {src}" in text

"""Leaf frames (a URDF's tool and foot frames: no link below them) get a transform and a
Jacobian by default, equal to Pinocchio's; kindsl.Request asks for more pairs without
dropping the defaults; a pair that was not generated is a clear error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import kindsl
from kindsl.codegen.functions import DEFAULT_REQUESTS_UP_TO, default_requests
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree
from urdf_helpers import assert_close, erd, pinocchio_model

UR5 = erd("ur_description/urdf/ur5_robot.urdf")
TALOS = erd("talos_data/robots/talos_reduced.urdf")


def _targets(robot: Robot, kind: str = "jacobian") -> list[str]:
    return [rq.b for rq in default_requests(robot) if rq.kind == kind]


def test_leaf_frames_are_in_the_defaults_and_other_frames_are_not() -> None:
    ur5 = kindsl.load(UR5)
    assert {"tool0", "ee_link", "base"} <= set(_targets(ur5))
    assert _targets(ur5, "transform") == _targets(ur5)
    assert not any(b.startswith("urdf_") for b in _targets(ur5))  # ur5's links have children
    talos = kindsl.load(TALOS, kindsl.LoadOptions(floating_base=True))
    got = set(_targets(talos))
    assert {"left_sole_link", "right_sole_link", "gripper_left_fingertip_1_link",
            "imu_link"} <= got
    # fixed links with links below them are frames, not leaves
    assert not {"wrist_left_ft_link", "gripper_left_base_link", "rgbd_link"} & got


def test_leaf_frames_stay_in_the_defaults_of_a_large_model() -> None:
    robot = random_tree(DEFAULT_REQUESTS_UP_TO + 5, seed=3, branching=0.3, user_frames=3)
    frames = [f.name for lk in robot.links for f in lk.frames]
    got = _targets(robot)
    assert set(frames) <= set(got)
    assert len(got) < robot.dof  # the links: the leaves' only


@pytest.mark.parametrize("backend", ["c", "python"])
def test_tool_frame_jacobian_by_default_equals_pinocchio(backend: str, tmp_path: Path) -> None:
    import pinocchio as pin

    robot = kindsl.load(UR5)
    dyn = kindsl.compile(robot, backend=backend, cache=tmp_path, opt="-O0")
    model = pinocchio_model(UR5, floating=False)
    data = model.createData()
    q = np.random.default_rng(5).uniform(-1.5, 1.5, robot.dof)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    for frame in ("tool0", "ee_link"):
        fid = model.getFrameId(frame)
        j = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        assert_close(dyn.jacobian("fr_world", frame, q), np.vstack([j[3:], j[:3]]), frame)
        assert_close(dyn.transform("fr_world", frame, q), data.oMf[fid].homogeneous, frame)


def test_a_requested_pair_keeps_the_defaults(tmp_path: Path) -> None:
    robot = kindsl.load(UR5)
    extra = kindsl.Request("jacobian", "tool0", "fr_shoulder_link")
    dyn = kindsl.compile(robot, requests=[extra], backend="python", cache=tmp_path)
    assert ("tool0", "fr_shoulder_link") in dyn.JACOBIANS
    assert ("fr_world", "tool0") in dyn.JACOBIANS and ("fr_world", "tool0") in dyn.TRANSFORMS
    only = kindsl.compile(robot, requests=[extra], defaults=False, backend="python",
                          cache=tmp_path)
    assert list(only.JACOBIANS) == [("tool0", "fr_shoulder_link")] and not only.TRANSFORMS


def test_a_pair_not_generated_names_the_pairs_and_how_to_ask(tmp_path: Path) -> None:
    dyn = kindsl.compile(kindsl.load(UR5), backend="python", cache=tmp_path)
    q = np.zeros(6)
    with pytest.raises(dyn.UnknownPairError) as e:
        dyn.jacobian("tool0", "fr_world", q)
    assert isinstance(e.value, KeyError)
    text = str(e.value)
    assert text.startswith("no generated jacobian tool0 -> fr_world; generated: ")
    assert "fr_world:tool0" in text
    assert "kindsl.Request('jacobian', 'tool0', 'fr_world')" in text
    assert "kindsl generate --jacobian tool0:fr_world" in text
    with pytest.raises(KeyError, match="no frame 'tool1' \\(did you mean 'tool0'\\?\\)"):
        dyn.transform("fr_world", "tool1", q)


def test_a_request_of_an_unknown_frame_or_kind_is_refused() -> None:
    robot = kindsl.load(UR5)
    with pytest.raises(ValueError, match="no frame 'tool1' \\(did you mean 'tool0'\\?\\)"):
        kindsl.compile(robot, requests=[kindsl.Request("jacobian", "fr_world", "tool1")])
    with pytest.raises(ValueError, match="expected one of transform, jacobian"):
        kindsl.Request("jacobians", "fr_world", "tool0")

"""Every backend takes the transform and Jacobian requests the reference takes (any two
frames: the base at either end, one frame twice, frames on different branches) and gives
the reference's numbers."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import kindsl
from codegen_helpers import EXAMPLES, assert_close
from kindsl.algorithms import evaluate
from kindsl.backends.runner import evaluate as backend_evaluate
from kindsl.codegen.functions import Request
from kindsl.model import Robot

PAIRS = {
    "ur5/ur5.kindsl": [("fr_wrist_3", "fr_base"), ("fr_base", "fr_wrist_3"),
                       ("fr_forearm", "fr_forearm"), ("fr_wrist_3", "fr_shoulder_lift"),
                       ("fr_base", "fr_base")],
    "hyq/test_hyq.kindsl": [("fr_LF_foot", "fr_RH_foot"), ("fr_RH_lowerleg", "fr_trunk"),
                            ("LF_ffs", "LF_ffs")],
}


def _requests(pairs: list[tuple[str, str]]) -> list[Request]:
    return [Request(kind, a, b) for kind in ("transform", "jacobian") for a, b in pairs]


def _state(robot: Robot) -> dict[str, Any]:
    return {"q": np.random.default_rng(7).uniform(-1.5, 1.5, robot.dof).tolist()}


def _reference(robot: Robot, rq: Request) -> np.ndarray:
    res = evaluate(robot, rq.kind, {**_state(robot), "frames": [rq.a, rq.b]})
    return np.array(res["X" if rq.kind == "transform" else "J"])


# hyq's whole C++ and compiled C cost half a minute: its branches through C and NumPy
@pytest.mark.parametrize("model,backend", [("ur5/ur5.kindsl", "c"), ("ur5/ur5.kindsl", "cpp"),
                                           ("hyq/test_hyq.kindsl", "c")])
def test_eval_backends_take_every_request(model: str, backend: str) -> None:
    robot = kindsl.load(EXAMPLES / model)
    reqs = _requests(PAIRS[model])
    for rq in reqs:
        got = backend_evaluate(robot, rq.kind, {**_state(robot), "frames": [rq.a, rq.b]},
                               backend=backend, requests=reqs)
        key = "X" if rq.kind == "transform" else "J"
        assert_close(np.array(got[key]), _reference(robot, rq), f"{backend} {rq.name}")


@pytest.mark.parametrize("model,backend", [("ur5/ur5.kindsl", "c"),
                                           ("ur5/ur5.kindsl", "python"),
                                           ("hyq/test_hyq.kindsl", "python")])
def test_compiled_modules_take_every_request(model: str, backend: str, tmp_path: Path) -> None:
    robot = kindsl.load(EXAMPLES / model)
    reqs = _requests(PAIRS[model])
    mod = kindsl.compile(robot, requests=reqs, defaults=False, backend=backend, cache=tmp_path,
                         opt="-O0")
    q = np.array(_state(robot)["q"])
    for rq in reqs:
        got = getattr(mod, rq.kind)(rq.a, rq.b, q)
        assert_close(got, _reference(robot, rq), f"{backend} {rq.name}")

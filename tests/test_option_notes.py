"""A refusal that an option lifts names the option, once per run: the command line's
flag on the command line, LoadOptions' keyword in Python."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import kindsl
from kindsl.cli import main
from kindsl.diagnostics import KindslError
from kindsl.loader import LoadOptions
from urdf_helpers import erd

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TIAGO = str(erd("tiago_description/robots/tiago.urdf"))  # two impossible antenna links
IRB = str(EXAMPLES / "irb4600/testirb4600.kindsl")  # link6: moments about the CoM
HYA = str(EXAMPLES / "hya/ct_HyA.kindsl")  # warnings only


def test_tiago_refused_with_the_option_named_once(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", TIAGO]) == 1
    err = capsys.readouterr().err
    assert err.count(": error: the inertia tensor of 'base_antenna_") == 2
    assert err.count("--allow-nonphysical") == 1
    assert err.rstrip().endswith(
        "note: with --allow-nonphysical, the 2 errors above would be warnings")
    assert main(["check", "--allow-nonphysical", TIAGO]) == 0


def test_kindsl_nonphysical_inertia_names_the_option(capsys: pytest.CaptureFixture[str]
                                                    ) -> None:
    assert main(["check", IRB]) == 1
    err = capsys.readouterr().err
    assert err.rstrip().endswith(
        "note: with --allow-nonphysical, the error above would be a warning")
    assert main(["check", "--allow-nonphysical", IRB]) == 0
    assert "note: with" not in capsys.readouterr().err


def test_one_note_for_several_files(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", IRB, TIAGO]) == 1
    err = capsys.readouterr().err
    assert err.count("note: with --allow-nonphysical") == 1
    assert "the 3 errors above would be warnings" in err


def test_json_names_the_option(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "--format", "json", IRB]) == 1
    (item,) = json.loads(capsys.readouterr().out)
    assert item["code"] == "inertia-not-psd" and item["lifted_by"] == "with --allow-nonphysical"


def test_strict_errors_name_strict(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "--strict", HYA]) == 1
    err = capsys.readouterr().err
    assert err.rstrip().endswith("note: without --strict, the error above would be a warning")
    dtdsl = str(EXAMPLES / "hya/ct_HyA.dtdsl")  # a frame listed that the model lacks
    assert main(["check", "--strict", dtdsl]) == 1
    assert "note: without --strict, the error above would be a warning" in (
        capsys.readouterr().err)


def test_python_names_the_keyword() -> None:
    with pytest.raises(KindslError) as e:
        kindsl.load(TIAGO)
    assert str(e.value).endswith(
        "note: with allow_nonphysical=True (kindsl.LoadOptions), the 2 errors above would "
        "be warnings")
    assert "--allow-nonphysical" not in str(e.value)
    assert kindsl.load(TIAGO, LoadOptions(allow_nonphysical=True)).name == "tiago"


def test_python_parameter_value_names_the_keyword() -> None:
    from kindsl.algorithms.reference import evaluate

    robot = kindsl.load(EXAMPLES / "fancy/fancy.kindsl")
    with pytest.raises(KindslError) as e:
        evaluate(robot, "jsim", {"q": [0.0] * robot.dof}, {"m1": -1.0})
    assert "negative" in str(e.value) and str(e.value).endswith(
        "note: with allow_nonphysical=True (kindsl.LoadOptions), the error above would be "
        "a warning")
    assert evaluate(robot, "jsim", {"q": [0.0] * robot.dof}, {"m1": -1.0},
                    allow_nonphysical=True)["M"]

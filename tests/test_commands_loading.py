"""The commands that read one model (format, info, convert) load it through
commands._options.load_reported: the flags' options, the diagnostics printed located,
None where the model has errors."""

from __future__ import annotations

import argparse
import inspect
from pathlib import Path

import pytest

from kindsl.commands import _options, convert, info
from kindsl.commands import format as format_command

URDF = Path(__file__).resolve().parent / "data" / "urdf" / "limits.urdf"


def test_a_model_with_errors_is_reported_located(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.kindsl"
    bad.write_text("Robot r {\n")
    assert _options.load_reported(argparse.Namespace(file=str(bad))) is None
    assert f"{bad}:2:1: error:" in capsys.readouterr().err


def test_a_model_loads_with_the_flags() -> None:
    robot = _options.load_reported(argparse.Namespace(file=str(URDF), floating_base=True))
    assert robot is not None and robot.floating


def test_the_commands_share_it() -> None:
    for module in (format_command, info, convert):
        source = inspect.getsource(module)
        assert "load_reported(args)" in source and "print_diagnostics" not in source

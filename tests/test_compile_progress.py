"""kindsl.compile's first build shows its steps on a terminal (what is built, that it is
cached and where) and prints nothing where stderr is not one (pipes, files, tests)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import kindsl
from codegen_helpers import EXAMPLES

UR5 = EXAMPLES / "ur5" / "ur5.kindsl"


def test_a_terminal_sees_what_is_built_and_where_it_is_cached(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    kindsl.compile(UR5, cache=tmp_path, opt="-O0")
    err = capsys.readouterr().err
    assert f"building ur5's dynamics, once: the module is cached in {tmp_path}" in err
    assert "] inverse_dynamics" in err and "] print forward_dynamics" in err
    assert "] compiling with" in err
    assert "ur5 built in " in err and f"({tmp_path}/py-ur5_dynamics-" in err
    kindsl.compile(UR5, cache=tmp_path, opt="-O0")  # loaded from the cache: silent
    assert capsys.readouterr().err == ""


def test_no_terminal_no_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert not sys.stderr.isatty()
    kindsl.compile(UR5, cache=tmp_path, backend="python")
    assert capsys.readouterr() == ("", "")

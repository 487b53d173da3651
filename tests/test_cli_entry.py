"""The `kindsl` program itself (kindsl.cli:run): --version, and a reader of its output
that leaves early (`kindsl eval ... | head -c 600`)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

import kindsl
from codegen_helpers import ROOT
from kindsl.cli import SIGPIPE_EXIT

UR5 = str(ROOT / "examples" / "ur5" / "ur5.kindsl")


def _kindsl(*argv: str) -> list[str]:
    return [sys.executable, "-m", "kindsl.cli", *argv]


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT / "src")}


def test_version() -> None:
    proc = subprocess.run(_kindsl("--version"), capture_output=True, text=True, env=_env())
    assert proc.returncode == 0
    assert proc.stdout == f"kindsl {kindsl.__version__}\n"


@pytest.mark.parametrize("argv", [
    ("eval", UR5, "--algo", "fk", "--indent", "1"),
    ("generate", UR5, "--stats", "--quiet", "-o", "{out}"),
], ids=["eval", "generate-stats"])
def test_a_closed_stdout_ends_quietly(argv: tuple[str, ...], tmp_path: Path) -> None:
    """The reader closes its end before anything is written, so the first write fails
    (EPIPE) whatever the pipe's buffer: no traceback, SIGPIPE's status."""
    args = [a.replace("{out}", str(tmp_path / "out")) for a in argv]
    proc = subprocess.Popen(_kindsl(*args), stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=_env())
    assert proc.stdout is not None
    proc.stdout.close()
    _, err = proc.communicate(b'{"q": [0, 0.5, -1, 0, 0.2, 0]}', timeout=120)
    assert b"Traceback" not in err and b"BrokenPipeError" not in err, err.decode()
    assert proc.returncode == SIGPIPE_EXIT

"""A plain (not editable) install: a wheel built from a copy of the sources, installed in
a fresh venv and run from a folder outside the source tree.

To need no network, the wheel is built with the venv's own setuptools
(--no-build-isolation) and installed with --no-deps; the fresh venv's
site-packages then links this venv's copies of kindsl's runtime dependencies,
and only those (pyproject's `dependencies` and what they require), so the bench
extra (Pinocchio) is missing there, as after a plain `pip install kindsl`.
"""

from __future__ import annotations

import importlib.metadata as md
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement

ROOT = Path(__file__).resolve().parents[1]
XACRO = Path("tests/data/xacro")


def _runtime_dists() -> list[md.Distribution]:
    """kindsl's runtime dependencies and theirs, as installed here (extras left out)."""
    todo = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    seen: dict[str, md.Distribution] = {}
    while todo:
        req = Requirement(todo.pop())
        if req.marker is not None and not req.marker.evaluate({"extra": ""}):
            continue
        if req.name.lower() in seen:
            continue
        dist = md.distribution(req.name)
        seen[req.name.lower()] = dist
        todo += dist.requires or []
    return list(seen.values())


def _link_runtime(site: Path) -> None:
    for dist in _runtime_dists():
        for top in {f.parts[0] for f in dist.files or () if f.parts[0] != ".."}:
            src = Path(str(dist.locate_file(top)))
            if src.exists() and not (site / top).exists():
                (site / top).symlink_to(src)


@pytest.fixture(scope="module")
def venv(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("installed")
    src = work / "src-copy"
    skip = shutil.ignore_patterns("__pycache__", "*.egg-info", "build")
    for part in ("src", "examples"):
        shutil.copytree(ROOT / part, src / part, symlinks=True, ignore=skip)
    for part in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / part, src / part)
    pip = [sys.executable, "-m", "pip", "-q", "--disable-pip-version-check"]
    subprocess.run([*pip, "wheel", "--no-deps", "--no-build-isolation", "--no-index",
                    "-w", str(work / "wheel"), str(src)], check=True, cwd=work)
    (wheel,) = (work / "wheel").glob("kindsl-*.whl")
    env = work / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env)], check=True)
    subprocess.run([*pip, "--python", str(env / "bin" / "python"), "install", "--no-deps",
                    "--no-index", str(wheel)], check=True, cwd=work)
    (site,) = env.glob("lib/python3*/site-packages")
    _link_runtime(site)
    return env


def _run(venv: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    keep = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "ROS_PACKAGE_PATH")}
    return subprocess.run([str(venv / "bin" / args[0]), *args[1:]], capture_output=True,
                          text=True, cwd=cwd, env={**keep, "KINDSL_CACHE": str(cwd / "cache")},
                          timeout=120)


def test_installed_package(venv: Path, tmp_path: Path) -> None:
    where = _run(venv, "python", "-c", "import kindsl.bench.robots as r; "
                 "print(r.HARNESS); print(r.resolve('ex-hyq').source)", cwd=tmp_path)
    assert where.returncode == 0, where.stderr
    harness, hyq = (Path(p) for p in where.stdout.split())
    assert harness.is_relative_to(venv) and hyq.is_relative_to(venv)  # not the sources
    assert (harness / "CMakeLists.txt").is_file() and (harness / "harness/kb_api.h").is_file()

    check = _run(venv, "kindsl", "check", str(hyq), cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    xacro = _run(venv, "kindsl", "check", str(ROOT / XACRO / "two_link.urdf.xacro"),
                 "--package-path", str(ROOT / XACRO / "pkgs"), cwd=tmp_path)
    assert xacro.returncode == 0, xacro.stderr
    gen = _run(venv, "kindsl", "generate", str(hyq), "--target", "c", "-o", "out", "--quiet",
               cwd=tmp_path)
    assert gen.returncode == 0, gen.stderr
    assert (tmp_path / "out" / "CMakeLists.txt").is_file()


def test_installed_bench_names_its_extra(venv: Path, tmp_path: Path) -> None:
    assert _run(venv, "kindsl", "bench", "--help", cwd=tmp_path).returncode == 0
    bench = _run(venv, "kindsl", "bench", "ex-hyq", cwd=tmp_path)
    assert bench.returncode == 2
    assert "pinocchio" in bench.stderr and "pip install 'kindsl[bench]'" in bench.stderr
    assert "Traceback" not in bench.stderr
    py = _run(venv, "python", "-m", "kindsl.bench.python_bench", "ex-hyq", cwd=tmp_path)
    assert py.returncode == 2 and "kindsl[bench]" in py.stderr and "Traceback" not in py.stderr

"""The build cache (kindsl.cache) behind kindsl.compile and `eval --backend c`: a truncated
or empty library is rebuilt, never loaded; dead builds' folders are swept, live ones kept;
an empty $XDG_CACHE_HOME is unset; an unusable cache is a clean error."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest

import kindsl
from kindsl import cache
from kindsl.backends import runner
from kindsl.cli import main
from tiny_robot import ONE_LINK

ROOT = Path(__file__).resolve().parent.parent
STATE = json.dumps({"q": [0.3], "qd": [0.1], "qdd": [0.2]})


@pytest.fixture
def model(tmp_path: Path) -> Path:
    p = tmp_path / "tiny.kindsl"
    p.write_text(ONE_LINK)
    return p


@pytest.fixture
def fresh(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """This process as a new one would start: nothing loaded yet."""
    monkeypatch.setattr(runner, "_LOADED", {})
    monkeypatch.setattr(runner, "_BY_ROBOT", {})
    yield


def _eval_process(model: Path, root: Path) -> subprocess.CompletedProcess[str]:
    """`kindsl eval --backend c` in its own process: a bad library can kill it (SIGBUS)."""
    env = {**os.environ, "KINDSL_CACHE": str(root), "PYTHONPATH": str(ROOT / "src")}
    return subprocess.run([sys.executable, "-m", "kindsl.cli", "eval", str(model), "--algo", "id",
                           "--backend", "c"], input=STATE, capture_output=True, text=True,
                          env=env, check=False, timeout=120)


def _reference(model: Path) -> list[float]:
    from kindsl.algorithms import evaluate

    tau: list[float] = evaluate(kindsl.load(model), "id", json.loads(STATE))["tau"]
    return tau


@pytest.mark.parametrize("keep", [0.5, 0.0], ids=["truncated", "empty"])
def test_broken_library_is_rebuilt(model: Path, tmp_path: Path, keep: float) -> None:
    root = tmp_path / "cache"
    first = _eval_process(model, root)
    assert first.returncode == 0, first.stderr
    (so,) = root.glob("c-*/lib*.so")
    so.write_bytes(so.read_bytes()[:int(so.stat().st_size * keep)])
    for _ in range(2):  # rebuilt once, then found sound
        again = _eval_process(model, root)
        assert again.returncode == 0, (again.returncode, again.stderr)
        assert json.loads(again.stdout)["tau"] == pytest.approx(_reference(model))
    assert cache.verified(so.parent)


def test_compile_rebuilds_a_truncated_extension(model: Path, tmp_path: Path) -> None:
    root = tmp_path / "cache"
    code = (f"import kindsl; m = kindsl.compile({str(model)!r}, cache={str(root)!r}, "
            "opt='-O0', native=False); print(m.inverse_dynamics([0.3], [0.1], [0.2])[0])")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}

    def run() -> subprocess.CompletedProcess[str]:
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              env=env, check=False, timeout=120)

    assert run().returncode == 0
    (so,) = root.glob("py-*/*.so")
    so.write_bytes(so.read_bytes()[:so.stat().st_size // 3])
    again = run()
    assert again.returncode == 0, (again.returncode, again.stderr)
    assert float(again.stdout) == pytest.approx(_reference(model)[0])


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_dead_builds_are_swept_live_ones_kept(model: Path, tmp_path: Path,
                                              monkeypatch: pytest.MonkeyPatch,
                                              fresh: None) -> None:
    root = tmp_path / "cache"
    dead_dir = root / f"c-tiny_dynamics-0123.tmp{_dead_pid()}"
    dead_dir.mkdir(parents=True)
    (dead_dir / "tiny_dynamics.c").write_text("half")
    dead_index = root / "index" / f"abc.tmp{_dead_pid()}"
    dead_index.parent.mkdir()
    dead_index.write_text("x\n")
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live_dir = root / f"c-tiny_dynamics-4567.tmp{live.pid}"
        live_dir.mkdir()
        (live_dir / "tiny_dynamics.c").write_text("in progress")
        monkeypatch.setenv("KINDSL_CACHE", str(root))
        runner.evaluate(kindsl.load(model), "id", json.loads(STATE))
        kindsl.compile(model, cache=root, backend="python")
        assert not dead_dir.exists() and not dead_index.exists()
        assert (live_dir / "tiny_dynamics.c").read_text() == "in progress"
    finally:
        live.kill()
        live.wait()


def test_empty_xdg_cache_home_is_unset(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv("KINDSL_CACHE", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    for value in ("", "relative/dir"):  # the XDG spec: empty or relative means unset
        monkeypatch.setenv("XDG_CACHE_HOME", value)
        assert cache.cache_dir() == tmp_path / "home" / ".cache" / "kindsl"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_dir() == tmp_path / "xdg" / "kindsl"


def test_unusable_cache_is_a_clean_error(model: Path, tmp_path: Path,
                                         monkeypatch: pytest.MonkeyPatch,
                                         capsys: pytest.CaptureFixture[str], fresh: None) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    bad = blocker / "cache"  # unwritable for every user, root included
    with pytest.raises(cache.CacheError, match=rf"cannot use the kindsl cache {bad}: .*"
                                               r"KINDSL_CACHE"):
        kindsl.compile(model, cache=bad, backend="python")
    monkeypatch.setenv("KINDSL_CACHE", str(bad))
    monkeypatch.setattr(sys, "stdin", __import__("io").StringIO(STATE))
    assert main(["eval", str(model), "--algo", "id", "--backend", "c"]) == 2
    err = capsys.readouterr().err
    assert f"cannot use the kindsl cache {bad}" in err and "Traceback" not in err


def test_junk_where_a_build_goes_is_replaced(model: Path, tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch,
                                             fresh: None) -> None:
    root = tmp_path / "cache"
    monkeypatch.setenv("KINDSL_CACHE", str(root))
    expected = runner.evaluate(kindsl.load(model), "id", json.loads(STATE))
    (out,) = root.glob("c-*")
    for p in out.iterdir():
        p.unlink()
    out.rmdir()
    out.write_text("junk")  # a file where the build folder goes
    private = cache.private(out)
    private.rmdir()
    private.write_text("junk")  # and at its private name
    monkeypatch.setattr(runner, "_LOADED", {})
    monkeypatch.setattr(runner, "_BY_ROBOT", {})
    assert runner.evaluate(kindsl.load(model), "id", json.loads(STATE)) == expected
    assert [p.name for p in root.iterdir()] == [out.name] and cache.verified(out)


def test_threads_build_in_their_own_folders(tmp_path: Path) -> None:
    """Two threads of one process building the same thing never share a folder."""
    out = tmp_path / "c-tiny_dynamics-0"
    folders: list[Path] = []
    both = threading.Barrier(2)  # alive together, as concurrent builds are

    def build() -> None:
        folders.append(cache.private(out))
        both.wait(timeout=30)

    threads = [threading.Thread(target=build) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(set(folders)) == 2 and all(p.is_dir() for p in folders)

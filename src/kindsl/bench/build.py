"""Compiling: our generated code (timed and sized, object by object), then CMake for the rest.

Every object is compiled with the same -O3 -DNDEBUG as Pinocchio's side of the
timing program (CMake's Release flags in bench/cmake/CMakeLists.txt), and the
"-native" objects also with -march=native.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import subprocess
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from kindsl.bench.robots import cmeel_prefix

FLAGS = ("-O3", "-DNDEBUG")
NATIVE = ("-march=native",)


class BuildError(RuntimeError):
    """A compile or CMake step failed; the message holds the tool's output."""


@dataclass
class CompileJob:
    source: Path
    obj: Path
    lang: str  # "c" or "cpp"
    native: bool = False
    includes: tuple[Path, ...] = ()
    weight: int = 0  # larger first, so that the big files start early
    seconds: float = 0.0
    size: int = 0  # bytes of code (text) in the object
    error: str = ""
    timed_out: bool = False  # stopped at compile_all's timeout (error says so)
    defines: tuple[str, ...] = ()  # -D NAME=VALUE
    flags: tuple[str, ...] = ()  # more compiler options, after FLAGS

    def cache_key(self) -> str:
        """The command and the text of every file it can read from the project:
        the source's folder and the -I folders (a generated package includes its
        own headers)."""
        h = hashlib.sha256("\0".join(self.command()).encode())
        for folder in (self.source.parent, *self.includes):
            for f in sorted(folder.iterdir()):
                if f.is_file() and f.suffix in (".c", ".cpp", ".h", ".hpp"):
                    h.update(f.name.encode() + b"\0" + f.read_bytes())
        return h.hexdigest()

    def command(self) -> list[str]:
        if self.lang == "c":
            cmd = [os.environ.get("CC", "gcc"), "-std=c99"]
        else:
            cmd = [os.environ.get("CXX", "g++"), "-std=c++17",
                   "-isystem", str(cmeel_prefix() / "include" / "eigen3")]
        cmd += [*FLAGS, *(NATIVE if self.native else ())]
        cmd += [*self.flags, *(f"-D{d}" for d in self.defines)]
        for inc in self.includes:
            cmd += ["-I", str(inc)]
        return [*cmd, "-c", str(self.source), "-o", str(self.obj)]


def compiler_version(lang: str = "cpp") -> str:
    cc = os.environ.get("CXX", "g++") if lang == "cpp" else os.environ.get("CC", "gcc")
    out = subprocess.run([cc, "--version"], capture_output=True, text=True, check=False)
    return out.stdout.splitlines()[0] if out.stdout else cc


def text_size(obj: Path) -> int:
    out = subprocess.run(["size", str(obj)], capture_output=True, text=True, check=False)
    lines = out.stdout.splitlines()
    if out.returncode != 0 or len(lines) < 2:
        return obj.stat().st_size
    return int(lines[1].split()[0])


def compile_all(jobs: Sequence[CompileJob], workers: int = 2, timeout: float = 600.0) -> None:
    """Run the jobs (biggest first, `workers` at a time); each records its time and size,
    or its error. A job past `timeout` seconds is stopped and recorded as an error."""

    def one(job: CompileJob) -> None:
        job.obj.parent.mkdir(parents=True, exist_ok=True)
        # An object compiled before from the same text with the same command is
        # reused, with the compile time measured then (reruns skip the big files).
        key = job.cache_key()
        stamp = job.obj.with_suffix(".json")
        if job.obj.exists() and stamp.exists():
            old = json.loads(stamp.read_text())
            if old.get("key") == key:
                job.seconds, job.size = old["seconds"], old["size"]
                return
        t0 = time.perf_counter()
        # A session of its own, so that a timeout stops the compiler proper
        # (cc1plus), not only the driver that started it.
        proc = subprocess.Popen(job.command(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, start_new_session=True)
        try:
            output, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            job.error = f"compile stopped after {timeout:.0f} s"
            job.timed_out = True
            return
        job.seconds = time.perf_counter() - t0
        if proc.returncode != 0:
            job.error = output[-4000:]
            return
        job.size = text_size(job.obj)
        stamp.write_text(json.dumps({"key": key, "seconds": job.seconds, "size": job.size}))

    with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
        list(pool.map(one, sorted(jobs, key=lambda j: -j.weight)))


def _run(cmd: list[str], what: str, timeout: float = 1800.0) -> str:
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired as e:
        raise BuildError(f"{what}: stopped after {timeout:.0f} s") from e
    if res.returncode != 0:
        raise BuildError(f"{what} failed:\n{(res.stdout + res.stderr)[-6000:]}")
    return res.stdout


def cmake_build(harness_root: Path, build_dir: Path, benches: dict[str, list[Path]],
                functions: Sequence[str], workers: int = 2) -> dict[str, Path]:
    """Configure the CMake project (once; kept between runs) and link one executable per
    entry, with Pinocchio's side of `functions` only (its files take the longest to
    compile)."""
    if shutil.which("cmake") is None:
        raise BuildError("cmake not found (the benchmark builds its timing program with CMake)")
    build_dir.mkdir(parents=True, exist_ok=True)
    spec = build_dir / "benches.cmake"
    lines = [f"kb_add_bench({name} {' '.join(str(o) for o in objs)})\n"
             for name, objs in benches.items()]
    text = "".join(lines)
    if not spec.exists() or spec.read_text() != text:
        spec.write_text(text)
    _run(["cmake", "-S", str(harness_root), "-B", str(build_dir),
          f"-DCMAKE_PREFIX_PATH={cmeel_prefix()}", f"-DKB_BENCHES={spec}",
          f"-DKB_FUNCTIONS={';'.join(functions)}",
          "-DCMAKE_BUILD_TYPE=Release"], "cmake configure", 600)
    _run(["cmake", "--build", str(build_dir), "-j", str(workers)], "cmake build")
    return {name: build_dir / name for name in benches}

"""How `kindsl check` and `kindsl generate --target c --stats` scale with the model's size.

Writes chains of N links (kindsl.model.random_tree, seed 1, no branching: the bench's
`chain-N`) as .kindsl (the project's printer) and as URDF (its exporter), runs each
command on each as a subprocess and prints a Markdown table of its wall time, CPU
time and peak memory (the child's own rusage, from os.wait4). Not a test: the times
depend on the machine and its load, printed with the table.

    .venv/bin/python benchmarks/scaling.py                     # the sizes below
    .venv/bin/python benchmarks/scaling.py --check 100 500 --generate 100
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from kindsl.io.kindsl_printer import to_kindsl
from kindsl.io.urdf_export import to_urdf
from kindsl.model.random_tree import random_tree

CHECK_SIZES = (100, 250, 500, 1000, 2000)
GENERATE_SIZES = (100, 250, 500)


def write_chain(n: int, folder: Path) -> dict[str, Path]:
    """The chain of n links as .kindsl and .urdf files in `folder`."""
    robot = random_tree(n, seed=1, branching=0.0, user_frames=0, name=f"chain{n}")
    paths = {"kindsl": folder / f"chain{n}.kindsl", "urdf": folder / f"chain{n}.urdf"}
    paths["kindsl"].write_text(to_kindsl(robot), encoding="utf-8")
    paths["urdf"].write_text(to_urdf(robot)[0], encoding="utf-8")
    return paths


def measure(args: list[str]) -> tuple[float, float, float, int]:
    """Run `kindsl ARGS`: wall s, CPU s (user + system), peak resident MB, exit status."""
    cmd = [sys.executable, "-m", "kindsl.cli", *args]
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    cpu = usage.ru_utime + usage.ru_stime
    return wall, cpu, usage.ru_maxrss / 1024, proc.returncode  # ru_maxrss: KiB on Linux


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--check", type=int, nargs="*", default=list(CHECK_SIZES), metavar="N",
                   help=f"chain sizes for `check` (default {' '.join(map(str, CHECK_SIZES))})")
    p.add_argument("--generate", type=int, nargs="*", default=list(GENERATE_SIZES),
                   metavar="N", help="chain sizes for `generate --target c --stats` "
                                     f"(default {' '.join(map(str, GENERATE_SIZES))})")
    args = p.parse_args(argv)
    load = os.getloadavg()
    print(f"{os.cpu_count()} CPUs, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} "
          f"at the start\n")
    print("| command | links | format | wall s | CPU s | peak MB | exit |")
    print("|---|---:|---|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in sorted(set(args.check) | set(args.generate)):
            paths = write_chain(n, Path(tmp))
            runs = []
            if n in args.check:
                runs += [("check", fmt, ["check", str(paths[fmt])]) for fmt in paths]
            if n in args.generate:
                runs.append(("generate --target c --stats", "kindsl",
                             ["generate", str(paths["kindsl"]), "--target", "c", "--stats",
                              "--quiet"]))
            for name, fmt, cmd in runs:
                wall, cpu, mb, rc = measure(cmd)
                print(f"| {name} | {n} | {fmt} | {wall:.1f} | {cpu:.1f} | {mb:.0f} | {rc} |",
                      flush=True)
    load = os.getloadavg()
    print(f"\nload average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())

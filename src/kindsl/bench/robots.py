"""Which robots the benchmark runs: model files, example-robot-data URDFs, synthetic trees.

A spec on the command line is one of
- a model file (`.kindsl`, `.urdf`), e.g. examples/hyq/test_hyq.kindsl;
- a name from ROBOTS below: `ur5`, `panda`, `solo12`, `hyq`, `talos` (the
  URDFs of the example-robot-data package, through kindsl's URDF importer)
  and `ex-ur5`, `ex-hya`, `ex-hyq`, `ex-fancy` (the models in examples/);
- `chain-N` or `tree-N`: a synthetic fixed-base robot of N joints
  (kindsl.model.random_tree, seed 1; a chain has no branching, a tree a
  branching probability of 0.3).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from kindsl.diagnostics import KindslError, SourceLoc
from kindsl.loader import LoadOptions, load
from kindsl.model import Robot

# The benchmark's package data, so that an installed kindsl runs it from any folder:
# the CMake project and C++ harness, and the models of examples/ (bench/examples is
# a link to the repository's examples/, copied into the wheel).
PACKAGE_DIR = Path(__file__).resolve().parent
HARNESS = PACKAGE_DIR / "cmake"


def cmeel_prefix() -> Path:
    """The cmeel.prefix folder of the installed wheels (pin, eigen, example-robot-data)."""
    import cmeel

    return Path(cmeel.__file__).resolve().parent.parent / "cmeel.prefix"


def erd_robots_dir() -> Path:
    """example-robot-data's robots/ folder (PyPI package example-robot-data)."""
    return cmeel_prefix() / "share" / "example-robot-data" / "robots"


# name -> (where, floating base)
ROBOTS: dict[str, tuple[str, bool]] = {
    "ur5": ("erd:ur_description/urdf/ur5_robot.urdf", False),
    "panda": ("erd:panda_description/urdf/panda.urdf", False),
    "solo12": ("erd:solo_description/robots/solo12.urdf", True),
    "hyq": ("erd:hyq_description/robots/hyq_no_sensors.urdf", True),
    "talos": ("erd:talos_data/robots/talos_reduced.urdf", True),
    "ex-ur5": ("examples/ur5/ur5.kindsl", False),
    "ex-hya": ("examples/hya/ct_HyA.kindsl", False),
    "ex-hyq": ("examples/hyq/test_hyq.kindsl", True),
    "ex-fancy": ("examples/fancy/fancy.kindsl", False),
}

SYNTHETIC_SIZES = (10, 25, 50, 100)

# What `make bench` runs: every real robot, then the synthetic ones.
DEFAULT_SPECS = (*ROBOTS, *(f"{k}-{n}" for k in ("chain", "tree") for n in SYNTHETIC_SIZES))

_SYNTH = re.compile(r"^(chain|tree)-(\d+)$")


@dataclass(frozen=True)
class BenchRobot:
    """A robot to benchmark: its label in the tables and the loaded model."""

    label: str
    robot: Robot
    source: str


def resolve(spec: str) -> BenchRobot:
    """Load one spec (see the module doc); bad specs raise KindslError."""
    m = _SYNTH.match(spec)
    if m:
        from kindsl.model.random_tree import random_tree

        n = int(m.group(2))
        if not 1 <= n <= 500:
            raise KindslError.single(SourceLoc(spec), "bench-spec",
                                     "synthetic robots have 1 to 500 joints")
        robot = random_tree(n, seed=1, branching=0.0 if m.group(1) == "chain" else 0.3,
                            user_frames=0, name=f"{m.group(1)}{n}")
        return BenchRobot(spec, robot, f"kindsl.model.random_tree({n}, seed=1)")
    where, floating = ROBOTS.get(spec, (spec, False))
    if where.startswith("erd:"):
        path = erd_robots_dir() / where[4:]
    else:
        path = Path(where)
        if spec in ROBOTS or (not path.is_absolute() and not path.exists()
                              and (PACKAGE_DIR / path).exists()):
            path = PACKAGE_DIR / path
    if spec not in ROBOTS and path.suffix.lower() not in (".kindsl", ".urdf") \
            and not path.is_dir():  # a directory: load says so
        raise KindslError.single(SourceLoc(spec), "bench-spec",
                                 f"unknown robot '{spec}': give a .kindsl or .urdf file, "
                                 f"chain-N, tree-N or one of {', '.join(ROBOTS)}")
    robot = load(path, LoadOptions(floating_base=floating))
    label = spec if spec in ROBOTS else path.stem
    return BenchRobot(label, robot, str(path))

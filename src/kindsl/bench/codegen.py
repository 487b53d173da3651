"""Generate the benchmarked functions of one robot, one package per function and backend.

One package per function (kindsl.backends.generate_files with just that
function) lets the driver compile, time and size every function on its own.
A second package with all the benchmarked functions gives the one header the
adapters include (each per-function package has a header of the same name).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from kindsl.backends.common import generate_files, write_files
from kindsl.codegen import functions
from kindsl.codegen.functions import DERIVATIVE_FUNCTIONS, Request, build_functions
from kindsl.ir.function import Function
from kindsl.model import Robot
from kindsl.names import sanitize

# Our short names of the benchmarked algorithms (Pinocchio's, whose side is
# harness/pin_<name>.cpp), in table order.
ALGORITHMS = ("rnea", "crba", "aba", "fk", "jac", "rnea_derivatives", "aba_derivatives")
TITLES = {"rnea": "inverse dynamics (RNEA)", "crba": "joint-space inertia (CRBA)",
          "aba": "forward dynamics (ABA)", "fk": "forward kinematics", "jac": "Jacobian",
          "rnea_derivatives": "derivatives of inverse dynamics",
          "aba_derivatives": "derivatives of forward dynamics"}
GENERATED = {"rnea": "inverse_dynamics", "crba": "joint_space_inertia",
             "aba": "forward_dynamics", "fk": "forward_kinematics",
             "rnea_derivatives": "inverse_dynamics_derivatives",
             "aba_derivatives": "forward_dynamics_derivatives"}
BACKENDS = ("c", "cpp")


@dataclass
class GeneratedFunction:
    algorithm: str
    function: Function
    seconds: float  # tracing into the IR plus printing C++ (the headline backend)
    sources: dict[str, Path] = field(default_factory=dict)  # backend -> source file


@dataclass
class GeneratedRobot:
    robot: Robot
    jac_link: str
    functions: dict[str, GeneratedFunction]
    headers: dict[str, Path]  # backend -> header declaring every benchmarked function
    prefix: str  # C prefix, e.g. ur5
    namespace: str  # C++ namespace
    # algorithm -> why kindsl generates no such function for this robot (the derivatives
    # past DENSE_MAX_COORDS): Pinocchio's side is still timed, ours reported not built
    missing: dict[str, str] = field(default_factory=dict)


def jacobian_request(robot: Robot, link: str) -> Request:
    return Request("jacobian", f"fr_{robot.base.name}", f"fr_{link}")


def generate(robot: Robot, out: Path, jac_link: str,
             algorithms: tuple[str, ...] = ALGORITHMS) -> GeneratedRobot:
    """Write out/<backend>/<algorithm>/ (one package each) and out/<backend>/all/."""
    rq = jacobian_request(robot, jac_link)
    names = {**GENERATED, "jac": rq.name}
    marks: list[tuple[str, float]] = []
    # only the timed functions are traced (the f_ext forms were: chain-100's derivatives,
    # 27 s); the derivative functions are opt-in, built only when a row times them
    derivatives = any(GENERATED.get(alg) in DERIVATIVE_FUNCTIONS for alg in algorithms)
    fns = build_functions(robot, [rq], lambda step: marks.append((step, time.perf_counter())),
                          derivatives, only={names[alg] for alg in algorithms})
    marks.append(("", time.perf_counter()))
    trace_s = {marks[i][0]: marks[i + 1][1] - marks[i][1] for i in range(len(marks) - 1)}
    by_name = {f.name: f for f in fns}
    chosen: dict[str, GeneratedFunction] = {}
    missing: dict[str, str] = {}
    for alg in algorithms:
        fn = by_name.get(names[alg])
        if fn is None:
            nv = robot.dof + (6 if robot.floating else 0)
            missing[alg] = f"not generated past {functions.DENSE_MAX_COORDS} coordinates ({nv})"
            continue
        gf = GeneratedFunction(alg, fn, trace_s.get(fn.name, 0.0))
        for backend in BACKENDS:
            t0 = time.perf_counter()
            files = generate_files(robot, backend, functions=[fn])
            if backend == "cpp":
                gf.seconds += time.perf_counter() - t0
            d = out / backend / alg
            write_files({k: v for k, v in files.items() if _is_library(k)}, d)
            src = d / next(k for k in files if k.endswith(
                ".c" if backend == "c" else ".cpp") and _is_library(k))
            if backend == "cpp":
                # The library instantiates double and float; the benchmark uses
                # (and compiles, and times the compile of) the double one only.
                text = src.read_text(encoding="utf-8")
                src = d / f"{src.stem}_double.cpp"
                src.write_text(double_only(text), encoding="utf-8")
            gf.sources[backend] = src
        chosen[alg] = gf
    headers = {}
    for backend in BACKENDS:
        files = generate_files(robot, backend, functions=[g.function for g in chosen.values()])
        d = out / backend / "all"
        write_files({k: v for k, v in files.items() if _is_header(k)}, d)
        headers[backend] = d / next(k for k in files if _is_header(k) and "_impl" not in k)
    prefix = sanitize(robot.name.lower())
    return GeneratedRobot(robot, jac_link, chosen, headers, prefix, sanitize(robot.name),
                          missing)


def double_only(cpp: str) -> str:
    """A generated C++ library source without its float instantiations (statements that
    may be wrapped over several lines, up to the one that ends with `;`)."""
    kept, dropping = [], False
    for line in cpp.splitlines(keepends=True):
        dropping = dropping or "<float>" in line
        if not dropping:
            kept.append(line)
        elif line.rstrip().endswith(";"):
            dropping = False
    return "".join(kept)


def _is_header(name: str) -> bool:
    return name.endswith((".h", ".hpp"))


def _is_library(name: str) -> bool:
    """The library's files (not the example, self-test or CMake project)."""
    stem = name.rsplit(".", 1)[0]
    return stem.endswith(("_dynamics", "_dynamics_impl"))

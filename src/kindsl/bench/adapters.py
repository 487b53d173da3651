"""The adapters between the timing program's kb_api.h and one robot's generated code.

An adapter's `run(i)` is a direct call of the generated function on state i's
arguments, already in the function's own types (raw arrays for C, Eigen
fixed-size vectors for C++, converted once in `prepare`), writing into
adapter-owned outputs: what a user's control loop would do.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jinja2

from kindsl.bench.codegen import ALGORITHMS, GeneratedRobot
from kindsl.ir.function import Function

STATE_FIELDS = ("q", "qd", "qdd", "tau", "base_v", "base_a", "gravity")
# The outputs, in order, that bench_main.cpp maps Pinocchio's derivatives onto (kb_api.h),
# by (algorithm, floating base).
_ID, _FD = ("dtau_dq", "dtau_dqd", "M"), ("qdd", "dqdd_dq", "dqdd_dqd", "dqdd_dtau")
LAYOUTS = {("rnea_derivatives", False): _ID, ("rnea_derivatives", True): (*_ID, "dtau_dgravity"),
           ("aba_derivatives", False): _FD, ("aba_derivatives", True): ("base_a", *_FD)}


@dataclass(frozen=True)
class Impl:
    """One implementation linked into a timing program."""

    name: str  # as the tables show it: "c", "cpp", "cpp-native"
    backend: str  # "c" or "cpp"
    native: bool  # our code compiled with -march=native

    @property
    def sym(self) -> str:
        return "kb_" + self.name.replace("-", "_")


IMPLS = (Impl("cpp", "cpp", False), Impl("c", "c", False), Impl("cpp-native", "cpp", True))


def harness_env(harness: Path) -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(harness)),
                              undefined=jinja2.StrictUndefined, trim_blocks=True,
                              lstrip_blocks=True, keep_trailing_newline=True)


def _check_inputs(fn: Function) -> None:
    for a in fn.inputs:
        if a.kind != "params" and a.name not in STATE_FIELDS:
            raise ValueError(f"{fn.name}: input '{a.name}' has no place in the benchmark states")


def check_layout(alg: str, fn: Function, floating: bool) -> None:
    """ValueError where a derivative function's outputs are not those the timing program's
    check reads (LAYOUTS): a change of the generated layout must change the check too."""
    want = LAYOUTS.get((alg, floating))
    got = tuple(o.name for o in fn.outputs)
    if want is not None and got != want:
        raise ValueError(f"{fn.name}: outputs {', '.join(got)}; the benchmark's check "
                         f"(bench_main.cpp) reads {', '.join(want)}")


def c_call(fn: Function, prefix: str, out: str) -> dict[str, Any]:
    """One generated C function's call: inputs from the state `s` (or the adapter's
    `params_`), outputs one after another into the array `out`, of `size` values."""
    args, offset = [], 0
    for a in fn.inputs:
        args.append("&params_" if a.kind == "params" else f"s->{a.name}")
    for o in fn.outputs:
        args.append(f"{out} + {offset}")
        offset += o.size
    return {"call_name": f"{prefix}_{fn.ident}", "args": args, "size": offset}


def cpp_call(fn: Function, out: str, nframes: int) -> dict[str, Any]:
    """One generated C++ function's call on state i: inputs from the per-state vectors
    named after them (or `params_`), each output into a variable `<out><k>` of its type."""
    args = ["params_" if a.kind == "params" else f"{a.name}[i]" for a in fn.inputs]
    outputs = []
    for k, o in enumerate(fn.outputs):
        var = f"{out}{k}"
        poses = o.name == "poses"
        outputs.append({
            "var": var, "rows": o.rows, "cols": o.cols, "poses": poses,
            "type": (f"std::array<Eigen::Matrix<double, 4, 4>, {nframes}>" if poses
                     else f"Eigen::Matrix<double, {o.rows}, {o.cols}>"),
            "first": f"{var}[0](0, 0)" if poses else f"{var}(0, 0)"})
        args.append(var)
    return {"call_name": fn.ident, "args": args, "outputs": outputs,
            "size": sum(o.size for o in fn.outputs)}


def write_adapters(env: jinja2.Environment, gen: GeneratedRobot, impl: Impl,
                   out: Path) -> list[Path]:
    """The adapter source of one implementation: one file, to compile with
    -I<harness> -I<the combined header's folder>."""
    robot = gen.robot
    header = gen.headers[impl.backend].name
    names = [a for a in ALGORITHMS if a in gen.functions]
    fns: list[dict[str, Any]] = []
    common = {"impl": impl.name, "robot": robot.name, "header": header, "sym": impl.sym,
              "params": bool(robot.params), "names": names, "all_fns": ALGORITHMS}
    if impl.backend == "c":
        for alg in names:
            fn = gen.functions[alg].function
            _check_inputs(fn)
            check_layout(alg, fn, robot.floating)
            fns.append({"alg": alg, **c_call(fn, gen.prefix, f"out_{alg}")})
        text = env.get_template("adapter_c.c.j2").render(
            fns=fns, prefix=gen.prefix, macro=gen.prefix.upper(), **common)
        return [_write(out / f"{impl.sym}.c", text)]
    inputs: dict[str, int] = {}
    nframes = len(robot.frame_names())
    for alg in names:
        fn = gen.functions[alg].function
        _check_inputs(fn)
        check_layout(alg, fn, robot.floating)
        for a in fn.inputs:
            if a.kind != "params":
                inputs.setdefault(a.name, a.size)
        fns.append({"alg": alg, **cpp_call(fn, f"out_{alg}", nframes)})
    text = env.get_template("adapter_cpp.cpp.j2").render(
        fns=fns, ns=gen.namespace, inputs=list(inputs.items()), **common)
    return [_write(out / f"{impl.sym}.cpp", text)]


def write_impls_table(env: jinja2.Environment, impls: list[Impl], out: Path) -> Path:
    return _write(out, env.get_template("impls.c.j2").render(syms=[i.sym for i in impls]))


def _write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path

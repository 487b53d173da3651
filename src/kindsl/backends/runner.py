"""Evaluate through generated code: generate, compile once into a cache, call via cffi.

`evaluate(robot, algo, inputs, params, backend)` takes the same JSON state and
returns the same keys as the reference (kindsl.algorithms.evaluate), so any
result can be compared with it. C is loaded directly; C++ through a small
extern "C" shim that maps plain arrays onto the Eigen API.
"""

from __future__ import annotations

import hashlib
import subprocess
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from kindsl import cache
from kindsl.backends.common import (
    GenerateOptions,
    generate_files,
    param_identifiers,
    render_snippet,
    write_files,
)
from kindsl.backends.config import config_for
from kindsl.backends.eigen import eigen_include
from kindsl.codegen.functions import (
    DENSE_MAX_COORDS,
    Request,
    build_functions,
    default_requests,
)
from kindsl.ir.function import Function
from kindsl.model import Robot
from kindsl.names import sanitize

_LOADED: dict[str, tuple[Any, Any]] = {}
# (id(robot), backend, requests, flags) -> (robot, ffi, lib, functions): skips re-tracing
_BY_ROBOT: dict[tuple[Any, ...], tuple[Robot, Any, Any, dict[str, Function]]] = {}


# eval's derivative algorithms: the generated function, whose outputs are the JSON keys
# (vectors flat, matrices as rows), base_a spelt as the reference spells it.
DERIVATIVES = {"id-derivatives": "inverse_dynamics_derivatives",
               "fd-derivatives": "forward_dynamics_derivatives"}
KEYS = {"base_a": "base_acceleration"}


class CompileError(RuntimeError):
    """The generated code did not compile (a bug of the generator): the compiler's output."""


def _cdecl(fn: Function, prefix: str) -> str:
    args = []
    for a in fn.inputs:
        args.append(f"const {prefix}_params *p" if a.kind == "params"
                    else f"const double {a.name}[{a.size}]")
    args += [f"double {o.name}[{o.size}]" for o in fn.outputs]
    return f"{_ret(fn)} {prefix}_{fn.ident}({', '.join(args)});"


def _ret(fn: Function) -> str:
    """A function that factors M returns its status (backends.common.STATUS_DOC)."""
    return "int" if fn.pivots else "void"


def _shim(fns: Sequence[Function], robot: Robot, package: str) -> str:
    """C functions over flat arrays around the C++ templates (backends/templates/shim.cpp.j2)."""
    functions = [{"name": fn.ident, "ret": _ret(fn), "status": bool(fn.pivots),
                  "inputs": [{"name": a.name, "size": a.size, "params": a.kind == "params"}
                             for a in fn.inputs],
                  "outputs": fn.outputs,
                  "params": [f"const double* {a.name}" for a in fn.inputs]
                  + [f"double* {o.name}" for o in fn.outputs],
                  "call": ["p_" if a.kind == "params" else f"{a.name}_" for a in fn.inputs]
                  + [f"{o.name}_" for o in fn.outputs]} for fn in fns]
    return render_snippet("shim.cpp.j2", functions=functions, ns=sanitize(robot.name),
                          macro=sanitize(robot.name.lower()).upper(), package=package,
                          nframes=len(robot.frame_names()), params=param_identifiers(robot))


def _shim_cdecl(fn: Function) -> str:
    args = [f"const double* {a.name}" for a in fn.inputs] + [f"double* {o.name}"
                                                              for o in fn.outputs]
    return f"{_ret(fn)} shim_{fn.ident}({', '.join(args)});"


def compile_library(robot: Robot, backend: str, requests: Sequence[Request],
                    opt: str = "-O1", flags: Sequence[str] = (), pairs: bool = True,
                    derivatives: bool = False, only: Sequence[str] | None = None,
                    loops: bool = True) -> tuple[Any, Any, dict[str, Function]]:
    """(ffi, lib, functions by identifier) for a robot, compiled once per distinct generated code
    (pairs, loops: the C and C++ Config's, the mirrored limbs two at a time, the DotLoops;
    derivatives: the derivative functions too, codegen.functions.DERIVATIVE_FUNCTIONS;
    only: these functions alone, by name, where a test needs one of a big robot's)."""
    import cffi

    rkey = (id(robot), backend, tuple(requests), opt, tuple(flags), pairs, derivatives,
            None if only is None else tuple(only), loops)
    hit = _BY_ROBOT.get(rkey)
    if hit is not None and hit[0] is robot:
        return hit[1], hit[2], hit[3]
    fns = build_functions(robot, requests, derivatives=derivatives, only=only)
    by_name = {fn.ident: fn for fn in fns}
    options = GenerateOptions(requests=tuple(requests), model_path=robot.source,
                              config=config_for(backend, pairs=pairs, loops=loops),
                              derivatives=derivatives)
    files = generate_files(robot, backend, options, functions=fns)
    pkg = f"{sanitize(robot.name.lower())}_dynamics"
    prefix = sanitize(robot.name.lower())
    digest = hashlib.sha256()
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + files[name].encode() + b"\0")
    shim = _shim(fns, robot, pkg) if backend == "cpp" else ""
    digest.update(" ".join([opt, *flags]).encode() + shim.encode())
    key = f"{backend}-{pkg}-{digest.hexdigest()[:16]}"
    if robot.params:
        fields = " ".join(f"double {ident};" for ident in param_identifiers(robot))
        typedefs = f"typedef struct {{ {fields} }} {prefix}_params;\n"
    else:
        typedefs = ""
    if backend == "c":
        cdef = typedefs + "\n".join(_cdecl(fn, prefix) for fn in fns)
    else:
        cdef = "\n".join(_shim_cdecl(fn) for fn in fns)
    if key in _LOADED:
        ffi, lib = _LOADED[key]
        _BY_ROBOT[rkey] = (robot, ffi, lib, by_name)
        return ffi, lib, by_name
    root = cache.cache_dir()
    out = root / key
    so = out / f"lib{pkg}.so"
    with cache.using(root):
        if not cache.verified(out):  # never dlopen a library the record does not vouch for
            cache.discard(out)
            out = cache.publish(_build_library(files, backend, pkg, shim, opt, flags, out), out)
    ffi = cffi.FFI()
    ffi.cdef(cdef)
    lib = ffi.dlopen(str(so))
    _LOADED[key] = (ffi, lib)
    _BY_ROBOT[rkey] = (robot, ffi, lib, by_name)
    return ffi, lib, by_name


def _build_library(files: dict[str, str], backend: str, pkg: str, shim: str, opt: str,
                   flags: Sequence[str], out: Path) -> Path:
    """Compile lib<pkg>.so in a private folder beside `out`; the folder."""
    tmp = cache.private(out)
    write_files(files, tmp)
    so = f"lib{pkg}.so"
    if backend == "c":
        cmd = ["gcc", "-std=c99", opt, *flags, "-shared", "-fPIC", f"{pkg}.c", "-o", so, "-lm"]
    else:
        (tmp / "shim.cpp").write_text(shim)
        cmd = ["g++", "-std=c++17", opt, *flags, "-shared", "-fPIC", f"-I{eigen_include()}",
               "shim.cpp", "-o", so]
    try:
        proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, check=False)
    except OSError as e:  # not the cache's fault: no compiler
        raise CompileError(f"cannot run {cmd[0]}: {e.strerror or e}") from None
    if proc.returncode != 0:
        raise CompileError(f"{' '.join(cmd)} failed in {tmp}:\n{proc.stderr[-4000:]}")
    return tmp


def call(ffi: Any, lib: Any, fn: Function, backend: str, prefix: str,
         inputs: Mapping[str, Any], robot: Robot | None = None) -> dict[str, np.ndarray]:
    """Call one compiled function on numeric inputs (by argument name); outputs by name.
    A nonzero status (a pivot of M that is not positive) is a NonFiniteResult, naming
    `robot`'s joint when given."""
    args: list[Any] = []
    keep: list[Any] = []
    for a in fn.inputs:
        vals = [float(x) for x in inputs[a.name]]
        if len(vals) != a.size:
            raise ValueError(f"{fn.name}: '{a.name}' has {len(vals)} values, expected {a.size}")
        if a.kind == "params" and backend == "c":
            buf = ffi.new(f"{prefix}_params *")
            for k, name in enumerate(inputs["__param_names__"]):
                setattr(buf, name, vals[k])
        else:
            buf = ffi.new("double[]", vals)
        keep.append(buf)
        args.append(buf)
    outs = {}
    for o in fn.outputs:  # NaN first: an entry the function does not write shows
        buf = ffi.new("double[]", [float("nan")] * max(o.size, 1))
        outs[o.name] = buf
        args.append(buf)
    name = f"{prefix}_{fn.ident}" if backend == "c" else f"shim_{fn.ident}"
    status = getattr(lib, name)(*args)
    if status:
        from kindsl.algorithms.guards import NonFiniteResult, singular_message

        raise NonFiniteResult(singular_message(robot, fn.name, status))
    return {k: np.array([v[i] for i in range(fn.output(k).size)]) for k, v in outs.items()}


def evaluate(robot: Robot, algo: str, inputs: Any, params: Mapping[str, float] | None = None,
             backend: str = "c", requests: Sequence[Request] | None = None,
             opt: str = "-O1", flags: Sequence[str] = (), pairs: bool = True, *,
             allow_nonphysical: bool = False, derivatives: bool = False) -> dict[str, Any]:
    """Like kindsl.algorithms.evaluate, computed by the generated `backend` code, with
    the same checks of the parameters and of the result (kindsl.algorithms.guards).

    requests: the transforms and Jacobians to generate (default: default_requests,
    of every link and leaf frame from the base); the pair a transform or jacobian asks
    for is added. derivatives: build the derivative functions too (compile_library's; an
    id-derivatives or fd-derivatives algo builds them anyway)."""
    from kindsl.algorithms.guards import FORWARD, check_fd_defined, check_finite, checked_params
    from kindsl.algorithms.state import StateError, coordinate_names, parse_state

    st = parse_state(robot, algo, inputs)
    env = checked_params(robot, params, allow_nonphysical=allow_nonphysical)
    if algo in FORWARD:
        check_fd_defined(robot, env)
    reqs = list(default_requests(robot) if requests is None else requests)
    if st.frames is not None and Request(algo, *st.frames) not in reqs:
        reqs.append(Request(algo, st.frames[0], st.frames[1]))
    try:
        ffi, lib, fns = compile_library(robot, backend, reqs, opt, flags, pairs,
                                        derivatives or algo in DERIVATIVES)
    except (CompileError, OSError) as e:  # no compiler, no Eigen, no cache: a message
        raise StateError(f"backend '{backend}' could not build the generated code: "
                         f"{str(e)[:2000]}") from None
    prefix = sanitize(robot.name.lower())
    n = robot.dof
    joints = coordinate_names(robot)  # mimic joints coupled: the independent ones only
    fext = np.zeros(6 * (n + 1))
    for b, lk in enumerate(robot.links):
        if lk.name in st.f_ext:
            fext[6 * b:6 * b + 6] = st.f_ext[lk.name]
    args = {"q": st.q, "qd": st.qd, "qdd": st.qdd, "tau": st.tau, "gravity": st.gravity,
            "base_v": st.base_velocity, "base_a": st.base_acceleration, "f_ext": fext,
            "params": [env[p.name] for p in robot.params],
            "__param_names__": param_identifiers(robot)}

    def run(name: str, **over: Any) -> dict[str, np.ndarray]:
        return call(ffi, lib, fns[name], backend, prefix, {**args, **over}, robot)

    result = _json(_results(robot, algo, st, fns, run))
    check_finite(robot, algo, st, env, result)
    return {"joints": joints, **result}


def _results(robot: Robot, algo: str, st: Any, fns: Mapping[str, Function],
             run: Callable[[str], dict[str, np.ndarray]]) -> dict[str, Any]:
    """The reference's keys (kindsl.algorithms.reference) from the generated functions;
    run(name) calls one on the state."""
    from kindsl.algorithms.state import StateError, coordinate_names

    joints = coordinate_names(robot)
    sx = "_fext" if st.f_ext else ""
    fl = robot.floating
    res: dict[str, Any]
    if algo == "id":
        out = run("inverse_dynamics" + sx)
        res = {"base_wrench": out["base_wrench"], "tau": out["tau"]} if fl else \
            {"tau": out["tau"]}
    elif algo == "id-hybrid":
        out = run("inverse_dynamics_free_base" + sx)
        res = {"base_acceleration": out["base_a"], "tau": out["tau"]}
    elif algo in ("gravity", "nonlinear"):
        total = run("gravity_terms")["g"]
        if algo == "nonlinear":
            total = total + run("coriolis_terms")["c"]
        res = {"base_wrench": total[:6], "tau": total[6:]} if fl else {"tau": total}
    elif algo == "fd":
        out = run("forward_dynamics" + sx)
        res = {"base_acceleration": out["base_a"], "qdd": out["qdd"]} if fl else \
            {"qdd": out["qdd"]}
    elif algo in DERIVATIVES:
        name = DERIVATIVES[algo] + sx
        if name not in fns:  # O(n^2) straight-line outputs: generated up to a size
            raise StateError(f"the generated code of {robot.name} has no {name} (not "
                             f"generated above {DENSE_MAX_COORDS} coordinates); use "
                             "--backend reference")
        out = run(name)
        res = {KEYS.get(o.name, o.name): out[o.name] if o.cols == 1
               else out[o.name].reshape(o.rows, o.cols) for o in fns[name].outputs}
    elif algo == "jsim":
        nv = len(joints) + (6 if fl else 0)
        res = {"M": run("joint_space_inertia")["M"].reshape(nv, nv)}
    elif algo == "fk":
        poses = run("forward_kinematics")["poses"].reshape(-1, 4, 4)
        res = {"poses": {name: poses[k] for k, name in enumerate(robot.frame_names())}}
    elif algo in ("transform", "jacobian"):
        assert st.frames is not None
        rq = (algo, st.frames[0], st.frames[1])
        ident = next((f.ident for f in fns.values() if f.request == rq), None)
        if ident is None:
            raise StateError(f"no generated {algo} for {rq[1]}:{rq[2]}")
        out = run(ident)
        res = {"X": out["T"].reshape(4, 4)} if algo == "transform" else \
            {"J": out["J"].reshape(6, len(joints))}
    else:
        raise StateError(f"unknown algorithm '{algo}'")
    return res


def _json(x: Any) -> Any:
    if isinstance(x, dict):
        return {k: _json(v) for k, v in x.items()}
    return np.asarray(x, dtype=float).tolist()

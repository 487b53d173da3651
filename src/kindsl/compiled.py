"""`kindsl.compile(robot)`: the generated C dynamics as a Python extension, cached on disk.

The C backend's code plus a small batched loop (`kb_<function>`: N states,
one row each, an input of one state shared with stride 0; a big model's in
several translation units, compiled in parallel) is built with cffi
in out-of-line API mode into an extension module; a generated wrapper module
(backends/python/templates/compiled.py.j2) checks shapes and dtypes, lays out
NumPy arrays and calls the loop. cffi releases the GIL around every call into
C, so a batch runs without it.

Cache (kindsl.cache: $KINDSL_CACHE, else ~/.cache/kindsl): each build lives in a folder
named by a hash of its generated sources, the compiler and its flags, the
Python ABI and cffi's version, so changing any of them builds anew. An index
keyed by the model itself (its repr, the requests, whether the derivative
functions are in, the flags and a fingerprint of kindsl's own code) maps to
that folder, so a second call, in this process or the next, neither traces
nor compiles.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import sysconfig
import time
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

from kindsl import cache as kcache
from kindsl._version import __version__
from kindsl.backends.common import (
    GenerateOptions,
    generate_files,
    param_identifiers,
    render_snippet,
    write_files,
)
from kindsl.backends.layout import signature
from kindsl.backends.runner import CompileError
from kindsl.cache import cache_dir
from kindsl.codegen.functions import Request, build_functions, with_defaults
from kindsl.ir.constants import ConstantTable
from kindsl.ir.function import PIVOT, Function
from kindsl.loader import LoadOptions
from kindsl.model import Robot
from kindsl.names import sanitize
from kindsl.progress import Progress

_LOADED: dict[str, ModuleType] = {}
_GIL_CHECK = "static int kindsl_gil_held(void) { return PyGILState_Check(); }\n"
# The vector kernels of the batched loops are compiled at -O1: about 15% slower than -O2
# at a third of the compile time (those functions are long and wide).
LANE_OPT = "-O1"
# They are most of a big model's compile time (talos: 53 of 87 CPU seconds), so they
# are split into translation units of about this many operations, compiled in parallel
# (a small model's are one, batch.c).
BATCH_UNIT_OPS = 30000


def compile(robot: Robot | str | os.PathLike[str], *, requests: Sequence[Request] | None = None,
            defaults: bool = True, derivatives: bool = False, opt: str = "-O2",
            flags: Sequence[str] = (), native: bool = True, backend: str = "c",
            cache: str | os.PathLike[str] | None = None, options: LoadOptions | None = None,
            verbose: bool = False) -> ModuleType:
    """The robot's generated dynamics as a module of NumPy functions.

    robot: a Robot, or a .kindsl / .urdf path (loaded with kindsl.load).
    requests: transforms and Jacobians to generate besides the defaults, as
      kindsl.Request("transform" or "jacobian", A, B) (frames by name: A_T_B, A_J_B).
    defaults: whether to generate the default ones too: of every link frame and of
      every leaf frame (a URDF tool or foot: no link below it) relative to the base
      (kindsl.codegen.functions.default_requests); False: `requests` only.
    derivatives: also inverse_dynamics_derivatives, forward_dynamics_derivatives and
      their _fext forms (up to 100 coordinates, DENSE_MAX_COORDS). Off by default:
      they are most of a big robot's code and build time (talos's
      inverse_dynamics_derivatives alone: 1 MiB of C, 23 s of gcc -O3). Without
      them, calling one raises an AttributeError that says how to get it.
    backend: "c" (compiled with cffi and the C compiler $CC, default gcc) or
      "python" (the pure-NumPy module, for machines without a compiler).
    native: compile for this machine's processor (-march=native, where the compiler
      takes it); the processor is then part of the cache key.
    cache: the cache folder (default $KINDSL_CACHE, $XDG_CACHE_HOME/kindsl or
      ~/.cache/kindsl; kindsl.cache). A build whose files no longer match their
      record (truncated, emptied) is rebuilt, never loaded. A cache that cannot be
      written raises kindsl.cache.CacheError (an OSError) naming the folder; a build
      that fails, CompileError.
    options: how to load a model path (kindsl.LoadOptions: floating base, mimic...).

    The module has one function per generated function (inverse_dynamics,
    forward_dynamics, joint_space_inertia, forward_kinematics, transform_A_B,
    jacobian_A_B, ...), each documented, plus `transform(a, b, q)` and
    `jacobian(a, b, q)` by frame names (UnknownPairError, a KeyError, for a pair
    not generated), the constants NQ, NV, JOINTS, FRAMES, PARAMS and `limits`, the
    joint limits (JointLimits). A `.pyi` stub lies beside the module's file
    (`__file__`).
    """
    if not isinstance(robot, Robot):
        from kindsl.loader import load

        robot = load(Path(robot), options or LoadOptions())
    if backend not in ("c", "python"):
        raise ValueError(f"unknown backend '{backend}' (one of: c, python)")
    root = Path(cache) if cache is not None else cache_dir()
    reqs = with_defaults(robot, requests, defaults)  # ValueError: an unknown frame
    cc = os.environ.get("CC", "gcc")
    toolchain = _toolchain(cc) if backend == "c" else "python"
    if backend == "c" and native and _native_ok(cc):
        # for this machine's processor, like a JIT: the processor is part of the key
        flags = (*flags, "-march=native")
        toolchain += f"; {_processor()}"
    quick = _digest([repr(robot), repr(reqs), f"derivatives={derivatives}", backend, opt,
                     *flags, toolchain, _fingerprint()])
    loaded = f"{root.resolve()}/{quick}"
    if loaded in _LOADED:
        return _LOADED[loaded]
    with kcache.using(root):
        build = _indexed(root, quick)
        if build is None:
            build = _build(robot, reqs, derivatives, backend, opt, flags, cc, toolchain, root,
                           verbose)
            _index(root, quick, build)
    module = _import(build)
    _LOADED[loaded] = module
    return module


def _indexed(root: Path, quick: str) -> Path | None:
    """The build the index names for this model, if it is there and sound."""
    try:
        name = (root / "index" / quick).read_text().strip()
    except OSError:
        return None
    build = root / name
    return build if name and kcache.verified(build) else None


def _index(root: Path, quick: str, build: Path) -> None:
    index = root / "index"
    index.mkdir(parents=True, exist_ok=True)
    kcache.sweep(index)
    tmp = kcache.own_name(index / quick)
    tmp.write_text(build.name + "\n")
    tmp.replace(index / quick)


def _digest(parts: Sequence[str]) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode() + b"\0")
    return h.hexdigest()[:20]


@functools.lru_cache(maxsize=1)
def _fingerprint() -> str:
    """kindsl's own code: a change of the generator invalidates the model index."""
    pkg = Path(__file__).resolve().parent
    h = hashlib.sha256(__version__.encode())
    for p in sorted(pkg.rglob("*")):
        if p.suffix in (".py", ".j2", ".tx") and "__pycache__" not in p.parts:
            h.update(str(p.relative_to(pkg)).encode() + b"\0" + p.read_bytes())
    return h.hexdigest()


@functools.lru_cache(maxsize=4)
def _toolchain(cc: str) -> str:
    """The compiler's identity, the Python ABI and cffi's version: part of every key."""
    try:
        import cffi
    except ImportError:
        raise CompileError("cffi is not installed (pip install cffi), or use "
                           "kindsl.compile(robot, backend='python') for the pure-NumPy "
                           "module") from None

    try:
        proc = subprocess.run([cc, "--version"], capture_output=True, text=True, check=False)
    except OSError:
        raise CompileError(f"no C compiler '{cc}' found: install gcc (or set $CC), or use "
                           "kindsl.compile(robot, backend='python') for the pure-NumPy "
                           "module") from None
    first = (proc.stdout or proc.stderr).splitlines()[:1]
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    return f"{cc}: {first[0] if first else '?'}; {suffix}; cffi {cffi.__version__}"


@functools.lru_cache(maxsize=4)
def _native_ok(cc: str) -> bool:
    """Whether the compiler takes -march=native (some do not, on some processors)."""
    try:
        proc = subprocess.run([cc, "-march=native", "-x", "c", "-c", "-o", os.devnull, "-"],
                              input="int kindsl_probe;\n", capture_output=True, text=True,
                              check=False)
    except OSError:
        return False
    return proc.returncode == 0


@functools.lru_cache(maxsize=1)
def _processor() -> str:
    """This machine's processor: model and feature flags (Linux), else what platform says."""
    import platform

    text = ""
    with contextlib.suppress(OSError):
        lines = Path("/proc/cpuinfo").read_text().splitlines()
        text = "\n".join(ln for ln in lines if ln.split(":")[0].strip() in
                         ("model name", "flags", "Features", "CPU part"))
        text = "\n".join(dict.fromkeys(text.splitlines()))  # one copy per distinct line
    return _digest([platform.machine(), platform.processor(), text])


def c_type(robot: Robot) -> str:
    return f"{sanitize(robot.name.lower())}_params"


def batch_declarations(fns: Sequence[Function], robot: Robot) -> list[str]:
    """The batched loops' prototypes: every input with its row stride (0: shared), then
    the outputs, contiguous rows."""
    out = []
    for fn in fns:
        args = ["size_t count"]
        for a in fn.inputs:
            args += [f"const double *{a.name}", f"size_t {a.name}_stride"]
        args += [f"double *{o.name}" for o in fn.outputs]
        if fn.pivots:  # returns the first failing state's status, its index in *failed
            out.append(signature(f"int kb_{fn.ident}", [*args, "size_t *failed"], ";"))
        else:
            out.append(signature(f"void kb_{fn.ident}", args, ";"))
    return out


def batch_source(fns: Sequence[Function], robot: Robot, package: str) -> str:
    """C loops over the generated functions, one state per row: LANES states at a time
    through the vector kernels (backends/python/lanes.py), the rest one by one
    (backends/templates/batch.c.j2)."""
    from kindsl.backends.c.sincos import vector_helper
    from kindsl.backends.python.lanes import LANES, constant_declarations, kernel

    out = []
    constants = ConstantTable()  # the file's, filled as its kernels are printed
    for fn, decl in zip(fns, batch_declarations(fns, robot), strict=True):
        params, call = [], []
        for a in fn.inputs:
            if a.kind == "params":
                params.append(f"{c_type(robot)} p;")
                params += [f"p.{ident} = {a.name}[i * {a.name}_stride + {k}];"
                           for k, ident in enumerate(param_identifiers(robot))]
                call.append("&p")
            else:
                call.append(f"{a.name} + i * {a.name}_stride")
        call += [f"{o.name} + i * {o.size}" for o in fn.outputs]
        lanes = [f"{a.name} + i * {a.name}_stride, {a.name}_stride" for a in fn.inputs]
        lanes += [f"{o.name} + i * {o.size}" for o in fn.outputs]
        # a function with a product loop (ProductLoop) runs one state at a time: its
        # straight-line part alone would fit the lanes
        lanes_kernel = ([] if fn.product is not None
                        else kernel(fn.with_pivots(), fn.ident, constants))
        out.append({"name": fn.ident, "decl": decl[:-1], "rows": [r for r, _ in fn.pivots],
                    "kernel": "\n".join(lanes_kernel),
                    "lanes": lanes, "params": params, "call": call})
    return render_snippet("batch.c.j2", package=package, prefix=sanitize(robot.name.lower()),
                          lanes=LANES, sincos=vector_helper(LANES), pivot=PIVOT,
                          functions=out, constants=constant_declarations(constants))


def batch_units(fns: Sequence[Function]) -> list[list[Function]]:
    """The functions in about total / BATCH_UNIT_OPS groups of like op counts (the
    largest first, each into the lightest group), each group in fns' order."""
    ops = [fn.counts["total"] for fn in fns]
    count = max(1, min(len(fns), -(-sum(ops) // BATCH_UNIT_OPS)))
    load = [0] * count
    group = [0] * len(fns)
    for i in sorted(range(len(fns)), key=lambda i: -ops[i]):
        group[i] = load.index(min(load))
        load[group[i]] += ops[i]
    return [[fn for fn, u in zip(fns, group, strict=True) if u == k] for k in range(count)]


def batch_file(k: int) -> str:
    """The k-th translation unit of the batched loops."""
    return "batch.c" if k == 0 else f"batch_{k}.c"


def _build(robot: Robot, reqs: tuple[Request, ...] | None, derivatives: bool, backend: str,
           opt: str, flags: Sequence[str], cc: str, toolchain: str, root: Path,
           verbose: bool) -> Path:
    """Trace, print and compile, showing the steps on a terminal (a floating-base robot's
    first build takes tens of seconds; later calls load it from the cache)."""
    progress = Progress()
    progress.note(f"kindsl.compile: building {robot.name}'s dynamics, once: the module is "
                  f"cached in {root}")
    t0 = time.perf_counter()
    try:
        out = _build_steps(robot, GenerateOptions(requests=reqs, model_path=robot.source,
                                                  derivatives=derivatives),
                           backend, opt, flags, cc, toolchain, root, verbose, progress)
    except BaseException:
        progress.done()
        raise
    progress.note(f"kindsl.compile: {robot.name} built in {time.perf_counter() - t0:.0f} s "
                  f"({out})")
    return out


def _build_steps(robot: Robot, options: GenerateOptions, backend: str, opt: str,
                 flags: Sequence[str], cc: str, toolchain: str, root: Path, verbose: bool,
                 progress: Progress) -> Path:
    from kindsl.backends.python import render

    fns = build_functions(robot, options.requests, progress, options.derivatives)
    package = f"{sanitize(robot.name.lower())}_dynamics"
    stub = render(robot, fns, "stub.pyi.j2", options, code=False, compiled=backend == "c")
    if backend == "python":
        files = {f"{package}.py": render(robot, fns, "module.py.j2", options)}
    else:
        c_files = generate_files(robot, "c", options, progress, functions=fns)
        files = {name: c_files[name] for name in (f"{package}.h", f"{package}.c")}
        files["batch.h"] = "\n".join(batch_declarations(fns, robot)) + "\n"
        for k, unit in enumerate(batch_units(fns)):
            files[batch_file(k)] = batch_source(unit, robot, package)
    # the extension's name (its PyInit_ symbol) follows the C; the folder's, every file
    ext = "_{}_{}".format(package, _digest([*(f"{k}\n{v}" for k, v in sorted(files.items())),
                                            opt, LANE_OPT, *flags, toolchain])[:12])
    if backend == "c":
        files[f"{package}.py"] = render(robot, fns, "compiled.py.j2", options, code=False,
                                        ext=ext)
    files[f"{package}.pyi"] = stub
    key = _digest([*(f"{k}\n{v}" for k, v in sorted(files.items())), backend, opt, LANE_OPT,
                   *flags, toolchain])
    out = root / f"py-{package}-{key}"
    if kcache.verified(out):
        return out
    kcache.discard(out)  # half there, or corrupt: never imported
    tmp = kcache.private(out)
    write_files(files, tmp)
    if backend == "c":
        batches = [name for name in files if name.startswith("batch") and name.endswith(".c")]
        progress(f"compiling with {cc} {opt}")
        _compile_extension(fns, robot, tmp, ext, package, batches, opt, flags, cc, verbose)
    return kcache.publish(tmp, out)


def _compile_extension(fns: Sequence[Function], robot: Robot, where: Path, ext: str,
                       package: str, batches: Sequence[str], opt: str, flags: Sequence[str],
                       cc: str, verbose: bool) -> None:
    import cffi

    ffi = cffi.FFI()
    ffi.cdef("\n".join([*batch_declarations(fns, robot), "int kindsl_gil_held(void);"]))
    ffi.set_source(ext, '#include "batch.h"\n' + _GIL_CHECK)
    with contextlib.redirect_stdout(None):  # cffi announces what it writes
        ffi.emit_c_code(str(where / f"{ext}.c"))
    so = ext + importlib.machinery.EXTENSION_SUFFIXES[0]
    include = sysconfig.get_paths()["include"]
    base = [cc, "-std=c99", *flags, "-fPIC", "-c"]
    jobs = [[*base, opt, f"-I{include}", "-I.", f"{ext}.c", "-o", f"{ext}.o"],
            [*base, opt, f"{package}.c", "-o", f"{package}.o"],
            *([*base, "-O0" if opt == "-O0" else LANE_OPT, unit, "-o", unit[:-2] + ".o"]
              for unit in batches)]
    procs = []
    for cmd in jobs:  # in parallel: the translation units are independent
        if verbose:
            print(" ".join(cmd), file=sys.stderr)
        try:
            procs.append((cmd, subprocess.Popen(cmd, cwd=where, stdout=subprocess.PIPE,
                                                stderr=subprocess.PIPE, text=True)))
        except OSError as e:  # not the cache's fault: the compiler went missing
            raise CompileError(f"cannot run {cc}: {e.strerror or e}") from None
    failed = []
    for cmd, p in procs:
        _, err = p.communicate()
        if p.returncode != 0:
            failed.append(f"{' '.join(cmd)} failed in {where}:\n{err[-4000:]}")
    link = [cc, *flags, "-shared", f"{ext}.o", f"{package}.o",
            *(unit[:-2] + ".o" for unit in batches), "-o", so, "-lm"]
    if not failed:
        proc = subprocess.run(link, cwd=where, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            failed.append(f"{' '.join(link)} failed in {where}:\n{proc.stderr[-4000:]}")
    if failed:
        raise CompileError("\n".join(failed))


def _import(build: Path) -> ModuleType:
    py = next(p for p in build.glob("*.py"))
    # the same build may lie in two caches: the name follows the folder's full path
    name = f"kindsl_compiled_{sanitize(build.name)}_{_digest([str(build.resolve())])[:8]}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, py)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


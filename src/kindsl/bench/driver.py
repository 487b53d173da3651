"""`kindsl bench`: generate, compile, check against Pinocchio, time; one result per robot.

The phases run for all robots before the next, so that nothing is compiling
while anything is timed: load and generate; write states and Pinocchio's
model; compile our code (timed); write adapters and link the timing programs
(CMake); run them one after the other; gate and summarise.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from kindsl.backends.common import printed_ops
from kindsl.bench.adapters import IMPLS, Impl, harness_env, write_adapters, write_impls_table
from kindsl.bench.build import CompileJob, cmake_build, compile_all, compiler_version
from kindsl.bench.codegen import (
    ALGORITHMS,
    GENERATED,
    GeneratedFunction,
    GeneratedRobot,
    generate,
)
from kindsl.bench.robots import HARNESS, BenchRobot, resolve
from kindsl.bench.states import GRAVITY, deepest_link, random_states, write_data

# Largest relative error (max-norm of the difference over max-norm of
# Pinocchio's output, worst state) accepted before a speed is printed.
TOLERANCE = 1e-9


@dataclass
class BenchOptions:
    states: int = 1000
    reps: int = 20
    # Each robot's program runs this many times, all robots once per round; the table
    # takes each robot's round where Pinocchio was fastest (the quietest machine,
    # judged by the reference alone): the shared machine's load moves whole robots.
    rounds: int = 1
    seed: int = 0
    out_dir: Path = Path("bench-out")
    build_dir: Path | None = None  # CMake's folder (default out_dir/build), reused between runs
    harness: Path = HARNESS
    impls: tuple[str, ...] = tuple(i.name for i in IMPLS)
    algorithms: tuple[str, ...] = ALGORITHMS
    jobs: int = 2
    compile_timeout: float = 300.0
    # Straight-line code takes GCC superlinear time in the function's size
    # (forward dynamics of a 50-joint chain, 103k operations: 91 s and 1.7 GB at
    # -O3; 175k, chain-100's inertia matrix, over 300 s on a loaded machine):
    # functions over max_ops are not built at all, and over extras_max_ops
    # only the headline implementation (C++, no -march=native) is. Both count
    # the operations printed straight-line (common.printed_ops: a loop's are
    # not; talos' FD derivatives 33k of 165k).
    max_ops: int = 120_000
    extras_max_ops: int = 15_000
    tolerance: float = TOLERANCE
    # Edits Pinocchio's model before it is written: tests use it to show that a
    # wrong model fails the check (and so gets no speed).
    pinocchio_hook: Callable[[Any], None] | None = None


@dataclass
class RobotRun:
    """Everything one robot went through."""

    bench: BenchRobot
    dir: Path
    gen: GeneratedRobot | None = None
    gen_seconds: float = 0.0
    jobs: dict[tuple[str, str], CompileJob] = field(default_factory=dict)  # (impl, alg)
    skipped: dict[tuple[str, str], str] = field(default_factory=dict)  # (impl, alg) -> why
    raw: dict[str, Any] = field(default_factory=dict)  # executable -> its JSON
    error: str = ""


def _log_default(msg: str) -> None:
    print(msg, flush=True)


def run_bench(specs: Sequence[str], opts: BenchOptions,
              log: Callable[[str], None] = _log_default) -> dict[str, Any]:
    """Run the benchmark on every spec; returns the summary (see summarise)."""
    t_start = time.perf_counter()
    out = opts.out_dir.resolve()
    impls = [i for i in IMPLS if i.name in opts.impls]
    runs: list[RobotRun] = []
    for spec in specs:
        bench = resolve(spec)
        runs.append(RobotRun(bench, out / "robots" / _safe(bench.label)))
    for r in runs:
        _generate_run(r, opts, log)
    _compile_functions(runs, impls, opts, log)
    benches = _compile_glue(runs, impls, opts)
    log("[bench] linking the timing programs (CMake; a first build compiles Pinocchio's side of "
        f"{', '.join(opts.algorithms)}: up to a minute each, {opts.jobs} at a time)")
    t0 = time.perf_counter()
    build_dir = opts.build_dir.resolve() if opts.build_dir else out / "build"
    exes = cmake_build(opts.harness, build_dir, benches, opts.algorithms, opts.jobs)
    log(f"[bench] CMake done in {time.perf_counter() - t0:.0f} s")
    _time_runs(runs, impls, exes, opts, log)
    summary = summarise(runs, opts, impls)
    summary["machine"]["total_seconds"] = round(time.perf_counter() - t_start, 1)
    return summary


def _generate_run(r: RobotRun, opts: BenchOptions, log: Callable[[str], None]) -> None:
    """One robot's generated code, and the data for the timing program."""
    from kindsl.pinocchio_bridge import to_pinocchio

    robot = r.bench.robot
    jac_link = deepest_link(robot)
    t0 = time.perf_counter()
    r.gen = generate(robot, r.dir / "gen", jac_link, opts.algorithms)
    r.gen_seconds = time.perf_counter() - t0
    for alg, why in r.gen.missing.items():
        r.skipped.update({(impl, alg): why for impl in opts.impls})
    pm = to_pinocchio(robot)
    pm.set_gravity(tuple(float(x) for x in GRAVITY))
    if opts.pinocchio_hook is not None:
        opts.pinocchio_hook(pm.model)
    st = random_states(robot, pm, opts.states, opts.seed)
    write_data(r.dir / "data", robot, pm, st, opts.reps, list(opts.algorithms), jac_link)
    base = " + floating base" if robot.floating else ""
    log(f"[bench] {r.bench.label}: {robot.dof} joints{base}, "
        f"generated in {r.gen_seconds:.1f} s")


def _compile_functions(runs: list[RobotRun], impls: list[Impl], opts: BenchOptions,
                       log: Callable[[str], None]) -> None:
    """Every generated function of every implementation, the headline's first; those
    over the op limits are skipped, with the reason."""
    first: list[CompileJob] = []  # the headline implementation's, then the others'
    rest: list[tuple[RobotRun, str, str, CompileJob]] = []  # run, impl, algorithm, job
    for r in runs:
        assert r.gen is not None
        # the code gcc compiles: the loops' operations are not in it (once a function,
        # not once an implementation: a big function's count walks its whole graph)
        printed = {alg: printed_ops(gf.function) for alg, gf in r.gen.functions.items()}
        for k, impl in enumerate(impls):
            for alg, gf in r.gen.functions.items():
                ops = printed[alg]
                if ops > opts.max_ops:
                    r.skipped[(impl.name, alg)] = \
                        f"{ops} ops printed > {opts.max_ops} (compile time)"
                    continue
                if k > 0 and ops > opts.extras_max_ops:
                    r.skipped[(impl.name, alg)] = f"{ops} ops printed > {opts.extras_max_ops}"
                    continue
                job = CompileJob(gf.sources[impl.backend], r.dir / "obj" / impl.name / f"{alg}.o",
                                 impl.backend, impl.native, weight=ops)
                r.jobs[(impl.name, alg)] = job
                if k == 0:
                    first.append(job)
                else:
                    rest.append((r, impl.name, alg, job))
    log(f"[bench] compiling {len(first) + len(rest)} generated files ({opts.jobs} at a time)")
    t0 = time.perf_counter()
    compile_all(first, opts.jobs, opts.compile_timeout)
    again = []
    for r, name, alg, job in rest:  # what the headline could not build, others need not try
        head = r.jobs.get((impls[0].name, alg))
        if head is not None and head.error:
            r.skipped[(name, alg)] = "the headline build failed"
            del r.jobs[(name, alg)]
        else:
            again.append(job)
    compile_all(again, opts.jobs, opts.compile_timeout)
    _skip_timed_out(runs)
    log(f"[bench] compiled in {time.perf_counter() - t0:.0f} s")


def _skip_timed_out(runs: list[RobotRun]) -> None:
    """A function whose compile ran past the limit is too large for the benchmark's time,
    as one over max_ops is (whose count misjudged it: chain-100's ID derivatives, 74k
    ops printed, past 300 s): not built, with the reason, rather than a failed check."""
    for r in runs:
        for key, job in list(r.jobs.items()):
            if job.timed_out:
                r.skipped[key] = f"{job.error} (compile time)"
                del r.jobs[key]


def _compile_glue(runs: list[RobotRun], impls: list[Impl], opts: BenchOptions
                  ) -> dict[str, list[Path]]:
    """The adapters and implementation tables; timing program name -> its objects."""
    env = harness_env(opts.harness / "harness")
    glue: list[CompileJob] = []
    benches: dict[str, list[Path]] = {}
    for r in runs:
        assert r.gen is not None
        for exe, group in _executables(impls):
            objs: list[Path] = []
            for impl in group:
                built = [a for a in r.gen.functions
                         if (impl.name, a) in r.jobs and not r.jobs[(impl.name, a)].error]
                gen = _only(r.gen, built)
                adir = r.dir / "adapters" / impl.name
                for src in write_adapters(env, gen, impl, adir):
                    if src.suffix in (".c", ".cpp"):
                        incs = (opts.harness / "harness", r.gen.headers[impl.backend].parent,
                                adir)
                        job = CompileJob(src, r.dir / "obj" / impl.name / f"{src.stem}.adapter.o",
                                         impl.backend, False, incs)
                        glue.append(job)
                        objs.append(job.obj)
                objs += [r.jobs[(impl.name, a)].obj for a in built]
            table = write_impls_table(env, group, r.dir / "adapters" / f"{exe}_impls.c")
            job = CompileJob(table, r.dir / "obj" / f"{exe}_impls.o", "c", False,
                             (opts.harness / "harness",))
            glue.append(job)
            benches[f"kb_{_safe(r.bench.label)}{exe}"] = [*objs, job.obj]
    compile_all(glue, opts.jobs, 300)
    bad = [j for j in glue if j.error]
    if bad:
        raise RuntimeError(f"adapter {bad[0].source} does not compile:\n{bad[0].error}")
    return benches


def _time_runs(runs: list[RobotRun], impls: list[Impl], exes: dict[str, Path],
               opts: BenchOptions, log: Callable[[str], None]) -> None:
    """Run every timing program opts.rounds times; keep each one's quietest round."""
    timed: dict[tuple[int, str], list[dict[str, Any]]] = {}
    for k in range(max(1, opts.rounds)):
        for ri, r in enumerate(runs):
            for exe, _ in _executables(impls):
                if r.error:
                    continue
                name = f"kb_{_safe(r.bench.label)}{exe}"
                result = r.dir / f"result{exe}.json"
                t0 = time.perf_counter()
                res = subprocess.run([str(exes[name]), str(r.dir / "data"), str(result)],
                                     capture_output=True, text=True, timeout=3600, check=False)
                if res.returncode != 0:
                    r.error = f"{name}: {res.stderr.strip()}"
                    log(f"[bench] {r.bench.label}: FAILED {r.error}")
                    continue
                timed.setdefault((ri, exe), []).append(json.loads(result.read_text()))
                log(f"[bench] {r.bench.label}{exe}: round {k + 1}, timed in "
                    f"{time.perf_counter() - t0:.1f} s")
    for (ri, exe), raws in timed.items():
        if not runs[ri].error:
            runs[ri].raw[exe] = quietest(raws)
            (runs[ri].dir / f"result{exe}.json").write_text(json.dumps(runs[ri].raw[exe]))


def quietest(raws: list[dict[str, Any]]) -> dict[str, Any]:
    """Of one program's runs, the one where Pinocchio's medians add up to the least."""
    def pinocchio_ns(raw: dict[str, Any]) -> float:
        return sum(statistics.median(i["ns"]) for f in raw["functions"] for i in f["impls"]
                   if i["name"] == "pinocchio")

    return min(raws, key=pinocchio_ns)


def _executables(impls: list[Impl]) -> list[tuple[str, list[Impl]]]:
    """Executable suffix -> its implementations: generic ones together, native apart."""
    out = []
    generic = [i for i in impls if not i.native]
    native = [i for i in impls if i.native]
    if generic:
        out.append(("", generic))
    if native:
        out.append(("_native", native))
    return out


def _only(gen: GeneratedRobot, algs: list[str]) -> GeneratedRobot:
    return GeneratedRobot(gen.robot, gen.jac_link, {a: gen.functions[a] for a in algs},
                          gen.headers, gen.prefix, gen.namespace)


def _safe(label: str) -> str:
    return "".join(c if c.isalnum() or c == "_" else "_" for c in label)


def _stats(ns: list[float]) -> dict[str, float]:
    return {"median": statistics.median(ns), "min": min(ns), "max": max(ns)}


def _function_entry(gf: GeneratedFunction | None, alg: str) -> dict[str, Any]:
    """A function's summary before its results are in (gf None: not generated)."""
    return {"function": gf.function.name if gf else GENERATED[alg],
            "ops": gf.function.counts if gf else {},
            "generation_seconds": round(gf.seconds, 3) if gf else 0.0, "compile_seconds": {},
            "object_bytes": {}, "pinocchio": {}, "ours": {}, "ratio": {}, "ratio_of_min": {},
            "check": {}, "skipped": {}}


def summarise(runs: list[RobotRun], opts: BenchOptions, impls: list[Impl]) -> dict[str, Any]:
    """The JSON summary: per robot and algorithm, ns per call (median, min, max) of
    Pinocchio and each implementation, the ratio Pinocchio / ours (only where the
    check passed), op counts, generation and compile times, object sizes."""
    import platform

    first_raw: dict[str, Any] = next((raw for r in runs for raw in r.raw.values()), {})
    robots = []
    for r in runs:
        assert r.gen is not None
        entry: dict[str, Any] = {
            "robot": r.bench.label, "model": r.bench.robot.name, "source": r.bench.source,
            "dof": r.bench.robot.dof, "floating": r.bench.robot.floating,
            "nv": r.bench.robot.dof + (6 if r.bench.robot.floating else 0),
            "jacobian_link": r.gen.jac_link, "generation_seconds": round(r.gen_seconds, 3),
            "error": r.error, "functions": {}}
        for alg in opts.algorithms:
            fe = _function_entry(r.gen.functions.get(alg), alg)
            for impl in impls:
                if (impl.name, alg) in r.skipped:
                    fe["skipped"][impl.name] = r.skipped[(impl.name, alg)]
                    continue
                job = r.jobs[(impl.name, alg)]
                if job.error:
                    fe["check"][impl.name] = {"ok": False, "error": job.error[-500:]}
                    continue
                fe["compile_seconds"][impl.name] = round(job.seconds, 2)
                fe["object_bytes"][impl.name] = job.size
            for exe, raw in r.raw.items():
                fn = next((f for f in raw["functions"] if f["name"] == alg), None)
                if fn is None:
                    continue
                pin_ns: list[float] = []
                for im in fn["impls"]:
                    if im["name"] == "pinocchio":
                        pin_ns = im["ns"]
                        fe["pinocchio"]["native_run" if exe else "generic_run"] = _stats(pin_ns)
                        continue
                    ok = im["max_rel_err"] <= opts.tolerance
                    fe["check"][im["name"]] = {
                        "ok": ok, "max_rel_err": im["max_rel_err"],
                        "max_abs_err": im["max_abs_err"], "worst_state": im["worst_state"]}
                    if not ok:
                        fe["check"][im["name"]]["worst_ours"] = im["worst_ours"][:48]
                        fe["check"][im["name"]]["worst_ref"] = im["worst_ref"][:48]
                        continue  # no speed for a wrong result
                    fe["ours"][im["name"]] = _stats(im["ns"])
                    fe["ratio"][im["name"]] = (statistics.median(pin_ns)
                                               / statistics.median(im["ns"]))
                    fe["ratio_of_min"][im["name"]] = min(pin_ns) / min(im["ns"])
            entry["functions"][alg] = fe
        robots.append(entry)
    return {
        "machine": {
            "cpu": _cpu_name(), "cores": _cores(), "platform": platform.platform(),
            "compiler": compiler_version(), "flags": "-O3 -DNDEBUG",
            "native_flags": "-O3 -DNDEBUG -march=native (our code only)",
            "pinocchio": first_raw.get("pinocchio_version", ""),
            "eigen": first_raw.get("eigen_version", ""),
            "states": opts.states, "reps": opts.reps, "rounds": max(1, opts.rounds),
            "tolerance": opts.tolerance,
        },
        "robots": robots,
    }


def _cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform

    return platform.processor()


def _cores() -> int:
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1

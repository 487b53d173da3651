"""The benchmark's compile jobs: -D definitions reach the compiler and its cache key
(benchmarks/paired_speed.py renames the old code's exported names with them); the
derivative layouts its check reads."""

from __future__ import annotations

import subprocess
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from kindsl.bench.adapters import check_layout
from kindsl.bench.build import CompileJob, compile_all
from kindsl.bench.codegen import double_only


def test_a_definition_renames_the_exported_function(tmp_path: Path) -> None:
    src = tmp_path / "lib.c"
    src.write_text("double ur5_f(double x) { return 2 * x; }\n")
    job = CompileJob(src, tmp_path / "lib.o", "c", defines=("ur5_f=old_ur5_f",))
    plain = CompileJob(src, tmp_path / "plain.o", "c")
    assert "-Dur5_f=old_ur5_f" in job.command()
    aligned = CompileJob(src, tmp_path / "lib.o", "c", flags=("-falign-functions=64",))
    assert aligned.command().index("-falign-functions=64") < aligned.command().index("-c")
    assert job.cache_key() != CompileJob(src, tmp_path / "lib.o", "c").cache_key()
    compile_all([job, plain])
    assert not job.error and not plain.error
    syms = subprocess.run(["nm", "--defined-only", str(job.obj)], capture_output=True,
                          text=True, check=True).stdout.split()
    assert "old_ur5_f" in syms and "ur5_f" not in syms


def test_double_only_drops_the_float_instantiations() -> None:
    text = "template void f<double>(double);\ntemplate void f<float>(float);\n"
    assert double_only(text) == "template void f<double>(double);\n"


def test_double_only_drops_a_wrapped_float_instantiation_whole() -> None:
    text = ("template void f<double>(\n    const double& q,\n    double& tau);\n"
            "template void f<float>(\n    const float& q,\n    float& tau);\n"
            "}  // namespace ur5\n")
    assert double_only(text) == ("template void f<double>(\n    const double& q,\n"
                                 "    double& tau);\n}  // namespace ur5\n")


def test_a_derivative_layout_the_check_does_not_read_is_refused() -> None:
    """bench_main.cpp maps Pinocchio's derivatives onto a fixed order of our outputs: a
    function with others (reordered, renamed) stops the run with both lists."""
    def fn(*names: str) -> Any:
        return SimpleNamespace(name="inverse_dynamics_derivatives",
                               outputs=[SimpleNamespace(name=n) for n in names])

    check_layout("rnea_derivatives", fn("dtau_dq", "dtau_dqd", "M"), floating=False)
    check_layout("rnea_derivatives", fn("dtau_dq", "dtau_dqd", "M", "dtau_dgravity"), True)
    check_layout("rnea", fn("tau"), floating=False)  # not a derivative: no layout
    with pytest.raises(ValueError, match="outputs M, dtau_dq, dtau_dqd; the benchmark's"):
        check_layout("rnea_derivatives", fn("M", "dtau_dq", "dtau_dqd"), floating=False)
    with pytest.raises(ValueError, match="reads base_a, qdd"):
        check_layout("aba_derivatives", fn("qdd", "dqdd_dq", "dqdd_dqd", "dqdd_dtau"), True)


def test_a_derivative_row_past_the_dense_limit_is_reported_not_generated(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Past DENSE_MAX_COORDS kindsl generates no derivatives (`kindsl bench chain-101
    --functions rnea_derivatives` stopped on a KeyError): the row is skipped with the
    reason, the others are generated. The limit is lowered so a 5-joint model shows it."""
    from kindsl.bench.codegen import generate
    from kindsl.bench.driver import _function_entry
    from kindsl.bench.robots import resolve
    from kindsl.bench.states import deepest_link
    from kindsl.codegen import functions

    monkeypatch.setattr(functions, "DENSE_MAX_COORDS", 4)
    robot = resolve("ex-fancy").robot
    gen = generate(robot, tmp_path, deepest_link(robot), ("rnea", "rnea_derivatives"))
    assert list(gen.functions) == ["rnea"]
    assert gen.missing == {"rnea_derivatives": "not generated past 4 coordinates (5)"}
    fe = _function_entry(gen.functions.get("rnea_derivatives"), "rnea_derivatives")
    assert fe["function"] == "inverse_dynamics_derivatives" and fe["ops"] == {}


def test_each_function_s_printed_ops_are_counted_once(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The compile step counts a function's printed operations (a walk of its whole
    graph) once, not once per implementation as it did (three times each)."""
    from kindsl.bench import driver
    from kindsl.bench.adapters import IMPLS

    counted: list[str] = []
    monkeypatch.setattr(driver, "printed_ops", lambda fn: counted.append(fn) or 10)
    monkeypatch.setattr(driver, "compile_all", lambda jobs, n, timeout: None)
    sources = {"c": tmp_path / "f.c", "cpp": tmp_path / "f.cpp"}
    gen: Any = SimpleNamespace(functions={
        alg: SimpleNamespace(function=alg, sources=sources) for alg in ("rnea", "crba")})
    run = driver.RobotRun(bench=Any, dir=tmp_path, gen=gen)
    driver._compile_functions([run], list(IMPLS), driver.BenchOptions(), lambda msg: None)
    assert sorted(counted) == ["crba", "rnea"]
    assert len(run.jobs) == 2 * len(IMPLS) and not run.skipped



def test_the_bench_traces_only_the_functions_it_times(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """`kindsl bench` traced every function of the library, the f_ext derivatives too,
    that no row times (chain-100: 27 s of its codegen); now just the benchmarked ones,
    each as the whole library's (same identifier and operations)."""
    from kindsl.bench import codegen
    from kindsl.bench.robots import resolve
    from kindsl.bench.states import deepest_link
    from kindsl.codegen.functions import build_functions

    traced: list[str] = []

    def spy(*args: Any, **kwargs: Any) -> Any:
        fns = build_functions(*args, **kwargs)
        traced.extend(fn.name for fn in fns)
        return fns

    monkeypatch.setattr(codegen, "build_functions", spy)
    robot = resolve("ex-fancy").robot
    link = deepest_link(robot)
    gen = codegen.generate(robot, tmp_path, link)
    names = [*codegen.GENERATED.values(), codegen.jacobian_request(robot, link).name]
    assert sorted(traced) == sorted(names)
    whole = {fn.name: fn for fn in build_functions(
        robot, [codegen.jacobian_request(robot, link)], derivatives=True)}
    for gf in gen.functions.values():
        fn = whole[gf.function.name]
        assert (gf.function.ident, gf.function.counts) == (fn.ident, fn.counts)


def test_a_compile_past_the_limit_is_not_built_not_failed(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A compile stopped at the timeout (chain-100's ID derivatives: `make bench` exited 2
    on them) is a function too large for the benchmark's time, as one over max_ops:
    skipped with the reason, left out of the programs, no failed check."""
    from kindsl.bench import driver
    from kindsl.bench.adapters import IMPLS

    src = tmp_path / "lib.c"
    src.write_text("double f(double x) { return 2 * x; }\n")
    job = CompileJob(src, tmp_path / "lib.o", "c")
    compile_all([job], timeout=1e-6)
    assert job.timed_out and job.error == "compile stopped after 0 s"

    def stop_crba(jobs: list[CompileJob], n: int, timeout: float) -> None:
        for j in jobs:
            if j.obj.stem == "crba":
                j.error, j.timed_out = f"compile stopped after {timeout:.0f} s", True

    monkeypatch.setattr(driver, "compile_all", stop_crba)
    sources = {"c": src, "cpp": src}
    gen: Any = SimpleNamespace(functions={
        alg: SimpleNamespace(function=alg, sources=sources) for alg in ("rnea", "crba")})
    monkeypatch.setattr(driver, "printed_ops", lambda fn: 10)
    run = driver.RobotRun(bench=Any, dir=tmp_path, gen=gen)
    driver._compile_functions([run], list(IMPLS), driver.BenchOptions(), lambda msg: None)
    assert {alg for _, alg in run.jobs} == {"rnea"}
    head = IMPLS[0].name
    assert run.skipped[(head, "crba")] == "compile stopped after 300 s (compile time)"
    assert {key for key in run.skipped} == {(i.name, "crba") for i in IMPLS}

"""The benchmark pipeline end to end on one small model, few states: the correctness
gate (passes on the real model, refuses a speed for a wrong one) and the shapes of
the table, the JSON and the plot. No timing thresholds."""

from __future__ import annotations

import copy
import json
import re
from pathlib import Path
from typing import Any

import pytest

from kindsl.bench import report
from kindsl.bench.codegen import ALGORITHMS
from kindsl.bench.driver import BenchOptions, quietest, run_bench
from kindsl.cli import main

MODEL = "ex-fancy"  # 5 joints r/p/r/p/r, runtime parameters: the adapters' hardest case
# What the tests time: all but the derivatives, whose Pinocchio sides take 131 s
# (pin_aba_derivatives.cpp) and 45-62 s (pin_rnea_derivatives.cpp) of CPU to compile
# (aba's 64; 2026-12-18), one to two minutes more of the suite. Their mapping onto ours
# (bench_main.cpp, compiled here with the rest) is checked where the benchmark runs them,
# its layout by test_bench_build.py; kindsl's derivatives against Pinocchio's: the oracle
# on every benchmark robot, fixed and floating, the base's orientation columns mapped
# (test_derivatives_pinocchio.py), eval's (test_eval_derivatives.py), and the generated
# code on this file's floating 4-link tree (test_python_bench.py, the joint columns).
TESTED = tuple(a for a in ALGORITHMS if not a.endswith("_derivatives"))


@pytest.fixture(scope="module")
def work(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # One work folder for the module: Pinocchio's side of the program builds once.
    return tmp_path_factory.mktemp("bench")


def _opts(work: Path, **kw: Any) -> BenchOptions:
    kw.setdefault("out_dir", work)
    kw.setdefault("algorithms", TESTED)
    return BenchOptions(states=16, reps=2, build_dir=work / "build", impls=("cpp", "c"), **kw)


@pytest.fixture(scope="module")
def summary(work: Path) -> dict[str, Any]:
    return run_bench([MODEL], _opts(work, rounds=2), log=lambda _m: None)


def test_the_quietest_round_is_the_one_where_pinocchio_was_fastest() -> None:
    def run(pin: list[float], ours: list[float]) -> dict[str, Any]:
        return {"functions": [{"name": "rnea", "impls": [{"name": "pinocchio", "ns": pin},
                                                        {"name": "cpp", "ns": ours}]}]}

    loaded, quiet = run([900.0, 950.0, 990.0], [50.0]), run([700.0, 710.0, 2000.0], [90.0])
    assert quietest([loaded, quiet]) is quiet  # by Pinocchio's median only
    assert quietest([loaded]) is loaded


def test_every_function_equals_pinocchio_and_is_timed(summary: dict[str, Any]) -> None:
    (robot,) = summary["robots"]
    assert robot["robot"] == MODEL and robot["dof"] == 5 and not robot["error"]
    assert set(robot["functions"]) == set(TESTED)
    for alg, fe in robot["functions"].items():
        for impl in ("cpp", "c"):
            chk = fe["check"][impl]
            assert chk["ok"], (alg, impl, chk)
            assert chk["max_rel_err"] <= 1e-9
            assert fe["ours"][impl]["min"] <= fe["ours"][impl]["median"] <= fe["ours"][impl]["max"]
            assert fe["ratio"][impl] > 0
        assert fe["pinocchio"]["generic_run"]["median"] > 0
        assert fe["ops"]["total"] > 0 and fe["object_bytes"]["cpp"] > 0
        assert fe["compile_seconds"]["cpp"] > 0


def test_wrong_model_gets_no_speed(work: Path) -> None:
    def heavier(model: Any) -> None:  # the last link 10% heavier: dynamics change, kinematics not
        inertia = model.inertias[model.njoints - 1]
        inertia.mass = inertia.mass * 1.1
        model.inertias[model.njoints - 1] = inertia

    opts = _opts(work, out_dir=work / "wrong", pinocchio_hook=heavier)
    bad = run_bench([MODEL], opts, log=lambda _m: None)
    fns = bad["robots"][0]["functions"]
    for alg in ("rnea", "crba", "aba"):
        for impl in ("cpp", "c"):
            assert not fns[alg]["check"][impl]["ok"]
            assert fns[alg]["check"][impl]["max_rel_err"] > 1e-6
            assert impl not in fns[alg]["ratio"] and impl not in fns[alg]["ours"]
    for alg in ("fk", "jac"):
        assert fns[alg]["check"]["cpp"]["ok"]
    table = report.markdown(bad)
    assert "WRONG" in table


def test_table_json_and_plot(summary: dict[str, Any], tmp_path: Path) -> None:
    table = report.markdown(summary)
    lines = table.splitlines()
    header = next(line for line in lines if line.startswith("| robot | DoF |"))
    assert header.count("|") == 2 + len(TESTED) + 1
    row = next(line for line in lines if line.startswith(f"| {MODEL} | 5 |"))
    # a ratio in every cell, starred where the passes disagree (a loaded machine)
    assert len(re.findall(r"\| [0-9.]+x\*? (?=\|)", row)) == len(TESTED)
    assert sum(line.startswith(f"| {MODEL} | ") for line in lines) == 1 + len(TESTED)
    assert "-O3 -DNDEBUG" in table and "Pinocchio" in table

    path = tmp_path / "r.json"
    report.write_json(summary, path)
    data = json.loads(path.read_text())
    fe = data["robots"][0]["functions"]["rnea"]
    assert set(fe) >= {"pinocchio", "ours", "ratio", "ops", "compile_seconds", "object_bytes"}
    assert fe["ratio"]["cpp"] == pytest.approx(
        fe["pinocchio"]["generic_run"]["median"] / fe["ours"]["cpp"]["median"])

    png = tmp_path / "p.png"
    report.plot(summary, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_ratio_the_load_moved_is_starred(summary: dict[str, Any]) -> None:
    noisy = copy.deepcopy(summary)
    fe = noisy["robots"][0]["functions"]["rnea"]
    pin = fe["pinocchio"]["generic_run"]
    pin["min"] = pin["median"]
    fe["ours"]["cpp"]["min"] = fe["ours"]["cpp"]["median"] / 2  # min and median ratios part
    row = next(line for line in report.markdown(noisy).splitlines()
               if line.startswith(f"| {MODEL} | 5 |"))
    assert f"{fe['ratio']['cpp']:.1f}x*" in row
    assert "\\* the ratio of the fastest passes" in report.markdown(noisy)


def test_cli_unknown_robot_is_a_located_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "no-such-robot"]) == 1
    err = capsys.readouterr().err
    assert "no-such-robot" in err and "Traceback" not in err


def test_a_subset_of_functions_builds_only_its_part_of_pinocchio(
        work: Path, summary: dict[str, Any]) -> None:
    # after the full run in the same folders: nothing compiles again, the programs relink
    objects = {o: o.stat().st_mtime_ns for o in (work / "build").rglob("*.o")}
    assert any("pin_aba" in o.name for o in objects)
    sub = run_bench([MODEL], _opts(work, algorithms=("rnea", "crba")), log=lambda _m: None)
    assert {o: o.stat().st_mtime_ns for o in objects} == objects  # none compiled again
    (robot,) = sub["robots"]
    assert list(robot["functions"]) == ["rnea", "crba"] and not robot["error"]
    assert all(fe["check"]["cpp"]["ok"] for fe in robot["functions"].values())
    link = (work / "build" / "CMakeFiles" / "kb_ex_fancy.dir" / "link.txt").read_text()
    assert "pin_rnea.cpp.o" in link and "pin_crba.cpp.o" in link
    assert "pin_aba.cpp.o" not in link and "pin_jac.cpp.o" not in link
    assert "pin_rnea_derivatives.cpp.o" not in link


def test_cli_unknown_function_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", MODEL, "--functions", "rnea,mass"]) == 2
    err = capsys.readouterr().err
    assert "--functions 'rnea,mass'" in err and "rnea, crba, aba, fk, jac" in err

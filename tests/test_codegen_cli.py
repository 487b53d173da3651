"""`kindsl generate`: files, op-count statistics (and the ur5 target), clear errors with
no output folder left behind; `kindsl eval --backend c|cpp` through the CLI."""

from __future__ import annotations

import io
import json
import sys
from pathlib import Path
from typing import Any

import pytest

from codegen_helpers import EXAMPLES, assert_close, load_model, random_state
from kindsl.algorithms import evaluate as reference
from kindsl.cli import main
from kindsl.codegen.functions import DERIVATIVE_FUNCTIONS, build_functions

UR5 = str(EXAMPLES / "ur5/ur5.kindsl")
HYQ = str(EXAMPLES / "hyq/test_hyq.kindsl")
DATA = Path(__file__).parent / "data"


def _run(capsys: pytest.CaptureFixture[str], args: list[str]) -> tuple[int, str, str]:
    rc = main(args)
    out, err = capsys.readouterr()
    return rc, out, err


def test_stats_json_and_the_ur5_target(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _run(capsys, ["generate", UR5, "--stats", "--format", "json", "--quiet"])
    assert rc == 0
    stats = json.loads(out)
    assert {"inverse_dynamics", "forward_dynamics", "joint_space_inertia", "inertia_factor",
            "inertia_inverse", "gravity_terms", "coriolis_terms",
            "forward_kinematics"} <= set(stats)
    for counts in stats.values():
        assert set(counts) == {"mul", "add", "div", "sincos", "sqrt", "neg", "total"}
        assert counts["total"] == sum(counts[k] for k in ("mul", "add", "div", "sincos", "sqrt"))
    n = 6
    textbook = (93 * n - 69) + (81 * n - 66)  # Featherstone, RBDA table 10.1: 909
    idc = stats["inverse_dynamics"]
    assert idc["total"] < textbook / 2  # under 455, every kind of operation included
    assert idc["mul"] + idc["add"] < textbook / 2


@pytest.mark.parametrize("key", ["hya", "irb4600", "fancy", "tree-fixed"])
def test_inverse_dynamics_beats_the_textbook_count(key: str) -> None:
    robot = load_model(key)
    n = robot.dof
    fn = next(f for f in build_functions(robot, []) if f.name == "inverse_dynamics")
    assert fn.counts["mul"] + fn.counts["add"] < (93 * n - 69) + (81 * n - 66)


def test_stats_text_table(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = _run(capsys, ["generate", HYQ, "--stats", "--quiet"])
    assert rc == 0
    lines = out.splitlines()
    assert lines[0].split()[:2] == ["function", "mul"]
    assert any(line.startswith("inverse_dynamics_free_base ") for line in lines)


def test_generate_writes_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "hyq"
    rc, text, _ = _run(capsys, ["generate", HYQ, "--dtdsl", str(EXAMPLES / "hyq/test_hyq.dtdsl"),
                                "--target", "cpp", "-o", str(out)])
    assert rc == 0 and "wrote 7 files" in text
    hpp = (out / "testhyq_dynamics.hpp").read_text()
    assert "namespace TestHyQ {" in hpp
    assert "void jacobian_fr_trunk_fr_LF_foot(" in hpp
    assert "void transform_fr_LF_foot_fr_trunk(" in hpp  # from the .dtdsl
    assert "transform_fr_trunk_fr_LF_upperleg" in hpp


def test_transform_and_jacobian_options(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Asked-for pairs come on top of the defaults; --only-requested drops the defaults."""
    for only in (False, True):
        out = tmp_path / str(only)
        rc, _, _ = _run(capsys, ["generate", UR5, "--transform", "fr_wrist_3:fr_base",
                                 "--jacobian", "fr_base:fr_wrist_3", "-o", str(out),
                                 *(["--only-requested"] if only else [])])
        assert rc == 0
        h = (out / "ur5_dynamics.h").read_text()
        assert "ur5_transform_fr_wrist_3_fr_base(" in h
        assert "ur5_jacobian_fr_base_fr_wrist_3(" in h
        assert ("ur5_transform_fr_base_fr_forearm(" in h) != only  # a default


def test_no_pairs_writes_scalar_cpp(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """HyQ's legs pair in the C++ code, unless asked not to."""
    for flag, pairs in (([], True), (["--no-pairs"], False)):
        out = tmp_path / ("scalar" if flag else "paired")
        rc, _, _ = _run(capsys, ["generate", HYQ, "--target", "cpp", *flag, "-o", str(out),
                                 "--quiet"])
        assert rc == 0
        impl = (out / "testhyq_dynamics_impl.hpp").read_text()
        assert ("const KPair " in impl) == pairs


@pytest.mark.parametrize("args,message", [
    (["--jacobian", "fr_bse:fr_wrist_3"], "no frame 'fr_bse' (did you mean 'fr_base'?)"),
    (["--transform", "fr_base"], "expected A:B"),
    (["--target", "cpp", "--float"], "--float is for the C target"),
    (["--target", "python", "--no-pairs"], "--no-pairs is for the C and C++ targets"),
    (["--target", "octave", "--no-loops"], "--no-loops is for the C and C++ targets"),
])
def test_bad_options(args: list[str], message: str, tmp_path: Path,
                     capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "never"
    rc, _, err = _run(capsys, ["generate", UR5, *args, "-o", str(out)])
    assert rc == 2
    assert message in err
    assert "Traceback" not in err
    assert not out.exists()


def test_bad_model_is_located(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "never"
    rc, _, err = _run(capsys, ["generate", str(DATA / "many_errors.kindsl"), "-o", str(out)])
    assert rc == 1
    assert "many_errors.kindsl:" in err and ": error: " in err
    assert not out.exists()


def test_bad_dtdsl_is_located(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.dtdsl"
    bad.write_text("Robot ur5\nTransforms {\n  base=fr_base, target=fr_nowhere\n}\n")
    out = tmp_path / "never"
    rc, _, err = _run(capsys, ["generate", UR5, "--dtdsl", str(bad), "-o", str(out)])
    assert rc == 1
    assert f"{bad}:3:" in err and "fr_nowhere" in err
    assert not out.exists()


@pytest.mark.parametrize("backend", ["c", "cpp"])
def test_eval_backend_through_the_cli(backend: str, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str],
                                      tmp_path: Path) -> None:
    monkeypatch.setenv("KINDSL_CACHE", str(tmp_path / "cache"))
    robot = load_model("ur5")
    st: dict[str, Any] = random_state(robot, 4)
    for algo in ("id", "fd", "jsim"):
        monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps(st)))
        rc, out, err = _run(capsys, ["eval", UR5, "--algo", algo, "--backend", backend])
        assert rc == 0, err
        assert_close(json.loads(out), reference(robot, algo, st), f"{backend} {algo}")


def test_output_folder_that_is_a_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    rc, _, err = _run(capsys, ["generate", UR5, "-o", str(blocker / "sub")])
    assert rc == 2 and "cannot write to" in err and "Traceback" not in err


def test_eval_backend_that_cannot_build(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("KINDSL_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("KINDSL_EIGEN_INCLUDE", str(tmp_path / "no-eigen-here"))
    from kindsl.backends import runner

    monkeypatch.setattr(runner, "_LOADED", {})  # nothing compiled in this process either
    monkeypatch.setattr(runner, "_BY_ROBOT", {})
    monkeypatch.setattr(sys, "stdin", io.StringIO(json.dumps({"q": [0.0] * 6})))
    rc, _, err = _run(capsys, ["eval", UR5, "--algo", "jsim", "--backend", "cpp"])
    assert rc == 2
    assert "could not build the generated code" in err and "Traceback" not in err


def test_derivatives_only_with_the_flag(capsys: pytest.CaptureFixture[str],
                                        tmp_path: Path) -> None:
    """`--derivatives` adds the four derivative functions to --stats and to the files of
    every target; without it (the default) there are none."""
    rc, out, _ = _run(capsys, ["generate", UR5, "--stats", "--format", "json", "--quiet",
                               "--only-requested"])
    assert rc == 0 and not set(DERIVATIVE_FUNCTIONS) & set(json.loads(out))
    rc, out, _ = _run(capsys, ["generate", UR5, "--stats", "--format", "json", "--quiet",
                               "--only-requested", "--derivatives"])
    assert rc == 0 and set(DERIVATIVE_FUNCTIONS) <= set(json.loads(out))
    declared = {"c": "ur5_{}(", "cpp": " {}(", "python": "def {}(", "octave": "= ur5_{}("}
    for target, spelling in declared.items():
        out_dir = tmp_path / target
        rc, _, err = _run(capsys, ["generate", UR5, "--target", target, "-o", str(out_dir),
                                   "--quiet", "--only-requested", "--derivatives"])
        assert rc == 0, err
        text = "".join(p.read_text() for p in out_dir.iterdir())
        for fn in DERIVATIVE_FUNCTIONS:
            assert spelling.format(fn) in text, (target, fn)

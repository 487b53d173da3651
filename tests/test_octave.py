"""`kindsl generate --target octave`: every .m function, run by GNU Octave on a batch of
states (one per column, gravity shared), agrees with the reference algorithms to 1e-9
relative on the example models and random trees; the generated check script passes (and
fails on a broken function); bad shapes fail with a message naming the argument."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from codegen_helpers import DERIVATIVE_KEYS, EXAMPLES, assert_close, load_model, requests_for
from generated_reference import random_inputs, reference
from kindsl.backends.common import GenerateOptions, generate_files, write_files
from kindsl.backends.octave import function_name
from kindsl.cli import main
from kindsl.codegen.functions import build_functions
from kindsl.ir.function import Function, Output, full_name
from kindsl.loader import load as kindsl_load
from kindsl.names import sanitize

OCTAVE = shutil.which("octave-cli")
pytestmark = pytest.mark.skipif(
    OCTAVE is None, reason="GNU Octave is not installed (apt-get install octave)")

KEYS = ["ur5", "hyq", "fancy", "hya", "tree-fixed", "tree-floating"]
COUNT = 3


def octave(cwd: Path, script: str) -> subprocess.CompletedProcess[str]:
    assert OCTAVE is not None
    return subprocess.run([OCTAVE, "-q", "--no-gui", "--norc", "--eval", script], cwd=cwd,
                          capture_output=True, text=True, timeout=300, check=False)


def matrix(x: np.ndarray) -> str:
    """An Octave literal: one state per column (x is N x size, or size for one column)."""
    cols = x.reshape(1, -1) if x.ndim == 1 else x
    return "[" + "; ".join(" ".join(repr(float(v)) for v in row) for row in cols.T) + "]"


def from_octave(flat: np.ndarray, o: Output, nframes: int) -> np.ndarray:
    """Octave's column-major output, one state per leading index, as the reference's shape."""
    if o.name == "poses":
        return np.moveaxis(flat.reshape((4, 4, nframes, COUNT), order="F"), (2, 3), (1, 0))
    if o.cols == 1:
        return flat.reshape((o.rows, COUNT), order="F").T
    return np.moveaxis(flat.reshape((o.rows, o.cols, COUNT), order="F"), 2, 0)


@pytest.fixture(scope="module", params=KEYS)
def generated(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
              ) -> dict[str, Any]:
    key = request.param
    robot = load_model(key)
    reqs = requests_for(key, robot)
    # the derivative functions (opt-in) for DERIVATIVE_KEYS: checked with the rest
    fns = build_functions(robot, reqs, derivatives=key in DERIVATIVE_KEYS)
    out = tmp_path_factory.mktemp(f"octave-{key}")
    write_files(generate_files(robot, "octave", GenerateOptions(requests=tuple(reqs)),
                               functions=fns), out)
    return {"key": key, "robot": robot, "functions": fns, "dir": out,
            "frames": {rq.name: (rq.a, rq.b) for rq in reqs},
            "prefix": sanitize(robot.name.lower())}


def test_every_function_matches_reference(generated: dict[str, Any]) -> None:
    robot, out, prefix = generated["robot"], generated["dir"], generated["prefix"]
    rng = np.random.default_rng(11)
    fns: list[Function] = generated["functions"]
    nframes = len(robot.frame_names())
    lines, inputs = [], []
    for k, fn in enumerate(fns):
        x = random_inputs(robot, [full_name(a.name) for a in fn.inputs], rng, (COUNT,))
        if "gravity" in x:
            x["gravity"] = x["gravity"][0]  # one column shared by the batch
        inputs.append(x)
        args = []
        for a in fn.inputs:
            if a.kind == "params":
                fields = ", ".join(f"'{sanitize(p.name)}', {matrix(x['params'][:, j:j + 1])}"
                                   for j, p in enumerate(robot.params))
                lines.append(f"p = struct({fields});")
                args.append("p")
            else:
                lines.append(f"{a.name} = {matrix(x[full_name(a.name)])};")
                args.append(a.name)
        outs = [f"o{j}" for j in range(len(fn.outputs))]
        lines.append(f"[{', '.join(outs)}] = {function_name(prefix, fn.ident)}"
                     f"({', '.join(args)});")
        for j in range(len(fn.outputs)):
            lines.append(f"fid = fopen('out_{k}_{j}.txt', 'w'); fprintf(fid, '%.17g\\n', "
                         f"o{j}(:)); fclose(fid);")
    (out / "driver.m").write_text("\n".join(lines) + "\n")
    proc = octave(out, "driver")
    assert proc.returncode == 0, proc.stderr[-3000:]
    for k, fn in enumerate(fns):
        x = inputs[k]
        got = [from_octave(np.loadtxt(out / f"out_{k}_{j}.txt", ndmin=1), o, nframes)
               for j, o in enumerate(fn.outputs)]
        for i in range(COUNT):
            xi = {n: (v if n == "gravity" else v[i]) for n, v in x.items()}
            want = reference(robot, fn.name, xi, generated["frames"])
            for j, (a, b) in enumerate(zip(got, want, strict=True)):
                assert_close(a[i], b, f"{fn.name}[{j}] state {i}")


def test_check_script_passes(generated: dict[str, Any]) -> None:
    proc = octave(generated["dir"], f"{generated['prefix']}_check")
    assert proc.returncode == 0, proc.stdout + proc.stderr[-3000:]
    assert " 0 failures" in proc.stdout


@pytest.mark.parametrize("generated", ["ur5", "hyq"], indirect=True)  # fixed and floating
def test_check_script_fails_on_a_broken_function(generated: dict[str, Any],
                                                 tmp_path: Path) -> None:
    broken = tmp_path / "broken"
    shutil.copytree(generated["dir"], broken)
    path = broken / f"{generated['prefix']}_inverse_dynamics_free_base.m"
    if not path.exists():
        path = broken / f"{generated['prefix']}_inverse_dynamics.m"
    text = path.read_text()
    k = text.index("  tau(2, :) = ")
    path.write_text(text[:k] + "  tau(2, :) = 1e-3 + " + text[k + len("  tau(2, :) = "):])
    proc = octave(broken, f"{generated['prefix']}_check")
    assert proc.returncode != 0
    assert "FAIL FD(ID(qdd)) = qdd" in proc.stdout


def test_bad_arguments(generated: dict[str, Any]) -> None:
    robot, prefix = generated["robot"], generated["prefix"]
    n = robot.dof
    fn = f"{prefix}_joint_space_inertia"
    script = (f"try, {fn}(zeros({n + 1}, 1)); catch err, disp(err.message); end\n"
              f"try, {fn}({{1}}); catch err, disp(err.message); end\n"
              f"try, {prefix}_coriolis_terms(zeros({n}, 2), zeros({n}, 3)"
              f"{', zeros(6, 1)' if robot.floating else ''}); "
              "catch err, disp(err.message); end\n")
    if robot.params:
        name = sanitize(robot.params[0].name)
        script += (f"info = {prefix}_model(); p = info.params; p.{name} = [1; 2];\n"
                   f"try, {fn}(zeros({n}, 1), p); catch err, disp(err.message); end\n")
    proc = octave(generated["dir"], script)
    lines = proc.stdout.splitlines()
    if robot.params:
        assert lines[3] == f"{fn}: parameter p.{name} must be a number or a 1 x N row"
    assert lines[0] == (f"{fn}: argument q must be a real {n} x 1 or {n} x N matrix, "
                        f"got size [{n + 1} 1]")
    assert lines[1].startswith(f"{fn}: argument q must be a real")
    assert lines[2] == (f"{prefix}_coriolis_terms: argument q has 2 columns, expected 1 or 3 "
                        "(as the widest argument)")


def test_generate_target_octave(tmp_path: Path) -> None:
    model = EXAMPLES / "fancy" / "fancy.kindsl"
    for out in ("a", "b"):
        assert main(["generate", str(model), "--target", "octave", "-o", str(tmp_path / out),
                     "--quiet"]) == 0
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert "fancy_check.m" in names and "fancy_model.m" in names
    assert "fancy_inverse_dynamics.m" in names and "fancy_forward_dynamics.m" in names
    for name in names:  # deterministic
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    proc = octave(tmp_path / "a", "info = fancy_model(); disp(info.nq); "
                                  "disp(fieldnames(info.params)'); help fancy_inverse_dynamics")
    assert proc.returncode == 0, proc.stderr
    assert "Inverse dynamics" in proc.stdout and "Cost per state" in proc.stdout


def test_model_info_holds_the_joint_limits(tmp_path: Path) -> None:
    from test_joint_limits import EXPECTED, LIMITS_URDF

    write_files(generate_files(kindsl_load(LIMITS_URDF), "octave", GenerateOptions(requests=())),
                tmp_path)
    script = ("info = limits_model(); l = info.limits;\n"
              + "".join(f"printf('%d %.17g\\n', [double(l.has_{k})'; l.{k}']);\n"
                        for k in EXPECTED))
    proc = octave(tmp_path, script)
    assert proc.returncode == 0, proc.stderr
    rows = [line.split() for line in proc.stdout.splitlines()]
    n = len(EXPECTED["q_lower"])
    for k, (name, want) in enumerate(EXPECTED.items()):
        absent = "-Inf" if name == "q_lower" else "Inf"
        assert [r[1] if r[0] == "0" else float(r[1]) for r in rows[k * n:(k + 1) * n]] == \
            [absent if w is None else w for w in want], name

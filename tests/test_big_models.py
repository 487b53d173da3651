"""Big models: passes over a thousand links are iterative, not recursive; above the
documented sizes, code generation leaves out its cubic and quadratic parts, saying so."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from codegen_helpers import STRICT
from kindsl.backends.common import generate_files, write_files
from kindsl.cli import main
from kindsl.codegen import functions
from kindsl.codegen.frames import choose_frames
from kindsl.codegen.functions import DERIVATIVE_FUNCTIONS
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.io.urdf import load_urdf
from kindsl.io.urdf_export import to_urdf
from kindsl.loader import LoadOptions, load
from kindsl.model import Mimic, Robot
from kindsl.model.random_tree import random_tree


def test_a_chain_deeper_than_the_recursion_limit_exports_to_urdf(tmp_path: Path) -> None:
    chain = random_tree(1200, seed=1, branching=0.0, user_frames=2)
    text, _ = to_urdf(chain)  # was a RecursionError: one call per link
    path = tmp_path / "chain.urdf"
    path.write_text(text)
    robot, diags = load_urdf(path, LoadOptions())
    assert robot is not None, diags
    assert [j.name for j in robot.joints] == [j.name for j in chain.joints]


UR5 = Path(__file__).resolve().parents[1] / "examples/ur5/ur5.kindsl"


@pytest.fixture
def small_limits(monkeypatch: pytest.MonkeyPatch) -> None:
    """The size limits of big models lowered below the ur5's 6 joints."""
    monkeypatch.setattr(functions, "DENSE_MAX_COORDS", 5)
    monkeypatch.setattr(functions, "DEFAULT_REQUESTS_UP_TO", 5)


def test_above_the_limits_the_cubic_functions_and_per_link_requests_are_left_out(
        small_limits: None, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["generate", str(UR5), "--stats", "--format", "json", "--quiet",
                 "--derivatives"]) == 0
    out, err = capsys.readouterr()
    names = set(json.loads(out))
    assert not names & {"inertia_factor", "inertia_inverse", *DERIVATIVE_FUNCTIONS}
    assert {"joint_space_inertia", "forward_dynamics", "forward_kinematics"} <= names
    # the default transforms and Jacobians: the one leaf's
    assert sorted(n for n in names if n.startswith(("transform_", "jacobian_"))) == [
        "jacobian_fr_base_fr_wrist_3", "transform_fr_base_fr_wrist_3"]
    assert "note: robot ur5 has 6 joints: above 5 coordinates inertia_factor and " \
           "inertia_inverse are not generated" in err
    assert "nor inverse_dynamics_derivatives and forward_dynamics_derivatives (O(n^2) " \
           "outputs)" in err
    assert "above 5 joints the default transforms and Jacobians are the leaf links' and " \
           "leaf frames' only" in err


def test_code_without_the_cubic_functions_compiles_strictly_and_self_tests(
        small_limits: None, tmp_path: Path) -> None:
    write_files(generate_files(load(UR5), "c"), tmp_path)
    subprocess.run(["gcc", "-std=c99", "-O0", *STRICT, "ur5_dynamics.c", "selftest.c", "-lm",
                    "-o", "selftest"], cwd=tmp_path, check=True, capture_output=True)
    proc = subprocess.run(["./selftest"], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0 and " 0 failures" in proc.stdout, proc.stdout


def test_a_coupled_model_above_the_limit_is_refused_with_a_message(
        small_limits: None, capsys: pytest.CaptureFixture[str]) -> None:
    robot = load(UR5)
    coupled = Robot.build(robot.name, robot.base, list(robot.links[1:]),
                          [robot.joints[0], replace(robot.joints[1], mimic=Mimic(
                              robot.joints[0].name, 2.0)), *robot.joints[2:]])
    with pytest.raises(ValueError, match="has mimic joints and more than 5 coordinates"):
        functions.build_functions(coupled)


def test_the_shift_search_is_off_above_its_size() -> None:
    robot = random_tree(8, seed=3, branching=0.0, user_frames=0)
    searched = choose_frames(robot, lambda fr: 0)
    off = choose_frames(robot, lambda fr: 0, shift_search_up_to=7)
    assert any(searched.shift) and not any(off.shift)


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_generate_shows_its_progress_on_a_terminal_only(monkeypatch: pytest.MonkeyPatch,
                                                        capsys: pytest.CaptureFixture[str]
                                                        ) -> None:
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(["generate", str(UR5), "--stats", "--transform", "fr_base:fr_wrist_3"]) == 0
    shown = term.getvalue()
    assert "\r\033[K[1] inverse_dynamics" in shown
    assert "transform_fr_base_fr_wrist_3" in shown and shown.endswith("\r\033[K")
    monkeypatch.undo()
    capsys.readouterr()
    assert main(["generate", str(UR5), "--stats", "--transform", "fr_base:fr_wrist_3"]) == 0
    assert "inverse_dynamics" not in capsys.readouterr().err  # not a terminal: no display


# Run under a recursion limit below the chain's length: a pass that recurses once per link
# (or per level of a graph as deep as the chain) fails with a RecursionError.
_LOW_LIMIT = """
import importlib, json, pkgutil, sys
from dataclasses import replace
import kindsl
from kindsl.cli import main
from kindsl.model.mirror import link_pairs
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree
from kindsl.pinocchio_bridge import to_pinocchio
steps, n, limit = json.loads(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
chain = random_tree(n, seed=1, branching=0.0, user_frames=0)
twin = {lk.name: "twin" + lk.name[4:] for lk in chain.links[1:]}  # link7 -> twin7
links = [replace(lk, name=twin[lk.name], id=lk.id + n, parent_joint="t" + lk.parent_joint)
         for lk in chain.links[1:]]
joints = [replace(j, name="t" + j.name, parent=twin.get(j.parent, j.parent),
                  child=twin[j.child]) for j in chain.joints]
twins = Robot.build("twins", chain.base, [*chain.links[1:], *links], [*chain.joints, *joints])
# imports nest deeply: all of kindsl's first (the commands import theirs when they run)
for m in pkgutil.walk_packages(kindsl.__path__, "kindsl."):
    if not m.name.startswith("kindsl.bench"):
        importlib.import_module(m.name)
sys.setrecursionlimit(limit)
for argv, stdin in steps:
    sys.stdin = open(stdin) if stdin else sys.stdin
    print("@exit", main(argv), flush=True)
pairs = link_pairs(twins)  # the two chains, link by link
print("pairs", sum(pairs.get(f"link{k}") == f"twin{k}" for k in range(1, n + 1)))
print("pinocchio joints", to_pinocchio(twins).model.njoints)
"""


def test_passes_over_a_chain_deeper_than_the_recursion_limit_are_loops(tmp_path: Path) -> None:
    n, limit = 150, 100
    chain = random_tree(n, seed=1, branching=0.0, user_frames=0)
    model, urdf = tmp_path / "chain.kindsl", tmp_path / "chain.urdf"
    model.write_text(to_kindsl(chain))
    urdf.write_text(to_urdf(chain)[0])
    state = tmp_path / "state.json"
    state.write_text(json.dumps({"q": [0.1] * n, "qd": [0.2] * n, "qdd": [0.3] * n,
                                 "frames": ["fr_base", f"fr_link{n}"]}))
    far = f"fr_base:fr_link{n}"
    steps = [(["check", str(model)], None), (["info", str(model)], None),
             (["format", str(model)], None),
             (["convert", str(model), "-o", str(tmp_path / "out.urdf")], None),
             (["convert", str(urdf), "-o", str(tmp_path / "out.kindsl")], None),
             *[(["eval", str(model), "--algo", algo], str(state))
               for algo in ("fk", "id", "transform", "jacobian")],
             (["generate", str(model), "--stats", "--quiet", "--transform", far,
               "--jacobian", far], None)]
    proc = subprocess.run([sys.executable, "-c", _LOW_LIMIT, json.dumps(steps), str(n),
                           str(limit)], capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr[-3000:]
    exits = [line for line in proc.stdout.splitlines() if line.startswith("@exit")]
    assert exits == ["@exit 0"] * len(steps), proc.stdout[-3000:]
    assert f"pairs {n}\n" in proc.stdout and f"pinocchio joints {2 * n + 1}\n" in proc.stdout

"""Model names at the API, identifiers in generated code: a URDF's names survive
(`joint_0.0` stays `joint_0.0` in eval, Python and info), names that collide once made
identifiers (`a_b` and `a__b`, `lïnk` and `lünk`, keywords) get unique ones in every
target, and a URDF whose joint and link share a name converts to a valid .kindsl."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

import kindsl
from codegen_helpers import STRICT, assert_close
from kindsl.algorithms import evaluate
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.backends.runner import evaluate as backend_evaluate
from kindsl.cli import main
from kindsl.codegen.functions import build_functions, default_requests
from kindsl.names import sanitize, unique_identifiers

INERTIAL = ('<inertial><mass value="1"/><origin xyz="0.1 0.05 0.02"/><inertia ixx="0.1" '
            'iyy="0.2" izz="0.15" ixy="0" ixz="0" iyz="0"/></inertial>')


def urdf(links: list[str], joints: list[tuple[str, str, str, str]]) -> str:
    """A URDF: links (the first one the root) and (joint, parent, child, axis) joints."""
    out = ['<robot name="names">', f'  <link name="{links[0]}"/>']
    out += [f'  <link name="{lk}">{INERTIAL}</link>' for lk in links[1:]]
    for k, (j, parent, child, axis) in enumerate(joints):
        out.append(f'  <joint name="{j}" type="continuous"><parent link="{parent}"/>'
                   f'<child link="{child}"/><origin xyz="0 {0.1 * k} 0.3" rpy="0.1 0 0"/>'
                   f'<axis xyz="{axis}"/></joint>')
    return "\n".join([*out, "</robot>", ""])


COLLIDING = urdf(["base", "a_b", "a__b", "lïnk", "lünk", "2nd"],
                 [("j.0", "base", "a_b", "0 0 1"), ("j_0", "base", "a__b", "0 1 0"),
                  ("int", "a_b", "lïnk", "1 0 0"), ("end", "a__b", "lünk", "0 0 1"),
                  ("lambda", "lïnk", "2nd", "0 1 0")])
SHARED = urdf(["base", "a", "b"], [("a", "base", "a", "0 1 0"),
                                   ("joint_0.0", "a", "b", "1 0 0")])


@pytest.fixture
def colliding(tmp_path: Path) -> Path:
    (tmp_path / "colliding.urdf").write_text(COLLIDING, encoding="utf-8")
    return tmp_path / "colliding.urdf"


@pytest.fixture
def shared(tmp_path: Path) -> Path:
    (tmp_path / "shared.urdf").write_text(SHARED)
    return tmp_path / "shared.urdf"


def _q(n: int) -> list[float]:
    return np.random.default_rng(3).uniform(-1.5, 1.5, n).tolist()


def test_unique_identifiers_keep_lone_names_and_number_the_rest() -> None:
    names = ["a__b", "x", "a_b", "a.b", "x_2", "int", "X"]
    assert unique_identifiers(names) == ["a_b", "x", "a_b_2", "a_b_3", "x_2", "int_", "X_3"]
    assert unique_identifiers(["lïnk", "lünk"]) == ["l_nk", "l_nk_2"]
    assert unique_identifiers(["p", "q"], reserved=["p"]) == ["p_2", "q"]
    assert sanitize("end") == "end_" and sanitize("lambda") == "lambda_"


def test_colliding_names_get_unique_identifiers(colliding: Path) -> None:
    robot = kindsl.load(colliding)
    fns = build_functions(robot)
    idents = [fn.ident for fn in fns]
    assert len(set(map(str.lower, idents))) == len(idents)
    files = generate_files(robot, "octave", GenerateOptions(), functions=fns)
    assert len(files) == len(fns) + 2  # one .m per function, the model and the check
    header = generate_files(robot, "c", GenerateOptions(), functions=fns)["names_dynamics.h"]
    assert "#define NAMES_FRAME_fr_a_b 1\n" in header and "NAMES_FRAME_fr_a_b_2 " in header
    assert "frame fr_a__b -> fr_a_b_2" in header  # the map, in the header


@pytest.mark.parametrize("backend", ["c", "cpp"])
def test_colliding_names_compile_and_give_their_own_values(colliding: Path,
                                                           backend: str) -> None:
    robot = kindsl.load(colliding)
    q = _q(robot.dof)
    for rq in default_requests(robot):
        state = {"q": q, "frames": [rq.a, rq.b]}
        got = backend_evaluate(robot, rq.kind, state, backend=backend, flags=STRICT)
        want = evaluate(robot, rq.kind, state)
        assert_close(got, want, f"{backend} {rq.name}")


@pytest.mark.parametrize("backend", ["c", "python"])
def test_colliding_names_in_python(colliding: Path, backend: str, tmp_path: Path) -> None:
    robot = kindsl.load(colliding)
    mod = kindsl.compile(robot, backend=backend, cache=tmp_path / "cache", opt="-O0")
    q = np.array(_q(robot.dof))
    assert mod.JOINTS == ("j.0", "int", "lambda", "j_0", "end")  # the model's names
    for rq in default_requests(robot):
        want = evaluate(robot, rq.kind, {"q": q.tolist(), "frames": [rq.a, rq.b]})
        got = getattr(mod, rq.kind)(rq.a, rq.b, q)
        assert_close(got, want["X" if rq.kind == "transform" else "J"], rq.name)


def test_urdf_names_survive_eval_and_info(shared: Path, monkeypatch: pytest.MonkeyPatch,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    for backend in ("reference", "c"):
        state = {"q": [0.3, -0.2], "frames": ["fr_base", "fr_joint_0.0"]}
        monkeypatch.setattr("sys.stdin", io.StringIO(json.dumps(state)))
        assert main(["eval", str(shared), "--algo", "transform", "--backend", backend]) == 0
        assert json.loads(capsys.readouterr().out)["joints"] == ["a", "joint_0.0"]
    assert main(["info", str(shared)]) == 0
    assert "joint_0.0 (revolute) -> b" in capsys.readouterr().out


def test_joint_named_like_a_link_converts_to_valid_kindsl(shared: Path) -> None:
    out = shared.with_suffix(".kindsl")
    assert main(["convert", str(shared), "-o", str(out)]) == 0
    text = out.read_text()
    assert "//   joint 'a' -> a_2" in text and "//   joint 'joint_0.0' -> joint_0_0" in text
    robot, again = kindsl.load(shared), kindsl.load(out)  # check accepts it
    assert [j.name for j in again.joints] == ["a_2", "joint_0_0"]
    state = {"q": [0.3, -0.2], "qd": [0.5, 1.0], "qdd": [-1.0, 0.4]}
    for algo in ("id", "jsim"):
        assert_close(evaluate(again, algo, state)[("tau" if algo == "id" else "M")],
                     evaluate(robot, algo, state)[("tau" if algo == "id" else "M")], algo)
    # the link keeps fr_a; the URDF joint's frame has no name of its own
    assert robot.frame("fr_a").kind == "link" and robot.frame_names().count("fr_a") == 1


def test_names_generated_code_cannot_quote_are_refused(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture[str]
                                                       ) -> None:
    (tmp_path / "q.urdf").write_text(urdf(["base", "it's"], [("j", "base", "it's", "0 0 1")]))
    assert main(["check", str(tmp_path / "q.urdf")]) == 1
    err = capsys.readouterr().err
    assert "q.urdf:3:3: error: link name \"it's\"" in err and "Traceback" not in err

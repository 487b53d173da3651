"""Seeded fuzz over names: URDFs whose link and joint names come from a hostile alphabet
(dots, dashes, slashes, spaces, unicode, keywords, leading digits, quotes, near-collisions)
go through check, the KinDSL round trip and every target's generator: each gives exit 0
or a located error, never a traceback, and generated identifiers are unique."""

from __future__ import annotations

import random
import re
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest

import kindsl
from codegen_helpers import STRICT, assert_close
from kindsl.algorithms import evaluate
from kindsl.backends.common import GenerateOptions, RobotContext, generate_files
from kindsl.backends.config import BACKENDS
from kindsl.backends.runner import evaluate as backend_evaluate
from kindsl.cli import main
from kindsl.codegen.functions import build_functions

ACCEPTED = ["a", "b", "_", "__", ".", "-", "/", " ", "ï", "ü", "0", "1", "2nd", "int", "end",
            "lambda", "class", "transform", "main", "fr_", "urdf_", "A", "x", "*"]
REFUSED = ["'", "\\", "*/", "/*", "\n", '"']  # generated code could not quote them
LOCATED = re.compile(r"\.urdf:\d+:\d+: error: ")
INERTIAL = ('<inertial><mass value="1"/><origin xyz="0.1 0.05 0.02"/><inertia ixx="0.1" '
            'iyy="0.2" izz="0.15" ixy="0" ixz="0" iyz="0"/></inertial>')
COMPILE_SEEDS = (9, 13)  # C compiled (strictly) for these only: a second each


def hostile_name(rng: random.Random, pieces: list[str]) -> str:
    return "".join(rng.choice(pieces) for _ in range(rng.randint(1, 4)))


def random_urdf(seed: int) -> str:
    rng = random.Random(seed)
    pieces = ACCEPTED + REFUSED if seed % 4 == 0 else ACCEPTED  # most reach the generators
    n = rng.randint(2, 5)
    links = [hostile_name(rng, pieces) for _ in range(n + 1)]
    out = ["<robot name=" + quoteattr(hostile_name(rng, ACCEPTED)) + ">",
           f"  <link name={quoteattr(links[0])}/>"]
    out += [f"  <link name={quoteattr(lk)}>{INERTIAL}</link>" for lk in links[1:]]
    for k in range(1, n + 1):
        joint = rng.choice([hostile_name(rng, pieces), links[k]])  # or the link's name
        axis = rng.choice(["0 0 1", "0 1 0", "1 0 0"])
        out.append(f"  <joint name={quoteattr(joint)} type=\"continuous\">"
                   f"<parent link={quoteattr(links[rng.randrange(k)])}/>"
                   f"<child link={quoteattr(links[k])}/><origin xyz=\"0 0.1 0.3\" "
                   f"rpy=\"0.1 0 0\"/><axis xyz=\"{axis}\"/></joint>")
    return "\n".join([*out, "</robot>", ""])


def _ok_or_located(rc: int, err: str) -> None:
    assert "Traceback" not in err
    assert rc == 0 or (rc == 1 and LOCATED.search(err)), err


def _unique_identifiers(robot: kindsl.Robot) -> None:
    fns = build_functions(robot)
    ctx = RobotContext(robot, GenerateOptions(), fns)
    for idents in ([fn.ident for fn in fns], [i for _, i in ctx.joint_identifiers()],
                   [i for _, i in ctx.frame_identifiers()]):
        assert len({i.lower() for i in idents}) == len(idents), idents
        assert all(re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", i) for i in idents), idents
    for target in BACKENDS:
        files = generate_files(robot, target, GenerateOptions(), functions=fns)
        if target == "octave":
            assert len(files) == len(fns) + 2
        if target == "python":  # the module is valid Python
            compile(next(iter(files.values())), "module.py", "exec")


@pytest.mark.parametrize("seed", range(24))
def test_hostile_names(seed: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "n.urdf"
    path.write_text(random_urdf(seed), encoding="utf-8")
    rc = main(["check", str(path)])
    _ok_or_located(rc, capsys.readouterr().err)
    if rc != 0:
        return
    out = tmp_path / "n.kindsl"
    assert main(["convert", str(path), "-o", str(out)]) == 0
    assert main(["check", str(out)]) == 0, capsys.readouterr().err
    robot, again = kindsl.load(path), kindsl.load(out)
    rng = np.random.default_rng(seed)
    state = {k: rng.uniform(-1, 1, robot.dof).tolist() for k in ("q", "qd", "qdd")}
    for algo, key in (("id", "tau"), ("jsim", "M")):
        assert_close(evaluate(again, algo, state)[key], evaluate(robot, algo, state)[key], algo)
    _unique_identifiers(robot)
    if seed in COMPILE_SEEDS:
        got = backend_evaluate(robot, "fk", state, backend="c", flags=STRICT)
        assert_close(got, evaluate(robot, "fk", state), "fk")

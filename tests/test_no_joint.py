"""A model without joints (a base alone, fixed or floating; a URDF whose joints are all
fixed) is refused with one located error everywhere: check, eval, generate, kindsl.load
and kindsl.compile. Before, `eval --algo jsim` crashed on a reshape of size 0 and the
generated C had zero-size arrays."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

import kindsl
from kindsl.cli import main
from kindsl.diagnostics import KindslError
from kindsl.model import Inertia, Link, Robot
from urdf_helpers import UNIT_INERTIAL as BODY

INERTIA = "mass = 1.0 CoM = (0.0, 0.0, 0.0) Ix = 1 Iy = 1 Iz = 1 Ixy = 0 Ixz = 0 Iyz = 0"
MODELS = {
    "fixed.kindsl": f"Robot z {{\nRobotBase base {{\n inertia_properties {{ {INERTIA} }}\n"
                    " children { }\n}\n}\n",
    "floating.kindsl": f"Robot z {{\nRobotBase base floating {{\n inertia_properties "
                       f"{{ {INERTIA} }}\n children {{ }}\n}}\n}}\n",
    "one_link.urdf": f'<robot name="z">\n<link name="base">{BODY}</link>\n</robot>\n',
    "all_fixed.urdf": f'<robot name="z">\n<link name="base">{BODY}</link>\n'
                      f'<link name="tool">{BODY}</link>\n<joint name="j" type="fixed">'
                      '<parent link="base"/><child link="tool"/></joint>\n</robot>\n',
    "floating_only.urdf": f'<robot name="z">\n<link name="world"/>\n<link name="body">{BODY}'
                          '</link>\n<joint name="j" type="floating"><parent link="world"/>'
                          '<child link="body"/></joint>\n</robot>\n',
}
# where the error points: the base's name (KinDSL) or its <link> (URDF)
WHERE = {"fixed.kindsl": (2, 11), "floating.kindsl": (2, 11), "one_link.urdf": (2, 1),
         "all_fixed.urdf": (2, 1), "floating_only.urdf": (3, 1)}


@pytest.fixture(params=sorted(MODELS))
def model(request: pytest.FixtureRequest, tmp_path: Path) -> Path:
    path = tmp_path / request.param
    path.write_text(MODELS[request.param])
    return path


def test_check_refuses_it_located(model: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(model)]) == 1
    err = capsys.readouterr().err
    line, col = WHERE[model.name]
    assert f"{model}:{line}:{col}: error: the robot has no joint" in err, err
    assert err.count("error:") == 1 and "Traceback" not in err
    if "floating" in model.name:
        assert "a floating base alone is one rigid body" in err
    if model.name == "all_fixed.urdf":
        assert "fixed joints merge its links into one body" in err


@pytest.mark.parametrize("name", ["one_link.urdf", "all_fixed.urdf"])
def test_floating_base_option_too(name: str, tmp_path: Path,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / name).write_text(MODELS[name])
    assert main(["check", "--floating-base", str(tmp_path / name)]) == 1
    assert "a floating base alone is one rigid body" in capsys.readouterr().err


@pytest.mark.parametrize("algo", ["jsim", "fd", "id", "fk"])
def test_eval_refuses_it(model: Path, algo: str, monkeypatch: pytest.MonkeyPatch,
                         capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr("sys.stdin", io.StringIO('{"q": [], "qd": [], "qdd": [], "tau": []}'))
    assert main(["eval", str(model), "--algo", algo]) == 1
    out, err = capsys.readouterr()
    assert out == "" and "the robot has no joint" in err and "Traceback" not in err


@pytest.mark.parametrize("target", ["c", "python"])
def test_generate_writes_nothing(model: Path, target: str, tmp_path: Path,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "gen"
    assert main(["generate", str(model), "--target", target, "-o", str(out)]) == 1
    assert "the robot has no joint" in capsys.readouterr().err and not out.exists()


def test_load_and_compile_raise(model: Path) -> None:
    for call in (kindsl.load, kindsl.compile):
        with pytest.raises(KindslError, match="the robot has no joint") as e:
            call(model)
        [d] = e.value.diagnostics
        assert (d.code, d.loc.line, d.loc.col) == ("no-joint", *WHERE[model.name])


def test_robot_build_refuses_it() -> None:
    with pytest.raises(ValueError, match="no joint"):
        Robot.build("z", Link("base", 0, Inertia()), [], [])

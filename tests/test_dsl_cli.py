"""The commands check, info and format, run through kindsl.cli.main."""

from __future__ import annotations

import io
import json
import shutil
from pathlib import Path

import pytest

from kindsl.cli import main
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.source import SourceText

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
ALL = sorted(p for p in EXAMPLES.glob("*/*") if p.suffix in (".kindsl", ".dtdsl"))


@pytest.mark.parametrize("path", ALL, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_check_every_example(path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["check", str(path)])
    out, err = capsys.readouterr()
    if path.name == "testirb4600.kindsl":
        assert rc == 1 and "link6" in err and "Traceback" not in err
    else:
        assert rc == 0, err
        assert f"{path}: ok" in out


def test_check_text_output(capsys: pytest.CaptureFixture[str]) -> None:
    path = EXAMPLES / "irb4600/testirb4600.kindsl"
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err.splitlines()
    # at link6's inertia_params block (tab-indented), not at `link link6 {`
    assert err[0].startswith(f"{path}:124:2: error: the moments of inertia of 'link6'")
    assert err[1] == "   inertia_params {" and err[2] == "   ^"
    assert err[3].startswith("  note: they look like moments about the CoM")


def test_check_json(capsys: pytest.CaptureFixture[str]) -> None:
    paths = [str(EXAMPLES / "irb4600/testirb4600.kindsl"), str(EXAMPLES / "hya/ct_HyA.dtdsl")]
    assert main(["check", "--format", "json", *paths]) == 1
    items = json.loads(capsys.readouterr().out)
    assert {"file", "line", "column", "severity", "code", "message"} <= set(items[0])
    assert [(i["code"], i["severity"], i["line"], i["column"]) for i in items[:2]] == [
        ("inertia-not-psd", "error", 124, 2), ("unknown-frame-listed", "warning", 4, 101)]


def test_allow_nonphysical_and_strict(capsys: pytest.CaptureFixture[str]) -> None:
    irb = str(EXAMPLES / "irb4600/testirb4600.kindsl")
    assert main(["check", "--allow-nonphysical", irb]) == 0
    assert "warning:" in capsys.readouterr().err
    hya = str(EXAMPLES / "hya/ct_HyA.kindsl")
    assert main(["check", hya]) == 0
    assert main(["check", "--strict", hya]) == 1
    assert "error: the principal moments of 'Wrist_FE'" in capsys.readouterr().err


def test_check_dtdsl_with_model_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                       ) -> None:
    dt = tmp_path / "t.dtdsl"
    shutil.copy(EXAMPLES / "hyq/test_hyq.dtdsl", dt)
    assert main(["check", str(dt)]) == 1  # nothing beside it
    assert "no .kindsl of robot 'TestHyQ'" in capsys.readouterr().err
    assert main(["check", "--model", str(EXAMPLES / "hyq/test_hyq.kindsl"), str(dt)]) == 0
    assert main(["check", "--model", str(EXAMPLES / "ur5/ur5.kindsl"), str(dt)]) == 1
    err = capsys.readouterr().err
    assert f"{dt}:1:7: error: this file is for robot 'TestHyQ'" in err


def test_dtdsl_unknown_frame_in_a_transform(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    shutil.copy(EXAMPLES / "ur5/ur5.kindsl", tmp_path / "ur5.kindsl")
    dt = tmp_path / "ur5.dtdsl"
    dt.write_text("Robot ur5\nFrames { fr_base, fr_wrist_3 }\nTransforms {\n"
                  "  base=fr_base, target=fr_wrist_3\n  fr_base -> fr_wrist3\n"
                  "  fr_wrist_3 <- fr_forearm\n  left=fr_bse, right=fr_wrist_3\n}\n")
    assert main(["check", str(dt)]) == 1
    err = capsys.readouterr().err
    assert f"{dt}:5:14: error: robot 'ur5' has no frame 'fr_wrist3'" in err
    assert "did you mean 'fr_wrist_3'?" in err
    assert f"{dt}:7:8: error: robot 'ur5' has no frame 'fr_bse'" in err


def test_usage_and_missing_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["check"])
    assert e.value.code == 2
    assert main(["check", str(tmp_path / "nope.kindsl")]) == 1
    assert main(["info", str(tmp_path / "nope.kindsl")]) == 1
    assert "no such file" in capsys.readouterr().err
    junk = tmp_path / "junk.kindsl"
    junk.write_bytes(b"\x00\xff garbage")
    assert main(["format", str(junk)]) == 1
    assert "Traceback" not in capsys.readouterr().err


def test_a_directory_is_named_as_such(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    """Every command that reads a model or a .dtdsl says a directory is one, and what
    file it expected, not "no such file"."""
    d = tmp_path / "models.kindsl"
    d.mkdir()
    ur5 = str(EXAMPLES / "ur5" / "ur5.kindsl")
    out = str(tmp_path / "out")
    monkeypatch.setattr("sys.stdin", io.StringIO('{"q": [0, 0, 0, 0, 0, 0]}'))
    model = "is a directory, not a file: expected a model file (.kindsl or .urdf)"
    dtdsl = "is a directory, not a file: expected a .dtdsl file"
    for argv, said in [(["check", str(d)], model), (["info", str(d)], model),
                       (["format", str(d)], model), (["generate", str(d), "-o", out], model),
                       (["convert", str(d), "-o", out + ".urdf"], model),
                       (["eval", str(d), "--algo", "fk"], model), (["bench", str(d)], model),
                       (["check", str(EXAMPLES / "hyq" / "test_hyq.dtdsl"), "--model", str(d)],
                        model),
                       (["check", str(tmp_path)], model),
                       (["generate", ur5, "--dtdsl", str(d), "-o", out], dtdsl)]:
        assert main(argv) == 1, argv
        err = capsys.readouterr().err
        assert said in err and "no such file" not in err, (argv, err)


def test_info(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["info", str(EXAMPLES / "hyq/test_hyq.kindsl")]) == 0
    out = capsys.readouterr().out
    assert "trunk (floating)" in out and "DoF:        12 (+6 of the floating base = 18)" in out
    assert "total mass: 73.172 kg" in out
    assert "\n    LF_HAA (revolute) -> LF_hipassembly [1], m = 2.93 kg\n" in out
    assert "\n        LF_KFE (revolute) -> LF_lowerleg [3], m = 0.881 kg\n" in out
    assert "frames: fr_LF_foot, LF_ffs, LF_lowerlegCOM" in out
    assert main(["info", str(EXAMPLES / "fancy/fancy.kindsl")]) == 0
    out = capsys.readouterr().out
    assert "jB (prismatic) -> link2 [2]" in out and "parameters: m1 = 1, ll = 1" in out


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*/*.kindsl")), ids=lambda p: p.parent.name)
def test_format_round_trip(path: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["--allow-nonphysical"] if "irb4600" in path.name else []
    assert main(["format", *args, str(path)]) == 0
    text = capsys.readouterr().out
    out = tmp_path / "f.kindsl"
    assert main(["format", *args, str(path), "-o", str(out)]) == 0
    assert out.read_text() == text
    robot, diags = parse_kindsl(SourceText(str(out), text))
    assert (robot is not None) or "irb4600" in path.name, diags

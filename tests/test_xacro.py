"""xacro input: tests/data/xacro/two_link.urdf.xacro (an argument, a relative include,
an include through `$(find arm_parts)`, a macro) reads as its plain expansion
two_link.urdf; the package lookup; xacro's failures as located errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from kindsl.cli import main
from kindsl.io.kindsl_printer import to_kindsl
from kindsl.io.packages import find_package, search_path
from kindsl.loader import LoadOptions, load, load_with_diagnostics

DATA = Path(__file__).resolve().parent / "data" / "xacro"
XACRO = DATA / "two_link.urdf.xacro"
PLAIN = DATA / "two_link.urdf"
PKGS = str(DATA / "pkgs")


@pytest.fixture(autouse=True)
def _no_ros_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)


def test_xacro_reads_as_its_plain_urdf() -> None:
    robot = load(XACRO, LoadOptions(package_path=(PKGS,)))
    assert robot.source == str(XACRO)
    assert to_kindsl(robot) == to_kindsl(load(PLAIN))


def test_find_through_ros_package_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", f"/no/such/folder:{DATA}")  # found below DATA
    assert to_kindsl(load(XACRO)) == to_kindsl(load(PLAIN))


def test_xacro_argument(tmp_path: Path) -> None:
    length = 0.7
    robot = load(XACRO, LoadOptions(package_path=(PKGS,),
                                    xacro_args=(("upper_length", str(length)),)))
    inertia = 1.5 * length * length / 12  # the macro's rod about its end
    text = (PLAIN.read_text().replace('xyz="0 0 0.5"', f'xyz="0 0 {length}"')
            .replace('xyz="0 0 0.25"', f'xyz="0 0 {length / 2}"')
            .replace("0.03125", repr(inertia)))
    (tmp_path / "two_link.urdf").write_text(text)
    assert to_kindsl(robot) == to_kindsl(load(tmp_path / "two_link.urdf"))


def test_package_lookup(tmp_path: Path) -> None:
    for folder in ("a/one", "a/one/inner", "b/one", "b/two"):
        (tmp_path / folder).mkdir(parents=True)
        (tmp_path / folder / "package.xml").write_text("<package/>")
    assert find_package("one", [tmp_path / "a", tmp_path / "b"]) == (tmp_path / "a/one")
    assert find_package("two", [tmp_path / "a", tmp_path / "b"]) == (tmp_path / "b/two")
    assert find_package("inner", [tmp_path]) is None  # not looked for inside a package
    assert find_package("one", [tmp_path / "missing"]) is None


def test_search_path_order(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", "/r1:/r2")
    assert search_path(["/cli"]) == [Path("/cli"), Path("/r1"), Path("/r2")]


def test_cli_package_path(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(XACRO), "--package-path", PKGS]) == 0
    assert main(["check", str(XACRO)]) == 1
    err = capsys.readouterr().err
    assert f"{XACRO}:8:30: error: package 'arm_parts' not found" in err
    assert "--package-path DIR" in err and "ROS_PACKAGE_PATH" in err


def _write(path: Path, body: str) -> Path:
    path.write_text('<?xml version="1.0"?>\n'
                    '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                    f"{body}\n</robot>\n")
    return path


@pytest.mark.parametrize(("body", "where", "code", "words"), [
    ('  <xacro:include filename="nothere.xacro"/>', (3, 28), "xacro-include",
     "nothere.xacro': No such file"),
    ('  <link name="$(arg nope)"/>', (3, 17), "xacro-arg", "undefined xacro argument 'nope'"),
    ('  <link name="${nothing * 2}"/>', (3, 17), "xacro-error", "'nothing' is not defined"),
    ('  <link name="a">', (4, 3), "xacro-xml", "malformed XML: mismatched tag"),
])
def test_xacro_failures_are_located(tmp_path: Path, body: str, where: tuple[int, int],
                                    code: str, words: str) -> None:
    path = _write(tmp_path / "r.xacro", body)
    robot, diags = load_with_diagnostics(path, LoadOptions())
    assert robot is None
    (d,) = diags
    assert (d.loc.file, d.loc.line, d.loc.col, d.code) == (str(path), *where, code)
    assert words in d.message


def test_xacro_warnings_and_urdf_errors(tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path / "w.urdf.xacro", '  <xacro:include filename="none*.xacro"/>\n'
                  '  <link name="a"><inertial><mass value="-1"/></inertial></link>')
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert f"{path}: warning: xacro: Include tag's filename spec" in err
    assert 'none*.xacro" matched no files' in err
    assert f"{path} (expanded by xacro):" in err and "Traceback" not in err


def test_bad_xacro_arg_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["check", str(XACRO), "--xacro-arg", "upper_length=1"])
    assert e.value.code == 2
    assert "expected name:=value" in capsys.readouterr().err

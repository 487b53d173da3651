"""Bad URDF input: located errors (file, line, column) or explicit warnings,
non-zero exit codes, no traceback, no half-written output."""

from __future__ import annotations

from pathlib import Path

import pytest

from kindsl.cli import main
from kindsl.io.urdf import load_urdf
from kindsl.loader import LoadOptions
from urdf_helpers import UNIT_INERTIAL

DATA = Path(__file__).parent / "data" / "urdf"
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def diags(name: str, **opts: bool) -> tuple[object, list[tuple[int, int, str, str, str]]]:
    robot, ds = load_urdf(DATA / name, LoadOptions(**opts))
    return robot, [(d.loc.line, d.loc.col, d.severity.value, d.code, d.message) for d in ds]


@pytest.mark.parametrize(("name", "line", "col", "code"), [
    ("malformed.urdf", 4, 5, "xml-syntax"),
    ("entity_bomb.urdf", 2, 17, "xml-unsafe"),
    ("external_entity.urdf", 2, 17, "xml-unsafe"),
    ("closed_loop.urdf", 10, 3, "urdf-closed-loop"),
    ("planar_joint.urdf", 5, 3, "urdf-planar-joint"),
    ("floating_inside.urdf", 7, 3, "urdf-floating-joint"),
    ("unknown_link.urdf", 7, 5, "urdf-unknown-link"),
    ("bad_number.urdf", 7, 5, "urdf-number"),
    ("negative_mass.urdf", 6, 7, "negative-mass"),  # at <mass>, not at <inertia>
])
def test_located_error(name: str, line: int, col: int, code: str) -> None:
    robot, ds = diags(name)
    assert robot is None
    errors = [d for d in ds if d[2] == "error"]
    assert errors and errors[0][:2] == (line, col) and errors[0][3] == code, ds


def test_unknown_link_hint() -> None:
    _, ds = load_urdf(DATA / "unknown_link.urdf", LoadOptions())
    assert "did you mean 'upper_arm'" in ds[0].hint


def test_joint_friction_is_said_once(tmp_path: Path) -> None:
    text = (DATA / "axes.urdf").read_text().replace(
        '<axis xyz="0 -1 0"/>', '<axis xyz="0 -1 0"/><dynamics damping="0.5" friction="0"/>')
    (tmp_path / "f.urdf").write_text(text)
    robot, ds = load_urdf(tmp_path / "f.urdf", LoadOptions())
    assert robot is not None
    [d] = [d for d in ds if d.code == "urdf-joint-friction"]
    assert "'negative_y'" in d.message and d.loc.line == 36


def test_massless_links_warn() -> None:
    robot, ds = diags("massless.urdf")
    assert robot is not None
    assert ds[0][:4] == (4, 3, "warning", "urdf-no-inertial") and "'hollow'" in ds[0][4]
    assert ds[1][:4] == (9, 3, "warning", "massless-joint") and "'j3'" in ds[1][4]
    robot, ds = diags("massless.urdf", strict=True)
    assert robot is None and all(d[2] == "error" for d in ds)


def test_irb4600_broken_export_is_reported() -> None:
    robot, ds = load_urdf(EXAMPLES / "irb4600" / "testirb4600.urdf", LoadOptions())
    assert robot is None
    bad = [(d.loc.line, d.code) for d in ds if d.is_error]
    assert (8, "inertia-not-psd") in bad and len(bad) >= 5
    robot, ds = load_urdf(EXAMPLES / "irb4600" / "testirb4600.urdf",
                          LoadOptions(allow_nonphysical=True))
    assert robot is not None and not any(d.is_error for d in ds)


def test_mimic_default_is_independent_with_warning() -> None:
    from urdf_helpers import erd

    robot, ds = load_urdf(erd("panda_description/urdf/panda.urdf"), LoadOptions())
    assert robot is not None and robot.dof == 9
    assert all(j.mimic is None for j in robot.joints)
    assert sorted(d.code for d in ds) == ["urdf-joint-friction", "urdf-mimic-independent"]


def test_many_alike_warnings_are_one_each() -> None:
    """romeo: 22 independent mimic joints and 8 joints that move no mass gave a warning
    (4 lines) each; one warning per kind now, at the first, counting and naming the rest."""
    from urdf_helpers import erd

    robot, ds = load_urdf(erd("romeo_description/urdf/romeo.urdf"), LoadOptions())
    assert robot is not None
    assert sorted(d.code for d in ds) == ["massless-joint", "urdf-mimic-independent"], ds
    mimic, massless = sorted(ds, key=lambda d: d.code, reverse=True)
    assert "'LFinger12' mimics 'LHand' (and 21 more mimic joints: LFinger13, " in mimic.message
    assert mimic.loc.line == 1465 and "them" in mimic.hint
    assert massless.loc.line == 1443 and "'LHand' moves no mass" in massless.message
    assert "(and 7 more such joints: " in massless.message and "RHand" in massless.message
    robot, ds = load_urdf(erd("talos_data/robots/talos_reduced.urdf"), LoadOptions())
    [fixed] = [d for d in ds if d.code == "urdf-mimic-fixed"]  # 12 before
    assert "(and 11 more fixed joints: " in fixed.message


@pytest.mark.parametrize("name", ["malformed.urdf", "entity_bomb.urdf", "closed_loop.urdf"])
def test_cli_exit_code_and_message(name: str, tmp_path: Path,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out.kindsl"
    rc = main(["convert", str(DATA / name), "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 1 and f"{name}:" in err and "error:" in err and "Traceback" not in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_cli_check_urdf_with_errors(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["check", str(EXAMPLES / "irb4600" / "testirb4600.urdf")])
    err = capsys.readouterr().err
    assert rc == 1 and "testirb4600.urdf:8:13: error:" in err


def test_convert_needs_a_format(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["convert", str(DATA / "axes.urdf")]) == 1
    assert "output format" in capsys.readouterr().err


def test_names_that_are_not_identifiers_are_kept(tmp_path: Path) -> None:
    body = UNIT_INERTIAL
    text = f"""<robot name="r">
  <link name="base"/>
  <link name="a.b">{body}</link>
  <link name="a_b">{body}</link>
  <joint name="j.1" type="continuous"><parent link="base"/><child link="a.b"/></joint>
  <joint name="j_1" type="continuous"><parent link="base"/><child link="a_b"/></joint>
</robot>"""
    (tmp_path / "r.urdf").write_text(text)
    robot, ds = load_urdf(tmp_path / "r.urdf", LoadOptions())
    assert robot is not None
    assert sorted(lk.name for lk in robot.links) == ["a.b", "a_b", "base"]
    assert sorted(j.name for j in robot.joints) == ["j.1", "j_1"]
    assert not ds

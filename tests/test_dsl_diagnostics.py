"""Each diagnostic of the KinDSL front end, with its line and column.

Most cases mutate a real file (examples/ur5) so that the rest of the model is
real; `pos` finds where the mutation landed, so the expected position is the
place a person would point at.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from kindsl.diagnostics import Diagnostic, Severity
from kindsl.dsl import load_kindsl
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.parser import MAX_NESTING
from kindsl.dsl.source import SourceText
from kindsl.loader import LoadOptions

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
DATA = ROOT / "tests" / "data"
UR5 = (EXAMPLES / "ur5/ur5.kindsl").read_text()

JOINT = "r_joint {n} {{ ref_frame {{ translation = (0.0, 0.0, 0.1) rotation = (0.0, 0.0, 0.0) }} }}"
LINK = ("link {n} {{ id = {i} inertia_params {{ mass = 1.0 CoM = (0.0, 0.0, 0.0) "
        "Ix = 0.1 Iy = 0.1 Iz = 0.1 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 }} children {{ {c} }} }}")


def pos(text: str, needle: str, nth: int = 0, shift: int = 0) -> tuple[int, int]:
    """1-based (line, column) of the nth occurrence of needle, plus shift characters."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += shift
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


def inertia_block(text: str, link: str) -> tuple[int, int]:
    """(line, column) of the inertia_params/inertia_properties block of `link`."""
    start = text.index(f"link {link} {{")
    return pos(text, "inertia_", nth=text.count("inertia_", 0, start))


def mutate(old: str, new: str, text: str = UR5) -> str:
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


def add_before_joints(extra: str, text: str = UR5) -> str:
    return mutate("r_joint shoulder_pan {", extra + "\n\nr_joint shoulder_pan {", text)


def run(text: str, **opts: bool) -> list[Diagnostic]:
    _, diags = parse_kindsl(SourceText("t.kindsl", text), LoadOptions(**opts))
    return diags


def only(diags: list[Diagnostic], code: str) -> Diagnostic:
    found = [d for d in diags if d.code == code]
    assert len(found) == 1, [(d.code, d.message) for d in diags]
    return found[0]


def at(d: Diagnostic) -> tuple[int, int]:
    return d.loc.line, d.loc.col


# -- syntax ---------------------------------------------------------------------
def test_syntax_error_missing_comma() -> None:
    text = mutate("CoM = (0.0, 0.00193, -0.02561)", "CoM = (0.0, 0.00193 -0.02561)")
    (d,) = run(text)
    assert d.code == "syntax-error" and d.is_error
    assert at(d) == pos(text, "-0.02561)", shift=len("-0.02561"))
    assert "expected" in d.message and "','" in d.message and "found ')'" in d.message


def test_syntax_error_at_end_of_file() -> None:
    text = UR5.rstrip()[:-1]
    (d,) = run(text)
    assert d.code == "syntax-error" and "end of the file" in d.message
    assert d.loc.line == text.count("\n") + 1


def test_syntax_error_stray_character() -> None:
    text = mutate("mass = 0.1879", "mass = 0.1879 $")
    (d,) = run(text)
    assert at(d) == pos(text, "$") and "found '$'" in d.message


def test_unterminated_comment() -> None:
    text = mutate("link wrist_3 {", "/* never closed\nlink wrist_3 {")
    (d,) = run(text)
    assert d.code == "syntax-error" and at(d) == pos(text, "/* never")


def test_not_utf8(tmp_path: Path) -> None:
    p = tmp_path / "bad.kindsl"
    p.write_bytes(b"Robot r {\n  link \xff\xfe {}\n}\n")
    robot, (d,) = load_kindsl(p)
    assert robot is None and d.code == "not-utf8" and at(d) == (2, 8)


# -- references -----------------------------------------------------------------------
def test_unknown_link_with_suggestion() -> None:
    text = mutate("upperarm via shoulder_lift", "uperarm via shoulder_lift")
    diags = run(text)
    d = only(diags, "unknown-link")
    assert at(d) == pos(text, "uperarm via") and d.hint == "did you mean 'upperarm'?"
    # the consequence is one error for the cut-off subtree, and no "unused joint"
    u = only(diags, "unreachable")
    assert at(u) == pos(text, "upperarm {") and "4 links below" in u.message
    assert not [x for x in diags if x.code == "joint-unused"]


def test_unknown_joint_with_suggestion() -> None:
    text = mutate("forearm via elbow", "forearm via elbw")
    d = only(run(text), "unknown-joint")
    assert at(d) == pos(text, "elbw") and d.hint == "did you mean 'elbow'?"


def test_unknown_inertia_frame() -> None:
    text = mutate("Iyz= 0.0\n    }\n    children {\n    }",
                  "Iyz= 0.0\n        ref_frame = fr_wrist3\n    }\n    children {\n    }")
    d = only(run(text), "unknown-frame")
    assert at(d) == pos(text, "fr_wrist3") and d.hint == "did you mean 'fr_wrist_3'?"


def test_inertia_frame_of_another_link() -> None:
    text = mutate("Iyz= 0.0\n    }\n    children {\n    }",
                  "Iyz= 0.0\n        ref_frame = com\n    }\n    children {\n    }")
    text = mutate("link wrist_2 {\n    id = 5",
                  "link wrist_2 {\n    id = 5\n    frames { com { translation = (0.0, 0.0, 0.0)"
                  " rotation = (0.0, 0.0, 0.0) } }", text)
    d = only(run(text), "unknown-frame")
    assert at(d) == pos(text, "ref_frame = com", shift=12) and "link 'wrist_2'" in d.message


def test_unknown_parameter() -> None:
    text = mutate("mass = 0.1879", "mass = m9")
    d = only(run(text), "unknown-parameter")
    assert at(d) == pos(text, "m9")


def test_unknown_constant() -> None:
    text = mutate("mass = 0.1879", "mass = <mw>")
    text = mutate("mass = 1.219", "mass = <m_w=1.219>", text)
    d = only(run(text), "unknown-constant")
    assert at(d) == pos(text, "<mw>") and d.hint == "did you mean 'm_w'?"


def test_unknown_key_with_suggestion() -> None:
    text = mutate("Ixy= 0.0\n        Ixz= 0.0\n        Iyz= -0.00018",
                  "Ixxy= 0.0\n        Ixz= 0.0\n        Iyz= -0.00018")
    diags = run(text)
    d = only(diags, "unknown-key")
    assert at(d) == pos(text, "Ixxy") and d.hint == "did you mean 'Ixy'?"
    m = only(diags, "missing-item")
    assert "'Ixy'" in m.message and at(m) == pos(text, "inertia_properties", nth=1)


# -- tree ---------------------------------------------------------------------------
def test_child_of_two_links() -> None:
    text = mutate("    children {\n    }", "    children {\n        forearm via extra\n    }")
    text = add_before_joints(JOINT.format(n="extra"), text)
    d = only(run(text), "two-parents")
    assert at(d) == pos(text, "forearm via extra") and "'upperarm'" in d.message


def test_loop() -> None:
    text = add_before_joints("\n".join([
        LINK.format(n="a", i=7, c="b via ja"), LINK.format(n="b", i=8, c="a via jb c via jc"),
        LINK.format(n="c", i=9, c=""), JOINT.format(n="ja"), JOINT.format(n="jb"),
        JOINT.format(n="jc")]))
    diags = run(text)
    d = only(diags, "loop")
    assert at(d) == pos(text, "link a", shift=5) and "a -> b -> a" in d.message
    u = only(diags, "unreachable")
    assert at(u) == pos(text, "link c", shift=5) and "in a loop" in u.message


def test_unreachable_link() -> None:
    text = add_before_joints(LINK.format(n="orphan", i=7, c=""))
    d = only(run(text), "unreachable")
    assert at(d) == pos(text, "orphan") and "no link lists it" in d.message


def test_base_as_child() -> None:
    text = mutate("    children {\n    }", "    children {\n        base via extra\n    }")
    text = add_before_joints(JOINT.format(n="extra"), text)
    d = only(run(text), "base-is-child")
    assert at(d) == pos(text, "base via extra")


def test_duplicate_link_and_joint_names() -> None:
    text = add_before_joints(LINK.format(n="wrist_3", i=7, c="") + "\n"
                             + JOINT.format(n="elbow"))
    diags = [d for d in run(text) if d.code == "duplicate-name"]
    assert [at(d) for d in diags] == [pos(text, "link wrist_3", nth=1, shift=5),
                                      pos(text, "r_joint elbow", nth=1, shift=8)]
    assert "first declared at t.kindsl:105:6" in diags[0].message


def test_duplicate_user_frame() -> None:
    frame = " frames { tip { translation = (0.0, 0.0, 0.0) rotation = (0.0, 0.0, 0.0) } }"
    text = mutate("link wrist_2 {\n    id = 5", "link wrist_2 {\n    id = 5" + frame)
    text = mutate("link wrist_3 {\n    id = 6", "link wrist_3 {\n    id = 6" + frame, text)
    d = only(run(text), "duplicate-name")
    assert at(d) == pos(text, "tip {", nth=1) and "frame name 'tip'" in d.message


def test_duplicate_id() -> None:
    text = mutate("id = 6", "id = 5")
    d = only(run(text), "duplicate-id")
    assert at(d) == pos(text, "id = 5", nth=1) and "'wrist_2'" in d.message


def test_missing_id() -> None:
    text = mutate("    id = 6\n", "")
    d = only(run(text), "missing-id")
    assert at(d) == pos(text, "wrist_3 {")


def test_id_not_an_integer_and_order() -> None:
    d = only(run(text := mutate("id = 6", "id = 6.5")), "bad-id")
    assert at(d) == pos(text, "6.5")
    d = only(run(text := mutate("id = 2", "id = 9")), "id-order")
    assert at(d) == pos(text, "id = 3") and "'upperarm'" in d.message


def test_joint_used_twice_and_never() -> None:
    text = mutate("    children {\n    }", "    children {\n        extra via wr3\n    }")
    text = add_before_joints(LINK.format(n="extra", i=7, c="") + "\n" + JOINT.format(n="spare"),
                             text)
    diags = run(text)
    d = only(diags, "joint-reused")
    assert at(d) == pos(text, "extra via wr3") and d.is_error
    w = only(diags, "joint-unused")
    assert at(w) == pos(text, "spare") and w.severity is Severity.WARNING


def test_missing_ref_frame_and_pose_item() -> None:
    text = mutate("        rotation    = (0.0, PI/2.0, 0.0)\n", "")
    d = only(run(text), "missing-item")
    assert "'rotation'" in d.message and at(d) == pos(text, "ref_frame {", nth=5)


# -- values and physics ---------------------------------------------------------------
def test_negative_mass() -> None:
    text = mutate("mass = 0.1879", "mass = -0.1879")
    d = only(run(text), "negative-mass")
    assert at(d) == pos(text, "-0.1879") and d.is_error


def test_not_finite_and_division_by_zero() -> None:
    text = mutate("mass = 0.1879", "mass = 1e999")
    d = only(run(text), "not-finite")
    assert at(d) == pos(text, "1e999")
    text = mutate("rotation    = (0.0, PI/2.0, 0.0)", "rotation    = (0.0, PI/0.0, 0.0)")
    d = only(run(text), "division-by-zero")
    assert at(d) == pos(text, "PI/0.0", shift=3)


def test_not_psd_is_an_error_and_can_be_allowed() -> None:
    text = mutate("Ix = 0.00032", "Ix = -0.00032")
    d = only(run(text), "inertia-not-psd")
    assert at(d) == inertia_block(text, "wrist_3") and d.is_error  # not the link's line
    d = only(run(text, allow_nonphysical=True), "inertia-not-psd")
    assert d.severity is Severity.WARNING and "allow-nonphysical" in d.message
    # an explicit --allow-nonphysical survives --strict
    d = only(run(text, allow_nonphysical=True, strict=True), "inertia-not-psd")
    assert d.severity is Severity.WARNING


def test_irb4600_link6_real_case() -> None:
    path = EXAMPLES / "irb4600/testirb4600.kindsl"
    text = path.read_text()
    robot, diags = load_kindsl(path)
    d = only(diags, "inertia-not-psd")
    assert robot is None and at(d) == inertia_block(text, "link6")
    assert "impossible about the link origin" in d.message and "Ix = 0.014" in d.message
    assert "they look like moments about the CoM" in d.hint


def test_triangle_inequality_warning_and_strict() -> None:
    path = EXAMPLES / "hya/ct_HyA.kindsl"
    text = path.read_text()
    robot, diags = load_kindsl(path)
    d = only(diags, "inertia-triangle")
    assert robot is not None and d.severity is Severity.WARNING
    assert at(d) == inertia_block(text, "Wrist_FE")
    robot, diags = load_kindsl(path, LoadOptions(strict=True))
    assert robot is None and only(diags, "inertia-triangle").is_error


def test_limits() -> None:
    text = mutate("r_joint elbow {",
                  "r_joint elbow {\n    limits { lower = PI upper = -PI velocty = 2.0 }")
    diags = run(text)
    d = only(diags, "limits-order")
    assert at(d) == pos(text, "limits {")
    k = only(diags, "unknown-key")
    assert at(k) == pos(text, "velocty") and k.hint == "did you mean 'velocity'?"


def test_all_errors_of_a_file_in_one_run() -> None:
    path = DATA / "many_errors.kindsl"
    text = path.read_text()
    robot, diags = load_kindsl(path)
    assert robot is None
    got = [(d.code, at(d)) for d in diags]
    assert got == [
        ("unknown-joint", pos(text, "j9")),
        ("unknown-link", pos(text, "ghost")),
        ("negative-mass", pos(text, "-2.0")),
        ("duplicate-id", pos(text, "id = 1", nth=1)),
        ("unknown-frame", pos(text, "fr_palm")),
        ("missing-inertia", pos(text, "arm {", nth=1)),
        ("duplicate-name", pos(text, "arm {", nth=1)),
        ("limits-order", pos(text, "limits")),
        ("joint-unused", pos(text, "j3")),
    ]


@pytest.mark.parametrize("text", [
    "", "Robot", "Robot r {}", "Robot r { RobotBase b { } }",
    "Robot r { RobotBase b floating { children { } } }",
])
def test_degenerate_inputs_give_diagnostics(text: str) -> None:
    robot, diags = parse_kindsl(SourceText("t.kindsl", text))
    assert all(d.loc.line >= 1 for d in diags)
    assert robot is None and any(d.is_error for d in diags)  # a base alone: `no-joint`


def test_a_value_where_a_name_belongs() -> None:
    # found by the fuzz test: `ref_frame = 1.0` and `joint = 2.0` once raised AttributeError
    text = mutate("Iyz= -0.00018", "Iyz= -0.00018 ref_frame = 1.0")
    text = mutate("r_joint elbow {", "r_joint elbow { mimic { joint = 2.0 }", text)
    diags = run(text)
    assert [(d.code, at(d)) for d in diags if d.code == "bad-value"] == [
        ("bad-value", pos(text, "ref_frame = 1.0")), ("bad-value", pos(text, "joint = 2.0"))]


# -- the remaining codes, each with its position ---------------------------------------------
FRAME = " frames {{ {n} {{ translation = (0.0, 0.0, 0.0) rotation = (0.0, 0.0, 0.0) }} }}"


@pytest.mark.parametrize(("code", "text", "needle", "nth", "severity"), [
    ("const-cycle", mutate("mass = 0.1879", "mass = <a=<a>>"), "<a>", 0, "error"),
    ("const-redeclared", mutate("mass = 1.219", "mass = <k=2.0>",
                                mutate("mass = 0.1879", "mass = <k=1.0>")), "<k=1.0>", 0,
     "error"),
    ("not-constant", mutate("mass = 0.1879", "mass = <c=m[1.0]>"), "m[1.0]", 0, "error"),
    ("two-bases", add_before_joints("RobotBase extra { children {} }"), "extra {", 0, "error"),
    ("missing-base", "Robot r { link a { id = 1 } }", "r {", 0, "error"),
    ("frame-hides-joint-frame", mutate("link wrist_3 {\n    id = 6",
                                       "link wrist_3 {\n    id = 6" + FRAME.format(n="fr_elbow")),
     "fr_elbow {", 0, "warning"),
    ("joint-id", mutate("r_joint elbow {", "r_joint elbow {\n    id = 5"), "id = 5", 1,
     "warning"),
    ("mimic-chain", mutate("r_joint elbow {", "r_joint elbow {\n    mimic { joint = elbow }"),
     "mimic {", 0, "error"),
    ("duplicate-item", mutate("id = 6", "id = 6\n    id = 6"), "id = 6", 1, "error"),
    ("unknown-key", mutate("rotation    = (0.0, PI/2.0, 0.0)", "rotaton = (0.0, PI/2.0, 0.0)"),
     "rotaton", 0, "error"),
    ("too-deep", mutate("mass = 0.1879", "mass = " + "(" * 3000 + "1" + ")" * 3000),
     "(" * (MAX_NESTING + 1), 0, "error"),
])
def test_each_code_is_located(code: str, text: str, needle: str, nth: int,
                              severity: str) -> None:
    diags = run(text)
    d = only(diags, code)
    shift = MAX_NESTING if code == "too-deep" else 0
    assert (at(d), d.severity.value) == (pos(text, needle, nth, shift), severity), d.message


def test_nul_byte(tmp_path: Path) -> None:
    p = tmp_path / "nul.kindsl"
    p.write_bytes(b"Robot r {\n  \x00\n}\n")
    _, (d,) = load_kindsl(p)
    assert d.code == "binary-file" and at(d) == (2, 3)


def test_dtdsl_beside_a_broken_model(tmp_path: Path) -> None:
    from kindsl.commands.check import check_dtdsl

    (tmp_path / "m.kindsl").write_text("Robot TestHyQ { oops }")
    dt = tmp_path / "t.dtdsl"
    dt.write_text((EXAMPLES / "hyq/test_hyq.dtdsl").read_text())
    diags, summary = check_dtdsl(dt, None, LoadOptions())
    assert summary == "" and [(d.code, d.loc.file, at(d)) for d in diags] == [
        ("model-has-errors", str(dt), (1, 1)),
        ("syntax-error", str(tmp_path / "m.kindsl"), (1, 17))]


def test_joint_that_moves_no_mass_warns() -> None:
    # A massless leaf behind a revolute joint (what converters make of a URDF fixed joint):
    # M has a zero row; check said nothing before.
    robot, diags = load_kindsl(DATA / "massless_leaf.kindsl")
    assert robot is not None
    d = only(diags, "massless-joint")
    assert d.severity is Severity.WARNING and at(d) == (48, 9)
    assert "joint 'j3' moves no mass" in d.message and "singular" in d.message
    robot, diags = load_kindsl(DATA / "massless_leaf.kindsl", LoadOptions(strict=True))
    assert robot is None and only(diags, "massless-joint").is_error

"""Syntax errors of .kindsl and .dtdsl in KinDSL words: what was expected, named as the
grammar's own tokens, a name, a value or an operator; never the parser's internals.

Each case breaks a real file (examples/ur5, a small .dtdsl) in one place."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from kindsl.cli import main
from kindsl.diagnostics import Diagnostic
from kindsl.dsl.dtdsl import parse_dtdsl
from kindsl.dsl.load import parse_kindsl
from kindsl.dsl.source import SourceText

ROOT = Path(__file__).resolve().parents[1]
GRAMMARS = ROOT / "src/kindsl/dsl"
UR5 = (ROOT / "examples/ur5/ur5.kindsl").read_text()
DTDSL = ("Robot R\nFrames { a, b, c }\nTransforms {\n  base=a, target=b\n  a -> c\n}\n"
         "Jacobians {\n  b <- a\n}\n")
# The quoted tokens of both grammars (comments left out): all an "expected" may quote.
TOKENS = {t for g in ("kindsl.tx", "dtdsl.tx") for t in re.findall(
    r"'([^']+)'", re.sub(r"/\*.*?\*/", "", (GRAMMARS / g).read_text(), flags=re.S))}
WORDS = {"a name", "a value", "an operator", "the end of the file"}

KINDSL_CASES = [  # (text replaced, replacement), first occurrence in ur5.kindsl
    # a missing `}`: of a link, an inertia block, a children block, a joint, a frame
    ("mass = 3.7\n", "mass = 3.7\n}\n"),
    ("Iyz= -0.00018\n    }", "Iyz= -0.00018\n"),
    ("upperarm via shoulder_lift\n    }", "upperarm via shoulder_lift\n"),
    ("rotation    = (0.0, 0.0, 0.0)\n    }\n}", "rotation    = (0.0, 0.0, 0.0)\n}"),
    ("    }\n}\n\nr_joint shoulder_lift", "    }\n\nr_joint shoulder_lift"),
    ("link wrist_3 {", "link wrist_3 { frames { tip { translation = (0, 0, 1) } "),
    # a missing `=`, a missing value, an operator without its operand
    ("id = 1", "id 1"), ("mass = ", "mass "), ("id = 1", "id = "), ("id = 1", "id = }"),
    ("mass = 3.7", "mass = 3.7 +"), ("mass = 3.7", "mass = 3.7 * "),
    ("mass = 3.7", "mass = 3.7 ** 2"), ("mass = 3.7", "mass == 3.7"),
    ("translation = (0.0, 0.0, 0.089159)", "translation = (0.0, 0.0 0.089159)"),
    # stray tokens and unfinished brackets
    ("id = 1", "id = 1 ;"), ("mass = 3.7", "mass = 3.7 3.7"), ("mass = 3.7", "mass = 3.7)"),
    ("mass = 3.7", "mass = (3.7"), ("mass = 3.7", "mass = sin 3"), ("mass = 3.7", "mass = m[3.7"),
    ("mass = 3.7", "mass = <c 3>"), ("mass = 3.7", 'mass = "3.7"'), ("mass = 3.7", "mass = 1e"),
    ("CoM = (0.0, 0.00193, -0.02561)", "CoM = 0.0, 0.00193, -0.02561)"),
    ("upperarm via shoulder_lift", "upperarm shoulder_lift"),
    ("upperarm via shoulder_lift", "upperarm via"),
    ("link shoulder {", "link {"), ("r_joint shoulder_pan {", "r_joint shoulder_pan"),
    ("Robot ur5", "Robot"), ("Robot ur5\n{", "Robot ur5\n"),
    # misspelt keywords
    ("inertia_properties {\n        mass = 3.7", "inertia_propertes {\n        mass = 3.7"),
    ("children {\n        upperarm", "chldren {\n        upperarm"),
    ("r_joint shoulder_pan", "r_jiont shoulder_pan"), ("link shoulder {", "lnk shoulder {"),
    ("ref_frame {\n        translation = (0.0, 0.0, 0.089159)",
     "ref_frme {\n        translation = (0.0, 0.0, 0.089159)"),
]
DTDSL_CASES = [
    ("Frames { a, b, c }", "Frames { a, b, c "), ("Frames { a, b, c }", "Frmes { a, b, c }"),
    ("Transforms {", "Transfroms {"),
    ("base=a, target=b", "base a, target=b"), ("base=a, target=b", "base=, target=b"),
    ("a -> c", "a => c"), ("a -> c", "a -> "), ("a -> c", "a -> c ;"), ("b <- a\n}", "b <- a\n"),
    ("Robot R", "Robt R"), ("a -> c", "a -> c /* never closed"),
]


def kindsl_error(old: str, new: str) -> tuple[str, Diagnostic]:
    assert old in UR5, old
    text = UR5.replace(old, new, 1)
    _, diags = parse_kindsl(SourceText("t.kindsl", text))
    (d,) = diags
    return text, d


def dtdsl_error(old: str, new: str) -> tuple[str, Diagnostic]:
    assert old in DTDSL, old
    text = DTDSL.replace(old, new, 1)
    _, diags = parse_dtdsl(SourceText("t.dtdsl", text), None)
    (d,) = diags
    return text, d


def at(text: str, needle: str, start: int = 0) -> tuple[int, int]:
    """1-based (line, column) of needle's first occurrence from `start`."""
    i = text.index(needle, start)
    return text.count("\n", 0, i) + 1, i - text.rfind("\n", 0, i)


def assert_in_kindsl_words(d: Diagnostic) -> None:
    assert d.code == "syntax-error" and d.is_error
    assert "arpeggio" not in d.message and "object at 0x" not in d.message
    m = re.fullmatch(r"syntax error: expected (.+), found (.+)", d.message)
    assert m, d.message
    for label in re.split(r", | or ", m.group(1)):
        assert label in WORDS or (label[0] == label[-1] == "'" and label[1:-1] in TOKENS), (
            label, d.message)


@pytest.mark.parametrize(("old", "new"), KINDSL_CASES, ids=lambda s: s[:24])
def test_kindsl_syntax_errors_in_kindsl_words(old: str, new: str) -> None:
    assert_in_kindsl_words(kindsl_error(old, new)[1])


@pytest.mark.parametrize(("old", "new"), DTDSL_CASES, ids=lambda s: s[:24])
def test_dtdsl_syntax_errors_in_kindsl_words(old: str, new: str) -> None:
    assert_in_kindsl_words(dtdsl_error(old, new)[1])


@pytest.mark.parametrize(("old", "new"), [
    ("mass = 3.7", "mass = 3.7 +"), ("mass = 3.7", "mass = 3.7 * "), ("id = 1", "id = ")])
def test_a_missing_value_is_found_at_the_next_item(old: str, new: str) -> None:
    # the lookahead that ends a value once reported its own object, at a `{` or a blank
    text, d = kindsl_error(old, new)
    nxt = "inertia_properties" if old == "id = 1" else "CoM"
    assert (d.loc.line, d.loc.col) == at(text, nxt, text.index(new))
    assert d.message == f"syntax error: expected a value, found '{nxt}'"


def test_a_bracket_token_is_quoted() -> None:
    _, d = kindsl_error("mass = 3.7", "mass = sin 3")
    assert d.message.startswith("syntax error: expected '[', a name")


@pytest.mark.parametrize(("old", "new", "wrong", "right"), [
    ("inertia_properties {\n        mass = 3.7", "inertia_propertes {\n        mass = 3.7",
     "inertia_propertes", "inertia_properties"),
    ("inertia_properties {\n        mass = 3.7", "inertia_parms {\n        mass = 3.7",
     "inertia_parms", "inertia_params"),
    ("children {\n        upperarm", "chldren {\n        upperarm", "chldren", "children"),
    ("r_joint shoulder_pan", "r_jiont shoulder_pan", "r_jiont", "r_joint"),
    ("ref_frame {\n        translation = (0.0, 0.0, 0.089159)",
     "ref_frme {\n        translation = (0.0, 0.0, 0.089159)", "ref_frme", "ref_frame"),
    ("RobotBase base {", "RobotBase base floatin {", "floatin", "floating"),
    ("upperarm via shoulder_lift", "upperarm vai shoulder_lift", "vai", "via"),
])
def test_misspelt_keyword_did_you_mean(old: str, new: str, wrong: str, right: str) -> None:
    text, d = kindsl_error(old, new)
    assert (d.loc.line, d.loc.col) == at(text, wrong) and f"found '{wrong}'" in d.message
    assert d.hint == f"did you mean '{right}'?"


def test_misspelt_dtdsl_section_did_you_mean() -> None:
    _, d = dtdsl_error("Transforms {", "Transfroms {")
    assert d.hint == "did you mean 'Transforms'?"


def test_no_suggestion_for_a_word_like_no_keyword() -> None:
    _, d = kindsl_error("link shoulder {", "shoulder {")
    assert d.hint == ""


@pytest.mark.parametrize(("old", "new", "name"), [
    ("Iyz= -0.00018\n    }", "Iyz= -0.00018\n", "children"),
    ("link wrist_3 {", "link wrist_3 { frames { tip { translation = (0, 0, 1) } ", "id"),
])
def test_missing_closing_brace_is_suggested(old: str, new: str, name: str) -> None:
    _, d = kindsl_error(old, new)
    assert d.hint == f"is a '}}' missing before '{name}'?"


def test_missing_closing_brace_in_dtdsl() -> None:
    _, d = dtdsl_error("Frames { a, b, c }", "Frames { a, b, c ")
    assert d.hint == "is a '}' missing before 'Transforms'?"


def test_check_prints_the_suggestion(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                     ) -> None:
    path = tmp_path / "ur5.kindsl"
    path.write_text(UR5.replace("children {\n        upperarm", "chldren {\n        upperarm"))
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    line, col = at(path.read_text(), "chldren")
    assert err.startswith(f"{path}:{line}:{col}: error: syntax error: expected 'id', ")
    assert "  note: did you mean 'children'?" in err and "Traceback" not in err


@pytest.mark.parametrize("path", ["examples/fancy/fancy.kindsl", "examples/hyq/test_hyq.dtdsl"])
def test_each_token_deleted_in_kindsl_words(path: str) -> None:
    # every `}` `{` `=` `,` `)` of a real file deleted in turn: each syntax error says
    # what was due in the grammar's tokens (fancy.kindsl has parameters and constants)
    text = (ROOT / path).read_text()
    seen = 0
    for m in re.finditer(r"[{}=,)]", text):
        src = SourceText(Path(path).name, text[:m.start()] + text[m.end():])
        diags = (parse_kindsl(src) if path.endswith(".kindsl") else parse_dtdsl(src, None))[1]
        for d in diags:
            if d.code == "syntax-error":
                assert_in_kindsl_words(d)
                seen += 1
    assert seen > 100

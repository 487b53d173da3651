"""Generated C and C++ a person can read: names across sections, short lines, sections
that keep a link's lines together, clang-format's style (issue 18)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from collections import Counter
from functools import cache
from pathlib import Path

import pytest

from codegen_helpers import ROOT, PlainSyntax
from codegen_readability import (
    fallback_names,
    long_lines,
    long_literals,
    longest_line,
    outside_reads,
)
from kindsl import load
from kindsl.backends.common import GenerateOptions, generate_files, write_files
from kindsl.backends.config import config_for
from kindsl.backends.layout import LIMIT, signature, wrap
from kindsl.codegen.functions import _Builder, build_functions
from kindsl.compiled import batch_source
from kindsl.ir import Graph
from kindsl.ir.function import Arg, Function, Output
from kindsl.ir.schedule import schedule
from kindsl.model import Robot

CLANG_FORMAT = shutil.which("clang-format")

MODELS = {"ur5": "examples/ur5/ur5.kindsl", "hyq": "examples/hyq/test_hyq.kindsl"}
CODE = {"c": "_dynamics.c", "cpp": "_dynamics_impl.hpp"}  # where the functions' bodies are


@cache
def _functions(model: str, derivatives: bool = False) -> tuple[Robot, list[Function]]:
    robot = load(ROOT / MODELS[model])
    return robot, build_functions(robot, derivatives=derivatives)


@cache
def _files(model: str, target: str, derivatives: bool = False) -> dict[str, str]:
    robot, fns = _functions(model, derivatives)
    return generate_files(robot, target, GenerateOptions(model_path=MODELS[model]),
                          functions=fns)


def _code(model: str, target: str, derivatives: bool = False) -> str:
    """The functions' bodies; `derivatives`: with the (opt-in) derivative functions."""
    files = _files(model, target, derivatives)
    return next(text for name, text in files.items() if name.endswith(CODE[target]))


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_no_anonymous_temporary_read_outside_its_section(model: str, target: str) -> None:
    assert outside_reads(_code(model, target, True)) == 0  # the derivatives too


def test_values_that_cross_sections_are_named_after_link_and_quantity() -> None:
    code = _code("ur5", "c")
    # the upper arm's angular velocity, y component (negated: its readers fold the sign)
    assert "const ur5_real w_upperarm_y_neg = qd[0] * s_shoulder_lift;" in code
    assert "ww_forearm_xz = w_forearm_x * w_forearm_z;" in code  # U's and w x Iw's products


def test_counter_sees_reads_across_sections_and_functions() -> None:
    text = ("void f(void)\n{\n    /* -- a */\n    const double t1 = x;\n    y = t1;\n"
            "    /* -- b */\n    const double t2 = t1*t1;\n}\nvoid g(void)\n{\n"
            "    // -- c\n    const double t1 = 2;\n    z = t1 + t2;\n}\n")
    assert outside_reads(text) == 2  # t1 twice in b; g's t2 is not f's
    assert long_lines("x" * 121 + "\n" + "y" * 120) == 1


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_no_generated_line_over_120_columns(model: str, target: str) -> None:
    over = {name: long_lines(text) for name, text in _files(model, target, True).items()
            if name.endswith((".c", ".h", ".cpp", ".hpp"))}  # the derivatives too
    assert not any(over.values()), over
    # under 100 (kindsl_sincos's series were 110 wide, their coefficients inline)
    assert [line for line in _code(model, target, True).splitlines() if len(line) > LIMIT] == []


def _function(code: str, name: str) -> str:
    return code[code.index(f"void {name}("):].split("\n}\n", 1)[0]


def test_paired_sections_keep_both_limbs_lines_together() -> None:
    body = _function(_code("hyq", "c"), "testhyq_inverse_dynamics")
    titles = re.findall(r"/\* -- (.*) \*/", body)
    assert "forward pass, link LF_upperleg | RF_upperleg" in titles
    # one section per link and step, but where a step waits on the next joint's sin/cos
    assert max(Counter(titles).values()) <= 2 and len(titles) < 40  # was 135, 4 runs
    assert not any(t.endswith("link RF_upperleg") for t in titles)  # within the pair's


def test_wrap_breaks_before_the_outermost_operators() -> None:
    terms = [f"coefficient_{k} * value_{k}" for k in range(8)]
    text = wrap("const double x = ", " + ".join(terms) + " - (a + b)")
    lines = text.split("\n")
    assert len(lines) > 1 and all(len("    " + line) <= LIMIT for line in lines)
    assert all(line.startswith("        + ") or line.startswith("        - ")
               for line in lines[1:])
    assert " ".join(x.strip() for x in lines) == "const double x = " + " + ".join(terms) \
        + " - (a + b);"
    params = [f"const double arg_{k}[6]" for k in range(8)]
    sig = signature("void a_function", params, ";")
    assert sig.startswith("void a_function(\n    const double arg_0[6],")
    assert sig.endswith("const double arg_7[6]);")


@pytest.mark.skipif(CLANG_FORMAT is None and not os.environ.get("CI"),
                    reason="clang-format is not installed (scripts/ensure-clang-format.sh)")
@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq", "fancy"])
def test_generated_files_need_no_change_by_clang_format(model: str, target: str,
                                                        tmp_path: Path) -> None:
    """Every C and C++ file in the committed .clang-format's style (the derivatives too)."""
    assert CLANG_FORMAT is not None, "CI needs clang-format (scripts/ensure-clang-format.sh)"
    files = _files(model, target, True) if model in MODELS else generate_files(
        load(ROOT / "examples/fancy/fancy.kindsl"), target, GenerateOptions())
    paths = [p for p in write_files(files, tmp_path) if p.suffix in (".c", ".h", ".cpp", ".hpp")]
    run = subprocess.run([CLANG_FORMAT, f"--style=file:{ROOT / '.clang-format'}", "--dry-run",
                          "-Werror", *map(str, paths)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[:4000]


@pytest.mark.parametrize("target", ["python", "octave"])
def test_python_and_octave_statements_are_wrapped_too(target: str) -> None:
    """The statements (not the docs): broken inside parentheses (Python) or with '...'
    (Octave) under 100 columns but where one term is longer; Python still parses."""
    files = generate_files(load(ROOT / MODELS["ur5"]), target, GenerateOptions())
    indent = " " * 12 if target == "python" else "  "
    code = [line for name, text in files.items()  # the functions' files, not the model's
            if name.endswith((".py", ".m")) and not name.endswith(("_model.m", "_check.m"))
            for line in text.splitlines()
            if line.startswith(indent) and "error(" not in line
            and not line.lstrip().startswith(("%", "#"))]
    assert not [line for line in code if len(line) > 120]
    broken = " ..." if target == "octave" else " = ("
    assert any(broken in line for line in code)
    if target == "python":
        import ast

        ast.parse(files["ur5_dynamics.py"])


def test_the_backends_readme_quotes_what_hyq_gets() -> None:
    """The style's example in src/kindsl/backends/README.md is today's output."""
    readme = (ROOT / "src/kindsl/backends/README.md").read_text()
    start = readme.index("hyq's inverse dynamics, C with `--no-pairs`")
    block = readme[readme.index("```c\n", start) + 5:readme.index("```\n", start + 60)]
    constants, section = block.split("\n\n")
    files = generate_files(load(ROOT / MODELS["hyq"]), "c", GenerateOptions(
        model_path=MODELS["hyq"], config=config_for("c", pairs=False)))
    code = files["testhyq_dynamics.c"]
    assert constants in code
    body = code[code.index("void testhyq_inverse_dynamics("):]
    assert section in body[:body.index("\n}\n")]


@cache
def _aba_code(model: str, target: str) -> str:
    """The model's forward dynamics by the ABA (its CRBA has fewer operations on both)."""
    real = _Builder.fd
    _Builder.fd = lambda self, fext=False: self._fd(fext, aba=True)  # type: ignore[method-assign]
    try:
        files = generate_files(load(ROOT / MODELS[model]), target,
                               GenerateOptions(model_path=MODELS[model]))
    finally:
        _Builder.fd = real  # type: ignore[method-assign]
    code = next(text for name, text in files.items() if name.endswith(CODE[target]))
    body = code[code.index("forward_dynamics("):]
    return body[:body.index("\n}\n")]


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_the_aba_names_its_per_link_quantities(model: str, target: str) -> None:
    """The ABA's articulated inertias (IAww_: angular block, IAwv_: coupling, IAvv_:
    linear), bias forces pAn_/pAf_ (moment, force), U = IA S (UAn_/UAf_), D, 1/D, u and
    accelerations carry their link's name across sections. Parts of a quantity with no
    name of their own (products of velocity components in the bias force, the sin/cos
    products of an inertia turned to its parent, partial sums of an inertia being added
    to its parent's) are named after it, `<quantity>_part`: no fallback name is left
    (were ur5 188, hyq 385; 70 and 135 with the hints alone)."""
    code = _aba_code(model, target)
    assert fallback_names(code) == 0
    names = {"ur5": ["IAww_wrist_2_zz", "IAwv_wrist_2_zx", "IAvv_forearm_xy", "pAn_wrist_3_x",
                     "hn_wrist_2_x", "Dinv_wrist_2", "u_wrist_2", "wd_wrist_1_z"],
             "hyq": ["IAww_LF_upperleg_zz", "IAwv_LF_upperleg_zx", "pAf_LF_upperleg_y",
                     "pAn_LF_upperleg_z", "Dinv_LF_upperleg", "u_LF_upperleg",
                     "a_LF_upperleg_y"]}[model]
    for name in names:  # p_: a pair's two lanes; _neg: the value its readers negate
        assert re.search(rf"\b(p_)?{name}(_neg)?\b", code), name


def _derivatives_apart(code: str, name: str = "_inverse_dynamics_derivatives"
                       ) -> tuple[str, str]:
    """(the C code without the functions `name` and `name`_fext (the ID derivatives'),
    those functions)."""
    rest, apart = code, ""
    while (m := re.search(rf"{name}(_fext)?\(", rest)) is not None:
        k = m.start()
        start = max(rest.rfind("\nvoid ", 0, k), rest.rfind("\nint ", 0, k)) + 1
        end = rest.index("\n}\n", k) + 3
        rest, apart = rest[:start] + rest[end:], apart + rest[start:end]
    return rest, apart


@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_the_factor_and_m_are_named_by_row_and_column(model: str) -> None:
    """L's entries L_r_c, its inverse diagonal Linv_r and M's entries M_r_c (1-based, as
    the pivots' rows), which the solve and the inverse read in sections of their own."""
    code = _code(model, "c")
    fd = code[code.index("forward_dynamics("):]
    fd = fd[:fd.index("\n}\n")]
    assert re.search(r"\bLinv_3\b", fd) and re.search(r"\bL_3_2\b", fd)
    assert re.search(r"\b(p_)?M_\d+_\d+\b", fd)


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_every_value_that_crosses_sections_is_named_after_a_quantity(model: str,
                                                                     target: str) -> None:
    """A hint's name, or what the value is part of (`<quantity>_part`), in every function:
    no name of step initials and number is left (were ur5 80, hyq 237; 150 and 649
    before the ABA's, M's and L's hints)."""
    assert fallback_names(_code(model, target)) == 0


@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_the_batch_kernels_read_like_the_c_code(model: str) -> None:
    """kindsl.compile's LANES-wide kernels (backends/python/lanes.py) and their sin/cos:
    named constants, crossing values named, no tN read outside its section, lines
    under 120 columns (were, ur5 / hyq: 516 / 1524 long literals, 80 / 362 fallback
    names, 366 / 1570 lines over 120, to 425 / 605 columns)."""
    robot, fns = _functions(model)
    text = batch_source(fns, robot, "robot")
    counts = (long_literals(text), outside_reads(text), fallback_names(text),
              long_lines(text))
    assert counts == (0, 0, 0, 0)
    assert longest_line(text) <= LIMIT  # KB_STATUS's #define and calls were 119 and 102


@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_the_id_derivatives_name_their_per_link_quantities(model: str) -> None:
    """Both derivative functions: S, Psi_d, Psi_dd, the base-frame pose, velocities,
    accelerations, the bodies' inertias, momenta, forces and BC blocks, their composites
    and the pair terms' vectors u, BC^T S, X, Y carry their link's name (hints in
    codegen/derivatives.py). What keeps a fallback name (was ur5 734, hyq 1206 for the
    two) are products and partial sums that several of those share."""
    _, code = _derivatives_apart(_code(model, "c", True))
    assert code.count("_inverse_dynamics_derivatives") == 2
    assert fallback_names(code) <= {"ur5": 240, "hyq": 320}[model]
    link = {"ur5": "forearm", "hyq": "LF_upperleg"}[model]
    for name in ("Sv", "Psidw", "Psiddv", "R", "Vw", "Ib", "Hf", "un", "wS", "IC", "BC"):
        assert re.search(rf"\b(p_)?{name}_{link}_\w+\b", code), name


@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_the_fd_derivatives_keep_their_fallback_names_few(model: str) -> None:
    """As the ID derivatives', what keeps a fallback name in the FD derivatives are their
    passes' products and partial sums (254, 696 when written)."""
    _, fd = _derivatives_apart(_code(model, "c", True), "_forward_dynamics_derivatives")
    assert len(re.findall(r"_forward_dynamics_derivatives(_fext)?\(", fd)) == 2
    assert fallback_names(fd) <= {"ur5": 260, "hyq": 700}[model]


def test_fallback_names_counts_distinct_names_outside_comments() -> None:
    text = "/* ci_a_t1 */\n x = ci_a_t1 + p_bf_b_t22 + ci_a_t1 + t3 + w_a_x;\n"
    assert fallback_names(text) == 2


def test_a_crossing_value_with_no_hint_is_named_after_what_it_is_part_of() -> None:
    """Its nearest named reader's name, `_part` (t: a term of f_b_x, which a hint names
    though it is inlined); with no named reader, the output stored from its reader (v);
    an output itself, that output (o[4])."""
    g = Graph()
    x, y = g.input("q", 0), g.input("q", 1)
    with g.section("a", "one"):
        t, v, w = x * y, x - y, x + y
    with g.section("b", "two"):
        s = t + x
        g.hint(s, "f_b_x")
        outs = (s * y, t * x, v * x, v * y, w, w * y)
    fn = Function("f", "", "", [Arg("q", 2, "")], [Output("o", 6, 1, outs, "")], g)
    code = "\n".join(f"{st.target} = {st.expr}" for sec in schedule(fn, PlainSyntax())
                     for st in sec.statements)
    assert "f_b_x_part = q[0] * q[1]" in code and "o_2_part = q[0] - q[1]" in code
    assert "o_4 = q[0] + q[1]" in code
    assert fallback_names(code) == 0  # was one_a_t1, one_a_t2, one_a_t3

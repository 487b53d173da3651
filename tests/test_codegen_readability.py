"""Generated C and C++ a person can read: names across sections, short lines, sections
that keep a link's lines together, clang-format's style (issue 18)."""

from __future__ import annotations

import re
from collections import Counter
from functools import cache

import pytest

from codegen_helpers import ROOT
from codegen_readability import long_lines, outside_reads
from kindsl import load
from kindsl.backends.common import GenerateOptions, generate_files

MODELS = {"ur5": "examples/ur5/ur5.kindsl", "hyq": "examples/hyq/test_hyq.kindsl"}
CODE = {"c": "_dynamics.c", "cpp": "_dynamics_impl.hpp"}  # where the functions' bodies are


@cache
def _files(model: str, target: str) -> dict[str, str]:
    return generate_files(load(ROOT / MODELS[model]), target,
                          GenerateOptions(model_path=MODELS[model]))


def _code(model: str, target: str) -> str:
    files = _files(model, target)
    return next(text for name, text in files.items() if name.endswith(CODE[target]))


@pytest.mark.parametrize("target", ["c", "cpp"])
@pytest.mark.parametrize("model", ["ur5", "hyq"])
def test_no_anonymous_temporary_read_outside_its_section(model: str, target: str) -> None:
    assert outside_reads(_code(model, target)) == 0


def test_values_that_cross_sections_are_named_after_link_and_quantity() -> None:
    code = _code("ur5", "c")
    # the upper arm's angular velocity, y component (negated: its readers fold the sign)
    assert "const ur5_real w_upperarm_y_neg = qd[0]*s_shoulder_lift;" in code
    assert "ww_forearm_xz = w_forearm_x*w_forearm_z;" in code  # U's and w x Iw's products


def test_counter_sees_reads_across_sections_and_functions() -> None:
    text = ("void f(void)\n{\n    /* -- a */\n    const double t1 = x;\n    y = t1;\n"
            "    /* -- b */\n    const double t2 = t1*t1;\n}\nvoid g(void)\n{\n"
            "    // -- c\n    const double t1 = 2;\n    z = t1 + t2;\n}\n")
    assert outside_reads(text) == 2  # t1 twice in b; g's t2 is not f's
    assert long_lines("x" * 121 + "\n" + "y" * 120) == 1


def _function(code: str, name: str) -> str:
    return code[code.index(f"void {name}("):].split("\n}\n", 1)[0]


def test_paired_sections_keep_both_limbs_lines_together() -> None:
    body = _function(_code("hyq", "c"), "testhyq_inverse_dynamics")
    titles = re.findall(r"/\* -- (.*) \*/", body)
    assert "forward pass, link LF_upperleg | RF_upperleg" in titles
    # one section per link and step, but where a step waits on the next joint's sin/cos
    assert max(Counter(titles).values()) <= 2 and len(titles) < 40  # was 135, 4 runs
    assert not any(t.endswith("link RF_upperleg") for t in titles)  # within the pair's

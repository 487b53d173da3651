"""Each target's function docs are written for that target: C's flat row-major arrays stay
in the C header; the C++, Python and Octave docs speak of matrices; no title is repeated."""

from __future__ import annotations

import re

import pytest

from codegen_helpers import ROOT
from kindsl import load
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.backends.config import config_for
from kindsl.codegen.functions import build_functions

# C's memory layout: wrong for Eigen matrices, NumPy arrays and Octave arrays
C_LAYOUT = ("row-major", "[16 k", "16 per frame", "[r * C + c]")


@pytest.fixture(scope="module", params=["examples/hyq/test_hyq.kindsl",
                                        "examples/fancy/fancy.kindsl"])
def generated(request: pytest.FixtureRequest) -> dict[str, dict[str, str]]:
    """target -> its files, of one floating-base and one fixed-base model."""
    robot = load(ROOT / request.param)
    fns = build_functions(robot, None)
    cpp = GenerateOptions(config=config_for("cpp", eigen_hint=""))
    return {t: generate_files(robot, t, cpp if t == "cpp" else GenerateOptions(), functions=fns)
            for t in ("c", "cpp", "python", "octave")}


def _cpp_blocks(header: str) -> list[list[str]]:
    """Each function's `///` block in the C++ header (the lines before its template)."""
    blocks, block = [], []
    for line in header.splitlines():
        if line.startswith("/// "):
            block.append(line[4:])
        else:
            if block and line.startswith("template <typename Scalar>"):
                blocks.append(block)
            block = []
    return blocks


def _text(files: dict[str, str], suffix: str) -> str:
    return "\n".join(t for n, t in sorted(files.items()) if n.endswith(suffix))


def test_cpp_header_speaks_of_eigen_matrices(generated: dict[str, dict[str, str]]) -> None:
    header = _text(generated["cpp"], "_dynamics.hpp")
    for words in C_LAYOUT:
        assert words not in header, words
    assert "poses[k]: base_T_frame of frame k (the FRAME_ constants)" in header


def test_cpp_titles_are_said_once(generated: dict[str, dict[str, str]]) -> None:
    blocks = _cpp_blocks(_text(generated["cpp"], "_dynamics.hpp"))
    assert len(blocks) > 10
    titles = [b[0].rstrip(".") for b in blocks]
    assert len(set(titles)) == len(titles), [t for t in titles if titles.count(t) > 1]
    for title, block in zip(titles, blocks, strict=True):
        core = re.sub(r"^(Transform|Jacobian) ", "", title)  # the frames' A_T_B, A_J_B
        again = [line for line in block[1:] if core in line]
        assert not again, (title, again)


def test_python_and_octave_docs_have_no_c_layout(
        generated: dict[str, dict[str, str]]) -> None:
    for target, suffix in (("python", ".py"), ("python", ".pyi"), ("octave", ".m")):
        text = _text(generated[target], suffix)
        for words in C_LAYOUT[:3]:
            assert words not in text, (target, suffix, words)


def test_c_header_keeps_its_layout(generated: dict[str, dict[str, str]]) -> None:
    header = _text(generated["c"], "_dynamics.h")
    assert "4x4 row-major base_T_frame of frame k" in header
    assert "poses[16 k .. 16 k + 15]" in header
    assert "Symmetric positive definite, row-major." in header

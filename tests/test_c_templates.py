"""The C that backends and kindsl.compile share comes from templates
(backends/templates/), not from Python strings: the M loop, the FD derivatives' solves,
the batched loops, the C++ shim and the inline sine and cosine."""

from __future__ import annotations

import inspect

from kindsl import compiled
from kindsl.backends import common, runner
from kindsl.backends.c import sincos
from kindsl.backends.common import _dot_loop_lines
from kindsl.backends.python import lanes
from kindsl.ir.function import DotLoop, Output


def test_the_python_holds_none_of_their_text() -> None:
    for module, text in ((common, "for (int dot_c"), (common, "for (int prod_r"),
                         (compiled, "KB_STATUS"),
                         (compiled, "size_t i = 0;"), (lanes, "kl_sqrt(kl_vec"),
                         (runner, 'extern "C" {'), (runner, "Eigen::Map"),
                         (sincos, "kindsl_sc2 x2;"), (sincos, "int big = 0;")):
        assert text not in inspect.getsource(module), (module.__name__, text)
    for name in ("dot_loop.c.j2", "product_loop.c.j2", "batch.c.j2", "shim.cpp.j2",
                 "sincos.c.j2"):
        assert common._snippets().get_template(name) is not None


def test_the_loop_over_two_rows() -> None:
    """Entries (a, b) of rows 0 and 2, columns as runs: row 2's 0, 1 and 3."""
    s = Output("dot_s", 3, 6, (0.0,) * 18, "")  # rows of 6: the dots' width
    f = Output("dot_f", 6, 4, (0.0,) * 24, "")
    lp = DotLoop("M", 6, ((0, 0), (0, 2), (1, 2), (3, 2)), s, f)
    lines = _dot_loop_lines(lp, "double", lambda r, c: f"M[({r}) * 10 + {c}]")
    assert lines[:5] == ["static const unsigned short dot_rows[2] = {0, 2};",
                         "static const unsigned short dot_runs[3] = {0, 1, 3};",
                         "static const unsigned short dot_lo[3] = {0, 0, 3};",
                         "static const unsigned short dot_hi[3] = {1, 2, 4};",
                         "for (int dot_c = 0; dot_c < 2; ++dot_c) {"]
    assert "            const double dot_v = (dot_s0*dot_f[dot_a] + dot_s1*dot_f[4 + dot_a] " \
           "+ dot_s2*dot_f[8 + dot_a])" in lines
    assert lines[-5:] == ["            M[(dot_a + 6) * 10 + dot_b + 6] = dot_v;",
                          "            M[(dot_b + 6) * 10 + dot_a + 6] = dot_v;",
                          "        }", "    }", "}"]

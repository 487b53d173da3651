"""forward_dynamics_derivatives' pieces (GRiD's composition, kindsl.codegen.fd_derivatives):
the solves' loop over the nonzeros of L (ProductLoop), and what its docs say of a free
base. The generated functions themselves are checked against the oracle with every other
function: C and C++ in test_codegen_backends.py, the Python modules in
test_python_api.py, Octave in test_octave.py, mimic joints in test_codegen_mimic.py."""

from __future__ import annotations

import numpy as np

from codegen_helpers import assert_close, load_model, random_state
from kindsl.algorithms.derivatives import aba_derivatives
from kindsl.algorithms.prepare import prepare
from kindsl.backends.common import _product_lines
from kindsl.ir import Graph
from kindsl.ir.function import Output, ProductLoop


def test_the_solves_skip_the_zeros_of_l() -> None:
    """L 3 x 3 with one zero below its diagonal (rows 1 and 0: separate branches); B's 3
    columns split 1 + 2 between two outputs."""
    g = Graph()
    x = g.inputs("l", 5)
    lo = Output("prod_l", 3, 3, (x[0], 0.0, 0.0, 0.0, x[1], 0.0, x[2], x[3], x[4]), "")
    inv = Output("prod_d", 3, 1, tuple(g.inputs("d", 3)), "")
    b = Output("prod_b", 3, 3, tuple(g.inputs("b", 9)), "")
    pr = ProductLoop((("x", 1), ("y", 2)), lo, inv, b)
    assert pr.nonzeros() == [(2, 0), (2, 1)]
    assert pr.packed().values == (x[2], x[3])
    assert pr.counts() == {"mul": 2 * 6 + 2 * 9, "add": 2 * 6}
    lines = _product_lines(pr, "double", lambda o, r, c: f"{o}[{r}][{c}]")
    assert lines[:5] == ["static const unsigned short prod_start[4] = {0, 0, 0, 2};",
                         "static const unsigned short prod_k[2] = {0, 1};",
                         "static const unsigned short prod_tstart[4] = {0, 1, 2, 2};",
                         "static const unsigned short prod_tk[2] = {2, 2};",
                         "static const unsigned short prod_tp[2] = {0, 1};"]
    text = "\n".join(lines)
    assert "const double prod_x = prod_l[prod_tp[prod_p]];" in text  # L^T Z = B
    assert "const double prod_x = prod_l[prod_p];" in text  # L X = Z
    assert "const double *prod_y = prod_b + 3 * prod_k[prod_p];" in text
    assert "prod_a2 -= prod_x * prod_y[2];" in text and "prod_a3" not in text
    assert "x[prod_r][prod_c] = -prod_z[prod_c];" in text
    assert "y[prod_r][prod_c] = -prod_z[1 + prod_c];" in text


def test_the_solves_skip_the_right_hand_sides_zeros() -> None:
    """Rows 1 and 2 two branches below row 0; B's column 0 nonzero in row 1 alone (an
    identity column), column 1 in rows 0 and 2. L^T Z = B spreads each column to the rows
    above (row 1: column 0, row 2: column 1, row 0 both), which saves 2 of its 10
    multiply-adds: it runs over tables of runs. L X = Z fills every row: it runs dense,
    as before (no tables)."""
    g = Graph()
    x = g.inputs("l", 5)
    lo = Output("prod_l", 3, 3, (x[0], 0.0, 0.0, x[1], x[2], 0.0, x[3], 0.0, x[4]), "")
    inv = Output("prod_d", 3, 1, tuple(g.inputs("d", 3)), "")
    b = g.inputs("b", 3)
    pr = ProductLoop((("x", 2),), lo, inv,
                     Output("prod_b", 3, 2, (0.0, b[0], b[1], 0.0, 0.0, b[2]), ""))
    assert pr.active() == ([0b11, 0b01, 0b10], [0b11] * 3)
    assert pr.counts() == {"mul": 8 + 4 + 6, "add": 8}
    text = "\n".join(_product_lines(pr, "double", lambda o, r, c: f"{o}[{r}][{c}]"))
    assert "static const unsigned short prod_tustart[4] = {0, 1, 2, 3};" in text
    assert "static const unsigned short prod_tulo[3] = {0, 0, 1};" in text
    assert "static const unsigned short prod_tuhi[3] = {2, 1, 2};" in text
    assert "for (int prod_u = prod_tustart[prod_r];" in text and "prod_ustart" not in text
    assert "if (prod_c + 1 <= prod_e) {" in text and "prod_c + 4" not in text


def test_gravity_moves_only_a_free_base_linear_acceleration() -> None:
    """What the generated docs say of Pinocchio's free-flyer orientation columns: the
    oracle's dqdd_dgravity is the identity's columns 3-5 (gravity is a base
    acceleration: the free-floating robot falls with it)."""
    robot = load_model("tree-floating")
    st = random_state(robot, 4)
    d = aba_derivatives(prepare(robot), st["q"], st["qd"], st["tau"], st["gravity"], None,
                        st["base_velocity"])
    assert_close(d.dqdd_dgravity, np.eye(6 + robot.dof)[:, 3:6], "dqdd_dgravity", 1e-12)

"""Where inverse_dynamics_derivatives' operations are (ir.counts.section_counts over
the sections codegen/derivatives.py traces), and the closed forms that cut them,
each checked against the oracle (test_codegen_id_derivatives.check_traced)."""

from __future__ import annotations

from kindsl.bench.robots import resolve
from kindsl.codegen.functions import _Builder, coupling_for
from kindsl.ir.counts import op_counts, section_counts
from test_codegen_id_derivatives import check_traced

FORWARD = "derivatives: forward pass"


def test_sections_add_up_to_the_total() -> None:
    robot = resolve("ur5").robot
    fn = _Builder(robot, coupling_for(robot)).id_derivatives()
    per = section_counts(fn.graph, fn.roots())
    assert sum(per.values()) == op_counts(fn.graph, fn.roots())["total"]
    assert {step for _, step in per} >= {FORWARD, "derivatives: composites",
                                         "derivatives: joint terms", "derivatives: pair terms"}


def test_a_point_mass_link_in_closed_form() -> None:
    """panda's fingers (prismatic leaves: regrouped, a point mass at the link's origin):
    body, momentum, force and BC block from the point's velocity and acceleration. The
    right finger's forward pass is that alone (its kinematics shared with the left's):
    117 operations, 215 in the general form (a rotated, moved inertia applied)."""
    robot = resolve("panda").robot
    fn = _Builder(robot, coupling_for(robot)).id_derivatives()
    assert section_counts(fn.graph, fn.roots())[("panda_rightfinger", FORWARD)] < 150
    check_traced(robot)

"""Where inverse_dynamics_derivatives' operations are (ir.counts.section_counts over
the sections codegen/derivatives.py traces), and the closed forms that cut them,
each checked against the oracle (test_codegen_id_derivatives.check_traced)."""

from __future__ import annotations

from typing import Any

import numpy as np

from kindsl.bench.robots import resolve
from kindsl.codegen.derivatives import _moving_body, _point_mass
from kindsl.codegen.functions import _Builder, coupling_for
from kindsl.codegen.inertia import Body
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


def test_the_point_mass_closed_form_equals_the_general_path() -> None:
    """_point_mass (the closed form) gives the body, momentum, force and BC block of the
    general path (the point's zero inertia rotated, moved to r and applied:
    _moving_body), to rounding, at random values."""
    rng = np.random.default_rng(3)
    zeros = (0.0, 0.0, 0.0)
    for _ in range(20):
        m = float(rng.uniform(0.1, 3.0))
        r, w, vl, wd, al = (tuple(float(x) for x in rng.normal(size=3)) for _ in range(5))
        rot = tuple(tuple(float(x) for x in row) for row in np.linalg.qr(rng.normal(
            size=(3, 3)))[0])
        body = Body(m, zeros, (zeros, zeros, zeros)).rotated(rot).translated(r)  # type: ignore[arg-type]
        general = _moving_body(body, (w, vl), (wd, al))  # type: ignore[arg-type]
        closed = _point_mass(m, r, (w, vl), (wd, al))  # type: ignore[arg-type]
        for got, want in zip(closed, general, strict=True):
            assert np.allclose(_flat(got), _flat(want), rtol=1e-12, atol=1e-12)


def _flat(x: Any) -> list[float]:
    """The numbers of a Body or of nested tuples, in order."""
    if isinstance(x, Body):
        return [x.mass, *_flat(x.h), *_flat(x.tensor)]
    if isinstance(x, tuple | list):
        return [y for item in x for y in _flat(item)]
    return [float(x)]

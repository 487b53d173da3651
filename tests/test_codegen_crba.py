"""Both traced CRBA forms (forces carried up link by link, or dotted in base coordinates)
give the same M on random trees, fixed and floating, with prismatic joints; the generator
keeps the one with fewer operations."""

from __future__ import annotations

import numpy as np
import pytest

from kindsl.codegen.dynamics import joint_space_inertia, joint_space_inertia_base
from kindsl.codegen.functions import _Builder, build_functions
from kindsl.ir import op_counts
from kindsl.model.random_tree import random_tree


@pytest.mark.parametrize(("seed", "branching", "floating"),
                         [(1, 0.0, False), (2, 0.4, False), (3, 0.3, True), (4, 0.0, True)])
def test_base_frame_crba_equals_the_local_one(seed: int, branching: float,
                                              floating: bool) -> None:
    robot = random_tree(9, seed=seed, branching=branching, prismatic=0.3, floating=floating,
                        user_frames=0)
    b = _Builder(robot)
    q = list(np.random.default_rng(seed).uniform(-2, 2, robot.dof))
    mats, counts = [], []
    for crba in (joint_space_inertia, joint_space_inertia_base):
        g, sm = b.start()
        _, st = b.state(g, ["q"])
        flat = [x for row in crba(sm, st.q, robot.floating) for x in row]
        counts.append(op_counts(g, flat)["total"])
        mats.append(np.array(g.evaluate(flat, {"q": q}), dtype=float))
    scale = np.max(np.abs(mats[0]))
    assert np.max(np.abs(mats[0] - mats[1])) <= 1e-12 * scale
    fn = next(f for f in build_functions(robot, []) if f.name == "joint_space_inertia")
    assert fn.counts["total"] == min(counts)

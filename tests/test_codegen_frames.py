"""The link frames the dynamics choose (origins slid along, axes turned about the joint
axes) change no joint-space result and make the joint rotations sparse."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from kindsl.codegen import frames as frames_mod
from kindsl.codegen.aba import forward_dynamics_aba
from kindsl.codegen.dynamics import inverse_dynamics, joint_space_inertia
from kindsl.codegen.frames import LinkFrames, choose_frames, reframed_for_dynamics
from kindsl.codegen.functions import _Builder
from kindsl.codegen.symbolic import SymModel, sym_model
from kindsl.ir import Graph
from kindsl.model import Robot
from kindsl.model.random_tree import random_tree

TREES = [(1, 0.0, False), (2, 0.4, False), (3, 0.3, True), (4, 0.0, True)]


def _traced(robot: Robot, frames: LinkFrames | None, algo: str, seed: int) -> np.ndarray:
    """One algorithm traced over the model in `frames` (None: the model's own frames),
    evaluated on a random state."""
    b = _Builder(robot)
    g = Graph()
    sm: SymModel = sym_model(robot, g)
    if frames is not None:
        sm = reframed_for_dynamics(sm, frames)
    names = ["q", "qd", "qdd", "tau", "gravity", "f_ext"]
    if robot.floating:
        names += ["base_v", "base_a"]
    _, st = b.state(g, names)
    rng = np.random.default_rng(seed)
    values = {nm: list(rng.uniform(-2, 2, b.arg(Graph(), nm)[0].size)) for nm in names}
    out: list[Any]
    if algo == "id":
        wrench, tau = inverse_dynamics(sm, st)
        out = [*wrench, *tau] if robot.floating else tau
    elif algo == "m":
        out = [x for row in joint_space_inertia(sm, st.q, robot.floating) for x in row]
    else:
        base_a, qdd = forward_dynamics_aba(sm, st.q, st.qd, st.tau,  # type: ignore[attr-defined]
                                           st.gravity, st.base_v if robot.floating else None,
                                           st.fext)
        out = [*base_a, *qdd]
    return np.array(g.evaluate(out, values), dtype=float)


@pytest.mark.parametrize(("seed", "branching", "floating"), TREES)
@pytest.mark.parametrize("algo", ["id", "m", "fd"])
def test_chosen_frames_change_no_joint_space_result(seed: int, branching: float,
                                                    floating: bool, algo: str) -> None:
    robot = random_tree(8, seed=seed, branching=branching, prismatic=0.3, floating=floating,
                        user_frames=0)
    raw = sym_model(robot, Graph())
    # the turns whether or not they pay for inverse dynamics (choose_frames may drop them)
    frames = frames_mod._search_shifts(raw, frames_mod._dh_turns(raw))
    assert any(frames.turn) and any(frames.shift), "nothing moved: the test checks nothing"
    want = _traced(robot, None, algo, seed)
    got = _traced(robot, frames, algo, seed)
    scale = max(1.0, float(np.max(np.abs(want))))
    assert np.max(np.abs(got - want)) <= 1e-10 * scale


def _nonzeros(sm: SymModel) -> int:
    return sum(x != 0.0 for jd in sm.joints for row in jd.rot for x in row)


def test_turned_chain_joints_rotate_about_x_only() -> None:
    """Turned for its child, a chain link sees the child's axis in its yz plane: the
    joint's constant rotation is Rx(alpha), the rest of it an offset of the angle."""
    robot = random_tree(12, seed=5, branching=0.0, prismatic=0.0, user_frames=0)
    frames = choose_frames(robot, _Builder(robot)._id_count)
    raw = sym_model(robot, Graph())
    sm = reframed_for_dynamics(raw, frames)
    rx = [i for i, jd in enumerate(sm.joints) if jd.rot[0] in ((1.0, 0.0, 0.0), (-1.0, 0.0, 0.0))
          and jd.rot[1][0] == jd.rot[2][0] == 0.0]
    # every joint but the first (the base keeps its frame) has its parent turned for it
    assert len(rx) >= robot.dof - 2, rx
    assert _nonzeros(sm) < _nonzeros(raw)
    assert any(jd.zoff != (1.0, 0.0) for jd in sm.joints)


def test_turns_pay_or_are_dropped() -> None:
    """The turns are kept only where inverse dynamics gets fewer operations."""
    for seed in (1, 2, 3):
        robot = random_tree(10, seed=seed, branching=0.3, user_frames=0)
        b = _Builder(robot)
        frames = choose_frames(robot, b._id_count)
        unturned = LinkFrames(frames.shift, (0.0,) * (robot.dof + 1))
        assert b._id_count(frames) <= b._id_count(unturned)


@pytest.mark.parametrize(("seed", "branching", "floating"), TREES)
def test_traced_aba_inverts_traced_rnea(seed: int, branching: float, floating: bool) -> None:
    """ID(q, qd, FD(q, qd, tau)) = tau with external forces (and, floating, no wrench on
    the base), both traced over the chosen frames: the articulated-body code is checked
    on its own, whichever forward dynamics the generator keeps."""
    robot = random_tree(8, seed=seed, branching=branching, prismatic=0.3, floating=floating,
                        user_frames=0)
    b = _Builder(robot)
    g, sm = b.start()
    names = ["q", "qd", "tau", "gravity", "f_ext", *(["base_v"] if floating else [])]
    _, st = b.state(g, names)
    tau = st.tau  # type: ignore[attr-defined]
    base_a, qdd = forward_dynamics_aba(sm, st.q, st.qd, tau, st.gravity, st.base_v, st.fext)
    st.qdd = qdd
    if floating:
        st.base_a = base_a
    wrench, tau2 = inverse_dynamics(sm, st)
    rng = np.random.default_rng(seed)
    values = {nm: list(rng.uniform(-2, 2, b.arg(Graph(), nm)[0].size)) for nm in names}
    got = np.array(g.evaluate([*tau2, *(wrench if floating else [])], values), dtype=float)
    want = np.array([*values["tau"], *([0.0] * 6 if floating else [])])
    assert np.max(np.abs(got - want)) <= 1e-9 * max(1.0, float(np.max(np.abs(want))))


def _leaf_turned(robot: Robot) -> tuple[LinkFrames, LinkFrames]:
    """The frames the generator uses (choose_frames'), and the same with every leaf's
    turn undone."""
    builder = _Builder(robot)
    builder.start()
    frames = builder._frames
    assert frames is not None
    parents = {jd.parent for jd in sym_model(robot, Graph()).joints}
    plain = LinkFrames(frames.shift, tuple(t if link in parents else 0.0
                                           for link, t in enumerate(frames.turn)))
    return frames, plain


@pytest.mark.parametrize(("seed", "dof"), [(1, 10), (2, 10), (6, 10), (3, 20)])
def test_leaf_turns_pay_and_change_no_result(seed: int, dof: int) -> None:
    """A leaf turned about its axis to zero one of its inertial parameters: kept only for
    fewer operations in inverse dynamics and none more in M, and no joint-space result
    moves (20 joints: past the exhaustive search, still turned)."""
    robot = random_tree(dof, seed=seed, branching=0.3, user_frames=0)
    b = _Builder(robot)
    frames, plain = _leaf_turned(robot)
    assert b._id_count(frames) <= b._id_count(plain)
    assert b._m_count(frames) <= b._m_count(plain)
    for algo in ("id", "m", "fd"):
        want = _traced(robot, None, algo, seed)
        got = _traced(robot, frames, algo, seed)
        assert np.max(np.abs(got - want)) <= 1e-10 * max(1.0, float(np.max(np.abs(want))))


def test_some_leaf_turn_pays() -> None:
    """The leaf turns find something on random trees (else the test above checks little)."""
    paid = 0
    for seed in (1, 2, 6):
        robot = random_tree(10, seed=seed, branching=0.3, user_frames=0)
        frames, plain = _leaf_turned(robot)
        b = _Builder(robot)
        paid += b._id_count(frames) < b._id_count(plain)
    assert paid >= 1


def test_leaf_turns_up_to_a_size() -> None:
    """Past leaf_turns_up_to joints no leaf is turned (their counts would slow generation)."""
    robot = random_tree(20, seed=3, branching=0.3, user_frames=0)
    b = _Builder(robot)
    turned = choose_frames(robot, b._id_count, guard=b._m_count)
    capped = choose_frames(robot, b._id_count, guard=b._m_count, leaf_turns_up_to=19)
    parents = {jd.parent for jd in sym_model(robot, Graph()).joints}
    leaves = [k for k in range(1, robot.dof + 1) if k not in parents]
    assert any(turned.turn[k] != capped.turn[k] for k in leaves)
    assert b._id_count(turned) < b._id_count(capped)

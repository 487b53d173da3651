"""Mirrored limbs two at a time (kindsl.ir.pairs): which links pair, that the C and C++
code then pairs most of a legged robot's work, that it gives the very bits of scalar code,
and that pairs which would need each other first are split."""

from __future__ import annotations

import subprocess
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from codegen_helpers import STRICT, PlainSyntax, load_model, random_state, requests_for
from kindsl.backends import runner
from kindsl.backends.common import generate_files, write_files
from kindsl.backends.eigen import eigen_include
from kindsl.codegen import frames as frames_mod
from kindsl.codegen.frames import LinkFrames, reframed_for_dynamics
from kindsl.codegen.functions import Request, _Builder, build_functions
from kindsl.codegen.inertia import Body
from kindsl.codegen.symbolic import sym_model
from kindsl.ir.function import Function, Output
from kindsl.ir.graph import Graph
from kindsl.ir.pairs import Pair, pair_nodes
from kindsl.ir.schedule import schedule
from kindsl.loader import LoadOptions, load
from kindsl.model import Robot
from kindsl.model.mirror import link_pairs
from urdf_helpers import erd


@cache
def _model(key: str) -> tuple[Robot, tuple[Request, ...]]:
    """One robot object a key: runner.compile_library's builds are by robot, so hyq's four
    algorithms share its five."""
    robot = load_model(key)
    return robot, tuple(requests_for(key, robot))


def test_legs_and_arms_pair_with_their_mirrors() -> None:
    hyq = load_model("hyq")
    pairs = link_pairs(hyq)
    legs = {lk.name for lk in hyq.links[1:]}
    assert set(pairs) | set(pairs.values()) == legs  # 4 legs of 3 links: two pairs of legs
    assert len(pairs) == 6
    for a, b in pairs.items():
        assert a[:2] != b[:2]  # another leg
        assert a[2:] == b[2:]  # the same link of it
    talos = load(erd("talos_data/robots/talos_reduced.urdf"), LoadOptions(floating_base=True))
    tp = link_pairs(talos)
    assert tp["leg_left_1_link"] == "leg_right_1_link"
    assert tp["arm_left_7_link"] == "arm_right_7_link"
    assert all(a.replace("left", "right") == b for a, b in tp.items())


def test_most_of_hyq_inverse_dynamics_is_paired() -> None:
    robot = load_model("hyq")
    fn = next(f for f in build_functions(robot, []) if f.name == "inverse_dynamics")
    pairs = pair_nodes(fn, link_pairs(robot))
    g = fn.graph
    work = [i for i in g.reachable(fn.roots()) if g.op[i] not in ("const", "in")]
    assert 2 * len(pairs) > 0.75 * len(work)  # 80% here
    for u, p in pairs.items():
        assert g.op[u] == g.op[p.partner] or {g.op[u], g.op[p.partner]} == {"add", "sub"}
        assert p.flip == (g.op[u] != g.op[p.partner])
    files = generate_files(robot, "cpp", functions=[fn])
    impl = next(text for name, text in files.items() if name.endswith("_impl.hpp"))
    assert impl.count("const KPair ") > 300
    c = generate_files(robot, "c", functions=[fn])
    assert next(t for n, t in c.items() if n.endswith(".c")).count("const kindsl_pair ") > 300


@pytest.mark.parametrize("backend", ["c", "cpp"])
def test_the_portable_pairs_build_strictly_at_O2(backend: str, tmp_path: Path) -> None:
    """The fallback of the paired code (KINDSL_NO_VECTORS), -O2 with -Werror: the bits tests
    above build at -O0, and test_codegen_backends' -O2 builds take the vectors."""
    robot = load_model("hyq")
    fn = next(f for f in build_functions(robot, []) if f.name == "inverse_dynamics")
    files = generate_files(robot, backend, functions=[fn])
    write_files(files, tmp_path)
    src = next(n for n in files if n.endswith(".c" if backend == "c" else ".cpp")
               and not n.startswith(("example", "selftest")))
    compiler = ["gcc", "-std=c99"] if backend == "c" else \
        ["g++", "-std=c++17", f"-I{eigen_include()}"]
    subprocess.run([*compiler, "-O2", *STRICT, "-DKINDSL_NO_VECTORS", "-c", src, "-o", "x.o"],
                   cwd=tmp_path, check=True, capture_output=True)


def test_branches_of_other_shapes_pair_while_their_joints_agree() -> None:
    """A random tree's sibling branches differ in shape; their first links still pair."""
    for key in ("tree-fixed", "tree-floating"):
        robot = load_model(key)
        pairs = link_pairs(robot)
        assert pairs, key
        kind = {j.child: j.kind for j in robot.joints}
        for a, b in pairs.items():
            assert kind[a] == kind[b]
            assert robot.parent(a) == robot.parent(b) or pairs.get(robot.parent(a) or "") \
                == robot.parent(b)


@pytest.mark.parametrize("key,algo", [("hyq", a) for a in ("id", "fd", "jsim", "fk")]
                         + [("tree-floating", "id"), ("tree-fixed", "fd")])
def test_pairs_give_the_bits_of_scalar_code(key: str, algo: str) -> None:
    """IEEE operations lane by lane are the scalar ones: equal, not merely close, in C and
    C++, with vectors and with the portable fallback (KINDSL_NO_VECTORS). At -O0: 13x less
    gcc than -O2 and the same bits (x86-64 gcc contracts no FMA without -march; checked
    2026-12-18); the paired code at -O2: test_codegen_backends' builds."""
    robot, reqs = _model(key)
    for seed in range(2):
        st = random_state(robot, seed)
        scalar = runner.evaluate(robot, algo, st, None, "c", reqs, "-O0", STRICT, pairs=False)
        for backend in ("c", "cpp"):
            for flags in (STRICT, (*STRICT, "-DKINDSL_NO_VECTORS")):
                got = runner.evaluate(robot, algo, st, None, backend, reqs, "-O0", flags)
                assert got.keys() == scalar.keys()
                for k in scalar:
                    assert np.array_equal(np.asarray(got[k]), np.asarray(scalar[k])), \
                        (algo, backend, flags, k)


class _Syntax(PlainSyntax):
    def pack(self, a: str, b: str) -> str:
        return f"P({a}, {b})"

    def lane(self, name: str, k: int) -> str:
        return f"{name}.{k}"

    def pair_op(self, op: str, a: str, b: str | None) -> str:
        return f"-{a}" if b is None else f"{a} {op} {b}"


def test_pairs_that_need_each_other_are_split() -> None:
    g = Graph()
    x, y, z = g.inputs("x", 3)
    with g.section("a", "step"):
        u = x * y
    with g.section("b", "step"):
        v = u * z  # lane 1 needs lane 0: no pair can hold both
        w = x * z
    with g.section("a", "step"):
        t = y * z
    fn = Function("f", "", "", [], [Output("out", 3, 1, (v, w, t), "")], g)
    assert isinstance(u, type(v)) and isinstance(v, type(u))
    bad = {u.i: Pair(v.i, ((x.i, u.i), (y.i, z.i)))}  # type: ignore[union-attr]
    good = {t.i: Pair(w.i, ((y.i, x.i), (z.i, z.i)))}  # type: ignore[union-attr]
    text = [st for sec in schedule(fn, _Syntax(), pairs={**bad, **good}) for st in sec.statements]
    kinds = [st.kind for st in text]
    assert kinds.count("pair") == 1  # t and w, as one
    pair = next(st for st in text if st.kind == "pair")
    assert pair.expr == "P(x[1], x[0]) mul P(x[2], x[2])"
    stores = {st.index: st.expr for st in text if st.kind == "store"}
    assert stores[1] == f"{pair.target}.1" and stores[2] == f"{pair.target}.0"


def _zeros(bd: Body) -> list[bool]:
    h, t = bd.h, bd.tensor
    return [v == 0.0 for v in (*h, *(x for row in t for x in row))]


def _offset_sign(zoff: tuple[float, float]) -> float:
    co, so = zoff
    return float(np.sign(np.arctan2(so, co))) if co * so != 0.0 else 0.0


@pytest.mark.parametrize("urdf", ["hyq_description/robots/hyq_no_sensors.urdf",
                                  "talos_data/robots/talos_reduced.urdf"])
def test_mirrored_leaves_turn_alike_and_keep_their_pairs(urdf: str) -> None:
    """A mirrored limb's leaf is turned (kindsl.codegen.frames leaf turns) with its
    mirror: the same inertial parameters zero, joint angle offsets of one sign, so the
    two limbs keep one shape; turned one by one they lost more pairs than operations."""
    robot = load(erd(urdf), LoadOptions(floating_base=True))
    builder = _Builder(robot)
    builder.start()
    frames = builder._frames
    assert frames is not None
    raw = sym_model(robot, Graph())
    sm = reframed_for_dynamics(raw, frames)
    mirrored = [grp for grp in frames_mod._leaf_groups(raw) if len(grp) == 2]
    assert mirrored
    for x, y in mirrored:
        assert _zeros(sm.bodies[x]) == _zeros(sm.bodies[y])
        assert _offset_sign(sm.joints[x - 1].zoff) == _offset_sign(sm.joints[y - 1].zoff)
    parents = {jd.parent for jd in raw.joints}
    plain = LinkFrames(frames.shift, tuple(t if k in parents else 0.0
                                           for k, t in enumerate(frames.turn)))
    counts = []
    for fr in (frames, plain):
        b = _Builder(robot)
        b._frames = fr
        fn = b.id_floating()
        counts.append((fn.counts["total"], len(pair_nodes(fn, link_pairs(robot)))))
    (ops, pairs), (ops0, pairs0) = counts
    assert ops < ops0, "no leaf turned: the test checks nothing"
    assert pairs0 - pairs < ops0 - ops

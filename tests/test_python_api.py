"""kindsl.compile (cffi extension) and the pure-NumPy module agree with the reference
algorithms to 1e-9 relative, for one state and for batches, on the example models and
random trees; bad shapes and dtypes fail with a message naming the argument."""

from __future__ import annotations

import inspect
from types import ModuleType
from typing import Any

import numpy as np
import pytest

import kindsl
from codegen_helpers import DERIVATIVE_KEYS, assert_close, load_model, requests_for
from generated_reference import random_inputs, reference
from kindsl.algorithms.state import KEYS as JSON_KEYS
from kindsl.model import Robot

KEYS = ["ur5", "hyq", "fancy", "hya", "tree-fixed", "tree-floating"]
BACKENDS = ["c", "python"]


@pytest.fixture(scope="session")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Any:
    return tmp_path_factory.mktemp("kindsl-python-cache")


@pytest.fixture(scope="module", params=[(k, b) for k in KEYS for b in BACKENDS],
                ids=lambda p: f"{p[0]}-{p[1]}")
def built(request: pytest.FixtureRequest, cache: Any) -> tuple[Robot, ModuleType]:
    key, backend = request.param
    robot = load_model(key)
    # the derivative functions (opt-in) in for DERIVATIVE_KEYS: checked with every other one;
    # -O0: values only are compared, and tree-floating's build takes a tenth of -O1's gcc
    mod = kindsl.compile(robot, requests=few_requests(key, robot), defaults=False, backend=backend,
                         derivatives=key in DERIVATIVE_KEYS, cache=cache, opt="-O0")
    return robot, mod


def few_requests(key: str, robot: Robot) -> list[Any]:
    """A few transforms and Jacobians (the last ones asked: .dtdsl files and the trees'
    across branches): the bindings are the same for all, and compiling all takes long."""
    reqs = requests_for(key, robot)
    return [r for r in reqs if r.kind == "transform"][-3:] + \
        [r for r in reqs if r.kind == "jacobian"][-3:]


def frames_of(mod: ModuleType) -> dict[str, tuple[str, str]]:
    return {name: ab for table in (mod.TRANSFORMS, mod.JACOBIANS) for ab, name in table.items()}


def arg_names(fn: Any) -> list[str]:
    return [k for k in inspect.signature(fn).parameters if k != "out"]


def call(fn: Any, x: dict[str, np.ndarray]) -> tuple[np.ndarray, ...]:
    """Required arguments by position, the optional ones by keyword."""
    sig = {k: v for k, v in inspect.signature(fn).parameters.items() if k != "out"}
    pos = [x[n] for n, p in sig.items() if p.kind is p.POSITIONAL_OR_KEYWORD]
    kw = {n: x[n] for n, p in sig.items() if p.kind is p.KEYWORD_ONLY}
    out = fn(*pos, **kw)
    return out if isinstance(out, tuple) else (out,)


def test_every_function_one_state(built: tuple[Robot, ModuleType]) -> None:
    robot, mod = built
    rng = np.random.default_rng(1)
    frames = frames_of(mod)
    assert len(mod.FUNCTIONS) >= 10
    for name in mod.FUNCTIONS:
        fn = getattr(mod, name)
        x = random_inputs(robot, arg_names(fn), rng)
        got = call(fn, x)
        want = reference(robot, name, x, frames)
        assert len(got) == len(want), name
        for k, (a, b) in enumerate(zip(got, want, strict=True)):
            assert a.dtype == np.float64 and a.shape == np.shape(b), (name, k, a.shape)
            assert a.flags.c_contiguous, name
            assert_close(a, b, f"{name}[{k}]")


def test_argument_names_are_the_json_keys(built: tuple[Robot, ModuleType]) -> None:
    """One name per input in `kindsl eval`'s JSON and in Python (base_velocity, not
    base_v), in the signatures and the docstrings alike."""
    robot, mod = built
    for name in mod.FUNCTIONS:
        fn = getattr(mod, name)
        assert set(arg_names(fn)) - {"params"} <= set(JSON_KEYS), name
        assert "base_v " not in (fn.__doc__ or "") and "base_a " not in (fn.__doc__ or "")
    if robot.floating:
        assert "base_velocity" in arg_names(mod.forward_dynamics)
        assert "base_acceleration" in arg_names(mod.inverse_dynamics)


def test_every_function_batched(built: tuple[Robot, ModuleType]) -> None:
    """N x size arrays, with gravity (when taken) one state shared by the batch."""
    robot, mod = built
    rng = np.random.default_rng(2)
    frames = frames_of(mod)
    count = 4
    for name in mod.FUNCTIONS:
        fn = getattr(mod, name)
        names = arg_names(fn)
        x = random_inputs(robot, names, rng, (count,))
        if "gravity" in x:
            x["gravity"] = x["gravity"][0]
        got = call(fn, x)
        for i in range(count):
            xi = {k: (v if k == "gravity" else v[i]) for k, v in x.items()}
            want = reference(robot, name, xi, frames)
            for k, (a, b) in enumerate(zip(got, want, strict=True)):
                assert a.shape == (count, *np.shape(b)) and a.flags.c_contiguous, name
                assert_close(a[i], b, f"{name}[{k}] state {i}")


def test_batch_shapes(built: tuple[Robot, ModuleType]) -> None:
    """Any leading shape, and an empty batch."""
    robot, mod = built
    n, nv = robot.dof, mod.NV
    q = np.random.default_rng(3).uniform(-1, 1, (2, 3, n))
    m = mod.joint_space_inertia(q)
    assert m.shape == (2, 3, nv, nv)
    assert_close(m[1, 2], mod.joint_space_inertia(q[1, 2]), "M of a 2 x 3 batch")
    assert mod.joint_space_inertia(np.zeros((0, n))).shape == (0, nv, nv)
    assert mod.mass_matrix is mod.joint_space_inertia  # the name in the issue and elsewhere
    assert mod.forward_kinematics(q[0]).shape == (3, len(mod.FRAMES), 4, 4)
    # lists and integer arrays are converted; a strided view is copied
    assert_close(mod.joint_space_inertia(list(q[0, 0])), m[0, 0], "list input")
    assert_close(mod.joint_space_inertia(np.zeros(n, dtype=int)),
                 mod.joint_space_inertia(np.zeros(n)), "int input")
    wide = np.zeros((3, 2 * n))
    wide[:, ::2] = q[0]
    assert_close(mod.joint_space_inertia(wide[:, ::2]), m[0], "strided input")


def test_bad_shapes_and_dtypes(built: tuple[Robot, ModuleType]) -> None:
    robot, mod = built
    n = robot.dof
    with pytest.raises(ValueError, match=rf"joint_space_inertia: argument 'q' has shape "
                                         rf"\({n + 1},\), expected \({n},\) or \(N, {n}\)"):
        mod.joint_space_inertia(np.zeros(n + 1))
    with pytest.raises(ValueError, match=r"argument 'gravity' has shape \(2,\), expected \(3,\)"):
        mod.gravity_terms(np.zeros(n), gravity=np.zeros(2))
    with pytest.raises(ValueError, match="argument 'qd' has batch shape"):
        mod.coriolis_terms(np.zeros((3, n)), np.zeros((4, n)))
    with pytest.raises(TypeError, match=r"argument 'q' must hold real numbers .* complex128"):
        mod.joint_space_inertia(np.zeros(n, dtype=complex))
    with pytest.raises(TypeError, match="argument 'q' must hold real numbers"):
        mod.joint_space_inertia(["a"] * n)


def test_preallocated_outputs(built: tuple[Robot, ModuleType]) -> None:
    robot, mod = built
    n, nv = robot.dof, mod.NV
    q = np.random.default_rng(6).uniform(-1, 1, (4, n))
    m = np.full((4, nv, nv), np.nan)
    assert mod.joint_space_inertia(q, out=m) is m
    assert_close(m, mod.joint_space_inertia(q), "out=")
    kw = {"base_velocity": np.zeros(6), "base_acceleration": np.zeros(6)} if robot.floating else {}
    fresh = mod.inverse_dynamics(q, q, q, **kw)
    fresh = fresh if isinstance(fresh, tuple) else (fresh,)
    outs = tuple(np.empty_like(a) for a in fresh)
    got = mod.inverse_dynamics(q, q, q, out=outs if len(outs) > 1 else outs[0], **kw)
    for a, b, c in zip(got if len(outs) > 1 else (got,), outs, fresh, strict=True):
        assert a is b
        assert_close(a, c, "out= tuple")
    with pytest.raises(ValueError, match=rf"'out' must be a writeable C-contiguous float64 "
                                         rf"array of shape \(4, {nv}, {nv}\), got shape"):
        mod.joint_space_inertia(q, out=np.empty((4, nv, nv), dtype=np.float32))
    store = np.zeros(4 * nv * nv)  # an input inside the output: refused
    with pytest.raises(ValueError, match="'out' overlaps an input"):
        mod.joint_space_inertia(store[:4 * n].reshape(4, n), out=store.reshape(4, nv, nv))
    # one state: the same contract
    one = np.full((nv, nv), np.nan)
    assert mod.joint_space_inertia(q[1], out=one) is one
    assert np.array_equal(one, mod.joint_space_inertia(q[1]))
    with pytest.raises(ValueError, match=rf"array of shape \({nv}, {nv}\), got shape"):
        mod.joint_space_inertia(q[1], out=np.empty((4, nv, nv)))
    with pytest.raises(ValueError, match="'out' overlaps an input"):
        mod.joint_space_inertia(store[:n], out=store[:nv * nv].reshape(nv, nv))


def test_transform_and_jacobian_by_frame_names(built: tuple[Robot, ModuleType]) -> None:
    robot, mod = built
    q = np.random.default_rng(4).uniform(-1, 1, robot.dof)
    (a, b), name = next(iter(mod.TRANSFORMS.items()))
    assert_close(mod.transform(a, b, q), getattr(mod, name)(q), "transform by names")
    (a, b), name = next(iter(mod.JACOBIANS.items()))
    assert_close(mod.jacobian(a, b, q), getattr(mod, name)(q), "jacobian by names")
    with pytest.raises(KeyError, match="no generated transform"):
        mod.transform("nope", b, q)


def test_docstrings(built: tuple[Robot, ModuleType]) -> None:
    _, mod = built
    for name in mod.FUNCTIONS:
        doc = getattr(mod, name).__doc__
        assert doc and "Arguments" in doc and "Returns" in doc and "operations" in doc, name
        for arg in arg_names(getattr(mod, name)):
            assert f"    {arg} (" in doc or f"    {arg}: " in doc, (name, arg)


def test_params_forms(cache: Any) -> None:
    """fancy's runtime parameters: by name, as an array, per state in a batch."""
    robot = load_model("fancy")
    mod = kindsl.compile(robot, opt="-O1", cache=cache)
    assert tuple(p.name for p in robot.params) == mod.PARAMS and mod.PARAMS
    n = robot.dof
    rng = np.random.default_rng(5)
    q = rng.uniform(-1, 1, (3, n))
    defaults = np.array(mod.PARAM_DEFAULTS)
    values = defaults * (1.0 + rng.uniform(-0.2, 0.2, (3, defaults.size)))
    by_row = mod.joint_space_inertia(q, params=values)
    for i in range(3):
        want = reference(robot, "joint_space_inertia", {"q": q[i], "params": values[i]}, {})[0]
        assert_close(by_row[i], want, f"batched params, state {i}")
    first = mod.PARAMS[0]
    named = mod.joint_space_inertia(q[0], params={first: values[0, 0]})
    arr = defaults.copy()
    arr[0] = values[0, 0]
    assert_close(named, mod.joint_space_inertia(q[0], params=arr), "params by name")
    assert_close(mod.joint_space_inertia(q[0]), mod.joint_space_inertia(q[0], params=defaults),
                 "default params")
    with pytest.raises(ValueError, match="unknown parameter 'nope'"):
        mod.joint_space_inertia(q[0], params={"nope": 1.0})
    with pytest.raises(ValueError, match="argument 'params' has shape"):
        mod.joint_space_inertia(q[0], params=np.zeros(defaults.size + 1))


def test_coupled_mimic_joints(cache: Any) -> None:
    """A URDF with a mimic joint, loaded coupled: functions of the independent coordinates."""
    from kindsl.algorithms import evaluate
    from kindsl.bench.robots import erd_robots_dir
    from kindsl.loader import LoadOptions

    path = erd_robots_dir() / "panda_description" / "urdf" / "panda.urdf"
    robot = kindsl.load(path, LoadOptions(mimic=True))
    mod = kindsl.compile(robot, defaults=False, cache=cache, opt="-O1")
    n = mod.NQ
    assert n == len(evaluate(robot, "jsim", {"q": [0.0] * n})["M"])
    rng = np.random.default_rng(9)
    for _ in range(2):
        q, qd, qdd = (rng.uniform(-1, 1, n) for _ in range(3))
        st = {"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "gravity": [0, 0, -9.81]}
        assert_close(mod.inverse_dynamics(q, qd, qdd), evaluate(robot, "id", st)["tau"], "id")
        assert_close(mod.joint_space_inertia(q), evaluate(robot, "jsim", st)["M"], "jsim")

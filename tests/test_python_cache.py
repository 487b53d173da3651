"""kindsl.compile's disk cache (a second call neither traces nor compiles; a changed model,
flag or generator builds anew), the GIL released around C calls, the .pyi stubs, and
`kindsl generate --target python`."""

from __future__ import annotations

import ast
import ctypes
import importlib.util
import inspect
import re
import subprocess
import sys
import threading
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

import kindsl
from codegen_helpers import EXAMPLES, STRICT, assert_close
from generated_reference import reference
from kindsl import compiled
from kindsl.backends.common import GenerateOptions, generate_files
from kindsl.cli import main
from kindsl.codegen.functions import DERIVATIVE_FUNCTIONS

ROOT = Path(__file__).resolve().parent.parent
UR5 = EXAMPLES / "ur5" / "ur5.kindsl"


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("kindsl-cache")


@pytest.fixture(scope="module")
def ur5(cache: Path) -> ModuleType:
    return kindsl.compile(UR5, cache=cache, opt="-O1")


def test_second_call_neither_traces_nor_compiles(ur5: ModuleType, cache: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    def boom(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("traced again")

    assert kindsl.compile(UR5, cache=cache, opt="-O1") is ur5  # in this process
    monkeypatch.setattr(compiled, "build_functions", boom)
    monkeypatch.setattr(compiled, "_LOADED", {})  # as a new process would: from the index
    again = kindsl.compile(UR5, cache=cache, opt="-O1")
    assert Path(again.__file__).parent == Path(ur5.__file__).parent
    q = np.linspace(-1, 1, 6)
    assert_close(again.joint_space_inertia(q), ur5.joint_space_inertia(q), "from the index")


def test_new_process_uses_the_cache(ur5: ModuleType, cache: Path,
                                    monkeypatch: pytest.MonkeyPatch) -> None:
    # index this kindsl's code as it is now (it may have been edited since the fixture ran)
    compiled._fingerprint.cache_clear()
    monkeypatch.setattr(compiled, "_LOADED", {})
    here = kindsl.compile(UR5, cache=cache, opt="-O1")
    code = ("import sys, kindsl; from kindsl import compiled\n"
            "compiled.build_functions = None  # a trace would fail\n"
            f"m = kindsl.compile({str(UR5)!r}, cache={str(cache)!r}, opt='-O1')\n"
            "print(m.__file__)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert Path(out) == Path(here.__file__)


def test_each_cache_folder_has_its_own_build(ur5: ModuleType, tmp_path: Path) -> None:
    other = kindsl.compile(UR5, cache=tmp_path, opt="-O1")
    assert Path(other.__file__).parent.parent == tmp_path
    assert other is not ur5 and Path(ur5.__file__).parent.name == Path(other.__file__).parent.name


def test_changed_model_builds_anew(ur5: ModuleType, cache: Path, tmp_path: Path) -> None:
    """Edit a mass (the last link's) in a copy of ur5.kindsl: a new build, new dynamics."""
    text = UR5.read_text()
    copy = tmp_path / "ur5.kindsl"
    copy.write_text(text)
    same = kindsl.compile(copy, cache=cache, opt="-O1")
    q = np.linspace(-1, 1, 6)
    assert_close(same.joint_space_inertia(q), ur5.joint_space_inertia(q), "same model")
    lines = text.splitlines()
    k = [i for i, line in enumerate(lines) if line.strip().lower().startswith("mass")][-1]
    key, _, value = lines[k].partition("=")
    lines[k] = f"{key}= {float(value) * 1.5}"
    copy.write_text("\n".join(lines) + "\n")
    changed = kindsl.compile(copy, cache=cache, opt="-O1")
    assert Path(changed.__file__).parent != Path(ur5.__file__).parent
    robot = kindsl.load(copy)
    m = changed.joint_space_inertia(q)
    assert_close(m, reference(robot, "joint_space_inertia", {"q": q}, {})[0], "edited model")
    assert np.max(np.abs(m - ur5.joint_space_inertia(q))) > 1e-6


def test_flags_and_generator_are_in_the_key(ur5: ModuleType, cache: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    other = kindsl.compile(UR5, cache=cache, opt="-O0")
    assert Path(other.__file__).parent != Path(ur5.__file__).parent
    portable = kindsl.compile(UR5, cache=cache, opt="-O1", native=False)
    assert (Path(portable.__file__).parent != Path(ur5.__file__).parent) == \
        compiled._native_ok("gcc")
    q = np.linspace(-1, 1, 6)
    assert_close(portable.inverse_dynamics(q, q, q), ur5.inverse_dynamics(q, q, q), "native")
    monkeypatch.setattr(compiled, "_LOADED", {})
    monkeypatch.setattr(compiled, "_fingerprint", lambda: "another kindsl")
    traced = []
    real = compiled.build_functions

    def spy(*args: Any, **kwargs: Any) -> Any:
        traced.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(compiled, "build_functions", spy)
    again = kindsl.compile(UR5, cache=cache, opt="-O1")
    assert traced  # a changed generator re-generates (and finds the same sources built)
    assert Path(again.__file__).parent == Path(ur5.__file__).parent


def test_no_compiler_says_what_to_do(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CC", "no-such-cc")
    monkeypatch.setattr(compiled, "_LOADED", {})
    with pytest.raises(compiled.CompileError, match=r"no C compiler 'no-such-cc'.*"
                                                   r"backend='python'"):
        kindsl.compile(UR5, cache=cache)
    mod = kindsl.compile(UR5, cache=cache, backend="python")  # needs no compiler
    assert mod.joint_space_inertia(np.zeros(6)).shape == (6, 6)


def test_the_gil_is_released_in_c(ur5: ModuleType) -> None:
    assert ctypes.pythonapi.PyGILState_Check() == 1  # held here, so the probe can tell
    assert ur5._lib.kindsl_gil_held() == 0


def test_threads_share_the_module(ur5: ModuleType) -> None:
    q = np.random.default_rng(0).uniform(-1, 1, (4, 20000, 6))
    results: dict[int, np.ndarray] = {}

    def work(k: int) -> None:
        results[k] = ur5.inverse_dynamics(q[k], q[k], q[k])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(4):
        assert_close(results[k][123], ur5.inverse_dynamics(q[k, 123], q[k, 123], q[k, 123]),
                     f"thread {k}")


def test_vector_lanes_give_the_bits_of_one_state(ur5: ModuleType) -> None:
    """4 states per vector kernel call, the rest one by one: all equal the single calls,
    sin and cos in every quadrant and where the library's take over (|q| >= 1e5)."""
    rng = np.random.default_rng(2)
    q, qd, tau = (rng.uniform(-7, 7, (7, 6)) for _ in range(3))
    q[1, 2], q[5, 0] = 2.5e5, -1e5
    g = np.array([0.2, -0.1, -9.8])  # shared: row stride 0
    qdd = ur5.forward_dynamics(q, qd, tau, gravity=g)
    for i in range(7):
        assert np.array_equal(qdd[i], ur5.forward_dynamics(q[i], qd[i], tau[i], gravity=g)), i


def test_threads_split_a_batch_into_the_same_bits(ur5: ModuleType,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    q = np.random.default_rng(1).uniform(-1, 1, (1001, 6))
    g = np.array([0.1, 0.2, -9.7])
    threads = ur5.THREADS
    try:
        ur5.set_threads(1)
        one = ur5.inverse_dynamics(q, q, q, gravity=g)
        monkeypatch.setattr(ur5, "MIN_CHUNK", 100)
        ur5.set_threads(3)
        split = ur5.inverse_dynamics(q, q, q, gravity=g)
        m = ur5.joint_space_inertia(q)
    finally:
        ur5.set_threads(threads)
    assert np.array_equal(one, split)
    assert np.array_equal(m[1000], ur5.joint_space_inertia(q[1000]))
    with pytest.raises(ValueError, match="at least 1 thread"):
        ur5.set_threads(0)


def test_batch_loop_is_warning_free(ur5: ModuleType, tmp_path: Path) -> None:
    here = Path(ur5.__file__).parent
    for extra in ([], ["-march=native"] if compiled._native_ok("gcc") else []):
        subprocess.run(["gcc", "-std=c99", *STRICT, *extra, "-c", str(here / "batch.c"),
                        f"-I{here}", "-o", str(tmp_path / "batch.o")], check=True)


def test_stub_matches_the_module(ur5: ModuleType) -> None:
    stub = Path(ur5.__file__).with_suffix(".pyi")
    tree = ast.parse(stub.read_text())
    defs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name in ur5.FUNCTIONS:
        node = defs[name]
        names = [a.arg for a in node.args.args] + [a.arg for a in node.args.kwonlyargs]
        assert names == list(inspect.signature(getattr(ur5, name)).parameters), name
        assert ast.get_docstring(node), name


def test_stub_of_a_model_with_parameters(tmp_path: Path) -> None:
    # before: `params=None: Params = None`, a SyntaxError, and no exception classes
    files = generate_files(kindsl.load(EXAMPLES.parent / "tests" / "data" /
                                       "massless_leaf.kindsl"), "python", GenerateOptions())
    (tmp_path / "massless_leaf_dynamics.py").write_text(files["massless_leaf_dynamics.py"])
    mod: Any = _import(tmp_path / "massless_leaf_dynamics.py")
    tree = ast.parse(files["massless_leaf_dynamics.pyi"])
    defs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef | ast.ClassDef)}
    for name in mod.FUNCTIONS:
        node = defs[name]
        assert isinstance(node, ast.FunctionDef)
        names = [a.arg for a in node.args.args] + [a.arg for a in node.args.kwonlyargs]
        assert names == list(inspect.signature(getattr(mod, name)).parameters), name
    for cls in ("SingularInertiaError", "NonFiniteResultError"):
        assert isinstance(defs[cls], ast.ClassDef) and issubclass(getattr(mod, cls), ValueError)


def test_stub_type_checks_user_code(ur5: ModuleType, tmp_path: Path) -> None:
    """mypy reads the stub: right calls pass, a missing argument is reported."""
    here = Path(ur5.__file__).parent
    (tmp_path / "user.py").write_text(
        "import numpy as np\nimport ur5_dynamics as d\n\n"
        "tau = d.inverse_dynamics(np.zeros(6), np.zeros(6), np.zeros(6), gravity=[0, 0, -9.8])\n"
        "m: np.ndarray = d.joint_space_inertia(np.zeros(6))\n"
        "d.forward_dynamics(np.zeros(6))\n")
    proc = subprocess.run([sys.executable, "-m", "mypy", "--no-incremental",
                           "--cache-dir", str(tmp_path / ".mypy"), "user.py"],
                          cwd=tmp_path, capture_output=True, text=True,
                          env={"MYPYPATH": str(here), "PATH": "/usr/bin:/bin"})
    errors = [ln for ln in proc.stdout.splitlines() if ": error:" in ln]
    assert len(errors) == 1 and "user.py:6:" in errors[0] and "Missing" in errors[0], \
        proc.stdout


def _import(path: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"gen_{path.stem}", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_generate_target_python(ur5: ModuleType, tmp_path: Path,
                                capsys: pytest.CaptureFixture[str]) -> None:
    for out in ("a", "b"):
        assert main(["generate", str(UR5), "--target", "python", "-o", str(tmp_path / out),
                     "--quiet"]) == 0
    files = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert files == ["ur5_dynamics.py", "ur5_dynamics.pyi"]
    for name in files:  # deterministic
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    mod = _import(tmp_path / "a" / "ur5_dynamics.py")
    q = np.random.default_rng(1).uniform(-1, 1, (5, 6))
    for fn in ("inverse_dynamics", "forward_dynamics"):
        assert_close(getattr(mod, fn)(q, q, q), getattr(ur5, fn)(q, q, q), fn)
    # standalone: the generated module needs only NumPy
    imports = {n.names[0].name for n in ast.parse((tmp_path / "a" / "ur5_dynamics.py")
                                                  .read_text()).body
               if isinstance(n, ast.Import)}
    assert imports - set(sys.stdlib_module_names) == {"numpy"}
    # the FD derivatives' solves (a ProductLoop's) only in a module that has them (opt-in)
    assert "def _solve(" not in (tmp_path / "a" / "ur5_dynamics.py").read_text()


def test_batch_loops_split_into_units_give_the_same_bits(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """A big model's batched loops are several translation units, compiled in parallel."""
    robot = kindsl.load(EXAMPLES / "ur5" / "ur5.kindsl")
    one = kindsl.compile(robot, defaults=False, cache=tmp_path / "one", opt="-O0")
    monkeypatch.setattr(compiled, "BATCH_UNIT_OPS", 500)
    split = kindsl.compile(robot, defaults=False, cache=tmp_path / "split", opt="-O0")
    assert not (Path(one.__file__).parent / "batch_1.c").exists()
    units = sorted(p.name for p in Path(split.__file__).parent.glob("batch*.c"))
    assert len(units) > 2 and units[:2] == ["batch.c", "batch_1.c"]
    q = np.random.default_rng(3).uniform(-1.0, 1.0, (9, robot.dof))
    for name in ("inverse_dynamics", "joint_space_inertia", "forward_kinematics"):
        args = (q, q, q) if name == "inverse_dynamics" else (q,)
        assert np.array_equal(getattr(one, name)(*args), getattr(split, name)(*args)), name


def _stub_functions(mod: ModuleType) -> set[str]:
    tree = ast.parse(Path(mod.__file__ or "").with_suffix(".pyi").read_text())
    return {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}


def test_the_derivatives_are_opt_in_with_a_message(ur5: ModuleType, cache: Path) -> None:
    """Without derivatives=True (the default) neither the module nor its stub has them,
    and asking for one says how to get it (was a bare AttributeError); with it, all four,
    in a build of their own (the option is part of the cache key)."""
    four = set(DERIVATIVE_FUNCTIONS)
    assert not four & set(ur5.FUNCTIONS) and not four & _stub_functions(ur5)
    for name in DERIVATIVE_FUNCTIONS:
        with pytest.raises(AttributeError, match=re.escape(
                f"no function '{name}': the derivative functions are opt-in: build with "
                "kindsl.compile(robot, derivatives=True)")):
            getattr(ur5, name)
    assert not hasattr(ur5, "no_such_function")
    with pytest.raises(AttributeError, match=r"has no attribute 'no_such_function'$"):
        ur5.no_such_function  # noqa: B018
    plain = kindsl.compile(UR5, defaults=False, backend="python", cache=cache)
    both = kindsl.compile(UR5, defaults=False, backend="python", cache=cache, derivatives=True)
    assert four <= set(both.FUNCTIONS) and four <= _stub_functions(both)
    assert set(both.FUNCTIONS) - four == set(plain.FUNCTIONS)
    assert Path(both.__file__).parent != Path(plain.__file__).parent
    q = np.linspace(-1, 1, 6)
    assert_close(both.inverse_dynamics_derivatives(q, q, q)[2], plain.mass_matrix(q), "M")
    with pytest.raises(AttributeError, match=re.escape("derivatives=True")):
        plain.forward_dynamics_derivatives  # noqa: B018

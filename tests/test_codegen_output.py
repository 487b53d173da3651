"""The generated files themselves: golden files for the fancy model, same input same
bytes, real-time safety of the compiled objects, the CMake package and its ctest."""

from __future__ import annotations

import difflib
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from codegen_helpers import ROOT, STRICT
from kindsl import load
from kindsl.backends.common import GenerateOptions, generate_files, write_files
from kindsl.backends.config import config_for
from kindsl.backends.eigen import eigen_cmake_dir, eigen_include

GOLDEN = Path(__file__).parent / "golden"
FANCY = "examples/fancy/fancy.kindsl"
FORBIDDEN = ("malloc", "calloc", "realloc", "free", "_Znwm", "_Znam", "_ZdlPv", "_ZdaPv",
             "__cxa_throw", "__cxa_allocate_exception", "__cxa_begin_catch", "_Unwind_Resume",
             "__gxx_personality_v0", "aligned_alloc", "posix_memalign", "exit", "abort",
             "printf", "fprintf", "puts")


# no system prefix or registry (CMake >= 3.23): an Eigen of the system, if any, stays unseen
NO_SYSTEM_EIGEN = ["-DCMAKE_IGNORE_PREFIX_PATH=/usr;/usr/local",
                   "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"]
# the golden files' Eigen hint: not this machine's Eigen (the files are the same everywhere)
GOLDEN_EIGEN = "/usr/share/eigen3/cmake"


def _generate(model: str, target: str, scalar: str = "double",
              eigen_hint: str | None = None, derivatives: bool = False) -> dict[str, str]:
    robot = load(ROOT / model)
    config = config_for("c", scalar=scalar) if target == "c" else \
        config_for("cpp", eigen_hint=eigen_hint) if target == "cpp" else None
    return generate_files(robot, target, GenerateOptions(model_path=model, config=config,
                                                         derivatives=derivatives))


@pytest.mark.parametrize("target", ["c", "cpp"])
def test_golden_files(target: str, request: pytest.FixtureRequest) -> None:
    files = _generate(FANCY, target, eigen_hint=GOLDEN_EIGEN)
    folder = GOLDEN / "fancy" / target
    if request.config.getoption("--update"):
        if folder.exists():
            shutil.rmtree(folder)
        write_files(files, folder)
        return
    assert folder.is_dir(), f"no golden files in {folder}: run pytest --update"
    on_disk = sorted(p.name for p in folder.iterdir())
    assert on_disk == sorted(files), "the set of generated files changed (pytest --update)"
    diffs = []
    for name, text in sorted(files.items()):
        want = (folder / name).read_text(encoding="utf-8")
        if want != text:
            diffs.append("".join(difflib.unified_diff(
                want.splitlines(keepends=True), text.splitlines(keepends=True),
                f"golden/{name}", f"generated/{name}")))
    assert not diffs, "generated code differs from the golden files (pytest --update " \
                      "rewrites them):\n" + "\n".join(diffs)[:20000]


def test_same_input_same_bytes(tmp_path: Path) -> None:
    """Twice in this process and once in a fresh one with another hash seed, the
    (opt-in) derivative functions in."""
    a = _generate("examples/hyq/test_hyq.kindsl", "c", derivatives=True)
    assert a == _generate("examples/hyq/test_hyq.kindsl", "c", derivatives=True)
    out = tmp_path / "again"
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    subprocess.run([sys.executable, "-m", "kindsl.cli", "generate", "--derivatives",
                    "examples/hyq/test_hyq.kindsl", "--target", "c", "-o", str(out)],
                   cwd=ROOT, env=env, check=True, capture_output=True)
    for name, text in a.items():
        assert (out / name).read_text(encoding="utf-8") == text, name


def _undefined(obj: Path) -> set[str]:
    proc = subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True)
    return {line.split()[-1] for line in proc.stdout.splitlines() if line.strip()}


@pytest.mark.parametrize("target,model", [("c", "examples/hyq/test_hyq.kindsl"),
                                          ("c", FANCY), ("cpp", FANCY),
                                          ("cpp", "examples/ur5/ur5.kindsl")])
def test_real_time_safe_objects(target: str, model: str, tmp_path: Path) -> None:
    files = _generate(model, target)
    write_files(files, tmp_path)
    src = next(n for n in files if n.endswith(".c" if target == "c" else ".cpp")
               and not n.startswith(("example", "selftest")))
    if target == "c":
        cmd = ["gcc", "-std=c99", "-O2", *STRICT, "-c", src, "-o", "lib.o"]
    else:
        cmd = ["g++", "-std=c++17", "-O1", *STRICT, f"-I{eigen_include()}", "-c", src,
               "-o", "lib.o"]
    subprocess.run(cmd, cwd=tmp_path, check=True, capture_output=True)
    undefined = _undefined(tmp_path / "lib.o")
    bad = {s for s in undefined if any(s == f or s.startswith(f + "@") for f in FORBIDDEN)}
    assert not bad, f"allocation, exception or I/O symbols referenced: {sorted(bad)}"
    if target == "c":  # only libm
        assert undefined <= {"sin", "cos", "sqrt", "sincos"}, sorted(undefined)


def test_float_option_compiles_and_passes_self_test(tmp_path: Path) -> None:
    files = _generate("examples/ur5/ur5.kindsl", "c", scalar="float")
    assert "typedef float ur5_real;" in files["ur5_dynamics.h"]
    assert "sinf(" in files["ur5_dynamics.c"]
    write_files(files, tmp_path)
    subprocess.run(["gcc", "-std=c99", "-O1", *STRICT, "ur5_dynamics.c", "selftest.c", "-lm",
                    "-o", "selftest"], cwd=tmp_path, check=True, capture_output=True)
    proc = subprocess.run(["./selftest"], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
@pytest.mark.parametrize("target", ["c", "cpp"])
def test_cmake_package_builds_installs_and_self_tests(target: str, tmp_path: Path) -> None:
    """cmake + ctest (example and self-test), install, then find_package from a user project;
    no Eigen variable given, the Eigen kindsl compiles against being only in .venv (pip's
    cmeel-eigen): the package and its config find it by the hint recorded at generation."""
    files = _generate(FANCY, target)
    src, build, prefix = tmp_path / "src", tmp_path / "build", tmp_path / "prefix"
    write_files(files, src)
    cfg = ["-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_INSTALL_PREFIX={prefix}", *NO_SYSTEM_EIGEN]
    run = {"check": True, "capture_output": True, "text": True}
    subprocess.run(["cmake", "-S", str(src), "-B", str(build), *cfg], **run)  # type: ignore[call-overload]
    subprocess.run(["cmake", "--build", str(build), "-j", "2"], **run)  # type: ignore[call-overload]
    proc = subprocess.run(["ctest", "--test-dir", str(build), "--output-on-failure"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    subprocess.run(["cmake", "--install", str(build)], **run)  # type: ignore[call-overload]
    user = tmp_path / "user"
    user.mkdir()
    lang, ext = ("C", "c") if target == "c" else ("CXX", "cpp")
    header = "fancy_dynamics.h" if target == "c" else "fancy_dynamics.hpp"
    body = ("int main(void) { fancy_params p = FANCY_PARAMS_DEFAULT; double q[5] = {0}, "
            "M[25]; fancy_joint_space_inertia(q, &p, M); return M[0] > 0.0 ? 0 : 1; }"
            if target == "c" else
            "int main() { Eigen::Matrix<double, 5, 1> q = Eigen::Matrix<double, 5, 1>::Zero(); "
            "Eigen::Matrix<double, 5, 5> M; Fancy::joint_space_inertia(q, Fancy::Params<double>(), "
            "M); return M(0, 0) > 0.0 ? 0 : 1; }")
    (user / f"main.{ext}").write_text(f'#include "{header}"\n{body}\n')
    (user / "CMakeLists.txt").write_text(
        f"cmake_minimum_required(VERSION 3.14)\nproject(user LANGUAGES {lang})\n"
        "find_package(fancy_dynamics REQUIRED)\n"
        f"add_executable(user main.{ext})\n"
        "target_link_libraries(user PRIVATE fancy_dynamics::fancy_dynamics)\n")
    ub = tmp_path / "user-build"
    subprocess.run(["cmake", "-S", str(user), "-B", str(ub), f"-DCMAKE_PREFIX_PATH={prefix}",
                    *NO_SYSTEM_EIGEN], **run)  # type: ignore[call-overload]
    subprocess.run(["cmake", "--build", str(ub)], **run)  # type: ignore[call-overload]
    subprocess.run([str(ub / "user")], check=True)


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_cmake_package_takes_eigen_from_prefix_path(tmp_path: Path) -> None:
    """No hint recorded, or a stale one: the README's -DCMAKE_PREFIX_PATH finds Eigen."""
    eigen_dir = Path(eigen_cmake_dir())
    prefix = eigen_dir.parent.parent.parent  # PREFIX/share/eigen3/cmake
    run = {"capture_output": True, "text": True}
    for hint in ("", str(tmp_path / "gone")):
        src = tmp_path / f"src{len(hint)}"
        write_files(_generate(FANCY, "cpp", eigen_hint=hint), src)
        args = ["cmake", "-S", str(src), "-B", str(src / "build"), *NO_SYSTEM_EIGEN]
        bare = subprocess.run(args, **run)  # type: ignore[call-overload]
        assert bare.returncode != 0 and "Eigen3" in bare.stderr, bare.stdout + bare.stderr
        proc = subprocess.run([*args, f"-DCMAKE_PREFIX_PATH={prefix}"],
                              **run)  # type: ignore[call-overload]
        assert proc.returncode == 0, proc.stdout + proc.stderr
        cache_text = (src / "build" / "CMakeCache.txt").read_text()
        assert f"Eigen3_DIR:PATH={eigen_dir}" in cache_text


def test_readable_output() -> None:
    files = _generate("examples/hyq/test_hyq.kindsl", "c")
    src = files["testhyq_dynamics.c"]
    head = files["testhyq_dynamics.h"]
    assert "Generated by kindsl" in src and "Do not edit" in src
    assert "examples/hyq/test_hyq.kindsl" in head
    assert "/* -- forward pass, link LF_upperleg | RF_upperleg */" in src  # mirrored legs
    assert "w_LF_upperleg_y" in src  # named after the model's links
    assert "c_LF_KFE" in src  # and joints
    assert "operations (" in head  # op counts in each function's comment
    assert "@param q[12] joint positions" in head
    # C keeps the short names; the header maps them to JSON's and Python's
    assert "base_v = base_velocity, base_a = base_acceleration." in head


def _weird_robot() -> object:
    """Names that are C/C++ keywords or not identifiers at all."""
    from kindsl.model import Frame, Inertia, Joint, JointKind, Link, Param, Pose, Robot
    from kindsl.model import expr as mexpr

    inertia = Inertia(1.0, (0.1, 0.0, 0.2), ((0.3, 0.0, 0.0), (0.0, 0.3, 0.0), (0.0, 0.0, 0.1)))
    heavy = Inertia(mexpr.param("double"), (0.0, 0.1, 0.2),
                    ((0.2, 0.0, 0.0), (0.0, 0.25, 0.0), (0.0, 0.0, 0.1)))
    base = Link("namespace", 0)
    links = [Link("int", 1, inertia, "for"),
             Link("my-link.2", 2, heavy, "q",
                  frames=(Frame("tool frame", "my-link.2", Pose((0.0, 0.0, 0.3))),)),
             Link("3rd", 3, inertia, "tau")]
    joints = [Joint("for", JointKind.REVOLUTE, "namespace", "int"),
              Joint("q", JointKind.PRISMATIC, "int", "my-link.2", Pose((0.2, 0.0, 0.1))),
              Joint("tau", JointKind.REVOLUTE, "int", "3rd",
                    Pose((0.0, 0.3, 0.0), (1.5707963267948966, 0.0, 0.0)))]
    return Robot.build("class", base, links, joints, params=(Param("double", 2.0),))


@pytest.mark.parametrize("target", ["c", "cpp"])
def test_keyword_and_illegal_names_compile(target: str, tmp_path: Path) -> None:
    robot = _weird_robot()
    files = generate_files(robot, target, GenerateOptions(model_path="weird"))  # type: ignore[arg-type]
    write_files(files, tmp_path)
    if target == "c":
        cmd = ["gcc", "-std=c99", "-O0", *STRICT, "class__dynamics.c", "selftest.c", "-lm",
               "-o", "selftest"]
    else:
        cmd = ["g++", "-std=c++17", "-O0", *STRICT, f"-I{eigen_include()}",
               "class__dynamics.cpp", "selftest.cpp", "-o", "selftest"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    proc = subprocess.run(["./selftest"], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-3000:]


@pytest.mark.parametrize("target", ["c", "cpp"])
def test_keyword_names_evaluate_like_the_reference(target: str, tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    from codegen_helpers import assert_close, random_state
    from kindsl.algorithms import evaluate as reference
    from kindsl.backends import runner

    monkeypatch.setenv("KINDSL_CACHE", str(tmp_path))
    robot = _weird_robot()
    st = random_state(robot, 2)  # type: ignore[arg-type]
    for algo in ("id", "fd", "fk"):
        got = runner.evaluate(robot, algo, st, {"double": 1.5}, target)  # type: ignore[arg-type]
        assert_close(got, reference(robot, algo, st, {"double": 1.5}), algo)  # type: ignore[arg-type]


def test_cpp_works_with_an_automatic_differentiation_scalar(tmp_path: Path) -> None:
    write_files(_generate("examples/ur5/ur5.kindsl", "cpp"), tmp_path)
    shutil.copy(Path(__file__).parent / "data" / "codegen" / "dual_ad.cpp", tmp_path)
    subprocess.run(["g++", "-std=c++17", "-O1", *STRICT, f"-I{eigen_include()}", "dual_ad.cpp",
                    "-o", "dual_ad"], cwd=tmp_path, check=True, capture_output=True)
    proc = subprocess.run(["./dual_ad"], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout

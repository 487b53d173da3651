"""The joint limits of the model are constants of the generated code, equal to the URDF's
values in every target; a limit the model does not give is flagged (C, C++) or +-inf
(Python), never an inf printed in C. Octave's: tests/test_octave.py."""

from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

import kindsl
from codegen_helpers import EXAMPLES, STRICT
from kindsl.backends.common import LIMIT_NAMES, GenerateOptions, generate_files, write_files
from kindsl.backends.config import config_for
from kindsl.backends.runner import eigen_include

LIMITS_URDF = Path(__file__).parent / "data" / "urdf" / "limits.urdf"
# limits.urdf's values in the order of q (j_rev, j_cont, j_pri, j_free); None: not given
EXPECTED: dict[str, list[float | None]] = {
    "q_lower": [-1.5, None, 0.0, None],
    "q_upper": [2.25, None, 0.3, None],
    "velocity": [3.5, 7.0, 0.5, None],
    "effort": [40.0, 12.5, 100.0, None],
}

C_MAIN = """#include <stdio.h>
#include "limits_dynamics.h"
int main(void)
{
    const limits_real *v[4] = {LIMITS_LIMIT_Q_LOWER, LIMITS_LIMIT_Q_UPPER,
                               LIMITS_LIMIT_VELOCITY, LIMITS_LIMIT_EFFORT};
    const int *h[4] = {LIMITS_HAS_LIMIT_Q_LOWER, LIMITS_HAS_LIMIT_Q_UPPER,
                       LIMITS_HAS_LIMIT_VELOCITY, LIMITS_HAS_LIMIT_EFFORT};
    for (int k = 0; k < 4; ++k)
        for (int i = 0; i < LIMITS_NQ; ++i)
            printf("%d %.17g\\n", h[k][i], (double)v[k][i]);
    return 0;
}
"""

CPP_MAIN = """#include <cstdio>
#include "limits_dynamics.hpp"
int main()
{
    const std::array<double, limits::NQ> *v[4] = {&limits::LIMIT_Q_LOWER,
        &limits::LIMIT_Q_UPPER, &limits::LIMIT_VELOCITY, &limits::LIMIT_EFFORT};
    const std::array<bool, limits::NQ> *h[4] = {&limits::HAS_LIMIT_Q_LOWER,
        &limits::HAS_LIMIT_Q_UPPER, &limits::HAS_LIMIT_VELOCITY, &limits::HAS_LIMIT_EFFORT};
    static_assert(limits::LIMIT_Q_UPPER[0] == 2.25, "constexpr");
    for (int k = 0; k < 4; ++k)
        for (int i = 0; i < limits::NQ; ++i)
            std::printf("%d %.17g\\n", int((*h[k])[i]), (*v[k])[i]);
    return 0;
}
"""


def _printed(text: str) -> dict[str, list[float | None]]:
    rows = [line.split() for line in text.splitlines()]
    values = [float(v) if int(h) else None for h, v in rows]
    assert all(float(v) == 0.0 for h, v in rows if not int(h))  # 0 where not given
    n = len(values) // len(LIMIT_NAMES)
    return {name: values[k * n:(k + 1) * n] for k, name in enumerate(LIMIT_NAMES)}


@pytest.mark.parametrize("target,scalar,main,compiler", [
    ("c", "double", C_MAIN, ["gcc", "-std=c99"]),
    ("c", "float", C_MAIN, ["gcc", "-std=c99"]),
    ("cpp", "double", CPP_MAIN, ["g++", "-std=c++17", f"-I{eigen_include()}"])])
def test_c_and_cpp_limits_equal_the_urdf(target: str, scalar: str, main: str,
                                         compiler: list[str], tmp_path: Path) -> None:
    robot = kindsl.load(LIMITS_URDF)
    config = config_for(target, scalar=scalar) if target == "c" else None
    files = generate_files(robot, target, GenerateOptions(requests=(), config=config))
    header = files["limits_dynamics.h" if target == "c" else "limits_dynamics.hpp"]
    assert not re.search(r"\b(inf|INFINITY|HUGE_VALF?)\b|numeric_limits", header)
    write_files(files, tmp_path)
    src = "main.c" if target == "c" else "main.cpp"
    (tmp_path / src).write_text(main)
    # the library's own source includes the constants without using them: no warning
    lib = "limits_dynamics.c" if target == "c" else "limits_dynamics.cpp"
    for unit in (src, lib):
        subprocess.run([*compiler, "-O0", *STRICT, "-c", unit], cwd=tmp_path, check=True,
                       capture_output=True)
    subprocess.run([*compiler, "-O0", *STRICT, src, "-o", "main"], cwd=tmp_path, check=True,
                   capture_output=True)
    out = subprocess.run(["./main"], cwd=tmp_path, check=True, capture_output=True, text=True)
    got = _printed(out.stdout)
    if scalar == "float":  # the values as floats
        assert got == {k: [None if w is None else float(np.float32(w)) for w in want]
                       for k, want in EXPECTED.items()}
    else:
        assert got == EXPECTED


@pytest.mark.parametrize("backend", ["c", "python"])
def test_python_modules_limits_equal_the_urdf(backend: str, tmp_path: Path) -> None:
    dyn = kindsl.compile(LIMITS_URDF, defaults=False, backend=backend, cache=tmp_path,
                         opt="-O0")
    for name, want in EXPECTED.items():
        absent = -math.inf if name == "q_lower" else math.inf
        got = getattr(dyn.limits, name)
        assert got.dtype == np.float64 and got.shape == (dyn.NQ,)
        assert got.tolist() == [absent if w is None else w for w in want], name
        assert getattr(dyn.limits, f"has_{name}").tolist() == [w is not None for w in want]
        with pytest.raises(ValueError):
            got[0] = 1.0  # read-only
    lower, upper = dyn.limits.q_lower, dyn.limits.q_upper
    assert np.clip(np.full(dyn.NQ, 9.0), lower, upper).tolist() == [2.25, 9.0, 0.3, 9.0]


def test_kindsl_limits_with_a_parameter_take_its_default(tmp_path: Path) -> None:
    text = (EXAMPLES / "fancy" / "fancy.kindsl").read_text()
    head = "r_joint jA {\n"
    assert head in text
    model = tmp_path / "fancy.kindsl"
    model.write_text(text.replace(
        head, head + "    limits { lower = -PI/2.0 upper = 2.0*m1 velocity = 1.5 }\n", 1))
    robot = kindsl.load(model)
    dyn = kindsl.compile(robot, defaults=False, backend="python", cache=tmp_path)
    m1 = dict(zip(dyn.PARAMS, dyn.PARAM_DEFAULTS, strict=True))["m1"]
    first = dyn.JOINTS.index("jA")
    assert dyn.limits.q_lower[first] == -math.pi / 2.0
    assert dyn.limits.q_upper[first] == 2.0 * m1
    assert dyn.limits.velocity[first] == 1.5 and not dyn.limits.has_effort[first]
    assert not dyn.limits.has_q_lower[first + 1:].any()  # the other joints give none
    header = generate_files(robot, "c", GenerateOptions(requests=(),
                                                        config=config_for("c", scalar="float")))
    assert f"FANCY_LIMIT_Q_UPPER[FANCY_NQ] = {{{2.0 * m1!r}, " in header["fancy_dynamics.h"]

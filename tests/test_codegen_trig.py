"""The C++ backend's kindsl_sincos (inline, vectorised sin and cos for double) against the
library's: within 1 ulp on joint angles, every quadrant and its edges, the library's own
values where it falls back (|x| >= 1e5, NaN, infinities) and for float."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

from codegen_helpers import STRICT, load_model
from kindsl.backends.common import generate_files
from kindsl.backends.runner import eigen_include
from kindsl.codegen.functions import build_functions
from kindsl.ir.schedule import sanitize

MAIN = """#include <cmath>
#include <cstdio>
#include <limits>
#include "{impl}"

template <int N, typename T>
void run(const T (&x)[N])
{{
    T s[N], c[N];
    {ns}::kindsl_sincos(x, s, c);
    for (int k = 0; k < N; ++k)
        std::printf("%.17g %.17g %.17g %.17g\\n", double(s[k]), double(std::sin(x[k])),
                    double(c[k]), double(std::cos(x[k])));
}}

int main()
{{
    const double x[{n}] = {{{values}}};
    run(x);
    const double big[3] = {{1e5, -3e7, std::numeric_limits<double>::quiet_NaN()}};
    run(big);
    const double inf[2] = {{1.0, std::numeric_limits<double>::infinity()}};
    run(inf);
    const float xf[3] = {{0.5f, -2.0f, 7.0f}};
    run(xf);
    return 0;
}}
"""


def test_sincos_matches_the_library(tmp_path: Path) -> None:
    robot = load_model("ur5")
    fns = [f for f in build_functions(robot, []) if f.name == "inverse_dynamics"]
    files = generate_files(robot, "cpp", functions=fns)
    for name, text in files.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    impl = next(k for k in files if k.endswith("_impl.hpp"))
    assert "kindsl_sincos(trig_x, trig_s, trig_c);" in files[impl]
    rng = np.random.default_rng(3)
    k = np.arange(-40, 41)
    edges = np.concatenate([k * np.pi / 4, k * np.pi / 4 + 1e-9, k * np.pi / 2 - 1e-12])
    values = np.concatenate([rng.uniform(-7, 7, 200), rng.uniform(-9e4, 9e4, 100), edges,
                             [0.0, -0.0, 1e-300, -5e-324]])
    main = tmp_path / "main.cpp"
    main.write_text(MAIN.format(impl=impl, ns=sanitize(robot.name), n=len(values),
                                values=", ".join(repr(float(v)) for v in values)),
                    encoding="utf-8")
    exe = tmp_path / "trig"
    subprocess.run(["g++", "-std=c++17", "-O3", *STRICT, f"-I{eigen_include()}", str(main),
                    "-o", str(exe)], check=True, capture_output=True, text=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    rows = np.array([[float(t) for t in line.split()] for line in out.splitlines()])
    n = len(values)
    ours, lib = rows[:n, [0, 2]], rows[:n, [1, 3]]
    assert np.max(np.abs(ours - lib)) <= 2.3e-16  # 1 ulp of values in [0.5, 1]
    assert np.all(np.abs(ours - lib) <= np.spacing(np.abs(lib)) + 1e-300)
    # fallbacks and float: the library's bits
    rest = rows[n:]
    assert np.array_equal(rest[:, 0], rest[:, 1], equal_nan=True)
    assert np.array_equal(rest[:, 2], rest[:, 3], equal_nan=True)

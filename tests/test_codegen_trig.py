"""The C++ backend's kindsl_sincos (inline, vectorised sin and cos for double) against the
library's: within 2 ulp on joint angles, every quadrant and its edges, the library's own
values where it falls back (|x| >= 5e4, NaN, infinities) and for float."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

from codegen_helpers import STRICT, load_model
from kindsl.backends.common import generate_files
from kindsl.backends.runner import eigen_include
from kindsl.codegen.functions import build_functions
from kindsl.names import sanitize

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


def near_zeros(rng: np.random.Generator, n: int) -> np.ndarray:
    """Angles a table step or so from a zero of sin or cos, where the kernel's last
    addition cancels up to half of the table's value: its worst case (2 ulp)."""
    k = 32 * rng.integers(-200, 200, n) + rng.choice([-1, 1], n)
    return (k + rng.uniform(-0.5, 0.5, n)) * np.pi / 64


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
    values = np.concatenate([rng.uniform(-7, 7, 200), rng.uniform(-4.9e4, 4.9e4, 100), edges,
                             near_zeros(rng, 400), [0.0, -0.0, 1e-300, -5e-324]])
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
    assert np.max(np.abs(ours - lib)) <= 4.5e-16  # 2 ulp of values in [0.5, 1]
    assert np.all(np.abs(ours - lib) <= 2 * np.spacing(np.abs(lib)) + 1e-300)
    # fallbacks and float: the library's bits
    rest = rows[n:]
    assert np.array_equal(rest[:, 0], rest[:, 1], equal_nan=True)
    assert np.array_equal(rest[:, 2], rest[:, 3], equal_nan=True)


C_MAIN = """#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
typedef double kl_vec __attribute__((vector_size(32)));
{scalar}
{vector}
static const double x[] = {{{values}}};

int main(void)
{{
    enum {{ N = sizeof x / sizeof x[0] }};
    static double s[N], c[N];
    int k, j;
    kindsl_sincos(N, x, s, c);
    for (k = 0; k + 4 <= N; k += 4) {{
        kl_vec v = {{x[k], x[k + 1], x[k + 2], x[k + 3]}}, vs, vc;
        kl_sincos(v, &vs, &vc);
        for (j = 0; j < 4; ++j)
            if (memcmp(&vs[j], &s[k + j], 8) || memcmp(&vc[j], &c[k + j], 8))
                printf("lane %d differs\\n", k + j);
    }}
    for (k = 0; k < N; ++k)
        printf("%.17g %.17g %.17g %.17g\\n", s[k], sin(x[k]), c[k], cos(x[k]));
    return 0;
}}
"""


def test_c_sincos_matches_the_library_and_its_lanes(tmp_path: Path) -> None:
    """The C backend's kindsl_sincos within 2 ulp of the library's (its bits where it falls
    back), and kindsl.compile's lane version giving the same bits."""
    from kindsl.backends.c.sincos import LIMIT, scalar_helper, vector_helper

    rng = np.random.default_rng(4)
    k = np.arange(-40, 41)
    values = np.concatenate([rng.uniform(-7, 7, 200), rng.uniform(-4.9e4, 4.9e4, 100),
                             near_zeros(rng, 400),
                             k * np.pi / 4, k * np.pi / 4 + 1e-9, k * np.pi / 2 - 1e-12,
                             [0.0, -0.0, 1e-300, -5e-324, 1e5, -3e7, 1.0]])
    values = values[: len(values) // 4 * 4]
    src = C_MAIN.format(scalar=scalar_helper(), vector=vector_helper(4),
                        values=", ".join(repr(float(v)) for v in values) + ", NAN, INFINITY,"
                        " 0.5, 2.0")
    (tmp_path / "main.c").write_text(src, encoding="utf-8")
    exe = tmp_path / "trig"
    subprocess.run(["gcc", "-std=c99", "-O2", *STRICT, "-Wno-psabi", str(tmp_path / "main.c"),
                    "-o", str(exe), "-lm"], check=True, capture_output=True, text=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    assert "differs" not in out
    rows = np.array([[float(t) for t in line.split()] for line in out.splitlines()])
    x = np.concatenate([values, [np.nan, np.inf, 0.5, 2.0]])
    big = ~(np.abs(x) < float(LIMIT))  # the library's: |x| >= LIMIT, NaN, infinity
    ours, lib = rows[~big][:, [0, 2]], rows[~big][:, [1, 3]]
    assert np.all(np.abs(ours - lib) <= 2 * np.spacing(np.abs(lib)) + 1e-300)
    assert np.array_equal(rows[big][:, 0], rows[big][:, 1], equal_nan=True)
    assert np.array_equal(rows[big][:, 2], rows[big][:, 3], equal_nan=True)


def test_angle_offsets_go_into_the_kernel_argument() -> None:
    """A turned link frame adds a constant to its joint's angle (kindsl.codegen.frames):
    sin(q + offset) is one addition in kindsl_sincos's argument list, not an angle
    addition after it (6 operations), and no sin or cos is left to the library."""
    from kindsl.model.random_tree import random_tree

    robot = random_tree(10, seed=3, branching=0.0, prismatic=0.0, user_frames=0)
    fn = next(f for f in build_functions(robot, []) if f.name == "inverse_dynamics")
    g = fn.graph
    reached = g.reachable(fn.roots())
    offset = [i for i in reached if g.op[i] in ("sin", "cos") and g.op[g.args[i][0]] != "in"]
    assert offset, "the chain has no turned frame: pick another seed"
    for backend, suffix, call in (("c", "_dynamics.c", " = sin("), ("cpp", "_impl.hpp", " = sin(")):
        src = next(text for name, text in generate_files(robot, backend).items()
                   if name.endswith(suffix))
        body = src[src.index("inverse_dynamics("):]
        angles = body[body.index("trig_x["):].split(";")[0]  # the statement, maybe wrapped
        assert " + " in angles or " - " in angles, angles
        assert call not in body.split("\n}\n")[0], backend

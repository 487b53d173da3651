"""The inline sin/cos kernel (kindsl/backends/c/sincos.py) against the C library.

    .venv/bin/python scripts/sincos_check.py

Compiles the C backend's kindsl_sincos with gcc -O3 into a small program that
(1) compares it with libm's sin and cos on 4e6 random angles in [-10, 10] and
[-1e4, 1e4], in ulps (the kernel promises 2), and (2) times it on 1000 states of
N angles (the fastest of 7 passes), for the numbers of joints of the benchmark's robots.
"""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

from kindsl.backends.c.sincos import scalar_helper

MAIN = r"""
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
@HELPER@
static double ulps(double got, double want)
{
    double w = fabs(want);
    return fabs(got - want) / (nextafter(w, INFINITY) - w);
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e9 + t.tv_nsec;
}

/* the fastest of 7 passes of 200 x 1000 calls (the first warms up; the machine is
 * shared, so one pass can take the load of the moment) */
#define TIME(N) do { \
    static double x[1000][N], s[N], c[N]; double acc = 0, t0, best = 1e300; int p, r, i; \
    for (i = 0; i < 1000; ++i) for (r = 0; r < N; ++r) x[i][r] = 3 * sin(0.37 * i + r); \
    for (p = 0; p < 7; ++p) { \
        t0 = now(); \
        for (r = 0; r < 200; ++r) for (i = 0; i < 1000; ++i) { \
            kindsl_sincos(N, x[i], s, c); acc += s[N - 1] + c[0]; } \
        best = fmin(best, (now() - t0) / 2e5); } \
    printf("%2d angles: %5.1f ns a call, %.2f ns an angle (%g)\n", N, best, best / N, \
           acc); } while (0)

int main(void)
{
    static double x[1000], s[1000], c[1000];
    double worst = 0;
    long beyond = 0, beyond2 = 0, n = 0;
    int r, k;
    srand(1);
    for (r = 0; r < 4000; ++r) {
        for (k = 0; k < 1000; ++k)
            x[k] = ((double)rand() / RAND_MAX - 0.5) * (r % 2 ? 20.0 : 2e4);
        kindsl_sincos(1000, x, s, c);
        for (k = 0; k < 1000; ++k, ++n) {
            double us = ulps(s[k], sin(x[k])), uc = ulps(c[k], cos(x[k]));
            worst = fmax(worst, fmax(us, uc));
            beyond += us > 1 || uc > 1;
            beyond2 += us > 2 || uc > 2;
        }
    }
    printf("%ld of %ld angles beyond 1 ulp of libm, %ld beyond 2; worst %.2f ulp\n", beyond, n,
           beyond2, worst);
    TIME(6); TIME(7); TIME(12); TIME(32);
    return 0;
}
"""


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        src, exe = Path(tmp) / "check.c", Path(tmp) / "check"
        src.write_text(MAIN.replace("@HELPER@", scalar_helper()), encoding="utf-8")
        subprocess.run(["gcc", "-std=c99", "-O3", "-DNDEBUG", str(src), "-o", str(exe), "-lm"],
                       check=True)
        subprocess.run([str(exe)], check=True)


if __name__ == "__main__":
    main()

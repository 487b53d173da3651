"""The inline sine and cosine of the C and C++ backends and of kindsl.compile's lanes:
their numbers and tables here, their C text in backends/templates/sincos.c.j2.

All spell the same IEEE operations in the same order, one over doubles, one over
two-lane GCC vectors (SSE2's packed doubles) and one over kindsl.compile's lanes,
so that a batch gives the same bits as one state at a time:
- n = round(x 64/pi) by the rounding trick, and r = x - n pi/64 by Cody-Waite
  reduction with pi/64 in three parts (fdlibm's rem_pio2 parts over 32: exact
  products for |n| < 2^20, so |r| stays accurate near multiples of pi/64);
- sin r and cos r - 1 by their Taylor series, short on |r| <= pi/128;
- sin x = S + (S (cos r - 1) + C sin r), cos x = C + (C (cos r - 1) - S sin r),
  with S, C = sin, cos (n pi/64) from a table of 128 correctly rounded values
  (n mod 128: the whole turn, no quadrant logic).
The kernel's latency starts every dynamics function's critical path (the first
joints wait for it), so the series are short and start before the reduction's last
correction, which only sin's leading term reads: about 60% of the time of fdlibm's
reduction to [-pi/4, pi/4] and its degree-13 kernels. Errors: within 2 ulp of the C
library's (the last addition can cancel half of S near a zero of sin or cos).
The C library is used where the reduction is not exact (|x| >= LIMIT, NaN) and
under -ffast-math, which would fold the rounding trick.
"""

from __future__ import annotations

from decimal import Decimal, localcontext
from functools import cache

from kindsl.backends.common import render_snippet
from kindsl.ir.constants import Named

LIMIT = "5e4"  # |x| < LIMIT: |n| = |x| 64/pi < 2^20, fn * PI64[0] exact
TABLE = 128  # table entries: n mod TABLE, steps of pi/64 over the whole turn
# the kernel's numbers, named in its C text (before the tables), each with where it comes from
ROUND = Named("kindsl_round", 6755399441055744.0,
              "1.5 2^52: x + it - it is x (|x| < 2^51) rounded to an integer, which x + it "
              "holds in its low bits")
SIXTY_FOUR_OVER_PI = Named("kindsl_64_over_pi", 20.371832715762604,
                           "64/pi, correctly rounded")
PI64 = (Named("kindsl_pi64_1", 0.049087385210441425,
              "pi/64 in three parts for the Cody-Waite reduction, their sum within 4e-39 of "
              "it: fdlibm's pi/2 parts pio2_1, pio2_2 and pio2_2t (e_rem_pio2.c: 33, 33 "
              "and 53 bits) over 32, exactly"),
        Named("kindsl_pi64_2", 1.8990939082199894e-12, ""),
        Named("kindsl_pi64_3", 6.319582027487346e-23, ""))
SIN = (Named("kindsl_sin_3", -0.16666666666666666,
             "the Taylor coefficients of r^3, r^5 and r^7 in sin r: -1/3!, 1/5! and -1/7!, "
             "correctly rounded (sin r to under 1e-19 for |r| <= pi/128)"),
       Named("kindsl_sin_5", 0.008333333333333333, ""),
       Named("kindsl_sin_7", -0.0001984126984126984, ""))
COS = (Named("kindsl_cos_2", -0.5,
             "the Taylor coefficients of r^2, r^4 and r^6 in cos r: -1/2!, 1/4! and -1/6!, "
             "correctly rounded (cos r as accurate)"),
       Named("kindsl_cos_4", 0.041666666666666664, ""),
       Named("kindsl_cos_6", -0.001388888888888889, ""))
NUMBERS = (ROUND, SIXTY_FOUR_OVER_PI, *PI64, *SIN, *COS)


@cache
def tables() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """sin and cos of k pi/64 for k < 128, correctly rounded (Decimal series, 60 digits)."""
    with localcontext() as ctx:
        ctx.prec = 60
        pi = Decimal("3.14159265358979323846264338327950288419716939937510582097494459")
        sines, cosines = [], []
        for k in range(TABLE):
            x = pi * k * 2 / TABLE
            s, c, term, i = Decimal(0), Decimal(0), Decimal(1), 0
            while abs(term) > Decimal(10) ** -58 or i < 4:
                if i % 2:
                    s += term if i % 4 == 1 else -term
                else:
                    c += term if i % 4 == 0 else -term
                i += 1
                term = term * x / i
            # exact zeros stay zeros (the series leaves 1e-59 there)
            sines.append(0.0 if abs(s) < Decimal(10) ** -40 else float(s))
            cosines.append(0.0 if abs(c) < Decimal(10) ** -40 else float(c))
    return tuple(sines), tuple(cosines)


def _render(part: str, lanes: int = 0) -> str:
    """One part of backends/templates/sincos.c.j2, with this module's numbers."""
    sines, cosines = tables()
    def names(named: tuple[Named, ...]) -> tuple[str, ...]:
        return tuple(n.name for n in named)

    num = {"limit": LIMIT, "round": ROUND.name, "sixty_four_over_pi": SIXTY_FOUR_OVER_PI.name,
           "pi64": names(PI64), "sin": names(SIN), "cos": names(COS), "mask": TABLE - 1}
    return render_snippet("sincos.c.j2", part=part, lanes=lanes, num=num, numbers=NUMBERS,
                          sines=sines, cosines=cosines)


def table_text() -> str:
    """The kernel's numbers and two tables as C++ definitions (static const), without a
    trailing newline."""
    return _render("tables")


def scalar_helper() -> str:
    """static kindsl_sincos(n, x, s, c) over doubles: two angles at a time in a vector of
    two with GCC or Clang, one at a time otherwise; the same bits."""
    return _render("scalar")


def cpp_kernel() -> str:
    """The C++ backend's kindsl_sincos<N> body for double (angles x, out s and c), after
    its check that every |x| < LIMIT: the C helper's operations."""
    return _render("cpp")


def vector_helper(lanes: int) -> str:
    """static kl_sincos(x, &s, &c) over kl_vec lanes: the scalar helper's operations."""
    return _render("vector", lanes)

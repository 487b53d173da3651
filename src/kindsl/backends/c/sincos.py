"""C text of the inline sine and cosine of the C and C++ backends and of kindsl.compile's lanes.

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

LIMIT = "5e4"  # |x| < LIMIT: |n| = |x| 64/pi < 2^20, fn * _PI64[0] exact
TABLE = 128  # table entries: n mod TABLE, steps of pi/64 over the whole turn
# round(x 64/pi) by adding 1.5 2^52: the integer ends up in the low bits of t
_ROUND = "6755399441055744.0"
_SIXTY_FOUR_OVER_PI = "20.371832715762604"
# pi/64 in three parts: fdlibm's pi/2 parts (33, 33 and 53 bits) over 32, exactly
_PI64 = ("0.049087385210441425", "1.8990939082199894e-12", "6.319582027487346e-23")
# Taylor coefficients: sin r - r and cos r - 1 to under 1e-19 for |r| <= pi/128
_SIN = ("-0.16666666666666666", "0.008333333333333333", "-0.0001984126984126984")
_COS = ("-0.5", "0.041666666666666664", "-0.001388888888888889")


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


def table_lines(const: str, guard: bool = False) -> list[str]:
    """The two tables as C (or C++) definitions, `const` being e.g. "static const";
    `guard`: once per C file (a macro), for sources with both helpers."""
    lines = ["#ifndef KINDSL_TRIG_TABLES", "#define KINDSL_TRIG_TABLES"] if guard else []
    for name, values in zip(("kindsl_sin_table", "kindsl_cos_table"), tables(), strict=True):
        lines.append(f"{const} double {name}[{TABLE}] = {{")
        for k in range(0, TABLE, 4):
            lines.append("    " + ", ".join(repr(v) for v in values[k:k + 4]) + ",")
        lines[-1] = lines[-1][:-1] + "};"  # no trailing comma: clang-format keeps the rows
    return [*lines, "#endif"] if guard else lines


def _horner(c: tuple[str, ...]) -> str:
    return f"({c[0]} + z * ({c[1]} + z * {c[2]}))"


def _kernel(real: str, bits: str, indent: str, load: str, index: list[str],
            gather: str, store: list[str]) -> list[str]:
    """The reduction, the series and the table: the angle `load` in; `index` turns t's
    bits into n (mod TABLE), `gather` spells a table read at n ({table}), `store`
    writes so and co."""
    body = [
        f"const {real} a = {load};",
        "/* n = round(a 64/pi): in the low bits of t, and as a double in fn */",
        f"const {real} t = a * {_SIXTY_FOUR_OVER_PI} + {_ROUND};",
        f"const {real} fn = t - {_ROUND};",
        "/* y = a - fn pi/64, pi/64 in three parts: exact products, so that angles near",
        " * a multiple of pi/64 keep their small remainder accurate */",
        f"const {real} r1 = a - fn * {_PI64[0]};",
        f"const {real} w1 = fn * {_PI64[1]};",
        f"const {real} r2 = r1 - w1;",
        f"const {real} y = r2 - (fn * {_PI64[2]} - ((r1 - r2) - w1));",
        "/* the series start from r2, y less its last correction (under 1e-16 of it):",
        " * they need not wait for y, which only sin's leading term reads */",
        f"const {real} z = r2 * r2;",
        f"const {real} sr = y",
        f"    + (r2 * z) * {_horner(_SIN)};",
        f"const {real} cm = z * {_horner(_COS)};",
        f"{bits} n;",
        *index,
        "{",
        f"    const {real} S = {gather.format(table='kindsl_sin_table')};",
        f"    const {real} C = {gather.format(table='kindsl_cos_table')};",
        "    /* sin(n pi/64 + y) and cos(n pi/64 + y), the table's value added last */",
        f"    const {real} so = S + (S * cm + C * sr);",
        f"    const {real} co = C + (C * cm - S * sr);",
        *("    " + line for line in store),
        "}",
    ]
    return [indent + line for line in body]


def _lanes(real: str, count: int, cpp: bool = False) -> str:
    """A `real` vector of `count` table reads at n's lanes ({table}: the table's name);
    C++ spells it without the cast."""
    reads = ", ".join(f"{{table}}[n[{j}]]" for j in range(count))
    return (f"{real}{{{{" if cpp else f"({real}){{{{") + reads + "}}"


def _loops(count: str, x: str, s: str, c: str, uint: str, memcpy: str, cpp: bool) -> list[str]:
    """The C and C++ kernels' loops over `count` angles x (out s and c), after `int k = 0;`:
    two at a time in GCC vectors, then one at a time; the same operations."""
    pair = _kernel("kindsl_sc2", "kindsl_sc2b", "        ", "x2", ["n = (kindsl_sc2b)t & 127;"],
                   _lanes("kindsl_sc2", 2, cpp),
                   [f"{memcpy}(&{s}[k], &so, sizeof so);", f"{memcpy}(&{c}[k], &co, sizeof co);"])
    one = _kernel("double", uint, "        ", f"{x}[k]",
                  [f"{memcpy}(&n, &t, sizeof n);", "n &= 127;"], "{table}[n]",
                  [f"{s}[k] = so;", f"{c}[k] = co;"])
    return [
        "#if defined(__GNUC__) && !defined(KINDSL_NO_VECTORS)",
        "    typedef double kindsl_sc2 __attribute__((vector_size(16)));",
        f"    typedef {uint} kindsl_sc2b __attribute__((vector_size(16)));",
        f"    for (; k + 2 <= {count}; k += 2) {{",
        "        kindsl_sc2 x2;",
        f"        {memcpy}(&x2, &{x}[k], sizeof x2);",
        "        {",
        *["    " + line for line in pair],
        "        }",
        "    }",
        "#endif",
        f"    for (; k < {count}; ++k) {{",
        *one,
        "    }",
    ]


def _fallback(k: str, count: str, x: str, s: str, c: str) -> list[str]:
    """The library's sin and cos where the reduction is not exact, after the kernel: one
    flag first, so that the compiler cannot turn the rare branch into a library call
    per angle and a select (GCC 12 did; benchmarks/HISTORY.md)."""
    return [
        "    {",
        "        int big = 0;",
        f"        for ({k} = 0; {k} < {count}; ++{k})",
        f"            big |= !(fabs({x}) < {LIMIT});",
        "        if (big)",
        f"            for ({k} = 0; {k} < {count}; ++{k})",
        f"                if (!(fabs({x}) < {LIMIT})) {{",
        f"                    {s} = sin({x});",
        f"                    {c} = cos({x});",
        "                }",
        "    }",
    ]


def scalar_helper() -> str:
    """static kindsl_sincos(n, x, s, c) over doubles: two angles at a time in a vector of
    two with GCC or Clang, one at a time otherwise; the same bits."""
    lines = [
        "/* sin and cos of n angles at once: n pi/64 from a table and the remainder's",
        " * series (backends/c/sincos.py; within 2 ulp of the C library's), branch-free,",
        " * two angles per instruction with GCC or Clang; the C library's where",
        f" * |x| >= {LIMIT} or NaN, and under -ffast-math (which would fold the rounding). */",
        *table_lines("static const", guard=True),
        "",
        "static inline void kindsl_sincos(int count, const double *restrict angles,",
        "    double *restrict sines, double *restrict cosines)",
        "{",
        "    int k = 0;",
        "#if !defined(__FAST_MATH__)",
        *_loops("count", "angles", "sines", "cosines", "uint64_t", "memcpy", cpp=False),
        *_fallback("k", "count", "angles[k]", "sines[k]", "cosines[k]"),
        "#else",
        "    for (; k < count; ++k) {",
        "        sines[k] = sin(angles[k]);",
        "        cosines[k] = cos(angles[k]);",
        "    }",
        "#endif",
        "}",
    ]
    return "\n".join(lines) + "\n"


def cpp_kernel() -> str:
    """The C++ backend's kindsl_sincos<N> body for double (angles x, out s and c), after
    its check that every |x| < LIMIT: the C helper's operations."""
    return "\n".join(["    int k = 0;",
                      *_loops("N", "x", "s", "c", "std::uint64_t", "std::memcpy", cpp=True)])


def vector_helper(lanes: int) -> str:
    """static kl_sincos(x, &s, &c) over kl_vec lanes: the scalar helper's operations."""
    lines = [
        f"typedef unsigned long long kl_bits __attribute__((vector_size({8 * lanes})));",
        "",
        *table_lines("static const", guard=True),
        "",
        "/* kindsl_sincos's operations, lane by lane (the same bits) */",
        "static inline void kl_sincos(kl_vec angle, kl_vec *sine, kl_vec *cosine)",
        "{",
        "    int j;",
        "#if !defined(__FAST_MATH__)",
        "    {",
        *_kernel("kl_vec", "kl_bits", "        ", "angle", ["n = (kl_bits)t & 127;"],
                 _lanes("kl_vec", lanes),
                 ["*sine = so;", "*cosine = co;"]),
        "    }",
        *_fallback("j", str(lanes), "angle[j]", "(*sine)[j]", "(*cosine)[j]"),
        "#else",
        f"    for (j = 0; j < {lanes}; ++j) {{",
        "        (*sine)[j] = sin(angle[j]);",
        "        (*cosine)[j] = cos(angle[j]);",
        "    }",
        "#endif",
        "}",
    ]
    return "\n".join(lines) + "\n"

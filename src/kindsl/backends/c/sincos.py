"""C text of the inline sine and cosine of the C and C++ backends and of kindsl.compile's lanes.

All spell the same IEEE operations in the same order (Cody-Waite reduction by
pi/2, fdlibm's minimax kernels on [-pi/4, pi/4], bit selects for the quadrant),
one over doubles, one over GCC vector lanes, so that a batch gives the same bits
as one state at a time. The C library is used where the reduction is not exact
(|x| >= 1e5, NaN) and under -ffast-math, which would fold the rounding trick.
"""

from __future__ import annotations

# round(x 2/pi) by adding 1.5 2^52: the integer ends up in the low bits of t
_ROUND = "6755399441055744.0"
_TWO_OVER_PI = "6.36619772367581382433e-01"
# pi/2 in three parts (fdlibm's rem_pio2): fn * part is exact for |fn| < 2^20
_PIO2 = ("1.57079632673412561417e+00", "6.07710050630396597660e-11",
         "2.02226624879595063154e-21")
_SIN = ("-1.66666666666666324348e-01", "8.33333333332248946124e-03",
        "-1.98412698298579493134e-04", "2.75573137070700676789e-06",
        "-2.50507602534068634195e-08", "1.58969099521155010221e-10")
_COS = ("4.16666666666666019037e-02", "-1.38888888888741095749e-03",
        "2.48015872894767294178e-05", "-2.75573143513906633035e-07",
        "2.08757232129817482790e-09", "-1.13596475577881948265e-11")


def _estrin(c: tuple[str, ...], indent: str) -> str:
    """c0 + c1 z + ... + c5 z^5 in Estrin's form: pairs first, a shorter chain."""
    more = f"\n{indent}    "
    return (f"(({c[0]} + z * {c[1]}){more}+ z2 * ({c[2]} + z * {c[3]}){more}"
            f"+ z4 * ({c[4]} + z * {c[5]}))")


def _kernel(real: str, bits: str, indent: str, load: str, unpack: list[str],
            pack: list[str]) -> list[str]:
    """The reduction and the kernels: the angle `load` in, bit patterns `so` and `co` out."""
    body = [
        f"const {real} a = {load};",
        "/* n = round(a 2/pi): in the low bits of t, and as a double in fn */",
        f"const {real} t = a * {_TWO_OVER_PI} + {_ROUND};",
        f"const {real} fn = t - {_ROUND};",
        "/* a - fn pi/2, pi/2 in three parts (fdlibm's rem_pio2): exact products, so that",
        " * angles near a multiple of pi/2 keep their small sin or cos accurate */",
        f"const {real} r1 = a - fn * {_PIO2[0]};",
        f"const {real} w1 = fn * {_PIO2[1]};",
        f"const {real} r2 = r1 - w1;",
        f"const {real} w2 = fn * {_PIO2[2]} - ((r1 - r2) - w1);",
        f"const {real} y = r2 - w2;",
        f"const {real} z = y * y;",
        "/* the kernels' polynomials in Estrin's form (pairs first: a shorter chain) */",
        f"const {real} z2 = z * z;",
        f"const {real} z4 = z2 * z2;",
        f"const {real} s0 = y + (z * y) * {_estrin(_SIN, indent)};",
        f"const {real} r = z * {_estrin(_COS, indent)};",
        f"const {real} hz = 0.5 * z;",
        f"const {real} w = 1.0 - hz;",
        f"const {real} c0 = w + (((1.0 - w) - hz) + z * r);",
        f"{bits} n, sb, cb, odd, so, co;",
        *unpack,
        "/* quadrant n mod 4: odd swaps sin and cos, then the signs */",
        "odd = 0 - (n & 1);",
        "so = ((cb & odd) | (sb & ~odd)) ^ ((n & 2) << 62);",
        "co = ((sb & odd) | (cb & ~odd)) ^ (((n + 1) & 2) << 62);",
        *pack,
    ]
    return [indent + line for line in body]


def scalar_helper() -> str:
    """static kindsl_sincos(n, x, s, c) over doubles: the loop the compiler vectorises."""
    lines = [
        "/* sin and cos of n angles at once: Cody-Waite reduction by pi/2 and fdlibm's",
        " * minimax kernels on [-pi/4, pi/4] (errors under 1 ulp, as the C library's),",
        " * branch-free so that the compiler vectorises the loop; the C library's where",
        " * |x| >= 1e5 or NaN, and under -ffast-math (which would fold the rounding). */",
        "static inline void kindsl_sincos(int count, const double *restrict angles,",
        "                                 double *restrict sines, double *restrict cosines)",
        "{",
        "    int k;",
        "#if !defined(__FAST_MATH__)",
        "    for (k = 0; k < count; ++k) {",
        *_kernel("double", "uint64_t", "        ", "angles[k]",
                 ["memcpy(&n, &t, sizeof n);", "memcpy(&sb, &s0, sizeof sb);",
                  "memcpy(&cb, &c0, sizeof cb);"],
                 ["memcpy(&sines[k], &so, sizeof so);",
                  "memcpy(&cosines[k], &co, sizeof co);"]),
        "    }",
        "    for (k = 0; k < count; ++k)",
        "        if (!(fabs(angles[k]) < 1e5)) {",
        "            sines[k] = sin(angles[k]);",
        "            cosines[k] = cos(angles[k]);",
        "        }",
        "#else",
        "    for (k = 0; k < count; ++k) {",
        "        sines[k] = sin(angles[k]);",
        "        cosines[k] = cos(angles[k]);",
        "    }",
        "#endif",
        "}",
    ]
    return "\n".join(lines) + "\n"


def cpp_kernel() -> str:
    """The body of the C++ backend's kindsl_sincos loop (angle x[k]): the same operations."""
    return "\n".join(_kernel(
        "double", "std::uint64_t", "        ", "x[k]",
        ["std::memcpy(&n, &t, sizeof n);", "std::memcpy(&sb, &s0, sizeof sb);",
         "std::memcpy(&cb, &c0, sizeof cb);"],
        ["std::memcpy(&s[k], &so, sizeof so);", "std::memcpy(&c[k], &co, sizeof co);"]))


def vector_helper(lanes: int) -> str:
    """static kl_sincos(x, &s, &c) over kl_vec lanes: the scalar helper's operations."""
    lines = [
        f"typedef unsigned long long kl_bits __attribute__((vector_size({8 * lanes})));",
        "",
        "/* kindsl_sincos's operations, lane by lane (the same bits) */",
        "static inline void kl_sincos(kl_vec angle, kl_vec *sine, kl_vec *cosine)",
        "{",
        "    int j;",
        "#if !defined(__FAST_MATH__)",
        "    {",
        *_kernel("kl_vec", "kl_bits", "        ", "angle",
                 ["n = (kl_bits)t;", "sb = (kl_bits)s0;", "cb = (kl_bits)c0;"],
                 ["*sine = (kl_vec)so;", "*cosine = (kl_vec)co;"]),
        "    }",
        f"    for (j = 0; j < {lanes}; ++j)",
        "        if (!(fabs(angle[j]) < 1e5)) {",
        "            (*sine)[j] = sin(angle[j]);",
        "            (*cosine)[j] = cos(angle[j]);",
        "        }",
        "#else",
        f"    for (j = 0; j < {lanes}; ++j) {{",
        "        (*sine)[j] = sin(angle[j]);",
        "        (*cosine)[j] = cos(angle[j]);",
        "    }",
        "#endif",
        "}",
    ]
    return "\n".join(lines) + "\n"

"""Counters of what makes generated C and C++ hard to read (issue 18), for the tests."""

from __future__ import annotations

import re

from kindsl.ir.constants import LONG_DIGITS, significant_digits

# a named constant's declaration, to its semicolon: `static const double k_x = ...;`,
# `inline constexpr double k_x = ...;`, a table `static const double t[4] = {...};`
_DECLARATION = re.compile(r"^[ \t]*(?:static const|(?:inline )?constexpr)\b[^;]*;",
                          re.MULTILINE | re.DOTALL)
_COMMENT = re.compile(r"/\*.*?\*/|//[^\n]*", re.DOTALL)
_NUMBER = re.compile(r"(?<![\w.])(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def long_literals(text: str) -> int:
    """The numeric literals of over LONG_DIGITS significant digits in C or C++ text,
    outside comments and named-constant declarations."""
    code = _COMMENT.sub(" ", _DECLARATION.sub(" ", text))
    return sum(significant_digits(m.group()) > LONG_DIGITS for m in _NUMBER.finditer(code))

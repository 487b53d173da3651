"""Counts of what makes generated code hard to read (issue 18), for the tests.

A section is the run of lines after one `-- title` comment (C's `/* -- */`, C++'s
`// -- `, Python's `# -- `, Octave's `% -- `) up to the next, or up to the end of
its function (a line that starts in column 0). An anonymous temporary is a `tN`.
"""

from __future__ import annotations

import re

from kindsl.ir.constants import LONG_DIGITS, significant_digits

# a named constant's declaration, to its semicolon: `static const double k_x = ...;`,
# `inline constexpr double k_x = ...;`, a table `static const double t[4] = {...};`
_DECLARATION = re.compile(r"^[ \t]*(?:static const|(?:inline )?constexpr)\b[^;]*;",
                          re.MULTILINE | re.DOTALL)
_COMMENTS = re.compile(r"/\*.*?\*/|//[^\n]*", re.DOTALL)
_NUMBER = re.compile(r"(?<![\w.])(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def long_literals(text: str) -> int:
    """The numeric literals of over LONG_DIGITS significant digits in C or C++ text,
    outside comments and named-constant declarations."""
    code = _COMMENTS.sub(" ", _DECLARATION.sub(" ", text))
    return sum(significant_digits(m.group()) > LONG_DIGITS for m in _NUMBER.finditer(code))


_HEADER = re.compile(r"^\s*(?:/\*|//|#|%) -- ")
_DEF = re.compile(r"^\s*(?:const\s+)?(?:[\w:<>]+\s+)?(t\d+)\s*=(?!=)")
_TEMP = re.compile(r"\bt\d+\b")
_COMMENT_LINE = re.compile(r"^\s*(?:/\*|//|#|%)")


def outside_reads(text: str) -> int:
    """Reads of anonymous temporaries outside the section that defines them."""
    block = 0
    defined: dict[str, int] = {}  # temporary -> the block of its definition
    count = 0
    for line in text.splitlines():
        if _HEADER.match(line) or (line and not line[0].isspace()):
            block += 1
            if line and not line[0].isspace():
                defined.clear()  # a function's temporaries are its own
            continue
        if _COMMENT_LINE.match(line):
            continue
        m = _DEF.match(line)
        body = line[m.end():] if m else line
        count += sum(defined.get(name, block) != block for name in _TEMP.findall(body))
        if m:
            defined[m.group(1)] = block
    return count


def long_lines(text: str, limit: int = 120) -> int:
    """Lines longer than limit characters."""
    return sum(len(line) > limit for line in text.splitlines())


def longest_line(text: str) -> int:
    """The length of the longest line."""
    return max((len(line) for line in text.splitlines()), default=0)


# the scheduler's fallback for a crossing temporary with no hint: its step's initials, its
# link and its number (`ci_LF_upperleg_t12`, `p_bf_LF_hipassembly_t266` for a pair)
_FALLBACK = re.compile(r"\b[A-Za-z]\w*_t\d+\b")


def fallback_names(text: str) -> int:
    """The distinct fallback names of crossing temporaries (not named after a quantity)."""
    return len(set(_FALLBACK.findall(_COMMENTS.sub(" ", text))))

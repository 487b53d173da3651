"""Counts of what makes generated code hard to read, for the readability tests.

A section is the run of lines after one `-- title` comment (C's `/* -- */`, C++'s
`// -- `, Python's `# -- `, Octave's `% -- `) up to the next, or up to the end of
its function (a line that starts in column 0). An anonymous temporary is a `tN`.
"""

from __future__ import annotations

import re

_HEADER = re.compile(r"^\s*(?:/\*|//|#|%) -- ")
_DEF = re.compile(r"^\s*(?:const\s+)?(?:[\w:<>]+\s+)?(t\d+)\s*=(?!=)")
_TEMP = re.compile(r"\bt\d+\b")
_COMMENT = re.compile(r"^\s*(?:/\*|//|#|%)")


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
        if _COMMENT.match(line):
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

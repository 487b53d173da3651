"""Source text with positions: offsets to line and column, and reading files safely."""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from kindsl.diagnostics import Diagnostic, Severity, SourceLoc, not_a_file


@dataclass(frozen=True)
class SourceText:
    """The text of one input file; `loc(offset)` gives 1-based line and column.

    A column counts characters (a tab is one column), as the caret of
    `Diagnostic.render` does.
    """

    file: str
    text: str
    _starts: list[int] = field(default_factory=list, compare=False, repr=False)

    def __post_init__(self) -> None:
        self._starts.extend([0, *(m.end() for m in re.finditer("\n", self.text))])

    def loc(self, offset: int) -> SourceLoc:
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self._starts, offset) - 1
        return SourceLoc(self.file, line + 1, offset - self._starts[line] + 1)

    def node_loc(self, node: Any) -> SourceLoc:
        """Where a textX object starts."""
        return self.loc(int(getattr(node, "_tx_position", 0)))

    def name_loc(self, node: Any, name: str) -> SourceLoc:
        """Where `name` (a declared name) first appears as a word inside a textX object."""
        start = int(getattr(node, "_tx_position", 0))
        end = int(getattr(node, "_tx_position_end", len(self.text)))
        # str.find, not a regex per name: big models have thousands of names
        text, at = self.text, self.text.find(name, start, end)
        while at >= 0 and (_is_word(text, at - 1, end) or _is_word(text, at + len(name), end)):
            at = text.find(name, at + 1, end)
        return self.loc(at if at >= 0 else start)


def _is_word(text: str, i: int, end: int) -> bool:
    """Whether text[i], before `end`, is a word character (regex `\\w`)."""
    return 0 <= i < min(end, len(text)) and (text[i].isalnum() or text[i] == "_")


def read_source(path: Path, expected: str = "a text file"
                ) -> tuple[SourceText | None, list[Diagnostic]]:
    """Read a UTF-8 file; a file that is not text gives a located error, not an exception."""
    file = str(path)
    problem = not_a_file(path, expected)
    if problem is not None:
        return None, [problem]
    try:
        data = path.read_bytes()
    except OSError as e:
        return None, [Diagnostic(SourceLoc(file), Severity.ERROR, "file-unreadable",
                                 f"cannot read file: {e.strerror or e}")]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        good = data[:e.start].decode("utf-8")
        loc = SourceText(file, good).loc(len(good))
        return None, [Diagnostic(loc, Severity.ERROR, "not-utf8",
                                 f"the file is not UTF-8 text (byte 0x{data[e.start]:02x})")]
    if "\x00" in text:
        src = SourceText(file, text)
        return None, [Diagnostic(src.loc(text.index("\x00")), Severity.ERROR, "binary-file",
                                 "the file contains a NUL byte: not a text file")]
    return SourceText(file, text.removeprefix("\ufeff")), []

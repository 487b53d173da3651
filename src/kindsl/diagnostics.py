"""Diagnostics shared by every front end: located, gcc-style, collected not thrown one by one."""

from __future__ import annotations

import difflib
import json
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from enum import StrEnum
from pathlib import Path


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True)
class SourceLoc:
    """A position in a source file; line and column count from 1."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    """One finding about an input file.

    `code` is a stable kebab-case identifier (for editors and tests), `message`
    the human sentence, `hint` an optional follow-up such as "did you mean".
    """

    loc: SourceLoc
    severity: Severity
    code: str
    message: str
    hint: str = ""

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def render(self, source_lines: Sequence[str] | None = None) -> str:
        """gcc-style text: `file:line:col: error: message`, the source line and a caret."""
        out = [f"{self.loc}: {self.severity.value}: {self.message}"]
        if source_lines is not None and 0 < self.loc.line <= len(source_lines):
            text = source_lines[self.loc.line - 1].rstrip("\n").expandtabs(1)
            out.append(f"  {text}")
            out.append("  " + " " * max(self.loc.col - 1, 0) + "^")
        if self.hint:
            out.append(f"  note: {self.hint}")
        return "\n".join(out)

    def to_json(self) -> dict[str, object]:
        d = asdict(self)
        loc = d.pop("loc")
        return {
            "file": loc["file"],
            "line": loc["line"],
            "column": loc["col"],
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
            **({"hint": self.hint} if self.hint else {}),
        }


@dataclass
class DiagnosticSink:
    """Collects diagnostics during one run; `strict` turns warnings into errors."""

    strict: bool = False
    items: list[Diagnostic] = field(default_factory=list)

    def add(self, diag: Diagnostic) -> None:
        if self.strict and diag.severity is Severity.WARNING:
            diag = Diagnostic(diag.loc, Severity.ERROR, diag.code, diag.message, diag.hint)
        self.items.append(diag)

    def error(self, loc: SourceLoc, code: str, message: str, hint: str = "") -> None:
        self.add(Diagnostic(loc, Severity.ERROR, code, message, hint))

    def warning(self, loc: SourceLoc, code: str, message: str, hint: str = "") -> None:
        self.add(Diagnostic(loc, Severity.WARNING, code, message, hint))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)

    def sorted(self) -> list[Diagnostic]:
        return sorted(self.items, key=lambda d: (d.loc.file, d.loc.line, d.loc.col))


class KindslError(Exception):
    """A user error: carries diagnostics; the CLI prints them and exits non-zero."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join(f"{d.loc}: {d.severity.value}: {d.message}"
                                   for d in self.diagnostics))

    @classmethod
    def single(cls, loc: SourceLoc, code: str, message: str, hint: str = "") -> KindslError:
        return cls([Diagnostic(loc, Severity.ERROR, code, message, hint)])


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """A 'did you mean' hint for a misspelled name, or '' when nothing is close."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else ""


def and_more(names: Sequence[str], what: str = "joints", shown: int = 8) -> str:
    """' (and 3 more joints: b, c, d)' after the first of many items alike, or '' for
    none: one warning for them all (damping, mimic, massless), not one line each."""
    if not names:
        return ""
    listed = ", ".join(names[:shown]) + (", ..." if len(names) > shown else "")
    return f" (and {len(names)} more {what}: {listed})"


def not_a_file(path: Path, expected: str) -> Diagnostic | None:
    """The error for a path that names no regular file (none, or a directory), or None;
    `expected` says what should be there ("a .dtdsl file")."""
    if path.is_file():
        return None
    if path.is_dir():
        return Diagnostic(SourceLoc(str(path)), Severity.ERROR, "is-directory",
                          f"is a directory, not a file: expected {expected}",
                          "name the files in it")
    return Diagnostic(SourceLoc(str(path)), Severity.ERROR, "file-not-found", "no such file")


def render_all(diags: Iterable[Diagnostic], fmt: str = "text") -> str:
    """Render diagnostics as text (with source excerpts) or as a JSON array."""
    diags = list(diags)
    if fmt == "json":
        return json.dumps([d.to_json() for d in diags], indent=2)
    cache: dict[str, list[str] | None] = {}
    parts = []
    for d in diags:
        if d.loc.file not in cache:
            try:
                with open(d.loc.file, encoding="utf-8", errors="replace") as f:
                    cache[d.loc.file] = f.readlines()
            except OSError:
                cache[d.loc.file] = None
        parts.append(d.render(cache[d.loc.file]))
    return "\n".join(parts)

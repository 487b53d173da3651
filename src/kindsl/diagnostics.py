"""Diagnostics shared by every front end: located, gcc-style, collected not thrown one by one."""

from __future__ import annotations

import dataclasses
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
    `lifted_by`, on an error, is the LoadOptions setting that would make it a
    warning ("allow_nonphysical=True"): the front end names it once (option_notes).
    """

    loc: SourceLoc
    severity: Severity
    code: str
    message: str
    hint: str = ""
    lifted_by: str = ""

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
            **({"lifted_by": cli_setting(self.lifted_by)} if self.lifted_by else {}),
        }


@dataclass
class DiagnosticSink:
    """Collects diagnostics during one run; `strict` turns warnings into errors."""

    strict: bool = False
    items: list[Diagnostic] = field(default_factory=list)

    def add(self, diag: Diagnostic) -> None:
        self.items.append(strict_error(diag) if self.strict else diag)

    def error(self, loc: SourceLoc, code: str, message: str, hint: str = "") -> None:
        self.add(Diagnostic(loc, Severity.ERROR, code, message, hint))

    def warning(self, loc: SourceLoc, code: str, message: str, hint: str = "") -> None:
        self.add(Diagnostic(loc, Severity.WARNING, code, message, hint))

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)

    def sorted(self) -> list[Diagnostic]:
        return sorted(self.items, key=lambda d: (d.loc.file, d.loc.line, d.loc.col))


def strict_error(diag: Diagnostic) -> Diagnostic:
    """A warning made an error by `strict` (one that strict=False leaves a warning)."""
    if diag.severity is not Severity.WARNING:
        return diag
    return dataclasses.replace(diag, severity=Severity.ERROR, lifted_by="strict=False")


class KindslError(Exception):
    """A user error: carries diagnostics; the CLI prints them and exits non-zero."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join([*(f"{d.loc}: {d.severity.value}: {d.message}"
                                      for d in self.diagnostics),
                                    *option_notes(self.diagnostics, cli=False)]))

    @classmethod
    def single(cls, loc: SourceLoc, code: str, message: str, hint: str = "") -> KindslError:
        return cls([Diagnostic(loc, Severity.ERROR, code, message, hint)])


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """A 'did you mean' hint for a misspelled name, or '' when nothing is close."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else ""


def cli_setting(setting: str) -> str:
    """A LoadOptions setting in the command line's words: "allow_nonphysical=True" is
    "with --allow-nonphysical", "strict=False" "without --strict"."""
    name, _, value = setting.partition("=")
    return ("with --" if value == "True" else "without --") + name.replace("_", "-")


def option_notes(diags: Sequence[Diagnostic], *, cli: bool) -> list[str]:
    """One note per setting that would make some of these errors warnings, naming it as
    the command line's option (`cli`) or as the Python keyword."""
    counts: dict[str, int] = {}
    for d in diags:
        if d.is_error and d.lifted_by:
            counts[d.lifted_by] = counts.get(d.lifted_by, 0) + 1
    notes = []
    for setting, n in counts.items():
        how = cli_setting(setting) if cli else f"with {setting} (kindsl.LoadOptions)"
        these = "the error above would be a warning" if n == 1 else (
            f"the {n} errors above would be warnings")
        notes.append(f"note: {how}, {these}")
    return notes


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
    """Render diagnostics as text (with source excerpts) or as a JSON array; the text
    ends with option_notes, in the command line's words."""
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
    return "\n".join([*parts, *option_notes(diags, cli=True)])

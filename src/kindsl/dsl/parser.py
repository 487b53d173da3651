"""textX parsing of .kindsl and .dtdsl text; syntax errors become Diagnostics."""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import Any

import textx
from textx.exceptions import TextXError, TextXSyntaxError

from kindsl.diagnostics import Diagnostic, Severity
from kindsl.dsl.source import SourceText

_HERE = Path(__file__).parent

# Friendly names for the grammar's regular expressions in "expected ..." messages.
_VALUE_PATTERNS = ("[pP][iI]", "(sin|cos)", r"(\d+", r"[-+]?(\d+")
_OPERATORS = {"*", "/", "+", "-"}
_VALUE_STARTS = {"(", "<"}


@cache
def _metamodel(grammar: str) -> Any:
    # No packrat memoization: the grammar backtracks little, and the cache made a
    # 2000-link model's parse 1.6 times slower and 2.2 times bigger.
    return textx.metamodel_from_file(str(_HERE / grammar), autokwd=True)


def parse(src: SourceText, grammar: str) -> tuple[Any | None, list[Diagnostic]]:
    """Parse with `kindsl.tx` or `dtdsl.tx`; never raises for bad input."""
    try:
        return _metamodel(grammar).model_from_str(src.text), []
    except TextXSyntaxError as e:
        return None, [_syntax_diagnostic(src, e)]
    except TextXError as e:  # semantic errors of textX itself: the grammar links nothing
        return None, [Diagnostic(src.loc(0), Severity.ERROR, "syntax-error", str(e))]
    except RecursionError:
        return None, [Diagnostic(src.loc(_too_deep_at(src.text)), Severity.ERROR, "too-deep",
                                 "expressions are nested too deeply")]


def _syntax_diagnostic(src: SourceText, e: TextXSyntaxError) -> Diagnostic:
    line, col = int(e.line or 1), int(e.col or 1)
    offset = _offset(src, line, col)
    labels: list[str] = []
    value = operator = False
    for rule in e.expected_rules or []:
        text = str(getattr(rule, "to_match", rule))
        word = text.removesuffix(r"\b")
        if text.startswith(("\\/", "(\\/")):  # the comment rules: not worth naming
            continue
        if text in _OPERATORS:
            operator = True
        elif text in _VALUE_STARTS or any(text.startswith(p) for p in _VALUE_PATTERNS):
            value = True
        elif getattr(rule, "rule_name", "") == "ID":
            labels.append("a name")
        elif re.fullmatch(r"\w+", word) or not text.startswith(("[", "(", "\\")):
            labels.append(f"'{word}'")
        else:
            labels.append(getattr(rule, "rule_name", "") or text)
    if value:
        labels.append("a value")
    if operator:
        labels.append("an operator")
    labels = list(dict.fromkeys(labels))
    expected = (", ".join(labels[:-1]) + " or " + labels[-1]) if len(labels) > 1 else (
        labels[0] if labels else "something else")
    found = _token_at(src.text, offset)
    return Diagnostic(src.loc(offset), Severity.ERROR, "syntax-error",
                      f"syntax error: expected {expected}, found {found}")


def _too_deep_at(text: str, limit: int = 50) -> int:
    """Where parentheses first nest deeper than `limit` (0 if they never do)."""
    depth = 0
    for i, ch in enumerate(text):
        depth += ch == "("
        depth -= ch == ")"
        if depth > limit:
            return i
    return 0


def _offset(src: SourceText, line: int, col: int) -> int:
    lines = src.text.split("\n")
    line = max(1, min(line, len(lines)))
    return sum(len(x) + 1 for x in lines[: line - 1]) + max(col - 1, 0)


def _token_at(text: str, offset: int) -> str:
    if offset >= len(text):
        return "the end of the file"
    m = re.compile(r"\w+|\S").match(text, offset)
    tok = m.group(0) if m else text[offset]
    return f"'{tok}'" if tok.isprintable() else repr(tok)

"""textX parsing of .kindsl and .dtdsl text; syntax errors become Diagnostics."""

from __future__ import annotations

import itertools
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

# textX (Arpeggio) parses nested values recursively, about 20 Python frames a level,
# and runs out of stack near 45 levels; its time and memory grow with a value's
# length (5000 terms: 2 s, 100000: 45 s and 1 GB). Both are bounded before parsing.
MAX_NESTING = 32  # levels of ( [ < in a value
MAX_VALUE_TOKENS = 20000  # tokens from an `=` to the next `=`, `{` or `}`
_COMMENT = re.compile(r"//[^\n]*|/\*[\s\S]*?\*/")
_DELIMITER = re.compile(r"[(\[<)\]>={}]")
_TOKEN = re.compile(r"[\w.]+|\S")
_OPEN, _CLOSE = "([<", ")]>"


@cache
def _metamodel(grammar: str) -> Any:
    # No packrat memoization: the grammar backtracks little, and the cache made a
    # 2000-link model's parse 1.6 times slower and 2.2 times bigger.
    return textx.metamodel_from_file(str(_HERE / grammar), autokwd=True)


def parse(src: SourceText, grammar: str) -> tuple[Any | None, list[Diagnostic]]:
    """Parse with `kindsl.tx` or `dtdsl.tx`; never raises for bad input."""
    text = src.text
    if grammar == "kindsl.tx":
        text = _blank_comments(text)
        too_big = _too_big(src, text)
        if too_big is not None:
            return None, [too_big]
    try:
        return _metamodel(grammar).model_from_str(text), []
    except TextXSyntaxError as e:
        return None, [_syntax_diagnostic(src, e)]
    except TextXError as e:  # semantic errors of textX itself: the grammar links nothing
        return None, [Diagnostic(src.loc(0), Severity.ERROR, "syntax-error", str(e))]
    except RecursionError:  # a caller's deep stack leaves less than MAX_NESTING needs
        return None, [Diagnostic(src.loc(_deepest(src.text)), Severity.ERROR, "too-deep",
                                 "expressions are nested too deeply")]


def _blank_comments(text: str) -> str:
    """The text with each comment's characters made spaces, its line breaks kept: every
    offset, line and column stays where it was."""
    return _COMMENT.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)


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


def _too_big(src: SourceText, text: str) -> Diagnostic | None:
    """The first value of `text` (src's, comments blanked) nested deeper than MAX_NESTING
    or longer than MAX_VALUE_TOKENS. A value runs from an `=` to the next `{` or `}`, or
    to the next `=` outside its brackets: the `=` of a named constant (`<k=0.25>`) inside
    it does not end it."""
    depth = inner = 0  # brackets open in the file, and in the current value
    start = -1
    for m in _DELIMITER.finditer(text):
        ch = m.group()
        if ch in _OPEN or ch in _CLOSE:
            step = 1 if ch in _OPEN else -1
            depth, inner = max(0, depth + step), max(0, inner + step)
            if depth > MAX_NESTING:
                return Diagnostic(src.loc(m.start()), Severity.ERROR, "too-deep",
                                  f"expressions are nested too deeply (more than "
                                  f"{MAX_NESTING} levels of ( [ <)")
        elif ch != "=" or inner == 0:
            too_long = _too_long(src, text, start, m.start())
            if too_long is not None:
                return too_long
            start, inner = (m.end() if ch == "=" else -1), 0
    return _too_long(src, text, start, len(text))


def _too_long(src: SourceText, text: str, start: int, end: int) -> Diagnostic | None:
    if start < 0 or end - start <= MAX_VALUE_TOKENS:  # none, or too short to hold that many
        return None
    tokens = _TOKEN.finditer(text, start, end)
    extra = next(itertools.islice(tokens, MAX_VALUE_TOKENS, None), None)
    if extra is None:
        return None
    return Diagnostic(src.loc(extra.start()), Severity.ERROR, "too-long",
                      f"the value is too long (more than {MAX_VALUE_TOKENS} tokens)")


def _deepest(text: str) -> int:
    """Where brackets first reach their deepest nesting."""
    depth = deepest = at = 0
    for i, ch in enumerate(text):
        depth += (ch in _OPEN) - (ch in _CLOSE)
        if depth > deepest:
            deepest, at = depth, i
    return at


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

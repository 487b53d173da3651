"""textX parsing of .kindsl and .dtdsl text; syntax errors become Diagnostics."""

from __future__ import annotations

import itertools
import re
from functools import cache
from pathlib import Path
from typing import Any

import textx
from arpeggio import EndOfFile, Not, StrMatch
from textx.exceptions import TextXError, TextXSyntaxError

from kindsl.diagnostics import Diagnostic, Severity, did_you_mean
from kindsl.dsl.source import SourceText

_HERE = Path(__file__).parent

# What "expected ..." messages say for the grammar's rules (see _label).
_A_VALUE, _AN_OPERATOR = "a value", "an operator"
_LAST = {_A_VALUE: 1, _AN_OPERATOR: 2}  # listed after the tokens and names, in this order
_OPERATORS = {"*", "/", "+", "-"}
_VALUE_STARTS = {"(", "<"}
_KEYWORD = re.compile(r"[^\W\d]\w*")
_LAST_WORD = re.compile(r"([^\W\d]\w*)\s*$")
_OTHER_OPENER = {"{": "'='", "=": "'{'"}  # `NAME {` opens a block, `NAME =` an item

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
    offset = _offset(src, int(e.line or 1), int(e.col or 1))
    # where a lookahead failed, Arpeggio's position can sit before the blanks ahead
    while offset < len(src.text) and src.text[offset].isspace():
        offset += 1
    labels = list(dict.fromkeys(filter(None, map(_label, e.expected_rules or []))))
    keywords = [x.strip("'") for x in labels if _KEYWORD.fullmatch(x.strip("'"))]
    labels.sort(key=lambda x: _LAST.get(x, 0))
    expected = (", ".join(labels[:-1]) + " or " + labels[-1]) if len(labels) > 1 else (
        labels[0] if labels else "something else")
    return Diagnostic(src.loc(offset), Severity.ERROR, "syntax-error",
                      f"syntax error: expected {expected}, found "
                      f"{_token_at(src.text, offset)}", _hint(src.text, offset, labels, keywords))


def _hint(text: str, offset: int, labels: list[str], keywords: list[str]) -> str:
    """A misspelt keyword's 'did you mean', or where a block's `}` seems missing: a
    `NAME {` where `NAME =` (or the block's end) was due, or the other way round."""
    word = _KEYWORD.match(text, offset)
    if word:
        return did_you_mean(word.group(), keywords)
    found = text[offset:offset + 1]
    before = _LAST_WORD.search(text[max(0, offset - 200):offset])
    if before and found in _OTHER_OPENER and f"'{found}'" not in labels and (
            _OTHER_OPENER[found] in labels or "'}'" in labels):
        return f"is a '}}' missing before '{before.group(1)}'?"
    return ""


def _label(rule: Any) -> str | None:
    """What a grammar rule that failed to match stands for, in KinDSL words; None for
    the comment rules, not worth naming."""
    if isinstance(rule, Not):  # the grammar's only lookaheads guard the start of a value
        return _A_VALUE
    if isinstance(rule, EndOfFile):
        return "the end of the file"
    if isinstance(rule, StrMatch):
        if rule.to_match in _OPERATORS:
            return _AN_OPERATOR
        return _A_VALUE if rule.to_match in _VALUE_STARTS else f"'{rule.to_match}'"
    if getattr(rule, "rule_name", "") == "ID":
        return "a name"
    text = str(getattr(rule, "to_match", ""))
    word = text.removesuffix(r"\b")
    if _KEYWORD.fullmatch(word):  # textX matches each keyword with a regex
        return f"'{word}'"
    if text.startswith(("\\/", "(\\/")):  # .dtdsl's comment rules
        return None
    return _A_VALUE  # the other regexes are numbers, PI and sin/cos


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

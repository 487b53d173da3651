"""JSON from users (the state `kindsl eval` reads): bounded before parsing, errors located.

Python's json module recurses once per level of nesting (RecursionError near
1000 levels), reads integers exactly (ValueError past 4300 digits, OverflowError
once a 400-digit one becomes a float) and 1e400 as inf. One scan outside strings
first bounds the nesting and the size of every number, so that what json.loads
then meets is only a syntax error, with its position.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

from kindsl.dsl.source import SourceText

MAX_DEPTH = 64  # a kindsl state nests 3 deep ({"f_ext": {"link": [...]}})
# A string (to its end, closed or not), a bracket, or a number as JSON spells it.
_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"?|[\[{]|[\]}]|-?(?:0|[1-9]\d*)(?:\.\d+)?(?:[eE][-+]?\d+)?')


class JsonInputError(ValueError):
    """JSON that cannot be read: the message starts with `name:line:col:`."""


def load_json(text: str, name: str = "<stdin>") -> Any:
    """Parse JSON text from a user; JsonInputError (located) for anything wrong."""
    _check_bounds(text, name)
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise JsonInputError(f"{name}:{e.lineno}:{e.colno}: invalid JSON: {e.msg}") from None


def _check_bounds(text: str, name: str) -> None:
    src = SourceText(name, text)
    depth = 0
    for m in _TOKEN.finditer(text):
        tok = m.group()
        if tok in "[{":
            depth += 1
            if depth > MAX_DEPTH:
                raise JsonInputError(f"{src.loc(m.start())}: invalid JSON: nested more than "
                                     f"{MAX_DEPTH} deep")
        elif tok in "]}":
            depth -= 1
        elif tok[0] != '"' and not math.isfinite(float(tok)):
            shown = tok if len(tok) <= 24 else f"{tok[:12]}...{tok[-6:]} ({len(tok)} characters)"
            raise JsonInputError(f"{src.loc(m.start())}: invalid JSON: the number {shown} "
                                 "is too large for a double")

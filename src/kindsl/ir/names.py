"""Identifiers from labels and names, by the character rules every target shares.

The targets' keywords are not the IR's business: kindsl.names suffixes them
(sanitize), and a backend passes its own to the scheduler as reserved names.
"""

from __future__ import annotations

import re


def identifier(name: str) -> str:
    """Other characters than letters, digits and '_' to '_' (runs of '_' to one); a
    leading digit gets an 'n', a leading '_' a 'u'."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name)
    s = re.sub(r"__+", "_", s)
    if not s or s[0].isdigit():
        s = "n" + s
    if s[0] == "_":
        s = "u" + s
    return s

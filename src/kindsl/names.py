"""Identifiers of generated code from model names: the one place that makes them.

The targets' keywords live here, each target's (C_KEYWORDS, OCTAVE_KEYWORDS,
PYTHON_KEYWORDS) and their union (KEYWORDS), not in kindsl.ir nor in the backends:
the IR spells a temporary's label with the character rules only
(kindsl.ir.names.identifier) and leaves the rest to the names each backend reserves
(keywords from here, its own helpers' names beside its code).

A model keeps its own names (a URDF's `joint_0.0`, `lïnk`); only identifiers inside
generated code are sanitised. `sanitize` spells one name as an identifier of every
target (C, C++, Python, Octave): other characters become '_', a leading digit or '_'
gets a letter, keywords and the generated code's own helper names get a trailing '_'.
`unique_identifiers` makes a list of names unique: a name whose identifier no other
name shares keeps it; of names that share one (`a_b` and `a__b`, `lïnk` and `lünk`)
the first in the list (the model's order) keeps it and the others get `_2`, `_3`, ...
(skipping identifiers already taken), so the map is deterministic and unrelated names
never change. Identifiers that differ only in case count as the same (Octave's files
would clash on case-insensitive file systems).
"""

from __future__ import annotations

import keyword
import re
from collections.abc import Iterable, Sequence

from kindsl.ir.names import identifier

# Each target's keywords (C's and C++'s as one: the C++ backend shares C's code)
_C_TEXT = """
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class compl concept const consteval constexpr constinit const_cast continue co_await
co_return co_yield decltype default delete do double dynamic_cast else enum explicit export
extern false float for friend goto if inline int long mutable namespace new noexcept not not_eq
nullptr operator or or_eq private protected public register reinterpret_cast requires restrict
return short signed sizeof static static_assert static_cast struct switch template this
thread_local throw true try typedef typeid typename union unsigned using virtual void volatile
wchar_t while xor xor_eq _Bool _Complex _Imaginary _Alignas _Alignof _Atomic _Generic _Noreturn
_Static_assert _Thread_local
"""
C_KEYWORDS = frozenset(_C_TEXT.split())
_OCTAVE_TEXT = """
__FILE__ __LINE__ break case catch classdef continue do else elseif end end_try_catch
end_unwind_protect endclassdef endenumeration endevents endfor endfunction endif endmethods
endparfor endproperties endswitch endwhile enumeration events for function global if methods
otherwise parfor persistent properties return switch try until unwind_protect
unwind_protect_cleanup while
"""
OCTAVE_KEYWORDS = frozenset(_OCTAVE_TEXT.split())
PYTHON_KEYWORDS = frozenset(keyword.kwlist) | frozenset(keyword.softkwlist)
# the library names the generated code calls, and the generated modules' own helpers
_LIBRARY_TEXT = """
main errno assert NULL EOF sin cos sqrt sinf cosf sqrtf fabs std Eigen Scalar Matrix Vector
transform jacobian np math
"""
_LIBRARY_NAMES = frozenset(_LIBRARY_TEXT.split())
# what sanitize suffixes: a model name spelt alike in every target
KEYWORDS = C_KEYWORDS | OCTAVE_KEYWORDS | PYTHON_KEYWORDS | _LIBRARY_NAMES


def sanitize(name: str) -> str:
    """An identifier of every target from a model name: illegal characters to '_'
    (kindsl.ir.names.identifier), keywords suffixed."""
    s = identifier(name)
    return s + "_" if s in KEYWORDS else s


def unique_identifiers(names: Sequence[str], reserved: Iterable[str] = ()) -> list[str]:
    """sanitize(name) for each name, made unique (see the module's doc) and distinct
    from `reserved`; equal names get equal identifiers."""
    plain = {n: sanitize(n) for n in names}
    owners: dict[str, list[str]] = {}
    for n in dict.fromkeys(names):
        owners.setdefault(plain[n].lower(), []).append(n)
    taken = {r.lower() for r in reserved}
    out: dict[str, str] = {}
    for key, group in owners.items():  # lone owners of a free identifier first
        if len(group) == 1 and key not in taken:
            out[group[0]] = plain[group[0]]
    taken |= {v.lower() for v in out.values()}
    for n in dict.fromkeys(names):
        if n in out:
            continue
        ident, k = plain[n], 2
        while ident.lower() in taken:
            ident, k = f"{plain[n]}_{k}", k + 1
        out[n] = ident
        taken.add(ident.lower())
    return [out[n] for n in names]



_UNQUOTABLE = re.compile(r"[\x00-\x1f\x7f\"'\\`]|\*/|/\*")


def name_problem(name: str) -> str | None:
    """Why generated code could not carry a model name in its comments and strings
    (C comments, Python docstrings, Octave quotes), or None."""
    m = _UNQUOTABLE.search(name)
    if m is None:
        return None
    return f"{m.group()!r} cannot stand in a name (no control characters, quotes, " \
        "backslashes, '/*' or '*/')"

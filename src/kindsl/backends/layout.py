"""Line wrapping of the C-family code: expressions, signatures and comments under 100 columns.

The committed .clang-format states the style; its ColumnLimit 0 keeps these breaks
and checks the rest, so they follow the rules clang-format itself indents by
(checked on the generated files by tests/test_codegen_readability.py):

- a statement breaks before the + and - of its outermost sum, each continuation
  line one indent deeper than the statement;
- a part that starts its line breaks inside: a sum or a product before its
  operators, a group in parentheses at its sum's operators, a call or a braced
  list after its opening bracket, one indent deeper than that line;
- a part that shares its line with the text before it may only break where
  clang-format allows: a sum or a product one indent deeper than its siblings, a
  group aligned to its own column plus one indent; clang-format joins a break inside
  the right operand of an operator that did not break, so none is made there.
"""

from __future__ import annotations

LIMIT = 100  # columns
INDENT = "    "
_OPEN, _CLOSE = "([{", ")]}"
_SUM, _PRODUCT = (" + ", " - "), (" * ", " / ")
_OPS = ("+ ", "- ", "* ", "/ ")


def _cut(expr: str, ops: tuple[str, ...]) -> list[str]:
    """expr cut before each of ops outside brackets: 'a', '+ b', '- c'."""
    parts, depth, start, k = [], 0, 0, 0
    while k < len(expr):
        ch = expr[k]
        if ch in _OPEN:
            depth += 1
        elif ch in _CLOSE:
            depth -= 1
        elif depth == 0 and expr.startswith(ops, k):
            parts.append(expr[start:k])
            start = k = k + 1
            continue
        k += 1
    parts.append(expr[start:])
    return parts


def _args(inner: str) -> list[str]:
    """A call's arguments."""
    parts, depth, start = [], 0, 0
    for k, ch in enumerate(inner):
        if ch in _OPEN:
            depth += 1
        elif ch in _CLOSE:
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(inner[start:k])
            start = k + 2  # after ", "
    parts.append(inner[start:])
    return parts


def _group(body: str) -> tuple[str, str, str] | None:
    """(opener, inside, closer) where body is one bracketed group, a negated one, a call
    or a braced list: '(' or '-(' or 'f(' or 'T{' or '{' up to the bracket that closes
    it at body's end; else None."""
    k = min((j for j in (body.find("("), body.find("{")) if j >= 0), default=-1)
    name = body[:k].replace("::", "_")  # a call may be qualified: std::printf
    if k < 0 or body[-1:] not in _CLOSE or not (name in ("", "-") or name.isidentifier()):
        return None
    depth = 0
    for j in range(k, len(body)):
        depth += body[j] in _OPEN
        depth -= body[j] in _CLOSE
        if depth == 0:
            return (body[:k + 1], body[k + 1:-1], body[-1]) if j == len(body) - 1 else None
    return None


def _fill(parts: list[str], tail: str, col: int, more: str, sep: str = "",
          lead: bool = False) -> str:
    """parts (the first at column col, after an opener unless `lead`: at the start of its
    line), each but the last followed by sep, joined by spaces on lines of at most LIMIT
    columns, new lines indented `more`, tail after the last. A part longer than a line is
    broken itself: the first where it is (_first), any other on a line of its own
    (_start)."""
    out, cur, width = "", "", col  # width: the column where cur starts
    for k, part in enumerate(parts):
        end = tail if k == len(parts) - 1 else sep
        if cur and "\n" not in cur and width + len(cur) + 1 + len(part) + len(end) <= LIMIT:
            cur = f"{cur} {part}{end}"
            continue
        if cur:
            out += cur + "\n" + more
            width = len(more)
            cur = _start(part, end, width, more)
        elif lead:
            cur = _start(part, end, width, more)
        else:
            cur = _first(part, end, width, more)
    return out + cur


def _fits(text: str, tail: str, col: int) -> bool:
    return col + len(text) + len(tail) <= LIMIT


def _first(text: str, tail: str, col: int, more: str) -> str:
    """A part after an opener on its line (its siblings continue at `more`): a sum or a
    product breaks, its terms one indent deeper than the siblings; a group breaks
    inside, aligned to it (clang-format's rule)."""
    if _fits(text, tail, col):
        return text + tail
    for ops in (_SUM, _PRODUCT):  # a call's argument may be a sum
        parts = _cut(text, ops)
        if len(parts) > 1:
            return _fill(parts, tail, col, more + INDENT)
    return _aligned(text, tail, col)


def _aligned(text: str, tail: str, col: int) -> str:
    """A bracketed group (negated or not), a call or a braced list at column col, after
    other text on its line: its parts on lines one indent deeper than col."""
    g = _group(text)
    if g is None:
        return text + tail
    opener, inside, close = g
    sep, parts = _parts(opener, inside)
    return opener + _fill(parts, close + tail, col + len(opener), " " * (col + len(INDENT)), sep)


def _parts(opener: str, inside: str) -> tuple[str, list[str]]:
    """(separator, parts) of a group: a call's or a list's arguments, else the terms of
    its sum, else the factors of its product."""
    if opener[:-1].replace("::", "_").isidentifier() or opener == "{":
        return ",", _args(inside)
    terms = _cut(inside, _SUM)
    return "", terms if len(terms) > 1 else _cut(inside, _PRODUCT)


def _start(text: str, tail: str, col: int, indent: str) -> str:
    """A part that starts its line (indented `indent`, the part at column col, after it)
    or is all of a statement's right-hand side: an operator and a product, a bracketed
    group (negated or not), a call or a braced list, broken inside (see the module doc)."""
    if _fits(text, tail, col):
        return text + tail
    op = text[:2] if text.startswith(_OPS) else ""
    body, col = text[len(op):], col + len(op)
    more = indent + INDENT
    terms = _cut(body, _SUM)  # a call's argument may be a sum
    if len(terms) > 1:
        return op + _fill(terms, tail, col, more)
    factors = _cut(body, _PRODUCT)
    if len(factors) > 1:
        if _fits(factors[0], "", col) or _group(factors[0]) is None \
                or not factors[0].startswith("("):
            return op + _fill(factors, tail, col, more)
        # a parenthesised first factor: clang-format aligns its lines to it, and puts
        # each factor after it on a line of its own
        first = _aligned(factors[0], "", col)
        rest = [_start(f, "", len(more), more) for f in factors[1:]]
        return op + f"\n{more}".join([first, *rest]) + tail
    g = _group(body)
    if g is None:
        return text + tail
    opener, inside, close = g
    sep, parts = _parts(opener, inside)
    inner = _group(inside) if opener == "{" else None
    if inner is not None and inner[0] == "{":  # {{...}}: the inner list's items after its {
        items = _args(inner[1])
        return op + "{\n" + more + "{" + _fill(items, "}}" + tail, len(more) + 1, more + INDENT,
                                             ",")
    if sep:  # a call's arguments or a list's items: after a break
        return op + opener + "\n" + more + _fill(parts, close + tail, len(more), more, sep,
                                               lead=True)
    return op + opener + _fill(parts, close + tail, col + len(opener), more)


def wrap(head: str, expr: str, tail: str = ";", indent: str = INDENT) -> str:
    """head + expr + tail, a statement at indent, broken where longer than LIMIT (see the
    module doc); the text after the first line's indent."""
    col = len(indent) + len(head)
    if _fits(expr, tail, col):
        return head + expr + tail
    terms = _cut(expr, _SUM)
    if len(terms) == 1:
        return head + _start(expr, tail, col, indent)
    return head + _fill(terms, tail, col, indent + INDENT)


def signature(head: str, params: list[str], tail: str = "", indent: str = "") -> str:
    """head(params)tail on one line (at indent), or broken after '(' with the parameters
    filled on lines one indent deeper."""
    one = f"{head}({', '.join(params)}){tail}"
    if len(indent) + len(one) <= LIMIT or not params:
        return one
    cont = indent + INDENT
    return f"{head}(\n{cont}" + _fill(params, ")" + tail, len(cont), cont, ",", lead=True)


def reflow(text: str, first: str, prefix: str | None = None, end: str = "") -> str:
    """A comment: text's lines word-wrapped under LIMIT columns, the first line after
    `first`, every other after `prefix` (first's by default), a wrapped line's rest
    indented two more; `end` after the last."""
    prefix = first if prefix is None else prefix
    out: list[str] = []
    for k, line in enumerate(text.split("\n")):
        lead = first if k == 0 else prefix
        words = line.split(" ")
        cur = lead + words[0]
        for w in words[1:]:
            if len(cur) + 1 + len(w) > LIMIT:
                out.append(cur.rstrip())
                cur = prefix + "  " + w
            else:
                cur = f"{cur} {w}"
        out.append(cur)
    if end and len(out[-1]) + len(end) > LIMIT:
        out.append(prefix.rstrip())
    return "\n".join(out) + end


def wrap_python(head: str, expr: str, indent: str) -> str:
    """A Python statement head + expr at indent, broken like wrap inside parentheses
    around expr (where Python's lines continue) when it is longer than LIMIT."""
    if len(indent) + len(head) + len(expr) <= LIMIT:
        return head + expr
    return wrap(head, f"({expr})", "", indent)


def wrap_octave(head: str, expr: str, indent: str) -> str:
    """An Octave statement head + expr + ';' at indent, broken like wrap, each broken
    line continued by '...'."""
    return " ...\n".join(wrap(head, expr, ";", indent).split("\n"))

"""The named constants of one generated file: each model constant once, named after its
origin (kindsl.ir.origins), with a comment that says where it comes from.

The scheduler asks the table for every constant it spells (kindsl.ir.schedule); the
table answers with a name, or None for a plain literal: a small round number (an
algorithm's 2 or 0.5, which a name would pass off as a model value) or a constant of
no model origin short enough to read (at most 12 significant digits). A backend
prints the table's entries once, before the functions, in first-use order.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from kindsl.ir.names import identifier
from kindsl.ir.origins import Origin, number_text, origin_names, origin_text

LONG_DIGITS = 12  # more significant digits than this: a literal nobody can trace
PREFIX = "k_"  # no temporary, input or output name of the generated code starts so
# a folded constant is named by the words of its origin where that has at most _NAME_NODES
# nodes, _NAME_WORDS words and _NAME_MAX characters (k_neg_m_wrist_3_c_y); else k_<first>_etc
_NAME_NODES = 6
_NAME_WORDS = 4
_NAME_MAX = 30


def significant_digits(text: str) -> int:
    """The significant digits of a decimal literal: 0.00021796400000000002 has 17."""
    mantissa = text.lower().lstrip("+-").split("e")[0].replace(".", "")
    return len(mantissa.strip("0"))


def plain(value: float) -> bool:
    """A number that reads as itself: an integer up to 16 or a quarter below it."""
    return abs(value) <= 16.0 and (value * 4.0).is_integer()


@dataclass(frozen=True)
class Named:
    """One entry of the table: the constant's name, value and where it comes from."""

    name: str
    value: float
    comment: str


class ConstantTable:
    """The named constants of one file, in first-use order; names unique. `use` spells a
    read of one in the code (`-k_x` for a negated one; C++: Scalar(-k_x))."""

    def __init__(self, use: Callable[[str], str] = str) -> None:
        self.use = use
        self.entries: list[Named] = []
        self._names: dict[float, str] = {}
        self._taken: set[str] = set()
        self._serial = 0

    def spell(self, value: float, origin: Origin | None) -> str | None:
        """The code that reads the constant by name (a negated model value as the
        negated name), or None for a literal."""
        if plain(value):
            return None
        if value < 0.0 and origin is not None and origin.op == "neg":
            return self.use("-" + self._name(-value, origin.args[0]))
        if origin is None and value not in self._names \
                and significant_digits(repr(value)) <= LONG_DIGITS:
            return None  # a short literal of no origin, unless the file named its value
        return self.use(self._name(value, origin))

    def _name(self, value: float, origin: Origin | None) -> str:
        """The value's name: each value once, named after the first origin it came with."""
        name = self._names.get(value)
        if name is None:
            name = self._fresh(base_name(origin) if origin is not None else "")
            self._names[value] = name
            self.entries.append(Named(name, value, describe(origin)))
        return name

    def _fresh(self, base: str) -> str:
        if not base:
            self._serial += 1
            base = f"{PREFIX}{self._serial}"
        name, k = base, 2
        while name in self._taken:
            name, k = f"{base}_{k}", k + 1
        self._taken.add(name)
        return name


def describe(origin: Origin | None) -> str:
    """Where a constant comes from: a model value's meaning, the expression of model
    values it was folded from, or (too long for that) the first model values it reads."""
    if origin is None:
        return "folded at generation"
    if origin.op == "name":  # its name is the constant's: say what it is
        return origin.about or origin.text
    text = origin_text(origin)
    if text is not None:
        return text
    names = [n.text for n in origin_names(origin)]
    more = f" and {len(names) - 3} more" if len(names) > 3 else ""
    return "folded from " + ", ".join(names[:3]) + more


def base_name(origin: Origin) -> str:
    """An identifier after an origin: k_m_wrist_3 for a model value, k_m_wrist_3_c_y for
    m_wrist_3 * c_wrist_3_y (the link named once), k_neg_..., k_inv_..., k_sqrt_... for
    -x, 1 / x, sqrt(x); a bigger one, k_<its first model value>_etc."""
    leaves = origin_names(origin)
    if not leaves:
        return ""
    parts = _parts(origin, leaves[0].link, [])
    if parts is None or len(parts) > _NAME_WORDS or len("_".join(parts)) > _NAME_MAX:
        parts = [leaves[0].text, "etc"]
    return identifier(PREFIX + "_".join(parts))


def _short(leaf: Origin, link: str) -> str:
    """A model value's name without its link where that is the name's first link."""
    return leaf.text.replace(f"_{link}", "", 1) if link and leaf.link == link else leaf.text


def _parts(o: Origin, link: str, seen: list[Origin]) -> list[str] | None:
    """The words of a small origin's name, the first model value (`seen` empty) in
    full, the operations but -x, 1 / x and functions silent; None for a big one."""
    seen.append(o)
    if len(seen) > _NAME_NODES:
        return None
    if o.op == "name":
        return [o.text if len(seen) == 1 or all(x.op != "name" for x in seen[:-1])
                else _short(o, link)]
    if o.op == "num":
        return [number_text(o.value).replace("-", "m").replace(".", "p")]
    args = o.args
    if o.op == "div" and args[0].op == "num" and args[0].value == 1.0:
        word, args = "inv", args[1:]
    else:
        word = "" if o.op in ("add", "sub", "mul", "div") else o.op
    out = [word] if word else []
    for a in args:
        sub = _parts(a, link, seen)
        if sub is None:
            return None
        out += sub
    return out

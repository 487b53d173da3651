"""The Octave / MATLAB backend: one .m function per generated function, plus a check script.

Vectorised over states: each input is size x N (one state per column; a
single column is shared by all N), every operation is element-wise (.* ./),
so N states cost one pass of straight-line code. Outputs are size x N
vectors, rows x cols x N matrices and 4 x 4 x frames x N poses (trailing
singleton dimensions drop out for N = 1).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Any, ClassVar

from kindsl.backends.common import (
    STATUS_DOC,
    GenerateOptions,
    RobotContext,
    TemplateBackend,
    constant_lines,
    counts_text,
    line_comment,
    plain_doc,
    product_title,
    status_rows,
    strip_layout,
)
from kindsl.backends.config import BackendConfig
from kindsl.backends.layout import wrap_octave
from kindsl.ir.constants import ConstantTable
from kindsl.ir.function import PIVOT, Function, Output
from kindsl.ir.schedule import schedule
from kindsl.names import OCTAVE_KEYWORDS

NAME_MAX = 63  # namelengthmax of Octave and MATLAB
# Octave's keywords, and the functions and names the generated files call or define
_RESERVED = OCTAVE_KEYWORDS | {
    "N", "p", "ans", "i", "j", "pi", "e", "eps", "Inf", "NaN", "zeros", "size", "error",
    "nargin", "sin", "cos", "sqrt", "max", "isreal", "isnumeric", "ndims", "struct",
    "isstruct", "isfield", "reshape", "permute", "sum", "prod_k", "prod_f", "prod_z",
    "prod_s", "prod_c"}
# Trailing arguments that may be left out: (Octave default, what the help says)
DEFAULTS = {"gravity": ("[0; 0; -9.81]", "default [0; 0; -9.81]"),
            "params": ("", "default: the model's values")}


@dataclass
class OctaveSyntax:
    """How Octave spells the IR's leaves: q(4, :) (row 4 of every column), p.name."""

    params: list[str]

    def literal(self, c: float) -> str:
        if c != c:
            return "NaN"
        if c in (float("inf"), float("-inf")):
            return "Inf" if c > 0 else "-Inf"
        text = repr(float(c))
        return text if ("e" in text or "." in text) else text + ".0"

    def input(self, array: str, index: int) -> str:
        if array == "params":
            return f"p.{self.params[index]}"
        return f"{array}({index + 1}, :)"

    def call(self, func: str, arg: str) -> str:
        return f"{func}({arg})"


def elementwise(expr: str) -> str:
    """Products and quotients of rows are element-wise (the text holds no other * or /)."""
    return expr.replace("*", ".*").replace("/", "./")


def function_name(prefix: str, ident: str) -> str:
    """The Octave function (and file) of a generated function, within namelengthmax."""
    full = f"{prefix}_{ident}"
    if len(full) <= NAME_MAX:
        return full
    digest = hashlib.sha256(full.encode()).hexdigest()[:8]
    return f"{full[:NAME_MAX - 9]}_{digest}"


def output_layout(o: Output, nframes: int) -> tuple[str, list[str]]:
    """(allocation, the subscript of every flat index)."""
    if o.name == "poses":
        subs = [f"{(k % 16) // 4 + 1}, {k % 4 + 1}, {k // 16 + 1}, :" for k in range(o.size)]
        return f"zeros(4, 4, {nframes}, N)", subs
    if o.cols == 1:
        return f"zeros({o.rows}, N)", [f"{k + 1}, :" for k in range(o.size)]
    subs = [f"{k // o.cols + 1}, {k % o.cols + 1}, :" for k in range(o.size)]
    return f"zeros({o.rows}, {o.cols}, N)", subs


def _product_section(fn: Function) -> dict[str, Any]:
    """A ProductLoop's outputs by its two triangular solves, a row at a time over every
    column and state (its operands are flat and row-major: reshaped, rows x cols x N)."""
    pr = fn.product
    assert pr is not None
    rows, cols = pr.factor.rows, pr.right.cols
    fac, d, b = pr.factor.name, pr.inverses.name, pr.right.name
    scale = f"reshape({d}(prod_k, :), 1, 1, N)"
    # row k of L left of its diagonal, as a column
    column = "prod_c = permute(prod_f(prod_k, 1:prod_k - 1, :), [2, 1, 3]);"
    lines = [f"prod_f = permute(reshape({fac}, {rows}, {rows}, N), [2, 1, 3]);",
             f"prod_z = permute(reshape({b}, {cols}, {rows}, N), [2, 1, 3]);",
             f"for prod_k = {rows}:-1:1  % L^T Z = B",
             f"  prod_s = prod_z(prod_k, :, :) .* {scale};",
             "  prod_z(prod_k, :, :) = prod_s;",
             f"  {column}",
             "  prod_z(1:prod_k - 1, :, :) = prod_z(1:prod_k - 1, :, :) - prod_c .* prod_s;",
             "end",
             f"for prod_k = 1:{rows}  % L X = Z",
             f"  {column}",
             "  prod_s = prod_z(prod_k, :, :) - sum(prod_c .* prod_z(1:prod_k - 1, :, :), 1);",
             f"  prod_z(prod_k, :, :) = prod_s .* {scale};",
             "end"]
    for name, lo, width in pr.spans():
        part = f"-prod_z(:, {lo + 1}:{lo + width}, :)"
        lines.append(f"{name} = {part};" if width > 1 else
                     f"{name} = reshape({part}, {rows}, N);")
    return {"title": product_title(pr, "a row at a time"), "lines": lines}


def output_shape(o: Output, nframes: int) -> str:
    if o.name == "poses":
        return f"4 x 4 x {nframes} x N"
    return f"{o.rows} x N" if o.cols == 1 else f"{o.rows} x {o.cols} x N"


@dataclass(frozen=True)
class Config(BackendConfig):
    """The Octave backend's options: none yet."""


class OctaveBackend(TemplateBackend):
    name = "octave"
    templates: ClassVar[dict[str, str]] = {
        "{function}.m": "function.m.j2",
        "{prefix}_model.m": "model.m.j2",
        "{prefix}_check.m": "check.m.j2",
    }

    def function_context(self, fn: Function, ctx: RobotContext) -> dict[str, Any]:
        params = ctx.param_names()
        syn = OctaveSyntax(params)
        nframes = len(ctx.frame_names())
        # the pivots, a local array, give the status; a product's operands are locals
        sfn = fn.with_pivots().with_product(packed=False)
        reserved = [a.name for a in fn.inputs] + [o.name for o in sfn.outputs] + list(_RESERVED)
        layouts = {o.name: output_layout(o, nframes) for o in sfn.outputs}
        sections = []
        table = ConstantTable()  # a function file's own: Octave has no file-scope constants
        for sec in schedule(sfn, syn, frozenset([*reserved, PIVOT, "status"]),
                            constants=table):
            lines = []
            for st in sec.statements:
                head = f"{st.target} = " if st.temporary \
                    else f"{st.target}({layouts[st.target][1][st.index]}) = "
                # wrapped first: layout breaks at ' * ', which elementwise makes ' .* '
                lines.append(elementwise(wrap_octave(head, st.expr, "  ")))
            sections.append({"title": sec.title, "lines": lines})
        if fn.product is not None:
            sections.append(_product_section(fn))
        args = [a.name if a.kind != "params" else "p" for a in fn.inputs]
        # arguments with defaults may be left out when every later one is too
        optional: list[dict[str, Any]] = []
        for k in range(len(fn.inputs) - 1, -1, -1):
            a = fn.inputs[k]
            if a.name not in DEFAULTS:
                break
            optional.insert(0, {"name": args[k], "index": k + 1, "default": DEFAULTS[a.name][0]})
        opt_names = {o["name"] for o in optional}
        docs = []
        for a, name in zip(fn.inputs, args, strict=True):
            if a.kind == "params":
                docs.append((name, f"{a.doc}, a struct with these fields (scalars or 1 x N rows)"
                                   + ("; optional, " + DEFAULTS["params"][1]
                                      if name in opt_names else "")))
            else:
                note = f"; optional, {DEFAULTS[a.name][1]}" if name in opt_names else ""
                doc = a.doc.replace("e.g. {0, 0, -9.81}", "e.g. [0; 0; -9.81]")
                docs.append((f"{name} ({a.size} x 1 or {a.size} x N)", doc + note))
        return {
            "file": function_name(ctx.prefix, fn.ident), "short": fn.name, "brief": fn.brief,
            "doc": plain_doc(fn, "poses(:, :, k, :) maps frame k's coordinates (info.frames "
                                 "order) to base coordinates."),
            "counts": counts_text(fn), "args": args, "docs": docs,
            "optional": optional,
            "arrays": [(a.name, a.size) for a in fn.inputs if a.kind != "params"],
            "has_params": any(a.kind == "params" for a in fn.inputs),
            "outputs": [{"name": o.name, "alloc": layouts[o.name][0],
                         "shape": output_shape(o, nframes),
                         "doc": strip_layout(o.doc)}
                        for o in fn.outputs],
            "sections": sections,
            "constants": constant_lines(table, lambda n: f"{n.name} = {syn.literal(n.value)};",
                                        line_comment("%")),
            "scratch": [(o.name, layouts[o.name][0]) for o in sfn.outputs[len(fn.outputs):]
                        if o.name != PIVOT],
            "pivot_rows": status_rows(fn), "pivot_alloc": layouts.get(PIVOT, ("",))[0],
            "status_doc": STATUS_DOC,
        }


    def constant_lines(self, ctx: RobotContext) -> list[str]:
        return []  # each function file declares its own (function_context)


def make_backend(options: GenerateOptions) -> OctaveBackend:
    return OctaveBackend(options)

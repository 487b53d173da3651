"""The C99 backend: one header and one source file per robot, standard C99 headers only."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import jinja2

from kindsl.backends.c.sincos import scalar_helper
from kindsl.backends.common import (
    LOOP_NAMES,
    STATUS_DOC,
    TRIG_NAMES,
    GenerateOptions,
    RobotContext,
    counts_text,
    has_pairs,
    loop_function,
    loop_sections,
    make_env,
    pivot_sections,
    sincos_lines,
    trig_angles,
    trig_read,
    zero_sections,
    zeroed_outputs,
)
from kindsl.ir.function import PIVOT, Function
from kindsl.ir.pairs import pair_nodes
from kindsl.ir.schedule import schedule


@dataclass
class CSyntax:
    """How C spells the IR's leaves and calls."""

    scalar: str
    params: list[str]
    params_ref: str = "p->"

    @property
    def suffix(self) -> str:
        return "f" if self.scalar == "float" else ""

    def literal(self, c: float) -> str:
        text = repr(float(c))
        if "e" not in text and "." not in text:
            text += ".0"
        return text + self.suffix

    def input(self, array: str, index: int) -> str:
        if array == "params":
            return f"{self.params_ref}{self.params[index]}"
        return f"{array}[{index}]"

    def call(self, func: str, arg: str) -> str:
        return f"{func}{self.suffix}({arg})"

    # two-lane values (kindsl.ir.pairs), through the source's KP macros
    def pack(self, a: str, b: str) -> str:
        return f"KP({a}, {b})"

    def lane(self, name: str, k: int) -> str:
        return f"KP_LANE({name}, {k})"

    def pair_op(self, op: str, a: str, b: str | None) -> str:
        return f"KP_NEG({a})" if b is None else f"KP_{op.upper()}({a}, {b})"


class CBackend:
    name = "c"
    templates: ClassVar[dict[str, str]] = {
        "{package}.h": "header.h.j2",
        "{package}.c": "source.c.j2",
        "CMakeLists.txt": "CMakeLists.txt.j2",
        "{package}Config.cmake.in": "config.cmake.in.j2",
        "example.c": "example.c.j2",
        "selftest.c": "selftest.c.j2",
    }

    def __init__(self, options: GenerateOptions) -> None:
        self.options = options
        self.env: jinja2.Environment = make_env("kindsl.backends.c")
        self.env.globals["sincos_helper"] = scalar_helper()

    def function_context(self, fn: Function, ctx: RobotContext) -> dict[str, Any]:
        real = f"{ctx.prefix}_real"
        syn = CSyntax(self.options.scalar, ctx.param_names())
        used = {fn.graph.payload[i][0] for i in fn.graph.reachable(fn.roots())
                if fn.graph.op[i] == "in"}
        decls, docs, voids, call = [], [], [], []
        for a in fn.inputs:
            if a.kind == "params":
                decls.append(f"const {ctx.prefix}_params *p")
                docs.append(("p", f"{a.doc} (see {ctx.prefix}_params)"))
                call.append("&params")
                if "params" not in used:
                    voids.append("p")
            else:
                decls.append(f"const {real} {a.name}[{a.size}]")
                docs.append((f"{a.name}[{a.size}]", a.doc))
                call.append(a.name)
                if a.name not in used:
                    voids.append(a.name)
        outs = []
        for o in fn.outputs:
            decls.append(f"{real} {o.name}[{o.size}]")
            shape = f"{o.rows} x {o.cols}, " if o.cols > 1 else ""
            docs.append((f"{o.name}[{o.size}]", f"output: {shape}{o.doc}"))
            call.append(f"out_{fn.ident}_{o.name}")
            outs.append({"name": o.name, "size": o.size, "var": f"out_{fn.ident}_{o.name}"})
        # a large M's dot products: a loop over two local arrays (DotLoop)
        sfn = loop_function(fn, self.options)
        reserved = [a.name for a in fn.inputs] + [o.name for o in sfn.outputs] + ["p"]
        reserved += [*TRIG_NAMES, *LOOP_NAMES, "zero_k", PIVOT]
        # double: the mirrored limbs' like nodes, two at a time (kindsl.ir.pairs)
        pairs = pair_nodes(sfn, ctx.link_pairs) \
            if self.options.pairs and self.options.scalar == "double" else {}
        zeroed = zeroed_outputs(fn)  # not the loop's scratch arrays
        scheduled = schedule(sfn, syn, frozenset(reserved), pairs, zeroed)
        # double: every joint's sin and cos in one inline call (backends/c/sincos.py)
        angles = trig_angles(scheduled) if self.options.scalar == "double" else []
        sections = zero_sections(fn, zeroed, lambda o: f"for (int zero_k = 0; zero_k < "
                                 f"{o.size}; ++zero_k) {o.name}[zero_k] = {syn.literal(0.0)};")
        if angles:
            sections.append({"title": "joint sin/cos, all at once (kindsl_sincos)",
                             "lines": sincos_lines(angles, "double", counted=True)})
        head, tail = loop_sections(fn, sfn, real,
                                   lambda o, r, c: f"{o.name}[({r}) * {o.cols} + {c}]")
        p_head, p_tail = pivot_sections(fn, real, lambda x: f"({x} > {syn.literal(0.0)})")
        sections += head + p_head
        tail += p_tail
        for sec in scheduled:
            lines = []
            for st in sec.statements:
                if st.temporary:
                    lines.append(f"const {real} {st.target} = {trig_read(st, angles)};")
                elif st.kind == "pair":
                    lines.append(f"const kindsl_pair {st.target} = {st.expr};")
                else:
                    lines.append(f"{st.target}[{st.index}] = {st.expr};")
            sections.append({"title": sec.title, "lines": lines})
        sections += tail
        # the definition's pointers are restrict (outputs never overlap inputs): the
        # compiler then keeps inputs in registers across the output stores
        defs = [d.replace(" *p", " *restrict p") if d.endswith(" *p")
                else d.replace("[", "[restrict ", 1) for d in decls]
        return {"name": f"{ctx.prefix}_{fn.ident}", "short": fn.name,
                "ret": "int" if fn.pivots else "void", "status": STATUS_DOC if fn.pivots else "",
                "defs": defs, "sincos": bool(angles), "pairs": has_pairs(scheduled),
                "brief": fn.brief, "doc": fn.doc, "decls": decls, "docs": docs,
                "voids": voids, "sections": sections, "counts": counts_text(fn),
                "call": call, "outputs": outs, "inputs": [a.name for a in fn.inputs]}


def make_backend(options: GenerateOptions) -> CBackend:
    return CBackend(options)

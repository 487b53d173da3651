"""The one function-context builder of the C and C++ backends, with their hooks.

Both print a function the same way: declare its arguments, schedule its graph
(mirrored limbs as pairs, a large M's dot products as a loop, zero-filled
outputs, the pivots of a factorisation as a local array), compute every joint's
sin and cos at once, then print each section's statements. A subclass says how its
language spells the parts: declarations, stores, the pair type, the zero fill.
"""

from __future__ import annotations

from typing import Any

from kindsl.backends.common import (
    LOOP_NAMES,
    PRODUCT_NAMES,
    STATUS_DOC,
    TRIG_NAMES,
    PrintedSection,
    RobotContext,
    TemplateBackend,
    constant_lines,
    counts_text,
    has_pairs,
    loop_function,
    loop_sections,
    pivot_sections,
    product_sections,
    product_zeroed,
    sincos_lines,
    trig_angles,
    trig_read,
    zero_sections,
    zeroed_outputs,
)
from kindsl.backends.config import CFamilyConfig
from kindsl.backends.layout import wrap
from kindsl.ir.constants import ConstantTable, Named
from kindsl.ir.function import PIVOT, Arg, Function, Output
from kindsl.ir.pairs import pair_nodes
from kindsl.ir.schedule import PairSyntax, Section, Statement, schedule
from kindsl.names import KEYWORDS


class CFamilyBackend(TemplateBackend):
    """function_context for C and C++; the hooks below are each language's."""

    config: CFamilyConfig
    constants: ConstantTable  # the source file's named constants, filled as it is printed
    pair_type = ""  # the two-lane temporary's type
    sincos_counted = False  # kindsl_sincos takes the count (C) or arrays (C++)
    sincos_real = ""  # the type of kindsl_sincos's arrays when not real()'s
    local_names: tuple[str, ...] = ()  # names the printed code declares besides these

    # -- hooks ---------------------------------------------------------------------
    def syntax(self, ctx: RobotContext) -> PairSyntax:
        raise NotImplementedError

    def real(self, ctx: RobotContext) -> str:
        """The scalar type's name in the function bodies."""
        raise NotImplementedError

    def input_decl(self, a: Arg, ctx: RobotContext) -> tuple[str, tuple[str, str], str]:
        """(declaration, (name, doc), the example's argument) of an input."""
        raise NotImplementedError

    def output_decl(self, o: Output, var: str, ctx: RobotContext
                    ) -> tuple[str, tuple[str, str], dict[str, str | int]]:
        """(declaration, (name, doc), what the example needs besides the output's name
        and its variable `var`) of an output."""
        raise NotImplementedError

    def fast_trig(self) -> bool:
        """Whether every angle's sin and cos come from one kindsl_sincos call."""
        raise NotImplementedError

    def fast_pairs(self) -> bool:
        """Whether mirrored limbs are computed two at a time."""
        raise NotImplementedError

    def zero_fill(self, o: Output, syn: PairSyntax) -> str:
        raise NotImplementedError

    def element(self, o: Output, row: str, col: str) -> str:
        """An element of a matrix output, by expressions of its row and column."""
        raise NotImplementedError

    def positive(self, x: str, syn: PairSyntax) -> str:
        """The test that a pivot is positive."""
        raise NotImplementedError

    def store(self, fn: Function, st: Statement) -> str:
        """The left-hand side of a store statement."""
        raise NotImplementedError

    def extra(self, fn: Function, ctx: RobotContext, decls: list[str]) -> dict[str, object]:
        """The language's own entries of the context: at least name and doc."""
        raise NotImplementedError

    def constant_decl(self, named: Named, ctx: RobotContext) -> str:
        """The declaration of a named constant, at file (or namespace) scope."""
        raise NotImplementedError

    def comment(self, lines: list[str]) -> list[str]:
        """Lines of text as a comment."""
        raise NotImplementedError

    def constant_lines(self, ctx: RobotContext) -> list[str]:
        return constant_lines(self.constants, lambda n: self.constant_decl(n, ctx), self.comment)

    # -- the builder ---------------------------------------------------------------
    def function_context(self, fn: Function, ctx: RobotContext) -> dict[str, Any]:
        syn = self.syntax(ctx)
        used = {fn.graph.payload[i][0] for i in fn.graph.reachable(fn.roots())
                if fn.graph.op[i] == "in"}
        decls, docs, voids, call, outs = [], [], [], [], []
        for a in fn.inputs:
            decl, doc, arg = self.input_decl(a, ctx)
            decls.append(decl)
            docs.append(doc)
            call.append(arg)
            if ("params" if a.kind == "params" else a.name) not in used:
                voids.append("p" if a.kind == "params" else a.name)
        for o in fn.outputs:
            var = f"out_{fn.ident}_{o.name}"  # the example's and selftest's variable
            decl, doc, more = self.output_decl(o, var, ctx)
            decls.append(decl)
            docs.append(doc)
            call.append(var)
            outs.append({"name": o.name, "var": var, **more})
        scheduled, sections, angles = self.sections(fn, ctx, syn)
        return {"short": fn.name, "brief": fn.brief, "ret": "int" if fn.pivots else "void",
                "status": STATUS_DOC if fn.pivots else "", "sincos": bool(angles),
                "pairs": has_pairs(scheduled), "decls": decls, "docs": docs,
                "voids": voids, "sections": sections, "counts": counts_text(fn),
                "call": call, "outputs": outs, "inputs": [a.name for a in fn.inputs],
                **self.extra(fn, ctx, decls)}

    def sections(self, fn: Function, ctx: RobotContext, syn: PairSyntax
                 ) -> tuple[list[Section], list[PrintedSection], list[str]]:
        """The schedule, the printed sections around and of it, and the angles."""
        real = self.real(ctx)
        # a large M's dot products, the FD derivatives' solves: loops over local arrays
        sfn = loop_function(fn, self.config.loops)
        reserved = [a.name for a in fn.inputs] + [o.name for o in sfn.outputs] + ["p"]
        reserved += [*TRIG_NAMES, *LOOP_NAMES, *PRODUCT_NAMES, *self.local_names, PIVOT,
                     *KEYWORDS]
        # the mirrored limbs' like nodes, two at a time (kindsl.ir.pairs)
        pairs = pair_nodes(sfn, ctx.link_pairs) if self.fast_pairs() else {}
        # not the loop's scratch arrays; B of a product (filled in product_sections)
        zeroed = zeroed_outputs(fn) | product_zeroed(fn)
        scheduled = schedule(sfn, syn, frozenset(reserved), pairs, zeroed, self.constants)
        # every joint's sin and cos in one inline call (backends/c/sincos.py)
        angles = trig_angles(scheduled) if self.fast_trig() else []
        sections = zero_sections(fn, zeroed, lambda o: self.zero_fill(o, syn))
        if angles:
            sections.append({"title": "joint sin/cos, all at once (kindsl_sincos)",
                             "lines": sincos_lines(angles, self.sincos_real or real,
                                                          self.sincos_counted)})
        head, tail = loop_sections(fn, sfn, real, self.element)
        x_head, x_tail = product_sections(fn, real, syn.literal(0.0), self.element)
        p_head, p_tail = pivot_sections(fn, real, lambda x: self.positive(x, syn))
        sections += head + x_head + p_head
        for sec in scheduled:
            lines: list[str] = []
            for st in sec.statements:
                if st.temporary:
                    lines.append(wrap(f"const {real} {st.target} = ", trig_read(st, angles)))
                elif st.kind == "pair":
                    lines.append(wrap(f"const {self.pair_type} {st.target} = ", st.expr))
                else:
                    lines.append(wrap(f"{self.store(fn, st)} = ", st.expr))
            sections.append({"title": sec.title, "lines": lines})
        return scheduled, sections + tail + x_tail + p_tail, angles

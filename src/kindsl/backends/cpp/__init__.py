"""The C++17 backend: Eigen fixed-size types, templated on the scalar (AD types work)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import jinja2

from kindsl.backends.c.sincos import LIMIT, cpp_kernel, table_lines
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
    plain_doc,
    sincos_lines,
    strip_layout,
    trig_angles,
    trig_read,
    zero_sections,
    zeroed_outputs,
)
from kindsl.backends.eigen import cmake_quoted, eigen_cmake_dir
from kindsl.ir.function import PIVOT, Function, Output
from kindsl.ir.pairs import pair_nodes
from kindsl.ir.schedule import SYMBOLS, schedule

# Eigen matrices are indexed (r, c) whatever their storage: no C layout in the docs
POSES_DOC = ("poses[k]: base_T_frame of frame k (the FRAME_ constants), mapping frame k's "
             "coordinates to base coordinates.")


@dataclass
class CppSyntax:
    params: list[str]

    def literal(self, c: float) -> str:
        text = repr(float(c))
        if "e" not in text and "." not in text:
            text += ".0"
        return f"Scalar({text})"

    def input(self, array: str, index: int) -> str:
        if array == "params":
            return f"p.{self.params[index]}"
        return f"{array}({index})"

    def call(self, func: str, arg: str) -> str:
        return f"{func}({arg})"

    def pack(self, a: str, b: str) -> str:
        return f"KPair{{{a}, {b}}}"

    def lane(self, name: str, k: int) -> str:
        return f"{name}[{k}]"

    def pair_op(self, op: str, a: str, b: str | None) -> str:
        return f"-{a}" if b is None else f"{a} {SYMBOLS[op]} {b}"


def output_type(o: Output, nframes: int) -> str:
    if o.name == "poses":
        return f"std::array<Eigen::Matrix<Scalar, 4, 4>, {nframes}>"
    return f"Eigen::Matrix<Scalar, {o.rows}, {o.cols}>"


def store(o: Output, k: int) -> str:
    if o.name == "poses":
        f, e = divmod(k, 16)
        return f"poses[{f}]({e // 4}, {e % 4})"
    if o.cols == 1:
        return f"{o.name}({k})"
    r, c = divmod(k, o.cols)
    return f"{o.name}({r}, {c})"


class CppBackend:
    name = "cpp"
    templates: ClassVar[dict[str, str]] = {
        "{package}.hpp": "header.hpp.j2",
        "{package}_impl.hpp": "impl.hpp.j2",
        "{package}.cpp": "source.cpp.j2",
        "CMakeLists.txt": "CMakeLists.txt.j2",
        "{package}Config.cmake.in": "config.cmake.in.j2",
        "example.cpp": "example.cpp.j2",
        "selftest.cpp": "selftest.cpp.j2",
    }

    def __init__(self, options: GenerateOptions) -> None:
        self.options = options
        self.env: jinja2.Environment = make_env("kindsl.backends.cpp")
        self.env.globals["sincos_kernel"] = cpp_kernel()
        self.env.globals["sincos_tables"] = "\n".join(table_lines("static const"))
        self.env.globals["sincos_limit"] = LIMIT
        hint = eigen_cmake_dir() if options.eigen_hint is None else options.eigen_hint
        self.env.globals["eigen_hint"] = cmake_quoted(hint) if hint else ""

    def function_context(self, fn: Function, ctx: RobotContext) -> dict[str, Any]:
        syn = CppSyntax(ctx.param_names())
        nf = len(ctx.frame_names())
        used = {fn.graph.payload[i][0] for i in fn.graph.reachable(fn.roots())
                if fn.graph.op[i] == "in"}
        decls, docs, voids, call = [], [], [], []
        for a in fn.inputs:
            if a.kind == "params":
                decls.append("const Params<Scalar>& p")
                docs.append(("p", f"{a.doc} (see Params)"))
                call.append("params")
                if "params" not in used:
                    voids.append("p")
            else:
                decls.append(f"const Eigen::Matrix<Scalar, {a.size}, 1>& {a.name}")
                docs.append((a.name, f"({a.size}) {a.doc}"))
                call.append(a.name)
                if a.name not in used:
                    voids.append(a.name)
        outs = []
        for o in fn.outputs:
            decls.append(f"{output_type(o, nf)}& {o.name}")
            shape = f"{o.rows} x {o.cols}" if o.cols > 1 else f"{o.rows}"
            if o.name == "poses":
                shape = f"{nf} 4 x 4 matrices"
            docs.append((o.name, f"output ({shape}): {strip_layout(o.doc)}"))
            call.append(f"out_{fn.ident}_{o.name}")
            outs.append({"name": o.name, "var": f"out_{fn.ident}_{o.name}",
                         "type": output_type(o, nf).replace("Scalar", "double"),
                         "first": f"out_{fn.ident}_{o.name}" + ("[0](0, 0)" if o.name == "poses"
                                                               else "(0)")})
        by_name = {o.name: o for o in fn.outputs}
        # a large M's dot products: a loop over two local arrays (DotLoop)
        sfn = loop_function(fn, self.options)
        reserved = [a.name for a in fn.inputs] + [o.name for o in sfn.outputs] + ["p"]
        reserved += [*TRIG_NAMES, *LOOP_NAMES, "KPair", PIVOT]
        # the mirrored limbs' like nodes, two at a time (kindsl.ir.pairs)
        pairs = pair_nodes(sfn, ctx.link_pairs) if self.options.pairs else {}
        zeroed = zeroed_outputs(fn)  # not the loop's scratch arrays
        scheduled = schedule(sfn, syn, frozenset(reserved), pairs, zeroed)
        angles = trig_angles(scheduled)
        sections = zero_sections(fn, zeroed, lambda o: f"{o.name}.setZero();")
        if angles:
            sections.append({"title": "joint sin/cos, all at once (kindsl_sincos)",
                             "lines": sincos_lines(angles, "Scalar", counted=False)})
        head, tail = loop_sections(fn, sfn, "Scalar", lambda o, r, c: f"{o.name}({r}, {c})")
        p_head, p_tail = pivot_sections(fn, "Scalar", lambda x: f"({x} > Scalar(0))")
        sections += head + p_head
        tail += p_tail
        for sec in scheduled:
            lines = []
            for st in sec.statements:
                expr = trig_read(st, angles)
                if st.temporary:
                    lines.append(f"const Scalar {st.target} = {expr};")
                elif st.kind == "pair":
                    lines.append(f"const KPair {st.target} = {expr};")
                elif st.target not in by_name:  # the loop's operand arrays
                    lines.append(f"{st.target}[{st.index}] = {expr};")
                else:
                    lines.append(f"{store(by_name[st.target], st.index)} = {expr};")
            sections.append({"title": sec.title, "lines": lines})
        sections += tail
        return {"name": fn.ident, "short": fn.name, "brief": fn.brief,
                "doc": plain_doc(fn, POSES_DOC),
                "ret": "int" if fn.pivots else "void", "status": STATUS_DOC if fn.pivots else "",
                "pairs": has_pairs(scheduled),
                "decls": decls, "docs": docs, "voids": voids, "sections": sections,
                "counts": counts_text(fn), "call": call, "outputs": outs,
                "inputs": [a.name for a in fn.inputs]}


def make_backend(options: GenerateOptions) -> CppBackend:
    return CppBackend(options)

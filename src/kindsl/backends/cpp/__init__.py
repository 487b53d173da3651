"""The C++17 backend: Eigen fixed-size types, templated on the scalar (AD types work)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from kindsl.backends.c.sincos import LIMIT, cpp_kernel, table_text
from kindsl.backends.cfamily import CFamilyBackend
from kindsl.backends.common import (
    GenerateOptions,
    RobotContext,
    line_comment,
    literal,
    plain_doc,
    strip_layout,
)
from kindsl.backends.config import CFamilyConfig
from kindsl.backends.eigen import cmake_quoted, eigen_cmake_dir
from kindsl.ir.constants import ConstantTable, Named
from kindsl.ir.function import Arg, Function, Output
from kindsl.ir.schedule import SYMBOLS, PairSyntax, Statement


@dataclass(frozen=True)
class Config(CFamilyConfig):
    """The C++ backend's options."""

    # Eigen3Config.cmake's folder, a hint in the CMake files; None: the Eigen kindsl
    # compiles against (backends/eigen.py), "": none
    eigen_hint: str | None = None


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


class CppBackend(CFamilyBackend):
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
    pair_type = "KPair"
    local_names = ("KPair",)

    config: Config

    def __init__(self, options: GenerateOptions) -> None:
        super().__init__(options)
        # read as the scalar type, as the literals they replace: Scalar(k_m_link)
        self.constants = ConstantTable(use=lambda name: f"Scalar({name})")
        self.env.globals["sincos_kernel"] = cpp_kernel()
        self.env.globals["sincos_tables"] = table_text()
        self.env.globals["sincos_limit"] = LIMIT
        hint = eigen_cmake_dir() if self.config.eigen_hint is None else self.config.eigen_hint
        self.env.globals["eigen_hint"] = cmake_quoted(hint) if hint else ""

    def syntax(self, ctx: RobotContext) -> CppSyntax:
        return CppSyntax(ctx.param_names())

    def real(self, ctx: RobotContext) -> str:
        return "Scalar"

    def input_decl(self, a: Arg, ctx: RobotContext) -> tuple[str, tuple[str, str], str]:
        if a.kind == "params":
            return "const Params<Scalar>& p", ("p", f"{a.doc} (see Params)"), "params"
        return (f"const Eigen::Matrix<Scalar, {a.size}, 1>& {a.name}",
                (a.name, f"({a.size}) {a.doc}"), a.name)

    def output_decl(self, o: Output, var: str, ctx: RobotContext
                    ) -> tuple[str, tuple[str, str], dict[str, str | int]]:
        nf = len(ctx.frame_names())
        shape = f"{o.rows} x {o.cols}" if o.cols > 1 else f"{o.rows}"
        if o.name == "poses":
            shape = f"{nf} 4 x 4 matrices"
        first = var + ("[0](0, 0)" if o.name == "poses" else "(0)")
        return (f"{output_type(o, nf)}& {o.name}",
                (o.name, f"output ({shape}): {strip_layout(o.doc)}"),
                {"first": first, "type": output_type(o, nf).replace("Scalar", "double")})

    # templated on the scalar: kindsl_sincos and KPair are plain code but for double
    def fast_trig(self) -> bool:
        return True

    def fast_pairs(self) -> bool:
        return self.config.pairs

    def zero_fill(self, o: Output, syn: PairSyntax) -> str:
        return f"{o.name}.setZero();"

    def element(self, o: Output, row: str, col: str) -> str:
        return f"{o.name}({row}, {col})"

    def positive(self, x: str, syn: PairSyntax) -> str:
        return f"({x} > Scalar(0))"

    def store(self, fn: Function, st: Statement) -> str:
        by_name = {o.name: o for o in fn.outputs}
        if st.target not in by_name:  # the loop's operand arrays
            return f"{st.target}[{st.index}]"
        return store(by_name[st.target], st.index)

    def extra(self, fn: Function, ctx: RobotContext, decls: list[str]) -> dict[str, object]:
        return {"name": fn.ident, "doc": plain_doc(fn, POSES_DOC)}


    def constant_decl(self, named: Named, ctx: RobotContext) -> str:
        # inline: one object in every translation unit that includes the templates
        return f"inline constexpr double {named.name} = {literal(named.value)};"

    def comment(self, lines: list[str]) -> list[str]:
        return line_comment("//")(lines)


def make_backend(options: GenerateOptions) -> CppBackend:
    return CppBackend(options)

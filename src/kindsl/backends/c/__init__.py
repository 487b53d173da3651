"""The C99 backend: one header and one source file per robot, standard C99 headers only."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from kindsl.backends.c.sincos import scalar_helper
from kindsl.backends.cfamily import CFamilyBackend
from kindsl.backends.common import GenerateOptions, RobotContext, block_comment, flat_element
from kindsl.backends.config import CFamilyConfig, ConfigError
from kindsl.ir.constants import ConstantTable, Named
from kindsl.ir.function import Arg, Function, Output
from kindsl.ir.schedule import PairSyntax, Statement


@dataclass(frozen=True)
class Config(CFamilyConfig):
    """The C backend's options."""

    # the scalar type: "double" or "float"
    scalar: str = field(default="double", metadata={
        "flag": "--float", "others": "the C++ code is templated on the scalar"})

    def __post_init__(self) -> None:
        if self.scalar not in ("double", "float"):
            raise ConfigError(f"the C scalar is double or float, not '{self.scalar}'")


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


class CBackend(CFamilyBackend):
    name = "c"
    templates: ClassVar[dict[str, str]] = {
        "{package}.h": "header.h.j2",
        "{package}.c": "source.c.j2",
        "CMakeLists.txt": "CMakeLists.txt.j2",
        "{package}Config.cmake.in": "config.cmake.in.j2",
        "example.c": "example.c.j2",
        "selftest.c": "selftest.c.j2",
    }
    pair_type = "kindsl_pair"
    sincos_counted = True
    sincos_real = "double"  # C's kindsl_sincos is for double only (fast_trig)
    local_names = ("zero_k",)

    config: Config

    def __init__(self, options: GenerateOptions) -> None:
        super().__init__(options)
        self.constants = ConstantTable()
        self.env.globals["sincos_helper"] = scalar_helper()

    def syntax(self, ctx: RobotContext) -> CSyntax:
        return CSyntax(self.config.scalar, ctx.param_names())

    def real(self, ctx: RobotContext) -> str:
        return f"{ctx.prefix}_real"

    def input_decl(self, a: Arg, ctx: RobotContext) -> tuple[str, tuple[str, str], str]:
        if a.kind == "params":
            return (f"const {ctx.prefix}_params *p", ("p", f"{a.doc} (see {ctx.prefix}_params)"),
                    "&params")
        return (f"const {self.real(ctx)} {a.name}[{a.size}]", (f"{a.name}[{a.size}]", a.doc),
                a.name)

    def output_decl(self, o: Output, var: str, ctx: RobotContext
                    ) -> tuple[str, tuple[str, str], dict[str, str | int]]:
        shape = f"{o.rows} x {o.cols}, " if o.cols > 1 else ""
        return (f"{self.real(ctx)} {o.name}[{o.size}]",
                (f"{o.name}[{o.size}]", f"output: {shape}{o.doc}"), {"size": o.size})

    # double only: float keeps the library's sinf and cosf, and no SSE2 pairs
    def fast_trig(self) -> bool:
        return self.config.scalar == "double"

    def fast_pairs(self) -> bool:
        return self.config.pairs and self.config.scalar == "double"

    def zero_fill(self, o: Output, syn: PairSyntax) -> str:
        return f"for (int zero_k = 0; zero_k < {o.size}; ++zero_k) " \
            f"{o.name}[zero_k] = {syn.literal(0.0)};"

    def element(self, o: Output, row: str, col: str) -> str:
        return flat_element(o, row, col)  # C's matrices are row-major arrays

    def positive(self, x: str, syn: PairSyntax) -> str:
        return f"({x} > {syn.literal(0.0)})"

    def store(self, fn: Function, st: Statement) -> str:
        return f"{st.target}[{st.index}]"

    def extra(self, fn: Function, ctx: RobotContext, decls: list[str]) -> dict[str, object]:
        # the definition's pointers are restrict (outputs never overlap inputs): the
        # compiler then keeps inputs in registers across the output stores
        defs = [d.replace(" *p", " *restrict p") if d.endswith(" *p")
                else d.replace("[", "[restrict ", 1) for d in decls]
        return {"name": f"{ctx.prefix}_{fn.ident}", "doc": fn.doc, "defs": defs}


    def constant_decl(self, named: Named, ctx: RobotContext) -> str:
        # a static const is no constant expression in C, but read in expressions the
        # compiler folds it as it folds a literal
        literal = self.syntax(ctx).literal(named.value)
        return f"static const {self.real(ctx)} {named.name} = {literal};"

    def comment(self, lines: list[str]) -> list[str]:
        return block_comment(lines)


def make_backend(options: GenerateOptions) -> CBackend:
    return CBackend(options)

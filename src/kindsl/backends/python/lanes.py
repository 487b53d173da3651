"""C kernels that compute LANES states at once, for kindsl.compile's batched loops.

The same straight-line code as the C backend's, scheduled from the same IR,
over GCC/Clang vector types (`kl_vec`: LANES doubles): every + - * / works
lane by lane, so one instruction serves LANES states. The lanes are
IEEE-exact like the scalar code (no reassociation, no contraction under
-std=c99), so a batch gives the same bits as one state at a time: sin and
cos of the inputs are the C backend's inline kernel over lanes
(backends/c/sincos.py); other sin, cos and sqrt are the library's per lane.
Inputs are gathered from LANES rows (a row stride of 0 shares one state),
outputs scattered to contiguous rows. Model constants are named, as in the C
backend's code: each once per file (the caller's ConstantTable), declared by
`constant_declarations` before the kernels.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kindsl.backends.common import block_comment, constant_lines, literal
from kindsl.backends.layout import signature, wrap
from kindsl.ir.constants import ConstantTable
from kindsl.ir.function import Function
from kindsl.ir.graph import Sym
from kindsl.ir.schedule import schedule
from kindsl.names import KEYWORDS

LANES = 4  # states per kernel call; kl_vec and its helpers: backends/templates/batch.c.j2


@dataclass
class LaneSyntax:
    """Inputs are pre-gathered vectors `in_<array>_<k>`; functions are the kl_ helpers."""

    used: set[tuple[str, int]] = field(default_factory=set)

    def literal(self, c: float) -> str:
        return literal(c)

    def input(self, array: str, index: int) -> str:
        self.used.add((array, index))
        return f"in_{array}_{index}"

    def call(self, func: str, arg: str) -> str:
        return f"kl_{func}({arg})"


def kernel(fn: Function, name: str, constants: ConstantTable) -> list[str]:
    """static void kl_<name>(inputs with row strides..., outputs): LANES states; the model
    constants it reads are named in `constants`."""
    syn = LaneSyntax()
    inputs = {a.name for a in fn.inputs}
    reserved = {a.name for a in fn.inputs} | {o.name for o in fn.outputs} | set(KEYWORDS)
    reserved |= {f"in_{a.name}_{k}" for a in fn.inputs for k in range(a.size)}
    reserved |= {f"st_{k}" for k in range(sum(o.size for o in fn.outputs) + 1)}
    n_trig = sum(op in ("sin", "cos") for op in fn.graph.op)
    reserved |= {f"kl_{sc}{k}" for k in range(n_trig) for sc in "sc"}
    sections = schedule(fn, syn, frozenset(reserved), constants=constants)
    args = [f"const double *{a.name}, size_t {a.name}_stride" for a in fn.inputs]
    args += [f"double *{o.name}" for o in fn.outputs]
    lines = [*signature(f"static void kl_{name}", args).split("\n"), "{"]
    read = {array for array, _ in syn.used}
    lines += [f"    (void){a.name};\n    (void){a.name}_stride;" for a in fn.inputs
              if a.name not in read]
    for array, k in sorted(syn.used):
        assert array in inputs, array
        lanes = ", ".join(f"{array}[{j} * {array}_stride + {k}]" for j in range(LANES))
        lines.append("    " + wrap(f"const kl_vec in_{array}_{k} = ", f"{{{lanes}}}"))
    sizes = {o.name: o.size for o in fn.outputs}
    n_st = 0
    trig: dict[str, int] = {}  # angle -> k: its sin and cos are kl_s<k>, kl_c<k>
    for sec in sections:
        lines.append(f"    /* -- {sec.title} */")
        for st in sec.statements:
            if st.kind == "trig" and st.angle not in trig:
                k = trig[st.angle] = len(trig)
                lines.append(f"    kl_vec kl_s{k}, kl_c{k};")
                lines.append(f"    kl_sincos({st.angle}, &kl_s{k}, &kl_c{k});")
            if st.temporary:
                expr = f"kl_{st.func[0]}{trig[st.angle]}" if st.kind == "trig" else st.expr
                lines.append("    " + wrap(f"const kl_vec {st.target} = ", expr))
                continue
            size = sizes[st.target]
            if not isinstance(fn.output(st.target).values[st.index], Sym):  # a constant
                lines += [f"    {st.target}[{j * size + st.index}] = {st.expr};"
                          for j in range(LANES)]
                continue
            n_st += 1
            lines.append("    " + wrap(f"{{ const kl_vec st_{n_st} = ", st.expr))
            lines += [f"      {st.target}[{j * size + st.index}] = st_{n_st}[{j}];"
                      for j in range(LANES)]
            lines.append("    }")
    lines.append("}")
    return lines


def constant_declarations(table: ConstantTable) -> list[str]:
    """The named constants the kernels read, for the top of their file."""
    return constant_lines(table, lambda n: f"static const double {n.name} = {literal(n.value)};",
                          block_comment)

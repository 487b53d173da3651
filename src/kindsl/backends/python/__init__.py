"""The Python backend: a pure-NumPy module (`--target python`) and type stubs.

The same straight-line code serves one state and a batch: each function's
body runs on Python floats (with `math`) for one state, or on NumPy arrays
over the batch (with `numpy`), chosen by the argument `m`, so one state costs
no array overhead and a batch costs one vector operation per IR node.
`kindsl.compile` reuses the signatures, docstrings and stubs made here for
its cffi extension (templates/compiled.py.j2).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from kindsl.backends.common import (
    GenerateOptions,
    RobotContext,
    TemplateBackend,
    banner_lines,
    constant_lines,
    counts_text,
    line_comment,
    plain_doc,
    product_title,
    status_rows,
    strip_layout,
)
from kindsl.backends.config import BackendConfig
from kindsl.backends.layout import wrap_python
from kindsl.ir.constants import ConstantTable
from kindsl.ir.function import PIVOT, Arg, Function, Output, full_name
from kindsl.ir.schedule import schedule
from kindsl.model import Robot
from kindsl.names import PYTHON_KEYWORDS, sanitize

# Arguments with a default, keyword-only in Python: (default expression, doc suffix).
OPTIONAL = {
    "gravity": ("GRAVITY", "default GRAVITY = (0, 0, -9.81)"),
    "base_velocity": ("ZERO6", "default zero"),
    "base_acceleration": ("ZERO6", "default zero"),
    "params": ("None", "default: the model's defaults, PARAM_DEFAULTS"),
}
# Names the generated bodies use besides their arguments and outputs.
_RESERVED = ("m", "np", "math", "contextlib", "batch", "p", "self", "fname", "names",
             "arrays", "result",
             "given", "out", "dst", "src", *PYTHON_KEYWORDS,
             "GRAVITY", "ZERO6", "PARAMS", "PARAM_DEFAULTS", "JOINTS", "FRAMES", "NQ", "NV")


@dataclass
class PythonSyntax:
    """How Python spells the IR's leaves: `q[3]`, and `m.sin` (math or numpy)."""

    def literal(self, c: float) -> str:
        text = repr(float(c))
        return text if ("e" in text or "." in text or "n" in text) else text + ".0"

    def input(self, array: str, index: int) -> str:
        return f"{full_name(array)}[{index}]"

    def call(self, func: str, arg: str) -> str:
        return f"m.{func}({arg})"


def output_shape(o: Output) -> tuple[int, ...]:
    """The NumPy shape of one state's output: poses are (frames, 4, 4)."""
    if o.name == "poses":
        return (o.rows, 4, 4)
    return (o.rows,) if o.cols == 1 else (o.rows, o.cols)


def _shape_text(shape: Sequence[int]) -> str:
    return f"({shape[0]},)" if len(shape) == 1 else "(" + ", ".join(map(str, shape)) + ")"


def signature(fn: Function) -> dict[str, Any]:
    """The Python signature: required arrays positional, the rest keyword-only; names in
    full, as kindsl eval's JSON spells them."""
    required, optional, docs = [], [], []
    for a in fn.inputs:
        name = full_name(a.name)
        if name in OPTIONAL:
            default, note = OPTIONAL[name]
            optional.append(f"{name}=None" if name == "params" else f"{name}={default}")
            docs.append((name, _arg_shape(a), f"{_py_doc(a.doc)}; {note}"))
        else:
            required.append(name)
            docs.append((name, _arg_shape(a), _py_doc(a.doc)))
    docs.sort(key=lambda d: d[0] in OPTIONAL)  # in the signature's order: required first
    params = [*required, "*", *optional, "out=None"]
    many = len(fn.outputs) > 1
    docs.append(("out", "", "optional preallocated output" + ("s, a tuple of arrays"
                 if many else ", an array") + " of the result's shape (C-contiguous "
                 "float64, not overlapping the inputs): filled and returned"))
    return {"params": params, "required": required,
            "optional": [n for n in (full_name(a.name) for a in fn.inputs) if n in OPTIONAL],
            "arg_docs": docs}


def _py_doc(doc: str) -> str:
    return doc.replace("e.g. {0, 0, -9.81}", "e.g. (0, 0, -9.81)")


def _arg_shape(a: Arg) -> str:
    if a.kind == "params":
        return f"({a.size},) or (N, {a.size}) or a mapping name -> value"
    return f"({a.size},) or (N, {a.size})"


def function_info(fn: Function, ctx: RobotContext) -> dict[str, Any]:
    """What every Python template needs of one function (no code)."""
    outs = []
    for o in fn.outputs:
        shape = output_shape(o)
        outs.append({"name": full_name(o.name), "size": o.size, "shape": shape,
                     "shape_text": _shape_text(shape), "doc": strip_layout(o.doc)})
    sig = signature(fn)
    checks = [(full_name(a.name), a.size) for a in fn.inputs if a.kind != "params"]
    has_params = any(a.kind == "params" for a in fn.inputs)
    ret = ("tuple[" + ", ".join("NDArray[np.float64]" for _ in outs) + "]") if len(outs) > 1 \
        else "NDArray[np.float64]"
    doc = plain_doc(fn, "poses[..., k, :, :] maps frame k's coordinates (FRAMES order) to "
                        "base coordinates.")
    return {"name": fn.ident, "short": fn.name, "brief": fn.brief, "doc": doc,
            "counts": counts_text(fn), "outputs": outs, "checks": checks,
            "has_params": has_params, "returns": ret, "lookup": fn.request,
            "pivot_rows": status_rows(fn),
            "inputs": [full_name(a.name) for a in fn.inputs], **sig}


@dataclass(frozen=True)
class Config(BackendConfig):
    """The Python backend's options: none yet."""


class PythonBackend(TemplateBackend):
    name = "python"
    templates: ClassVar[dict[str, str]] = {
        "{package}.py": "module.py.j2",
        "{package}.pyi": "stub.pyi.j2",
    }

    def __init__(self, options: GenerateOptions) -> None:
        super().__init__(options)
        self.constants = ConstantTable()  # the module's, filled as its functions are printed
        self.env.filters["pyrepr"] = repr
        self.env.filters["pytuple"] = lambda xs: repr(tuple(xs))

    def function_context(self, fn: Function, ctx: RobotContext) -> dict[str, Any]:
        syn = PythonSyntax()
        sfn = fn.with_pivots().with_product(packed=False)  # the solves' operands
        names = [a.name for a in fn.inputs] + [o.name for o in sfn.outputs]
        reserved = [*names, *map(full_name, names), *_RESERVED]
        sections = []
        for sec in schedule(sfn, syn, frozenset([*reserved, PIVOT]),
                            constants=self.constants):
            lines = []
            for st in sec.statements:
                head = f"{st.target} = " if st.temporary \
                    else f"{full_name(st.target)}[{st.index}] = "
                lines.append(wrap_python(head, st.expr, _BODY))
            sections.append({"title": sec.title, "lines": lines})
        pr = fn.product
        if pr is not None:
            outs = ", ".join(full_name(name) for name, _ in pr.outputs)
            sections.append({"title": product_title(pr, "a row at a time"),
                             "lines": [f"_solve(m, {pr.factor.name}, {pr.inverses.name}, "
                                       f"{pr.right.name}, ({outs},))"]})
        scratch = [(o.name, o.size) for o in sfn.outputs[len(fn.outputs):] if o.name != PIVOT]
        return {**function_info(fn, ctx), "sections": sections, "scratch": scratch}

    def constant_lines(self, ctx: RobotContext) -> list[str]:
        syn = PythonSyntax()
        return constant_lines(self.constants, lambda n: f"{n.name} = {syn.literal(n.value)}",
                              line_comment("#"))


_BODY = " " * 12  # the statements' indent in module.py.j2


def render(robot: Robot, functions: list[Function], template: str,
           options: GenerateOptions | None = None, code: bool = True,
           **extra: Any) -> str:
    """One Python template over a robot's functions, outside `generate_files`
    (kindsl.compile's wrapper module); `code=False` skips printing the bodies."""
    options = options or GenerateOptions(model_path=robot.source)
    backend = PythonBackend(options)
    ctx = RobotContext(robot, options, functions)
    fctx = [backend.function_context(fn, ctx) if code else function_info(fn, ctx)
            for fn in functions]
    return backend.env.get_template(template).render(
        ctx=ctx, robot=robot, functions=fctx, banner=banner_lines(ctx), package=ctx.package,
        prefix=ctx.prefix, macro=ctx.macro, opts=options, ns=sanitize(robot.name),
        constants=backend.constant_lines(ctx), **extra)


def make_backend(options: GenerateOptions) -> PythonBackend:
    return PythonBackend(options)

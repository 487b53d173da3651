"""What every backend shares: the config protocol, the Jinja environment, the context.

A backend is a `Backend` object (backends/<lang>/__init__.py): a `Syntax`
that spells literals, inputs, calls and output stores, the templates to
render, and how each function's arguments are declared. `generate_files`
traces the robot's functions once and renders every file into memory, so
that a failure never leaves a half-written output folder.
"""

from __future__ import annotations

import functools
import importlib
import itertools
import re
import textwrap
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, TypedDict

import jinja2

from kindsl._version import __version__
from kindsl.backends.config import BackendConfig, config_class, own_config
from kindsl.backends.layout import reflow, signature, wrap
from kindsl.codegen.functions import (
    DENSE_MAX_COORDS,
    DERIVATIVE_FUNCTIONS,
    Request,
    build_functions,
    dense_skipped,
)
from kindsl.ir.constants import ConstantTable, Named
from kindsl.ir.counts import TOTAL_KINDS, op_counts
from kindsl.ir.function import FULL_NAMES, PIVOT, DotLoop, Function, Output, ProductLoop
from kindsl.ir.schedule import Section, Statement, zero_entries
from kindsl.model import Joint, Param, Robot
from kindsl.model.expr import evaluate
from kindsl.model.mirror import link_pairs
from kindsl.names import sanitize, unique_identifiers

# The joint limits' names in every target: position (rad or m), velocity, effort (RobotContext)
LIMIT_NAMES = ("q_lower", "q_upper", "velocity", "effort")


class PrintedSection(TypedDict):
    """A printed section of a C or C++ function body: a comment, then its lines."""

    title: str
    lines: list[str]


@dataclass(frozen=True)
class GenerateOptions:
    """Choices that change the generated code (everything else comes from the model)."""

    requests: tuple[Request, ...] | None = None  # None: default_requests (links, leaf frames)
    model_path: str = ""  # as given on the command line, for the banner
    # the backend's own options (its Config, kindsl.backends.config); None: its defaults
    config: BackendConfig | None = None
    # the derivative functions too (codegen.functions.DERIVATIVE_FUNCTIONS: opt-in)
    derivatives: bool = False


class Backend(Protocol):
    name: str
    templates: dict[str, str]  # output file name pattern -> template name
    config: BackendConfig
    env: jinja2.Environment

    def function_context(self, fn: Function, ctx: RobotContext) -> dict[str, Any]: ...

    def constant_lines(self, ctx: RobotContext) -> list[str]:
        """The file's named constants (kindsl.ir.constants), once its functions are
        printed: the lines the templates print before the functions."""
        ...


class TemplateBackend:
    """A backend's start: its options (its module's Config, checked by own_config) and
    the environment of its templates (kindsl/backends/<name>/templates/)."""

    name: str

    def __init__(self, options: GenerateOptions) -> None:
        self.options = options
        self.config: BackendConfig = own_config(options.config, config_class(self.name),
                                                self.name)
        self.env: jinja2.Environment = make_env(f"kindsl.backends.{self.name}")


def get_backend(name: str, options: GenerateOptions) -> Backend:
    config_class(name)  # ConfigError (a ValueError) for an unknown backend
    module = importlib.import_module(f"kindsl.backends.{name}")
    backend: Backend = module.make_backend(options)
    return backend


@dataclass
class RobotContext:
    """Names and sizes of one robot, shared by every template."""

    robot: Robot
    options: GenerateOptions
    functions: list[Function] = field(default_factory=list)

    @functools.cached_property
    def link_pairs(self) -> dict[str, str]:
        """The robot's mirrored links (kindsl.model.mirror.link_pairs), once for every function."""
        return link_pairs(self.robot)

    @property
    def prefix(self) -> str:
        return sanitize(self.robot.name.lower())

    @property
    def package(self) -> str:
        return f"{self.prefix}_dynamics"

    @property
    def macro(self) -> str:
        return self.prefix.upper()

    @property
    def n(self) -> int:
        """The length of q, qd, qdd, tau: the joints, coupled mimic joints left out."""
        return len(self.coordinates())

    @property
    def nv(self) -> int:
        return self.n + (6 if self.robot.floating else 0)

    def coordinates(self) -> list[Joint]:
        """The joints of q, in order (every joint unless mimic joints are coupled)."""
        return [j for j in self.robot.joints if j.mimic is None]

    def mimic_notes(self) -> list[str]:
        """'joint = multiplier * target + offset' per coupled mimic joint (kindsl.codegen.mimic)."""
        from kindsl.codegen.mimic import mimic_notes

        return mimic_notes(self.robot)

    def missing_derivatives(self) -> tuple[list[str], list[str]]:
        """The derivative functions (codegen.functions.DERIVATIVE_FUNCTIONS) this code
        lacks, and how to get them in pieces of a line (the Python modules' message when
        one is called for)."""
        have = {fn.name for fn in self.functions}
        missing = [name for name in DERIVATIVE_FUNCTIONS if name not in have]
        if dense_skipped(self.robot):
            coords = self.robot.dof + (6 if self.robot.floating else 0)
            return missing, [f"not generated above {DENSE_MAX_COORDS} coordinates (O(n^2) ",
                             f"outputs): {self.robot.name} has {coords}"]
        return missing, ["the derivative functions are opt-in: build with ",
                         "kindsl.compile(robot, derivatives=True), or generate with ",
                         "`kindsl generate --derivatives`"]

    def param_names(self) -> list[str]:
        """The parameters' identifiers (their struct fields), in order."""
        return param_identifiers(self.robot)

    def frame_names(self) -> list[str]:
        return list(self.robot.frame_names())

    def params(self) -> list[tuple[Param, str]]:
        return list(zip(self.robot.params, self.param_names(), strict=True))

    def joint_identifiers(self) -> list[tuple[str, str]]:
        """(model name, identifier) of each joint of q, in order (JOINT_ constants)."""
        names = [j.name for j in self.coordinates()]
        return list(zip(names, unique_identifiers(names), strict=True))

    def frame_identifiers(self) -> list[tuple[str, str]]:
        """(model name, identifier) of each frame, in FK's order (FRAME_ constants)."""
        names = self.frame_names()
        return list(zip(names, unique_identifiers(names), strict=True))

    def limits(self) -> list[tuple[str, list[float | None]]]:
        """(name, a value per joint of q, None where the model gives none) of each joint
        limit (LIMIT_NAMES), parameters at their defaults: the generated constants."""
        env = self.robot.param_defaults()
        out = []
        for name, attr in zip(LIMIT_NAMES, ("lower", "upper", "velocity", "effort"), strict=True):
            values = (None if j.limits is None else getattr(j.limits, attr)
                      for j in self.coordinates())
            out.append((name, [None if v is None else float(evaluate(v, env)) for v in values]))
        return out

    def renames(self) -> list[str]:
        """What the generated code calls the model's names that it cannot spell as they
        are (kindsl.names), one line each, for the headers."""
        fns = [(fn.name, fn.ident) for fn in self.functions]
        lines = [f"{what} {name} -> {ident}" for what, pairs in (
            ("joint", self.joint_identifiers()), ("frame", self.frame_identifiers()),
            ("parameter", [(p.name, i) for p, i in self.params()]), ("function", fns))
                 for name, ident in pairs if name != ident]
        return lines

    def short_names(self) -> list[str]:
        """`short = full name` of each argument or output these functions spell short
        (kindsl.ir.function.FULL_NAMES), for the C and C++ headers."""
        used = {a.name for fn in self.functions for a in fn.inputs} | {
            o.name for fn in self.functions for o in fn.outputs}
        return [f"{k} = {v}" for k, v in FULL_NAMES.items() if k in used]

    def input_arrays(self) -> list[tuple[str, int]]:
        """Every input array some function takes, with its size (params excluded)."""
        seen: dict[str, int] = {}
        for fn in self.functions:
            for a in fn.inputs:
                if a.kind == "array":
                    seen.setdefault(a.name, a.size)
        return list(seen.items())


def param_identifiers(robot: Robot) -> list[str]:
    """The identifiers of a robot's runtime parameters (struct fields), in order."""
    return unique_identifiers([p.name for p in robot.params])


TRIG_NAMES = ("trig_x", "trig_s", "trig_c", "kindsl_sincos")


def trig_angles(sections: list[Section]) -> list[str]:
    """The angles (joint positions, parameters, either plus an offset) of the schedule's
    trig statements: one kindsl_sincos call computes all their sines and cosines (a
    loop the compiler vectorises)."""
    return list(dict.fromkeys(st.angle for sec in sections for st in sec.statements
                              if st.kind == "trig"))


def trig_read(st: Statement, angles: list[str]) -> str:
    """A temporary's expression, reading kindsl_sincos's outputs for an angle's sin or
    cos."""
    if st.kind != "trig" or st.angle not in angles:
        return st.expr
    return f"trig_{st.func[0]}[{angles.index(st.angle)}]"


def sincos_lines(angles: list[str], real: str, counted: bool) -> list[str]:
    """The statements that fill trig_s and trig_c for `angles` with one kindsl_sincos call
    (counted: C's form, which takes the count; C++'s takes arrays)."""
    n = len(angles)
    count = f"{n}, " if counted else ""
    return [wrap(f"const {real} trig_x[{n}] = ", f"{{{', '.join(angles)}}}"),
            f"{real} trig_s[{n}];", f"{real} trig_c[{n}];",
            f"kindsl_sincos({count}trig_x, trig_s, trig_c);"]


LOOP_NAMES = ("dot_rows", "dot_runs", "dot_lo", "dot_hi", "dot_c", "dot_r", "dot_a", "dot_b",
              "dot_v", *(f"dot_s{k}" for k in range(9)))


# In a function of this many operations, an output with this many constant zeros (a
# large tree's M) is zero-filled first, one vectorised loop, instead of a store per zero
# in code that already outgrows the caches. A small function's zero stores cost less
# than the fill: the compiler merges them (benchmarks/HISTORY.md has the measurements).
ZERO_FILL_MIN = 64
ZERO_FILL_MIN_OPS = 2000


def zeroed_outputs(fn: Function) -> frozenset[str]:
    """C and C++: the outputs of a function to fill with zeros before its code
    (kindsl.ir.schedule: their constant zeros then get no store); not FK's poses, an
    array of matrices."""
    if fn.counts.get("total", 0) < ZERO_FILL_MIN_OPS:
        return frozenset()
    return frozenset(o.name for o in fn.outputs
                     if o.name != "poses" and zero_entries(fn, o.name) >= ZERO_FILL_MIN)


def zero_sections(fn: Function, zeroed: frozenset[str],
                  fill: Callable[[Output], str]) -> list[PrintedSection]:
    """The section that fills zeroed_outputs' outputs with zeros before the code, one
    `fill(output)` statement each; none when there are none."""
    if not zeroed:
        return []
    return [{"title": "zeros first (the code below stores the rest)",
             "lines": [fill(o) for o in fn.outputs if o.name in zeroed]}]


STATUS_DOC = ("0 when the factorisation's every pivot is positive; otherwise the 1-based "
              "row of M (the base's 6 first when floating) of the first pivot that is not: "
              "a joint that moves no mass, or a non-finite q; the outputs are then not "
              "valid")


def status_rows(fn: Function) -> list[int]:
    """The status each pivot of fn gives when it fails, in check order (none: void)."""
    return [row for row, _ in fn.pivots]


def pivot_sections(fn: Function, real: str, positive: Callable[[str], str]
                   ) -> tuple[list[PrintedSection], list[PrintedSection]]:
    """C and C++: before the code, the local array of fn.with_pivots(); after it, the
    status: the row of the first pivot that is not positive (`positive(entry)` spells
    the test), else 0. Both empty for a function without pivots."""
    rows = status_rows(fn)
    if not rows:
        return [], []
    head: PrintedSection = {"title": "the factorisation's pivots, filled below",
                            "lines": [f"{real} {PIVOT}[{len(rows)}];"]}
    lines = [f"if (!{positive(f'{PIVOT}[{k}]')}) return {row};" for k, row in enumerate(rows)]
    return [head], [{"title": "status: the first pivot that is not positive", "lines":
                     [*lines, "return 0;"]}]


def loop_function(fn: Function, loops: bool) -> Function:
    """What C and C++ schedule: fn, or (loops) with its DotLoops' entries left to the
    loops, its pivots as a local array (Function.with_pivots) and its ProductLoop's
    operands (the loop's form: L's nonzeros)."""
    looped = fn.looped() if fn.loops and loops else fn
    return looped.with_pivots().with_product(packed=True)


def printed_ops(fn: Function) -> int:
    """The operations C and C++ print straight-line (their compile time grows with them):
    fn's less its DotLoops' entries and its ProductLoop's solves, which run as loops, its
    loops' scratch arrays counted instead."""
    return op_counts(fn.graph, loop_function(fn, True).roots())["total"]


def loop_sections(fn: Function, looped: Function, real: str,
                  store: Callable[[Output, str, str], str]
                  ) -> tuple[list[PrintedSection], list[PrintedSection]]:
    """The sections before and after the scheduled code when `looped` (loop_function's
    result) leaves fn's DotLoops to loops: the loops' operand arrays (locals, declared
    before the code that fills them, each once) and the loops, one section each (after
    the first, in a block of its own: each has its tables; before the solves of a
    ProductLoop whose B they fill); store(output, row, col) spells an element of an
    output. Both empty when there is no loop."""
    if not fn.loops or looped.loops:  # not left to loops
        return [], []
    arrays = {o.name: o for lp in fn.loops for o in (lp.left, lp.right)}
    head: PrintedSection = {"title": "the loop's operands, filled below", "lines": [
        f"{real} {o.name}[{o.size}];" for o in arrays.values()]}
    tail: list[PrintedSection] = []
    outputs = {o.name for o in fn.outputs}
    for k, lp in enumerate(fn.loops):
        out = fn.loop_target(lp)
        # an output, in the target's spelling (C++: Eigen's M(r, c)), or a ProductLoop's B:
        # a local flat array in both, as product_sections declares it here
        spell = functools.partial(store, out) if out.name in outputs else functools.partial(
            flat_element, out)
        lines = _dot_loop_lines(lp, real, spell)
        if k:
            lines = ["{", *(f"    {x}" if x else x for x in lines), "}"]
        tail.append({"title": lp.title, "lines": lines})
    return [head], tail


def flat_element(o: Output, row: str, col: str) -> str:
    """An element of a row-major array (a local one; C's outputs), by expressions of its
    row and column."""
    return f"{o.name}[({row}) * {o.cols} + {col}]"


def _dot_loop_lines(lp: DotLoop, real: str, store: Callable[[str, str], str]) -> list[str]:
    """The loop over a DotLoop's entries, row by row (the row's S read once, in
    registers), each row's columns as runs of consecutive joints (in depth-first order a
    joint's subtree is one run): the innermost loop reads F component by component from
    consecutive doubles, so the compiler vectorises it."""
    by_row: dict[int, list[int]] = {}
    for a, b in lp.entries:
        by_row.setdefault(b, []).append(a)
    rows: list[int] = []
    runs: list[int] = []
    lo: list[int] = []
    hi: list[int] = []
    for b in sorted(by_row):
        rows.append(b)
        runs.append(len(lo))
        for start, end in _runs(sorted(by_row[b])):
            lo.append(start)
            hi.append(end)
    runs.append(len(lo))
    co = lp.offset if lp.col_offset is None else lp.col_offset
    a_at = f"dot_a + {lp.offset}" if lp.offset else "dot_a"
    b_at = f"dot_b + {co}" if co else "dot_b"
    if lp.transposed:
        a_at = f"dot_a + {co}" if co else "dot_a"
        b_at = f"dot_b + {lp.offset}" if lp.offset else "dot_b"
        cell, mirror = store(b_at, a_at), store(a_at, b_at)
    else:
        cell, mirror = store(a_at, b_at), store(b_at, a_at)
    return render_snippet("dot_loop.c.j2", rows=rows, runs=runs, lo=lo, hi=hi, real=real,
                          s=lp.left.name, f=lp.right.name, n=lp.right.cols,
                          width=lp.left.cols, store_rc=cell,
                          store_cr=mirror if lp.symmetric else "").splitlines()


PRODUCT_NAMES = ("prod_start", "prod_k", "prod_tstart", "prod_tk", "prod_tp", "prod_r",
                 "prod_c", "prod_p", "prod_x", "prod_y", "prod_z", "prod_d", "prod_u", "prod_e",
                 *(f"prod_{t}{k}" for t in ("", "t") for k in ("ustart", "ulo", "uhi")),
                 *(f"prod_a{j}" for j in range(8)))


def product_sections(fn: Function, real: str, zero: str,
                     store: Callable[[Output, str, str], str]
                     ) -> tuple[list[PrintedSection], list[PrintedSection]]:
    """C and C++: the sections before and after the scheduled code of fn's ProductLoop:
    its operands (locals: L's nonzeros, the inverses, B, which is zero-filled first
    when product_zeroed says so) and the solves; store(output, row, col) spells an
    element of an output, `zero` the scalar 0. Both empty without a product."""
    pr = fn.product
    if pr is None:
        return [], []
    lines = [f"{real} {o.name}[{o.size}];" for o in pr.operands(packed=True)]
    b = pr.right
    if product_zeroed(fn):
        lines.append(f"for (int prod_c = 0; prod_c < {b.size}; ++prod_c) {b.name}[prod_c] = "
                     f"{zero};")
    head: PrintedSection = {"title": "the solves' operands, filled below", "lines": lines}
    # C's element() parenthesises the row, which clang-format reads as a cast: `(x) * 6`
    loop = _product_lines(pr, real, lambda name, r, c: store(fn.output(name), r, c)
                          .replace(f"({r}) *", f"{r} *"))
    return [head], [{"title": product_title(pr, "in a loop"), "lines": loop}]


def product_zeroed(fn: Function) -> frozenset[str]:
    """The ProductLoop operand that C and C++ fill with zeros first (its zeros then get
    no store): B when it has ZERO_FILL_MIN of them (the identity's columns, the tree's
    zeros)."""
    pr = fn.product
    if pr is None or zero_entries(fn.with_product(True), pr.right.name) < ZERO_FILL_MIN:
        return frozenset()
    return frozenset([pr.right.name])


def product_title(pr: ProductLoop, how: str) -> str:
    """The section title of a ProductLoop's outputs, computed `how`."""
    names = ", ".join(name for name, _ in pr.outputs)
    return f"{names} = -({pr.factor.name}^T {pr.factor.name})^-1 {pr.right.name}, {how}"


def _product_lines(pr: ProductLoop, real: str, store: Callable[[str, str, str], str]
                   ) -> list[str]:
    """The two solves over L's nonzeros (product_loop.c.j2): tables of each row's
    nonzeros below the diagonal (L X = Z) and of each column's (L^T Z = B: their rows
    and their indices in the packed values); store(output name, row, col) spells an
    element of an output."""
    rows, nz = pr.factor.rows, pr.nonzeros()
    by_row: list[list[tuple[int, int]]] = [[] for _ in range(rows)]  # (column, its index)
    by_col: list[list[tuple[int, int]]] = [[] for _ in range(rows)]  # (row, its index)
    for p, (r, c) in enumerate(nz):
        by_row[r].append((c, p))
        by_col[c].append((r, p))
    start, tstart = [0], [0]
    for r in range(rows):
        start.append(start[-1] + len(by_row[r]))
        tstart.append(tstart[-1] + len(by_col[r]))
    outs = [{"cols": cols, "lo": lo, "store": store(name, "prod_r", "prod_c")}
            for name, lo, cols in pr.spans()]
    tables = {"prod_start": start, "prod_k": [c for r in by_row for c, _ in r] or [0],
              "prod_tstart": tstart, "prod_tk": [k for c in by_col for k, _ in c] or [0],
              "prod_tp": [p for c in by_col for _, p in c] or [0]}
    # a solve whose rows skip some columns (B's zeros there): over tables of runs
    full, sparse, longest = (1 << pr.right.cols) - 1, [], 0
    for t, masks in zip(("prod_t", "prod_"), pr.active(), strict=True):
        if all(m == full for m in masks):
            continue
        sparse.append(t)
        runs = [_runs(c for c in range(m.bit_length()) if m >> c & 1) for m in masks]
        tables[f"{t}ustart"] = [0, *itertools.accumulate(map(len, runs))]
        tables[f"{t}ulo"] = [lo for rr in runs for lo, _ in rr] or [0]
        tables[f"{t}uhi"] = [hi for rr in runs for _, hi in rr] or [0]
        longest = max([longest, *(hi - lo for rr in runs for lo, hi in rr)])
    # a run's columns 8 at a time, then its last 4, 2 and 1 (those that can occur)
    widths = [w for w in (8, 4, 2, 1) if w <= longest]
    # one statement each, wrapped (the template's lines would be indented twice)
    lines = [wrap(f"static const unsigned short {name}[{len(v)}] = ",
                  "{" + ", ".join(map(str, v)) + "}") for name, v in tables.items()]
    return lines + render_snippet(
        "product_loop.c.j2", rows=rows, cols=pr.right.cols, real=real, l=pr.factor.name,
        d=pr.inverses.name, b=pr.right.name, outs=outs, widths=widths,
        sparse=sparse).splitlines()


def _runs(xs: Iterable[int]) -> list[tuple[int, int]]:
    """The runs [lo, hi) of consecutive integers in increasing xs, lowest first: a
    DotLoop row's columns, a solve's columns (a mask's set bits)."""
    out: list[tuple[int, int]] = []
    for x in xs:
        if out and out[-1][1] == x:
            out[-1] = (out[-1][0], x + 1)
        else:
            out.append((x, x + 1))
    return out


def has_pairs(sections: list[Section]) -> bool:
    """Whether a scheduled function kept any pair (it then needs the pair type)."""
    return any(st.kind == "pair" for sec in sections for st in sec.statements)


def strip_layout(doc: str) -> str:
    """A doc without the C API's memory layout notes (row-major arrays), for the targets
    whose matrices are real matrices (C++'s Eigen, NumPy, Octave)."""
    return re.sub(r"[,;]? ?row-major ?", " ", doc).replace(" .", ".").strip()


def plain_doc(fn: Function, poses: str) -> str:
    """`fn`'s doc for those targets; `poses`: how the target indexes the frames' poses."""
    return poses if fn.name == "forward_kinematics" else strip_layout(fn.doc)


def counts_text(fn: Function) -> str:
    c = fn.counts
    kinds = ", ".join(f"{c[k]} {'sin+cos pairs' if k == 'sincos' else k}" for k in TOTAL_KINDS)
    return f"{c['total']} operations ({kinds}; and {c['neg']} negations)"


def banner_lines(ctx: RobotContext) -> list[str]:
    src = ctx.options.model_path or ctx.robot.source or "(in memory)"
    return [f"Generated by kindsl {__version__} from {src} (robot {ctx.robot.name}).",
            "Do not edit: regenerate with `kindsl generate` instead."]


CONSTANTS_NOTE = (
    "The model's constants, each once, named after where it comes from: m_L is link L's "
    "mass, c_L_x its centre of mass, I_L_xx its inertia about its origin, tr_L_x and "
    "rot_L_xy the origin and rotation of its joint frame in its parent (tr_F_x, rot_F_xy: "
    "frame F's in its link); a constant folded from several gives their expression.")
CONSTANT_LINE_MAX = 100


def constant_lines(table: ConstantTable, declare: Callable[[Named], str],
                   comment: Callable[[list[str]], list[str]]) -> list[str]:
    """The declarations of a table's constants, in first-use order, under a note on
    their names: each under its origin as a comment (`comment` spells one of these
    lines; above, not beside: clang-format would align comments beside). None without
    constants."""
    if not table.entries:
        return []
    width = CONSTANT_LINE_MAX - 8
    lines = comment(textwrap.wrap(CONSTANTS_NOTE, width))
    for named in table.entries:
        lines += [*comment(textwrap.wrap(named.comment, width)), declare(named)]
    return lines


def line_comment(mark: str) -> Callable[[list[str]], list[str]]:
    """Comment lines of a language whose comments run to the end of the line."""
    return lambda lines: [f"{mark} {t}" for t in lines]


def block_comment(lines: list[str]) -> list[str]:
    """Lines of text as one C comment: `/* a */`, or `/* a`, ` * b`, ` * c */`."""
    body = [t.replace("*/", "* /") for t in lines]
    if len(body) == 1:
        return [f"/* {body[0]} */"]
    return [f"/* {body[0]}", *(f" * {t}" for t in body[1:-1]), f" * {body[-1]} */"]


def c_comment(text: str) -> str:
    """text as a C comment, its lines under CONSTANT_LINE_MAX columns at any indent."""
    return "\n".join(block_comment(textwrap.wrap(text, CONSTANT_LINE_MAX - 8)))


def literal(c: float) -> str:
    text = repr(float(c))
    return text if ("e" in text or "." in text) else text + ".0"


def make_env(package: str) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.PackageLoader(package, "templates"),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False)
    env.filters["sanitize"] = sanitize
    env.filters["literal"] = literal
    env.filters["signature"] = signature
    env.filters["reflow"] = reflow
    env.filters["c_comment"] = c_comment
    env.globals["wrap"] = wrap
    return env


@functools.cache
def _snippets() -> jinja2.Environment:
    return make_env("kindsl.backends")


def render_snippet(template: str, **values: object) -> str:
    """C text that backends and kindsl.compile share (backends/templates/)."""
    return _snippets().get_template(template).render(**values)


def generate_files(robot: Robot, backend_name: str, options: GenerateOptions = GenerateOptions(),
                   progress: Callable[[str], None] | None = None,
                   functions: list[Function] | None = None) -> dict[str, str]:
    """File name -> text for one robot and backend, all rendered in memory."""
    backend = get_backend(backend_name, options)
    fns = functions if functions is not None else build_functions(
        robot, options.requests, progress, options.derivatives)
    ctx = RobotContext(robot, options, fns)
    fctx = []
    for fn in fns:
        if progress is not None:
            progress(f"print {fn.name}")
        fctx.append(backend.function_context(fn, ctx))
    constants = backend.constant_lines(ctx)
    env = backend.env
    # big models have no L^T L factor nor inverse (codegen.functions.DENSE_MAX_COORDS)
    dense = any(fn.name == "inertia_inverse" for fn in fns)
    out: dict[str, str] = {}
    for pattern, template in backend.templates.items():
        # a "{function}" pattern renders one file per function (as `f`), e.g. Octave's .m files
        for f in fctx if "{function}" in pattern else [None]:
            name = pattern.format(package=ctx.package, prefix=ctx.prefix,
                                  function=f["file"] if f else "")
            out[name] = env.get_template(template).render(
                ctx=ctx, robot=robot, functions=fctx, banner=banner_lines(ctx),
                package=ctx.package, prefix=ctx.prefix, macro=ctx.macro, opts=options,
                config=backend.config, ns=sanitize(robot.name), f=f, dense=dense,
                constants=constants)
    return out


def write_files(files: dict[str, str], out_dir: Path) -> list[Path]:
    """Write all files (they were all rendered before anything is written)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, text in sorted(files.items()):
        p = out_dir / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
        paths.append(p)
    return paths

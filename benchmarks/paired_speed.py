"""Old and new generated code of one robot, every function, timed in one program.

    PYTHONPATH=src .venv/bin/python benchmarks/paired_speed.py ex-ur5 ex-hyq ur5 hyq \\
        --target c cpp --old f16b655

Old code is what `kindsl generate` wrote at commit --old (its src/ taken with
`git archive` into the work folder and run on its own PYTHONPATH); new code is
what this checkout's src/ writes. Both are compiled with the same flags
(-O3 -DNDEBUG; -march=native only with --native) and linked into one program:
the old C functions renamed by -D<prefix>_<fn>=old_<prefix>_<fn>, the old C++
namespace by -D<ns>=<ns>_old (a check refuses the program if the two libraries
still define a common symbol outside Eigen and std, which the linker would
merge silently). The program first runs both on every state and compares their
outputs (bit for bit, and the largest relative difference), then times each
function: a warm-up pass of each, then --passes passes of each over the same
states, old and new alternating pass by pass (ABAB...); ns per call = pass time
/ states; it prints the median of each and new/old. The program is linked twice
(LAYOUTS) and a function's ratio is the geometric mean of both programs'. With
the same code on both sides (--old HEAD) and 200 passes, ur5's 22 C functions
came within 0.96-1.02 on a loaded machine; with 30 passes, up to 1.08. Robots are the specs of
`kindsl bench` (kindsl.bench.robots: model files and example-robot-data names).
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jinja2
import numpy as np

from kindsl.bench.adapters import STATE_FIELDS, c_call, cpp_call
from kindsl.bench.build import CompileJob, compile_all
from kindsl.bench.codegen import double_only
from kindsl.bench.robots import ROBOTS, BenchRobot, resolve
from kindsl.bench.states import random_states
from kindsl.codegen.functions import build_functions
from kindsl.ir.function import Function
from kindsl.names import sanitize
from kindsl.pinocchio_bridge import to_pinocchio

ROOT = Path(__file__).resolve().parent.parent
FIELDS = (*STATE_FIELDS, "f_ext")
# The objects' link order of each program (old library, old adapter, new library, new
# adapter, main). Where a function lies in the program moves its time by itself: the
# same code on both sides (--old HEAD) gave ur5's C forward_dynamics new/old 1.13-1.20
# in three runs with the old side linked first and 0.97-1.02 with the new side first.
# Each function's ratio is therefore the geometric mean of both programs' ratios.
# --align: code alignment fixed on both sides, which takes out most of that effect
# (same code, ex-hyq's C inverse_dynamics_fext: 1.33 and 0.77 unaligned, 0.95-1.06 aligned)
ALIGN = ("-falign-functions=64", "-falign-loops=64")
LAYOUTS = {"old-first": (0, 1, 2, 3, 4), "new-first": (2, 3, 0, 1, 4)}

API = """/* paired_speed.py: the interface between the timing program and one side's code. */
#ifndef PP_API_H
#define PP_API_H
#ifdef __cplusplus
extern "C" {
#endif
typedef struct pp_state {
{% for f in fields %}
    const double* {{ f }};
{% endfor %}
} pp_state;
typedef struct pp_fn {
    const char* name;
    double (*run)(long i);
    void (*read)(double* out);
    int size;
} pp_fn;
typedef struct pp_side {
    void (*prepare)(const pp_state* states, long n);
    int count;
    const pp_fn* fns;
} pp_side;
#ifdef __cplusplus
}
#endif
#endif
"""

ADAPTER_C = """#include "pp_api.h"
#include "{{ header }}"

static const pp_state* states_;
{% if params %}
static const {{ prefix }}_params params_ = {{ prefix | upper }}_PARAMS_DEFAULT;
{% endif %}

static void prepare(const pp_state* states, long n)
{
    (void)n;
    states_ = states;
}
{% for f in fns %}

static {{ prefix }}_real out_{{ loop.index0 }}[{{ f.size }}];

static double run_{{ loop.index0 }}(long i)
{
    const pp_state* s = &states_[i];
    {{ f.call_name }}({{ f.args | join(", ") }});
    return out_{{ loop.index0 }}[0];
}

static void read_{{ loop.index0 }}(double* out)
{
    for (int k = 0; k < {{ f.size }}; ++k) out[k] = out_{{ loop.index0 }}[k];
}
{% endfor %}

static const pp_fn fns_[] = {
{% for f in fns %}
    {"{{ f.name }}", run_{{ loop.index0 }}, read_{{ loop.index0 }}, {{ f.size }}},
{% endfor %}
};
const pp_side PP_SIDE = {prepare, {{ fns | length }}, fns_};
"""

ADAPTER_CPP = """#include <array>
#include <vector>

#include <Eigen/Core>

#include "pp_api.h"
#include "{{ header }}"

namespace {
{% for name, size in inputs %}
std::vector<Eigen::Matrix<double, {{ size }}, 1>> {{ name }};
{% endfor %}
{% if params %}
const {{ ns }}::Params<double> params_{};
{% endif %}

void prepare(const pp_state* states, long n)
{
{% for name, size in inputs %}
    {{ name }}.assign(static_cast<size_t>(n), Eigen::Matrix<double, {{ size }}, 1>::Zero());
{% endfor %}
    for (long i = 0; i < n; ++i) {
{% for name, size in inputs %}
        for (int k = 0; k < {{ size }}; ++k) {{ name }}[i](k) = states[i].{{ name }}[k];
{% endfor %}
    }
}

template <typename M> void put(const M& m, double*& out)
{
    for (int r = 0; r < m.rows(); ++r)
        for (int c = 0; c < m.cols(); ++c) *out++ = m(r, c);
}
template <typename M, size_t N> void put(const std::array<M, N>& a, double*& out)
{
    for (const auto& m : a) put(m, out);
}
{% for f in fns %}
{% set k = loop.index0 %}

{% for o in f.outputs %}
{{ o.type }} {{ o.var }};
{% endfor %}

double run_{{ k }}(long i)
{
    {{ ns }}::{{ f.call_name }}<double>({{ f.args | join(", ") }});
    return {{ f.outputs[0].first }};
}

void read_{{ k }}(double* out)
{
{% for o in f.outputs %}
    put({{ o.var }}, out);
{% endfor %}
}
{% endfor %}

const pp_fn fns_[] = {
{% for f in fns %}
    {"{{ f.name }}", run_{{ loop.index0 }}, read_{{ loop.index0 }}, {{ f.size }}},
{% endfor %}
};
}  // namespace

extern "C" const pp_side PP_SIDE = {prepare, {{ fns | length }}, fns_};
"""

MAIN = r"""#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "pp_api.h"

extern const pp_side pp_old, pp_new;
#define NS {{ states }}
{% for f, size in sizes %}
static double {{ f }}_[NS * {{ size }}];
{% endfor %}
static pp_state st[NS];

static void load(const char* dir, const char* name, double* to, long count)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s.bin", dir, name);
    FILE* f = fopen(path, "rb");
    if (!f || fread(to, sizeof(double), (size_t)count, f) != (size_t)count) {
        fprintf(stderr, "%s: cannot read %ld values\n", path, count);
        exit(2);
    }
    fclose(f);
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e9 + t.tv_nsec;
}

static int cmp(const void* a, const void* b)
{
    double x = *(const double*)a, y = *(const double*)b;
    return (x > y) - (x < y);
}

static double median(double* v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Every state through both sides: how many outputs are equal bit for bit, and the
 * largest |old - new| / max(|old|, |new|) over the values that are not. */
static void compare(const pp_fn* a, const pp_fn* b, long* same, double* rel)
{
    double* x = malloc(sizeof(double) * (size_t)a->size);
    double* y = malloc(sizeof(double) * (size_t)a->size);
    *same = 0;
    *rel = 0;
    for (long i = 0; i < NS; ++i) {
        a->run(i);
        a->read(x);
        b->run(i);
        b->read(y);
        int eq = memcmp(x, y, sizeof(double) * (size_t)a->size) == 0;
        *same += eq;
        for (int k = 0; !eq && k < a->size; ++k) {
            double d = fabs(x[k] - y[k]), m = fmax(fabs(x[k]), fabs(y[k]));
            double r = d == 0 ? 0 : (m > 0 ? d / m : INFINITY);
            *rel = isnan(r) ? INFINITY : fmax(*rel, r);
        }
    }
    free(x);
    free(y);
}

static double pass(const pp_fn* f, double* acc)
{
    double t0 = now();
    for (long i = 0; i < NS; ++i) *acc += f->run(i);
    return (now() - t0) / NS;
}

static int wanted(const char* name, int argc, char** argv)
{
    if (argc <= 3) return 1;
    for (int k = 3; k < argc; ++k)
        if (strcmp(argv[k], name) == 0) return 1;
    return 0;
}

int main(int argc, char** argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s STATES_DIR PASSES [FUNCTION...]\n", argv[0]);
        return 2;
    }
    int passes = atoi(argv[2]);
    double* to = malloc(sizeof(double) * (size_t)passes);
    double* tn = malloc(sizeof(double) * (size_t)passes);
    double acc = 0;
{% for f, size in sizes %}
    load(argv[1], "{{ f }}", {{ f }}_, NS * {{ size }});
{% endfor %}
    for (long i = 0; i < NS; ++i) {
{% for f in fields %}
        st[i].{{ f }} = {{ (f ~ "_ + i * " ~ dict(sizes)[f]) if f in dict(sizes) else "0" }};
{% endfor %}
    }
    pp_old.prepare(st, NS);
    pp_new.prepare(st, NS);
    for (int k = 0; k < pp_old.count; ++k) {
        const pp_fn *a = &pp_old.fns[k], *b = &pp_new.fns[k];
        if (!wanted(a->name, argc, argv)) continue;
        long same;
        double rel;
        compare(a, b, &same, &rel);
        pass(a, &acc);
        pass(b, &acc);
        for (int p = 0; p < 2 * passes; ++p) {
            if (p % 2 == 0) to[p / 2] = pass(a, &acc);
            else tn[p / 2] = pass(b, &acc);
        }
        double mo = median(to, passes), mn = median(tn, passes);
        printf("%s %.2f %.2f %.4f %ld %.3g\n", a->name, mo, mn, mn / mo, same, rel);
        fflush(stdout);
    }
    fprintf(stderr, "checksum %g\n", acc);
    return 0;
}
"""


@dataclass
class Side:
    """One side's generated package and how its names are kept apart from the other's."""

    name: str  # "old" or "new"
    src: Path  # the kindsl sources that generate it
    out: Path  # the generated package
    defines: tuple[str, ...] = ()


def old_sources(commit: str, work: Path) -> Path:
    """src/ of `commit`, unpacked once into the work folder."""
    dest = work / f"src-{commit}"
    if not (dest / "src" / "kindsl").is_dir():
        dest.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "src"],
                                 capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return dest / "src"


def generate(side: Side, br: BenchRobot, target: str, work: Path) -> None:
    """`kindsl generate` of one side, run on that side's sources."""
    cmd = [sys.executable, "-m", "kindsl.cli", "generate", br.source, "--target", target,
           "-o", str(side.out), "--quiet", "--force"]
    if ROBOTS.get(br.label, ("", False))[1] and br.source.endswith(".urdf"):
        cmd.append("--floating-base")
    env = {**os.environ, "PYTHONPATH": str(side.src),
           "KINDSL_CACHE": str(work / f"cache-{side.name}")}
    subprocess.run(cmd, check=True, env=env)


def write_states(br: BenchRobot, fns: list[Function], count: int, seed: int,
                 out: Path) -> dict[str, int]:
    """The states (kindsl.bench.states, plus random external forces) as <field>.bin."""
    st = random_states(br.robot, to_pinocchio(br.robot), count, seed)
    sizes = {a.name: a.size for f in fns for a in f.inputs if a.kind != "params"}
    unknown = set(sizes) - set(FIELDS)
    if unknown:
        raise SystemExit(f"{br.label}: inputs {sorted(unknown)} have no place in the states")
    arrays = {f: getattr(st, f) for f in STATE_FIELDS}
    if "f_ext" in sizes:
        arrays["f_ext"] = np.random.default_rng(seed + 1).uniform(-5, 5, (count, sizes["f_ext"]))
    out.mkdir(parents=True, exist_ok=True)
    for name in sizes:
        np.ascontiguousarray(arrays[name], dtype="<f8").tofile(out / f"{name}.bin")
    return sizes


def render(text: str, **values: Any) -> str:
    env = jinja2.Environment(undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True)
    return env.from_string(text).render(**values)


def adapter(target: str, br: BenchRobot, fns: list[Function], header: str) -> str:
    """One side's adapter (the same text for both: the header and -D names differ)."""
    params = bool(br.robot.params)
    if target == "c":
        prefix = sanitize(br.robot.name.lower())
        calls = [{"name": f.ident, **c_call(f, prefix, f"out_{k}")} for k, f in enumerate(fns)]
        return render(ADAPTER_C, header=header, prefix=prefix, params=params, fns=calls)
    nframes = len(br.robot.frame_names())
    calls = [{"name": f.ident, **cpp_call(f, f"out_{k}_", nframes)} for k, f in enumerate(fns)]
    inputs = {a.name: a.size for f in fns for a in f.inputs if a.kind != "params"}
    return render(ADAPTER_CPP, header=header, ns=sanitize(br.robot.name), params=params,
                  fns=calls, inputs=list(inputs.items()))


def side_names(target: str, br: BenchRobot, fns: list[Function]) -> tuple[str, ...]:
    """The -D definitions that give the old side's exported names their own."""
    if target == "cpp":
        ns = sanitize(br.robot.name)
        return (f"{ns}={ns}_old",)
    prefix = sanitize(br.robot.name.lower())
    return tuple(f"{prefix}_{f.ident}=old_{prefix}_{f.ident}" for f in fns)


def library(target: str, out: Path, work: Path) -> tuple[Path, str]:
    """The generated library's source (C++: its double instantiations only) and header."""
    ext, hext = (".c", ".h") if target == "c" else (".cpp", ".hpp")
    src = next(p for p in out.iterdir() if p.name.endswith("_dynamics" + ext))
    if target == "cpp":
        work.mkdir(parents=True, exist_ok=True)
        dbl = out / f"{src.stem}_double.cpp"
        dbl.write_text(double_only(src.read_text(encoding="utf-8")), encoding="utf-8")
        src = dbl
    return src, src.name.split("_dynamics")[0] + "_dynamics" + hext


def defined(obj: Path) -> set[str]:
    out = subprocess.run(["nm", "-g", "--defined-only", "--format=posix", str(obj)],
                         capture_output=True, text=True, check=True).stdout
    return {line.split()[0] for line in out.splitlines() if line.strip()}


def check_apart(old: Path, new: Path) -> None:
    """No symbol of the generated code in both libraries (weak ones would merge)."""
    common = defined(old) & defined(new)
    if not common:
        return
    names = subprocess.run(["c++filt"], input="\n".join(sorted(common)), capture_output=True,
                           text=True, check=True).stdout.split("\n")
    ours = [n for n in names if n and not re.match(r"^(\S+ )?(Eigen|std|__gnu_cxx)::", n)]
    if ours:
        raise SystemExit(f"old and new both define {ours[:5]} ({len(ours)} in all)")


def build(target: str, br: BenchRobot, fns: list[Function], sides: list[Side], sizes:
          dict[str, int], states: int, native: bool, work: Path,
          flags: tuple[str, ...] = ()) -> list[Path]:
    """Compile both libraries, their adapters and the timing program; link it twice, the
    old side's objects first and the new side's first (see LAYOUTS)."""
    lang = "c" if target == "c" else "cpp"
    objs, libs = [], []
    jobs = []
    for side in sides:
        src, header = library(target, side.out, work)
        text = adapter(target, br, fns, header)
        asrc = work / f"adapter_{side.name}.{lang}"
        asrc.write_text(text, encoding="utf-8")
        lib = CompileJob(src, work / "obj" / f"{side.name}.o", lang, native,
                         (side.out,), 1, defines=side.defines, flags=flags)
        glue = CompileJob(asrc, work / "obj" / f"adapter_{side.name}.o", lang, False,
                          (side.out, work), 0, defines=(*side.defines, f"PP_SIDE=pp_{side.name}"))
        jobs += [lib, glue]
        libs.append(lib.obj)
    (work / "pp_api.h").write_text(render(API, fields=FIELDS), encoding="utf-8")
    main = work / "pp_main.c"
    main.write_text(render(MAIN, states=states, sizes=list(sizes.items()), fields=FIELDS),
                    encoding="utf-8")
    jobs.append(CompileJob(main, work / "obj" / "pp_main.o", "c", False, (work,)))
    compile_all(jobs, workers=2, timeout=1200)
    for job in jobs:
        if job.error:
            raise SystemExit(f"{job.source}: {job.error}")
        objs.append(job.obj)
    check_apart(libs[0], libs[1])
    (work / "differing.txt").write_text("".join(f"{n}\n" for n in sorted(
        differing(libs[0], libs[1], fns))), encoding="utf-8")
    linker = os.environ.get("CC", "gcc") if target == "c" else os.environ.get("CXX", "g++")
    exes = []
    for layout, order in LAYOUTS.items():
        exe = work / f"paired_{layout}"
        subprocess.run([linker, *(str(objs[k]) for k in order), "-lm", "-o", str(exe)],
                       check=True)
        exes.append(exe)
    return exes


def machine_code(obj: Path) -> dict[str, list[str]]:
    """Each generated function's instructions (objdump), by its identifier, with the
    addresses and the old side's renames taken out: what placement cannot change."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", str(obj)],
                         capture_output=True, text=True, check=True).stdout
    code: dict[str, list[str]] = {}
    body: list[str] | None = None
    for line in out.splitlines():
        head = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if head:
            name = re.search(r"(\w+)<double>\(", head.group(1)) or re.search(
                r"^(?:old_)?[a-z0-9_]+?_(\w+)$", head.group(1))
            body = code.setdefault(name.group(1) if name else head.group(1), [])
        elif body is not None and "\t" in line:
            ins = re.sub(r"[0-9a-f]+ <[^>]*>", "@", line.split("\t", 1)[1])
            body.append(re.sub(r"old_|_old::", "", ins).strip())
    return code


def differing(old: Path, new: Path, fns: list[Function]) -> set[str]:
    """The functions whose machine code differs between the two libraries."""
    a, b = machine_code(old), machine_code(new)
    names = {f.ident for f in fns}
    found = {n for n in names if any(k.endswith(n) for k in b)}
    if found != names:
        raise SystemExit(f"no machine code found for {sorted(names - found)[:5]}")
    return {n for n in names if _code_of(a, n) != _code_of(b, n)}


def _code_of(code: dict[str, list[str]], ident: str) -> list[str]:
    # C symbols are <prefix>_<ident>: the longest key that ends in _<ident> or is it
    keys = [k for k in code if k == ident or k.endswith("_" + ident)]
    return code[min(keys, key=len)] if keys else []


@dataclass
class Row:
    robot: str
    target: str
    function: str
    old_ns: float
    new_ns: float
    ratio: float  # the geometric mean of the layouts' new/old
    ratios: tuple[float, ...]  # each layout's (LAYOUTS)
    same: int  # states whose outputs are equal bit for bit
    rel: float  # the largest relative difference of the others
    same_code: bool  # old and new compile to the same instructions


def run_one(spec: str, target: str, args: argparse.Namespace) -> list[Row]:
    br = resolve(spec)
    work = args.work / f"{br.label}-{target}"
    sides = [Side("old", old_sources(args.old, args.work), work / "old"),
             Side("new", ROOT / "src", work / "new")]
    fns = build_functions(br.robot)
    sides[0].defines = side_names(target, br, fns)
    for side in sides:
        generate(side, br, target, work)
    sizes = write_states(br, fns, args.states, args.seed, work / "states")
    exes = build(target, br, fns, sides, sizes, args.states, args.native, work,
                 ALIGN if args.align else ())
    runs = [subprocess.run([str(exe), str(work / "states"), str(args.passes), *args.only],
                           capture_output=True, text=True, check=True).stdout.splitlines()
            for exe in exes]
    changed = set((work / "differing.txt").read_text(encoding="utf-8").split())
    rows = []
    for lines in zip(*runs, strict=True):
        fields = [line.split() for line in lines]
        old = float(np.mean([float(f[1]) for f in fields]))
        new = float(np.mean([float(f[2]) for f in fields]))
        ratios = tuple(float(f[3]) for f in fields)
        rows.append(Row(br.label, target, fields[0][0], old, new,
                        float(np.prod(ratios) ** (1 / len(ratios))), ratios,
                        min(int(f[4]) for f in fields), max(float(f[5]) for f in fields),
                        fields[0][0] not in changed))
    return rows


def table(rows: list[Row], states: int) -> str:
    lines = ["| robot | target | function | old ns | new ns | new/old | "
             + " | ".join(LAYOUTS) + " | outputs | machine code |",
             "|---|---|---|---:|---:|---:|" + "---:|" * len(LAYOUTS) + "---|---|"]
    for r in rows:
        same = "identical" if r.same == states else f"{r.same}/{states} identical, rel {r.rel:.1e}"
        lines.append(f"| {r.robot} | {r.target} | {r.function} | {r.old_ns:.1f} | "
                     f"{r.new_ns:.1f} | {r.ratio:.3f} | "
                     + " | ".join(f"{x:.3f}" for x in r.ratios) + f" | {same} | "
                     + ("same" if r.same_code else "differs") + " |")
    return "\n".join(lines)


def summary(rows: list[Row], states: int) -> str:
    """Per robot and target: how many functions, their new/old (least, median, most),
    those over 3%, and whether every output was the same bit for bit."""
    lines = ["| robot | target | functions | code differs | new/old min | median | max | "
             "over 1.03 (* = same code) | outputs |",
             "|---|---|---:|---:|---:|---:|---:|---|---|"]
    groups: dict[tuple[str, str], list[Row]] = {}
    for r in rows:
        groups.setdefault((r.robot, r.target), []).append(r)
    for (robot, target), rs in groups.items():
        ratios = [r.ratio for r in rs]
        over = ", ".join(f"{r.function} {r.ratio:.3f}{'*' if r.same_code else ''}"
                         for r in rs if r.ratio > 1.03) or "none"
        same = all(r.same == states for r in rs)
        lines.append(f"| {robot} | {target} | {len(rs)} | "
                     f"{sum(not r.same_code for r in rs)} | {min(ratios):.3f} | "
                     f"{float(np.median(ratios)):.3f} | {max(ratios):.3f} | {over} | "
                     f"{'bit-identical' if same else 'differ'} |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("robots", nargs="+", help="kindsl bench specs: ur5, hyq, FILE.kindsl, ...")
    ap.add_argument("--target", nargs="+", choices=("c", "cpp"), default=["c", "cpp"])
    ap.add_argument("--old", default="f16b655", help="the commit of the old code")
    ap.add_argument("--passes", type=int, default=200, help="timed passes of each side")
    ap.add_argument("--states", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--native", action="store_true", help="compile both with -march=native")
    ap.add_argument("--align", action="store_true",
                    help="both libraries with " + " ".join(ALIGN) + " (a control for placement)")
    ap.add_argument("--only", nargs="+", default=[], help="these functions only (a rerun)")
    ap.add_argument("--work", type=Path, default=Path("/tmp/paired_speed"))
    args = ap.parse_args()
    rows = []
    for spec in args.robots:
        for target in args.target:
            got = run_one(spec, target, args)
            for r in got:
                flag = "  <- over 3%" if r.ratio > 1.03 else ""
                print(f"{r.robot} {r.target} {r.function}: old {r.old_ns:.1f} ns, new "
                      f"{r.new_ns:.1f} ns, new/old {r.ratio:.3f} "
                      f"({', '.join(f'{x:.3f}' for x in r.ratios)}){flag}", flush=True)
            rows += got
    print(table(rows, args.states))
    print(summary(rows, args.states))
    worse = [r for r in rows if r.ratio > 1.03]
    print(f"{len(rows)} functions; {len(worse)} over 3% slower at the median"
          + (": " + ", ".join(f"{r.robot}/{r.target}/{r.function}" for r in worse) if worse
             else ""))


if __name__ == "__main__":
    main()

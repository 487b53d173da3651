"""The benchmark's outputs: Markdown tables, the JSON file, the plot (paper's Figure 5 style)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from kindsl.bench.codegen import ALGORITHMS, TITLES

HEADLINE = "cpp"  # the C++ backend at -O3 -DNDEBUG: the one the targets are about
SHORT = {"rnea": "ID (RNEA)", "crba": "M (CRBA)", "aba": "FD (ABA)", "fk": "FK", "jac": "Jacobian",
         "rnea_derivatives": "ID derivatives", "aba_derivatives": "FD derivatives"}


def _ns(x: float) -> str:
    return f"{x:.0f}" if x >= 100 else f"{x:.1f}"


def _noisy(fe: dict[str, Any], impl: str) -> bool:
    """The ratio of medians and the ratio of minima disagree by over 25%: the
    machine's load changed the median (the min-max spread shows by how much)."""
    pin = fe["pinocchio"].get("native_run" if impl.endswith("native") else "generic_run")
    ours = fe["ours"].get(impl)
    if not pin or not ours or ours["min"] <= 0:
        return False
    return abs(fe["ratio"][impl] / (pin["min"] / ours["min"]) - 1.0) > 0.25


def _ratio(fe: dict[str, Any], impl: str) -> str:
    if impl in fe["ratio"]:
        return f"{fe['ratio'][impl]:.1f}x" + ("*" if _noisy(fe, impl) else "")
    if impl in fe.get("skipped", {}):
        return "not built"
    chk = fe["check"].get(impl)
    if chk is None:
        return "n/a"
    if "error" in chk:
        return "not built"
    return f"WRONG ({chk['max_rel_err']:.1e})"


def json_results(summary: dict[str, Any]) -> dict[str, Any]:
    """The --json file: the machine, then per robot and function the ns per call of
    ours and Pinocchio's (median, min, max) and the ratio, with the details beside."""
    return summary


def write_json(summary: dict[str, Any], path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(json_results(summary), indent=1) + "\n", encoding="utf-8")


def machine_lines(summary: dict[str, Any]) -> list[str]:
    m = summary["machine"]
    return [
        f"- machine: {m['cpu']}, {m['cores']} cores ({m['platform']})",
        f"- compiler: {m['compiler']}; flags `{m['flags']}` for everything (Pinocchio's side "
        f"of the program and our code); `-march=native` is applied to our code only and "
        f"shown apart (`cpp-native`), never as the headline",
        f"- Pinocchio {m['pinocchio']} (PyPI `pin`; its algorithms compiled from the wheel's "
        f"headers with the same flags, not its library's precompiled ones), Eigen {m['eigen']}",
        f"- method: the same {m['states']} random states for every implementation, one warm-up "
        f"pass, then {m['reps']} passes, implementations alternating every tenth of the states; "
        f"ns per call = pass time / "
        f"{m['states']}; table: median over passes (min-max in brackets); ratio = "
        f"Pinocchio's median / ours; a speed is shown only where our outputs equal "
        f"Pinocchio's on every state to {m['tolerance']:g} relative (max-norm)"
        + (f"; each robot's program ran {m['rounds']} times (all robots once per round) "
           f"and the table takes its run where Pinocchio's medians add up to the least "
           f"(the quietest machine, judged by the reference alone)"
           if m.get("rounds", 1) > 1 else ""),
    ]


def markdown(summary: dict[str, Any]) -> str:
    robots = summary["robots"]
    impls = sorted({i for r in robots for f in r["functions"].values()
                    for i in (*f["check"], *f.get("skipped", {}))},
                   key=lambda i: (i != HEADLINE, i))
    out = ["### Speed-up over Pinocchio (C++ backend, -O3 -DNDEBUG; higher is better)", ""]
    algs = [a for a in ALGORITHMS if any(a in r["functions"] for r in robots)]
    out.append("| robot | DoF | " + " | ".join(SHORT[a] for a in algs) + " |")
    out.append("|---|---:|" + "---:|" * len(algs))
    for r in robots:
        dof = f"{r['dof']}{' + 6' if r['floating'] else ''}"
        cells = [_ratio(r["functions"][a], HEADLINE) if a in r["functions"] else ""
                 for a in algs]
        out.append(f"| {r['robot']} | {dof} | " + " | ".join(cells) + " |")
    out += ["", "\\* the ratio of the fastest passes differs by over 25%: the shared machine's "
            "load moved a median (see the spreads below).", "", "### Details", "",
            "ns per call: median [min-max]. ops: our function's operation count "
            "(mul + add + div + sin/cos + sqrt). gen: seconds to generate it; compile: seconds "
            "to compile it; code: its object's text size (C++).", ""]
    others = [i for i in impls if i != HEADLINE]
    out.append("| robot | function | Pinocchio ns | ours ns | ratio | "
               + " | ".join(f"{i} ratio" for i in others)
               + " | ops | gen s | compile s | code KiB |")
    out.append("|---|---|---:|---:|---:|" + "---:|" * len(others) + "---:|---:|---:|---:|")
    for r in robots:
        for a in algs:
            fe = r["functions"].get(a)
            if fe is None:
                continue
            pin = fe["pinocchio"].get("generic_run")
            ours = fe["ours"].get(HEADLINE)
            pin_s = f"{_ns(pin['median'])} [{_ns(pin['min'])}-{_ns(pin['max'])}]" if pin else ""
            ours_s = (f"{_ns(ours['median'])} [{_ns(ours['min'])}-{_ns(ours['max'])}]"
                      if ours else "")
            comp = fe["compile_seconds"].get(HEADLINE)
            size = fe["object_bytes"].get(HEADLINE)
            out.append(
                f"| {r['robot']} | {SHORT[a]} | {pin_s} | {ours_s} | {_ratio(fe, HEADLINE)} | "
                + " | ".join(_ratio(fe, i) for i in others)
                + f" | {fe['ops'].get('total', '')} | {fe['generation_seconds']:.2f} | "
                + (f"{comp:.1f}" if comp is not None else "") + " | "
                + (f"{size / 1024:.1f}" if size is not None else "") + " |")
    out += ["", *code_size_lines(summary), "", *machine_lines(summary), ""]
    return "\n".join(out)


SIZE_BINS = ((0, 32), (32, 64), (64, 96), (96, 256), (256, 1024), (1024, 1 << 30))  # KiB


def code_size_lines(summary: dict[str, Any]) -> list[str]:
    """Where code size starts to cost: ns per operation by object size, and the
    smallest function that loses to Pinocchio against the largest that wins."""
    rows = []  # (bytes, ns per op, ratio, what, dynamics?) of every timed object
    for r in summary["robots"]:
        for a, fe in r["functions"].items():
            for impl, t in fe["ours"].items():
                size = fe["object_bytes"].get(impl)
                if size and fe["ops"]["total"]:
                    rows.append((size, t["median"] / fe["ops"]["total"], fe["ratio"][impl],
                                 f"{r['robot']} {SHORT[a]} ({impl})", a in ("rnea", "crba", "aba")))
    if not rows:
        return []
    bins = []
    for lo, hi in SIZE_BINS:
        sel = sorted(x[1] for x in rows if x[4] and lo * 1024 <= x[0] < hi * 1024)
        if sel:
            label = f"{lo}-{hi} KiB" if hi < 1 << 30 else f"over {lo} KiB"
            bins.append(f"| {label} | {len(sel)} | {sel[len(sel) // 2]:.3f} |")
    out = ["### Code size", ""]
    if bins:  # none where a run times other functions only (--functions)
        out += ["ns per operation of the dynamics functions (ID, M, FD; every implementation) "
                "by the size of their object's code: where straight-line code stops fitting "
                "the instruction caches, each operation costs more.", "",
                "| object code | functions | median ns per operation |", "|---|---:|---:|",
                *bins]
    head = [x for x in rows if f"({HEADLINE})" in x[3]]
    losing = sorted((x for x in head if x[2] < 1.0), key=lambda x: x[0])
    winning = sorted((x for x in head if x[2] >= 1.0), key=lambda x: x[0])
    if bins:
        out.append("")
    if winning:
        w = winning[-1]
        out.append(f"Largest function still faster than Pinocchio: {w[3]}, "
                   f"{w[0] / 1024:.0f} KiB ({w[2]:.1f}x).")
    if losing:
        lo_ = losing[0]
        out.append(f"Smallest function slower than Pinocchio: {lo_[3]}, "
                   f"{lo_[0] / 1024:.0f} KiB ({lo_[2]:.2f}x).")
    else:
        out.append("No function is slower than Pinocchio.")
    skipped = [f"{r['robot']} {SHORT[a]} ({fe['skipped'][HEADLINE]})"
               for r in summary["robots"] for a, fe in r["functions"].items()
               if HEADLINE in fe.get("skipped", {})]
    if skipped:
        out.append("Not built (too large to compile in the benchmark's time): "
                   + "; ".join(skipped) + ".")
    return out


def plot(summary: dict[str, Any], path: Path) -> None:
    """Time of 1e5 calls against the number of DoF, one line per implementation and
    algorithm, for the synthetic chains and trees (the real robots as points)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    robots = summary["robots"]
    families = [("chain", "chains"), ("tree", "trees")]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    colors = {alg: f"C{k}" for k, alg in enumerate(ALGORITHMS)}
    for ax, (prefix, title) in zip(axes, families, strict=True):
        family = sorted((r for r in robots if r["robot"].startswith(prefix + "-")),
                        key=lambda r: r["nv"])
        real = [r for r in robots if not r["robot"].startswith(("chain-", "tree-"))]
        for alg in ALGORITHMS:
            for who, style in (("ours", "-"), ("pinocchio", "--")):
                xs, ys = [], []
                for r in family:
                    fe = r["functions"].get(alg)
                    t = _time(fe, who)
                    if t is not None:
                        xs.append(r["nv"])
                        ys.append(t)
                if xs:
                    name = "kindsl C++" if who == "ours" else "Pinocchio"
                    ax.plot(xs, ys, style, marker="o", color=colors[alg],
                            label=f"{name} {SHORT[alg]}")
                pts = [(r["nv"], _time(r["functions"].get(alg), who)) for r in real]
                pts = [(x, y) for x, y in pts if y is not None]
                if pts:
                    ax.scatter([p[0] for p in pts], [p[1] for p in pts], color=colors[alg],
                               marker="x" if who == "ours" else "+", s=25)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("degrees of freedom (nv)")
        ax.set_title(f"synthetic {title} (lines); real robots (x ours, + Pinocchio)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("time of 1e5 calls (s)")
    if axes[1].get_legend_handles_labels()[0]:
        axes[1].legend(fontsize=7, ncol=2)
    m = summary["machine"]
    fig.suptitle(f"kindsl vs Pinocchio {m['pinocchio']}: {m['cpu']}, {m['compiler']}, "
                 f"{m['flags']}", fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _time(fe: dict[str, Any] | None, who: str) -> float | None:
    """Seconds for 1e5 calls, or None where there is no (checked) timing."""
    if fe is None:
        return None
    s = fe["ours"].get(HEADLINE) if who == "ours" else fe["pinocchio"].get("generic_run")
    return None if s is None else s["median"] * 1e5 * 1e-9


def results_markdown(summary: dict[str, Any], command: str, plot_path: str = "") -> str:
    """benchmarks/RESULTS.md: the README's benchmark section."""
    figure = [f"![time of 1e5 calls against DoF]({plot_path})", ""] if plot_path else []
    return "\n".join([
        "## Benchmark against Pinocchio", "",
        f"Reproduce with `{command}` (see benchmarks/README.md for the method).", "",
        *figure, markdown(summary)])


__all__ = ["TITLES", "markdown", "plot", "results_markdown", "write_json"]

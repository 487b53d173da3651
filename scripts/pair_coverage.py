"""How much of each dynamics function the mirrored-limb pairs cover (kindsl.ir.pairs).

    .venv/bin/python scripts/pair_coverage.py hyq talos tree-25

For each robot (a `kindsl bench` spec): its link pairs, then per function the
share of arithmetic and sin/cos/sqrt nodes that are in a pair, per algorithm step.
"""

from __future__ import annotations

import sys

from kindsl.bench.robots import resolve
from kindsl.codegen.functions import build_functions
from kindsl.ir.pairs import pair_nodes
from kindsl.model.mirror import link_pairs

FUNCTIONS = ("inverse_dynamics", "joint_space_inertia", "forward_dynamics")


def main(specs: list[str]) -> None:
    for spec in specs:
        robot = resolve(spec).robot
        links = link_pairs(robot)
        print(f"{spec}: {len(links)} link pairs")
        for fn in build_functions(robot, []):
            if fn.name not in FUNCTIONS:
                continue
            g = fn.graph
            work = [i for i in g.reachable(fn.roots()) if g.op[i] not in ("const", "in")]
            paired = set()
            for u, p in pair_nodes(fn, links).items():
                paired |= {u, p.partner}
            steps: dict[str, list[int]] = {}
            for i in work:
                count = steps.setdefault(g.tag[i][1] or "(untagged)", [0, 0])
                count[0] += 1
                count[1] += i in paired
            share = len(paired) / max(1, len(work))
            detail = ", ".join(f"{s} {b}/{a}" for s, (a, b) in steps.items())
            print(f"  {fn.name}: {len(work)} nodes, {share:.0%} paired ({detail})")


if __name__ == "__main__":
    main(sys.argv[1:] or ["hyq", "talos"])

"""Mirrored limbs of a robot: sibling subtrees of the same shape, link by link.

Their code is, node for node, alike (kindsl.ir.pairs pairs it for SSE2), and the
frame choice turns their leaves alike (kindsl.codegen) so that it stays so.
"""

from __future__ import annotations

from kindsl.model.robot import Robot


def link_pairs(robot: Robot) -> dict[str, str]:
    """Link -> its mirror: sibling subtrees of the same shape (joint kinds, branching),
    paired in order and matched link by link, their own children included; then
    sibling branches of other shapes, from their first links for as long as their
    joints are of one kind."""
    joint_of = {j.child: j for j in robot.joints}
    shapes: dict[str, str] = {}
    for link in reversed(robot.topological_order()):  # children first: a loop, no recursion
        kids = sorted(shapes[c] for c in robot.children(link))
        kind = joint_of[link].kind if link in joint_of else ""
        shapes[link] = f"{kind}({','.join(kids)})"
    shape = shapes.__getitem__
    out: dict[str, str] = {}

    def match(a: str, b: str) -> None:
        """a -> b, then their children in step, depth first (a stack: chains are deep)."""
        stack = [(a, b)]
        while stack:
            a, b = stack.pop()
            out[a] = b
            ka = sorted(robot.children(a), key=shape)
            kb = sorted(robot.children(b), key=shape)
            stack.extend(reversed(list(zip(ka, kb, strict=True))))

    for link in robot.topological_order():
        if link in out or link in out.values():
            continue
        groups: dict[str, list[str]] = {}
        for c in robot.children(link):
            groups.setdefault(shapes[c], []).append(c)
        for kids in groups.values():
            for a, b in zip(kids[0::2], kids[1::2], strict=False):
                match(a, b)
    # branches of different shapes may still start alike: walk two of them in step
    # while their joints are of one kind (a random tree's branches)
    taken = set(out) | set(out.values())
    for link in robot.topological_order():
        free = [c for c in robot.children(link) if c not in taken]
        while len(free) >= 2:
            a = free.pop(0)
            mate = next((c for c in free if joint_of[c].kind == joint_of[a].kind), None)
            if mate is None:
                continue
            free.remove(mate)
            b = mate
            while a not in taken and b not in taken and joint_of[a].kind == joint_of[b].kind:
                out[a] = b
                taken |= {a, b}
                ka = [c for c in robot.children(a) if c not in taken]
                kb = [c for c in robot.children(b) if c not in taken]
                if not ka or not kb:
                    break
                a, b = ka[0], kb[0]
    return out

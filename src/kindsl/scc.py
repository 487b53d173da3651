"""Strongly connected components of a directed graph (Tarjan's algorithm, without
recursion: the scheduler's unit graphs have thousands of nodes)."""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Iterator, Mapping
from typing import TypeVar

T = TypeVar("T", bound=Hashable)


def strongly_connected(nodes: Iterable[T], succ: Mapping[T, Iterable[T]]) -> list[list[T]]:
    """Every node's component, each once, in the order the algorithm closes them (a
    component after those it reaches), nodes and successors visited in the order given;
    a node missing from succ has no successors."""
    index: dict[T, int] = {}
    low: dict[T, int] = {}
    on_stack: set[T] = set()
    stack: list[T] = []
    out: list[list[T]] = []

    def enter(node: T) -> Iterator[T]:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        return iter(succ.get(node, ()))

    for root in nodes:
        if root in index:
            continue
        work = [(root, enter(root))]
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in index:
                    work.append((nxt, enter(nxt)))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp: list[T] = []
                while not comp or comp[-1] != node:
                    comp.append(stack.pop())
                    on_stack.discard(comp[-1])
                out.append(comp)
    return out

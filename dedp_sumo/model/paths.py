"""Shortest paths: the one Dijkstra of the package.

Nodes are integers ``0..n-1``; ``adj[u]`` lists ``(v, cost)`` pairs with costs >= 0
(``inf``: no arc).  Callers with string ids or dict graphs map them to indices once;
a search towards a destination is this search over the reversed graph.

Ties: the heap pops (distance, index) pairs and only a strictly shorter path replaces
a predecessor, so of equal-cost paths the one through the lowest-index node of those
equally far wins, whatever the order of ``adj``'s lists.  Node order needs no counter
in the heap, and the SUMO import, the route export and the signal trees already used it.
"""
from __future__ import annotations

import heapq
from array import array
from typing import Collection, Sequence

INF = float("inf")


def shortest_paths(adj: Sequence[Sequence[tuple[int, float]]], source: int,
                   targets: Collection[int] | None = None) -> tuple[list[float], array, bytearray]:
    """Dijkstra from ``source``: each node's distance (``inf``: not reached), its
    predecessor (``array('i')``, -1 for none and for the source) and its settled flag.

    With ``targets`` the search stops once every one of them is settled (at once for
    none); only settled nodes' distances and predecessors are final then."""
    n = len(adj)
    dist = [INF] * n
    pred = array("i", [-1]) * n
    done = bytearray(n)
    want = set(targets) if targets is not None else ()
    left = len(want) if targets is not None else -1  # -1: never reaches 0
    if not left:
        return dist, pred, done
    dist[source] = 0.0
    heap = [(0.0, source)]
    pop, push = heapq.heappop, heapq.heappush
    while heap:
        d, u = pop(heap)
        if done[u]:
            continue
        done[u] = 1
        if u in want:
            left -= 1
            if not left:
                break
        for v, c in adj[u]:
            nd = d + c
            if nd < dist[v]:
                dist[v] = nd
                pred[v] = u
                push(heap, (nd, v))
    return dist, pred, done


def path_to(pred: Sequence[int], source: int, target: int) -> list[int]:
    """The nodes from ``source`` to a settled ``target`` (both included) along ``pred``."""
    p = [target]
    while p[-1] != source:
        p.append(pred[p[-1]])
    p.reverse()
    return p


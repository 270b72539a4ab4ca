"""The package's one shortest-path routine (model/paths.py) and its tie rule."""
from __future__ import annotations

import math
import random
from pathlib import Path

import pytest

from dedp_sumo.model.paths import path_to, shortest_paths

INF = math.inf
EQUIL = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "matsim" / "equil" / "network.xml"

# 0 -> 2 twice (9 and 3), a zero-cost arc 4 -> 2, and 5 -> 6 cut off from 0
HAND = [
    [(1, 1.0), (2, 9.0), (2, 3.0)],  # 0
    [(3, 2.0)],                      # 1
    [(3, 4.0)],                      # 2
    [(4, 1.0)],                      # 3
    [(2, 0.0)],                      # 4
    [(6, 1.0)],                      # 5
    [],                              # 6
]


def test_distances_and_predecessors_of_a_hand_built_graph():
    dist, pred, done = shortest_paths(HAND, 0)
    assert dist == [0.0, 1.0, 3.0, 3.0, 4.0, INF, INF]
    assert list(pred) == [-1, 0, 0, 1, 3, -1, -1]  # 2: the cheaper of the parallel arcs
    assert list(done) == [1, 1, 1, 1, 1, 0, 0]
    assert path_to(pred, 0, 4) == [0, 1, 3, 4]
    assert path_to(pred, 0, 0) == [0]


def test_unreachable_nodes_and_inf_costs():
    dist, pred, done = shortest_paths([[(1, INF)], [(0, 1.0)], [(0, 1.0)]], 0)
    assert dist == [0.0, INF, INF] and list(pred) == [-1, -1, -1] and list(done) == [1, 0, 0]
    # a target that cannot be reached: the whole component is searched, the target unsettled
    dist, pred, done = shortest_paths(HAND, 0, {6})
    assert not done[6] and dist[6] == INF and sum(done) == 5


@pytest.mark.parametrize("flip", [False, True])
def test_equal_cost_tie_goes_through_the_lower_index(flip):
    """0 -> 1 -> 3 and 0 -> 2 -> 3 cost the same, and 1 and 2 are equally far: 3's
    predecessor is 1, whichever order the arcs are listed in (a first-in-first-out
    heap would take 2 when 0 lists it first)."""
    arcs = [[(2, 1.0), (1, 1.0)], [(3, 1.0)], [(3, 1.0)], []]
    if flip:
        arcs = [a[::-1] for a in arcs]
    dist, pred, _ = shortest_paths(arcs, 0)
    assert dist[3] == 2.0 and pred[3] == 1
    # with 2 nearer than 1, the path through 2 settles first and keeps 3 on a tie
    dist, pred, _ = shortest_paths([[(2, 0.5), (1, 1.5)], [(3, 0.5)], [(3, 1.5)], []], 0)
    assert dist[3] == 2.0 and pred[3] == 2


def test_early_stop_once_every_target_is_settled():
    chain = [[(i + 1, 1.0)] for i in range(9)] + [[]]
    dist, pred, done = shortest_paths(chain, 0, {3, 2})
    assert list(done) == [1] * 4 + [0] * 6 and dist[3] == 3.0 and path_to(pred, 0, 3) == [0, 1, 2, 3]
    _, _, done = shortest_paths(chain, 4, {4})
    assert list(done) == [0] * 4 + [1] + [0] * 5
    _, _, done = shortest_paths(chain, 0, ())
    assert not any(done)  # no targets: nothing to search for
    assert sum(shortest_paths(chain, 0)[2]) == 10  # no target set: the whole graph


def test_random_graphs_against_bellman_ford_and_the_tie_rule():
    """Integer costs (exact sums, many ties): distances are Bellman-Ford's; with costs
    > 0 nodes settle in (distance, index) order, so every predecessor is the tight one
    of least (distance, index), and an early stop settles exactly the nodes up to it."""
    rng = random.Random(3)
    for k in range(300):
        n = rng.randint(1, 12)
        low = k % 2  # every other graph has zero-cost arcs: distances only
        adj = [[(rng.randrange(n), float(rng.randint(low, 3))) for _ in range(rng.randint(0, 4))] for _ in range(n)]
        src = rng.randrange(n)
        ref = [INF] * n
        ref[src] = 0.0
        for _ in range(n):
            for u in range(n):
                for v, c in adj[u]:
                    ref[v] = min(ref[v], ref[u] + c)
        dist, pred, done = shortest_paths(adj, src)
        assert dist == ref and list(done) == [int(d < INF) for d in ref]
        if not low:
            continue
        for v in range(n):
            tight = [(dist[u], u) for u in range(n) for w, c in adj[u] if w == v != src and dist[u] + c == dist[v] < INF]
            assert pred[v] == (min(tight)[1] if tight else -1)
        t = rng.randrange(n)
        _, p2, d2 = shortest_paths(adj, src, {t})
        if done[t]:
            assert list(d2) == [int((dist[v], v) <= (dist[t], t)) for v in range(n)]
            assert path_to(p2, src, t) == path_to(pred, src, t)


@pytest.mark.skipif(not EQUIL.is_file(), reason=f"reference data not found at {EQUIL}")
def test_matsim_legs_without_routes_take_the_first_of_equal_routes():
    """equil's nine routes from link 1 to link 20 all take the same time: the first
    link in the file wins (2, then 11), as before the routines were merged."""
    from dedp_sumo.importers.matsim import read_network

    net = read_network(EQUIL)
    assert net.shortest_path("1", "20") == ["2", "11", "20"]
    assert net.shortest_path("20", "1") == ["21", "22", "23", "1"]
    assert net.shortest_path("1", "1") == []

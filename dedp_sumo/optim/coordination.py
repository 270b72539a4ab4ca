"""Progression offsets: the green waves a traffic engineer would try first.

A fixed-time plan's offsets decide whether a platoon released by one signal meets
green or red at the next.  The model sees a fraction of what coordination is worth
(a third at 1-2 s steps, less at coarser ones: it does not price the stops a wave
saves; benchmarks/README.md, offsets.json), and its gradient in the offsets leads
elsewhere: in SUMO a progression pattern gains far more over equal offsets than the
model predicts, and more than the offsets' gradient from equal offsets finds.  So the cycle search
(``EPOptimizer.search_cycles``) values these patterns at every cycle, and a pattern it
keeps is not followed down the gradient.

Signals are linked where a road link leaves one and is controlled by another; the
link's free-flow time is the travel time between them.  From a peripheral signal of
each connected group (the root, which keeps its own offset), ``d`` is the shortest
such travel time (either direction), and the candidates move every other signal of
the group to the root's offset plus

* ``forward``: ``d``, a wave away from the root;
* ``backward``: ``-d``, a wave towards it;
* ``two_way``: half a cycle for every link on the way whose travel time rounds to an
  odd number of half cycles: the textbook bidirectional progression.  With the cycle
  twice the block travel time, neighbours alternate by half a cycle and both
  directions ride a wave.

Only fixed-time (``static``) programs are moved; adaptive ones run as they are.
"""
from __future__ import annotations

import math
from collections import defaultdict
from dataclasses import dataclass

import numpy as np

from dedp_sumo.model.core import Model
from dedp_sumo.model.paths import shortest_paths

PATTERNS = ("forward", "backward", "two_way")


def signal_travel_times(model: Model) -> dict[tuple[int, int], float]:
    """Free-flow seconds from signal a to signal b over one road link, for every link
    that a's movements feed and b's movements leave (the fastest where several do)."""
    into: dict[int, set[int]] = defaultdict(set)  # link -> signals that feed it
    out_of: dict[int, set[int]] = defaultdict(set)  # link -> signals that control its exits
    for e in model.events:
        if e.signal >= 0:
            into[e.dst].add(e.signal)
            out_of[e.src].add(e.signal)
    times: dict[tuple[int, int], float] = {}
    for link, upstream in into.items():
        loc = model.locations[link]
        if loc.kind != "link" or loc.freespeed_mps <= 0:
            continue
        tau = loc.length_m / loc.freespeed_mps
        for a in upstream:
            for b in out_of.get(link, ()):
                if a != b:
                    times[(a, b)] = min(tau, times.get((a, b), math.inf))
    return times


@dataclass(frozen=True)
class Progression:
    """The signal graph's shortest-path trees, one per connected group of fixed-time
    signals; built once per model, the patterns then follow for any cycles."""

    own: np.ndarray  # every signal's own offset (s)
    #: per group, (signal, predecessor, seconds from it, seconds from the root), the
    #: root first and every signal after its predecessor
    trees: tuple[tuple[tuple[int, int, float, float], ...], ...]

    @classmethod
    def of(cls, model: Model) -> "Progression":
        movable = [s.kind == "static" and bool(s.green_phases) for s in model.signals]
        adj: dict[int, dict[int, float]] = defaultdict(dict)
        for (a, b), tau in signal_travel_times(model).items():
            if movable[a] and movable[b]:
                w = min(tau, adj[a].get(b, math.inf))
                adj[a][b] = adj[b][a] = w
        n = len(model.signals)
        arcs = [list(adj[u].items()) for u in range(n)]
        trees, seen = [], set()
        for start in range(n):
            if start in seen or not adj[start]:
                continue
            # a peripheral signal by two sweeps (the farthest from the farthest; the
            # lower index of the two ends): an end of a corridor, a corner of a grid
            d0 = shortest_paths(arcs, start)[0]
            group = [v for v in range(n) if d0[v] < math.inf]
            seen.update(group)
            u = max(group, key=d0.__getitem__)
            du = shortest_paths(arcs, u)[0]
            root = min(u, max(group, key=du.__getitem__))
            dist, pred, _ = shortest_paths(arcs, root)
            parent = {v: (pred[v] if v != root else root) for v in group}
            order = sorted(group, key=lambda v: (dist[v], v))
            trees.append(tuple((v, parent[v], adj[parent[v]].get(v, 0.0), dist[v]) for v in order))
        return cls(np.array([s.offset_s for s in model.signals], dtype=float), tuple(trees))

    def offsets(self, cycles_s: np.ndarray) -> dict[str, np.ndarray]:
        """Per pattern, the offset in seconds of every signal (``cycles_s``: each
        signal's cycle under the plan valued).  Signals that are not fixed-time, or
        that no coordinated neighbour reaches, keep their programs' own offsets."""
        cyc = np.maximum(np.asarray(cycles_s, dtype=float), 1e-9)
        out = {k: self.own.copy() for k in PATTERNS}
        for tree in self.trees:
            base = self.own[tree[0][0]]  # the root keeps its offset
            odd: dict[int, int] = {}
            for v, up, tau, d in tree:
                out["forward"][v] = (base + d) % cyc[v]
                out["backward"][v] = (base - d) % cyc[v]
                # half cycles counted link by link along the path: rounding the sum
                # instead drifts by a half cycle every few links where the travel time
                # is not exactly half the cycle (the grid: 12.9 s links, 28.7 s cycles)
                odd[v] = 0 if v == up else (odd[up] + int(round(tau / (cyc[v] / 2.0)))) % 2
                out["two_way"][v] = (base + odd[v] * cyc[v] / 2.0) % cyc[v]
        return out


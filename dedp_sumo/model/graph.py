"""Controllable diverges (route choice) from the network and the demand, in near-linear time.

This computes, per location, the set of facilities its demand is bound for
(backward closure over used transitions) and, per event target, the facilities it
reaches (forward BFS per target); both are reachability sets.  Here both are computed
once per strongly connected component (iterative Tarjan) and propagated over the
condensation DAG, with facility sets held as Python int bitmasks (union = |, subset =
a & ~b == 0).
"""
from __future__ import annotations

from collections import defaultdict
from dataclasses import replace

from dedp_sumo.model.core import Diverge


def _scc(nodes, succ):
    """Tarjan, iterative.  Returns (comp id per node, components in reverse topological
    order: every component comes after all components it can reach)."""
    index, low, comp = {}, {}, {}
    onstack, stack, comps = set(), [], []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(succ.get(root, ())))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        onstack.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    onstack.add(w)
                    work.append((w, iter(succ.get(w, ()))))
                    advanced = True
                    break
                if w in onstack and index[w] < low[v]:
                    low[v] = index[w]
            if advanced:
                continue
            work.pop()
            if work and low[v] < low[work[-1][0]]:
                low[work[-1][0]] = low[v]
            if low[v] == index[v]:
                c = len(comps)
                members = []
                while True:
                    w = stack.pop()
                    onstack.discard(w)
                    comp[w] = c
                    members.append(w)
                    if w == v:
                        break
                comps.append(members)
    return comp, comps


def _closure(nodes, succ, own):
    """mask[v] = own[v] | mask of everything reachable from v (per SCC)."""
    comp, comps = _scc(nodes, succ)
    cmask = [0] * len(comps)
    for c, members in enumerate(comps):  # successors' components come first
        m = 0
        for v in members:
            m |= own.get(v, 0)
            for w in succ.get(v, ()):
                cw = comp[w]
                if cw != c:
                    m |= cmask[cw]
        cmask[c] = m
    return {v: cmask[comp[v]] for v in nodes}, comp


def diverges(locations, events, transitions, one_destination=None):
    """Controllable route choice: among the outgoing events of a location, those whose
    target still reaches every facility that the location's demand is heading to.

    ``one_destination(location) -> bool``, when given, admits only the locations whose
    through traffic is bound for a single facility.  The model's populations carry no
    destination, and arrivals leave a link by the demand's fixed fractions, so a split
    of traffic bound for several facilities lets the model deliver travellers to
    facilities they are not going to.  On a city most diverges carry traffic for many
    facilities, and a policy with such splits can look far better than the plans in
    the model while its routes jam SUMO's network."""
    is_link = [l.kind == "link" for l in locations]
    bit = {}
    for i, l in enumerate(locations):
        if not is_link[i]:
            bit[i] = 1 << len(bit)
    links = [i for i in range(len(locations)) if is_link[i]]

    # forward: facilities reachable from each link over all events (links expanded)
    fsucc: dict[int, set[int]] = defaultdict(set)
    fown: dict[int, int] = defaultdict(int)
    for e in events:
        if is_link[e.src]:
            if is_link[e.dst]:
                fsucc[e.src].add(e.dst)
            else:
                fown[e.src] |= bit[e.dst]
    reach_mask, reach_comp = _closure(links, fsucc, fown)

    # backward: facilities the demand on each location is bound for (used transitions)
    usucc: dict[int, set[int]] = defaultdict(set)
    uown: dict[int, int] = defaultdict(int)
    fac_next: dict[int, set[int]] = defaultdict(set)
    for (u, v) in transitions:
        if is_link[v]:
            if is_link[u]:
                usucc[u].add(v)
            else:
                fac_next[u].add(v)
        else:
            uown[u] |= bit[v]
    link_bound, _ = _closure(links, usucc, uown)
    bound = dict(link_bound)
    for p in bit:
        m = uown.get(p, 0)
        for y in fac_next.get(p, ()):
            m |= link_bound[y] & ~bit[p]
        bound[p] = m

    by_src: dict[int, list[int]] = defaultdict(list)
    for i, e in enumerate(events):
        if e.kind in ("move", "depart"):
            by_src[e.src].append(i)
    diverges = []
    out = list(events)
    ok_cache: dict[tuple[int, int], bool] = {}
    for src in sorted(by_src):
        targets = bound.get(src, 0)
        if not targets or (one_destination is not None and not one_destination(src)):
            continue
        cand = []
        for i in by_src[src]:
            d = events[i].dst
            key = (targets, reach_comp[d])
            ok = ok_cache.get(key)
            if ok is None:
                ok = ok_cache[key] = (targets & ~reach_mask[d]) == 0
            if ok:
                cand.append(i)
        if len(cand) >= 2 and sum(events[i].split for i in cand) > 0:
            d = len(diverges)
            diverges.append(Diverge(location=src, events=tuple(cand)))
            for i in cand:
                out[i] = replace(out[i], diverge=d)
    return diverges, out

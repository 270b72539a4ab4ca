#!/usr/bin/env python3
"""Generate a Berlin-size scenario on a real (OSM-derived) road network.

The paper's Berlin scenario has about 1,530 location groups and 9,178 individuals
with home-work-home plans, simulated in one-minute steps over a day (1,440 steps,
1,441 time points).  We have no copy of it, so this script builds a scenario of the
same size from public data shipped with SUMO:

* **network**: ``$SUMO_HOME/tools/game/DRT/osm.net.xml``, an OSM import of south-east
  Berlin (about 2.6 x 3.3 km, 740 passenger-car edges, 37.7 km of road), the
  largest city net SUMO ships.  Its edges are short (median 35 m) but 740 are too
  few, so every car edge is cut along its own polyline into ``ceil(length /
  max_link_m)`` pieces of equal length (``--max-link-m``, default 40 m), which is
  what MATSim networks converted from OSM look like.  Each piece becomes one MATSim
  link (length, freespeed from the edge, permlanes = lanes that allow passenger
  cars, capacity 1,800 veh/h per lane, modes car); nodes are the SUMO junctions
  plus the cut points.  MATSim allows every turn at a node, so SUMO's turn
  restrictions are not kept; only the largest strongly connected component is
  written, so that every trip has a route.
* **demand**: ``--agents`` (9,178) persons with a MATSim population v6 plan
  ``home -> work -> home`` by car.  Work places are ``--works`` links drawn among
  primary/secondary/tertiary/unclassified roads, homes are ``--homes`` links drawn
  among residential/living-street/unclassified/tertiary roads (disjoint from the
  work links).  Residents per home follow a Gamma(2) weight (capped at
  ``HOME_CAP`` = 63 so a home facility fits a 64-state support); every person picks
  a work place with a gravity model ``P(j | home) ~ A_j exp(-d_hj / d0)``
  (``A_j`` ~ Gamma(2), ``d`` the free-flow-path length, ``d0`` = ``--decay-m``),
  among work places with fewer than ``WORK_CAP`` = 127 workers.  Home ends are
  uniform over 06:00-09:00 (whole seconds); work ends 8 h after the free-flow
  arrival.  Routes are the free-flow shortest paths, written as MATSim link routes.
* ``--fraction f < 1`` makes a geographic sub-scenario for scaling studies: the
  ``f`` share of links nearest the network centre (then its largest strongly
  connected component), with ``f`` times the homes, work places and agents, so the
  users per facility (and hence the support sizes) stay the same.

Everything is drawn from ``numpy.random.default_rng(--seed)``; the output is byte
for byte reproducible (the gzip files carry no time stamp).  Scoring is MATSim's
default (no config.xml is written): home typical 12 h, work typical 8 h, open
07:00-18:00, latest start 09:00.

Usage::

    python tools/make_berlin_size.py --out networks/berlin_size [--fraction 1] [--seed 1] [--import]

writes ``network.xml.gz`` and ``plans.xml.gz`` (and with ``--import`` the model
``berlin_size.json.gz`` by ``dedp-sumo import-network``), and prints a JSON summary
(links, facilities, agents, users per facility, support buckets).
"""
from __future__ import annotations

import argparse
import gzip
import io
import json
import math
import os
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from dedp_sumo.atomic import atomic_write  # noqa: E402
from dedp_sumo.model.paths import shortest_paths  # noqa: E402

AGENTS = 9178
HOMES = 300
WORKS = 150
HOME_CAP = 63  # residents per home facility: K <= 63 -> 64 states
WORK_CAP = 127  # workers per work facility: K <= 127 -> 128 states
LANE_CAPACITY_VPH = 1800.0
WORK_HOURS = 8.0
HOME_TYPES = ("residential", "living_street", "unclassified", "tertiary")
WORK_TYPES = ("primary", "secondary", "tertiary", "unclassified")


def default_net() -> Path:
    try:
        import sumo

        home = Path(sumo.SUMO_HOME)
    except ImportError:  # pragma: no cover - eclipse-sumo is a dependency
        home = Path(os.environ["SUMO_HOME"])
    return home / "tools" / "game" / "DRT" / "osm.net.xml"


@dataclass
class Link:
    id: str
    frm: str
    to: str
    length: float
    speed: float
    lanes: int
    kind: str  # OSM highway type, e.g. "residential"
    mid: tuple[float, float]

    @property
    def tff(self) -> float:
        return self.length / self.speed


# --------------------------------------------------------------------------- network


def _cut(shape: list[tuple[float, float]], pieces: int) -> list[tuple[float, float]]:
    """The ``pieces - 1`` points that cut a polyline into pieces of equal length."""
    seg = [math.dist(a, b) for a, b in zip(shape, shape[1:])]
    total = sum(seg)
    out = []
    for k in range(1, pieces):
        target = total * k / pieces
        acc = 0.0
        for (a, b), s in zip(zip(shape, shape[1:]), seg):
            if acc + s >= target and s > 0:
                u = (target - acc) / s
                out.append((a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])))
                break
            acc += s
        else:
            out.append(shape[-1])
    return out


def read_sumo_net(path: Path, max_link_m: float):
    """Car links (edges cut into pieces) and node coordinates of a SUMO net."""
    import sumolib

    net = sumolib.net.readNet(str(path), withInternal=False)
    nodes: dict[str, tuple[float, float]] = {}
    links: list[Link] = []
    for e in sorted(net.getEdges(), key=lambda e: e.getID()):
        if e.getFunction() != "" or not e.allows("passenger"):
            continue
        lanes = sum(1 for l in e.getLanes() if l.allows("passenger"))
        fr, to = e.getFromNode(), e.getToNode()
        nodes.setdefault(fr.getID(), tuple(fr.getCoord()[:2]))
        nodes.setdefault(to.getID(), tuple(to.getCoord()[:2]))
        shape = [tuple(p[:2]) for p in e.getRawShape()] if hasattr(e, "getRawShape") else [tuple(p[:2]) for p in e.getShape()]
        if len(shape) < 2:
            shape = [nodes[fr.getID()], nodes[to.getID()]]
        length = e.getLength()  # lane length, what SUMO drives
        pieces = max(1, math.ceil(length / max_link_m - 1e-9))
        cuts = _cut(shape, pieces)
        ends = [fr.getID()] + [f"{e.getID()}~{k}" for k in range(1, pieces)] + [to.getID()]
        for k, p in enumerate(cuts, start=1):
            nodes[f"{e.getID()}~{k}"] = p
        kind = (e.getType() or "").split("|")[0].removeprefix("highway.")
        for k in range(pieces):
            a, b = nodes[ends[k]], nodes[ends[k + 1]]
            lid = e.getID() if pieces == 1 else f"{e.getID()}~{k}"
            links.append(Link(lid, ends[k], ends[k + 1], length / pieces, e.getSpeed(), max(1, lanes), kind,
                              ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)))
    return nodes, links


def largest_scc(links: list[Link]) -> set[str]:
    """Node ids of the largest strongly connected component (iterative Kosaraju)."""
    out: dict[str, list[str]] = {}
    inn: dict[str, list[str]] = {}
    for l in links:
        out.setdefault(l.frm, []).append(l.to)
        inn.setdefault(l.to, []).append(l.frm)
        out.setdefault(l.to, [])
        inn.setdefault(l.frm, [])
    order, seen = [], set()
    for s in sorted(out):
        if s in seen:
            continue
        seen.add(s)
        stack = [(s, iter(out[s]))]
        while stack:
            v, it = stack[-1]
            w = next(it, None)
            if w is None:
                stack.pop()
                order.append(v)
            elif w not in seen:
                seen.add(w)
                stack.append((w, iter(out[w])))
    comp: dict[str, int] = {}
    c = -1
    for s in reversed(order):
        if s in comp:
            continue
        c += 1
        comp[s] = c
        todo = [s]
        while todo:
            v = todo.pop()
            for w in inn[v]:
                if w not in comp:
                    comp[w] = c
                    todo.append(w)
    sizes = Counter(comp.values())
    best = max(sizes, key=lambda c: (sizes[c], -c))
    return {v for v, c in comp.items() if c == best}


def subnetwork(links: list[Link], fraction: float) -> list[Link]:
    """The ``fraction`` of links nearest the centre, then its largest SCC."""
    if fraction < 1.0:
        mids = np.array([l.mid for l in links])
        centre = np.median(mids, axis=0)
        d = np.hypot(*(mids - centre).T)
        keep = np.argsort(d, kind="stable")[: max(2, round(fraction * len(links)))]
        links = [links[i] for i in sorted(keep)]
    scc = largest_scc(links)
    return [l for l in links if l.frm in scc and l.to in scc]


# --------------------------------------------------------------------------- routing


def link_graph(links: list[Link], out_links: dict[str, list[int]]):
    """The node graph by index for :func:`shortest_paths`, nodes in id order (as the
    string-keyed search this replaced broke ties), the fastest link per node pair."""
    ids = sorted({l.frm for l in links} | {l.to for l in links})
    pos = {n: i for i, n in enumerate(ids)}
    via: dict[tuple[int, int], int] = {}
    for n in ids:
        for li in out_links.get(n, ()):
            key = (pos[n], pos[links[li].to])
            if key not in via or links[li].tff < links[via[key]].tff:
                via[key] = li
    adj: list[list[tuple[int, float]]] = [[] for _ in ids]
    for (u, v), li in via.items():
        adj[u].append((v, links[li].tff))
    return pos, adj, via


def shortest_tree(links: list[Link], graph, source_node: str):
    """Free-flow shortest paths from a node: (node index by id, time per node index,
    incoming link per node index)."""
    pos, adj, via = graph
    s = pos[source_node]
    dist, pred, _ = shortest_paths(adj, s)
    return pos, dist, {v: via[(u, v)] for v, u in enumerate(pred) if u >= 0}


def route(links: list[Link], tree, start: int, end: int) -> tuple[list[int], float, float]:
    """Links after ``start`` up to and including ``end``: (route, free-flow s, metres)."""
    pos, dist, prev = tree
    target = pos[links[end].frm]
    path = []
    v = target
    while v != pos[links[start].to]:
        li = prev[v]
        path.append(li)
        v = pos[links[li].frm]
    path.reverse()
    metres = 0.0  # summed from the source, as the tree did, so the files stay byte for byte
    for li in path:
        metres += links[li].length
    path.append(end)
    return path, dist[target] + links[end].tff, metres + links[end].length


# --------------------------------------------------------------------------- demand


def _pick(rng, links: list[Link], n: int, types: tuple[str, ...], exclude: set[int]) -> list[int]:
    pool = [i for i, l in enumerate(links) if l.kind in types and i not in exclude]
    if len(pool) < n:  # small sub-networks: fall back to any road
        pool += [i for i, l in enumerate(links) if l.kind not in types and i not in exclude]
    if len(pool) < n:
        raise SystemExit(f"only {len(pool)} links for {n} facilities; lower --homes/--works or raise --fraction")
    return sorted(int(i) for i in rng.choice(pool, size=n, replace=False))


def _capped_counts(rng, weights: np.ndarray, total: int, cap: int) -> np.ndarray:
    if total > cap * len(weights):
        raise SystemExit(f"{total} agents do not fit {len(weights)} homes of at most {cap}; raise --homes")
    counts = rng.multinomial(total, weights / weights.sum())
    while (over := counts > cap).any():
        excess = int((counts[over] - cap).sum())
        counts[over] = cap
        room = np.where(counts < cap)[0]
        w = weights[room] / weights[room].sum()
        add = rng.multinomial(excess, w)
        counts[room] += add
    return counts


def _hms(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600:02d}:{s % 3600 // 60:02d}:{s % 60:02d}"


def build(net_path: Path, fraction: float, seed: int, agents: int, homes: int, works: int, max_link_m: float, decay_m: float):
    rng = np.random.default_rng(seed)
    nodes, links = read_sumo_net(net_path, max_link_m)
    n_source_edges = len({l.id.split("~")[0] for l in links})
    links = subnetwork(links, fraction)
    used_nodes = sorted({l.frm for l in links} | {l.to for l in links})
    nodes = {n: nodes[n] for n in used_nodes}
    if fraction < 1.0:
        agents, homes, works = (max(1, round(x * fraction)) for x in (agents, homes, works))
    out_links: dict[str, list[int]] = {}
    for i, l in enumerate(links):
        out_links.setdefault(l.frm, []).append(i)

    work_ix = _pick(rng, links, works, WORK_TYPES, set())
    home_ix = _pick(rng, links, homes, HOME_TYPES, set(work_ix))
    residents = _capped_counts(rng, rng.gamma(2.0, 1.0, size=homes), agents, HOME_CAP)
    attract = rng.gamma(2.0, 1.0, size=works)
    if agents > WORK_CAP * works:
        raise SystemExit(f"{agents} agents do not fit {works} work places of at most {WORK_CAP}; raise --works")
    graph = link_graph(links, out_links)
    trees = {i: shortest_tree(links, graph, links[i].to) for i in sorted(set(home_ix) | set(work_ix))}
    to_work = {(h, w): route(links, trees[h], h, w) for h in home_ix for w in work_ix}
    workers = np.zeros(works, dtype=np.int64)
    persons = []
    pid = 0
    for hi, h in enumerate(home_ix):
        d = np.array([to_work[(h, w)][2] for w in work_ix])
        base = attract * np.exp(-d / decay_m)
        for _ in range(int(residents[hi])):
            p = np.where(workers < WORK_CAP, base, 0.0)
            if p.sum() <= 0:
                p = (workers < WORK_CAP).astype(float)
            j = int(rng.choice(works, p=p / p.sum()))
            workers[j] += 1
            pid += 1
            persons.append((pid, h, work_ix[j]))
    order = rng.permutation(len(persons))  # ids do not reveal the home
    home_end = rng.integers(6 * 3600, 9 * 3600, size=len(persons))
    plans = []
    for k, oi in enumerate(order):
        _, h, w = persons[oi]
        r1, t1, _ = to_work[(h, w)]
        r2, _, _ = route(links, trees[w], w, h)
        t_home = int(home_end[k])
        plans.append((k + 1, h, w, r1, r2, t_home, t_home + t1 + WORK_HOURS * 3600))
    meta = {
        "source_network": str(net_path),
        "source_car_edges": n_source_edges,
        "fraction": fraction,
        "seed": seed,
        "max_link_m": max_link_m,
        "decay_m": decay_m,
        "links": len(links),
        "nodes": len(nodes),
        "road_km": round(sum(l.length for l in links) / 1000, 2),
        "agents": len(plans),
        "home_facilities": homes,
        "work_facilities": works,
        "residents_per_home": {"min": int(residents.min()), "mean": round(float(residents.mean()), 1), "max": int(residents.max())},
        "workers_per_work": {"min": int(workers.min()), "mean": round(float(workers.mean()), 1), "max": int(workers.max())},
        "mean_trip_km": round(float(np.mean([to_work[(h, w)][2] for _, h, w in persons])) / 1000, 3),
    }
    return nodes, links, plans, meta


# --------------------------------------------------------------------------- writing


def network_xml(nodes, links, name: str) -> str:
    b = io.StringIO()
    b.write('<?xml version="1.0" encoding="utf-8"?>\n')
    b.write('<!DOCTYPE network SYSTEM "http://www.matsim.org/files/dtd/network_v1.dtd">\n')
    b.write("<!-- Berlin-size scenario: SUMO's OSM net of south-east Berlin (tools/game/DRT/osm.net.xml), "
            "edges cut into pieces; written by tools/make_berlin_size.py -->\n")
    b.write(f'<network name="{name}">\n   <nodes>\n')
    for nid, (x, y) in nodes.items():
        b.write(f'      <node id="{_esc(nid)}" x="{x:.2f}" y="{y:.2f}"/>\n')
    b.write('   </nodes>\n   <links capperiod="01:00:00" effectivecellsize="7.5" effectivelanewidth="3.75">\n')
    for l in links:
        b.write(
            f'      <link id="{_esc(l.id)}" from="{_esc(l.frm)}" to="{_esc(l.to)}" length="{l.length:.3f}" '
            f'freespeed="{l.speed:.2f}" capacity="{LANE_CAPACITY_VPH * l.lanes:.1f}" permlanes="{l.lanes:.1f}" oneway="1" modes="car"/>\n'
        )
    b.write("   </links>\n</network>\n")
    return b.getvalue()


def plans_xml(links, plans) -> str:
    b = io.StringIO()
    b.write('<?xml version="1.0" encoding="utf-8"?>\n')
    b.write('<!DOCTYPE population SYSTEM "http://www.matsim.org/files/dtd/population_v6.dtd">\n')
    b.write("<!-- Berlin-size home-work-home commuters, written by tools/make_berlin_size.py -->\n<population>\n")
    for pid, h, w, r1, r2, t_home, t_work in plans:
        lh, lw = links[h], links[w]
        b.write(f'<person id="{pid}">\n   <plan selected="yes">\n')
        b.write(f'      <activity type="home" link="{_esc(lh.id)}" x="{lh.mid[0]:.1f}" y="{lh.mid[1]:.1f}" end_time="{_hms(t_home)}"/>\n')
        b.write(f'      <leg mode="car">\n         <route type="links" start_link="{_esc(lh.id)}" end_link="{_esc(lw.id)}">'
                f'{" ".join(_esc(links[i].id) for i in [h, *r1])}</route>\n      </leg>\n')
        b.write(f'      <activity type="work" link="{_esc(lw.id)}" x="{lw.mid[0]:.1f}" y="{lw.mid[1]:.1f}" end_time="{_hms(t_work)}"/>\n')
        b.write(f'      <leg mode="car">\n         <route type="links" start_link="{_esc(lw.id)}" end_link="{_esc(lh.id)}">'
                f'{" ".join(_esc(links[i].id) for i in [w, *r2])}</route>\n      </leg>\n')
        b.write(f'      <activity type="home" link="{_esc(lh.id)}" x="{lh.mid[0]:.1f}" y="{lh.mid[1]:.1f}"/>\n')
        b.write("   </plan>\n</person>\n")
    b.write("</population>\n")
    return b.getvalue()


def _esc(s: str) -> str:
    return s.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;").replace(">", "&gt;")


def write_gz(path: Path, text: str) -> None:
    with atomic_write(path, "wb") as fh:
        with gzip.GzipFile(filename="", mode="wb", fileobj=fh, mtime=0, compresslevel=9) as gz:
            gz.write(text.encode("utf-8"))


def bucket_table(model) -> list[dict]:
    from dedp_sumo.inference.compiled import compile_model

    cm = compile_model(model)
    fac = (~cm.is_link).numpy()
    return [
        {"states": b.size, "locations": b.stop - b.start, "facilities": int(fac[b.start:b.stop].sum()),
         "links": int((~fac[b.start:b.stop]).sum()), "n_S2": (b.stop - b.start) * b.size ** 2}
        for b in cm.buckets
    ]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=REPO / "networks" / "berlin_size")
    ap.add_argument("--net", type=Path, default=None, help="SUMO net (default: $SUMO_HOME/tools/game/DRT/osm.net.xml)")
    ap.add_argument("--fraction", type=float, default=1.0, help="share of the network (and demand) to keep, for scaling studies")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--agents", type=int, default=AGENTS)
    ap.add_argument("--homes", type=int, default=HOMES)
    ap.add_argument("--works", type=int, default=WORKS)
    ap.add_argument("--max-link-m", type=float, default=40.0, help="cut edges into links of at most this length")
    ap.add_argument("--decay-m", type=float, default=1500.0, help="gravity model distance decay d0 (m)")
    ap.add_argument("--import", dest="do_import", action="store_true", help="also write the model berlin_size.json.gz")
    ap.add_argument("--route-choice", choices=("destination", "any"), default="destination", help="import-network's --route-choice")
    ap.add_argument("--buckets", action="store_true", help="with --import: print the support buckets")
    a = ap.parse_args(argv)
    if not 0 < a.fraction <= 1:
        ap.error("--fraction must be in (0, 1]")
    net = a.net or default_net()
    nodes, links, plans, meta = build(net, a.fraction, a.seed, a.agents, a.homes, a.works, a.max_link_m, a.decay_m)
    write_gz(a.out / "network.xml.gz", network_xml(nodes, links, "berlin_size"))
    write_gz(a.out / "plans.xml.gz", plans_xml(links, plans))
    if a.do_import:
        from dedp_sumo.commands.import_network import import_network

        model = import_network(a.out / "network.xml.gz", a.out / "berlin_size.json.gz", plans=a.out / "plans.xml.gz",
                               route_choice=a.route_choice)
        s = model.summary()
        meta["model"] = {k: s[k] for k in ("road_links", "facilities", "locations", "events", "agents", "diverges", "steps", "step_s")}
        if a.buckets:
            meta["buckets"] = bucket_table(model)
    print(json.dumps(meta, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""MATSim network (v1/v2), population (plans v4, population v5/v6) and config importer.

Everything is parsed with :mod:`dedp_sumo.importers.safexml` (streaming, gzip
transparent, no entity expansion, no DTD fetching); network and population
elements are dropped from the tree as soon as they are read, so memory stays
bounded by one person's plan.

Conventions
-----------
* Links keep their MATSim ids as ``source_id``; their locations are ``link:<id>``.
  Only links whose ``modes`` allow ``car`` are imported (MATSim's default mode set
  is ``car``); if a network has no car link at all, every link is imported.
* ``flow_capacity_vps = capacity / capperiod * sample_factor`` and
  ``storage_veh = length * permlanes / effectivecellsize(7.5 m) * sample_factor``.
* Movements: at every node, every in-link to every out-link (MATSim has no turn
  restrictions and allows U-turns); ``via`` is the node id.
* Plans: the selected plan of each person (``selected="yes"``, else the first);
  persons whose selected plan has a non-car leg, or no trip at all, are skipped.
  Routes become the links traversed after the start link up to and including the
  end link.  v4 node routes are converted with the network; empty or absent routes
  are the start link itself (same link), the end link (adjacent links) or else the
  shortest free-flow path.  Consecutive activities of the same type on the same
  link joined by an empty leg are merged into one activity.
* A leg's departure time is its ``dep_time``, else the previous activity's
  ``end_time`` (so v4 and v6 files of the same plans import identically).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Iterator
from xml.etree.ElementTree import Element

from dedp_sumo import clock
from dedp_sumo.errors import ConfigError, DemandError, InputError, NetworkImportError, XMLFormatError
from dedp_sumo.importers import safexml
from dedp_sumo.model.build import RawActivity, RawLeg, RawMovement, RawPlan, build_model, check_sample_factor
from dedp_sumo.model.core import VEHICLE_SPACE_M, ActivityParams, Location, Model, Scoring, TimeGrid
from dedp_sumo.model.paths import path_to, shortest_paths

DAY_S = 24 * 3600.0
#: free-flow paths remembered per (start link, end link) for legs without a route
_ROUTE_CACHE = 100_000


# --------------------------------------------------------------------------- times


def parse_time(text: str | None) -> float | None:
    """MATSim time ``HH:MM[:SS[.fff]]`` or plain seconds -> seconds; None if absent.

    Raises ``ValueError`` on anything else (callers turn it into a one-line error).
    """
    if text is None or text.strip().lower() in ("", "undefined", "null", "none"):
        return None
    return clock.seconds(text)


def _time_attr(el: Element, name: str, err: type[Exception], where: str) -> float | None:
    try:
        return parse_time(el.get(name))
    except ValueError:
        raise err(f"{where}: {name}='{el.get(name)}' is not a time (use HH:MM:SS or seconds); fix the file") from None


# --------------------------------------------------------------------------- streaming


def _stream(path: Path, records: frozenset[str]) -> Iterator[tuple[str, Element, int]]:
    """Yield ``(event, element, depth)``; after an "end" has been handled, elements
    that are records (or children of the root) are removed from the tree."""
    stack: list[Element] = []
    for ev, el in safexml.iter_elements(path):
        if ev == "start":
            stack.append(el)
            yield ev, el, len(stack) - 1
            continue
        stack.pop()
        depth = len(stack)
        yield ev, el, depth
        if stack and (el.tag in records or depth == 1):
            el.clear()
            try:
                stack[-1].remove(el)
            except ValueError:  # pragma: no cover - already detached
                pass


# --------------------------------------------------------------------------- network


@dataclass
class MatsimLink:
    id: str
    from_node: str
    to_node: str
    length_m: float
    capacity: float  # vehicles per capperiod
    freespeed_mps: float
    permlanes: float
    modes: tuple[str, ...]

    @property
    def free_flow_time_s(self) -> float:
        return self.length_m / self.freespeed_mps if self.freespeed_mps > 0 else math.inf


@dataclass
class MatsimNetwork:
    path: Path
    name: str
    nodes: dict[str, tuple[float, float]]
    links: dict[str, MatsimLink]  # every link of the file, in file order
    car_links: dict[str, MatsimLink]  # the links the model uses
    capperiod_s: float
    cell_size_m: float
    out_links: dict[str, list[str]] = field(default_factory=dict)  # node -> car links leaving it
    in_links: dict[str, list[str]] = field(default_factory=dict)  # node -> car links entering it
    by_nodes: dict[tuple[str, str], str] = field(default_factory=dict)  # (from, to) -> fastest car link
    _adj: list[list[tuple[int, float]]] | None = field(default=None, init=False, repr=False, compare=False)
    _ids: list[str] = field(default_factory=list, init=False, repr=False, compare=False)
    _pos: dict[str, int] = field(default_factory=dict, init=False, repr=False, compare=False)

    def index(self) -> None:
        self._adj = None
        self.out_links.clear()
        self.in_links.clear()
        self.by_nodes.clear()
        for l in self.car_links.values():
            self.out_links.setdefault(l.from_node, []).append(l.id)
            self.in_links.setdefault(l.to_node, []).append(l.id)
            key = (l.from_node, l.to_node)
            cur = self.by_nodes.get(key)
            if cur is None or l.free_flow_time_s < self.car_links[cur].free_flow_time_s:
                self.by_nodes[key] = l.id

    def shortest_path(self, start: str, end: str) -> list[str] | None:
        """Links after ``start`` up to and including ``end`` on the fastest free-flow
        path (Dijkstra over the link graph); None when ``end`` cannot be reached."""
        if start == end:
            return []
        if self._adj is None:  # the link graph by index, built once
            ids = self._ids = list(self.car_links)
            pos = self._pos = {l: i for i, l in enumerate(ids)}
            links = self.car_links
            self._adj = [[(pos[v], links[v].free_flow_time_s) for v in self.out_links.get(links[u].to_node, ())] for u in ids]
        s, e = self._pos[start], self._pos[end]
        _, pred, done = shortest_paths(self._adj, s, (e,))
        if not done[e]:
            return None
        ids = self._ids
        return [ids[i] for i in path_to(pred, s, e)[1:]]


_NET_ATTRS = ("length", "capacity", "freespeed", "permlanes")


def read_network(path: Path) -> MatsimNetwork:
    """Read a MATSim network v1/v2 file (plain or gzip)."""
    path = Path(path)
    nodes: dict[str, tuple[float, float]] = {}
    links: dict[str, MatsimLink] = {}
    capperiod = 3600.0
    cell = VEHICLE_SPACE_M
    name = ""
    root = None
    for ev, el, depth in _stream(path, frozenset(("node", "link"))):
        tag = el.tag
        if ev == "start":
            if depth == 0:
                root = tag
                if tag != "network":
                    raise NetworkImportError(f"{path} <{tag}>: not a MATSim <network> file; pass a MATSim network")
                name = el.get("name") or ""
            elif tag == "links" and depth == 1:
                where = safexml_where(path, "links")
                cp = _time_attr(el, "capperiod", NetworkImportError, where)
                if cp is not None:
                    if cp <= 0:
                        raise NetworkImportError(f"{where}: capperiod must be positive; fix the network")
                    capperiod = cp
                if el.get("effectivecellsize"):
                    cell = _float(el, "effectivecellsize", where)
                    if not (cell > 0 and math.isfinite(cell)):
                        raise NetworkImportError(f"{where}: effectivecellsize must be positive; fix the network")
            continue
        if tag == "node" and depth == 2:
            nid = el.get("id")
            where = safexml_where(path, f"node id='{nid}'")
            if not nid:
                raise NetworkImportError(f"{path} <node>: a node without id; give every node an id")
            if nid in nodes:
                raise NetworkImportError(f"{where}: duplicate node id; make node ids unique")
            try:
                nodes[nid] = (float(el.get("x", "0")), float(el.get("y", "0")))
            except ValueError:
                raise NetworkImportError(f"{where}: x/y are not numbers; fix the node coordinates") from None
        elif tag == "link" and depth == 2:
            lid = el.get("id")
            if not lid:
                raise NetworkImportError(f"{path} <link>: a link without id; give every link an id")
            where = safexml_where(path, f"link id='{lid}'")
            if lid in links:
                raise NetworkImportError(f"{where}: duplicate link id; make link ids unique")
            fr, to = el.get("from"), el.get("to")
            for end, nid in (("from", fr), ("to", to)):
                if nid not in nodes:
                    raise NetworkImportError(f"{where}: {end} node '{nid}' is not among the <nodes>; declare it or fix the link")
            vals = {a: _float(el, a, where) for a in _NET_ATTRS}
            modes = tuple(m.strip() for m in (el.get("modes") or "car").split(",") if m.strip())
            links[lid] = MatsimLink(lid, fr, to, vals["length"], vals["capacity"], vals["freespeed"], vals["permlanes"], modes)
    if root is None:
        raise NetworkImportError(f"{path}: empty network file; pass a MATSim network")
    if not links:
        raise NetworkImportError(f"{path} <network>: the network has no links; add <links>")
    car = {k: l for k, l in links.items() if "car" in l.modes}
    if not car:
        car = dict(links)  # no mode information usable for cars: take the road network as it is
    for l in car.values():
        for attr, v in (("length", l.length_m), ("capacity", l.capacity), ("freespeed", l.freespeed_mps), ("permlanes", l.permlanes)):
            if not (v > 0) or math.isinf(v):
                raise NetworkImportError(f"{path} <link id='{l.id}'>: {attr}={v:g}; it must be a positive number (fix the network)")
        if not (math.isfinite(l.capacity / capperiod) and math.isfinite(l.length_m * l.permlanes / cell)):
            raise NetworkImportError(f"{path} <link id='{l.id}'>: capacity per second or storage overflows "
                                     f"(capacity={l.capacity:g}, length={l.length_m:g}, permlanes={l.permlanes:g}); fix the network")
    net = MatsimNetwork(path, name, nodes, links, car, capperiod, cell)
    net.index()
    return net


def safexml_where(path: Path, element: str) -> str:
    return f"{path} <{element}>"


def _float(el: Element, attr: str, where: str) -> float:
    v = el.get(attr)
    if v is None:
        raise NetworkImportError(f"{where}: missing attribute '{attr}'; add it")
    try:
        x = float(v)
    except ValueError:
        raise NetworkImportError(f"{where}: {attr}='{v}' is not a number; fix the network") from None
    if math.isnan(x):
        raise NetworkImportError(f"{where}: {attr} is NaN; fix the network")
    return x


def network_locations(net: MatsimNetwork, sample_factor: float = 1.0) -> tuple[list[Location], list[RawMovement]]:
    """The model's road links and node movements (every in-link to every out-link)."""
    locs = []
    for l in net.car_links.values():
        locs.append(
            Location(
                id=f"link:{l.id}",
                kind="link",
                source_id=l.id,
                length_m=l.length_m,
                lanes=l.permlanes,
                freespeed_mps=l.freespeed_mps,
                flow_capacity_vps=l.capacity / net.capperiod_s * sample_factor,
                storage_veh=l.length_m * l.permlanes / net.cell_size_m * sample_factor,
                from_node=l.from_node,
                to_node=l.to_node,
            )
        )
    moves = []
    for node in net.nodes:
        for a in net.in_links.get(node, ()):
            for b in net.out_links.get(node, ()):
                moves.append(RawMovement(a, b, via=node))
    return locs, moves


# --------------------------------------------------------------------------- plans


@dataclass
class PlanStats:
    persons: int = 0
    imported: int = 0
    skipped_non_car: int = 0
    skipped_no_trip: int = 0
    merged_activities: int = 0


def read_plans(path: Path, net: MatsimNetwork, stats: PlanStats | None = None) -> Iterator[RawPlan]:
    """Yield one :class:`RawPlan` (MATSim link ids) per usable person, streaming.

    Raises :class:`DemandError` for unknown ids, broken routes, unreachable
    destinations, and for a file without persons / without car trips.
    """
    path = Path(path)
    st = stats if stats is not None else PlanStats()
    version = None
    cache: dict[tuple[str, str], list[str] | None] = {}
    for ev, el, depth in _stream(path, frozenset()):
        if ev == "start":
            if depth == 0:
                if el.tag == "plans":
                    version = 4
                elif el.tag == "population":
                    version = 6
                else:
                    raise DemandError(f"{path} <{el.tag}>: not a MATSim <plans> (v4) or <population> (v5/v6) file; pass a plans file")
            continue
        if el.tag != "person" or depth != 1:
            continue
        st.persons += 1
        plan = _person_plan(path, el, net, version, cache, st)
        if plan is not None:
            st.imported += 1
            yield plan
    if version is None:
        raise DemandError(f"{path}: empty plans file; add persons")
    if st.persons == 0:
        raise DemandError(f"{path} <{'plans' if version == 4 else 'population'}>: the population has no persons; add persons or leave --plans out")
    if st.imported == 0:
        raise DemandError(
            f"{path}: none of the {st.persons} persons has a car plan with a trip "
            f"({st.skipped_non_car} use other modes, {st.skipped_no_trip} never travel); add car plans"
        )


def selected_plan(person: Element) -> Element | None:
    """A ``<person>``'s selected ``<plan>`` (else its first; None without plans)."""
    plans = [c for c in person if c.tag == "plan"]
    return next((p for p in plans if (p.get("selected") or "").lower() in ("yes", "true")), plans[0] if plans else None)


def _person_plan(path: Path, person: Element, net: MatsimNetwork, version: int, cache, st: PlanStats) -> RawPlan | None:
    pid = person.get("id") or ""
    where = f"{path} <person id='{pid}'>"
    if not pid:
        raise DemandError(f"{path} <person>: a person without id; give every person an id")
    sel = selected_plan(person)
    if sel is None:
        st.skipped_no_trip += 1
        return None
    acts: list[RawActivity] = []
    legs_raw: list[Element] = []
    act_els: list[Element] = []
    for c in sel:
        if c.tag in ("act", "activity"):
            act_els.append(c)
        elif c.tag == "leg":
            legs_raw.append(c)
    if not act_els:
        st.skipped_no_trip += 1
        return None
    if len(legs_raw) != len(act_els) - 1:
        raise DemandError(f"{where}: the selected plan must alternate activities and legs ({len(act_els)} activities, {len(legs_raw)} legs); fix the plan")
    if any((lg.get("mode") or "") != "car" for lg in legs_raw):
        st.skipped_non_car += 1
        return None
    for a in act_els:
        typ = a.get("type")
        if not typ:
            raise DemandError(f"{where} <{a.tag}>: an activity without type; give it a type")
        link = a.get("link")
        if not link:
            raise DemandError(
                f"{where} <{a.tag} type='{typ}'>: the activity has no link attribute (facility- or coordinate-only activities are not supported); add link='...'"
            )
        _check_link_id(link, net, where, "activity link")
        end = _time_attr(a, "end_time", DemandError, f"{where} <{a.tag}>")
        dur = _time_attr(a, "dur" if version == 4 else "max_dur", DemandError, f"{where} <{a.tag}>")
        if dur is None:
            dur = _time_attr(a, "max_dur" if version == 4 else "dur", DemandError, f"{where} <{a.tag}>")
        acts.append(RawActivity(typ, link, end, dur))
    legs: list[RawLeg] = []
    for i, lg in enumerate(legs_raw):
        start, end = acts[i].link, acts[i + 1].link
        route = _leg_route(lg, start, end, net, version, where, cache)
        dep = _time_attr(lg, "dep_time", DemandError, f"{where} <leg>")
        legs.append(RawLeg("car", dep, route if isinstance(route, tuple) else tuple(route)))
    acts, legs = _merge(acts, legs, st)
    if len(acts) < 2:
        st.skipped_no_trip += 1
        return None
    legs = [lg if lg.dep_s is not None else RawLeg(lg.mode, acts[i].end_s, lg.route) for i, lg in enumerate(legs)]
    return RawPlan(pid, tuple(acts), tuple(legs))


def _check_link_id(link: str, net: MatsimNetwork, where: str, what: str) -> None:
    if link not in net.car_links:
        if link in net.links:
            raise DemandError(f"{where}: {what} '{link}' does not allow car (modes {','.join(net.links[link].modes)}); use a car link")
        raise DemandError(f"{where}: {what} '{link}' is not in the network {net.path.name}; use a link id from the network")


def _leg_route(lg: Element, start: str, end: str, net: MatsimNetwork, version: int, where: str, cache) -> list[str] | tuple[str, ...]:
    r = next((c for c in lg if c.tag == "route"), None)
    text = (r.text or "").split() if r is not None else []
    rtype = (r.get("type") or "").lower() if r is not None else ""
    w = f"{where} <leg> <route>"
    if r is not None:
        for attr, expect in (("start_link", start), ("end_link", end)):
            v = r.get(attr)
            if v is not None and v != expect:
                raise DemandError(f"{w}: {attr}='{v}' but the activity is at link '{expect}'; make them agree")
    if not text or (version == 6 and rtype not in ("", "links")):
        return _implicit_route(start, end, net, where, cache)
    if version == 4:
        return _node_route(text, start, end, net, w)
    for lid in text:
        _check_link_id(lid, net, w, "route link")
    links = list(text)
    if links[0] == start:
        links = links[1:]
    elif net.car_links[links[0]].from_node != net.car_links[start].to_node:
        raise DemandError(f"{w}: the route starts with link '{text[0]}', not at the start link '{start}'; fix the route")
    if not links:
        if start == end:
            return []
        raise DemandError(f"{w}: the route is just link '{start}' but the leg ends at link '{end}'; fix the route")
    if links[-1] != end:
        raise DemandError(f"{w}: the route ends with link '{links[-1]}', not at the end link '{end}'; fix the route")
    return links


def _node_route(nodes: list[str], start: str, end: str, net: MatsimNetwork, w: str) -> list[str]:
    for n in nodes:
        if n not in net.nodes:
            raise DemandError(f"{w}: unknown node '{n}' in the node route; use node ids from the network")
    s, e = net.car_links[start], net.car_links[end]
    if nodes[0] != s.to_node:
        raise DemandError(f"{w}: the node route begins at node '{nodes[0]}' but start link '{start}' ends at node '{s.to_node}'; fix the route")
    if nodes[-1] != e.from_node:
        raise DemandError(f"{w}: the node route ends at node '{nodes[-1]}' but end link '{end}' starts at node '{e.from_node}'; fix the route")
    out = []
    for a, b in zip(nodes, nodes[1:]):
        lid = net.by_nodes.get((a, b))
        if lid is None:
            raise DemandError(f"{w}: no car link goes from node '{a}' to node '{b}'; fix the node route")
        out.append(lid)
    out.append(end)
    return out


def _implicit_route(start: str, end: str, net: MatsimNetwork, where: str, cache) -> tuple[str, ...]:
    if start == end:
        return ()
    if net.car_links[start].to_node == net.car_links[end].from_node:
        return (end,)
    key = (start, end)
    if key not in cache:
        if len(cache) >= _ROUTE_CACHE:
            cache.clear()  # bounded: a city's worth of distinct OD pairs must not pile up
        p = net.shortest_path(start, end)
        cache[key] = None if p is None else tuple(p)
    path = cache[key]
    if path is None:
        raise DemandError(f"{where}: no path in the network from link '{start}' to link '{end}' (disconnected origin and destination); connect the network or fix the plan")
    return path  # shared by every leg between the same links


def _merge(acts: list[RawActivity], legs: list[RawLeg], st: PlanStats) -> tuple[list[RawActivity], list[RawLeg]]:
    """Merge activity i+1 into i when both have the same type and link and the leg
    between them is empty (e.g. equil's w-w split at link 20)."""
    out_a = [acts[0]]
    out_l: list[RawLeg] = []
    for i, lg in enumerate(legs):
        nxt = acts[i + 1]
        cur = out_a[-1]
        if nxt.type == cur.type and nxt.link == cur.link and not lg.route:
            if nxt.end_s is not None:
                end = nxt.end_s
            elif cur.end_s is not None and nxt.dur_s is not None:
                end = cur.end_s + nxt.dur_s
            else:
                end = None
            dur = cur.dur_s + nxt.dur_s if cur.dur_s is not None and nxt.dur_s is not None else None
            out_a[-1] = RawActivity(cur.type, cur.link, end, dur)
            st.merged_activities += 1
            continue
        out_l.append(lg)
        out_a.append(nxt)
    return out_a, out_l


# --------------------------------------------------------------------------- config / scoring


def default_scoring() -> Scoring:
    """MATSim's default marginal utilities and equil's activity parameters."""
    h = dict(typical_duration_s=12 * 3600.0, minimal_duration_s=8 * 3600.0)
    w = dict(typical_duration_s=8 * 3600.0, minimal_duration_s=6 * 3600.0, opening_s=7 * 3600.0, closing_s=18 * 3600.0, latest_start_s=9 * 3600.0)
    return Scoring(
        performing=6.0,
        traveling=-6.0,
        late_arrival=-18.0,
        early_departure=0.0,
        waiting=0.0,
        activities=(ActivityParams("h", **h), ActivityParams("home", **h), ActivityParams("w", **w), ActivityParams("work", **w)),
    )


@dataclass
class MatsimConfig:
    scoring: Scoring
    end_s: float | None
    #: qsim flowCapacityFactor: MATSim's sample share of the population (None: not set)
    flow_capacity_factor: float | None = None


def _params(el: Element) -> dict[str, str]:
    return {p.get("name", ""): p.get("value", "") for p in el if p.tag == "param"}


def _psets(el: Element, typ: str) -> list[Element]:
    return [c for c in el if c.tag == "parameterset" and c.get("type") == typ]


def read_config(path: Path) -> MatsimConfig:
    """Scoring parameters, the qsim end time and flow capacity factor from a MATSim
    config (v1 or v2)."""
    path = Path(path)
    root = None
    for ev, el in safexml.iter_elements(path):
        if root is None and ev == "start":
            root = el
            if el.tag != "config":
                raise InputError(f"{path} <{el.tag}>: not a MATSim <config> file; pass a MATSim config.xml")
    if root is None:
        raise InputError(f"{path}: empty config file; pass a MATSim config.xml")

    def num(d: dict, key: str, default: float, where: str) -> float:
        v = d.get(key)
        if v is None or v.strip() == "":
            return default
        try:
            x = float(v)
        except ValueError:
            x = math.nan
        if not math.isfinite(x):
            raise InputError(f"{path} <{where}> <param name='{key}'>: '{v}' is not a finite number; fix the config")
        return x

    def tm(d: dict, key: str, where: str) -> float | None:
        try:
            return parse_time(d.get(key))
        except ValueError:
            raise InputError(f"{path} <{where}> <param name='{key}'>: '{d.get(key)}' is not a time; fix the config") from None

    modules = {m.get("name"): m for m in root if m.tag == "module"}
    end_s = flow_factor = None
    q = modules.get("qsim")
    if q is not None:
        end_s = tm(_params(q), "endTime", "module name='qsim'")
        if end_s is not None and end_s <= 0:
            end_s = None  # 00:00:00 means "as long as needed"
        if _params(q).get("flowCapacityFactor", "").strip():
            flow_factor = num(_params(q), "flowCapacityFactor", 1.0, "module name='qsim'")
            if flow_factor <= 0:
                raise InputError(f"{path} <module name='qsim'> <param name='flowCapacityFactor'>: must be positive "
                                 f"(the sample share, e.g. 0.2); fix the config")
    sm = modules.get("scoring", modules.get("planCalcScore", modules.get("planCalcScoring")))
    if sm is None:
        return MatsimConfig(default_scoring(), end_s, flow_factor)
    wm = f"module name='{sm.get('name')}'"
    sets = _psets(sm, "scoringParameters")
    chosen = sm
    if sets:
        chosen = next((s for s in sets if _params(s).get("subpopulation", "") in ("", "null", "default")), sets[0])
    base = {**_params(sm), **_params(chosen)}
    performing = num(base, "performing", 6.0, wm)
    late = num(base, "lateArrival", -18.0, wm)
    early = num(base, "earlyDeparture", 0.0, wm) + 0.0
    waiting = num(base, "waiting", 0.0, wm) + 0.0
    traveling = num(base, "traveling", -6.0, wm)  # config v1
    for mp in _psets(chosen, "modeParams") + (_psets(sm, "modeParams") if chosen is not sm else []):
        d = _params(mp)
        if d.get("mode") == "car":
            traveling = num(d, "marginalUtilityOfTraveling_util_hr", traveling, wm + " modeParams")
            break
    acts: dict[str, ActivityParams] = {}

    def add(d: dict[str, str], where: str) -> None:
        typ = d.get("activityType", "")
        if not typ:
            return
        typical = tm(d, "typicalDuration", where)
        if typical is None or typical <= 0:
            raise InputError(f"{path} <{where}> activity '{typ}': typicalDuration must be a positive time; fix the config")
        acts.setdefault(
            typ,
            ActivityParams(
                type=typ,
                typical_duration_s=typical,
                opening_s=tm(d, "openingTime", where),
                closing_s=tm(d, "closingTime", where),
                latest_start_s=tm(d, "latestStartTime", where),
                earliest_end_s=tm(d, "earliestEndTime", where),
                minimal_duration_s=tm(d, "minimalDuration", where),
                priority=num(d, "priority", 1.0, where),
            ),
        )

    for ap in _psets(chosen, "activityParams") + (_psets(sm, "activityParams") if chosen is not sm else []):
        add(_params(ap), wm + " activityParams")
    # config v1: activityType_0, activityTypicalDuration_0, ...
    v1 = {"activityType": "activityType_", "typicalDuration": "activityTypicalDuration_", "openingTime": "activityOpeningTime_",
          "closingTime": "activityClosingTime_", "latestStartTime": "activityLatestStartTime_",
          "earliestEndTime": "activityEarliestEndTime_", "minimalDuration": "activityMinimalDuration_", "priority": "activityPriority_"}
    idx = sorted({k[len("activityType_"):] for k in base if k.startswith("activityType_")})
    for i in idx:
        add({k: base.get(p + i, "") for k, p in v1.items() if base.get(p + i) is not None}, wm)
    return MatsimConfig(
        Scoring(performing=performing, traveling=traveling, late_arrival=late, early_departure=early, waiting=waiting,
                activities=tuple(acts.values()) if acts else default_scoring().activities),
        end_s,
        flow_factor,
    )


def find_config(network: Path) -> Path | None:
    """A MATSim ``config.xml`` lying next to the network file, if any."""
    p = Path(network).parent / "config.xml"
    if not safexml.is_file(p):
        return None
    try:
        return p if safexml.root_tag(p) == "config" else None
    except XMLFormatError:
        return None


# --------------------------------------------------------------------------- model


def import_matsim(
    network: Path,
    plans: Path | None,
    *,
    begin_s: float | None = None,
    end_s: float | None = None,
    step_s: float = 60.0,
    sample_factor: float | None = None,
    config: Path | None = None,
    route_choice: str = "destination",
) -> Model:
    """Build the model of a MATSim scenario.  ``plans=None`` imports the network only
    (a model without agents); ``config`` (default: a ``config.xml`` next to the
    network) supplies the scoring parameters, the qsim end time and, unless
    ``sample_factor`` is given, the sample factor (qsim ``flowCapacityFactor``, as
    MATSim scales a sample's capacities; 1 where unset)."""
    network = Path(network)
    if step_s <= 0:
        raise ConfigError(f"--step {step_s}: the time step must be positive seconds")
    check_sample_factor(sample_factor)
    net = read_network(network)
    cfg_path = Path(config) if config is not None else find_config(network)
    cfg = read_config(cfg_path) if cfg_path is not None else MatsimConfig(default_scoring(), None)
    if sample_factor is None:
        sample_factor = cfg.flow_capacity_factor or 1.0
    begin = 0.0 if begin_s is None else float(begin_s)
    end = float(end_s) if end_s is not None else (cfg.end_s if cfg.end_s is not None else DAY_S)
    if end <= begin:
        raise ConfigError(f"--begin {begin:g} / --end {end:g}: the end must come after the begin")
    steps = math.ceil((end - begin) / step_s - 1e-9)
    links, moves = network_locations(net, sample_factor)
    # a generator: the model is built while the plans stream in, person by person
    raw_plans: Iterable[RawPlan] = read_plans(Path(plans), net) if plans is not None else ()
    files = [str(network)] + ([str(plans)] if plans is not None else []) + ([str(cfg_path)] if cfg_path is not None else [])
    return build_model(
        name=net.name or network.parent.name or network.stem,
        source_format="matsim",
        source_files=files,
        links=links,
        movements=moves,
        plans=raw_plans,
        signals=[],
        time=TimeGrid(begin, step_s, steps),
        scoring=cfg.scoring,
        origin=str(plans) if plans is not None else str(network),
        sample_factor=sample_factor,
        allow_empty_demand=plans is None,
        route_choice=route_choice,
    )

"""SUMO scenarios (``.sumocfg`` or ``.net.xml[.gz]`` + route files) become a :class:`Model`.

What is read, and the approximations made (all deterministic):

* **Files.**  Every file is streamed once through :mod:`dedp_sumo.importers.safexml`
  (no entity expansion, no external references, no DTD fetching), one top-level
  element at a time, which is dropped once read: memory holds what the model needs
  (a few numbers per edge and connection, one compact record per vehicle), never
  the XML tree; a 100 MB net or a million trips import in bounded memory (see
  ``tools/bench_large_import.py``).  Lane permissions, lengths and connections are
  read as sumolib reads them (an edge's length is its first lane's).  A
  ``.sumocfg`` is read for ``net-file``, ``route-files``, ``additional-files``,
  ``begin`` and ``end``; paths are relative to the ``.sumocfg``'s folder.  Route
  files given to :func:`import_sumo` replace the ``.sumocfg``'s ``route-files``,
  as on SUMO's command line.
* **Network.**  Normal edges (not internal, crossing, walking area or macro
  connector) with at least one lane that allows ``passenger`` become road links
  ``link:<edge id>``: ``lanes`` counts those lanes, ``freespeed`` is the fastest of
  them, capacity is the edge's ``capacity`` param (vehicles per hour for the whole
  edge) if present, else 1800 veh/h per car lane; capacity and storage
  (``length * lanes / 7.5``) are multiplied by ``sample_factor``.
* **Movements** are the net's connections between kept edges whose lanes and
  connection allow passenger cars, one per (from edge, to edge); ``via`` names the
  first such lane connection, and a signalised movement gets green in every phase
  that shows ``G``/``g`` at the link index of any of its lane connections.
* **Traffic lights.**  ``tlLogic`` programs are collected from the net and then the
  additional files in load order; per traffic-light id the *last loaded program
  wins*, which is the program SUMO runs unless a WAUT switches programs (WAUTs and
  ``--tls.all-off`` are not interpreted).  Every tls that the net's connections
  reference must have a program, and every program must belong to a tls of the
  net.  Rail signals and rail crossings (which SUMO builds itself, without a
  ``tlLogic``) are not signals of the model.  A phase's ``minDur``/``maxDur``
  bound how far the optimizer may retime it; where a (static) program gives none,
  the minimum green is 5 s (netconvert's ``--tls.min-dur``) and the cycle bounds
  the maximum.
* **Demand** (route files and any vehicles/routes in additional files): ``vehicle``
  (embedded ``route``, ``route="id"`` or a ``routeDistribution``: its most probable
  route is used), ``trip`` (``from``/``to``/``via``, or defined by ``stop``\\ s),
  ``flow`` (``period``, ``vehsPerHour``, ``number`` or ``probability``, the last
  expanded into its expected count evenly spaced) and ``person``/``personFlow``
  whose ``personTrip``/``ride`` stages become one car trip from the first such
  stage's origin to the last one's destination (intermediate destinations as
  ``via``).  Trips take the route SUMO drives them on in one run of the scenario
  (``trip_routing="sumo"``, :mod:`dedp_sumo.importers.sumo_routing`), or the free-flow
  shortest path (time = length / speed) over the movement graph where SUMO did not
  insert them or with ``trip_routing="free-flow"``.  Walk-only persons, containers and
  vehicles of non-road classes (bicycle, pedestrian, rail, tram, ship, ...) are skipped; all
  other vehicle classes are modelled as cars.  ``vType`` attributes other than
  ``vClass`` are ignored.  Depart ``triggered``/``now``/... means the scenario
  begin; only departures within ``[begin, end)`` are kept.  Routes, stops and
  trip ends must lie on car edges of the model (else :class:`DemandError`).
  Unlike SUMO, route files need not be sorted by departure time.
"""
from __future__ import annotations

import dataclasses
import math
import re
from array import array
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator, Sequence
from xml.etree.ElementTree import Element

from dedp_sumo import clock
from dedp_sumo.errors import ConfigError, DemandError, InputError, NetworkImportError, SignalProgramError
from dedp_sumo.importers.safexml import is_file, iter_elements
from dedp_sumo.model.build import DEFAULT_SPEED_DEV, RawActivity, RawLeg, RawMovement, RawPlan, build_model, check_sample_factor
from dedp_sumo.model.core import VEHICLE_SPACE_M, Location, Model, Scoring, SignalPhase, SignalPlan, TimeGrid
from dedp_sumo.model.paths import path_to, shortest_paths

#: saturation flow per car lane when an edge has no ``capacity`` param (veh/s)
LANE_SATURATION_VPS = 1800.0 / 3600.0
#: minimum green of a phase whose program gives no minDur (netconvert's --tls.min-dur)
DEFAULT_MIN_GREEN_S = 5.0
#: when neither the caller nor the .sumocfg gives an end: last departure + this
DEFAULT_TAIL_S = 3600.0
#: how trips without a route are routed (``--trip-routing``): as SUMO drives them, or at free flow
TRIP_ROUTINGS = ("sumo", "free-flow")
#: refuse flows that expand to more vehicles than this (a typo'd end or period)
MAX_FLOW_VEHICLES = 1_000_000
#: ... and all flows of a scenario together (duplicated flows, say)
MAX_FLOW_VEHICLES_TOTAL = 5_000_000
#: SUMO's default end of a flow without ``end`` (24 h)
FLOW_DEFAULT_END_S = 86400.0

#: vehicle classes modelled as cars (they share the road with passenger cars)
CAR_CLASSES = frozenset({
    "passenger", "private", "hov", "taxi", "bus", "coach", "delivery", "truck", "trailer", "motorcycle",
    "moped", "evehicle", "emergency", "authority", "army", "vip", "custom1", "custom2", "ignoring",
})
_DEPART_AT_BEGIN = frozenset({"triggered", "containerTriggered", "now", "begin", "split"})
_STOP_TAGS = frozenset({"busStop", "trainStop", "containerStop", "chargingStation", "parkingArea", "overheadWireSegment"})
_PLACE_ATTRS = ("busStop", "trainStop", "containerStop", "chargingStation", "parkingArea")


# --------------------------------------------------------------------------- helpers

def parse_time(value: str, context: str) -> float:
    """SUMO time: seconds, ``HH:MM:SS`` or ``D:HH:MM:SS`` (fields may be fractional)."""
    try:
        return clock.seconds(value)
    except ValueError:
        raise InputError(f"{context}: '{value}' is not a time (seconds or HH:MM:SS); fix the value") from None


#: documents whose root is itself one element (SUMO accepts e.g. a bare <tlLogic> file)
_ELEMENT_ROOTS = frozenset({"tlLogic", "vehicle", "trip", "flow", "person", "personFlow", "route", "routeDistribution", "vType"})


def _top_level(path: Path) -> Iterator[tuple[str, Element]]:
    """Yield ``(root tag, element)`` for every child of the document element once it
    is complete; each is detached afterwards so memory stays flat.  A document whose
    root is itself a demand or tlLogic element yields that root."""
    depth = 0
    root: Element | None = None
    single = False
    for ev, el in iter_elements(path):
        if ev == "start":
            if depth == 0:
                root = el
                single = el.tag in _ELEMENT_ROOTS
            depth += 1
            continue
        depth -= 1
        if root is None:
            continue
        if single:
            if depth == 0:
                yield root.tag, root
        elif depth == 1:
            yield root.tag, el
            del root[:]
    if root is None:
        raise InputError(f"{path}: empty XML document; fix or regenerate the file")


def _split_list(value: str) -> list[str]:
    return [x for x in re.split(r"[,\s]+", value.strip()) if x]


def link_id(edge: str) -> str:
    return f"link:{edge}"


# --------------------------------------------------------------------------- scenario files

@dataclass
class SumoConfig:
    """The files a ``.sumocfg`` (or a net with ``--routes``) names, resolved to existing
    paths; :class:`dedp_sumo.replay.plan.Scenario` is the runnable scenario built from it."""

    config: Path | None
    net: Path
    route_files: list[Path]
    additional_files: list[Path]
    begin_s: float | None = None
    end_s: float | None = None


_CFG_OPTIONS = {"net-file": "net-file", "n": "net-file", "route-files": "route-files", "r": "route-files",
                "additional-files": "additional-files", "a": "additional-files", "begin": "begin", "b": "begin",
                "end": "end", "e": "end"}


def read_sumocfg(cfg: Path) -> SumoConfig:
    """The net, route and additional files and begin/end that ``cfg`` names."""
    cfg = Path(cfg)
    found: dict[str, str] = {}
    elements: dict[str, str] = {}
    root_tag = ""
    for ev, el in iter_elements(cfg):
        if ev == "start":
            root_tag = root_tag or el.tag
            continue
        name = _CFG_OPTIONS.get(el.tag)
        if name is not None:
            value = el.get("value", el.text or "").strip()
            found[name] = value
            elements[name] = el.tag
    if root_tag not in ("configuration", "sumoConfiguration"):
        raise InputError(f"{cfg} <{root_tag}>: not a SUMO configuration; pass a .sumocfg or a .net.xml")
    base = cfg.parent

    def resolve(opt: str, value: str) -> Path:
        p = Path(value)
        p = p if p.is_absolute() else base / p
        if not is_file(p):
            raise InputError(f"{cfg} <{elements[opt]}>: file '{value}' ({p}) not found; fix the path in the .sumocfg")
        return p

    if not found.get("net-file"):
        raise InputError(f"{cfg} <net-file>: the configuration names no network; add <net-file value=\"...\"/>")
    return SumoConfig(
        config=cfg,
        net=resolve("net-file", found["net-file"]),
        route_files=[resolve("route-files", v) for v in _split_list(found.get("route-files", ""))],
        additional_files=[resolve("additional-files", v) for v in _split_list(found.get("additional-files", ""))],
        begin_s=parse_time(found["begin"], f"{cfg} <{elements['begin']}>") if found.get("begin") else None,
        end_s=parse_time(found["end"], f"{cfg} <{elements['end']}>") if found.get("end") else None,
    )


# --------------------------------------------------------------------------- network

@dataclass
class _RawTls:
    """Traffic-light facts of the net (and later the additional files)."""

    links: dict[str, dict[int, tuple[str, str, int, int]]] = field(default_factory=lambda: defaultdict(dict))
    programs: dict[str, list[tuple[Path, Element]]] = field(default_factory=lambda: defaultdict(list))
    order: list[str] = field(default_factory=list)
    #: junctions that SUMO drives itself (rail signals, rail crossings): no tlLogic
    rail: set[str] = field(default_factory=set)

    def add_program(self, file: Path, el: Element) -> None:
        tid = el.get("id", "")
        if tid not in self.programs:
            self.order.append(tid)
        self.programs[tid].append((file, el))


@dataclass
class _NetEdge:
    """What the model needs of one normal edge (function="")."""

    id: str
    from_node: str
    to_node: str
    #: the first lane's length: what SUMO (and sumolib) report as the edge's length
    length_m: float
    #: positions (in file order) of the lanes that allow passenger cars
    car_lanes: frozenset[int]
    lane_count: int
    car_speed_mps: float
    capacity: str | None  # the edge's <param key="capacity">, as written


#: (from edge, to edge, from lane, to lane, tls id, link index, the connection allows cars)
_Conn = tuple[str, str, int, int, str, int, bool]


@dataclass
class _SumoNet:
    edges: dict[str, _NetEdge]  # normal edges in file order
    #: per from-edge, per to-edge (in order of first appearance), its connections
    outgoing: dict[str, dict[str, list[_Conn]]]


def _allows_car(allow: str | None, disallow: str | None) -> bool:
    """SUMO permissions: ``disallow`` wins over ``allow`` (as sumolib reads them);
    "all" means every vehicle class."""
    if disallow is not None:
        classes = disallow.split()
        return "passenger" not in classes and "all" not in classes
    if allow is not None:
        classes = allow.split()
        return "passenger" in classes or "all" in classes
    return True


def _int_attr(el: Element, attr: str, default: str, ctx: str) -> int:
    v = el.get(attr, default)
    try:
        return int(v)
    except ValueError:
        raise NetworkImportError(f"{ctx}: {attr}='{v}' is not an integer; rebuild the net with netconvert") from None


def _float_attr(el: Element, attr: str, ctx: str) -> float:
    v = el.get(attr)
    if v is None:
        raise NetworkImportError(f"{ctx}: the lane has no {attr}; rebuild the net with netconvert")
    try:
        return float(v)
    except ValueError:
        raise NetworkImportError(f"{ctx}: {attr}='{v}' is not a number; rebuild the net with netconvert") from None


def _read_net(net: Path, tls: _RawTls) -> _SumoNet:
    """One streaming pass over the net: normal edges with their lanes, connections,
    traffic-light links (also pedestrian crossings), tlLogics, ``capacity`` params.

    Each top-level element is dropped as soon as it is read, so memory holds the
    few numbers per edge and connection that the model needs, not the XML."""
    root = ""
    edges: dict[str, _NetEdge] = {}
    special: set[str] = set()  # crossings, walking areas, macro connectors
    conns: list[_Conn] = []
    for root, el in _top_level(net):
        tag = el.tag
        if tag == "edge":
            eid = el.get("id")
            function = el.get("function", "")
            if not eid:
                raise NetworkImportError(f"{net} <edge>: an edge without id; rebuild the net with netconvert")
            if function in ("crossing", "walkingarea", "connector"):
                special.add(eid)
            if function not in ("", "normal"):
                continue
            if eid in edges:
                raise NetworkImportError(f"{net} <edge id='{eid}'>: duplicate edge id; rebuild the net with netconvert")
            first_length = math.nan
            car: list[int] = []
            speed = -math.inf
            pos = 0
            capacity = None
            for child in el:
                if child.tag == "param" and child.get("key") == "capacity":
                    capacity = child.get("value", "")
                if child.tag != "lane":
                    continue
                ctx = f"{net} <edge id='{eid}'> <lane id='{child.get('id', '')}'>"
                length = _float_attr(child, "length", ctx)
                lane_speed = _float_attr(child, "speed", ctx)
                if pos == 0:
                    first_length = length
                if _allows_car(child.get("allow"), child.get("disallow")):
                    car.append(pos)
                    speed = max(speed, lane_speed) if not math.isnan(lane_speed) else math.nan
                pos += 1
            edges[eid] = _NetEdge(eid, el.get("from", ""), el.get("to", ""), first_length, frozenset(car), pos, speed, capacity)
        elif tag == "connection":
            fr, to = el.get("from", ""), el.get("to", "")
            # the edges' own id strings: a city net has a few hundred thousand connections
            fr, to = (edges[fr].id if fr in edges else fr), (edges[to].id if to in edges else to)
            ctx = f"{net} <connection from='{fr}' to='{to}'>"
            tl = el.get("tl") or ""
            from_lane = _int_attr(el, "fromLane", "-1", ctx)
            to_lane = _int_attr(el, "toLane", "-1", ctx)
            index = -1
            if tl:
                index = _int_attr(el, "linkIndex", "-1", ctx)
                link = (fr, to, from_lane, to_lane)
                for attr in ("linkIndex", "linkIndex2"):
                    i = _int_attr(el, attr, "-1", ctx)
                    if i >= 0:
                        tls.links[tl][i] = link
            if fr.startswith(":"):
                continue  # internal lanes: not modelled
            conns.append((fr, to, from_lane, to_lane, tl, index, _allows_car(el.get("allow"), el.get("disallow"))))
        elif tag == "tlLogic":
            tls.add_program(net, el)
        elif tag == "junction" and el.get("type") in ("rail_signal", "rail_crossing"):
            tls.rail.add(el.get("id", ""))
    if root != "net":
        raise InputError(f"{net} <{root}>: not a SUMO network (<net>); pass a .net.xml written by netconvert/netgenerate")
    outgoing: dict[str, dict[str, list[_Conn]]] = {}
    for c in conns:
        fr, to, from_lane, to_lane = c[:4]
        ctx = f"{net} <connection from='{fr}' to='{to}'>"
        if fr in special or to in special:
            continue  # pedestrian crossings and macro connectors carry no car
        for end, eid, lane in (("from", fr, from_lane), ("to", to, to_lane)):
            e = edges.get(eid)
            if e is None:
                raise NetworkImportError(f"{ctx}: {end} edge '{eid}' is not a normal edge of the net; rebuild the net with netconvert")
            if not 0 <= lane < e.lane_count:
                raise NetworkImportError(f"{ctx}: edge '{eid}' has no lane {lane} ({e.lane_count} lanes); rebuild the net with netconvert")
        outgoing.setdefault(fr, {}).setdefault(to, []).append(c)
    return _SumoNet(edges, outgoing)


def _links(net_path: Path, net: _SumoNet, sample_factor: float) -> tuple[list[Location], dict[str, float]]:
    links: list[Location] = []
    for e in net.edges.values():
        if not e.car_lanes:
            continue
        eid = e.id
        ctx = f"{net_path} <edge id='{eid}'>"
        speed, length, n = e.car_speed_mps, e.length_m, len(e.car_lanes)
        if not (speed > 0 and math.isfinite(speed)):
            raise NetworkImportError(f"{ctx}: speed is {speed}; lane speeds must be positive (fix the network)")
        if not (length > 0 and math.isfinite(length)):
            raise NetworkImportError(f"{ctx}: length is {length}; lane lengths must be positive (fix the network)")
        cap = e.capacity
        if cap is not None:
            try:
                cap_vps = float(cap) / 3600.0
            except ValueError:
                cap_vps = math.nan
            if not (cap_vps > 0 and math.isfinite(cap_vps)):
                raise NetworkImportError(f"{ctx} <param key='capacity'>: '{cap}' is not a positive capacity in veh/h; fix the param")
        else:
            cap_vps = LANE_SATURATION_VPS * n
        links.append(Location(
            id=link_id(eid), kind="link", source_id=eid, length_m=length, lanes=float(n),
            freespeed_mps=speed, flow_capacity_vps=cap_vps * sample_factor,
            storage_veh=length * n / VEHICLE_SPACE_M * sample_factor,
            from_node=e.from_node, to_node=e.to_node,
        ))
    if not links:
        raise NetworkImportError(f"{net_path}: no edge allows passenger cars; pass a road network")
    return links, {l.source_id: l.free_flow_time_s for l in links}


def _signals(net_path: Path, tls: _RawTls) -> tuple[list[SignalPlan], dict[str, int]]:
    """The program each tls runs: the last loaded one (net, then additionals)."""
    # rail signals/crossings have no program: SUMO builds them, and they drive no car movement
    ids = list(tls.order) + sorted(t for t in tls.links if t not in tls.programs and t not in tls.rail)
    plans: list[SignalPlan] = []
    index: dict[str, int] = {}
    for tid in ids:
        progs = tls.programs.get(tid)
        if not progs:
            raise SignalProgramError(
                f"{net_path} <tlLogic id='{tid}'>: traffic light '{tid}' controls connections but no program for it is in the net "
                f"or the additional files; add its <tlLogic> (rebuild the net with netconvert or load the program file)"
            )
        if tid not in tls.links:
            if all(f != net_path for f, _ in progs):
                f, el = progs[0]
                raise SignalProgramError(
                    f"{f} <tlLogic id='{tid}'>: the net has no traffic light '{tid}' (SUMO refuses this too); "
                    f"use a tls id of {net_path} or drop the program"
                )
            continue  # a tls in the net that controls no connection: nothing to drive
        file, el = progs[-1]
        ctx = f"{file} <tlLogic id='{tid}' programID='{el.get('programID', '')}'>"
        nlinks = max(tls.links[tid]) + 1
        phases = []
        for ph in el.iter("phase"):
            state = ph.get("state", "")
            try:
                dur = float(ph.get("duration", ""))
                # a static program states no retiming bounds: keep SUMO's own minimum
                # green (netconvert's tls.min-dur) and let the cycle bound the maximum
                mind = float(ph.get("minDur", min(dur, DEFAULT_MIN_GREEN_S)))
                maxd = float(ph.get("maxDur", math.inf))
            except ValueError:
                raise SignalProgramError(f"{ctx}: a phase has no numeric duration; fix the program") from None
            if not (dur >= 0 and math.isfinite(dur)):
                raise SignalProgramError(f"{ctx}: phase duration {dur} must be a non-negative number; fix the program")
            if not (0 <= mind <= maxd and math.isfinite(mind)):  # maxDur may be inf: no bound
                raise SignalProgramError(f"{ctx} <phase>: minDur {mind} and maxDur {maxd} must be seconds with "
                                         f"0 <= minDur <= maxDur; fix the program")
            if len(state) < nlinks:
                raise SignalProgramError(
                    f"{ctx}: phase state '{state}' has {len(state)} signals but the net's connections use {nlinks} link indices; "
                    f"regenerate the program for this net"
                )
            phases.append(SignalPhase(state=state, duration_s=dur, min_dur_s=mind, max_dur_s=maxd, name=ph.get("name", "")))
        if not phases:
            raise SignalProgramError(f"{ctx}: the program has no phases; add <phase> elements")
        if sum(p.duration_s for p in phases) <= 0:
            raise SignalProgramError(f"{ctx}: the cycle time is 0 s; give the phases durations")
        cycle = sum(p.duration_s for p in phases)
        phases = [dataclasses.replace(p, max_dur_s=cycle) if math.isinf(p.max_dur_s) else p for p in phases]
        links = tuple(tls.links[tid].get(i, ("", "", -1, -1)) for i in range(nlinks))
        try:
            offset = parse_time(el.get("offset", "0"), ctx)
        except InputError as e:
            raise SignalProgramError(str(e)) from None
        index[tid] = len(plans)
        plans.append(SignalPlan(id=tid, program_id=el.get("programID", ""), offset_s=offset, phases=tuple(phases),
                                kind=el.get("type", "static"), links=links))
    return plans, index


def _movements(net: _SumoNet, kept: set[str], signals: list[SignalPlan], sig_index: dict[str, int]) -> list[RawMovement]:
    """One movement per (from edge, to edge) with a car connection between car lanes,
    in the net's edge order and, per edge, the order of its first connection."""
    out = []
    for fe, e in net.edges.items():
        if fe not in kept:
            continue
        for te, conns in net.outgoing.get(fe, {}).items():
            if te not in kept:
                continue
            to_lanes = net.edges[te].car_lanes
            usable = [c for c in conns if c[6] and c[2] in e.car_lanes and c[3] in to_lanes]
            if not usable:
                continue
            usable.sort(key=lambda c: (c[2], c[3]))
            c0 = usable[0]
            via = f"{fe}_{c0[2]}>{te}_{c0[3]}"
            sig, phases = -1, ()
            tl = next((c[4] for c in usable if c[4]), "")
            if tl and tl in sig_index:
                sig = sig_index[tl]
                idx = {c[5] for c in usable if c[4] == tl and c[5] >= 0}
                phases = tuple(k for k, p in enumerate(signals[sig].phases) if any(p.state[i] in "Gg" for i in idx if i < len(p.state)))
            out.append(RawMovement(fe, te, signal=sig, phases=phases, via=via, lanes=tuple(sorted({c[2] for c in usable}))))
    return out


# --------------------------------------------------------------------------- routing

class Router:
    """Free-flow shortest paths (travel time = length / speed) over the movement graph.

    Requests are answered origin by origin: one Dijkstra per distinct origin edge,
    stopped as soon as all destinations asked for from that origin are settled.
    """

    def __init__(self, cost: dict[str, float], movements: Sequence[RawMovement]):
        self.ids = list(cost)
        self.index = {e: i for i, e in enumerate(self.ids)}
        self.cost = [cost[e] for e in self.ids]
        self.succ: list[list[int]] = [[] for _ in self.ids]
        self.arcs: set[tuple[int, int]] = set()
        for mv in movements:
            a, b = self.index[mv.from_link], self.index[mv.to_link]
            if (a, b) not in self.arcs:
                self.arcs.add((a, b))
                self.succ[a].append(b)
        #: successors with the cost of entering them (the origin's own time is constant)
        self._adj = [[(v, self.cost[v]) for v in vs] for vs in self.succ]

    def tree(self, origin: int, targets: set[int]) -> tuple[array, bytearray]:
        """Dijkstra from ``origin`` until every target is settled: the predecessor
        array (-1: none) and the settled flags, 5 bytes per edge."""
        _, pred, done = shortest_paths(self._adj, origin, targets)
        return pred, done

    def path(self, tree: tuple[array, bytearray], origin: int, target: int) -> tuple[str, ...] | None:
        """The edge ids from ``origin`` to ``target`` (both included) in ``tree``."""
        if target == origin:
            return (self.ids[origin],)
        pred, done = tree
        if not done[target]:
            return None
        ids = self.ids
        return tuple(ids[i] for i in path_to(pred, origin, target))

    def paths(self, origin: int, targets: set[int]) -> dict[int, list[int]]:
        """Shortest path (edge indices, both ends included) to every reachable target."""
        tree = self.tree(origin, targets)
        out = {}
        for t in targets:
            p = self.path(tree, origin, t)
            if p is not None:
                out[t] = [self.index[e] for e in p]
        return out


# --------------------------------------------------------------------------- demand

@dataclass(slots=True)
class _Pending:
    """One vehicle/person before routing: an explicit route or the points (origin,
    intermediate destinations, destination) to route between.  Kept small: a
    million of them wait for routing (edge ids and types are shared strings)."""

    id: str
    file: Path
    tag: str
    depart: float
    vtype: str
    route: tuple[str, ...] | None = None
    points: tuple[str, ...] = ()


class _DemandReader:
    def __init__(self, edges: set[str], all_edges: set[str], net: Path, begin: float | None, end: float | None):
        self.edges = edges  # car edges in the model
        self.all_edges = all_edges  # every normal edge of the net
        self.net = net
        self.begin = begin
        self.end = end
        self.routes: dict[str, tuple[str, ...]] = {}
        self.vtype_class: dict[str, str] = {}
        self.vtype_dev: dict[str, float] = {}  # declared speedDev (or a normal speedFactor's)
        self.stops: dict[str, str] = {}  # stopping place id -> edge id
        self.pending: list[_Pending] = []
        self.skipped = 0
        self.driven_count = 0  # trips given the route SUMO drove (plans())
        self.flow_vehicles = 0  # departures expanded from flows so far
        #: one string object per edge id / type name, shared by all vehicles
        self._names: dict[str, str] = {e: e for e in all_edges}

    # -- element dispatch ------------------------------------------------------
    def read(self, path: Path, on_tls=None) -> None:
        """Read the demand in ``path``; ``tlLogic`` elements go to ``on_tls(path, el)``."""
        for _root, el in _top_level(path):
            tag = el.tag
            if tag == "vType":
                self._vtype(el)
            elif tag == "vTypeDistribution":
                members = [self._vtype(v) for v in el.iter("vType")]
                refs = [self.vtype_class.get(r, "passenger") for r in _split_list(el.get("vTypes", ""))]
                classes = members + refs
                self.vtype_class[el.get("id", "")] = "passenger" if not classes or any(c in CAR_CLASSES for c in classes) else classes[0]
            elif tag == "route":
                self._named_route(path, el)
            elif tag == "routeDistribution":
                self._route_distribution(path, el)
            elif tag in ("vehicle", "trip"):
                self._vehicle(path, el, el.get("id", ""), self._depart(path, el))
            elif tag == "flow":
                for vid, dep in self._repetitions(path, el):
                    self._vehicle(path, el, vid, dep)
            elif tag == "person":
                self._person(path, el, el.get("id", ""), self._depart(path, el))
            elif tag == "personFlow":
                for pid, dep in self._repetitions(path, el):
                    self._person(path, el, pid, dep)
            elif tag in _STOP_TAGS:
                lane = el.get("lane", "")
                if lane:
                    self.stops[el.get("id", "")] = lane.rsplit("_", 1)[0]
            elif tag == "tlLogic" and on_tls is not None:
                on_tls(path, el)
            # everything else (containers, polygons, detectors, edgeData, WAUTs, ...) is not demand

    def _vtype(self, el: Element) -> str:
        vc = el.get("vClass", "passenger")
        self.vtype_class[el.get("id", "")] = vc
        dev = el.get("speedDev")
        sf = el.get("speedFactor", "")
        if dev is None and sf.startswith(("norm(", "normc(")):
            parts = sf[sf.index("(") + 1:].rstrip(")").split(",")
            dev = parts[1] if len(parts) > 1 else None
        try:
            if dev is not None and math.isfinite(float(dev)) and float(dev) >= 0:
                self.vtype_dev[el.get("id", "")] = float(dev)
        except ValueError:
            pass  # SUMO itself reports a malformed speedDev when it loads the file
        return vc

    def speed_dev(self) -> float:
        """The vehicles' mean speedDev (SUMO's passenger default where undeclared)."""
        if not self.pending:
            return DEFAULT_SPEED_DEV
        return round(math.fsum(self.vtype_dev.get(p.vtype, DEFAULT_SPEED_DEV) for p in self.pending) / len(self.pending), 9)

    def _ctx(self, path: Path, tag: str, id_: str) -> str:
        return f"{path} <{tag} id='{id_}'>"

    def _route_edges(self, path: Path, el: Element, ctx: str) -> tuple[str, ...]:
        if el.get("refId"):
            ref = el.get("refId", "")
            if ref not in self.routes:
                raise DemandError(f"{ctx}: route refId '{ref}' is not defined before; define the route first")
            return self.routes[ref]
        edges = tuple(_split_list(el.get("edges", "")))
        if not edges:
            raise DemandError(f"{ctx}: a <route> without edges; give edges=\"...\"")
        return edges

    def _named_route(self, path: Path, el: Element) -> None:
        rid = el.get("id", "")
        self.routes[rid] = self._route_edges(path, el, self._ctx(path, "route", rid))

    def _route_distribution(self, path: Path, el: Element) -> tuple[str, ...]:
        did = el.get("id", "")
        ctx = self._ctx(path, "routeDistribution", did)
        best: tuple[float, tuple[str, ...]] | None = None
        for r in el.iter("route"):
            edges = self._route_edges(path, r, ctx)
            if r.get("id"):
                self.routes[r.get("id", "")] = edges
            try:
                prob = float(r.get("probability", "1"))
            except ValueError:
                raise DemandError(f"{ctx}: route probability '{r.get('probability')}' is not a number; fix it") from None
            if best is None or prob > best[0]:
                best = (prob, edges)
        for ref in _split_list(el.get("routes", "")):
            if ref not in self.routes:
                raise DemandError(f"{ctx}: route '{ref}' is not defined before; define the route first")
            if best is None:
                best = (1.0, self.routes[ref])
        if best is None:
            raise DemandError(f"{ctx}: the route distribution has no routes; add <route> elements")
        if did:
            self.routes[did] = best[1]
        return best[1]

    def _depart(self, path: Path, el: Element) -> float:
        dep = el.get("depart", "0")
        if dep in _DEPART_AT_BEGIN:
            return self.begin if self.begin is not None else 0.0
        return parse_time(dep, self._ctx(path, el.tag, el.get("id", "")))

    def _in_window(self, t: float) -> bool:
        return (self.begin is None or t >= self.begin) and (self.end is None or t < self.end)

    def _repetitions(self, path: Path, el: Element) -> Iterator[tuple[str, float]]:
        """Deterministic departures of a flow: ``(id.i, time)`` within the window."""
        fid = el.get("id", "")
        ctx = self._ctx(path, el.tag, fid)
        b = el.get("begin")
        begin = parse_time(b, ctx) if b and b not in _DEPART_AT_BEGIN else (self.begin or 0.0)
        end = parse_time(el.get("end", str(FLOW_DEFAULT_END_S)), ctx)
        number = el.get("number")
        rate_attrs = [a for a in ("period", "vehsPerHour", "personsPerHour", "probability") if el.get(a)]
        if len(rate_attrs) > 1:
            raise DemandError(f"{ctx}: give only one of {', '.join(rate_attrs)}; fix the flow")

        def num(attr: str) -> float:
            v = el.get(attr, "")
            m = re.fullmatch(r"exp\((.+)\)", v)  # period="exp(rate)": expected spacing 1/rate
            try:
                x = 1.0 / float(m.group(1)) if m else float(v)
            except (ValueError, ZeroDivisionError):
                raise DemandError(f"{ctx}: {attr}='{v}' is not a positive number; fix the flow") from None
            if not (x > 0 and math.isfinite(x)):
                raise DemandError(f"{ctx}: {attr}='{v}' must be positive; fix the flow")
            return x

        n_max: int | None = None
        if number is not None:
            try:
                n_max = int(float(number))
            except (ValueError, OverflowError):  # "nan", "inf"
                raise DemandError(f"{ctx}: number='{number}' is not an integer; fix the flow") from None
            if n_max < 0:
                raise DemandError(f"{ctx}: number='{number}' must not be negative; fix the flow")
        if rate_attrs:
            a = rate_attrs[0]
            period = {"period": lambda: num(a), "vehsPerHour": lambda: 3600.0 / num(a),
                      "personsPerHour": lambda: 3600.0 / num(a), "probability": lambda: 1.0 / min(num(a), 1.0)}[a]()
            if n_max is not None and "end" not in el.attrib:
                end = math.inf  # number + period: the flow ends after `number` vehicles
        elif n_max is not None:
            if n_max == 0:
                return
            if not math.isfinite(end) or end <= begin:
                raise DemandError(f"{ctx}: number needs an end after begin; give end=\"...\"")
            period = (end - begin) / n_max
        else:
            raise DemandError(f"{ctx}: a flow needs period, vehsPerHour, probability or number; add one")
        if self.end is not None:
            end = min(end, self.end)
        count: float = math.inf
        if math.isfinite(end):
            raw = (end - begin) / period  # inf for a period of 1e-320 or an end of 1e308
            count = 0 if raw <= 0 else (math.ceil(raw) if raw <= MAX_FLOW_VEHICLES else math.inf)
        if n_max is not None:
            count = min(count, n_max)
        if count > MAX_FLOW_VEHICLES:
            raise DemandError(f"{ctx}: the flow expands to {count:.3g} vehicles (more than {MAX_FLOW_VEHICLES:,}); "
                              f"give the scenario an end (--end) or the flow a shorter end")
        for i in range(int(count)):
            t = begin + i * period
            if t >= end:
                break
            if self._in_window(t):
                self.flow_vehicles += 1
                if self.flow_vehicles > MAX_FLOW_VEHICLES_TOTAL:
                    raise DemandError(f"{ctx}: the flows expand to more than {MAX_FLOW_VEHICLES_TOTAL:,} vehicles in all; "
                                      f"give the scenario an end (--end) or the flows shorter ends")
                yield f"{fid}.{i}", t

    # -- vehicles --------------------------------------------------------------
    def _stop_edge(self, stop: Element, ctx: str) -> str | None:
        if stop.get("edge"):
            return stop.get("edge")
        if stop.get("lane"):
            return stop.get("lane", "").rsplit("_", 1)[0]
        for a in _PLACE_ATTRS:
            if stop.get(a):
                sid = stop.get(a, "")
                if sid not in self.stops:
                    raise DemandError(f"{ctx}: {a} '{sid}' is not defined in the additional files; load the file that defines it")
                return self.stops[sid]
        return None

    def _vehicle(self, path: Path, el: Element, vid: str, depart: float) -> None:
        tag = el.tag
        ctx = self._ctx(path, tag, vid)
        vtype = el.get("type", "")
        if self.vtype_class.get(vtype, "passenger") not in CAR_CLASSES:
            self.skipped += 1
            return
        if not self._in_window(depart):
            return
        route: tuple[str, ...] | None = None
        if el.get("route"):
            rid = el.get("route", "")
            if rid not in self.routes:
                raise DemandError(f"{ctx}: route '{rid}' is not defined before this {tag}; define the <route> first")
            route = self.routes[rid]
        else:
            for child in el:
                if child.tag == "route":
                    route = self._route_edges(path, child, ctx)
                elif child.tag == "routeDistribution":
                    route = self._route_distribution(path, child)
        if route is not None:
            self.pending.append(_Pending(vid, path, tag, depart, self._name(vtype), route=route))
            return
        if any(el.get(a) for a in ("fromJunction", "toJunction", "fromTaz", "toTaz", "fromXY", "toXY", "fromLonLat", "toLonLat")):
            raise DemandError(f"{ctx}: junction/TAZ/coordinate origins are not supported; route the demand with duarouter first")
        mid = _split_list(el.get("via", "")) + [s for s in (self._stop_edge(c, ctx) for c in el if c.tag == "stop") if s]
        start, dest = el.get("from"), el.get("to")
        if not start and mid:
            start = mid.pop(0)  # a trip defined by its stops starts at the first
        if not dest and mid:
            dest = mid.pop()
        if not start:
            raise DemandError(f"{ctx}: no route, from/to or stops; give the {tag} a route or from and to")
        points = (start, *mid, dest or start)
        self.pending.append(_Pending(vid, path, tag, depart, self._name(vtype), points=tuple(map(self._name, points))))

    def _person(self, path: Path, el: Element, pid: str, depart: float) -> None:
        tag = el.tag
        ctx = self._ctx(path, tag, pid)
        if not self._in_window(depart):
            return
        pos: str | None = None  # the edge the person is on
        car_points: list[str] = []
        for st in el:
            if st.tag == "stop":
                pos = self._stop_edge(st, ctx) or pos
            elif st.tag in ("walk", "personTrip", "ride"):
                start = st.get("from") or (st.get("edges", "").split() or [None])[0] or pos
                dest = st.get("to") or (st.get("edges", "").split() or [None])[-1]
                if not dest:
                    dest = self._stop_edge(st, ctx)
                if st.tag in ("personTrip", "ride"):
                    if not start or not dest:
                        raise DemandError(f"{ctx}: a <{st.tag}> whose origin or destination edge is unknown; give from/to")
                    if not car_points or car_points[-1] != start:
                        car_points.append(start)
                    car_points.append(dest)
                pos = dest or pos
        if not car_points:
            self.skipped += 1  # walk-only (pedestrian) or stop-only person
            return
        points = [p for i, p in enumerate(car_points) if i == 0 or p != car_points[i - 1]]
        if len(points) == 1:
            points = points * 2
        self.pending.append(_Pending(pid, path, tag, depart, "", points=tuple(map(self._name, points))))

    def _name(self, s: str) -> str:
        return self._names.setdefault(s, s)

    # -- resolution ------------------------------------------------------------
    def _check_edge(self, p: _Pending, e: str) -> None:
        if e not in self.edges:
            if e in self.all_edges:
                raise DemandError(f"{self._ctx(p.file, p.tag, p.id)}: edge '{e}' does not allow passenger cars in {self.net}; "
                                  f"the model holds car edges only, change the route")
            raise DemandError(f"{self._ctx(p.file, p.tag, p.id)}: unknown edge '{e}' (not in {self.net}); use edge ids from the network")

    def unrouted(self) -> bool:
        """Whether any trip needs routing; checks every edge first, so a bad one is the
        demand's error, not SUMO's."""
        for p in self.pending:
            for e in (p.route or ()) + p.points:
                self._check_edge(p, e)
        return any(p.route is None for p in self.pending)

    def _driven(self, p: _Pending, route: tuple[str, ...] | None, router: Router) -> tuple[str, ...] | None:
        """SUMO's route for trip ``p`` if it passes the trip's points in order over
        the model's car connections, else None (routed at free flow)."""
        if not route or route[0] != p.points[0] or route[-1] != p.points[-1] or any(e not in self.edges for e in route):
            return None
        index, arcs, k = router.index, router.arcs, 1
        for a, b in zip(route, route[1:]):
            if (index[a], index[b]) not in arcs:
                return None
        for e in route:  # via edges and stops, in order
            if k < len(p.points) - 1 and e == p.points[k]:
                k += 1
        return tuple(map(self._name, route)) if k >= len(p.points) - 1 else None

    def _flows_aligned(self, driven: dict[str, tuple[str, ...]]) -> dict[str, tuple[str, ...]]:
        """``driven`` by this reader's vehicle ids: a flow's k-th vehicle takes the route
        of the k-th vehicle SUMO made of it.  SUMO numbers a flow's vehicles from the
        first inside the simulated window, this reader from the flow's begin."""
        theirs: dict[str, list[tuple[int, str]]] = defaultdict(list)
        for vid in driven:
            fid, _, i = vid.rpartition(".")
            if fid and i.isdigit():
                theirs[fid].append((int(i), vid))
        ours: dict[str, list[tuple[int, str]]] = defaultdict(list)
        for p in self.pending:
            if p.tag == "flow" and p.route is None:
                fid, _, i = p.id.rpartition(".")
                ours[fid].append((int(i), p.id))
        out = dict(driven)
        for fid, mine in ours.items():
            mine.sort()
            got = sorted(theirs.get(fid, ()))
            for (_, pid), (_, vid) in zip(mine, got):
                out[pid] = driven[vid]
            for _, pid in mine[len(got):]:
                out.pop(pid, None)
        return out

    def plans(self, router: Router, driven: dict[str, tuple[str, ...]] | None = None) -> Iterator[RawPlan]:
        """The routed plans, in demand order, one at a time (the model is built while
        they are made, so no list of them exists).  ``driven``: the routes SUMO drove
        (by vehicle id), taken for the trips they fit (``driven_count`` counts them).
        The other trips are routed origin by origin; what is kept per origin is the
        paths to its destinations (a tuple shared by every trip with that origin and
        destination) or, when those would take more room, its shortest-path tree (5
        bytes per edge)."""
        requests: dict[int, set[int]] = defaultdict(set)
        index = router.index
        driven = self._flows_aligned(driven or {})
        taken: dict[int, tuple[str, ...]] = {}
        for i, p in enumerate(self.pending):
            if p.route is not None:
                for e in p.route:
                    self._check_edge(p, e)
            for e in p.points:
                self._check_edge(p, e)
            if p.route is None and p.tag != "person":
                route = self._driven(p, driven.get(p.id), router)
                if route is not None:
                    taken[i] = route
                    continue
            for a, b in zip(p.points, p.points[1:]):
                requests[index[a]].add(index[b])
        n = len(router.ids)
        routes: dict[int, dict[int, tuple[str, ...] | None] | tuple[array, bytearray]] = {}
        for o in sorted(requests):
            tree = router.tree(o, requests[o])
            found: dict[int, tuple[str, ...] | None] = {}
            size = 0
            for t in requests[o]:
                found[t] = path = router.path(tree, o, t)
                size += 100 + 8 * len(path or ())
                if size > 5 * n:
                    routes[o] = tree
                    break
            else:
                routes[o] = found
        self.driven_count = len(taken)
        pending, self.pending = self.pending, []
        for i, p in enumerate(pending):
            pending[i] = None  # type: ignore[call-overload]  # the model holds it from here on
            if i in taken:
                route = taken.pop(i)
            elif p.route is not None:
                route = p.route
                for a, b in zip(route, route[1:]):
                    if (index[a], index[b]) not in router.arcs:
                        raise DemandError(f"{self._ctx(p.file, p.tag, p.id)}: route goes {a} -> {b}, which {self.net} does not "
                                          f"connect for cars; fix the route")
            else:
                route = ()
                for a, b in zip(p.points, p.points[1:]):
                    o, t = index[a], index[b]
                    r = routes[o]
                    path = r.get(t) if isinstance(r, dict) else router.path(r, o, t)
                    if path is None:
                        raise DemandError(f"{self._ctx(p.file, p.tag, p.id)}: no path from edge '{a}' to edge '{b}' "
                                          f"(disconnected origin and destination); check the network's connections or the trip")
                    route = path if not route else route + path[1:]
            yield RawPlan(
                id=p.id,
                activities=(RawActivity("origin", route[0], end_s=p.depart), RawActivity("destination", route[-1])),
                legs=(RawLeg("car", p.depart, route),),
                vtype=p.vtype,
            )


# --------------------------------------------------------------------------- entry point

def resolve_scenario(source: Path, routes: Sequence[Path] = ()) -> SumoConfig:
    """The scenario files for ``source`` (a .sumocfg or a .net.xml[.gz]) and ``routes``."""
    source = Path(source)
    tag = next((el.tag for ev, el in iter_elements(source) if ev == "start"), "")
    if tag in ("configuration", "sumoConfiguration"):
        sc = read_sumocfg(source)
        if routes:
            sc.route_files = [Path(r) for r in routes]
    elif tag == "net":
        sc = SumoConfig(config=None, net=source, route_files=[Path(r) for r in routes], additional_files=[])
    else:
        raise InputError(f"{source} <{tag}>: not a SUMO <net> or configuration; pass a .sumocfg or .net.xml[.gz]")
    for r in sc.route_files:
        if not is_file(r):
            raise InputError(f"{r}: route file not found; check the path")
    return sc


def import_sumo(
    source: Path,
    routes: list[Path],
    *,
    begin_s: float | None = None,
    end_s: float | None = None,
    step_s: float = 60.0,
    sample_factor: float | None = None,
    route_choice: str = "destination",
    trip_routing: str = "sumo",
    routing_cache: dict | None = None,
) -> Model:
    """Read a SUMO scenario (see the module docstring for what is modelled how);
    ``sample_factor`` None is 1 (SUMO scenarios carry no sample share).

    ``trip_routing``: "sumo" gives trips the routes SUMO drives (one run of the
    scenario), "free-flow" the free-flow shortest paths; ``routing_cache`` keeps that
    run's routes for a second import of the same scenario and window."""
    if trip_routing not in TRIP_ROUTINGS:
        raise ConfigError(f"--trip-routing {trip_routing}: use one of {', '.join(TRIP_ROUTINGS)}")
    if not (step_s > 0 and math.isfinite(step_s)):
        raise ConfigError(f"--step {step_s}: the time step must be positive seconds")
    check_sample_factor(sample_factor)
    sample_factor = 1.0 if sample_factor is None else sample_factor
    sc = resolve_scenario(Path(source), routes)
    begin = begin_s if begin_s is not None else sc.begin_s
    end = end_s if end_s is not None else sc.end_s
    if begin is None:
        begin = 0.0
    if end is not None and end <= begin:
        msg = f"{source}: end {end:g} s is not after begin {begin:g} s; fix "
        if begin_s is not None or end_s is not None:
            raise ConfigError(msg + "--begin/--end")
        raise InputError(msg + "<begin>/<end> in the .sumocfg")

    tls = _RawTls()
    net = _read_net(sc.net, tls)
    links, cost = _links(sc.net, net, sample_factor)
    kept = set(cost)
    all_edges = set(net.edges)
    reader = _DemandReader(kept, all_edges, sc.net, begin, end)
    for add in sc.additional_files:  # SUMO loads them after the net, before the routes
        reader.read(add, on_tls=tls.add_program)
    signals, sig_index = _signals(sc.net, tls)
    movements = _movements(net, kept, signals, sig_index)
    del net
    if not sc.route_files and not reader.pending:
        raise DemandError(f"{source}: no route files; pass --routes (or name route-files in the .sumocfg)")
    for r in sc.route_files:
        reader.read(r)
    demand_files = [str(p) for p in (sc.route_files or sc.additional_files)]
    if not reader.pending:
        window = f"within [{begin:g}, {end:g}) s" if end is not None else f"at or after {begin:g} s"
        raise DemandError(
            f"{', '.join(demand_files)}: no car vehicles, trips, flows or persons depart {window}"
            f"{f' ({reader.skipped} non-car skipped)' if reader.skipped else ''}; add demand or widen --begin/--end"
        )
    if end is None:
        end = max(p.depart for p in reader.pending) + DEFAULT_TAIL_S
    driven = None
    if trip_routing == "sumo" and reader.unrouted():
        from dedp_sumo.importers.sumo_routing import driven_routes

        key = (str(sc.config), str(sc.net), tuple(map(str, sc.route_files)), begin, end)
        cache = {} if routing_cache is None else routing_cache
        if key not in cache:
            cache[key] = driven_routes(sc, begin, end)
        driven = cache[key]
    plans = reader.plans(Router(cost, movements), driven)
    steps = max(1, math.ceil((end - begin) / step_s - 1e-9))
    files = ([str(sc.config)] if sc.config else []) + [str(sc.net)] + [str(p) for p in sc.route_files] + [str(p) for p in sc.additional_files]
    model = build_model(
        name=Path(source).name.split(".")[0],
        source_format="sumo",
        source_files=files,
        links=links,
        movements=movements,
        plans=plans,
        signals=signals,
        time=TimeGrid(begin_s=begin, step_s=step_s, steps=steps),
        scoring=Scoring(),
        origin=", ".join(demand_files),
        sample_factor=sample_factor,
        speed_dev=reader.speed_dev(),
        sumo_config=str(sc.config.resolve()) if sc.config else "",
        route_choice=route_choice,
    )
    return dataclasses.replace(model, driven_routes=reader.driven_count)

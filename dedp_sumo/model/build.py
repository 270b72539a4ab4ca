"""Assemble a :class:`Model` from what an importer read.

Both importers reduce their formats to the same raw pieces (links, allowed
link-to-link movements, signal plans and plans whose routes list the links actually
traversed); this module turns them into facilities, events, demand splits, diverges
and departure controls, so the two importers cannot drift apart.
"""
from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import dataclass, replace
import math
from typing import Iterable, Sequence

from dedp_sumo.errors import ConfigError, DemandError, NetworkImportError
from dedp_sumo.model.graph import diverges as _diverges
from dedp_sumo.model.core import (
    Activity,
    Agent,
    DepartureControl,
    Event,
    Leg,
    Location,
    Model,
    Scoring,
    SignalPlan,
    TimeGrid,
)

#: build_model's route_choice values
ROUTE_CHOICES = ("destination", "any")
MANY_DESTINATIONS = -1


#: SUMO's speedDev of a passenger car, which validate's replays drive (MATSim scenarios
#: included): the spread of the vehicles' desired speeds around the limit
DEFAULT_SPEED_DEV = 0.1


@dataclass(frozen=True)
class RawMovement:
    """A permitted link-to-link move (SUMO connection or MATSim node turn)."""

    from_link: str
    to_link: str
    signal: int = -1
    phases: tuple[int, ...] = ()
    via: str = ""
    lanes: tuple[int, ...] = ()  # the from link's lanes that serve it (SUMO connections)


@dataclass(frozen=True)
class RawActivity:
    type: str
    link: str
    end_s: float | None = None
    dur_s: float | None = None


@dataclass(frozen=True)
class RawLeg:
    """``route`` lists the links traversed, from the first link entered to the link
    the traveller arrives from (MATSim: start link excluded, end link included;
    SUMO: departure and arrival edges both included)."""

    mode: str
    dep_s: float | None
    route: tuple[str, ...]


@dataclass(frozen=True)
class RawPlan:
    id: str
    activities: tuple[RawActivity, ...]
    legs: tuple[RawLeg, ...]
    vtype: str = ""


def facility_id(activity_type: str, link: str) -> str:
    return f"fac:{activity_type}@{link}"


def check_sample_factor(sample_factor: float | None) -> None:
    """``--sample-factor``: None (the scenario's own) or a positive number."""
    if sample_factor is not None and not (sample_factor > 0 and math.isfinite(sample_factor)):
        raise ConfigError(f"--sample-factor {sample_factor}: the sample factor must be a positive number (e.g. 0.2)")


def build_model(
    *,
    name: str,
    source_format: str,
    source_files: Sequence[str],
    links: Sequence[Location],
    movements: Iterable[RawMovement],
    plans: Iterable[RawPlan],
    signals: Sequence[SignalPlan],
    time: TimeGrid,
    scoring: Scoring,
    origin: str = "",
    sample_factor: float = 1.0,
    speed_dev: float = DEFAULT_SPEED_DEV,
    sumo_config: str = "",
    allow_empty_demand: bool = False,
    route_choice: str = "destination",
) -> Model:
    """Build the model; ``origin`` names the demand file for error messages.

    ``allow_empty_demand`` admits a network-only model (no agents), e.g. a MATSim
    network imported without plans; otherwise empty demand is a :class:`DemandError`.

    ``route_choice`` says which locations become diverges (controllable splits):
    ``"destination"`` (default) only those whose through traffic is bound for one
    facility, ``"any"`` every location with alternatives that still reach all the
    facilities its traffic is bound for (the paper's aggregate splits; see
    :func:`dedp_sumo.model.graph.diverges`).
    """
    if route_choice not in ROUTE_CHOICES:
        raise ConfigError(f"--route-choice {route_choice}: use one of {', '.join(ROUTE_CHOICES)}")
    # raw pieces name links by their source ids (SUMO edge / MATSim link ids)
    link_index = {l.source_id: i for i, l in enumerate(links)}
    if len(link_index) != len(links):
        raise NetworkImportError(f"{source_files[0] if source_files else name}: duplicate link/edge ids; make ids unique")
    for l in links:
        _check_link(l, source_files[0] if source_files else name)
    locations: list[Location] = list(links)
    loc_index = {l.id: i for i, l in enumerate(links)}

    succ: dict[int, dict[int, RawMovement]] = defaultdict(dict)
    for mv in movements:
        a, b = link_index.get(mv.from_link), link_index.get(mv.to_link)
        if a is None or b is None:
            continue  # a connection to an edge the model drops (e.g. internal or non-car)
        succ[a].setdefault(b, mv)

    def fac(activity_type: str, link: str, where: str) -> int:
        if link not in link_index:
            raise DemandError(f"{where}: unknown link/edge id '{link}'; use an id from the network")
        fid = facility_id(activity_type, link)
        if fid not in loc_index:
            loc_index[fid] = len(locations)
            locations.append(Location(id=fid, kind="facility", source_id=link, activity=activity_type))
        return loc_index[fid]

    agents: list[Agent] = []
    # a million agents share few groups and untimed activities: one object each
    shared: dict[object, object] = {}
    # traversal counts: (location, next location) -> vehicles, from the demand's routes
    transitions: Counter[tuple[int, int]] = Counter()
    # the destination facility of the traffic that leaves each location for a link
    # (MANY_DESTINATIONS once there are two): only one-destination splits are safe
    bound_for: dict[int, int] = {}
    for plan in plans:
        where = f"{origin} <person/vehicle id='{plan.id}'>"
        if len(plan.activities) < 2 or len(plan.legs) != len(plan.activities) - 1:
            raise DemandError(f"{where}: a plan needs activities separated by legs; fix the plan")
        acts = [Activity(a.type, fac(a.type, a.link, where), a.end_s, a.dur_s) for a in plan.activities]
        acts = [shared.setdefault(a, a) if a.end_s is None and a.dur_s is None else a for a in acts]
        legs = []
        for i, leg in enumerate(plan.legs):
            route = []
            for lid in leg.route:
                if lid not in link_index:
                    raise DemandError(f"{where}: route uses unknown link/edge id '{lid}'; use ids from the network")
                route.append(link_index[lid])
            for u, v in zip(route, route[1:]):
                if v not in succ.get(u, {}):
                    raise DemandError(
                        f"{where}: route goes {locations[u].source_id} -> {locations[v].source_id}, which the network does not connect; reroute the plan"
                    )
            src, dst = acts[i].facility, acts[i + 1].facility
            chain = [src, *route, dst]
            if not route and src != dst and plan.activities[i].link != plan.activities[i + 1].link:
                raise DemandError(
                    f"{where}: leg {i} from link {plan.activities[i].link} to {plan.activities[i+1].link} has an empty route; give the route"
                )
            for u, v in zip(chain, chain[1:]):
                if u != v:
                    transitions[(u, v)] += 1
            for u in chain[:-2]:  # where the leg still chooses its next link
                if bound_for.setdefault(u, dst) != dst:
                    bound_for[u] = MANY_DESTINATIONS
            legs.append(Leg(leg.mode, leg.dep_s, tuple(route)))
        group = ">".join(locations[a.facility].id for a in acts)
        group = shared.setdefault(group, group)
        agents.append(Agent(plan.id, group, tuple(acts), tuple(legs), plan.vtype))
    if not agents and not allow_empty_demand:
        raise DemandError(f"{origin or name}: the demand is empty (no persons, vehicles, trips or flows); add demand")

    # events: every permitted movement, plus the departures and arrivals the demand uses
    events: list[Event] = []
    out_total: Counter[int] = Counter()
    for (u, v), n in transitions.items():
        out_total[u] += n
    for a in sorted(succ):
        for b, mv in succ[a].items():
            events.append(Event(a, b, "move", 0.0, signal=mv.signal, phases=mv.phases, via=mv.via, lanes=mv.lanes))
    depart_pairs = set()
    for (u, v) in sorted(transitions):
        if locations[u].kind == "facility" and locations[v].kind == "link":
            depart_pairs.add((u, v))
            # MATSim: a traveller starts at the end of the activity's link, so every
            # successor of that link is a possible first link (route choice at home)
            home = link_index[locations[u].source_id]
            if v != home and v in succ.get(home, {}):
                depart_pairs.update((u, w) for w in succ[home])
    for u, v in sorted(depart_pairs):
        events.append(Event(u, v, "depart", 0.0))
    for (u, v) in sorted(transitions):
        ku, kv = locations[u].kind, locations[v].kind
        if ku == "facility" and kv == "link":
            continue
        elif ku == "link" and kv == "facility":
            events.append(Event(u, v, "arrive", 0.0))
        elif ku == "facility" and kv == "facility":
            events.append(Event(u, v, "transfer", 0.0))
    events = _with_demand_splits(events, transitions, out_total)
    departures, events = _departure_controls(locations, events, agents)
    diverges, events = _diverges(locations, events, transitions,
                                 one_destination=(lambda u: bound_for.get(u) != MANY_DESTINATIONS) if route_choice == "destination" else None)
    return Model(
        name=name,
        source_format=source_format,
        source_files=tuple(source_files),
        locations=tuple(locations),
        events=tuple(events),
        departures=tuple(departures),
        diverges=tuple(diverges),
        signals=tuple(signals),
        agents=tuple(agents),
        time=time,
        scoring=scoring,
        sample_factor=sample_factor,
        speed_dev=speed_dev,
        sumo_config=sumo_config,
    )


def _check_link(l: Location, file: str) -> None:
    for attr in ("length_m", "freespeed_mps", "flow_capacity_vps", "lanes"):
        v = getattr(l, attr)
        if not (v > 0):
            raise NetworkImportError(
                f"{file} <link/edge id='{l.source_id}'>: {attr.replace('_', ' ')} is {v}; it must be positive (fix the network)"
            )


def _with_demand_splits(events: list[Event], transitions: Counter, out_total: Counter) -> list[Event]:
    """Turning/exit fractions from the demand; unused locations split evenly."""
    by_src: dict[int, list[int]] = defaultdict(list)
    for i, e in enumerate(events):
        by_src[e.src].append(i)
    out = list(events)
    for src, idx in by_src.items():
        total = out_total.get(src, 0)
        for i in idx:
            e = events[i]
            share = transitions.get((e.src, e.dst), 0) / total if total else (1.0 / len(idx) if e.kind == "move" else 0.0)
            out[i] = replace(e, split=share)
    return out


def _departure_controls(locations, events, agents):
    counts: Counter[int] = Counter()
    groups: dict[int, str] = {}
    for ag in agents:
        for a in ag.activities[:-1]:
            counts[a.facility] += 1
            groups.setdefault(a.facility, ag.group)
    controls = []
    index = {}
    for f in sorted(counts):
        index[f] = len(controls)
        controls.append(DepartureControl(facility=f, group=locations[f].id, agents=counts[f]))
    out = [replace(e, departure=index[e.src]) if e.kind in ("depart", "transfer") else e for e in events]
    return controls, out

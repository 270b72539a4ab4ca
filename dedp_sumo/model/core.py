"""The location-event model of a DEDP (Yang, Liu & Dong 2019, section 3.1).

State: the population count at every :class:`Location` (facilities and road links).
Events: one individual moves ``src -> dst`` (:class:`Event`), with the rate law of
:mod:`dedp_sumo.model.rates`.  Controls act on event rates: departure rates of
facilities (:class:`DepartureControl`), splits at diverges (:class:`Diverge`) and
green shares of signal phases (:class:`SignalPlan`).

Indices: every cross-reference is an integer index into ``Model.locations`` /
``Model.events`` / ... so that the model maps directly onto tensors.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

#: MATSim's default space one vehicle takes in a jam (m per vehicle and lane).
VEHICLE_SPACE_M = 7.5


@dataclass(frozen=True)
class Location:
    """A facility (activity place) or a road link.

    Link quantities are per link (all lanes together): ``flow_capacity_vps`` is the
    maximum outflow in vehicles per second, ``storage_veh`` the vehicles it holds in a
    jam.  Facilities have infinite capacity and storage; ``activity`` names the
    activity type performed there and ``source_id`` the link/edge it is attached to.
    """

    id: str
    kind: str  # "link" | "facility"
    source_id: str
    length_m: float = 0.0
    lanes: float = 0.0
    freespeed_mps: float = 0.0
    flow_capacity_vps: float = math.inf
    storage_veh: float = math.inf
    activity: str = ""
    from_node: str = ""
    to_node: str = ""

    @property
    def is_link(self) -> bool:
        return self.kind == "link"

    @property
    def free_flow_time_s(self) -> float:
        return self.length_m / self.freespeed_mps if self.is_link else 0.0


@dataclass(frozen=True)
class Event:
    """One individual moves ``src -> dst`` (location indices).

    ``kind`` is "depart" (facility -> link), "move" (link -> link) or "arrive"
    (link -> facility).  ``split`` is the share of ``src``'s sending flow that takes this
    event under the scenario's own demand (turning fraction / exit fraction).
    ``departure`` indexes ``Model.departures`` (departure events only), ``diverge``
    indexes ``Model.diverges`` when the split is controllable, ``signal`` indexes
    ``Model.signals`` and ``phases`` lists the phase indices (within that signal's
    program) that give this movement green.
    """

    src: int
    dst: int
    kind: str
    split: float = 1.0
    departure: int = -1
    diverge: int = -1
    signal: int = -1
    phases: tuple[int, ...] = ()
    via: str = ""  # SUMO connection "fromEdge_lane>toEdge_lane" or MATSim node id
    #: the source link's lanes that serve this move (SUMO connections; empty: unknown),
    #: which the movements sharing them share at a signal (inference/compiled.py)
    lanes: tuple[int, ...] = ()


@dataclass(frozen=True)
class DepartureControl:
    """The rate (per individual and second) at which people leave ``facility``."""

    facility: int
    group: str
    agents: int


@dataclass(frozen=True)
class Diverge:
    """A location whose sending flow splits over several events (route choice)."""

    location: int
    events: tuple[int, ...]


@dataclass(frozen=True)
class SignalPhase:
    """One phase of a SUMO tlLogic (``state`` uses SUMO's letters)."""

    state: str
    duration_s: float
    min_dur_s: float
    max_dur_s: float
    name: str = ""

    @property
    def is_green(self) -> bool:
        """A phase whose time is controllable: it shows green and no yellow/red-yellow."""
        return any(c in "Gg" for c in self.state) and not any(c in "yYu" for c in self.state)


@dataclass(frozen=True)
class SignalPlan:
    """A traffic light's program: the phases, in order, that the scenario runs."""

    id: str
    program_id: str
    offset_s: float
    phases: tuple[SignalPhase, ...]
    kind: str = "static"
    #: for every controlled link index of the tls: (from_edge, to_edge, from_lane, to_lane)
    links: tuple[tuple[str, str, int, int], ...] = ()

    @property
    def cycle_s(self) -> float:
        return sum(p.duration_s for p in self.phases)

    @property
    def green_phases(self) -> tuple[int, ...]:
        return tuple(i for i, p in enumerate(self.phases) if p.is_green)

    @property
    def fixed_time_s(self) -> float:
        """Yellow, red-yellow and all-red time: kept as the program has it."""
        return sum(p.duration_s for i, p in enumerate(self.phases) if not p.is_green)


@dataclass(frozen=True)
class Activity:
    """One activity of a plan.  Times are seconds since midnight; None when absent."""

    type: str
    facility: int
    end_s: float | None = None
    dur_s: float | None = None


@dataclass(frozen=True)
class Leg:
    """The trip between two activities; ``route`` lists link location indices."""

    mode: str
    dep_s: float | None
    route: tuple[int, ...]


@dataclass(frozen=True)
class Agent:
    """One individual (MATSim person, or SUMO vehicle/trip/person) with its plan.

    A SUMO trip becomes an agent with two activities: an origin facility left at
    ``depart`` and a destination facility.  ``group`` gathers agents whose plans share
    the same sequence of facilities (the departure-control unit).
    """

    id: str
    group: str
    activities: tuple[Activity, ...]
    legs: tuple[Leg, ...]
    vtype: str = ""


@dataclass(frozen=True)
class ActivityParams:
    """MATSim's per-activity scoring parameters (seconds since midnight)."""

    type: str
    typical_duration_s: float
    opening_s: float | None = None
    closing_s: float | None = None
    latest_start_s: float | None = None
    earliest_end_s: float | None = None
    minimal_duration_s: float | None = None
    priority: float = 1.0


@dataclass(frozen=True)
class Scoring:
    """Charypar-Nagel scoring with MATSim's defaults (utils per hour)."""

    performing: float = 6.0
    traveling: float = -6.0
    late_arrival: float = -18.0
    early_departure: float = 0.0
    waiting: float = 0.0
    activities: tuple[ActivityParams, ...] = ()

    def params(self, activity_type: str) -> ActivityParams:
        for a in self.activities:
            if a.type == activity_type:
                return a
        # MATSim refuses unknown types; we fall back to a 12 h typical duration so that
        # trip-only SUMO demand (activities "origin"/"destination") still scores.
        return ActivityParams(type=activity_type, typical_duration_s=12 * 3600.0)


#: model travel time (one step per link crossed) against free flow above which the
#: model warns (Model.resolution_warning)
RESOLUTION_RATIO = 2.0
#: a link's free-flow time short of a whole number of steps by less than this share of a
#: step takes that whole number of steps (model/cells.py: a link 2.98 steps long gets 3
#: cells that move every step, 0.7% too slow, not 2 that hold a third back each step)
WHOLE_STEP_TOL = 0.05
#: the steps ``--step auto`` chooses from (s): each divides a minute, so step ends fall
#: on whole minutes, as SUMO's and MATSim's outputs are usually binned
STEP_LADDER = (60.0, 30.0, 20.0, 15.0, 10.0, 6.0, 5.0, 4.0, 3.0, 2.0, 1.0)


@dataclass(frozen=True)
class TimeGrid:
    """``steps`` steps of ``step_s`` seconds from ``begin_s``; marginals live at step ends."""

    begin_s: float = 0.0
    step_s: float = 60.0
    steps: int = 1440

    @property
    def end_s(self) -> float:
        return self.begin_s + self.step_s * self.steps


@dataclass(frozen=True)
class Model:
    """A complete DEDP: locations, events, controls, demand, scoring and time grid."""

    name: str
    source_format: str  # "sumo" | "matsim"
    source_files: tuple[str, ...]
    locations: tuple[Location, ...]
    events: tuple[Event, ...]
    departures: tuple[DepartureControl, ...]
    diverges: tuple[Diverge, ...]
    signals: tuple[SignalPlan, ...]
    agents: tuple[Agent, ...]
    time: TimeGrid
    scoring: Scoring = field(default_factory=Scoring)
    #: each modelled individual stands for 1/sample_factor vehicles (MATSim's
    #: flow/storageCapacityFactor): capacities are multiplied by it.
    sample_factor: float = 1.0
    #: optional path (relative to the model file) of the SUMO scenario used for replay
    sumo_config: str = ""
    #: links move vehicles as chains of cells (model/cells.py): a cell's vehicles leave
    #: within a step at free flow with probability min(1, dt / t_ff), a memoryless
    #: link's with 1 - exp(-dt / t_ff)
    road_cells: bool = False
    #: this model is the cells of a user's model (model/cells.py), what the inference runs on
    cell_model: bool = False
    #: the spread of the vehicles' desired speeds (SUMO's vType speedDev: 0.1 for cars),
    #: which spreads a platoon's travel times along a chain of cells (model/cells.py)
    speed_dev: float = 0.0
    #: trips that take the route SUMO drove them on when the scenario was imported
    #: (importers/sumo_routing.py); the others follow free-flow shortest paths
    driven_routes: int = 0

    @property
    def road_links(self) -> tuple[int, ...]:
        return tuple(i for i, l in enumerate(self.locations) if l.is_link)

    @property
    def facilities(self) -> tuple[int, ...]:
        return tuple(i for i, l in enumerate(self.locations) if not l.is_link)

    def location_index(self) -> dict[str, int]:
        return {l.id: i for i, l in enumerate(self.locations)}

    def step_resolution(self) -> dict:
        """How the time step resolves travel on the demand's own routes.

        Arrivals at a location can leave it from the next step on, so in the model a
        leg takes at least one step per link it crosses (per cell, model/cells.py),
        however short the links.  Where links take much less than a step at free flow,
        the model's travel times are too long (and its congestion is wrong) whatever
        the policy."""
        dt = self.time.step_s
        links = [self.locations[i] for i in self.road_links]
        legs = [leg.route for ag in self.agents for leg in ag.legs if leg.route]
        tff = np.array([l.free_flow_time_s for l in self.locations])
        # a leg's runs of links in one chain (model/cells.py), each crossed as one
        # stretch: [free-flow s] per stretch, and which leg it belongs to
        chain_of = np.arange(len(self.locations))
        if self.road_cells:
            from dedp_sumo.model.cells import chains

            for k, ch in enumerate(chains(self)):
                chain_of[ch] = len(self.locations) + k
        stretch_s, stretch_leg = [], []
        for j, r in enumerate(legs):
            for i, link in enumerate(r):
                if i and chain_of[link] == chain_of[r[i - 1]]:
                    stretch_s[-1] += tff[link]
                else:
                    stretch_s.append(float(tff[link]))
                    stretch_leg.append(j)
        stretch_s, stretch_leg = np.array(stretch_s), np.array(stretch_leg, dtype=np.int64)

        def model_min_s(step: float) -> float:
            """Mean over legs of the fewest steps the model needs, in seconds."""
            if not legs:
                return 0.0
            n = np.maximum(1, np.floor(stretch_s / step + WHOLE_STEP_TOL)) if self.road_cells else np.ones(len(stretch_s))
            return float(np.bincount(stretch_leg, weights=n, minlength=len(legs)).mean() * step)

        mean = lambda xs: float(sum(xs) / len(xs)) if xs else 0.0
        ff = mean([float(tff[list(r)].sum()) for r in legs])
        floor = self.signal_step_floor()
        allowed = [s for s in STEP_LADDER if s >= floor - 1e-9] or [STEP_LADDER[0]]
        fits = [s for s in allowed if ff > 0 and model_min_s(s) <= RESOLUTION_RATIO * ff + 1e-9]
        return {
            "links_shorter_than_step": sum(1 for l in links if l.free_flow_time_s < dt),
            "leg_links_mean": mean([len(r) for r in legs]),
            "leg_free_flow_s_mean": ff,
            "leg_model_min_s_mean": model_min_s(dt),
            "signal_step_floor_s": floor,
            "resolving_step_s": STEP_LADDER[0] if ff <= 0 else (fits[0] if fits else allowed[-1]),
        }

    def signal_step_floor(self) -> float:
        """The shortest step at which every signalised approach's lane passes at least one
        model individual per step: below it a queue at a light is served at random (the
        head leaves with probability Q dt), and the model queues far more than SUMO
        (benchmarks/README.md, signal_queue.json).  0 without signals."""
        approaches = {e.src for e in self.events if e.kind == "move" and e.signal >= 0}
        per_lane = [self.locations[i].lanes / self.locations[i].flow_capacity_vps for i in approaches
                    if self.locations[i].flow_capacity_vps > 0 and math.isfinite(self.locations[i].flow_capacity_vps)
                    and self.locations[i].lanes > 0]
        return max(per_lane, default=0.0)

    def resolution_warning(self) -> str | None:
        """One line when the time step is too coarse for the links the demand uses
        (the model's minimum travel more than RESOLUTION_RATIO times free flow), or too
        fine for the lanes at traffic lights (:meth:`signal_step_floor`)."""
        r = self.step_resolution()
        ff, lo = r["leg_free_flow_s_mean"], r["leg_model_min_s_mean"]
        floor = r["signal_step_floor_s"]
        if self.time.step_s < floor - 1e-9:
            return (f"warning: at {self.time.step_s:g} s steps a lane at a traffic light passes less than one vehicle per "
                    f"step (one per {floor:.3g} s), so the model serves its queue at random and queues far more than SUMO; "
                    f"import with --step {r['resolving_step_s']:g} (or --step auto)")
        if not ff or lo <= RESOLUTION_RATIO * ff:
            return None
        fix = r["resolving_step_s"]
        return (f"warning: a trip crosses {r['leg_links_mean']:.1f} links on average and the model moves a vehicle at most "
                f"one link per {self.time.step_s:g} s step, so trips take at least {lo / 60:.1f} min in the model against "
                f"{ff / 60:.1f} min at free flow ({r['links_shorter_than_step']} of {len(self.road_links)} links take less "
                f"than a step); import with --step {fix:g} (or --step auto) or a network with longer links for travel "
                f"times the model resolves")

    def cell_total(self) -> int:
        """Locations the road links take in the inference: one each, or their cells."""
        from dedp_sumo.model.cells import with_cells

        return with_cells(self).n_cells

    def summary(self) -> dict:
        return {
            "name": self.name,
            "source_format": self.source_format,
            "road_links": len(self.road_links),
            "facilities": len(self.facilities),
            "locations": len(self.locations),
            "events": len(self.events),
            "agents": len(self.agents),
            "departure_controls": len(self.departures),
            "diverges": len(self.diverges),
            "signals": len(self.signals),
            "signal_phases": sum(len(s.phases) for s in self.signals),
            "phases_per_signal": {s.id: len(s.phases) for s in self.signals},
            "step_s": self.time.step_s,
            "horizon_s": self.time.end_s,
            "begin_s": self.time.begin_s,
            "steps": self.time.steps,
            "sample_factor": self.sample_factor,
            "resolution": self.step_resolution(),
            "road_cells": self.road_cells,
            "cells": self.cell_total(),
            "driven_routes": self.driven_routes,
        }

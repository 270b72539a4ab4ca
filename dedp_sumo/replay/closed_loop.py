"""Closed-loop replay (``validate --closed-loop``, policy ``dedp_closed_loop``).

The learned policy (``RUN_DIR/policy.pt``, table or neural network) is rebuilt as
``optimize`` built it (:class:`~dedp_sumo.optim.policies.ControlMap` over the compiled
model, then the saved ``state_dict``) and queried through libsumo every control
interval (the model's time step) with the state the model uses, measured in SUMO:
the count per location in model units (vehicles on each link's edge; vehicles at
each facility: held at home, parked at an activity, or arrived) and the departures so
far per departure control.  Its :class:`~dedp_sumo.inference.kernel.StepControls`
are applied:

* **green shares** -> the phase durations of a program ``dedp_closed_loop`` per
  traffic light (``setProgramLogic``): green phases get ``share * cycle`` (within the
  phase's min and max green, as the policy's control map bounds them), yellow and
  all-red keep their durations; the running phase keeps the time already spent, so a
  change takes effect without restarting the phase;
* **cycles** (learned cycle lengths and offsets, ``--controls cycles`` without
  ``signals``) are one fixed plan for the whole horizon: the run's ``signals.add.xml``
  is loaded and the controller leaves the signals to it;
* **departures** -> where the model has departure controls (activity plans), the
  controller owns the vehicles: it reads them from the scenario's route files, holds
  them at home (not yet added) or parked at their activity (a stop that only the
  controller ends), and releases ``dep_prob * present`` of them per interval, the
  earliest planned first.  Without ``departures`` among the run's controls it releases
  them at their planned times;
* **splits** -> a vehicle leaving a diverge (a facility's departure, or a link whose
  flow splits) takes the branch whose share is most under-served in this route
  interval (deterministic largest deficit, as the open-loop route file does), and
  is routed (``findRoute``) from that branch to its next stop or destination.

The controller keeps a log (applied programs as SUMO reads them back, releases,
reroutes) that the worker stores under ``controller`` in ``metrics.json``.
"""
from __future__ import annotations

import math
import zlib
from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.etree.ElementTree import tostring

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ConfigError
from dedp_sumo.importers import safexml
from dedp_sumo.replay.controller import Controller
from dedp_sumo.replay.plan import ReplayPlan, Scenario

POLICY_NAME = "dedp_closed_loop"
PROGRAM_ID = "dedp_closed_loop"
HELD_UNTIL_S = 1e8  # a parked vehicle waits for the controller's release
STOP_PARKING = 1  # libsumo's stop flag for parking


@dataclass(frozen=True)
class StopDef:
    edge: str
    lane: int
    end_pos: float | None
    start_pos: float | None
    until: float | None
    duration: float | None
    act_type: str
    parking: bool


@dataclass(frozen=True)
class VehicleDef:
    """A vehicle of the scenario's route files, as the controller re-creates it."""

    id: str
    type: str
    depart: float
    edges: tuple[str, ...]  # full route; a trip has (from, to) and trip=True
    stops: tuple[StopDef, ...]
    attrs: tuple[tuple[str, str], ...]  # departLane, departPos, departSpeed, arrivalPos, ...
    trip: bool = False


def _f(x: str | None) -> float | None:
    return None if x is None or x == "" else float(x)


def read_vehicles(route_files) -> tuple[list[VehicleDef], list[str]]:
    """Vehicles/trips and the ``vType`` definitions (as XML text) of route files."""
    vehicles: list[VehicleDef] = []
    vtypes: list[str] = []
    routes: dict[str, tuple[str, ...]] = {}
    depth = 0
    for f in route_files:
        for ev, el in safexml.iter_elements(f):
            if ev == "start":
                depth += 1
                continue
            depth -= 1
            tag = el.tag
            if tag == "vType" and depth == 1:
                vtypes.append(tostring(el, encoding="unicode"))
            elif tag == "route" and depth == 1 and el.get("id"):
                routes[el.get("id")] = tuple(el.get("edges", "").split())
            elif tag in ("flow", "person", "personFlow", "container", "routeDistribution") and depth == 1:
                raise ConfigError(f"{f} <{tag}>: closed-loop departures need <vehicle>s or <trip>s; expand flows (e.g. with duarouter) or drop departures from the controls")
            elif tag in ("vehicle", "trip") and depth == 1:
                stops = tuple(
                    StopDef(_lane_edge(s.get("lane", "")) or s.get("edge", ""), _lane_index(s.get("lane", "")), _f(s.get("endPos")),
                            _f(s.get("startPos")), _f(s.get("until")), _f(s.get("duration")), s.get("actType", ""),
                            s.get("parking", "false") in ("true", "1"))
                    for s in el if s.tag == "stop")
                if tag == "trip":
                    edges = (el.get("from", ""), *el.get("via", "").split(), el.get("to", ""))
                else:
                    child = next((c for c in el if c.tag == "route"), None)
                    edges = tuple(child.get("edges", "").split()) if child is not None else routes.get(el.get("route", ""), ())
                if not edges or not all(edges):
                    raise ConfigError(f"{f} <{tag} id='{el.get('id')}'>: no route the closed-loop controller can re-create; give edges or from/to")
                keep = ("departLane", "departPos", "departSpeed", "arrivalLane", "arrivalPos", "arrivalSpeed")
                vehicles.append(VehicleDef(el.get("id"), el.get("type", "DEFAULT_VEHTYPE"), float(el.get("depart", 0) or 0), edges, stops,
                                           tuple((k, el.get(k)) for k in keep if el.get(k) is not None), tag == "trip"))
            if depth <= 1:
                el.clear()
    return vehicles, vtypes


def _lane_edge(lane: str) -> str:
    return lane.rpartition("_")[0] if "_" in lane else lane


def _lane_index(lane: str) -> int:
    tail = lane.rpartition("_")[2]
    return int(tail) if tail.isdigit() else 0


@dataclass(frozen=True)
class ClosedLoopSpec:
    """Picklable: builds the controller in the worker process."""

    policy_file: Path
    model_file: Path
    #: the scenario's vehicles re-created by the controller (None: they come from the route files)
    own_vehicles: bool
    release_by_policy: bool
    interval_s: float
    #: the model itself (parsing the model file again in every worker is slow)
    model: Any = field(default=None, compare=False, repr=False)

    def make(self, scenario: Scenario) -> "ClosedLoopController":
        return ClosedLoopController(self, scenario)


def prepare(run_info, scenario: Scenario, work_dir: Path) -> ReplayPlan:
    """The ``dedp_closed_loop`` plan for an optimize run (see the module docstring)."""
    policy = run_info.output("policy.pt")
    if policy is None:
        raise ConfigError(f"{run_info.run_dir}: no policy.pt; --closed-loop needs the policy file of an optimize run")
    from dedp_sumo.rundir import read_policy

    read_policy(policy)  # a damaged or refused file ends validate here, not in every worker
    model = run_info.model
    own = bool(model.departures) and bool(model.agents) and scenario.has_plans
    route_files = None
    if own:
        _, vtypes = read_vehicles(scenario.route_files)
        work_dir.mkdir(parents=True, exist_ok=True)
        vt = work_dir / "closed_loop.vtypes.xml"
        with atomic_write(vt) as fh:
            fh.write('<?xml version="1.0" encoding="UTF-8"?>\n<!-- vehicle types of the scenario; the closed-loop controller adds the vehicles -->\n<routes>\n')
            for t in vtypes:
                fh.write("    " + t.strip() + "\n")
            fh.write("</routes>\n")
        route_files = (vt,)
    spec = ClosedLoopSpec(Path(policy).resolve(), Path(run_info.model_file).resolve(), own,
                          "departures" in run_info.controls, float(model.time.step_s), model)
    notes = f"policy.pt ({run_info.policy_kind}) queried every {model.time.step_s:g} s through libsumo"
    # learned cycles and offsets without green shares are one fixed plan, which the
    # controller does not switch: it runs as the open-loop file has it
    signals = run_info.output("signals.add.xml")
    fixed = (signals,) if signals is not None and "signals" not in run_info.controls else ()
    if fixed:
        notes += "; signals: the learned cycles and offsets of signals.add.xml"
    return ReplayPlan(POLICY_NAME, route_files=route_files, additional_files=fixed, controller=spec, notes=notes)


@dataclass
class _Veh:
    vid: str
    agent: int  # model agent index, -1 when unknown
    defn: VehicleDef | None
    planned: float  # planned departure from the current facility
    depart_at: float = math.inf  # when it enters (or entered) SUMO
    activity: int = 0  # index of the activity it is at (or left last)
    driving: bool = False
    added: bool = False
    seen: bool = False
    done: bool = False


class ClosedLoopController(Controller):
    def __init__(self, spec: ClosedLoopSpec, scenario: Scenario):
        import torch

        from dedp_sumo.inference.compiled import compile_model
        from dedp_sumo.model.cells import with_cells
        from dedp_sumo.model.io import load_model
        from dedp_sumo.rundir import read_policy
        from dedp_sumo.optim.policies import ControlMap, NNPolicy, TablePolicy

        torch.set_num_threads(1)
        self.torch = torch
        self.spec, self.scenario = spec, scenario
        self.interval_s = spec.interval_s
        self.model = model = spec.model if spec.model is not None else load_model(spec.model_file)
        doc = read_policy(spec.policy_file)
        cfg = doc["config"]
        self.cells = with_cells(model)
        self.cm = cm = compile_model(self.cells.model)
        self.cmap = ControlMap(self.cells.model, cm, tuple(cfg["controls"]), cfg["route_interval_s"], cfg["signal_interval_s"],
                               cfg.get("departure_interval_s"))
        self.policy = TablePolicy(self.cmap) if doc["policy_kind"] == "table" else NNPolicy(self.cmap)
        self.policy.load_state_dict(doc["state_dict"])
        self.policy.eval()
        with torch.no_grad():
            self.policy.begin_pass()
        self.controls = tuple(cfg["controls"])
        self.scale = scenario.scale
        self.f = model.sample_factor
        edge_of = dict(scenario.id_map)
        self.edge = lambda loc: edge_of.get(model.locations[loc].source_id, model.locations[loc].source_id)
        self.links = list(model.road_links)
        self.link_edges = [self.edge(i) for i in self.links]
        self.fac_ctrl = {d.facility: c for c, d in enumerate(model.departures)}
        self.div_at = {d.location: di for di, d in enumerate(model.diverges)}
        self.assigned: dict[tuple[int, int], dict[int, int]] = defaultdict(lambda: defaultdict(int))
        self.released = [0] * len(model.departures)
        self.carry = [0.0] * len(model.departures)
        self.vehicles: dict[str, _Veh] = {}
        self.held: dict[int, list[_Veh]] = defaultdict(list)  # facility -> vehicles waiting there
        self.visited: set[tuple[str, int]] = set()
        self.log: dict[str, Any] = {"programs": [], "released": 0, "rerouted": 0, "signals_skipped": []}
        self.seed = 0
        self._last_green: dict[str, tuple[float, ...]] = {}
        self._build_vehicles()

    def set_seed(self, seed: int) -> None:
        self.seed = int(seed)

    # -- vehicles ------------------------------------------------------------------
    def _copies(self, vid: str) -> list[str]:
        """``--scale`` clone ids (SUMO's naming); a fractional scale keeps a
        deterministic share of the extra copy."""
        n = int(math.floor(self.scale + 1e-9))
        frac = self.scale - n
        if frac > 1e-9 and (zlib.crc32(vid.encode()) % 10_000) / 10_000 < frac:
            n += 1
        return [vid] + [f"{vid}.{k}" for k in range(1, n)]

    def _build_vehicles(self) -> None:
        agents = {a.id: i for i, a in enumerate(self.model.agents)}
        if self.spec.own_vehicles:
            defs, _ = read_vehicles(self.scenario.route_files)
            for d in defs:
                ai = agents.get(d.id, -1)
                for vid in self._copies(d.id):
                    v = _Veh(vid, ai, d, d.depart)  # depart_at is set on release
                    self.vehicles[vid] = v
                    if ai >= 0:
                        self.held[self.model.agents[ai].activities[0].facility].append(v)
            for lst in self.held.values():
                lst.sort(key=lambda v: (v.planned, v.vid))
        else:
            for a_i, ag in enumerate(self.model.agents):
                dep = ag.activities[0].end_s if ag.activities[0].end_s is not None else (ag.legs[0].dep_s or 0.0)
                for vid in self._copies(ag.id):
                    self.vehicles[vid] = _Veh(vid, a_i, None, dep, depart_at=dep)

    def pending(self) -> int:
        """Vehicles the controller still has to add (the run is not over before)."""
        return sum(1 for v in self.vehicles.values() if v.defn is not None and not v.added)

    # -- state -----------------------------------------------------------------------
    def _observe(self, traci: Any, now: float):
        """Counts per model location (model order, model units) and departures so far."""
        import numpy as np

        M = len(self.model.locations)
        counts = np.zeros(M)
        res = traci.edge.getAllSubscriptionResults()
        key = traci.constants.LAST_STEP_VEHICLE_NUMBER
        for i, e in zip(self.links, self.link_edges):
            r = res.get(e)
            counts[i] = r.get(key, 0) if r else traci.edge.getLastStepVehicleNumber(e)
        in_sim = set(traci.vehicle.getIDList())
        waiting = set(traci.simulation.getPendingVehicles())
        departed = np.zeros(len(self.model.departures))
        for v in self.vehicles.values():
            if v.agent < 0:
                continue
            acts = self.model.agents[v.agent].activities
            if v.vid in in_sim:
                v.seen = True
                if len(acts) > 2:
                    parked = traci.vehicle.isStoppedParking(v.vid)
                    if parked and v.driving:
                        v.driving = False
                        v.activity = min(v.activity + 1, len(acts) - 2)
                        stop_until = self._stop_until(v)
                        v.planned = stop_until if stop_until is not None else now
                        if self.spec.own_vehicles and self.spec.release_by_policy:
                            self.held[acts[v.activity].facility].append(v)
                    elif not parked and not v.driving:
                        v.driving = True
                else:
                    v.driving = True
            elif not v.done and v.vid not in waiting and (v.seen or v.depart_at <= now - 1.0):
                # gone from the network: arrived (also a trip that began and ended
                # between two looks)
                v.done, v.driving = True, False
                v.activity = len(acts) - 1
            if not v.driving:
                counts[acts[v.activity].facility] += 1
        for c, n in enumerate(self.released):
            departed[c] = n
        if not self.spec.own_vehicles:
            for v in self.vehicles.values():
                if v.agent >= 0 and (v.seen or v.depart_at <= now):
                    c = self.fac_ctrl.get(self.model.agents[v.agent].activities[0].facility)
                    if c is not None:
                        departed[c] += 1
        return counts * self.f, departed * self.f

    def _stop_until(self, v: _Veh) -> float | None:
        d = v.defn
        if d is None:
            return None
        acts = [s for s in d.stops if s.act_type] or list(d.stops)
        k = v.activity - 1
        if 0 <= k < len(acts):
            s = acts[k]
            return s.until if s.until is not None else None
        return None

    # -- controller protocol ---------------------------------------------------------------
    def start(self, traci: Any) -> None:
        for e in set(self.link_edges):
            try:
                traci.edge.subscribe(e, [traci.constants.LAST_STEP_VEHICLE_NUMBER])
            except traci.TraCIException:
                pass
        self.tls = {}
        if "signals" in self.controls and self.model.signals:
            known = set(traci.trafficlight.getIDList())
            for si, sp in enumerate(self.model.signals):
                if sp.id not in known:
                    self.log["signals_skipped"].append(sp.id)
                    continue
                prog = traci.trafficlight.getProgram(sp.id)
                lg = next((l for l in traci.trafficlight.getAllProgramLogics(sp.id) if l.programID == prog), None)
                if lg is None or len(lg.phases) != len(sp.phases):
                    self.log["signals_skipped"].append(sp.id)
                    continue
                self.tls[sp.id] = (si, lg)
        row, self.phase_rows = 0, {}
        for si, sp in enumerate(self.model.signals):
            self.phase_rows[si] = list(range(row, row + len(sp.green_phases)))
            row += len(sp.green_phases)

    def step(self, traci: Any, time_s: float) -> None:
        torch = self.torch
        tg = self.model.time
        t = int(min(max((time_s - tg.begin_s) // tg.step_s, 0), tg.steps - 1))
        counts, departed = self._observe(traci, time_s)
        cm = self.cm
        flat = torch.as_tensor(self.cells.spread(counts)[cm.order], dtype=cm.dtype)
        dep = torch.as_tensor(departed, dtype=cm.dtype)
        with torch.no_grad():
            ctrl = self.policy(t, flat, dep)
        split = ctrl.split.cpu().numpy()
        if self.spec.own_vehicles:
            self._release(traci, time_s, t, counts, ctrl.dep_prob.cpu().numpy(), split)
        if "routes" in self.controls and self.model.diverges:
            self._reroute_links(traci, t, split)
        if self.tls:
            self._apply_greens(traci, time_s, ctrl.green.cpu().numpy())

    def finish(self, traci: Any) -> dict:
        self.log["held_at_end"] = self.pending()
        return self.log

    # -- departures and routes -------------------------------------------------------------
    def _choose(self, di: int, t: int, split) -> int:
        """The branch (event index) of diverge ``di`` that is most under-served."""
        evs = self.model.diverges[di].events
        cnt = self.assigned[(di, t // self.cmap.route_interval)]
        n = sum(cnt.values()) + 1
        ev = max(evs, key=lambda e: (float(split[e]) * n - cnt[e], -e))
        cnt[ev] += 1
        return ev

    def _release(self, traci: Any, now: float, t: int, counts, dep_prob, split) -> None:
        iv = self.interval_s
        for fac, queue in self.held.items():
            c = self.fac_ctrl.get(fac)
            if c is None or not queue:
                continue
            if self.spec.release_by_policy:
                present = counts[fac] / self.f  # SUMO vehicles at the facility
                self.carry[c] += float(dep_prob[c]) * present
                n = min(int(math.floor(self.carry[c] + 1e-9)), len(queue))
                self.carry[c] = min(self.carry[c] - n, 1.0)
                go = queue[:n]
            else:
                go = [v for v in queue if v.planned < now + iv]
            if not go:
                continue
            for j, v in enumerate(go):
                queue.remove(v)
                # spread the interval's releases over it, as the model's step does
                when = max(now, v.planned) if not self.spec.release_by_policy else now + (j + 0.5) * iv / len(go)
                self._depart(traci, v, fac, when, t, split)
                self.released[c] += 1
                self.log["released"] += 1

    def _branch_route(self, traci: Any, v: _Veh, fac: int, t: int, split, edges: list[str]) -> list[str]:
        """``edges`` (the rest of the vehicle's route, starting on the activity's edge)
        with the leg to the next stop re-routed through the chosen branch."""
        di = self.div_at.get(fac)
        if di is None or "routes" not in self.controls or len(edges) < 2:
            return edges
        ev = self._choose(di, t, split)
        branch = self.edge(self.model.events[ev].dst)
        stop_edges = [s.edge for s in v.defn.stops] if v.defn else []
        nxt = stop_edges[v.activity] if v.activity < len(stop_edges) else edges[-1]
        try:
            k = edges.index(nxt, 1)
        except ValueError:
            return edges
        if edges[1] == branch:
            return edges
        r = traci.simulation.findRoute(branch, nxt)
        if not r.edges:
            return edges
        self.log["rerouted"] += 1
        return [edges[0], *r.edges, *edges[k + 1:]]

    def _depart(self, traci: Any, v: _Veh, fac: int, when: float, t: int, split) -> None:
        d = v.defn
        if v.activity == 0 and not v.added:
            edges = list(d.edges)
            if d.trip:
                r = traci.simulation.findRoute(edges[0], edges[-1])
                edges = list(r.edges) or edges
            edges = self._branch_route(traci, v, fac, t, split, edges)
            rid = f"dedp_cl_route_{v.vid}"
            traci.route.add(rid, edges)
            attrs = dict(d.attrs)
            traci.vehicle.add(v.vid, rid, typeID=d.type, depart=f"{when:.2f}", departLane=attrs.get("departLane", "first"),
                              departPos=attrs.get("departPos", "base"), departSpeed=attrs.get("departSpeed", "0"),
                              arrivalLane=attrs.get("arrivalLane", "current"), arrivalPos=attrs.get("arrivalPos", "max"),
                              arrivalSpeed=attrs.get("arrivalSpeed", "current"))
            for k, s in enumerate(d.stops):
                held = s.parking and s.act_type and self.spec.release_by_policy
                until = HELD_UNTIL_S if held else (s.until if s.until is not None else -1073741824.0)
                kw = {"laneIndex": s.lane, "flags": STOP_PARKING if s.parking else 0}
                if s.end_pos is not None:
                    kw["pos"] = s.end_pos
                else:
                    kw["pos"] = traci.lane.getLength(f"{s.edge}_{s.lane}")
                if s.start_pos is not None:
                    kw["startPos"] = s.start_pos
                if s.duration is not None and not held:
                    kw["duration"] = s.duration
                if until >= 0:
                    kw["until"] = until
                traci.vehicle.setStop(v.vid, s.edge, **kw)
                if s.act_type:
                    traci.vehicle.setStopParameter(v.vid, k, "actType", s.act_type)
            v.added = True
            v.driving = True
            v.depart_at = when
        else:
            # leaving an activity: end the parking stop (re-routing the next leg first)
            cur = traci.vehicle.getRoadID(v.vid)
            route = list(traci.vehicle.getRoute(v.vid))
            idx = traci.vehicle.getRouteIndex(v.vid)
            rest = route[idx:] if 0 <= idx < len(route) else [cur]
            new = self._branch_route(traci, v, fac, t, split, rest)
            if new != rest:
                try:
                    traci.vehicle.setRoute(v.vid, new)
                except traci.TraCIException:
                    pass
            try:
                traci.vehicle.resume(v.vid)
            except traci.TraCIException:
                return
            v.driving = True

    def _reroute_links(self, traci: Any, t: int, split) -> None:
        """Vehicles on a diverging link take the policy's split for its branches."""
        for loc, di in self.div_at.items():
            if not self.model.locations[loc].is_link:
                continue
            e = self.edge(loc)
            try:
                vids = traci.edge.getLastStepVehicleIDs(e)
            except traci.TraCIException:
                continue
            for vid in vids:
                if (vid, loc) in self.visited:
                    continue
                self.visited.add((vid, loc))
                route = list(traci.vehicle.getRoute(vid))
                idx = traci.vehicle.getRouteIndex(vid)
                if idx < 0 or idx + 1 >= len(route) or route[idx] != e:
                    continue
                ev = self._choose(di, t, split)
                branch = self.edge(self.model.events[ev].dst)
                if route[idx + 1] == branch:
                    continue
                stops = traci.vehicle.getStops(vid, 1)
                target = _lane_edge(stops[0].lane) if stops else route[-1]
                try:
                    k = route.index(target, idx + 1)
                except ValueError:
                    continue
                r = traci.simulation.findRoute(branch, target)
                if not r.edges:
                    continue
                try:
                    traci.vehicle.setRoute(vid, [e, *r.edges, *route[k + 1:]])
                    self.log["rerouted"] += 1
                except traci.TraCIException:
                    pass

    # -- signals -----------------------------------------------------------------------
    def _apply_greens(self, traci: Any, now: float, green) -> None:
        for tls, (si, lg) in self.tls.items():
            sp = self.model.signals[si]
            gp = sp.green_phases
            rows = self.phase_rows[si]
            durs = []
            for i, ph in enumerate(lg.phases):
                d = float(ph.duration)
                if i in gp:
                    d = max(1.0, round(float(green[rows[gp.index(i)]]) * sp.cycle_s, 1))
                durs.append(d)
            key = tuple(durs)
            if self._last_green.get(tls) == key:
                continue
            cur = traci.trafficlight.getPhase(tls)
            spent = traci.trafficlight.getSpentDuration(tls)
            remaining = traci.trafficlight.getNextSwitch(tls) - now
            phases = [traci.trafficlight.Phase(d, p.state, d, d, p.next, p.name) for d, p in zip(durs, lg.phases)]
            traci.trafficlight.setProgramLogic(tls, traci.trafficlight.Logic(PROGRAM_ID, 0, cur, phases))
            # the running phase keeps the time it already had
            rest = max(0.0, durs[cur] - spent) if cur in gp else max(0.0, remaining)
            traci.trafficlight.setPhaseDuration(tls, rest)
            self._last_green[tls] = key
            back = next((l for l in traci.trafficlight.getAllProgramLogics(tls) if l.programID == PROGRAM_ID), None)
            self.log["programs"].append({"time_s": now, "tls": tls, "program": traci.trafficlight.getProgram(tls),
                                         "durations_s": [float(p.duration) for p in back.phases] if back else None})

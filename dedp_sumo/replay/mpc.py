"""``dedp_mpc``: rolling-horizon signal control on the model's stop-line dynamics
(``validate --closed-loop``, ``dedp-sumo control``).

Every ``decision_s`` after the minimum green, each traffic light looks ``horizon_s``
ahead from SUMO's state, vehicle by vehicle: each one on an incoming lane, and each one
on a lane feeding it, gets the time it reaches the stop line (now when it stands in
the queue; else at the lanes' speed, after the queue ahead of it on a feeding lane has
discharged) and the movement its route takes there.  The light's lanes then discharge
by the model's stop-line rule (:func:`rollout`): first in, first out per lane, one
vehicle per saturation headway (the run's model: its link's capacity per lane) while
its movement is green and no outgoing lane is jammed, the model's startup lost time
after every switch, the program's yellow and all-red between greens.  A vehicle whose
movement is red blocks its lane, as a left-turner waiting at the line blocks the
straight traffic behind it in SUMO.

Each candidate, keep the current green one more decision or switch now to another
green phase, is scored by the vehicle delay over the horizon when a base policy
continues from it: serve a phase until it has no vehicle within ``gap_s`` of the line
or has run ``max_green_s``, then switch to the phase with most vehicles waiting;
vehicles still waiting at the horizon's end cost ``terminal_s`` more each.  The light
takes the cheapest: one step of policy iteration over the base policy on the model (a
rollout, Bertsekas 2005).  A switch costs what the model says it costs, the
clearance and the lost time of every lane that stops and starts again, so the
controller does not switch unless the queues it serves pay for them.

Yellow, all-red, the decisions after a minimum green and the spillback and starvation
guards are ``max_pressure``'s (:mod:`dedp_sumo.replay.max_pressure`).  Pedestrians: a
green that starts with people waiting at its crossings lasts the walk interval plus
their crossing time (HCM), and a crossing someone walks on when its green ends turns red
first, for as long as crossing it takes, before any conflicting vehicle gets green.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Sequence

from dedp_sumo.errors import ConfigError
from dedp_sumo.importers.sumo import LANE_SATURATION_VPS
from dedp_sumo.model.webster import PROGRAM_ID, added_phases
from dedp_sumo.replay.max_pressure import JAM_SPACING_M, MaxPressureController, MaxPressureSpec, _Signal
from dedp_sumo.replay.plan import ReplayPlan, Scenario

POLICY_NAME = "dedp_mpc"
HALTED_MPS = 0.1
#: a pedestrian phase lasts at least the walk interval plus the crossing at walking speed (HCM)
WALK_S, WALK_MPS = 7.0, 1.2


@dataclass(frozen=True)
class MpcSpec:
    """Picklable settings; ``make`` builds the controller inside the worker."""

    horizon_s: float = 60.0
    #: saturation headway per incoming edge (s per vehicle and lane), from the model
    headways: tuple[tuple[str, float], ...] = ()
    #: where the model gives none: the importer's saturation flow
    headway_s: float = 1.0 / LANE_SATURATION_VPS
    #: prepare() passes the model's (inference/signal_timing.py STARTUP_LOST_S)
    lost_time_s: float = 1.1
    gap_s: float = 2.0
    max_green_s: float = 60.0
    terminal_s: float = 20.0
    #: programs the model adds phases to (model/webster.py serve_unserved), installed
    #: before the controller reads them: (tls, ((state, duration, min, max), ...))
    programs: tuple[tuple[str, tuple[tuple[str, float, float, float], ...]], ...] = ()
    #: decide every second after 5 s of green (docs/signals.md#rolling-horizon-dedp_mpc)
    decisions: MaxPressureSpec = field(default_factory=lambda: MaxPressureSpec(min_green_s=5.0, decision_s=1.0))

    def __post_init__(self):
        for name in ("horizon_s", "headway_s", "max_green_s"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"dedp_mpc {name}={getattr(self, name)!r}: give a positive number of seconds")

    def make(self, scenario: Scenario) -> "MpcController":
        return MpcController(self, scenario)

    def describe(self) -> str:
        d = self.decisions
        return (f"rolling horizon ({self.horizon_s:g} s) on the model's stop-line dynamics from SUMO's vehicles "
                f"(libsumo): keep or switch every {d.decision_s:g} s after {d.min_green_s:g} s of green, whichever "
                f"the model says delays vehicles least; the scenario's yellow/all-red, max_pressure's spillback and "
                f"starvation guards")


# --------------------------------------------------------------------------- the model's horizon


@dataclass
class Approach:
    """A light's incoming lanes as the rollout sees them: per lane, its vehicles'
    arrival times at the stop line (ascending) and the movement each one takes; and
    per lane its saturation headway."""

    eta: list[list[float]]
    movement: list[list[int]]
    headway: list[float]


def rollout(app: Approach, green: Sequence[Sequence[bool]], clear_s: Sequence[float], first: int, current: int,
            hold_s: float, blocked: Sequence[bool], spec: MpcSpec) -> float:
    """Vehicle delay (s) over the horizon when the light serves green phase ``first``
    next (after the clearance of ``current`` unless they are the same) for at least
    ``hold_s``, then follows the base policy.  ``green[p][m]``: phase p gives movement
    m green; ``clear_s[p]``: yellow plus all-red after phase p; ``blocked[m]``: m's
    outgoing lane is jammed (for the whole horizon)."""
    H, dt = spec.horizon_s, 1.0
    n_lanes, n_phase = len(app.eta), len(green)
    head = [0] * n_lanes
    free_at = [0.0] * n_lanes  # when a lane can discharge its next vehicle
    delay, start = 0.0, 0.0
    if first != current:
        start = clear_s[current]
        free_at = [start + spec.lost_time_s] * n_lanes
    phase, green_from, min_until = first, start, start + hold_s
    t = start
    while t < H:
        g = green[phase]
        delay += _discharge(app, head, free_at, g, blocked, t)
        t += dt
        if t < min_until or t >= H:
            continue
        # the base policy: gap out or max out, then the phase with most vehicles waiting
        if t - green_from < spec.max_green_s and _coming(app, head, g, blocked, t + spec.gap_s):
            continue
        waiting = [0] * n_phase
        for l in range(n_lanes):
            etas, movs = app.eta[l], app.movement[l]
            for i in range(head[l], len(etas)):
                if etas[i] > t:
                    break
                m = movs[i]
                if not blocked[m]:
                    for p in range(n_phase):
                        if p != phase and green[p][m]:
                            waiting[p] += 1
        best = max(range(n_phase), key=waiting.__getitem__)
        if waiting[best] == 0:
            continue
        t += clear_s[phase]
        phase, green_from, min_until = best, t, t + spec.decisions.min_green_s
        for l in range(n_lanes):
            free_at[l] = max(free_at[l], t + spec.lost_time_s)
    for l in range(n_lanes):
        for e in app.eta[l][head[l]:]:
            if e < H:
                delay += H - e + spec.terminal_s
    return delay


def _discharge(app: Approach, head: list[int], free_at: list[float], g: Sequence[bool], blocked: Sequence[bool],
               t: float) -> float:
    """Each lane's first vehicle crosses at ``t`` if it has arrived, its movement is
    green and unblocked and the lane has discharged its last one a headway ago; returns
    their delay."""
    delay = 0.0
    for l in range(len(head)):
        i = head[l]
        if i >= len(app.eta[l]) or free_at[l] > t or app.eta[l][i] > t:
            continue
        m = app.movement[l][i]
        if not g[m] or blocked[m]:
            continue  # the head of the lane waits, and so does everyone behind it
        delay += t - app.eta[l][i]
        head[l] = i + 1
        free_at[l] = t + app.headway[l]
    return delay


def _coming(app: Approach, head: list[int], g: Sequence[bool], blocked: Sequence[bool], until: float) -> bool:
    """A lane's first vehicle reaches the line by ``until`` and may cross."""
    for l, i in enumerate(head):
        if i < len(app.eta[l]) and app.eta[l][i] <= until:
            m = app.movement[l][i]
            if g[m] and not blocked[m]:
                return True
    return False


# --------------------------------------------------------------------------- the controller


@dataclass
class _Layout:
    """A light's incoming lanes and movements, fixed at start."""

    lanes: list[str]
    #: (incoming lane, next edge) -> movement index
    movements: dict[tuple[str, str], int]
    out_lanes: list[list[str]]  # per movement
    green: list[list[bool]]  # per green phase, per movement
    clear_s: list[float]
    #: lanes that feed an incoming lane's edge -> the incoming lanes of that edge
    feeders: dict[str, list[int]]
    headway: list[float]
    #: pedestrian crossings: link index -> (crossing edge, length, walking areas at its ends)
    crossings: dict[int, tuple[str, float, tuple[str, ...]]]


class MpcController(MaxPressureController):
    def __init__(self, spec: MpcSpec, scenario: Scenario | None = None):
        super().__init__(spec.decisions)
        self.mpc = spec
        edge_of = dict(scenario.id_map) if scenario is not None else {}
        self._headway = {edge_of.get(e, e): h for e, h in spec.headways}
        self._layout: dict[str, _Layout] = {}
        self._lane: dict[str, tuple[str, float, float]] = {}  # lane -> (edge, length, speed)
        self._seen: tuple[float, dict[str, list]] = (-1.0, {})

    def start(self, traci: Any) -> None:
        lane = traci.lane
        into: dict[str, list[str]] = {}  # edge -> the lanes leading into it
        for l in lane.getIDList():
            if not l.startswith(":"):
                for link in lane.getLinks(l):
                    into.setdefault(lane.getEdgeID(link[0]), []).append(l)
        self._into = into
        super().start(traci)  # sets the first greens (_green), which read the layouts

    def _lane_info(self, traci: Any, l: str) -> tuple[str, float, float]:
        if l not in self._lane:
            self._lane[l] = (traci.lane.getEdgeID(l), traci.lane.getLength(l), traci.lane.getMaxSpeed(l))
        return self._lane[l]

    def _signal(self, traci: Any, tls: str) -> _Signal | None:
        phases = dict(self.mpc.programs).get(tls)
        if phases:
            tl = traci.trafficlight
            logic = tl.Logic(PROGRAM_ID, 0, 0, [tl.Phase(d, st, lo, hi) for st, d, lo, hi in phases])
            tl.setProgramLogic(tls, logic)
            tl.setProgram(tls, PROGRAM_ID)
        sig = super()._signal(traci, tls)
        if sig is not None:
            self._layout[tls] = self._build(traci, sig)
        return sig

    def _build(self, traci: Any, sig: _Signal) -> _Layout:
        lanes: list[str] = []
        movements: dict[tuple[str, str], int] = {}
        out_lanes: list[list[str]] = []
        for ms in sig.movements:
            for m in ms:
                if m.in_lane not in lanes:
                    lanes.append(m.in_lane)
                k = movements.setdefault((m.in_lane, m.out_edge), len(out_lanes))
                if k == len(out_lanes):
                    out_lanes.append([])
                if m.out_lane not in out_lanes[k]:
                    out_lanes[k].append(m.out_lane)
        green = []
        for ms in sig.movements:
            row = [False] * len(out_lanes)
            for m in ms:
                row[movements[(m.in_lane, m.out_edge)]] = True
            green.append(row)
        feeders: dict[str, list[int]] = {}
        for i, l in enumerate(lanes):
            for up in self._into.get(self._lane_info(traci, l)[0], ()):
                self._lane_info(traci, up)
                if i not in feeders.setdefault(up, []):
                    feeders[up].append(i)
        headway = [self._headway.get(self._lane_info(traci, l)[0], self.mpc.headway_s) for l in lanes]
        return _Layout(lanes, movements, out_lanes, green, [y + r for y, r in zip(sig.yellow_s, sig.red_s)], feeders,
                       headway, self._crossings(traci, sig))

    def _crossings(self, traci: Any, sig: _Signal) -> dict[int, tuple[str, float, tuple[str, ...]]]:
        """The light's pedestrian crossings: link index -> (crossing edge, its length, the
        walking areas at its ends)."""
        out = {}
        for i, conns in enumerate(traci.trafficlight.getControlledLinks(sig.tls_id)):
            for area, crossing, _via in conns:  # a crossing's link leads from a walking area onto it
                if area.startswith(":") and crossing.startswith(":"):
                    ends = {traci.lane.getEdgeID(area)} | {traci.lane.getEdgeID(l[0]) for l in traci.lane.getLinks(crossing)}
                    out[i] = (traci.lane.getEdgeID(crossing), traci.lane.getLength(crossing), tuple(sorted(ends)))
        return out

    def _on(self, traci: Any, lay: _Layout, links) -> list[int]:
        """Those of the crossing ``links`` that someone is walking on."""
        return [i for i in links if traci.edge.getLastStepPersonIDs(lay.crossings[i][0])]

    def _green(self, traci: Any, sig: _Signal, phase: int, now: float) -> None:
        super()._green(traci, sig, phase, now)
        lay = self._layout[sig.tls_id]
        ours = {lay.crossings[i][0]: i for i, c in enumerate(sig.states[phase]) if c in "Gg" and i in lay.crossings}
        waiting = set()
        for i in ours.values():
            for area in lay.crossings[i][2]:
                for p in traci.edge.getLastStepPersonIDs(area):
                    if traci.person.getNextEdge(p) in ours:
                        waiting.add(ours[traci.person.getNextEdge(p)])
        if waiting:  # people waiting to cross get the walk interval and their crossing time
            longest = max(lay.crossings[i][1] for i in waiting)
            sig.next_decision = max(sig.next_decision, now + WALK_S + longest / WALK_MPS)

    def transition(self, traci: Any, sig: _Signal, nxt: int) -> list[tuple[str, float]]:
        """The clearance, after a pedestrian clearance where people are on a crossing that
        loses its green: the crossing turns red (nobody steps on) while the vehicles keep
        theirs, for as long as crossing it takes; the crossing stays red after."""
        steps = super().transition(traci, sig, nxt)
        lay = self._layout[sig.tls_id]
        cur, to = sig.states[sig.current], sig.states[nxt]
        stop = [i for i in lay.crossings if cur[i] in "Gg" and to[i] not in "Gg"]
        walking = self._on(traci, lay, stop)
        if not walking:
            return steps
        red = lambda state: "".join("r" if i in stop else c for i, c in enumerate(state))
        return [(red(cur), max(lay.crossings[i][1] for i in walking) / WALK_MPS)] + [(red(s), d) for s, d in steps]

    def _vehicles(self, traci: Any, lane_id: str, now: float) -> list:
        """(distance to the lane's end, speed, route, route index) of its vehicles."""
        if self._seen[0] != now:
            self._seen = (now, {})
        cache = self._seen[1]
        if lane_id not in cache:
            veh = traci.vehicle
            length = self._lane[lane_id][1]
            cache[lane_id] = [(length - veh.getLanePosition(v), veh.getSpeed(v), veh.getRoute(v), veh.getRouteIndex(v))
                              for v in traci.lane.getLastStepVehicleIDs(lane_id)]
        return cache[lane_id]

    def approach(self, traci: Any, lay: _Layout, now: float) -> Approach:
        """SUMO's vehicles around a light, as the rollout's arrivals."""
        rows: list[list[tuple[float, float, int]]] = [[] for _ in lay.lanes]
        for li, l in enumerate(lay.lanes):
            v_max = self._lane[l][2]
            for d, v, route, ri in self._vehicles(traci, l, now):
                m = lay.movements.get((l, route[ri + 1])) if ri + 1 < len(route) else None
                if m is not None:
                    rows[li].append((0.0 if v < HALTED_MPS else d / v_max, d, m))
        for up, targets in lay.feeders.items():
            _e, _len, v_up = self._lane[up]
            for d, v, route, ri in self._vehicles(traci, up, now):
                if ri + 2 >= len(route):
                    continue
                lanes = [li for li in targets if self._lane[lay.lanes[li]][0] == route[ri + 1]
                         and (lay.lanes[li], route[ri + 2]) in lay.movements]
                if not lanes:
                    continue
                li = min(lanes, key=lambda i: len(rows[i]))  # it takes the emptier of the lanes it may use
                l = lay.lanes[li]
                t = d / v_up + self._lane[l][1] / self._lane[l][2]
                if v < HALTED_MPS:  # it waits for the queue ahead of it to discharge first
                    t += d / JAM_SPACING_M * lay.headway[li]
                if t < self.mpc.horizon_s:
                    rows[li].append((t, d + self._lane[l][1], lay.movements[(l, route[ri + 2])]))
        for row in rows:
            row.sort(key=lambda x: (x[0], x[1]))  # a queue stands in the order of its distance to the line
        return Approach([[e for e, _, _ in r] for r in rows], [[m for _, _, m in r] for r in rows], lay.headway)

    def pressures(self, traci: Any, sig: _Signal, queue, counts, jammed, now: float) -> list[float | None]:
        """Minus each candidate's delay over the horizon; None for a phase with no
        vehicle to serve."""
        lay = self._layout[sig.tls_id]
        app = self.approach(traci, lay, now)
        blocked = [any(jammed.get(o, False) for o in outs) for outs in lay.out_lanes]
        wanted = {m for movs in app.movement for m in movs if not blocked[m]}
        out: list[float | None] = []
        for p, g in enumerate(lay.green):
            if p != sig.current and not any(g[m] for m in wanted):
                out.append(None)
                continue
            hold = self.spec.decision_s if p == sig.current else self.spec.min_green_s
            out.append(-rollout(app, lay.green, lay.clear_s, p, sig.current, hold, blocked, self.mpc))
        return out


# --------------------------------------------------------------------------- the plan


def headways(model) -> tuple[tuple[str, float], ...]:
    """The model's saturation headway per signalised road link (s per vehicle and lane)."""
    controlled = {f for s in model.signals for f, *_ in s.links}
    out = []
    for i in model.road_links:
        loc = model.locations[i]
        if loc.source_id in controlled and loc.lanes > 0 and 0 < loc.flow_capacity_vps < float("inf"):
            out.append((loc.source_id, loc.lanes / loc.flow_capacity_vps))
    return tuple(out)


def applies(info) -> bool:
    """Models with traffic lights."""
    return bool(info.model.signals)


def prepare(info) -> ReplayPlan:
    """``dedp_mpc``: the run's routes and departures (routes.rou.xml, where it wrote
    them), with every traffic light driven by the rolling-horizon controller."""
    from dedp_sumo.inference.signal_timing import STARTUP_LOST_S

    if not applies(info):
        raise ConfigError(f"{info.run_dir}: the run's model has no traffic lights; {POLICY_NAME} controls signals")
    lights = tuple(s.id for s in info.model.signals if _switchable(s))
    fixed = {tl for tl, _a in added_phases(info.model)}
    programs = tuple((sp.id, tuple((ph.state, ph.duration_s, ph.min_dur_s, ph.max_dur_s) for ph in sp.phases))
                     for sp in info.model.signals if sp.id in fixed)
    spec = MpcSpec(headways=headways(info.model), lost_time_s=STARTUP_LOST_S, programs=programs)
    spec = replace(spec, decisions=replace(spec.decisions, tls_ids=lights))
    routes = info.output("routes.rou.xml")
    return ReplayPlan(POLICY_NAME, route_files=(routes,) if routes is not None else None, controller=spec,
                      notes=spec.describe())


def _switchable(sp) -> bool:
    return len({sp.phases[i].state for i in sp.green_phases}) > 1

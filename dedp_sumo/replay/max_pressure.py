"""``max_pressure``: Varaiya's max-pressure signal control (Transp. Res. C 36, 2013) as
a libsumo controller.

Per traffic light, the green phases are those of the program SUMO runs at the start.
A movement is one controlled link (incoming lane -> outgoing lane).  Its pressure is
``c * (x_in - x_out)``: ``x_in`` is its own queue, the vehicles on the incoming lane
whose route continues on the outgoing lane's edge (split evenly when several links of
the lane lead to that edge), ``x_out`` the vehicles on the outgoing lane, and ``c``
the movement's saturation flow (Krauss car following: ``v / (v * tau + jam gap)``
with ``v`` the slower of the incoming and the internal lane's speed limit).  A
phase's pressure is the sum over the movements it gives green (``G`` or ``g``).

Every ``decision_s`` after ``min_green_s`` the controller keeps the current phase
unless another has a strictly higher pressure.  Switching inserts the scenario's
clearance after the current green: yellow for the links that lose green, for as long
as the program's yellow after that phase, then all-red for as long as its all-red.

Guards:
* spillback: a movement whose outgoing lane is jammed (vehicles stand on it and fill
  ``jam_fraction`` of its length, or the last one stands at its entry) adds no
  pressure, and a phase that has no unblocked movement with vehicles is never chosen;
* starvation: a phase with vehicles waiting on an unblocked movement that has not had
  green for ``max_red_s`` is served next, before pressure is looked at.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

from dedp_sumo.errors import ConfigError, SignalProgramError
from dedp_sumo.model.webster import ALL_RED_S, LONGEST_TRANSITION_S, YELLOW_S
from dedp_sumo.replay.controller import Controller
from dedp_sumo.replay.plan import Scenario

#: Krauss' default reaction time and a car's length plus minimum gap (m)
TAU_S = 1.0
JAM_SPACING_M = 7.5
MIN_GAP_M = 2.5
#: clearance for programs that switch without a yellow phase
DEFAULT_YELLOW_S = 3.0


@dataclass(frozen=True)
class MaxPressureSpec:
    """Picklable settings; ``make`` builds the controller inside the worker."""

    #: minimum green (s): a shorter one switches too often, a longer one reacts too
    #: slowly (docs/figures.md)
    min_green_s: float = 10.0
    decision_s: float = 5.0
    max_red_s: float = 90.0
    jam_fraction: float = 0.9
    #: False turns the spillback guard off (for comparisons)
    spillback_guard: bool = True
    #: what counts as a lane's queue: "vehicles" on it (Varaiya's link occupancy) or
    #: only the "halting" ones
    queue: str = "vehicles"
    interval_s: float = 1.0
    #: traffic lights to control; empty: all with at least two green phases
    tls_ids: tuple[str, ...] = ()

    def __post_init__(self):
        if self.queue not in ("vehicles", "halting"):
            raise ConfigError(f"max_pressure queue={self.queue!r}: unknown queue measure; use 'vehicles' or 'halting'")

    def make(self, scenario: Scenario) -> "MaxPressureController":
        return MaxPressureController(self)

    def describe(self) -> str:
        guard = (f"spillback guard (outgoing lane {self.jam_fraction:.0%} full or blocked at its entry)"
                 if self.spillback_guard else "no spillback guard")
        return (f"Varaiya 2013 max pressure (libsumo), queues = {self.queue} per movement, min green "
                f"{self.min_green_s:g} s, decision every {self.decision_s:g} s, the scenario's yellow/all-red on "
                f"switches, {guard}, starvation guard (max red {self.max_red_s:g} s)")


# --------------------------------------------------------------------------- pure decision rules

@dataclass(frozen=True)
class Movement:
    in_lane: str
    out_lane: str
    out_edge: str
    #: saturation flow, veh/s
    weight: float
    #: this link's part of the lane's vehicles bound for ``out_edge``
    share: float


def phase_pressure(movements: Sequence[Movement], queue: dict[tuple[str, str], float], count: dict[str, float],
                   jammed: dict[str, bool]) -> float | None:
    """Sum of the unblocked movements' pressures; None when no unblocked movement has
    a vehicle to serve (the phase is not worth a green).  ``queue``: vehicles per
    (incoming lane, next edge); ``count``: vehicles per outgoing lane."""
    total, demand = 0.0, False
    for m in movements:
        if jammed.get(m.out_lane, False):
            continue
        q_in = queue.get((m.in_lane, m.out_edge), 0.0) * m.share
        demand = demand or q_in > 0
        total += m.weight * (q_in - count.get(m.out_lane, 0.0))
    return total if demand else None


def choose_phase(pressures: Sequence[float | None], waiting: Sequence[bool], current: int, now: float,
                 green_since: float, last_served: Sequence[float], spec: MaxPressureSpec) -> int:
    """The green phase to run next (``current`` to keep it)."""
    if now - green_since < spec.min_green_s - 1e-9:
        return current
    starving = [k for k in range(len(pressures))
                if k != current and waiting[k] and now - last_served[k] > spec.max_red_s + 1e-9]
    if starving:
        return min(starving, key=lambda k: last_served[k])
    eligible = [k for k, p in enumerate(pressures) if p is not None]
    if not eligible:
        return current
    best = max(eligible, key=lambda k: (pressures[k], k == current))
    cur = pressures[current]
    if best != current and cur is not None and pressures[best] <= cur:
        return current
    return best


def clearance(from_state: str, to_state: str, yellow_s: float, red_s: float) -> list[tuple[str, float]]:
    """Yellow, then all-red, for the links that lose green; links green in both
    phases keep it."""
    stop = [i for i, (a, b) in enumerate(zip(from_state, to_state)) if a in "Gg" and b not in "Gg"]
    if not stop:
        return []
    y = list(from_state)
    r = list(from_state)
    for i in stop:
        y[i], r[i] = "y", "r"
    out = [("".join(y), yellow_s if yellow_s > 0 else DEFAULT_YELLOW_S)]
    if red_s > 0:
        out.append(("".join(r), red_s))
    return out


# --------------------------------------------------------------------------- the controller

@dataclass
class _Signal:
    tls_id: str
    states: list[str]
    movements: list[list[Movement]]
    yellow_s: list[float]
    red_s: list[float]
    current: int = 0
    green_since: float = 0.0
    last_served: list[float] = field(default_factory=list)
    #: pending clearance: (state, until time), then ``target``
    pending: list[tuple[str, float]] = field(default_factory=list)
    target: int = -1
    next_decision: float = 0.0
    switches: int = 0


def _is_green(state: str) -> bool:
    return any(c in "Gg" for c in state) and not any(c in "yYu" for c in state)


class MaxPressureController(Controller):
    def __init__(self, spec: MaxPressureSpec):
        self.spec = spec
        self.interval_s = spec.interval_s
        self.signals: list[_Signal] = []
        self._out_lanes: set[str] = set()
        self._length: dict[str, float] = {}

    # -- setup
    def start(self, traci: Any) -> None:
        now = traci.simulation.getTime()
        wanted = set(self.spec.tls_ids)
        for tls in traci.trafficlight.getIDList():
            if wanted and tls not in wanted:
                continue
            sig = self._signal(traci, tls)
            if sig is None:
                continue
            sig.last_served = [now] * len(sig.states)
            self._green(traci, sig, sig.current, now)
            self.signals.append(sig)
        missing = wanted - {s.tls_id for s in self.signals}
        if missing:
            raise SignalProgramError(f"max_pressure: traffic lights {', '.join(sorted(missing))} have no program with "
                                     f"two green phases; remove them from tls_ids")
        for lane in self._out_lanes:
            self._length[lane] = traci.lane.getLength(lane)

    def _signal(self, traci: Any, tls: str) -> _Signal | None:
        prog = traci.trafficlight.getProgram(tls)
        logics = [l for l in traci.trafficlight.getAllProgramLogics(tls) if l.programID == prog]
        if not logics:
            return None
        phases = list(logics[0].phases)
        links = traci.trafficlight.getControlledLinks(tls)
        n = len(phases)
        states: list[str] = []
        yellow: list[float] = []
        red: list[float] = []
        for i, ph in enumerate(phases):
            if not _is_green(ph.state) or ph.state in states:
                continue
            y = r = 0.0
            for k in range(1, n):  # the clearance the program runs after this green
                nxt = phases[(i + k) % n]
                if _is_green(nxt.state):
                    break
                # a transition of hours (programs that never switch) is not one a driver sees
                if any(c in "yY" for c in nxt.state):
                    y += nxt.duration if nxt.duration <= LONGEST_TRANSITION_S else YELLOW_S
                else:
                    r += nxt.duration if nxt.duration <= LONGEST_TRANSITION_S else ALL_RED_S
            states.append(ph.state)
            yellow.append(y)
            red.append(r)
        if len(states) < 2:
            return None
        edge_of = {}
        fan_out: dict[tuple[str, str], set[str]] = {}  # (in lane, out edge) -> out lanes
        for conns in links:
            for in_lane, out_lane, _via in conns:
                if out_lane not in edge_of:
                    edge_of[out_lane] = traci.lane.getEdgeID(out_lane)
                fan_out.setdefault((in_lane, edge_of[out_lane]), set()).add(out_lane)
        movements: list[list[Movement]] = []
        for st in states:
            ms = []
            seen = set()
            for idx, ch in enumerate(st):
                if ch not in "Gg" or idx >= len(links):
                    continue
                for in_lane, out_lane, via in links[idx]:
                    if in_lane.startswith(":") or out_lane.startswith(":") or (in_lane, out_lane) in seen:
                        continue  # pedestrian crossings, duplicates
                    seen.add((in_lane, out_lane))
                    v = traci.lane.getMaxSpeed(in_lane)
                    if via:
                        v = min(v, traci.lane.getMaxSpeed(via))
                    out_edge = edge_of[out_lane]
                    ms.append(Movement(in_lane, out_lane, out_edge, v / (v * TAU_S + JAM_SPACING_M),
                                       1.0 / len(fan_out[(in_lane, out_edge)])))
                    self._out_lanes.add(out_lane)
            movements.append(ms)
        cur_phase = traci.trafficlight.getPhase(tls)
        # start in the current green, or the next one when the program is in a transition
        current = 0
        for k in range(n):
            st = phases[(cur_phase + k) % n].state
            if st in states:
                current = states.index(st)
                break
        return _Signal(tls, states, movements, yellow, red, current=current)

    # -- every interval
    def step(self, traci: Any, time_s: float) -> None:
        now = time_s
        observed = None  # lane data, read once per step when some signal decides
        for sig in self.signals:
            if sig.pending:
                if now + 1e-9 >= sig.pending[0][1]:
                    sig.pending.pop(0)
                    if sig.pending:
                        traci.trafficlight.setRedYellowGreenState(sig.tls_id, sig.pending[0][0])
                    else:
                        self._green(traci, sig, sig.target, now)
                if sig.pending:
                    continue
            sig.last_served[sig.current] = now
            if now + 1e-9 < sig.next_decision:
                continue
            sig.next_decision = now + self.spec.decision_s
            if observed is None:
                observed = _LaneView(traci, self.spec, self._length)
            queue, waiting_q, counts, jammed = observed.around(sig)
            pressures = self.pressures(traci, sig, queue, counts, jammed, now)
            waiting = [any(waiting_q.get((m.in_lane, m.out_edge), 0) > 0 and not jammed.get(m.out_lane, False)
                           for m in ms) for ms in sig.movements]
            nxt = choose_phase(pressures, waiting, sig.current, now, sig.green_since, sig.last_served, self.spec)
            if nxt == sig.current:
                continue
            steps = self.transition(traci, sig, nxt)
            sig.switches += 1
            sig.target = nxt
            t = now
            sig.pending = []
            for state, dur in steps:
                t += dur
                sig.pending.append((state, t))
            if sig.pending:
                traci.trafficlight.setRedYellowGreenState(sig.tls_id, sig.pending[0][0])
            else:
                self._green(traci, sig, nxt, now)

    def transition(self, traci: Any, sig: _Signal, nxt: int) -> list[tuple[str, float]]:
        """The states, with their durations, that lead from the current green to ``nxt``'s."""
        return clearance(sig.states[sig.current], sig.states[nxt], sig.yellow_s[sig.current], sig.red_s[sig.current])

    def pressures(self, traci: Any, sig: _Signal, queue, counts, jammed, now: float) -> list[float | None]:
        """Each green phase's pressure (None: nothing to serve); see :func:`phase_pressure`."""
        return [phase_pressure(ms, queue, counts, jammed) for ms in sig.movements]

    def finish(self, traci: Any) -> dict:
        """What the worker copies into the run's record."""
        return {"signals": len(self.signals), "switches": sum(s.switches for s in self.signals)}

    def _green(self, traci: Any, sig: _Signal, phase: int, now: float) -> None:
        sig.current, sig.green_since = phase, now
        sig.last_served[phase] = now
        sig.next_decision = now + self.spec.min_green_s
        traci.trafficlight.setRedYellowGreenState(sig.tls_id, sig.states[phase])



class _LaneView:
    """The lanes as they are this step, read from SUMO once per lane when a signal
    around it decides: queues per (incoming lane, next edge), all and halting;
    vehicles and jams on the outgoing lanes."""

    def __init__(self, traci: Any, spec: MaxPressureSpec, length: dict[str, float]):
        self.lane, self.veh = traci.lane, traci.vehicle
        self.spec, self.length = spec, length
        self.by_halting = spec.queue == "halting"
        self.queue: dict[tuple[str, str], float] = {}
        self.waiting: dict[tuple[str, str], int] = {}
        self.count: dict[str, float] = {}
        self.jammed: dict[str, bool] = {}
        self._in_done: set[str] = set()

    def around(self, sig: _Signal):
        for ms in sig.movements:
            for m in ms:
                if m.in_lane not in self._in_done:
                    self._read_in(m.in_lane)
                if m.out_lane not in self.count:
                    self._read_out(m.out_lane)
        return self.queue, self.waiting, self.count, self.jammed

    def _read_in(self, l: str) -> None:
        self._in_done.add(l)
        lane, veh = self.lane, self.veh
        if not lane.getLastStepVehicleNumber(l):
            return
        for v in lane.getLastStepVehicleIDs(l):
            route, i = veh.getRoute(v), veh.getRouteIndex(v)
            if i + 1 >= len(route):
                continue  # arrives on this edge
            key = (l, route[i + 1])
            halted = veh.getSpeed(v) < 0.1
            if halted:
                self.waiting[key] = self.waiting.get(key, 0) + 1
            if halted or not self.by_halting:
                self.queue[key] = self.queue.get(key, 0.0) + 1.0

    def _read_out(self, l: str) -> None:
        lane, veh = self.lane, self.veh
        n = lane.getLastStepVehicleNumber(l)
        h = lane.getLastStepHaltingNumber(l) if n else 0
        self.count[l] = float(h if self.by_halting else n)
        jam = False
        if self.spec.spillback_guard and h:
            jam = n * (lane.getLastStepLength(l) + MIN_GAP_M) >= self.spec.jam_fraction * self.length[l]
            if not jam:
                # full at its entry: the last vehicle stands within one car spacing of the start
                rear = min(lane.getLastStepVehicleIDs(l), key=veh.getLanePosition)
                jam = veh.getSpeed(rear) < 0.1 and veh.getLanePosition(rear) - veh.getLength(rear) < JAM_SPACING_M
        self.jammed[l] = jam

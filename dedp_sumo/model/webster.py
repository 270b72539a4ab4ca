"""Fixed-time programs from the demand (Webster 1958) for traffic lights whose own
program never switches within the horizon.

Scenarios meant for manual or external control give their phases durations of hours
(10,000 s is common): run as they are, one approach is green all day.  Scaling such a
program's greens changes nothing the model or SUMO can see, so the tool replaces it
by Webster's plan for the modelled demand, keeping the phases (states, order) and the
program's offset:

* each movement's flow ``q`` is the modelled vehicles whose routes take it, over the
  horizon, and its saturation flow ``s`` is its approach link's capacity;
* a green phase's flow ratio ``y`` is the largest ``q / s`` of the movements it
  serves, ``Y`` their sum over the green phases;
* the cycle is ``C = (1.5 L + 5) / (1 - Y)`` within [CYCLE_MIN_S, CYCLE_MAX_S], with
  ``L`` the yellow and all-red time plus a start-up loss per green, and the green
  time ``C - L_fixed`` is split in proportion to ``y`` (at least MIN_GREEN_S each).

Transitions that also last hours become 3 s (yellow) and 2 s (all red).

A program none of whose green phases serves a movement with modelled demand cannot be
fixed by any timing either: :func:`serve_unserved` adds a green phase per approach of
such movements, in which that approach alone is green (so it conflicts with no other
vehicle or crossing), with its yellow and all-red, and times the program by Webster.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from dedp_sumo.model.core import Model, SignalPhase, SignalPlan

CYCLE_MIN_S = 30.0
CYCLE_MAX_S = 150.0
MIN_GREEN_S = 5.0
#: start-up lost time per green phase in Webster's L (the HCM's default)
STARTUP_LOSS_S = 2.0
#: a transition (yellow, all red) longer than this is not one a driver sees
LONGEST_TRANSITION_S = 10.0
YELLOW_S, ALL_RED_S = 3.0, 2.0
#: programID of a replaced program (the model file shows what it runs)
PROGRAM_ID = "dedp_webster"
#: name prefix of a phase :func:`serve_unserved` added (then the approach's edge id)
ADDED_PHASE = "dedp_serves "


def never_switches(sp: SignalPlan, horizon_s: float) -> bool:
    """A fixed-time program with several green phases, one of which lasts the whole
    horizon: the others are never served."""
    greens = sp.green_phases
    return sp.kind == "static" and len(greens) > 1 and max(sp.phases[i].duration_s for i in greens) >= horizon_s


def movement_flows(model: Model) -> np.ndarray:
    """[E] modelled vehicles per second taking each link-to-link event, over the horizon."""
    index = {(e.src, e.dst): i for i, e in enumerate(model.events) if e.kind == "move"}
    n = np.zeros(len(model.events))
    for ag in model.agents:
        for leg in ag.legs:
            for a, b in zip(leg.route, leg.route[1:]):
                i = index.get((a, b))
                if i is not None:
                    n[i] += 1
    return n / max(model.time.end_s - model.time.begin_s, 1.0)


def _transition(ph: SignalPhase) -> SignalPhase:
    if ph.duration_s <= LONGEST_TRANSITION_S:
        return ph
    d = YELLOW_S if any(c in "yYu" for c in ph.state) else ALL_RED_S
    return dataclasses.replace(ph, duration_s=d, min_dur_s=d, max_dur_s=d)


def webster_program(model: Model, si: int, flows: np.ndarray) -> SignalPlan:
    """Signal ``si``'s phases timed by Webster's rule for the movement ``flows``."""
    sp = model.signals[si]
    greens = sp.green_phases
    y = dict.fromkeys(greens, 0.0)
    for e, ev in enumerate(model.events):
        if ev.signal != si or flows[e] <= 0:
            continue
        cap = model.locations[ev.src].flow_capacity_vps
        ratio = flows[e] / cap if cap > 0 and math.isfinite(cap) else 0.0
        for p in ev.phases:
            if p in y:
                y[p] = max(y[p], ratio)
    phases = [ph if i in y else _transition(ph) for i, ph in enumerate(sp.phases)]
    fixed = sum(ph.duration_s for i, ph in enumerate(phases) if i not in y)
    lost = fixed + STARTUP_LOSS_S * len(greens)
    Y = sum(y.values())
    cycle = CYCLE_MAX_S if Y >= 0.95 else (1.5 * lost + 5.0) / (1.0 - Y)
    cycle = min(CYCLE_MAX_S, max(CYCLE_MIN_S, cycle, fixed + MIN_GREEN_S * len(greens)))
    share = {p: (y[p] / Y if Y > 0 else 1.0 / len(greens)) for p in greens}
    spare = cycle - fixed - MIN_GREEN_S * len(greens)
    for p in greens:
        g = round(MIN_GREEN_S + spare * share[p], 1)
        phases[p] = dataclasses.replace(phases[p], duration_s=g, min_dur_s=MIN_GREEN_S, max_dur_s=cycle)
    return dataclasses.replace(sp, program_id=PROGRAM_ID, phases=tuple(phases))


def replace_never_switching(model: Model) -> Model:
    """The model with every program that never switches (:func:`never_switches`)
    replaced by Webster's plan for its demand (:data:`PROGRAM_ID` marks them)."""
    horizon = model.time.end_s - model.time.begin_s
    stuck = [i for i, sp in enumerate(model.signals) if never_switches(sp, horizon)]
    if not stuck:
        return model
    flows = movement_flows(model)
    signals = list(model.signals)
    for i in stuck:
        signals[i] = webster_program(model, i, flows)
    return dataclasses.replace(model, signals=tuple(signals))


def unserved(model: Model) -> list[tuple[str, str, str]]:
    """(light, from link, to link) of every signalised movement with modelled demand that
    no green phase of its light's program serves: its vehicles would wait for ever, in
    the model and in SUMO, whatever the timing."""
    flows = movement_flows(model)
    out = []
    for e, ev in enumerate(model.events):
        if ev.kind == "move" and ev.signal >= 0 and flows[e] > 0:
            if not set(ev.phases) & set(model.signals[ev.signal].green_phases):
                out.append((model.signals[ev.signal].id, model.locations[ev.src].source_id,
                            model.locations[ev.dst].source_id))
    return out


def replaced(model: Model) -> tuple[SignalPlan, ...]:
    return tuple(sp for sp in model.signals if sp.program_id == PROGRAM_ID)


def _served_alone(sp: SignalPlan, approach: str) -> tuple[SignalPhase, ...]:
    """A green for every connection of ``approach`` and red for all else, then its
    yellow and all-red; preceded by a yellow where the program ends on a green."""
    n = len(sp.phases[0].state)
    green = "".join("G" if i < len(sp.links) and sp.links[i][0] == approach else "r" for i in range(n))
    out = []
    last = sp.phases[-1]
    if last.is_green:
        y = "".join("y" if c in "Gg" else "r" for c in last.state)
        out.append(SignalPhase(y, YELLOW_S, YELLOW_S, YELLOW_S))
    name = ADDED_PHASE + approach
    out.append(SignalPhase(green, MIN_GREEN_S, MIN_GREEN_S, CYCLE_MAX_S, name=name))
    out.append(SignalPhase(green.replace("G", "y"), YELLOW_S, YELLOW_S, YELLOW_S, name=name))
    out.append(SignalPhase("r" * n, ALL_RED_S, ALL_RED_S, ALL_RED_S, name=name))
    return tuple(out)


def serve_unserved(model: Model) -> Model:
    """The model with a phase added for every approach with movements that no green
    phase serves (:func:`unserved`), that signal's program timed by Webster's plan."""
    stuck = unserved(model)
    if not stuck:
        return model
    flows = movement_flows(model)
    signals = list(model.signals)
    events = list(model.events)
    by_signal = {sp.id: i for i, sp in enumerate(signals)}
    approaches: dict[int, list[str]] = {}
    for tl, a, _b in stuck:
        approaches.setdefault(by_signal[tl], [])
        if a not in approaches[by_signal[tl]]:
            approaches[by_signal[tl]].append(a)
    for si, edges in approaches.items():
        for a in edges:
            sp = signals[si]
            added = _served_alone(sp, a)
            if not any(ph.is_green for ph in added):
                continue  # the program controls no connection of that approach
            green = len(sp.phases) + next(k for k, ph in enumerate(added) if ph.is_green)
            signals[si] = dataclasses.replace(sp, phases=sp.phases + added)
            for e, ev in enumerate(events):
                if ev.signal == si and model.locations[ev.src].source_id == a:
                    events[e] = dataclasses.replace(ev, phases=ev.phases + (green,))
    out = dataclasses.replace(model, signals=tuple(signals), events=tuple(events))
    for si in approaches:
        signals[si] = webster_program(out, si, flows)
    return dataclasses.replace(out, signals=tuple(signals))


def added_phases(model: Model) -> list[tuple[str, str]]:
    """(light, approach edge) of every phase :func:`serve_unserved` added."""
    return [(sp.id, ph.name[len(ADDED_PHASE):]) for sp in model.signals for ph in sp.phases
            if ph.is_green and ph.name.startswith(ADDED_PHASE)]

"""Linear per-step rewards of the DEDP, derived from the plans and Charypar-Nagel.

The paper's reward is ``R(s_t) = sum_m beta_t^m s_t^m``: a weight per individual,
location and step.  Per individual and step of ``dt`` seconds:

* on a road link: ``traveling * dt/3600`` (negative);
* at a facility, for the agents whose plan has an activity there: ``performing *
  dt/3600`` inside the activity's window, and ``-late_arrival * dt/3600`` extra inside
  the window after the latest start time (being elsewhere then is late, which is the
  same as rewarding presence, because the population is conserved);
* trip-only demand (one origin, one destination, as SUMO trips): still waiting at the
  origin after the desired departure costs ``traveling`` (departure delay), so the
  value is minus the total delay.

Activity windows: an intermediate activity runs from its latest start time (or the
planned arrival) for its typical duration, clipped by opening/closing times; the
first/last activities (home) fill the rest of the day.  A facility's weight is the
mean over the agents that use it.
"""
from __future__ import annotations

import numpy as np

from dedp_sumo.model.core import Model


def _planned_times(agent):
    """(start, end) in seconds of each activity as the plan schedules it."""
    t = 0.0
    out = []
    for i, a in enumerate(agent.activities):
        start = t
        if a.end_s is not None:
            end = a.end_s
        elif a.dur_s is not None:
            end = start + a.dur_s
        else:
            end = np.inf
        out.append((start, end))
        t = end
        if i < len(agent.legs) and agent.legs[i].dep_s is not None and a.end_s is None:
            t = agent.legs[i].dep_s
    return out


def reward_weights(model: Model, *, times_s: np.ndarray | None = None) -> np.ndarray:
    """``w[m, t]``: reward per individual at location m over the step ending at t.

    Returns an array of shape (M, steps + 1); column 0 (the initial state) is zero.
    """
    tg = model.time
    dt = tg.step_s
    if times_s is None:
        times_s = tg.begin_s + dt * np.arange(tg.steps + 1)
    mid = times_s - dt / 2  # the step ending at t covers (t - dt, t]
    M = len(model.locations)
    w = np.zeros((M, len(times_s)))
    users = np.zeros(M)
    sc = model.scoring
    perf, trav, late = sc.performing * dt / 3600, sc.traveling * dt / 3600, abs(sc.late_arrival) * dt / 3600
    for i, loc in enumerate(model.locations):
        if loc.is_link:
            w[i] = trav
    day = 24 * 3600.0
    for ag in model.agents:
        acts = ag.activities
        planned = _planned_times(ag)
        if len(acts) == 2:
            o, d = acts[0], acts[1]
            dep = o.end_s if o.end_s is not None else (ag.legs[0].dep_s or tg.begin_s)
            w[o.facility] += np.where(mid >= dep, trav, 0.0)
            users[o.facility] += 1
            users[d.facility] += 1
            continue
        busy = np.zeros(len(times_s), dtype=bool)
        for k in range(1, len(acts) - 1):
            a = acts[k]
            p = sc.params(a.type)
            start = p.latest_start_s if p.latest_start_s is not None else planned[k][0]
            end = start + p.typical_duration_s
            lo = max(start, p.opening_s) if p.opening_s is not None else start
            hi = min(end, p.closing_s) if p.closing_s is not None else end
            tod = np.mod(mid, day)
            inside = (tod >= lo) & (tod < hi)
            w[a.facility] += np.where(inside, perf, 0.0)
            if p.latest_start_s is not None:
                w[a.facility] += np.where(inside & (tod >= p.latest_start_s), late, 0.0)
            users[a.facility] += 1
            busy |= inside
        for a in {acts[0].facility, acts[-1].facility}:
            w[a] += np.where(busy, 0.0, perf)
            users[a] += 1
    fac = users > 0
    w[fac] /= users[fac, None]
    w[:, 0] = 0.0
    return w

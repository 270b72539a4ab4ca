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

from dataclasses import dataclass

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


@dataclass(frozen=True)
class ActivityTerms:
    """Charypar-Nagel's activity scores as functions of each facility's person-time.

    MATSim scores an activity by its duration, ``performing * t_typ * ln(dur / t0)``,
    wherever in the opening hours it lies.  :func:`reward_weights` instead rewards
    presence inside one fixed window per activity (from the latest start, for the
    typical duration), which is linear in the counts but not what is scored: people
    who work 06:30-14:30 score as well as those who work 09:00-17:00, and the window
    rewards staying until its end.  Here a facility's performing score is its users'
    score at their mean duration, ``N * g(T / N)``, where ``T`` is the person-time
    spent there inside the opening hours; lateness costs ``late_arrival`` per hour
    per user who has neither arrived nor left yet after the latest start.

    Per facility (the plan users' activity parameters there, averaged over them):

    * ``facility``, ``users``, ``departure`` (the facility's departure control or -1);
    * ``open_h[f, t]``: the hours of step t that count as performed (0 outside the
      opening hours; column 0, the initial state, is 0);
    * ``late_h[f, t]``: the hours of step t after the latest start (0 if none);
      ``late_window_h`` the same up to the latest start plus the typical duration, the
      window where presence stands in for "arrived" in the backward messages (which
      weigh counts per location and cannot see who has already left);
    * ``typical_h``, ``zero_h`` (t0), ``minimal_h`` per facility.

    ``travel`` is the per-individual, per-step weight of everything else: time on road
    links, and the departure delay of trip-only demand, as in :func:`reward_weights`.
    Using the mean duration ignores the spread of durations among a facility's users
    (the score is concave in each one's), and ``earliestEndTime`` is not modelled.
    """

    facility: np.ndarray
    users: np.ndarray
    departure: np.ndarray
    open_h: np.ndarray
    late_h: np.ndarray
    late_window_h: np.ndarray
    typical_h: np.ndarray
    zero_h: np.ndarray
    minimal_h: np.ndarray
    travel: np.ndarray
    performing: float
    late_arrival: float
    early_departure: float


def activity_terms(model: Model, *, times_s: np.ndarray | None = None) -> ActivityTerms | None:
    """The terms of the duration-based reward, or None without activity plans (only
    trip-only demand, whose reward is the delay alone)."""
    plans = [ag for ag in model.agents if len(ag.activities) > 2]
    if not plans or model.scoring.performing == 0.0:
        return None
    tg = model.time
    dt = tg.step_s
    if times_s is None:
        times_s = tg.begin_s + dt * np.arange(tg.steps + 1)
    tod = np.mod(times_s - dt / 2, 24 * 3600.0)
    sc = model.scoring
    dep_of = {d.facility: i for i, d in enumerate(model.departures)}
    acc: dict[int, list] = {}
    for ag in plans:
        seen = set()
        for a in ag.activities:
            if a.facility in seen:  # overnight home: one activity, one user
                continue
            seen.add(a.facility)
            acc.setdefault(a.facility, []).append(sc.params(a.type))
    fac = np.array(sorted(acc), dtype=np.int64)
    F, T = len(fac), len(times_s)
    open_h, late_h, window_h = np.zeros((F, T)), np.zeros((F, T)), np.zeros((F, T))
    typ, t0, mind = np.zeros(F), np.zeros(F), np.zeros(F)
    users = np.zeros(F)
    for i, f in enumerate(fac):
        ps = acc[int(f)]
        users[i] = len(ps)
        for p in ps:
            inside = np.ones(T, dtype=bool)
            if p.opening_s is not None:
                inside &= tod >= p.opening_s
            if p.closing_s is not None:
                inside &= tod < p.closing_s
            open_h[i] += inside * dt / 3600.0
            if p.latest_start_s is not None:
                late_h[i] += (tod >= p.latest_start_s) * dt / 3600.0
                window_h[i] += ((tod >= p.latest_start_s) & (tod < p.latest_start_s + p.typical_duration_s)) * dt / 3600.0
            typ[i] += p.typical_duration_s / 3600.0
            t0[i] += p.typical_duration_s * np.exp(-1.0 / p.priority) / 3600.0
            mind[i] += (p.minimal_duration_s or 0.0) / 3600.0
    n = users[:, None]
    open_h, late_h, window_h = open_h / n, late_h / n, window_h / n
    open_h[:, 0] = late_h[:, 0] = window_h[:, 0] = 0.0
    is_link = np.array([l.is_link for l in model.locations])
    travel = np.where(is_link[:, None], sc.traveling * dt / 3600, 0.0) * np.ones(T)
    # trip-only demand keeps its departure-delay weight (per individual at the facility,
    # as in reward_weights)
    trip_w, everyone = np.zeros((len(is_link), T)), np.zeros(len(is_link))
    for ag in model.agents:
        for f in {a.facility for a in ag.activities}:
            everyone[f] += 1
        if len(ag.activities) == 2:
            o = ag.activities[0]
            depart = o.end_s if o.end_s is not None else (ag.legs[0].dep_s or tg.begin_s)
            trip_w[o.facility] += np.where(times_s - dt / 2 >= depart, sc.traveling * dt / 3600, 0.0)
    travel += trip_w / np.maximum(everyone, 1.0)[:, None]
    travel[:, 0] = 0.0
    return ActivityTerms(
        facility=fac, users=users, departure=np.array([dep_of.get(int(f), -1) for f in fac], dtype=np.int64),
        open_h=open_h, late_h=late_h, late_window_h=window_h, typical_h=typ / users, zero_h=t0 / users, minimal_h=mind / users,
        travel=travel, performing=sc.performing, late_arrival=-abs(sc.late_arrival), early_departure=-abs(sc.early_departure),
    )

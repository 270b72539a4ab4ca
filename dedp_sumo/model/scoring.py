"""Charypar-Nagel plan scoring as current MATSim computes it (ep-notes section 6).

A plan's score is the sum of its activity scores and its leg scores:

* **performing** ``beta_perf * t_typ * ln(dur / t0)`` for ``dur >= t0`` with
  ``t0 = t_typ * exp(-1 / priority)`` (MATSim's "relative" typical-duration score
  computation), continued linearly below ``t0`` with the slope at ``t0``
  (``beta_perf * t_typ / t0`` per hour), down to ``dur = 0``;
* only the time inside the opening hours counts as performed (time outside them
  costs ``waiting`` per hour, 0 by default); an activity entirely outside its
  opening hours is not performed (duration 0);
* **late arrival** ``late_arrival`` per hour the (clipped) start is after
  ``latestStartTime``; **early departure** ``early_departure`` per hour the end is
  before ``earliestEndTime``, and per hour the duration falls short of
  ``minimalDuration`` (both 0 with MATSim's defaults);
* **overnight**: when the first and last activity have the same type they are
  scored as one activity from the last arrival to the first departure + 24 h;
  otherwise the first runs from 00:00 and the last until 24:00;
* **traveling** ``traveling`` per hour of every leg.

All times are seconds since midnight; marginal utilities are per hour.
"""
from __future__ import annotations

import math
from typing import Sequence

from dedp_sumo.model.core import ActivityParams, Model, Scoring

DAY_S = 24 * 3600.0


def zero_utility_duration_s(p: ActivityParams) -> float:
    """``t0 = t_typ * exp(-1 / priority)`` (4.41 h for 12 h, 2.94 h for 8 h)."""
    return p.typical_duration_s * math.exp(-1.0 / p.priority)


def performing_utility(sc: Scoring, p: ActivityParams, duration_s: float) -> float:
    """The log utility of performing for ``duration_s`` (linear below ``t0``)."""
    if sc.performing == 0.0:
        return 0.0
    typ_h = p.typical_duration_s / 3600.0
    t0_h = zero_utility_duration_s(p) / 3600.0
    dur_h = max(duration_s, 0.0) / 3600.0
    if dur_h >= t0_h:
        return sc.performing * typ_h * math.log(dur_h / t0_h)
    slope = sc.performing * typ_h / t0_h  # utils per hour at t0
    return -slope * (t0_h - dur_h)


def activity_score(sc: Scoring, activity_type: str, arrival_s: float, departure_s: float) -> float:
    """Score of one activity performed from ``arrival_s`` to ``departure_s``
    (MATSim's ``CharyparNagelActivityScoring.calcActScore``)."""
    p = sc.params(activity_type)
    start, end = arrival_s, departure_s
    if p.opening_s is not None and arrival_s < p.opening_s:
        start = p.opening_s
    if p.closing_s is not None and p.closing_s < departure_s:
        end = p.closing_s
    if p.opening_s is not None and p.closing_s is not None and (p.opening_s > departure_s or p.closing_s < arrival_s):
        start = end = departure_s  # could not perform the activity at all
    duration = end - start
    score = 0.0
    if arrival_s < start:  # waiting for the opening
        score += sc.waiting / 3600.0 * (start - arrival_s)
    if p.latest_start_s is not None and start > p.latest_start_s:
        score += sc.late_arrival / 3600.0 * (start - p.latest_start_s)
    score += performing_utility(sc, p, duration)
    if p.earliest_end_s is not None and end < p.earliest_end_s:
        score += sc.early_departure / 3600.0 * (p.earliest_end_s - end)
    if end < departure_s:  # waiting after the closing
        score += sc.waiting / 3600.0 * (departure_s - end)
    if p.minimal_duration_s is not None and duration < p.minimal_duration_s:
        score += sc.early_departure / 3600.0 * (p.minimal_duration_s - duration)
    return score


def _scoring(model_or_scoring: Model | Scoring) -> Scoring:
    return model_or_scoring.scoring if isinstance(model_or_scoring, Model) else model_or_scoring


def score_plan(
    model_or_scoring: Model | Scoring,
    activities: Sequence[tuple[str, float | None, float | None]],
    travel_s: Sequence[float],
) -> float:
    """Charypar-Nagel score of one executed plan.

    ``activities`` lists ``(type, arrival_s, departure_s)``; the first activity's
    arrival and the last one's departure are None (start and end of the day).
    ``travel_s`` gives the duration of each leg.
    """
    sc = _scoring(model_or_scoring)
    acts = list(activities)
    if not acts:
        raise ValueError("a plan needs at least one activity")
    score = sum(sc.traveling / 3600.0 * t for t in travel_s)
    if len(acts) == 1:
        typ, arr, dep = acts[0]
        return score + activity_score(sc, typ, 0.0 if arr is None else arr, DAY_S if dep is None else dep)
    for typ, arr, dep in acts[1:-1]:
        if arr is None or dep is None:
            raise ValueError(f"intermediate activity '{typ}' needs an arrival and a departure time")
        score += activity_score(sc, typ, arr, dep)
    (t_first, a_first, d_first), (t_last, a_last, d_last) = acts[0], acts[-1]
    if d_first is None or a_last is None:
        raise ValueError("the first activity needs a departure and the last an arrival time")
    if t_first == t_last and a_first is None and d_last is None:
        score += activity_score(sc, t_last, a_last, d_first + DAY_S)
    else:
        score += activity_score(sc, t_first, 0.0 if a_first is None else a_first, d_first)
        score += activity_score(sc, t_last, a_last, DAY_S if d_last is None else d_last)
    return score


def score_agent(
    model: Model,
    agent_index: int,
    arrivals: Sequence[float | None],
    departures: Sequence[float | None],
) -> float:
    """Score ``model.agents[agent_index]`` for the given arrival/departure times.

    ``arrivals`` and ``departures`` have one entry per activity (the first arrival
    and the last departure may be None) or one per leg (arrivals at activities
    1..n-1, departures from activities 0..n-2).  Leg ``i`` takes
    ``arrivals[i+1] - departures[i]``.
    """
    ag = model.agents[agent_index]
    n = len(ag.activities)
    arr, dep = list(arrivals), list(departures)
    if len(arr) == n - 1:
        arr = [None] + arr
    if len(dep) == n - 1:
        dep = dep + [None]
    if len(arr) != n or len(dep) != n:
        raise ValueError(f"agent {ag.id} has {n} activities; give {n} or {n - 1} arrivals and departures")
    travel = []
    for i in range(n - 1):
        if dep[i] is None or arr[i + 1] is None:
            raise ValueError(f"agent {ag.id}: leg {i} needs a departure and an arrival time")
        travel.append(arr[i + 1] - dep[i])
    acts = [(a.type, arr[i], dep[i]) for i, a in enumerate(ag.activities)]
    return score_plan(model.scoring, acts, travel)

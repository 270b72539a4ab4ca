"""What SUMO measured in one run, and the aggregate over seeds.

Per run, from ``tripinfo`` (written with ``--tripinfo-output.write-unfinished`` and
``--tripinfo-output.write-undeparted``, so that every vehicle appears once):

* ``delay_s``: mean over all vehicles of ``timeLoss + departDelay``; a vehicle that was
  never inserted counts ``end - depart`` (SUMO writes it with ``depart="-1"`` and
  ``departDelay = end - depart``), as the common benchmark defines average delay;
* ``travel_time_s``: mean ``duration - stopTime`` of the arrived vehicles (activities
  as parking stops are not travel);
* ``waiting_time_s``: mean ``waitingTime`` of the inserted vehicles (SUMO excludes
  scheduled stops);
* ``arrived``, ``never_inserted``, ``vehicles`` (SUMO vehicles, after ``--scale``);
* ``score``: for scenarios with activity plans, the mean Charypar-Nagel score per
  vehicle (:mod:`dedp_sumo.model.scoring`), from SUMO's own times: the home activity
  ends at the (planned) departure, each activity runs from the parking stop's
  ``started`` to its ``ended`` (``stop-output``), the last starts at ``arrival``.  A
  plan not completed by the end of the simulation has its missing arrivals and
  departures at the end, so the unfinished leg counts as travel until then.

Over seeds: the mean and a 95 % confidence interval from Student's t.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from dedp_sumo.importers import safexml
from dedp_sumo.model.core import Model
from dedp_sumo.model.scoring import score_agent

#: the metrics every policy reports (report.json "policies" keys)
METRIC_KEYS = ("delay_s", "travel_time_s", "waiting_time_s", "arrived", "never_inserted", "score")


@dataclass(frozen=True)
class Trip:
    """One SUMO vehicle's tripinfo; times in seconds, None where it did not happen."""

    id: str
    planned_depart_s: float
    depart_s: float | None
    arrival_s: float | None
    depart_edge: str
    arrival_edge: str
    duration_s: float
    stop_time_s: float
    time_loss_s: float
    depart_delay_s: float
    waiting_time_s: float


@dataclass(frozen=True)
class Stop:
    edge: str
    act_type: str
    started_s: float
    ended_s: float | None


def _edge(lane: str | None) -> str:
    return (lane or "").rpartition("_")[0] if lane and "_" in lane else (lane or "")


def read_tripinfo(path: Path, end_s: float) -> list[Trip]:
    trips = []
    for ev, el in safexml.iter_elements(path, {"tripinfo"}):
        if ev != "end":
            continue
        g = lambda k, d=0.0: float(el.get(k, d))
        depart = g("depart", -1.0)
        arrival = g("arrival", -1.0)
        delay = g("departDelay")
        inserted = depart >= 0
        trips.append(Trip(
            id=el.get("id"),
            # SUMO reports departDelay = insertion (or end) - the wanted departure
            planned_depart_s=(depart if inserted else end_s) - delay,
            depart_s=depart if inserted else None,
            arrival_s=arrival if arrival >= 0 else None,
            depart_edge=_edge(el.get("departLane")),
            arrival_edge=_edge(el.get("arrivalLane")),
            duration_s=g("duration"),
            stop_time_s=g("stopTime"),
            time_loss_s=g("timeLoss"),
            depart_delay_s=delay,
            waiting_time_s=g("waitingTime"),
        ))
        el.clear()
    return trips


def read_stops(path: Path | None) -> dict[str, list[Stop]]:
    out: dict[str, list[Stop]] = {}
    if path is None or not Path(path).is_file():
        return out
    for ev, el in safexml.iter_elements(path, {"stopinfo"}):
        if ev != "end":
            continue
        ended = float(el.get("ended", -1))
        out.setdefault(el.get("id"), []).append(
            Stop(_edge(el.get("lane")), el.get("actType", ""), float(el.get("started", -1)), ended if ended >= 0 else None))
        el.clear()
    for v in out.values():
        v.sort(key=lambda s: s.started_s)
    return out


def vehicle_delay(t: Trip, end_s: float) -> float:
    if t.depart_s is None:
        return end_s - t.planned_depart_s
    return t.time_loss_s + t.depart_delay_s


class AgentIndex:
    """SUMO vehicle id -> model agent index (``--scale`` clones are ``<id><suffix><n>``)."""

    def __init__(self, model: Model | None, suffix: str = "."):
        self.by_id = {a.id: i for i, a in enumerate(model.agents)} if model is not None else {}
        self.suffix = suffix

    def __call__(self, vid: str) -> int | None:
        i = self.by_id.get(vid)
        if i is None and self.suffix in vid:
            base, _, n = vid.rpartition(self.suffix)
            if n.isdigit():
                i = self.by_id.get(base)
        return i


def _activity_times(model: Model, ai: int, t: Trip, stops: Sequence[Stop], end_s: float):
    """Arrivals and departures per activity of agent ``ai`` as SUMO ran them."""
    n = len(model.agents[ai].activities)
    acts = [s for s in stops if s.act_type] if any(s.act_type for s in stops) else list(stops)
    arr: list[float | None] = [None] * n
    dep: list[float | None] = [None] * n
    dep[0] = t.planned_depart_s
    for i in range(1, n - 1):
        if i - 1 < len(acts):
            arr[i] = acts[i - 1].started_s
            dep[i] = acts[i - 1].ended_s
    if n > 1:
        arr[n - 1] = t.arrival_s
    for i in range(1, n):
        if arr[i] is None:
            arr[i] = end_s
        if i < n - 1 and dep[i] is None:
            dep[i] = max(arr[i], end_s)
    return arr, dep


def run_metrics(trips: Sequence[Trip], stops: dict[str, list[Stop]], end_s: float, model: Model | None = None,
                has_plans: bool = False, suffix: str = ".") -> dict[str, float | None]:
    n = len(trips)
    inserted = [t for t in trips if t.depart_s is not None]
    arrived = [t for t in trips if t.arrival_s is not None]
    mean = lambda xs: float(np.mean(xs)) if len(xs) else float("nan")
    m: dict[str, float | None] = {
        "vehicles": n,
        "arrived": len(arrived),
        "never_inserted": n - len(inserted),
        "unfinished": len(inserted) - len(arrived),
        "delay_s": mean([vehicle_delay(t, end_s) for t in trips]),
        "travel_time_s": mean([t.duration_s - t.stop_time_s for t in arrived]),
        "waiting_time_s": mean([t.waiting_time_s for t in inserted]),
        "time_loss_s": mean([t.time_loss_s for t in inserted]),
        "depart_delay_s": mean([t.depart_delay_s for t in inserted]),
        "end_s": end_s,
        "score": None,
    }
    if has_plans and model is not None:
        idx = AgentIndex(model, suffix)
        scores = []
        for t in trips:
            ai = idx(t.id)
            if ai is None:
                continue
            arr, dep = _activity_times(model, ai, t, stops.get(t.id, ()), end_s)
            scores.append(score_agent(model, ai, arr, dep))
        m["score"] = mean(scores) if scores else None
        m["scored"] = len(scores)
    return m


# --------------------------------------------------------------------------- counts at facilities


def facility_counts(trips: Sequence[Trip], stops: dict[str, list[Stop]], model: Model, times: np.ndarray,
                    edge_to_source: dict[str, str], suffix: str = ".") -> tuple[np.ndarray, np.ndarray]:
    """Vehicles at every model location that is a facility, at each of ``times``.

    A vehicle is at its first activity's facility until SUMO inserts it (waiting for
    insertion is not yet on the road, as in the model), at an activity's facility while
    parked at its stop, and at the last activity's facility from its arrival on.
    Returns ``(counts [T, M] with links left 0, mapped [T])``: ``mapped`` counts the
    vehicles whose facilities are known (the population the counts refer to).
    """
    T, M = len(times), len(model.locations)
    diff = np.zeros((T + 1, M))
    total = np.zeros(T + 1)
    loc_index = model.location_index()
    idx = AgentIndex(model, suffix)
    at = lambda x: int(np.searchsorted(times, x, side="left"))

    def add(loc: int | None, a: float | None, b: float | None) -> None:
        """At ``loc`` from ``a`` (None: the start) until ``b`` (None: forever)."""
        if loc is None:
            return
        i = 0 if a is None else at(a)
        j = T if b is None else at(b)
        if j > i:
            diff[i, loc] += 1
            diff[j, loc] -= 1

    def fac(kind: str, edge: str) -> int | None:
        return loc_index.get(f"fac:{kind}@{edge_to_source.get(edge, edge)}")

    for t in trips:
        ai = idx(t.id)
        vst = stops.get(t.id, ())
        if ai is not None:
            acts = model.agents[ai].activities
            facs = [a.facility for a in acts]
            act_stops = [s for s in vst if s.act_type] if any(s.act_type for s in vst) else list(vst)
            mids = list(zip(facs[1:-1], act_stops))
            last = facs[-1]
            first = facs[0]
        else:
            first = fac("origin", t.depart_edge) if t.depart_edge else None
            last = fac("destination", t.arrival_edge) if t.arrival_edge else None
            mids = [(fac(s.act_type, s.edge), s) for s in vst if s.act_type]
            if first is None and last is None:
                continue
        total[0] += 1
        add(first, None, t.depart_s)
        for loc, s in mids:
            add(loc, s.started_s, s.ended_s)
        if t.arrival_s is not None:
            add(last, t.arrival_s, None)
    counts = np.cumsum(diff, axis=0)[:T]
    mapped = np.cumsum(total)[:T]
    return counts, mapped


# --------------------------------------------------------------------------- aggregation over seeds

# two-sided 95 % quantiles of Student's t, df = 1..30
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
         2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t975(df: int) -> float:
    if df < 1:
        return math.nan
    if df <= len(_T975):
        return _T975[df - 1]
    z = 1.959964  # Cornish-Fisher expansion around the normal quantile (error < 1e-4 for df > 30)
    return z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)


def interval(values: Iterable[float | None]) -> dict[str, float | int | None]:
    """Mean and 95 % t-interval of the finite values (None when there are none)."""
    xs = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if not xs:
        return {"mean": None, "lo": None, "hi": None, "n": 0}
    m = float(np.mean(xs))
    if len(xs) < 2:
        return {"mean": m, "lo": None, "hi": None, "n": 1}
    h = t975(len(xs) - 1) * float(np.std(xs, ddof=1)) / math.sqrt(len(xs))
    return {"mean": m, "lo": m - h, "hi": m + h, "n": len(xs)}

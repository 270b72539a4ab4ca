"""The mean delay per vehicle the model predicts, as SUMO measures it (``delay_s`` of
:mod:`dedp_sumo.replay.metrics`: timeLoss + departDelay, end - depart if never inserted).

From the expected counts per location of the user's model at the time points 0..H (in
model individuals), and per departure control the planned and the expected cumulative
departures at the end of every step (``[D, H]``: the policy tables' ``planned_curve``,
which the replay departs by, and ``departure_curve``):

* on road: ``dt`` times the counts on road links at the time points 1..H (a vehicle that
  enters a link in one step and leaves it in the next was on it one step);
* free flow: per departure control, the departures the model made times the mean
  free-flow time of the routes the replay drives for the legs planned there;
* backlog: ``dt`` times, per step and control, ``min(planned - departed, present)``: who
  is due to have left and still waits at the facility (SUMO's departDelay; one due but
  not back yet is on the road, and counts there).

* driver loss: per departure control, the departures times the mean time SUMO's cars
  lose on those routes even with the road to themselves (Krauss's dawdling: a share of
  each link's free-flow time by its speed, :data:`DRIVER_LOSS`), which SUMO's timeLoss
  counts and the model's free flow does not.

``delay_s = (on road - free flow + backlog + driver loss) / vehicles``, the vehicles
being the agents whose first leg is planned inside the horizon.  Each term and the count are in model
individuals (1/f vehicles each), so their ratio is the mean per SUMO vehicle.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from dedp_sumo.model.core import Model
from dedp_sumo.model.schedule import leg_free_flow_s, planned_legs

#: SUMO's default car alone on a road (Krauss, sigma 0.5) drives this much below its
#: desired speed (m/s) at these lane speeds (m/s): tools/calibrate_driver_loss.py,
#: benchmarks/driver_loss.json
DRIVER_LOSS = ((8.33, 0.876), (13.89, 0.732), (19.44, 0.694), (27.78, 0.693), (36.11, 0.700))


def driver_loss_s(model: Model, route) -> float:
    """The time SUMO's cars lose to dawdling along ``route`` (link locations), alone."""
    speeds, deficits = zip(*DRIVER_LOSS)
    out = 0.0
    for i in route:
        loc = model.locations[i]
        v = loc.freespeed_mps
        if loc.kind == "link" and v > 0 and np.isfinite(v):
            out += float(np.interp(v, speeds, deficits)) / v * loc.free_flow_time_s
    return out


def predicted_delay(model: Model, counts: np.ndarray, planned: np.ndarray | None, departed: np.ndarray,
                    routes: Mapping[tuple[int, int], Sequence[int]] | None = None) -> dict:
    """``counts`` [H+1, M] in model order; ``planned`` and ``departed`` [D, H] (planned
    None: the replay departs as the model did, no backlog); ``routes``: the route the
    replay drives for a leg (agent, leg), where it is not the demand's own.  Returns the
    mean delay per vehicle (``delay_s``), its four terms per vehicle, and the SUMO vehicles."""
    routes = routes or {}
    tg = model.time
    dt, H = tg.step_s, tg.steps
    counts = np.asarray(counts, dtype=float)
    departed = np.asarray(departed, dtype=float).reshape(len(model.departures), H)
    planned = departed if planned is None else np.asarray(planned, dtype=float).reshape(departed.shape)
    on_road = dt * float(counts[1:, list(model.road_links)].sum())
    free_flow, loss, vehicles = 0.0, 0.0, 0
    for c, legs in enumerate(planned_legs(model)):
        inside = [(a, i) for _, dep, a, i in legs if dep < tg.end_s]  # as the policy's curve counts them
        vehicles += sum(1 for _, i in inside if i == 0)
        if inside and H:
            taken = [routes.get((a, i), model.agents[a].legs[i].route) for a, i in inside]
            free_flow += float(departed[c, -1]) * float(np.mean([leg_free_flow_s(model, r) for r in taken]))
            loss += float(departed[c, -1]) * float(np.mean([driver_loss_s(model, r) for r in taken]))
    present = counts[1:, [d.facility for d in model.departures]].T  # [D, H]
    backlog = dt * float(np.minimum(np.clip(planned - departed, 0.0, None), present).sum()) if H else 0.0
    per = lambda x: x / vehicles if vehicles else None
    return {"delay_s": per(on_road - free_flow + backlog + loss), "on_road_s": per(on_road),
            "free_flow_s": per(free_flow), "backlog_s": per(backlog), "driver_loss_s": per(loss),
            "vehicles": vehicles / model.sample_factor}

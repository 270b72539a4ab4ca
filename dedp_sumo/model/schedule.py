"""The scenario's own schedule as event rates (the ``original`` policy).

A departure table reproduces the plans' departure times in expectation: in each
step, the hazard of leaving a facility is the planned departures over the agents
planned to be there and still to leave.
"""
from __future__ import annotations


import numpy as np

from dedp_sumo.model.core import Model


def leg_free_flow_s(model: Model, route) -> float:
    return sum(model.locations[i].free_flow_time_s for i in route)


def planned_legs(model: Model):
    """Per departure control: (planned arrival, planned departure, agent, leg), indices
    of every leg that starts at its facility, arriving at free flow after the previous leg."""
    fac_to_ctrl = {d.facility: i for i, d in enumerate(model.departures)}
    spells: list[list[tuple[float, float, int, int]]] = [[] for _ in model.departures]
    for a, ag in enumerate(model.agents):
        t = model.time.begin_s
        for i, act in enumerate(ag.activities[:-1]):
            arrive = t
            if act.end_s is not None:
                dep = act.end_s
            elif act.dur_s is not None:
                dep = arrive + act.dur_s
            elif ag.legs[i].dep_s is not None:
                dep = ag.legs[i].dep_s
            else:
                dep = arrive
            dep = max(dep, arrive)
            if act.facility in fac_to_ctrl:
                spells[fac_to_ctrl[act.facility]].append((arrive, dep, a, i))
            t = dep + leg_free_flow_s(model, ag.legs[i].route)
    return spells


def planned_departures(model: Model):
    """Per departure control: lists of (planned arrival, planned departure) in seconds."""
    return [[(a, d) for a, d, _, _ in legs] for legs in planned_legs(model)]


def planned_departure_rates(model: Model, max_rate: float = 1.0) -> np.ndarray:
    """``[n_departures, steps]`` departure rates (per individual and second)."""
    tg = model.time
    edges = tg.begin_s + tg.step_s * np.arange(tg.steps + 1)
    rates = np.zeros((len(model.departures), tg.steps))
    for c, spells in enumerate(planned_departures(model)):
        if not spells:
            continue
        arr = np.array([s[0] for s in spells])
        dep = np.array([s[1] for s in spells])
        # departures in step t: dep in [edges[t], edges[t+1]); present: arrived before the step ends, not left
        dep_idx = np.clip(np.searchsorted(edges, dep, side="right") - 1, 0, tg.steps - 1)
        n_dep = np.bincount(dep_idx, minlength=tg.steps).astype(float)
        arr_idx = np.clip(np.searchsorted(edges, arr, side="right") - 1, 0, tg.steps - 1)
        present = np.cumsum(np.bincount(arr_idx, minlength=tg.steps)) - np.concatenate([[0], np.cumsum(n_dep)[:-1]])
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(present > 0, n_dep / present, 0.0)
        frac = np.clip(frac, 0.0, 1 - 1e-6)
        rates[c] = np.minimum(-np.log1p(-frac) / tg.step_s, max_rate)
    return rates

"""The duration-based reward (``optimize --reward durations``).

* On given mean trajectories it is exactly Charypar-Nagel's score of the
  corresponding plan (:mod:`dedp_sumo.model.scoring`, written independently):
  performing inside opening hours, lateness, the overnight home activity, short
  durations below t0 and travel.
* The EP objective built on it is differentiable: its autograd gradient matches
  central finite differences, and the value of ``ep_value`` equals the forward pass's.
* On SynthTown the model's score of the plans' own schedule is SUMO's measured one.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from dedp_sumo.inference.compiled import compile_model
from dedp_sumo.inference.ep import ActivityScore, Engine, Objective, backward_messages, ep_value, forward_messages
from dedp_sumo.model.reward import activity_terms
from dedp_sumo.model.scoring import score_plan
from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
from dedp_sumo.optim.policies import ControlMap, TablePolicy
from dedp_sumo.errors import ConfigError

from models import commute_model

F64 = torch.float64
ROOT = Path(__file__).resolve().parents[1]


def _trajectory(model, cm, n, home_dep, work_arr, work_dep, home_arr):
    """Mean counts [H+1, M] (flat order) and cumulative departures per control for
    ``n`` people keeping one schedule (minutes since midnight; the state at step t
    stands for minute (t - 1, t])."""
    H = cm.H
    pos = {l.id: int(cm.position[i]) for i, l in enumerate(model.locations)}
    home = next(l.id for l in model.locations if not l.is_link and "home" in l.id)
    work = next(l.id for l in model.locations if not l.is_link and "work" in l.id)
    x = np.zeros((H + 1, cm.M))
    dep = np.zeros((H + 1, len(model.departures)))
    ctrl = {model.locations[d.facility].id: i for i, d in enumerate(model.departures)}
    for t in range(H + 1):
        if t <= home_dep or t > home_arr:
            x[t, pos[home]] = n
        elif t <= work_arr:
            x[t, pos["link:a"]] = n
        elif t <= work_dep:
            x[t, pos[work]] = n
        else:
            x[t, pos["link:b"]] = n
        dep[t, ctrl[home]] = n if t > home_dep else 0
        dep[t, ctrl[work]] = n if t > work_dep else 0
    return torch.as_tensor(x, dtype=F64), torch.as_tensor(dep, dtype=F64)


@pytest.mark.parametrize("schedule", [
    (450, 480, 960, 990),     # on time, 8 h at work
    (540, 570, 1140, 1170),   # 30 min late, works past closing (18:00)
    (600, 630, 720, 750),     # 2 h at work: below t0 (2.94 h) and the minimal duration
    (330, 360, 780, 800),     # arrives before opening (07:00)
])
def test_activity_score_is_the_charypar_nagel_score(schedule):
    model = commute_model(n_agents=4, steps=1440, step_s=60.0)
    cm = compile_model(model, dtype=F64)
    score = ActivityScore(activity_terms(model), cm)
    x, dep = _trajectory(model, cm, 4, *schedule)
    acc = score.start()
    travel = 0.0
    for t in range(1, cm.H + 1):
        acc = score.add(t, x[t], dep[t], acc)
        travel += float((score.travel[:, t] * x[t]).sum())
    got = float(score.total(acc)) + travel
    hd, wa, wd, ha = (60.0 * m for m in schedule)
    want = 4 * score_plan(model.scoring, [("home", None, hd), ("work", wa, wd), ("home", ha, None)], [wa - hd, ha - wd])
    assert got == pytest.approx(want, rel=1e-9, abs=1e-9)


def _setup(model):
    cm = compile_model(model, dtype=F64)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False)
    cmap = ControlMap(model, cm, ("departures",), departure_interval_s=3 * model.time.step_s)
    pol = TablePolicy(cmap)
    return cm, eng, pol


def test_durations_objective_gradient_matches_finite_differences():
    model = commute_model(n_agents=3, steps=144, step_s=600.0, cap=0.005)  # one car per 200 s: the commute queues
    cm, eng, pol = _setup(model)
    obj = Objective(activity=ActivityScore(activity_terms(model), cm))
    with torch.no_grad():
        pol.dep.normal_(0.0, 0.5, generator=torch.Generator().manual_seed(3))
    betas = backward_messages(eng, pol, forward_messages(eng, pol, objective=obj), objective=obj)
    v = ep_value(eng, pol, betas, obj, chunk=7)
    assert float(v) == pytest.approx(forward_messages(eng, pol, betas, obj).value, rel=1e-10)
    v.backward()
    g = pol.dep.grad.clone()
    flat = g.flatten()
    idx = torch.argsort(flat.abs(), descending=True)[:4].tolist() + [int(torch.argmin(flat.abs()))]
    h = 1e-5
    for i in idx:
        with torch.no_grad():
            p = pol.dep.view(-1)
            p[i] += h
            up = float(ep_value(eng, pol, betas, obj))
            p[i] -= 2 * h
            dn = float(ep_value(eng, pol, betas, obj))
            p[i] += h
        assert (up - dn) / (2 * h) == pytest.approx(float(flat[i]), rel=1e-4, abs=1e-6)
    assert flat.abs().max() > 1e-3  # the test exercises a non-trivial gradient


def test_durations_needs_finite_objective_and_adam():
    model = commute_model()
    with pytest.raises(ConfigError, match="--objective finite"):
        EPOptimizer(model, OptimizeConfig(reward="durations", objective="discounted", gamma=0.99))
    with pytest.raises(ConfigError, match="--method adam"):
        EPOptimizer(model, OptimizeConfig(reward="durations", method="em"))


def test_synthtown_plans_score_in_the_model_is_sumo_s(tmp_path, monkeypatch):
    """The plans' own schedule: the model's duration score per agent, against the
    Charypar-Nagel score SUMO measures for it (127.27 +- 0.11 over 5 seeds,
    `validate` on the bundled conversion; the linear reward is in other units)."""
    from dedp_sumo.commands.import_network import import_network

    # one pass, eagerly: compiling SynthTown's step for it costs far more (~60 s cold)
    monkeypatch.setenv("DEDP_COMPILE", "0")

    st = ROOT / "networks" / "synthtown"
    from dedp_sumo.model.io import load_model

    # memoryless links' extra half step per link happens to match the 165-170 s SUMO's
    # trips lose each; cells run them at free flow, 1.1 utils per agent too high
    for road, tol in (("cells", 1.5), ("memoryless", 0.6)):
        out = tmp_path / f"st-{road}.json"
        import_network(st / "network.xml", out, plans=st / "plans.xml", sample_factor=0.2, road_cells=road == "cells")
        opt = EPOptimizer(load_model(out), OptimizeConfig(reward="durations", controls=("departures",)))
        value = opt.evaluate().value / opt.population
        assert value == pytest.approx(127.27, abs=tol), road


def test_resolved_reward():
    from dedp_sumo.optim.driver import resolve_reward
    from models import parallel_routes_model

    plans, trips_only = commute_model(), parallel_routes_model(n_agents=5, steps=10)
    assert resolve_reward(plans, OptimizeConfig()) == "durations"
    assert resolve_reward(plans, OptimizeConfig(method="em")) == "linear"
    assert resolve_reward(plans, OptimizeConfig(objective="discounted", gamma=0.9)) == "linear"
    assert resolve_reward(trips_only, OptimizeConfig()) == "linear"
    assert resolve_reward(plans, OptimizeConfig(reward="linear")) == "linear"
    morning = commute_model(steps=36)  # 6 h of 600 s
    assert resolve_reward(morning, OptimizeConfig()) == "linear"
    with pytest.raises(ConfigError, match="whole day"):
        resolve_reward(morning, OptimizeConfig(reward="durations"))

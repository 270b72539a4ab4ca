"""The model's mean delay per vehicle (dedp_sumo.model.delay), against answers by hand,
and ``optimize --epochs 0``: the scenario as given, with its value and predicted delay."""
from __future__ import annotations

import csv
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from dedp_sumo.model.build import RawMovement, build_model
from dedp_sumo.model.core import Scoring, TimeGrid
from dedp_sumo.model.delay import DRIVER_LOSS, driver_loss_s, predicted_delay
from dedp_sumo.model.io import save_model
from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
from dedp_sumo.optim.export import policy_tables
from models import link, signal_model, trips


def one_link(n, cap, *, length=100.0, speed=10.0, storage=1000.0, steps=200):
    """n trips, all planned at 0 s, origin -> link a -> destination; 1 s steps."""
    return build_model(name="one", source_format="test", source_files=["one"], links=[link("a", length, speed, cap, storage=storage)],
                       movements=[], plans=trips(n, ["a"]), signals=[], time=TimeGrid(0.0, 1.0, steps), scoring=Scoring())


def model_delay(m):
    opt = EPOptimizer(m, OptimizeConfig(controls=("departures",), epochs=0))
    traj = opt.evaluate()
    tables = policy_tables(opt, traj)
    counts = opt.cm.to_model_order(traj.mean.T).T.cpu().numpy()
    return predicted_delay(m, counts, tables["planned_curve"], tables["departure_curve"])


def _columns(m):
    ix = m.location_index()
    return ix["link:a"], next(i for i, l in enumerate(m.locations) if l.activity == "origin"), \
        next(i for i, l in enumerate(m.locations) if l.activity == "destination")


@pytest.mark.parametrize("where", ["facility", "link"])
def test_a_queue_counts_the_same_delay_where_it_waits(where):
    """4 vehicles due at 0 s through a link that passes one per 1 s step and takes one
    step at free flow: by hand they leave 0, 1, 2, 3 steps late, 1.5 s each on average,
    whether they queue at their origin (the link receives one per step) or on the link."""
    m = one_link(4, 1.0, length=10.0, steps=8)
    a, o, d = _columns(m)
    counts = np.zeros((9, len(m.locations)))
    if where == "facility":
        counts[:, o] = [4, 3, 2, 1, 0, 0, 0, 0, 0]
        counts[:, a] = [0, 1, 1, 1, 1, 0, 0, 0, 0]
        departed = [1, 2, 3, 4, 4, 4, 4, 4]
    else:
        counts[:, o] = [4, 0, 0, 0, 0, 0, 0, 0, 0]
        counts[:, a] = [0, 4, 3, 2, 1, 0, 0, 0, 0]
        departed = [4] * 8
    counts[:, d] = 4 - counts[:, o] - counts[:, a]
    planned = np.full((1, 8), 4.0)
    r = predicted_delay(m, counts, planned, np.array([departed], float))
    assert r["delay_s"] - r["driver_loss_s"] == pytest.approx(1.5)
    assert r["free_flow_s"] == pytest.approx(1.0) and r["vehicles"] == 4
    assert r["backlog_s"] == pytest.approx(1.5 if where == "facility" else 0.0)
    # in vehicles: at sample factor 0.25 each individual is 4 vehicles, and the mean is the same
    r4 = predicted_delay(replace(m, sample_factor=0.25), counts, planned, np.array([departed], float))
    assert r4["delay_s"] == pytest.approx(r["delay_s"]) and r4["vehicles"] == 16


def test_the_free_flow_time_is_the_replayed_routes():
    """Legs the replay sends another way count that route's free-flow time: 5 + 40 + 5 s
    by r1, 5 + 80 + 5 s by r2, 70 s on average with half of them on each."""
    links = [link("in", 100, 20, 10.0), link("r1", 400, 10, 10.0), link("r2", 800, 10, 10.0), link("out", 100, 20, 10.0)]
    mv = [RawMovement("in", "r1"), RawMovement("in", "r2"), RawMovement("r1", "out"), RawMovement("r2", "out")]
    m = build_model(name="two", source_format="test", source_files=["two"], links=links, movements=mv,
                    plans=trips(4, ["in", "r1", "out"]), signals=[], time=TimeGrid(0.0, 10.0, 4), scoring=Scoring())
    ix = m.location_index()
    by_r2 = [ix["link:in"], ix["link:r2"], ix["link:out"]]
    counts, departed = np.zeros((5, len(m.locations))), np.full((1, 4), 4.0)
    assert predicted_delay(m, counts, departed, departed)["free_flow_s"] == pytest.approx(50.0)
    r = predicted_delay(m, counts, departed, departed, routes={(0, 0): by_r2, (1, 0): by_r2})
    assert r["free_flow_s"] == pytest.approx(70.0)


def test_one_free_link():
    """No congestion: a vehicle leaves a link with probability p = 1 - exp(-dt / ff) per
    step, so it stays 1 / p steps on average: 10.508 s on a 10 s link at 1 s steps, a
    delay of 0.508 s against SUMO's free flow, and no backlog."""
    r = model_delay(one_link(10, 100.0))
    by_hand = 1.0 / (1.0 - math.exp(-0.1)) - 10.0
    assert r["delay_s"] - r["driver_loss_s"] == pytest.approx(by_hand, rel=1e-4)
    assert r["free_flow_s"] == pytest.approx(10.0, rel=1e-6) and abs(r["backlog_s"]) < 1e-9


def test_a_bottleneck():
    """20 vehicles due at 0 s onto a link of 0.5 veh/s: the fluid queue lets the k-th
    in at 2k s, 19 s late on average.  The model's counts are random, so a link sometimes
    sends less than its capacity and its queue drains more slowly: at least the fluid
    delay, and the queue waits mostly at the origin (the link receives 0.5 per step)."""
    r = model_delay(one_link(20, 0.5, length=10.0))
    assert 19.0 <= r["delay_s"] - r["driver_loss_s"] <= 1.5 * 19.0
    assert r["backlog_s"] >= 0.5 * r["delay_s"]


def test_the_driver_loss_is_a_share_of_free_flow_by_speed():
    """SUMO's lone cars lose 0.876 m/s at 8.33 m/s lane speed, 0.693 at 27.78 (the
    table); between, the deficit is interpolated, beyond, held: 1 km at 10 m/s loses
    100 s x d(10) / 10, and so on over a route."""
    m = one_link(1, 100.0, length=1000.0, speed=10.0)
    a = m.location_index()["link:a"]
    d10 = np.interp(10.0, *zip(*DRIVER_LOSS))
    assert 0.732 < d10 < 0.876
    assert driver_loss_s(m, [a]) == pytest.approx(100.0 * d10 / 10.0)
    assert driver_loss_s(m, [a, a]) == pytest.approx(2 * driver_loss_s(m, [a]))
    slow = one_link(1, 100.0, length=1000.0, speed=5.0)
    assert driver_loss_s(slow, [a]) == pytest.approx(200.0 * 0.876 / 5.0)
    r = model_delay(m)
    assert r["driver_loss_s"] == pytest.approx(driver_loss_s(m, [a]), rel=1e-6)


@pytest.mark.sumo
def test_the_driver_loss_is_sumos(tmp_path):
    """A short run of tools/calibrate_driver_loss.py: lone cars at 13.89 m/s lose what
    DRIVER_LOSS says, within a tenth (20 cars on 2 km, one seed)."""
    import sys

    from conftest import REPO

    sys.path.insert(0, str(REPO / "tools"))
    from calibrate_driver_loss import loss_share

    r = loss_share(13.89, length=2000.0, seeds=1, vehicles=20)
    assert r["cars"] == 20
    assert r["speed_deficit_mps"] == pytest.approx(dict(DRIVER_LOSS)[13.89], rel=0.1)


def test_auto_steps_keep_a_lane_at_a_light_passing_one_vehicle_a_step():
    """The signal model's approaches pass 0.5 veh/s on one lane: below 2 s a step passes
    less than one vehicle, and the model serves the queue at random
    (tools/bench_signal_queue.py), so --step auto goes no finer and a finer step warns.
    Its 10 m links at 10 m/s would otherwise ask for 1 s."""
    short = lambda m: replace(m, locations=tuple(replace(l, length_m=10.0) if l.is_link else l for l in m.locations))
    m = short(signal_model(n_a=10, n_b=10, steps=60, step_s=1.0))
    assert m.signal_step_floor() == pytest.approx(2.0)
    r = m.step_resolution()
    assert r["signal_step_floor_s"] == pytest.approx(2.0) and r["resolving_step_s"] == 2.0
    warning = m.resolution_warning()
    assert warning.startswith("warning: at 1 s steps a lane at a traffic light passes less than one vehicle per step")
    assert "--step 2" in warning
    assert short(signal_model(n_a=10, n_b=10, steps=30, step_s=2.0)).resolution_warning() is None
    # at a sample factor of 0.25 a lane passes 0.125 individuals a second: 8 s at least
    assert replace(m, locations=tuple(replace(l, flow_capacity_vps=l.flow_capacity_vps / 4) if l.is_link else l
                                      for l in m.locations)).signal_step_floor() == pytest.approx(8.0)
    assert one_link(1, 1.0).signal_step_floor() == 0.0  # no lights, no floor


def test_optimize_epochs_0_evaluates_the_scenario_as_given(tmp_path, capsys):
    """The initial policy's value and predicted delay in run.json, and the usual files,
    through the fallback's path (the default)."""
    from conftest import run_cli

    m = one_link(10, 100.0)
    save_model(m, tmp_path / "one.json")
    rc, out, err = run_cli(["optimize", tmp_path / "one.json", "--epochs", "0", "--no-progress", "-o", tmp_path / "run"], capsys)
    assert rc == 0, err
    doc = json.loads((tmp_path / "run" / "run.json").read_text())
    v0 = float(EPOptimizer(m, OptimizeConfig()).evaluate().value)
    assert doc["epochs"] == 0 and doc["value"] == pytest.approx(v0, rel=1e-6)
    assert doc["value_per_agent"] == pytest.approx(v0 / 10, rel=1e-6)
    assert f"0 epochs, value of the initial policy {v0:.3f}" in out and "nan" not in out.lower()
    assert doc["predicted_delay"]["delay_s"] == pytest.approx(model_delay(m)["delay_s"], rel=1e-6)
    rows = list(csv.reader(open(tmp_path / "run" / "prediction.csv")))
    assert len(rows) == m.time.steps + 2 and rows[0][0] == "time_s"
    assert {"policy.pt", "training.csv", "prediction.csv", "training.png"} <= set(doc["outputs"])

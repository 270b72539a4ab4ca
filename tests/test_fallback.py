"""The fallback of ``optimize``: where the model predicts no gain, the outputs hold the
scenario's own controls (and say so in run.json); where it predicts one, the learned."""
from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from dedp_sumo.commands.optimize import write_outputs
from dedp_sumo.model.io import save_model
from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
from dedp_sumo.rundir import read_policy
from dedp_sumo.optim.fallback import WithOwnControls, decide, margin, policy_value
from models import parallel_routes_model, signal_model


def _optimize(model, tmp_path, **cfg):
    f = tmp_path / "model.json"
    save_model(model, f)
    opt = EPOptimizer(model, OptimizeConfig(inference="meanfield", **cfg))
    v0 = opt.evaluate().value  # the policy at epoch 0 is the scenario's own
    opt.run()
    run = tmp_path / "run"
    run.mkdir()
    write_outputs(opt, run, str(f))
    return opt, v0, run, json.loads((run / "run.json").read_text())


def test_symmetric_signal_has_no_gain_and_falls_back(tmp_path):
    # Two equal queues (30 and 30 vehicles, equal saturation flow) at one signal whose
    # program splits the green 30 s / 30 s: the total delay n^2/(2 g s) + n^2/(2 (G-g) s)
    # is convex and symmetric, so the program's own split is the optimum and no learned
    # split can gain.  The optimizer runs anyway; the outputs must be the program's.
    m = signal_model(n_a=30, n_b=30, steps=40, step_s=15.0)
    opt, v0, run, doc = _optimize(m, tmp_path, controls=("signals",), signal_interval_s=1e9, epochs=8, lr=0.3)
    fb = doc["fallback"]
    assert fb["considered"] == ["signals"] and fb["fallen_back"] == ["signals"]
    # the scenario's own programs, evaluated by the fallback, are the epoch-0 policy
    assert fb["value_own"] == pytest.approx(v0, rel=1e-6)
    assert fb["value_learned"] - fb["value_own"] <= fb["margin"]
    assert fb["margin"] == pytest.approx(6.0 / 3600 * 60)  # one second of travel for each of the 60 agents
    assert fb["value_final"] == fb["value_own"]
    # signals.add.xml holds the program's own timing, and says why
    assert fb["omitted"] == [] and "signals.add.xml" in doc["outputs"]
    text = (run / "signals.add.xml").read_text()
    assert "the scenario's own programs, kept: the model predicts no gain above the margin" in text
    import xml.etree.ElementTree as ET

    tl = ET.fromstring(text).find("tlLogic")
    assert [float(p.get("duration")) for p in tl.iter("phase")] == [ph.duration_s for ph in m.signals[0].phases]
    # prediction.csv is the prediction under the programs' own green shares
    rows = list(csv.reader(open(run / "prediction.csv")))
    pred = np.array([[float(x) for x in r[1:]] for r in rows[1:]])
    mean0 = opt.cm.to_model_order(EPOptimizer(m, OptimizeConfig(controls=("signals",), epochs=0, inference="meanfield"))
                                  .evaluate().mean.T).T.numpy()
    assert np.allclose(pred, mean0, rtol=1e-4, atol=1e-4)


def test_unequal_signal_has_a_known_gain_and_keeps_the_learned_greens(tmp_path):
    # Queues of 40 and 20 at the same 30 s / 30 s program: the optimum gives the larger
    # queue 2/3 of the green (test_optimizer's known optimum).  With saturation flow
    # s = 0.5 veh/s and green share G = 60/66 of the cycle the total delay
    # n_a^2/(2 g s) + n_b^2/(2 (G-g) s) falls from 4400 to 3960 vehicle-seconds, 7.3 s
    # per agent: far above the 1 s margin, so the learned greens are written.
    m = signal_model(n_a=40, n_b=20, steps=40, step_s=15.0)
    opt, v0, run, doc = _optimize(m, tmp_path, controls=("signals",), signal_interval_s=1e9, epochs=40, lr=0.3)
    fb = doc["fallback"]
    assert fb["fallen_back"] == [] and fb["kept"] == ["signals"]
    assert fb["value_own"] == pytest.approx(v0, rel=1e-6)
    saved_s = (fb["value_learned"] - fb["value_own"]) / (6.0 / 3600) / 60  # seconds per agent
    assert saved_s == pytest.approx(7.3, rel=0.25), saved_s
    assert fb["value_learned"] - fb["value_own"] > fb["margin"]
    assert fb["value_final"] == fb["value_learned"]
    assert (run / "signals.add.xml").is_file() and "signals.add.xml" in doc["outputs"]
    import xml.etree.ElementTree as ET

    tl = ET.parse(run / "signals.add.xml").getroot().find("tlLogic")
    d = [float(p.get("duration")) for p in tl.iter("phase")]
    assert d[0] / (d[0] + d[2]) == pytest.approx(2 / 3, rel=0.05)  # the learned split, not 30/30


def test_routes_fall_back_alone_when_only_signals_gain(tmp_path):
    # All controls on the unequal signal: signals gain; the departures (everyone is
    # due at t = 0, and holding anyone back only adds delay) do not, and fall back
    # alone; the route file, which would only carry the planned schedule, is left out.
    m = signal_model(n_a=40, n_b=20, steps=40, step_s=15.0)
    opt, v0, run, doc = _optimize(m, tmp_path, signal_interval_s=1e9, epochs=15, lr=0.3)
    fb = doc["fallback"]
    assert fb["considered"] == ["departures", "signals"]  # the model has no diverge: no routes to consider
    assert fb["fallen_back"] == ["departures"] and fb["kept"] == ["signals"]
    assert fb["per_kind"]["departures"]["gain"] <= fb["margin"] < fb["per_kind"]["signals"]["gain"]
    assert (run / "signals.add.xml").is_file() and not (run / "routes.rou.xml").exists()
    # the final value is the learned greens with the planned schedule
    assert fb["value_final"] == pytest.approx(policy_value(opt, WithOwnControls(opt, ("departures",))), rel=1e-7)


def test_parallel_routes_keep_the_learned_split(tmp_path):
    # Two parallel routes of capacity 0.2 and 0.1 veh/s, all demand on the fast one:
    # the known optimum sends 1/3 over the slow route and saves the model time.
    m = parallel_routes_model(n_agents=60, cap_fast=0.2, cap_slow=0.1, steps=40, step_s=15.0)
    opt, v0, run, doc = _optimize(m, tmp_path, controls=("routes",), route_interval_s=1e9, epochs=40, lr=0.3)
    fb = doc["fallback"]
    assert fb["fallen_back"] == [] and fb["kept"] == ["routes"]
    assert fb["predicted_gain"] > fb["margin"]

    split = read_policy(run / "policy.pt")["tables"]["split"][:, 0].numpy()
    slow_share = float(split[1] / (split[0] + split[1]))
    assert 0.2 < slow_share < 0.5  # learned: the slow route is used, the fast one still more
    routes = (run / "routes.rou.xml").read_text()
    assert abs(routes.count('edges="in r2 out"') - slow_share * 60) <= 1.0  # the file holds the learned split


def test_margin_is_one_second_per_agent_or_float_resolution():
    m = signal_model(n_a=5, n_b=5, steps=5)
    opt = EPOptimizer(m, OptimizeConfig(controls=("signals",), epochs=0))
    assert margin(opt) == pytest.approx(6.0 / 3600 * 10)
    assert margin(opt, reference=1e7) == pytest.approx(100.0)
    d = decide(opt)  # nothing learned: the policy is the scenario's own
    assert d.fallen_back == ("signals",) and d.value_learned == pytest.approx(d.value_own, rel=1e-6)


def test_adaptive_programs_are_kept_even_where_fixed_time_would_gain(tmp_path):
    # The unequal signal of the known-gain test, but its program is actuated: the model
    # values every program as fixed green shares, so it cannot value the adaptive
    # controller SUMO runs; the program is kept (nothing is written for it).
    from dataclasses import replace

    m = signal_model(n_a=40, n_b=20, steps=40, step_s=15.0)
    m = replace(m, signals=tuple(replace(s, kind="actuated") for s in m.signals))
    opt, v0, run, doc = _optimize(m, tmp_path, controls=("signals",), signal_interval_s=1e9, epochs=10, lr=0.3)
    fb = doc["fallback"]
    assert fb["adaptive_signals_kept"] == ["J"]
    # as it can be deployed, the learned policy is the program's own: no gain, fallback
    assert fb["considered"] == fb["fallen_back"] == ["signals"] and fb["predicted_gain"] == 0.0
    # SUMO keeps running the adaptive program: the file names it and holds no program
    text = (run / "signals.add.xml").read_text()
    assert fb["omitted"] == [] and "adaptive programs SUMO keeps running as the scenario has them: J" in text
    assert "<tlLogic" not in text
    # the learned greens moved, but what the outputs hold is the program's own
    assert float(opt.policy.sig.detach().abs().max()) > 0.1
    assert fb["value_final"] == pytest.approx(v0, rel=1e-6)


def test_cli_fallback_message_is_per_kind(tmp_path, capsys):
    """The message says per kind what was kept and what learned, with that kind's own
    gain; the whole policy's values (which read as a contradiction) are not in it."""
    from conftest import run_cli

    f = tmp_path / "model.json"
    save_model(signal_model(n_a=40, n_b=20, steps=40, step_s=15.0), f)
    rc, out, _ = run_cli(["optimize", f, "--epochs", "15", "--lr", "0.3", "--signal-interval", "1e9", "--inference",
                          "meanfield", "--no-progress", "-o", tmp_path / "run"], capsys)
    assert rc == 0
    fb = json.loads((tmp_path / "run" / "run.json").read_text())["fallback"]
    (line,) = [l for l in out.splitlines() if l.startswith("fallback:")]
    dep, sig = fb["per_kind"]["departures"]["gain"], fb["per_kind"]["signals"]["gain"]
    assert line.startswith(f"fallback: departures the scenario's own (gain {dep:.6g}), signals learned (gain {sig:.6g}); "), line
    assert f"margin {fb['margin']:.3g}" in line and f"{fb['value_learned']:.6g}" not in line


def test_fallback_message_when_the_kinds_that_passed_gain_too_little_together():
    from dedp_sumo.optim.fallback import describe

    line = describe({"considered": ["departures", "routes"], "fallen_back": ["departures", "routes"], "margin": 0.5,
                     "gain_together": 0.25, "per_kind": {"departures": {"gain": 0.75}, "routes": {"gain": -2.0}}})
    assert line.startswith("departures the scenario's own (gain 0.75, but the kinds that passed gain 0.25 together over "
                           "the scenario's own), routes the scenario's own (gain -2); "), line
    # an old run.json without per-kind gains still reads
    assert describe({"considered": ["routes"], "fallen_back": ["routes"], "margin": 1.0}).startswith("routes the scenario's own;")

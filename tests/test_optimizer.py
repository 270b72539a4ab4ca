"""Policy improvement: known optima, learning on SynthTown, and the optimize command."""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np
import pytest
import torch

from dedp_sumo.cli import main
from dedp_sumo.inference.options import EngineOptions
from dedp_sumo.model.io import save_model
from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
from models import parallel_routes_model, signal_model

REPO = Path(__file__).resolve().parents[1]
#: EP's sweep tolerance here: the optima are checked to 5%, and the default 1e-6 runs
#: twice the sweeps for no visible change
EP_TOL = 1e-3


@pytest.mark.parametrize("inference", ["meanfield", "ep"])
def test_two_parallel_routes_split_matches_analytic_optimum(inference):
    # Routes of equal length, capacities 0.2 and 0.1 veh/s, 60 vehicles released at
    # once: total delay is minimal when both queues empty together, i.e. each route
    # carries a share proportional to its capacity (2/3 on the faster one).
    m = parallel_routes_model(n_agents=60, cap_fast=0.2, cap_slow=0.1, steps=40, step_s=15.0)
    opt = EPOptimizer(m, OptimizeConfig(controls=("routes",), route_interval_s=1e9, epochs=40, lr=0.3, inference=inference, ep_tol=EP_TOL))
    before = opt.evaluate().value
    opt.run()
    tr = opt.evaluate()
    ev = [i for i, e in enumerate(m.events) if e.diverge >= 0]
    flows = tr.flows.sum(0)[ev]
    share = float(flows[0] / flows.sum())
    assert tr.value > before
    assert abs(share - 2 / 3) <= 0.05 * (2 / 3), share


@pytest.mark.parametrize("inference", ["meanfield", "ep"])
def test_signal_green_split_matches_analytic_optimum(inference):
    # Two queues of 40 and 20 vehicles share one signal (equal saturation flow).  With
    # constant green shares g and G-g the total delay is n_a^2/(2 g s) + n_b^2/(2 (G-g) s),
    # minimal at g/G = n_a/(n_a+n_b) = 2/3.
    m = signal_model(n_a=40, n_b=20, steps=40, step_s=15.0)
    opt = EPOptimizer(m, OptimizeConfig(controls=("signals",), signal_interval_s=1e9, epochs=40, lr=0.3, inference=inference, ep_tol=EP_TOL))
    before = opt.evaluate().value
    opt.run()
    opt.policy.begin_pass()
    g = opt.policy(0, opt.cm.x0, torch.zeros(len(m.departures))).green.detach()
    share = float(g[0] / (g[0] + g[1]))
    assert opt.evaluate().value > before
    assert abs(share - 2 / 3) <= 0.05 * (2 / 3), share


def test_optimize_cli_writes_sumo_native_outputs_and_resumes(tmp_path):
    m = signal_model(n_a=30, n_b=10, steps=30)
    model_file = tmp_path / "signal.json"
    save_model(m, model_file)
    run = tmp_path / "run"
    # --no-fallback: every learned output is written (the fallback has its own tests)
    # under EP: its message refreshes are part of what --resume must reproduce
    ep = ["--inference", "ep"]
    assert main(["optimize", str(model_file), *ep, "--epochs", "3", "--no-progress", "--no-fallback", "-o", str(run)]) == 0
    for f in ("policy.pt", "training.csv", "prediction.csv", "training.png", "signals.add.xml", "routes.rou.xml", "checkpoint.pt"):
        assert (run / f).is_file(), f
    rows = list(csv.DictReader(open(run / "training.csv")))
    assert [r["epoch"] for r in rows] == ["0", "1", "2"]
    pred = list(csv.reader(open(run / "prediction.csv")))
    assert pred[0][0] == "time_s" and len(pred) == m.time.steps + 2
    # a fresh run in the same folder is refused; --resume continues it
    assert main(["optimize", str(model_file), *ep, "--epochs", "3", "--no-progress", "-o", str(run)]) == 2
    assert main(["optimize", str(model_file), *ep, "--epochs", "5", "--no-progress", "--no-fallback", "-o", str(run), "--resume"]) == 0
    rows2 = list(csv.DictReader(open(run / "training.csv")))
    assert len(rows2) == 5 and rows2[:3] == rows
    # uninterrupted reference: identical rows (bit-identical on the CPU)
    ref = tmp_path / "ref"
    assert main(["optimize", str(model_file), *ep, "--epochs", "5", "--no-progress", "-o", str(ref)]) == 0
    rows_ref = list(csv.DictReader(open(ref / "training.csv")))
    assert [r["value"] for r in rows_ref] == [r["value"] for r in rows2]


def test_signal_programs_load_in_sumo(tmp_path):
    """The learned tlLogic/WAUT file is valid SUMO input for the bundled grid."""
    import subprocess

    from conftest import sumo_binary

    sumo = sumo_binary("sumo")
    if sumo is None:
        pytest.skip("sumo not installed")
    from dataclasses import replace

    from dedp_sumo.importers.sumo import import_sumo
    from dedp_sumo.optim.export import policy_tables
    from dedp_sumo.replay.sumo_outputs import write_signal_programs

    model = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    model = replace(model, time=replace(model.time, steps=10))
    opt = EPOptimizer(model, OptimizeConfig(controls=("signals",), epochs=0))
    tables = policy_tables(opt)
    add = tmp_path / "signals.add.xml"
    write_signal_programs(model, tables["green"], tables["signal_interval_s"], add)
    r = subprocess.run([sumo, "-n", str(REPO / "networks/grid/grid.net.xml"), "-a", str(add), "--end", "1200", "--no-step-log"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_bad_options_are_reported(tmp_path, capsys):
    m = signal_model(steps=5)
    f = tmp_path / "m.json"
    save_model(m, f)
    assert main(["optimize", str(f), "--controls", "lanes", "-o", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("ConfigError:")
    assert main(["optimize", str(f), "--controls", "cycles", "--signal-timing", "cycle", "--lost-time", "-1",
                 "-o", str(tmp_path / "r")]) == 2
    assert capsys.readouterr().err.strip() == "ConfigError: --lost-time -1: give a non-negative number of seconds"
    assert main(["optimize", str(tmp_path / "missing.json"), "-o", str(tmp_path / "r")]) == 2
    assert not (tmp_path / "r").exists()  # no half-made RUN_DIR


@pytest.mark.parametrize("reward", ["linear", "durations"])
def test_synthtown_learning_rises_converges_and_spreads_routes(reward):
    """The paper's learning test: on SynthTown the reward per episode rises and levels
    off; people are at work during work hours, home afterwards.  Under the paper's
    linear reward, whose window sends everyone at once, they also use the parallel
    routes instead of the one the plans prescribe; under the duration score
    (optimize's default) they spread their departures instead (measured: 264.2 ->
    273.1 and 126.6 -> 131.3 per agent)."""
    from dedp_sumo.importers.matsim import import_matsim

    st = REPO / "networks" / "synthtown"
    m = import_matsim(st / "network.xml", st / "plans.xml", sample_factor=0.2, step_s=120.0)
    opt = EPOptimizer(m, OptimizeConfig(lr=0.5, inference="meanfield", controls=("departures", "routes"), epochs=10,
                                        reward=None if reward == "durations" else reward))
    assert opt.reward == reward
    opt.run()
    vals = [h["value"] / 50 for h in opt.history]
    gain, flat = {"linear": (5.0, 2), "durations": (3.0, 4)}[reward]
    assert all(b >= a - 0.05 for a, b in zip(vals, vals[1:])), vals  # rises (no drop beyond noise)
    assert vals[-1] - vals[0] > gain, vals
    assert vals[-1] - vals[-4] < (vals[3] - vals[0]) / flat, vals  # levels off
    tr = opt.evaluate()
    pos = {l.id: int(opt.cm.position[i]) for i, l in enumerate(m.locations)}
    at = lambda h: int(h * 3600 / m.time.step_s)
    work, home = tr.mean[:, pos["fac:w@20"]], tr.mean[:, pos["fac:h@1"]]
    assert float(work[at(9)]) > 49 and float(work[at(12)]) > 49.5
    assert float(home[at(17.5)]) > 45 and float(home[at(23)]) > 49.5
    if reward == "linear":
        roads = torch.stack([tr.mean[:, pos[f"link:{k}"]].sum() for k in range(2, 11)])
        shares = roads / roads.sum()
        assert float(shares.max()) < 0.5, shares  # the plans put everyone on link 6
    else:
        assert float(work[at(15)]) > 49.5


@pytest.mark.parametrize("objective", ["finite", "discounted"])
def test_neural_policy_improves_on_the_signal_problem(objective):
    m = signal_model(n_a=40, n_b=20, steps=40, step_s=15.0)
    opt = EPOptimizer(m, OptimizeConfig(policy="nn", objective=objective, gamma=0.99, epochs=8, lr=0.5, seed=3))
    opt.run()
    vals = [h["value"] for h in opt.history]
    # measured: -10.32 -> -9.63 (finite), -9.84 -> -9.22 (discounted)
    assert max(vals[-3:]) > vals[0] + 0.3, vals


@pytest.mark.parametrize("inference", ["meanfield", "ep"])
def test_em_step_improves_monotonically_towards_the_optimum(inference):
    m = parallel_routes_model(steps=40, step_s=15.0)
    opt = EPOptimizer(m, OptimizeConfig(controls=("routes", "departures"), route_interval_s=1e9, epochs=15, method="em",
                                        em_relaxation=20.0, inference=inference, ep_tol=EP_TOL))
    opt.run()
    vals = [h["value"] for h in opt.history]
    assert all(b > a for a, b in zip(vals, vals[1:])), vals  # measured -19.93 -> -18.15
    tr = opt.evaluate()
    ev = [i for i, e in enumerate(m.events) if e.diverge >= 0]
    f = tr.flows.sum(0)[ev]
    assert abs(float(f[0] / f.sum()) - 2 / 3) < 0.06  # from 0.98 (the plans' split); measured 0.704


def _same_package_env() -> dict[str, str]:
    """The environment of a ``python -m dedp_sumo`` child that imports the dedp_sumo
    this process imported (with the child in a folder without one: ``-m`` puts the
    working folder first on the path, before PYTHONPATH).  Otherwise a test run from a
    worktree beside an editable install compares two copies of the code: the child
    took the worktree's, the test the install's, and their values differed in rounding
    wherever the two copies' engines do."""
    import dedp_sumo

    root = str(Path(dedp_sumo.__file__).resolve().parents[1])
    path = os.environ.get("PYTHONPATH")
    return {**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONPATH": root + (os.pathsep + path if path else "")}


def test_a_child_run_imports_this_dedp_sumo(tmp_path):
    """The child of the Ctrl-C test imports the package this process imported, from
    whichever folder the tests run (see _same_package_env)."""
    import subprocess
    import sys

    import dedp_sumo

    out = subprocess.run([sys.executable, "-c", "import dedp_sumo; print(dedp_sumo.__file__)"], env=_same_package_env(),
                         cwd=tmp_path, capture_output=True, text=True, check=True).stdout.strip()
    assert Path(out).resolve() == Path(dedp_sumo.__file__).resolve()


def test_ctrl_c_leaves_a_checkpoint_that_resume_continues(tmp_path):
    """SIGINT in the middle of a run: exit 130, outputs of the last complete epoch, and
    --resume reaches the same training.csv as an uninterrupted run, on the default
    engine (fused: run.json records the passes that ran)."""
    import signal
    import subprocess
    import sys
    import time

    m = signal_model(n_a=30, n_b=10, steps=30)
    model_file = tmp_path / "m.json"
    save_model(m, model_file)
    run, ref = tmp_path / "run", tmp_path / "ref"
    cmd = [sys.executable, "-m", "dedp_sumo", "optimize", str(model_file), "--epochs", "400", "--no-progress"]
    p = subprocess.Popen(cmd + ["-o", str(run)], env=_same_package_env(), cwd=tmp_path, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not (run / "checkpoint.pt").exists() and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "interrupted" in out
    done = list(csv.DictReader(open(run / "training.csv")))
    assert 1 <= len(done) < 400 and (run / "policy.pt").is_file()
    n = len(done) + 2
    assert main(["optimize", str(model_file), "--epochs", str(n), "--no-progress", "-o", str(run), "--resume"]) == 0
    assert main(["optimize", str(model_file), "--epochs", str(n), "--no-progress", "-o", str(ref)]) == 0
    resumed = [r["value"] for r in csv.DictReader(open(run / "training.csv"))]
    reference = [r["value"] for r in csv.DictReader(open(ref / "training.csv"))]
    assert resumed == reference and len(resumed) == n
    expect = EngineOptions.from_env().engine  # the default unless DEDP_ENGINE chooses
    for d in (run, ref):
        engine = json.loads((d / "run.json").read_text())["engine"]
        assert engine["engine"] == expect and engine["ran"]["passes"][expect] > 0, engine


def test_resume_continues_on_the_runs_own_engine(tmp_path, capsys, monkeypatch):
    """The engines differ in rounding, so --resume continues on the engine the run
    began with (the checkpoint records it): a run begun with --engine torch and resumed
    under the default reproduces the uninterrupted torch run bit for bit; another
    --engine is refused; a checkpoint from before the record resumes on torch, the
    default it was written under."""
    from conftest import run_cli
    from dedp_sumo.rundir import RunDir

    monkeypatch.delenv("DEDP_ENGINE", raising=False)
    f = tmp_path / "m.json"
    save_model(signal_model(n_a=30, n_b=10, steps=30), f)

    def run(d, epochs, *extra):
        return run_cli(["optimize", f, "--no-progress", "--no-fallback", "--epochs", str(epochs), "-o", tmp_path / d, *extra],
                       capsys)

    values = lambda d: [r["value"] for r in csv.DictReader(open(tmp_path / d / "training.csv"))]
    engine = lambda d: json.loads((tmp_path / d / "run.json").read_text())["engine"]
    assert run("ref", 4, "--engine", "torch")[0] == 0 and run("fused", 4)[0] == 0
    assert values("fused") != values("ref")  # the test sees a resume on the wrong engine
    assert engine("fused")["engine"] == "fused" and engine("ref")["ran"]["passes"]["fused"] == 0
    assert run("run", 2, "--engine", "torch")[0] == 0
    assert run("run", 3, "--resume")[0] == 0
    assert values("run") == values("ref")[:3] and engine("run")["engine"] == "torch"
    rc, _, err = run("run", 4, "--resume", "--engine", "fused")
    assert rc == 2 and "engine was 'torch'" in err, err
    rd = RunDir(tmp_path / "run")
    state = rd.read_checkpoint()
    del state["engine"]
    rd.write_checkpoint(state)
    assert run("run", 4, "--resume")[0] == 0
    assert values("run") == values("ref") and engine("run")["engine"] == "torch"


def test_steady_slow_progress_is_not_convergence():
    """The stop rule: a window's gain below the tolerance is convergence only once it is a
    small share of the gain so far; the values are those measured on SynthTown."""
    m = parallel_routes_model(n_agents=50, steps=10)
    opt = EPOptimizer(m, OptimizeConfig())
    at = lambda vals: setattr(opt, "history", [{"epoch": i, "value": v} for i, v in enumerate(vals)]) or opt.converged()
    # Adam lr 1.0 (optimize's defaults): 13252 -> 13738.6 at epoch 11 -> 13750.9 at epoch 21
    adam = list(np.linspace(13252.3, 13738.6, 12)) + list(np.linspace(13738.6, 13750.9, 11))[1:]
    assert at(adam) and not at(adam[:-1] + [13755.0])
    # the EM step with relaxation 2: +0.28 per epoch from the start, below the tolerance
    em = [13252.3 + 0.28 * i for i in range(11)]
    assert not at(em)
    # a flat history (nothing to gain) and a falling one stop
    assert at([100.0] * 11) and at([100.0 - i for i in range(11)])


def test_new_messages_are_no_convergence():
    """A message refresh changes the objective: SynthTown's value fell from 6619.11 to
    6612.59 when epoch 10 refreshed, which compared with epoch 5's 6612.58 looked like
    convergence.  Each epoch's gain is valued under one set of messages instead."""
    m = parallel_routes_model(n_agents=50, steps=10)
    opt = EPOptimizer(m, OptimizeConfig())
    vals = [6378.10, 6525.00, 6575.73, 6596.99, 6607.12, 6612.58, 6615.68, 6617.49, 6618.55, 6619.11, 6612.59]
    hist = [{"epoch": i, "value": v} for i, v in enumerate(vals)]
    opt.history = [*hist[:-1], {**hist[-1], "value_before_refresh": 6619.40}]
    assert opt.gains()[-1] == pytest.approx(6619.40 - 6619.11)
    assert not opt.converged()
    opt.history = hist  # without the value under the old messages: the spurious stop
    assert opt.converged()
    # once the gains under the new messages level off, it stops
    opt.history = [*opt.history[:-1], {**hist[-1], "value_before_refresh": 6619.40}] + [
        {"epoch": 11 + i, "value": 6612.59 + 0.2 * (i + 1)} for i in range(4)]
    assert opt.converged()


def test_optimize_epochs_0_reports_the_initial_policys_value(tmp_path, capsys, monkeypatch):
    """--epochs 0 printed 'value nan': no epoch ran, so the value is the initial policy's.
    run.json records the engine's settings, environment overrides included."""
    from conftest import run_cli

    monkeypatch.setenv("DEDP_KEEP_GRAPH_WORK", "12345")

    m = signal_model(n_a=30, n_b=10, steps=30)
    model_file = tmp_path / "signal.json"
    save_model(m, model_file)
    rc, out, _ = run_cli(["optimize", model_file, "--epochs", "0", "--no-progress", "--no-fallback", "-o", tmp_path / "run"], capsys)
    assert rc == 0 and "nan" not in out.lower(), out
    doc = json.loads((tmp_path / "run" / "run.json").read_text())
    v0 = float(EPOptimizer(m, OptimizeConfig()).evaluate().value)
    assert doc["epochs"] == 0 and doc["value"] == pytest.approx(v0, rel=1e-6)
    assert f"0 epochs, value of the initial policy {v0:.3f}" in out
    assert doc["engine"]["keep_graph_work"] == 12345.0 and set(doc["engine"]) >= {"compile", "fit_buckets", "activation_budget"}

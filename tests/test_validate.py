"""``dedp-sumo validate``: SUMO replays, metrics, fidelity, faults, closed loop.

Every test runs SUMO for real (libsumo in worker processes).  Runs are kept short:
SynthTown is optimized with ``--epochs 0`` (the model's own policy: the replay
machinery and the model's prediction are what is tested here, not learning), fault
runs stop at 07:00, and the grid runs for 10 minutes.
"""
from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO, build_once, netconvert_plain, run_cli
from dedp_sumo.replay.fidelity import ceiling_r2, fidelity, r2_mae
from dedp_sumo.replay.plan import ReplayPlan, RunSpec, Scenario

pytestmark = pytest.mark.sumo

GRID = REPO / "networks" / "grid"
ST_VEHICLES = 50 * 5  # 50 agents at sample factor 0.2 -> sumo --scale 5


@pytest.fixture(scope="module")
def st_report(st_run, tmp_path_factory) -> Path:
    """The REPORT_DIR of validate on SynthTown (2 seeds, closed loop too), built once
    (by one worker of a parallel run: conftest.build_once)."""
    from dedp_sumo.commands.validate import validate

    def build(rep: Path) -> None:
        validate(st_run, rep, runs=2, seed=3, baselines=("original",), workers=2, closed_loop=True, progress=False)

    return build_once(tmp_path_factory, "st_report", build)


def _tripinfos(path: Path) -> list[dict]:
    return [t.attrib for t in ET.parse(path).getroot().iter("tripinfo")]


@pytest.mark.slow
def test_synthtown_report(st_report, st_run):
    rep = st_report
    doc = json.loads((rep / "report.json").read_text())
    assert doc["runs"] == 2 and doc["seeds"] == [3, 4]
    assert set(doc["policies"]) == {"original", "dedp", "dedp_closed_loop"}
    for name, p in doc["policies"].items():
        assert {"delay_s", "travel_time_s", "waiting_time_s", "arrived", "never_inserted", "score"} <= set(p)
        assert p["runs_ok"] == 2 and p["seeds"] == [3, 4], name  # same seeds as the baselines
        assert p["arrived"] == ST_VEHICLES and p["never_inserted"] == 0, name
        assert p["delay_s"] >= 0 and p["waiting_time_s"] >= 0
        # the day's driving takes at least about the free-flow time of its two legs (900 s and 2340 s;
        # SUMO's speed factors let a few drive up to 20 % faster)
        assert p["travel_time_s"] >= 0.8 * (900 + 2340), name
        # a Charypar-Nagel score of a home-work-home day with about 8 h of work and 16 h at home
        assert 100 < p["score"] < 160, name
    assert doc["failed"] == []
    for f in ("report.md", "distribution.png", "fidelity.png", "comparison.png", "distribution.csv"):
        assert (rep / f).stat().st_size > 0, f
    assert "| dedp |" in (rep / "report.md").read_text()
    # SynthTown's links take longer than a step: no resolution warning; one is shown first
    from dedp_sumo.replay.report import markdown

    assert doc["model_warning"] is None and "Model resolution" not in (rep / "report.md").read_text()
    assert "**Model resolution**: warning: too coarse\n" in markdown({**doc, "model_warning": "warning: too coarse"})


@pytest.mark.slow
def test_metrics_match_tripinfo(st_report):
    """delay, travel time and waiting recomputed from one run's tripinfo by hand."""
    rep = st_report
    doc = json.loads((rep / "report.json").read_text())
    run = next(r for r in doc["per_run"] if r["policy"] == "dedp" and r["seed"] == 4)
    ti = _tripinfos(rep / "runs" / "dedp" / "seed4" / "tripinfo.xml")
    assert len(ti) == ST_VEHICLES
    delay = np.mean([float(t["timeLoss"]) + float(t["departDelay"]) for t in ti])
    travel = np.mean([float(t["duration"]) - float(t["stopTime"]) for t in ti])
    waiting = np.mean([float(t["waitingTime"]) for t in ti])
    m = run["metrics"]
    assert m["delay_s"] == pytest.approx(delay, abs=1e-9)
    assert m["travel_time_s"] == pytest.approx(travel, abs=1e-9)
    assert m["waiting_time_s"] == pytest.approx(waiting, abs=1e-9)
    # every person parked once at work (stop-output) and came home
    stops = ET.parse(rep / "runs" / "dedp" / "seed4" / "stops.xml").getroot().findall("stopinfo")
    assert len(stops) == ST_VEHICLES and {s.get("actType") for s in stops} == {"w"}


@pytest.mark.slow
def test_fidelity_synthtown(st_report, st_run):
    """R^2 recomputed from the runs' counts, and the done-when threshold."""
    rep = st_report
    doc = json.loads((rep / "report.json").read_text())
    fid = doc["fidelity"]
    counts = []
    for s in (3, 4):
        with np.load(rep / "runs" / "dedp" / f"seed{s}" / "counts.npz") as z:
            counts.append(z["counts"].astype(float))
            ids = [str(x) for x in z["locations"]]
    measured = np.mean(counts, axis=0) * 0.2
    head = (st_run / "prediction.csv").read_text().splitlines()
    cols = head[0].split(",")[1:]
    pred = np.array([[float(x) for x in l.split(",")[1:]] for l in head[1:]])
    pred = pred[:, [cols.index(i) for i in ids]]
    r2 = 1 - ((measured - pred) ** 2).sum() / ((measured - measured.mean()) ** 2).sum()
    assert fid["r2"] == pytest.approx(r2, rel=1e-9)
    assert fid["mae"] == pytest.approx(np.abs(measured - pred).mean(), rel=1e-9)
    assert fid["r2"] >= 0.8  # the fidelity target
    assert {"link", "facility"} <= set(fid)
    # everyone is at a facility or on a road at any time (SUMO side, raw vehicles)
    total = np.mean(counts, axis=0).sum(axis=1)
    assert np.allclose(total[:5], ST_VEHICLES) and abs(total[-1] - ST_VEHICLES) < 1e-9
    # the optimizer's objective evaluated on SUMO's counts agrees with the model's prediction of it
    assert doc["policies"]["dedp"]["reward"] == pytest.approx(doc["model_reward_per_agent"], rel=0.02)
    # the mean delay per vehicle: the model's from optimize's run.json, SUMO's the dedp policy's
    run = json.loads((st_run / "run.json").read_text())
    assert fid["delay_s"] == {"model": pytest.approx(run["predicted_delay"]["delay_s"]),
                              "sumo": pytest.approx(doc["policies"]["dedp"]["delay_s"])}
    assert fid["delay_s"]["model"] > 0
    # what SUMO's own 5 runs allow: between the model's R^2 and 1 here
    assert fid["r2"] < fid["ceiling_r2"] <= 1.0 and fid["link"]["r2"] < fid["link"]["ceiling_r2"] <= 1.0
    md = (rep / "report.md").read_text()
    assert f"Road links (the headline): **R^2 {fid['link']['r2']:.3f}**" in md
    assert f"{fid['delay_s']['model']:.1f} s predicted by the model, {fid['delay_s']['sumo']:.1f} s measured in SUMO" in md


def test_the_fidelity_headline_is_the_road_links():
    """validate's summary line and report.md lead with the road links' R^2 (the
    facilities' cumulative counts make the overall one near-perfect), the others labelled."""
    from dedp_sumo.replay.report import fidelity_line, markdown

    fid = {"r2": 0.991, "mae": 0.1, "n": 30, "link": {"r2": -0.3, "mae": 0.2, "n": 20},
           "facility": {"r2": 0.999, "mae": 0.05, "n": 10}, "delay_s": {"model": 1.84, "sumo": 14.6}}
    assert fidelity_line(fid) == ("fidelity: road links R^2 -0.300, MAE 0.200; all locations R^2 0.991, MAE 0.100; "
                                  "facilities R^2 0.999, MAE 0.050; delay per vehicle: model 1.8 s, SUMO 14.6 s")
    # no SUMO figure (dedp failed): no delay; no links: the overall figure alone
    assert fidelity_line({"r2": 0.5, "mae": 1.0, "n": 3, "delay_s": {"model": 2.0, "sumo": None}}) == \
        "fidelity: all locations R^2 0.500, MAE 1.000"
    assert fidelity_line({"r2": None, "mae": None, "note": "no prediction.csv"}) is None
    doc = {"scenario": {"name": "s", "sumocfg": "s.sumocfg", "scale": 1.0, "begin_s": 0.0, "end_s": 60.0}, "runs": 1, "seeds": [0],
           "policies": {}, "fidelity": fid}
    md = markdown(doc)
    assert "Road links (the headline): **R^2 -0.300**, MAE 0.200; all locations R^2 0.991" in md
    assert "| road links | -0.300 | n/a | 0.200 | 20 |" in md
    with_ceiling = {**fid, "link": {**fid["link"], "ceiling_r2": 0.819}}
    assert fidelity_line(with_ceiling).startswith("fidelity: road links R^2 -0.300 (SUMO's runs allow 0.819), MAE 0.200; ")
    rows = [l for l in md.splitlines() if l.startswith("| ") and l.split(" | ")[0][2:] in ("road links", "all locations", "facilities")]
    assert [r.split(" | ")[0][2:] for r in rows] == ["road links", "all locations", "facilities"]
    assert "1.8 s predicted by the model, 14.6 s measured in SUMO under dedp" in md


def test_the_ceiling_is_what_the_runs_scatter_leaves():
    """Runs = a signal of variance 1 plus noise of variance 4 per run: against the mean
    of R runs the signal itself reaches R^2 = 1 / (1 + 4 / R), which the estimate finds
    from the runs alone; the signal's own R^2 against that mean is about the same."""
    rng = np.random.default_rng(0)
    signal = rng.normal(size=(200, 50))
    for R in (2, 5, 20):
        runs = signal + rng.normal(scale=2.0, size=(R, 200, 50))
        assert ceiling_r2(runs) == pytest.approx(1 / (1 + 4 / R), abs=0.03)
        assert r2_mae(runs.mean(0), signal)["r2"] == pytest.approx(ceiling_r2(runs), abs=0.03)
    assert ceiling_r2(signal[None]) is None  # one run: no scatter to see
    assert ceiling_r2(np.stack([signal, signal])) == pytest.approx(1.0)


@pytest.mark.slow
def test_fidelity_perfect_and_shifted_prediction(st_report):
    rep = st_report
    with np.load(rep / "runs" / "dedp" / "seed3" / "counts.npz") as z:
        times, ids, c = z["times"], [str(x) for x in z["locations"]], z["counts"].astype(float) * 0.2
    kinds = {i: ("facility" if i.startswith("fac:") else "link") for i in ids}
    perfect = fidelity(times, ids, c.copy(), times, ids, c, kinds)
    assert perfect["r2"] == 1.0 and perfect["mae"] == 0.0
    assert perfect["link"]["r2"] == 1.0 and perfect["facility"]["r2"] == 1.0
    shifted = fidelity(times, ids, c + 1.0, times, ids, c, kinds)
    assert shifted["mae"] == pytest.approx(1.0)
    assert shifted["r2"] == pytest.approx(1 - c.size / ((c - c.mean()) ** 2).sum())
    assert r2_mae(c, np.full_like(c, c.mean()))["r2"] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.slow
def test_closed_loop_synthtown(st_report):
    """The policy releases every departure (home and work) and everybody arrives."""
    rep = st_report
    m = json.loads((rep / "runs" / "dedp_closed_loop" / "seed3" / "metrics.json").read_text())
    assert m["controller"]["released"] == 2 * ST_VEHICLES
    assert m["controller"]["held_at_end"] == 0
    assert m["metrics"]["arrived"] == ST_VEHICLES
    stops = ET.parse(rep / "runs" / "dedp_closed_loop" / "seed3" / "stops.xml").getroot().findall("stopinfo")
    assert len(stops) == ST_VEHICLES and all(s.get("actType") == "w" for s in stops)


@pytest.mark.slow
def test_faults_are_reported_and_the_rest_completes(st_run, tmp_path):
    """A worker killed mid-run, one that hangs and one whose SUMO fails are failed runs
    with their reasons; original and dedp still complete and the report is written."""
    from dedp_sumo.commands.validate import validate
    from dedp_sumo.replay.faults import HangAt, KillAt

    extra = (
        ReplayPlan("killed", controller=KillAt(6 * 3600.0)),
        ReplayPlan("hung", controller=HangAt(6 * 3600.0)),
        ReplayPlan("broken", additional_files=(tmp_path / "missing.add.xml",)),
    )
    res = validate(st_run, tmp_path / "rep", runs=1, baselines=("original",), workers=2, timeout_s=12,
                   end_s=7 * 3600.0, progress=False, extra_plans=extra)
    doc = json.loads((tmp_path / "rep" / "report.json").read_text())
    reasons = {f["policy"]: f["reason"] for f in doc["failed"]}
    assert reasons["killed"] == "killed by SIGKILL"
    assert reasons["hung"] == "timeout after 12 s"
    assert "missing.add.xml" in reasons["broken"] and reasons["broken"].startswith("Error")
    assert res.failed == 3
    for ok in ("original", "dedp"):
        assert doc["policies"][ok]["runs_ok"] == 1
        assert doc["policies"][ok]["arrived"] == 0  # nobody is home again by 07:00
    for bad in ("killed", "hung", "broken"):
        assert doc["policies"][bad]["runs_ok"] == 0 and doc["policies"][bad]["delay_s"] is None
    md = (tmp_path / "rep" / "report.md").read_text()
    assert "killed by SIGKILL" in md and "timeout after 12 s" in md
    # the hung worker is gone, not left running, and no spec pickle is left anywhere
    from dedp_sumo.replay.pool import SPEC_DIR_PREFIX, SPEC_FILE
    from dedp_sumo.replay.worker import PARENT_ENV

    assert not [p for p in (tmp_path / "rep").rglob("*") if p.name == SPEC_FILE]
    mine = f"{PARENT_ENV}={os.getpid()}".encode()
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                cmd = (proc / "cmdline").read_bytes().decode(errors="replace")
                if SPEC_DIR_PREFIX in cmd:
                    assert mine not in (proc / "environ").read_bytes().split(b"\0"), cmd
            except OSError:
                pass


def test_cli_bad_run_dir(tmp_path, capsys):
    rc, out, err = run_cli(["validate", tmp_path / "nothing", "-o", tmp_path / "rep"], capsys)
    assert rc == 2
    assert err.strip().startswith("ConfigError: ") and "run.json" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "rep" / "report.json").exists()


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, sumo_home):
    """Two 500 m edges; 'blocker' parks on the insertion point of 'stuck', which can
    never be inserted; 'free' drives the second edge."""
    d = tmp_path_factory.mktemp("tiny")
    net = netconvert_plain(d / "n.net.xml", """
        <node id="a" x="0" y="0"/><node id="b" x="500" y="0"/><node id="c" x="1000" y="0"/>""", """
        <edge id="ab" from="a" to="b" numLanes="1" speed="10"/><edge id="bc" from="b" to="c" numLanes="1" speed="10"/>""")
    (d / "n.rou.xml").write_text("""<routes>
 <vehicle id="blocker" depart="0" departPos="6" departSpeed="0"><route edges="ab bc"/><stop lane="ab_0" startPos="0" endPos="6" duration="10000"/></vehicle>
 <vehicle id="free" depart="0" departPos="0"><route edges="bc"/></vehicle>
 <vehicle id="stuck" depart="5" departPos="0"><route edges="ab bc"/></vehicle>
</routes>
""")
    (d / "n.sumocfg").write_text('<configuration><input><net-file value="n.net.xml"/><route-files value="n.rou.xml"/></input>'
                                 '<time><begin value="0"/><end value="100"/></time></configuration>')
    return Scenario("tiny", d / "n.sumocfg", net, (d / "n.rou.xml",), (), 0.0, 100.0)


def test_delay_of_a_vehicle_never_inserted(tiny, tmp_path):
    from dedp_sumo.replay.backends import run_all

    [r] = run_all([RunSpec(tiny, ReplayPlan("original"), 1, tmp_path / "r")], workers=1, progress=False)
    assert r.ok, r.reason
    m = r.metrics
    assert (m["vehicles"], m["arrived"], m["never_inserted"], m["unfinished"]) == (3, 1, 1, 1)
    ti = {t["id"]: t for t in _tripinfos(tmp_path / "r" / "tripinfo.xml")}
    free, blocker = ti["free"], ti["blocker"]
    # stuck: never inserted, counts end - depart = 100 - 5 s; the others timeLoss + departDelay
    by_hand = ((100.0 - 5.0) + float(free["timeLoss"]) + float(free["departDelay"])
               + float(blocker["timeLoss"]) + float(blocker["departDelay"])) / 3
    assert m["delay_s"] == pytest.approx(by_hand, abs=1e-9)
    assert m["travel_time_s"] == pytest.approx(float(free["duration"]))  # the only arrived vehicle


def test_results_do_not_depend_on_workers_or_order(tiny, tmp_path):
    from dedp_sumo.replay.backends import run_all

    specs = [RunSpec(tiny, ReplayPlan("original"), s, tmp_path / f"a{s}") for s in (1, 2, 3)]
    a = run_all(specs, workers=1, progress=False)
    rev = [RunSpec(tiny, ReplayPlan("original"), s, tmp_path / f"b{s}") for s in (3, 2, 1)]
    b = run_all(rev, workers=3, progress=False)[::-1]
    from dedp_sumo.replay.worker import WALL_CLOCK_KEYS

    strip = lambda r: {k: v for k, v in r.metrics.items() if k not in WALL_CLOCK_KEYS}
    assert [strip(r) for r in a] == [strip(r) for r in b]
    # the seed matters (SUMO draws each vehicle's speed factor from it)
    assert len({round(r.metrics["delay_s"], 6) for r in a}) > 1


def _free_green_grid(d: Path) -> Path:
    """The bundled grid with its programs re-loaded with min/max green 10-80 s, so the
    green shares are controllable (the net's static programs have min = max)."""
    from dedp_sumo.importers import safexml

    lines = ["<additional>"]
    for ev, el in safexml.iter_elements(GRID / "grid.net.xml", {"tlLogic"}):
        if ev != "end":
            continue
        lines.append(f'  <tlLogic id="{el.get("id")}" type="static" programID="free" offset="{el.get("offset", "0")}">')
        for ph in el.findall("phase"):
            g = "G" in ph.get("state") and "y" not in ph.get("state")
            mm = ' minDur="10" maxDur="80"' if g else ""
            lines.append(f'    <phase duration="{ph.get("duration")}" state="{ph.get("state")}"{mm}/>')
        lines.append("  </tlLogic>")
    lines.append("</additional>")
    (d / "free.add.xml").write_text("\n".join(lines) + "\n")
    cfg = d / "grid.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="{GRID / "grid.net.xml"}"/><route-files value="{GRID / "grid.rou.xml"}"/>'
                   f'<additional-files value="free.add.xml"/></input><time><begin value="0"/><end value="3600"/></time></configuration>')
    return cfg


@pytest.mark.slow
def test_closed_loop_sets_the_policy_greens_on_the_grid(tmp_path, sumo_home, monkeypatch):
    """A signal policy (table, green logits drawn at random so it differs from the
    scenario) runs open loop (signals.add.xml) and closed loop; SUMO then runs the
    closed-loop program, whose durations, read back from SUMO, are the open-loop file's."""
    import torch

    # eagerly: the value controller's marginal costs (one pass of the grid model, above the
    # compile threshold) would otherwise compile 6 support buckets, 30-60 s cold
    monkeypatch.setenv("DEDP_COMPILE", "0")

    from dedp_sumo.commands.import_network import import_network
    from dedp_sumo.commands.validate import validate
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
    from dedp_sumo.optim.export import policy_doc
    from dedp_sumo.rundir import RunDir
    from dedp_sumo.replay.sumo_outputs import write_signal_programs

    cfg = _free_green_grid(tmp_path)
    model_file = tmp_path / "grid.json.gz"
    model = import_network(cfg, model_file)
    conf = OptimizeConfig(controls=("signals",), policy="table", epochs=0)
    opt = EPOptimizer(model, conf)
    g = torch.Generator().manual_seed(7)
    with torch.no_grad():
        opt.policy.sig.copy_(torch.randn(opt.policy.sig.shape, generator=g, dtype=opt.policy.sig.dtype) * 1.5)
        opt.policy.begin_pass()
        green = opt.policy._green.cpu().numpy()
    run = tmp_path / "run"
    run.mkdir()
    RunDir(run).write_policy(policy_doc(opt, {"green": torch.as_tensor(green), "signal_interval_s": 900.0}, str(model_file)))
    write_signal_programs(model, green, 900.0, run / "signals.add.xml")
    from dataclasses import asdict

    (run / "run.json").write_text(json.dumps({"model_file": str(model_file), "config": asdict(conf),
                                              "outputs": ["policy.pt", "signals.add.xml"]}))
    rep = tmp_path / "rep"
    res = validate(run, rep, runs=1, baselines=("original",), workers=2, closed_loop=True, end_s=600.0, progress=False)
    doc = res.report
    assert doc["failed"] == []
    log = json.loads((rep / "runs" / "dedp_closed_loop" / "seed0" / "metrics.json").read_text())["controller"]
    first = {p["tls"]: p for p in log["programs"] if p["time_s"] == 0.0}
    assert len(first) == 16
    open_loop = {}
    for tl in ET.parse(run / "signals.add.xml").getroot().iter("tlLogic"):
        if tl.get("programID") == "dedp_0":
            open_loop[tl.get("id")] = [float(p.get("duration")) for p in tl.iter("phase")]
    changed = 0
    for tls, p in first.items():
        assert p["program"] == "dedp_closed_loop"
        assert p["durations_s"] == pytest.approx(open_loop[tls], abs=0.051), tls
        assert p["durations_s"][1] == 3.0 and p["durations_s"][3] == 3.0  # yellow kept
        assert sum(p["durations_s"]) == pytest.approx(90.0, abs=0.2)  # cycle kept
        assert all(10.0 - 0.05 <= p["durations_s"][i] <= 80.0 + 0.05 for i in (0, 2))  # min/max green
        changed += abs(p["durations_s"][0] - 42.0) >= 2.0
    assert changed >= 8  # the policy differs from the scenario's 42/42 s split
    for name in ("original", "dedp", "dedp_closed_loop", "dedp_value", "dedp_mpc"):
        assert doc["policies"][name]["runs_ok"] == 1
        assert doc["policies"][name]["arrived"] > 500  # traffic flows under every program
    value_log = json.loads((rep / "runs" / "dedp_value" / "seed0" / "metrics.json").read_text())["controller"]
    assert value_log["signals"] == 16 and value_log["switches"] > 16  # it switches on the counts it reads
    mpc_log = json.loads((rep / "runs" / "dedp_mpc" / "seed0" / "metrics.json").read_text())["controller"]
    assert mpc_log["signals"] == 16 and mpc_log["switches"] > 16
    # report.json records each controller's wall time per decision (the open-loop plans have none)
    for name in ("dedp_closed_loop", "dedp_value", "dedp_mpc"):
        d = doc["policies"][name]["decision_ms"]
        assert 0 < d["mean"] <= d["max"] and d["max_share_of_interval"] == pytest.approx(d["max"] / (1e3 * d["interval_s"]))
    assert doc["policies"]["dedp_closed_loop"]["decision_ms"]["interval_s"] == 60.0
    assert "decision_ms" not in doc["policies"]["dedp"] and "wall time per decision" in (rep / "report.md").read_text()
    # within the first 900 s interval the table's greens are the open-loop file's dedp_0, and
    # both start it at t = 0 in phase 0: SUMO then runs the very same signal timings
    cl, ol = doc["policies"]["dedp_closed_loop"], doc["policies"]["dedp"]
    assert (cl["delay_s"], cl["arrived"]) == (ol["delay_s"], ol["arrived"])

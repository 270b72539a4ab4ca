"""Signals end to end on a real-world net: import, optimize, validate in SUMO.

The net is a 450 m x 320 m piece of the OpenStreetMap city net (Berlin) that SUMO
ships with its DRT game (``tools/game/DRT/osm.net.xml``), cut with netconvert, with
its 6 traffic lights rebuilt as netconvert's fixed-time programs; the demand is
trips only (randomTrips, seeded), 300 trips in 5 minutes.  The optimize run must obey
the fallback rule (:mod:`dedp_sumo.optim.fallback`) and the delay SUMO measures under
``dedp`` must not be worse than under the scenario's own programs.  The runs pass
``--confirm-runs 0``: what is tested here is the model's own rule, checked by validate;
SUMO's confirmation in optimize has its tests in test_confirm_runs.
"""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import sumo_binary, sumo_env

pytestmark = [pytest.mark.sumo, pytest.mark.slow]

#: the cut, in the net's (conv) coordinates: 6 signalised junctions, 65 car edges
BOUNDARY = "1780,980,2230,1300"
SEEDS = 3


@pytest.fixture(scope="module")
def berlin_cut(tmp_path_factory, sumo_home):
    net_src = sumo_home / "tools" / "game" / "DRT" / "osm.net.xml"
    if not net_src.is_file():
        pytest.skip(f"{net_src} is not in this SUMO installation")
    d = tmp_path_factory.mktemp("berlin_cut")
    net = d / "cut.net.xml"
    subprocess.run([sumo_binary("netconvert"), "-s", str(net_src), "--keep-edges.in-boundary", BOUNDARY,
                    "--keep-edges.by-vclass", "passenger", "--no-turnarounds", "true", "--tls.rebuild", "true",
                    "--tls.default-type", "static", "-o", str(net), "--no-warnings", "true"],
                   check=True, env=sumo_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trips = d / "cut.trips.xml"
    subprocess.run([sys.executable, str(sumo_home / "tools" / "randomTrips.py"), "-n", str(net), "-o", str(trips),
                    "-b", "0", "-e", "300", "-p", "1.0", "--seed", "3", "--vehicle-class", "passenger", "--validate",
                    "--fringe-factor", "10", "--min-distance", "150",
                    "--trip-attributes", 'departLane="best" departSpeed="max"'],
                   check=True, env=sumo_env(), cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cfg = d / "cut.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="{net.name}"/><route-files value="{trips.name}"/></input>'
                   f'<time><begin value="0"/><end value="300"/></time></configuration>')
    return cfg


def test_optimized_signals_are_never_worse_than_the_own_programs(berlin_cut, tmp_path):
    from dedp_sumo.cli import main
    from dedp_sumo.commands.validate import validate
    from dedp_sumo.model.io import load_model

    model_file = tmp_path / "cut.json.gz"
    assert main(["import-network", str(berlin_cut), "--step", "10", "-o", str(model_file)]) == 0
    model = load_model(model_file)
    assert len(model.signals) == 6 and all(s.kind == "static" for s in model.signals)
    run = tmp_path / "run"
    assert main(["optimize", str(model_file), "--controls", "signals", "--epochs", "8", "--lr", "0.3", "--no-progress",
                 "--confirm-runs", "0", "-o", str(run)]) == 0
    fb = json.loads((run / "run.json").read_text())["fallback"]
    assert fb["considered"] == ["signals"]
    # the rule: the learned programs are written exactly when the model predicts a gain above the margin
    gain = fb["value_learned"] - fb["value_own"]
    assert (fb["fallen_back"] == ["signals"]) == (not gain > fb["margin"])
    assert (run / "signals.add.xml").is_file()  # learned, or the programs' own with why
    assert ("the scenario's own programs, kept" in (run / "signals.add.xml").read_text()) == (fb["fallen_back"] != [])

    rep = validate(run, tmp_path / "report", runs=SEEDS, baselines=("original",), workers=2, progress=False).report
    assert rep["failed"] == []
    orig, dedp = rep["policies"]["original"], rep["policies"]["dedp"]
    assert orig["runs_ok"] == dedp["runs_ok"] == SEEDS
    assert orig["arrived"] > 20  # traffic flows: the comparison is not between two gridlocks
    # never worse than the scenario's own programs, within the seeds' interval
    assert dedp["delay_s"] <= orig["interval95"]["delay_s"][1]
    if fb["fallen_back"]:
        # dedp is then the scenario itself: the same SUMO runs, seed by seed
        by = {(r["policy"], r["seed"]): r["metrics"] for r in rep["per_run"]}
        for s in rep["seeds"]:
            assert by[("dedp", s)]["delay_s"] == by[("original", s)]["delay_s"]
        assert "fallback" in dedp["notes"]


def test_a_known_gain_is_written_and_sumo_confirms_it(tmp_path, sumo_home):
    """One crossing, 1,400 veh/h west-east against 150 veh/h north-south, under
    netconvert's 42 s / 42 s program: one lane passes about 1,800 x 42/90 = 840 veh/h
    of green, so west-east queues.  The model sees the capacity bind and predicts a
    large gain from moving green to west-east; the learned program is written and
    SUMO measures a lower delay (measured: 183 s under the own program, 20 s learned;
    the model's value peaks at the 6th epoch, 142 margins above the own program's)."""
    from dedp_sumo.cli import main
    from dedp_sumo.commands.validate import validate

    cfg = _crossing(tmp_path, we_vph=1400, ns_vph=150, demand_s=600, end_s=900)
    model_file = tmp_path / "cross.json.gz"
    assert main(["import-network", str(cfg), "--step", "10", "-o", str(model_file)]) == 0
    run = tmp_path / "run"
    assert main(["optimize", str(model_file), "--controls", "signals", "--epochs", "6", "--lr", "0.3", "--no-progress",
                 "--confirm-runs", "0", "-o", str(run)]) == 0
    fb = json.loads((run / "run.json").read_text())["fallback"]
    assert fb["fallen_back"] == [] and fb["value_learned"] - fb["value_own"] > 10 * fb["margin"]
    assert (run / "signals.add.xml").is_file()
    rep = validate(run, tmp_path / "report", runs=SEEDS, baselines=("original",), workers=2, progress=False).report
    orig, dedp = rep["policies"]["original"], rep["policies"]["dedp"]
    assert rep["failed"] == [] and orig["runs_ok"] == dedp["runs_ok"] == SEEDS
    # a clear gain, beyond the seeds' intervals
    assert dedp["interval95"]["delay_s"][1] < orig["interval95"]["delay_s"][0]
    assert dedp["delay_s"] < 0.5 * orig["delay_s"]


def test_a_shorter_cycle_is_found_and_sumo_confirms_it(tmp_path):
    """One crossing, 400 veh/h west-east and 400 veh/h north-south on one lane each,
    under netconvert's program for a 150 s cycle (72 s greens): far more capacity than
    demand, so drivers mostly wait for the other direction's long green.  With
    ``--signal-timing cycle`` the model sees that red time; the cycle search cuts the
    greens (``--controls cycles``), the learned program is written, and SUMO measures
    less delay.  Closed loop, the learned plan runs as the open-loop file has it, and
    the value-function controller (dedp_value), which switches on the counts, beats the
    150 s program too.  One epoch: the search runs before the first (measured: factor
    0.45 chosen, SUMO's delay 30.0 s under the own program, 17.7 s learned; two more
    epochs change the value by 0.01)."""
    from dedp_sumo.cli import main
    from dedp_sumo.commands.validate import validate

    cfg = _crossing(tmp_path, we_vph=400, ns_vph=400, demand_s=900, end_s=1200, cycle_s=150)
    model_file = tmp_path / "cross.json.gz"
    assert main(["import-network", str(cfg), "--step", "5", "-o", str(model_file)]) == 0
    run = tmp_path / "run"
    assert main(["optimize", str(model_file), "--controls", "cycles", "--signal-timing", "cycle", "--epochs", "1",
                 "--no-progress", "--confirm-runs", "0", "-o", str(run)]) == 0
    doc = json.loads((run / "run.json").read_text())
    search, fb = doc["cycle_search"], doc["fallback"]
    values = dict(zip(search["factors"], search["values"]))
    assert max(search["chosen_factors"]) < 0.8 and values[search["chosen"]] > values[1.0]
    assert fb["fallen_back"] == [] and (run / "signals.add.xml").is_file()
    rep = validate(run, tmp_path / "report", runs=SEEDS, baselines=("original",), workers=2, closed_loop=True,
                   progress=False).report
    orig, dedp = rep["policies"]["original"], rep["policies"]["dedp"]
    assert rep["failed"] == [] and orig["runs_ok"] == dedp["runs_ok"] == SEEDS
    assert dedp["interval95"]["delay_s"][1] < orig["interval95"]["delay_s"][0]
    closed, value = rep["policies"]["dedp_closed_loop"], rep["policies"]["dedp_value"]
    assert closed["delay_s"] == dedp["delay_s"] and closed["arrived"] == dedp["arrived"]
    assert value["runs_ok"] == SEEDS and value["interval95"]["delay_s"][1] < orig["interval95"]["delay_s"][0]
    mpc = rep["policies"]["dedp_mpc"]
    assert mpc["runs_ok"] == SEEDS and mpc["interval95"]["delay_s"][1] < orig["interval95"]["delay_s"][0]


def _crossing(tmp_path, *, we_vph: float, ns_vph: float, demand_s: float, end_s: float, cycle_s: float = 90.0):
    """One signalised crossing of single-lane roads (netconvert's program for a
    ``cycle_s`` cycle), with west-east and north-south flows; returns its .sumocfg."""
    from conftest import netconvert_plain

    net = netconvert_plain(tmp_path / "cross.net.xml", """
        <node id="C" x="0" y="0" type="traffic_light"/>
        <node id="W" x="-300" y="0"/><node id="E" x="300" y="0"/><node id="N" x="0" y="300"/><node id="S" x="0" y="-300"/>
        """, "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.89"/>'
                       for a, b in ("WC", "CE", "EC", "CW", "NC", "CS", "SC", "CN")),
        "--no-turnarounds", "true", "--tls.cycle.time", f"{cycle_s:g}")
    flow = '    <flow id="{}" begin="0" end="{:g}" vehsPerHour="{:g}" from="{}" to="{}" departLane="best" departSpeed="max"/>\n'
    (tmp_path / "cross.rou.xml").write_text(
        "<routes>\n" + flow.format("we", demand_s, we_vph, "WC", "CE") + flow.format("ns", demand_s, ns_vph, "NC", "CS")
        + "</routes>\n")
    cfg = tmp_path / "cross.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="{net.name}"/><route-files value="cross.rou.xml"/></input>'
                   f'<time><begin value="0"/><end value="{end_s:g}"/></time></configuration>')
    return cfg

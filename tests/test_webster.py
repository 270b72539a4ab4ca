"""Programs that never switch within the horizon (scenarios meant for manual or
external control) are replaced at import by Webster's plan for the modelled demand,
and what optimize writes then switches in SUMO."""
from __future__ import annotations

import dataclasses
import json
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from conftest import REPO, run_cli, sumo_env
from dedp_sumo.model.core import SignalPhase
from dedp_sumo.model.webster import (ADDED_PHASE, PROGRAM_ID, added_phases, movement_flows, never_switches,
                                     replace_never_switching, serve_unserved, unserved, webster_program)
from models import signal_model


def _stuck(model, seconds=10_000.0):
    sp = model.signals[0]
    phases = tuple(dataclasses.replace(p, duration_s=seconds, min_dur_s=min(p.min_dur_s, seconds), max_dur_s=seconds)
                   for p in sp.phases)
    return dataclasses.replace(model, signals=(dataclasses.replace(sp, phases=phases),))


def test_a_program_never_switches_when_one_green_outlasts_the_horizon():
    m = signal_model(steps=60, step_s=10.0)  # 600 s
    assert not never_switches(m.signals[0], 600.0)
    assert never_switches(_stuck(m).signals[0], 600.0)
    assert never_switches(_stuck(m, 600.0).signals[0], 600.0) and not never_switches(_stuck(m, 599.0).signals[0], 600.0)
    assert not never_switches(dataclasses.replace(_stuck(m).signals[0], kind="actuated"), 600.0)
    one_green = dataclasses.replace(m.signals[0], phases=(SignalPhase("GG", 10_000, 5, 10_000),))
    assert not never_switches(one_green, 600.0)  # nothing to switch to


def _blocked(m):
    """``m`` with approach b's green turned red: its movements have no phase left."""
    sp = m.signals[0]
    red_b = tuple(dataclasses.replace(p, state=p.state.replace("G", "r")) if i == 2 else p for i, p in enumerate(sp.phases))
    moves = [e for e in m.events if e.kind == "move" and e.signal == 0 and 2 in e.phases]
    assert moves
    blocked = dataclasses.replace(m, signals=(dataclasses.replace(sp, phases=red_b),),
                                  events=tuple(dataclasses.replace(e, phases=tuple(k for k in e.phases if k != 2))
                                               if e in moves else e for e in m.events))
    return blocked, moves


def test_a_movement_no_green_phase_serves_is_named():
    m = signal_model(n_a=40, n_b=20, steps=60, step_s=10.0)
    assert unserved(m) == []
    blocked, moves = _blocked(m)
    names = {(tl, a) for tl, a, _b in unserved(blocked)}
    assert names == {(m.signals[0].id, m.locations[e.src].source_id) for e in moves}


def test_an_unserved_approach_gets_a_phase_of_its_own():
    m = signal_model(n_a=40, n_b=20, steps=60, step_s=10.0)
    assert serve_unserved(m) is m
    blocked, moves = _blocked(m)
    out = serve_unserved(blocked)
    assert unserved(out) == [] and out.signals[0].program_id == PROGRAM_ID
    b = {blocked.locations[e.src].source_id for e in moves}
    assert added_phases(out) == [(m.signals[0].id, a) for a in sorted(b)]
    sp, old = out.signals[0], blocked.signals[0]
    # the old phases keep their states; then the approach's green, its yellow and all-red
    assert [p.state for p in sp.phases[:len(old.phases)]] == [p.state for p in old.phases]
    green, yellow, red = sp.phases[len(old.phases):]
    links = sp.links
    assert all((c == "G") == (links[i][0] in b) for i, c in enumerate(green.state)) and "G" in green.state
    assert yellow.state == green.state.replace("G", "y") and set(red.state) == {"r"}
    assert green.name.startswith(ADDED_PHASE) and (yellow.duration_s, red.duration_s) == (3.0, 2.0)
    # the approach's movements are green in it, the others are not; Webster times it
    k = len(old.phases)
    for e, ev in enumerate(out.events):
        if ev.kind == "move" and ev.signal == 0:
            assert (k in ev.phases) == (out.locations[ev.src].source_id in b)
    assert 30 - 0.5 <= sp.cycle_s <= 150.5 and green.duration_s >= 5.0


def test_webster_times_the_phases_from_the_demand():
    # 40 vehicles on a and 20 on b in 600 s, saturation flow 0.5 veh/s: flow ratios
    # 2/15 and 1/15, Y = 0.2; L = 2 x 3 s yellow + 2 x 2 s start-up = 10 s, so
    # C = (1.5 L + 5) / (1 - Y) = 25 s, raised to the 30 s minimum; the 24 s of green
    # are 5 s each plus the 14 s left in proportion 2:1
    m = _stuck(signal_model(n_a=40, n_b=20, steps=60, step_s=10.0))
    q = movement_flows(m)
    assert sorted(q[q > 0]) == pytest.approx([20 / 600, 40 / 600])
    sp = webster_program(m, 0, q)
    assert sp.program_id == PROGRAM_ID
    assert [p.duration_s for p in sp.phases] == [14.3, 3.0, 9.7, 3.0]
    assert [p.state for p in sp.phases] == [p.state for p in m.signals[0].phases]
    assert sp.phases[0].min_dur_s == 5.0 and sp.phases[0].max_dur_s == pytest.approx(30.0)
    # congested approaches get the longest cycle
    heavy = _stuck(signal_model(n_a=300, n_b=300, steps=60, step_s=10.0))
    assert webster_program(heavy, 0, movement_flows(heavy)).cycle_s == pytest.approx(150.0, abs=0.2)


def test_only_the_programs_that_never_switch_are_replaced():
    m = signal_model()
    assert replace_never_switching(m) is m
    stuck = _stuck(m)
    out = replace_never_switching(stuck)
    assert out.signals[0].program_id == PROGRAM_ID and out.signals[0].cycle_s < 150.5
    assert dataclasses.replace(out, signals=stuck.signals) == stuck  # nothing else changed


@pytest.mark.sumo
def test_a_grid_whose_programs_never_switch_gets_a_plan_that_switches_in_sumo(tmp_path, capsys):
    src = REPO / "networks" / "grid"
    net = re.sub(r'(<phase duration=")[0-9.]+(")', r"\g<1>10000\2", (src / "grid.net.xml").read_text())
    (tmp_path / "stuck.net.xml").write_text(net)
    shutil.copy(src / "grid.rou.xml", tmp_path / "stuck.rou.xml")
    cfg = (src / "grid.sumocfg").read_text().replace("grid.net.xml", "stuck.net.xml").replace("grid.rou.xml", "stuck.rou.xml")
    (tmp_path / "stuck grid.sumocfg").write_text(cfg.replace('<end value="3600"/>', '<end value="300"/>'))
    model = tmp_path / "stuck.json.gz"
    rc, _, err = run_cli(["import-network", tmp_path / "stuck grid.sumocfg", "--step", "5", "-o", model], capsys)
    assert rc == 0 and "16 traffic light program(s) never switch within the horizon" in err, err
    run = tmp_path / "run"
    rc, _, err = run_cli(["optimize", model, "--controls", "signals", "--epochs", "0", "--no-progress", "-o", run], capsys)
    assert rc == 0, err
    tls = ET.parse(run / "signals.add.xml").getroot().findall("tlLogic")
    assert len(tls) == 16
    for tl in tls:
        d = [float(p.get("duration")) for p in tl.iter("phase")]
        assert 30 - 0.5 <= sum(d) <= 150.5 and max(d) < 150, d
    # in SUMO every light now cycles through all its phases within two of its cycles
    res = subprocess.run([sys.executable, "-c", _PHASES_SEEN, "-c", str(tmp_path / "stuck grid.sumocfg"), "-a",
                          str(run / "signals.add.xml"), "--end", "310"], env=sumo_env(), capture_output=True, text=True,
                         timeout=300)
    seen = json.loads(res.stdout.split("PHASES ", 1)[1]) if "PHASES " in res.stdout else res.stderr
    assert isinstance(seen, dict) and len(seen) == 16, seen
    assert all(prog.startswith("dedp_") and n == 4 for prog, n in seen.values()), seen


_PHASES_SEEN = r"""
import json, sys
import libsumo as traci
traci.start(["sumo", *sys.argv[1:], "--no-step-log", "true", "--no-warnings", "true"])
seen = {t: set() for t in traci.trafficlight.getIDList()}
while traci.simulation.getTime() < 300:
    traci.simulationStep()
    for t in seen:
        seen[t].add(traci.trafficlight.getPhase(t))
print("PHASES " + json.dumps({t: [traci.trafficlight.getProgram(t), len(p)] for t, p in seen.items()}))
traci.close()
"""


@pytest.mark.sumo
def test_an_approach_no_phase_serves_gets_one_that_sumo_runs(tmp_path, capsys):
    from test_signals_validate import _crossing

    cfg = _crossing(tmp_path, we_vph=300, ns_vph=200, demand_s=300, end_s=600)
    net = ET.parse(tmp_path / "cross.net.xml").getroot()
    phases = net.find("tlLogic").findall("phase")
    # a program that repeats the second green and its yellow: the first green's movements get none
    keep = [phases[2], phases[3]] * 2
    (tmp_path / "one_green.add.xml").write_text(
        '<additional><tlLogic id="C" type="static" programID="half" offset="0">'
        + "".join(f'<phase duration="{p.get("duration")}" state="{p.get("state")}"/>' for p in keep)
        + "</tlLogic></additional>\n")
    cfg.write_text(cfg.read_text().replace("</input>", '<additional-files value="one_green.add.xml"/></input>'))
    rc, _, err = run_cli(["import-network", cfg, "--step", "5", "-o", tmp_path / "m.json.gz"], capsys)
    assert rc == 0, err
    line = next(l for l in err.splitlines() if "get green in no phase" in l)
    assert "1 approach(es)" in line and "(C: NC)" in line and "adds a phase" in line, line
    run = tmp_path / "run"
    rc, _, err = run_cli(["optimize", tmp_path / "m.json.gz", "--controls", "signals", "--epochs", "0", "--no-progress",
                          "-o", run], capsys)
    assert rc == 0, err
    text = (run / "signals.add.xml").read_text()
    assert "Webster's plans for the demand for 1 light(s)" in text
    states = [p.get("state") for p in ET.parse(run / "signals.add.xml").getroot().iter("phase")]
    assert states[4:] == ["GGGrrrrrrrrr", "yyyrrrrrrrrr", "rrrrrrrrrrrr"], states
    # in SUMO the north-south flow (17 vehicles) now gets through; under the program almost none does
    arrived = {}
    for name, extra in (("own", []), ("written", ["-a", str(run / "signals.add.xml")])):
        out = tmp_path / f"{name}.tripinfo.xml"
        subprocess.run(["sumo", "-c", str(cfg), *extra, "--tripinfo-output", str(out), "--no-step-log", "true",
                        "--no-warnings", "true"], env=sumo_env(), check=True, capture_output=True, timeout=300)
        arrived[name] = sum(t.get("id").startswith("ns") for t in ET.parse(out).getroot().iter("tripinfo"))
    assert arrived["own"] <= 2 and arrived["written"] >= 15, arrived
    # so does dedp_mpc, which installs the program with the added phase
    out = tmp_path / "mpc.tripinfo.xml"
    rc, _, err = run_cli(["control", run, "--", "--tripinfo-output", out, "--no-step-log", "true"], capsys)
    assert rc == 0, err
    assert sum(t.get("id").startswith("ns") for t in ET.parse(out).getroot().iter("tripinfo")) >= 15

"""Traffic-engineering baselines (``dedp_sumo.baselines``), prepared and run in SUMO.

Every plan is replayed in a subprocess through libsumo (a process runs one libsumo
simulation), by ``_RUN`` below: load the scenario with the plan's route and
additional files, call the plan's controller every ``interval_s``, and report the
programs SUMO runs, the detectors it built, one signal's state timeline and the trip
statistics (delay = timeLoss + departDelay, never-inserted vehicles included).
"""
from __future__ import annotations

import json
import pickle
import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO, netconvert_plain, sumo_env
from dedp_sumo.baselines import sumo_tools
from dedp_sumo.replay.max_pressure import MaxPressureSpec, Movement, choose_phase, clearance, phase_pressure
from dedp_sumo.baselines.registry import make_plan
from dedp_sumo.baselines.routes import prepare_due, prepare_shortest_path
from dedp_sumo.baselines.signals import read_programs
from dedp_sumo.errors import SimulationError
from dedp_sumo.replay.plan import ReplayPlan, Scenario

GRID = REPO / "networks" / "grid"
SYNTHTOWN = REPO / "networks" / "synthtown"

_RUN = r"""
import json, pickle, sys, tempfile, os
import xml.etree.ElementTree as ET  # SUMO's own tripinfo output
import libsumo as traci
job = json.loads(sys.argv[1])
plan = pickle.loads(bytes.fromhex(job["plan"]))
ti = os.path.join(tempfile.mkdtemp(), "tripinfo.xml")
end = job["end"]
args = ["sumo", "-c", job["cfg"], "--end", str(end), "--no-step-log", "true", "--no-warnings", "true",
        "--duration-log.disable", "true", "--seed", "1", "--tripinfo-output", ti,
        "--tripinfo-output.write-unfinished", "true", "--tripinfo-output.write-undeparted", "true"]
if plan.route_files is not None:
    args += ["-r", ",".join(plan.route_files)]
if plan.additional_files:
    args += ["-a", ",".join(plan.additional_files)]
traci.start(args + list(plan.sumo_args))
tl = traci.trafficlight
out = {"programs": {}, "loops": len(traci.inductionloop.getIDList()), "areas": len(traci.lanearea.getIDList())}
for t in tl.getIDList():
    p = tl.getProgram(t)
    out["programs"][t] = [p, [l.type for l in tl.getAllProgramLogics(t) if l.programID == p][0]]
ctrl = plan.controller.make(None) if plan.controller is not None else None
if ctrl is not None:
    ctrl.start(traci)
watch = job.get("watch")
timeline = []
nxt = traci.simulation.getTime()
while traci.simulation.getTime() < end - 1e-9:
    traci.simulationStep()
    t = traci.simulation.getTime()
    if ctrl is not None and t + 1e-9 >= nxt:
        ctrl.step(traci, t)
        nxt += ctrl.interval_s
    if watch:
        s = tl.getRedYellowGreenState(watch)
        if timeline and timeline[-1][0] == s:
            timeline[-1][1] += 1
        else:
            timeline.append([s, 1])
traci.close()
trips = []
for el in ET.parse(ti).getroot().iter("tripinfo"):
    trips.append({k: el.get(k) for k in ("id", "depart", "departDelay", "timeLoss", "waitingTime", "duration",
                                         "arrival", "stopTime", "routeLength")})
out["timeline"] = timeline
out["trips"] = trips
print("RUN-JSON " + json.dumps(out))
"""


def run_plan(plan: ReplayPlan, cfg: Path, end: float, watch: str | None = None, timeout: float = 120) -> dict:
    """Replay ``plan`` on ``cfg`` until ``end`` in a libsumo subprocess."""
    pytest.importorskip("libsumo")
    job = {"plan": pickle.dumps(_str_paths(plan)).hex(), "cfg": str(cfg), "end": end, "watch": watch}
    res = subprocess.run([sys.executable, "-c", _RUN, json.dumps(job)], env={**sumo_env(), "PYTHONPATH": str(REPO)},
                         capture_output=True, text=True, timeout=timeout)
    for line in res.stdout.splitlines():
        if line.startswith("RUN-JSON "):
            out = json.loads(line[len("RUN-JSON "):])
            trips = out["trips"]
            n = len(trips)
            out["n"] = n
            out["never_inserted"] = sum(float(t["depart"]) < 0 for t in trips)
            out["arrived"] = sum(float(t["arrival"]) >= 0 for t in trips)
            out["delay_s"] = sum(float(t["timeLoss"]) + float(t["departDelay"]) for t in trips) / n
            out["waiting_s"] = sum(float(t["waitingTime"]) for t in trips) / n
            return out
    raise AssertionError(f"replay failed: rc={res.returncode}\n{res.stdout[-2000:]}\n{res.stderr[-3000:]}")


def _str_paths(plan: ReplayPlan) -> ReplayPlan:
    import dataclasses

    return dataclasses.replace(plan, route_files=None if plan.route_files is None else tuple(map(str, plan.route_files)),
                               additional_files=tuple(map(str, plan.additional_files)))


def write_cfg(path: Path, net: Path, routes: list[Path], end: float, additional: list[Path] = ()) -> Path:
    add = f'<additional-files value="{",".join(map(str, additional))}"/>' if additional else ""
    path.write_text(f"""<configuration><input><net-file value="{net}"/>
<route-files value="{",".join(map(str, routes))}"/>{add}</input>
<time><begin value="0"/><end value="{end:g}"/></time></configuration>\n""")
    return path


def scenario(name: str, cfg: Path, net: Path, routes: list[Path], end: float, additional=()) -> Scenario:
    return Scenario(name, cfg, net, tuple(routes), tuple(additional), 0.0, end)


@pytest.fixture(scope="module")
def small_grid(tmp_path_factory) -> Scenario:
    """The bundled grid with the trips of its first 600 s (1,200 of 7,200)."""
    d = tmp_path_factory.mktemp("grid")
    src = (GRID / "grid.rou.xml").read_text()
    lines = [l for l in src.splitlines()
             if "<trip " not in l or float(re.search(r'depart="([\d.]+)"', l).group(1)) < 600]
    routes = d / "grid600.rou.xml"
    routes.write_text("\n".join(lines) + "\n")
    cfg = write_cfg(d / "grid600.sumocfg", GRID / "grid.net.xml", [routes], 600)
    return scenario("grid600", cfg, GRID / "grid.net.xml", [routes], 600)


def _runs(timeline: list, pred) -> list[int]:
    return [n for s, n in timeline if pred(s)]


# --------------------------------------------------------------------------- actuated, delay_based

@pytest.mark.sumo
@pytest.mark.parametrize("kind,type_code", [("actuated", 3), ("delay_based", 5)])
def test_adaptive_programs_are_active_and_adapt(sumo_home, small_grid, tmp_path, kind, type_code):
    plan = make_plan(kind, small_grid, tmp_path)
    programs = read_programs(small_grid)
    assert len(programs) == 16
    res = run_plan(plan, small_grid.sumocfg, 660, watch="B1")
    # every signal runs the new program, of SUMO's type code (libsumo.TrafficLightType)
    assert set(res["programs"]) == set(programs)
    assert all(p == [kind, type_code] for p in res["programs"].values()), res["programs"]
    # SUMO built the detectors itself: induction loops (actuated) or lane-area detectors (delay_based)
    assert (res["loops"] if kind == "actuated" else res["areas"]) >= 16 * 4
    # greens adapt to traffic within [minDur, maxDur] = [5, 50], unlike the static 42 s
    greens = _runs(res["timeline"][1:-1], lambda s: "G" in s and "y" not in s)
    assert greens and all(5 <= g <= 50 for g in greens), greens
    assert len(set(greens)) >= 3 and min(greens) < 42, greens
    # transitions stay the scenario's 3 s yellow
    assert set(_runs(res["timeline"][1:-1], lambda s: "y" in s)) == {3}
    assert res["never_inserted"] == 0 and res["arrived"] > 0.8 * res["n"]


# --------------------------------------------------------------------------- webster

def _tls_links(net: Path) -> dict[str, dict[int, tuple[str, str]]]:
    links: dict[str, dict[int, tuple[str, str]]] = {}
    for el in sumo_tools.top_level(net):
        if el.tag == "connection" and el.get("tl"):
            links.setdefault(el.get("tl"), {})[int(el.get("linkIndex"))] = (el.get("from"), el.get("to"))
    return links


@pytest.mark.sumo
def test_webster_adapts_cycle_and_greens_to_flows(sumo_home, small_grid, tmp_path):
    plan = make_plan("webster", small_grid, tmp_path)
    orig = read_programs(small_grid)
    adapted = {p.tls_id: p for p in read_programs(
        Scenario("x", small_grid.sumocfg, small_grid.net_file, (), plan.additional_files, 0, 600)).values()}
    assert set(adapted) == set(orig)
    # flows per green phase from the free-flow routes Webster was given
    routed = sumo_tools.read_routed(tmp_path / "free_flow" / "free_flow.rou.xml")
    assert len(routed) == 1200
    passes: dict[tuple[str, str], int] = {}
    for v in routed:
        for a, b in zip(v.edges, v.edges[1:]):
            passes[(a, b)] = passes.get((a, b), 0) + 1
    links = _tls_links(small_grid.net_file)
    agree = 0
    for tid, p in adapted.items():
        o = orig[tid]
        assert [ph.state for ph in p.phases] == [ph.state for ph in o.phases]  # same phases
        assert [ph.duration_s for ph in p.phases if "y" in ph.state] == [3, 3]  # the scenario's yellow
        assert p.cycle_s != o.cycle_s  # a new cycle (the scenario's is 90 s)
        flows, greens = [], []
        for ph in p.phases:
            if "y" in ph.state:
                continue
            moves = {links[tid][i] for i, c in enumerate(ph.state) if c in "Gg"}
            flows.append(sum(passes.get(m, 0) for m in moves))
            greens.append(ph.duration_s)
        agree += (flows[0] - flows[1]) * (greens[0] - greens[1]) >= 0
    # the direction with more traffic gets the longer green (Webster's split follows the
    # critical lane flows, so a few near-equal signals may differ)
    assert agree >= 13, agree
    res = run_plan(plan, small_grid.sumocfg, 660)
    assert all(v[0] == "webster" for v in res["programs"].values())
    assert res["never_inserted"] == 0


# --------------------------------------------------------------------------- max pressure

def test_max_pressure_decision_rules():
    spec = MaxPressureSpec(min_green_s=5, decision_s=5, max_red_s=60)
    a = [Movement("a_in", "a_out", "A", 0.6, 1.0), Movement("a_in", "a_right", "R", 0.4, 1.0)]
    b = [Movement("b_in", "b_out", "B", 0.6, 0.5), Movement("b_in", "b_out2", "B", 0.6, 0.5)]
    queue = {("a_in", "A"): 10, ("b_in", "B"): 6}
    count = {"a_out": 0, "a_right": 2, "b_out": 0, "b_out2": 0}
    pa, pb = phase_pressure(a, queue, count, {}), phase_pressure(b, queue, count, {})
    # per-movement queues: nobody turns right at a (its exit holds 2), b's 6 use two lanes
    assert pa == pytest.approx(0.6 * 10 - 0.4 * 2) and pb == pytest.approx(2 * 0.6 * 3)
    # the larger pressure wins after min green, not before
    assert choose_phase([pa, pb], [True, True], 1, 10.0, 0.0, [10.0, 10.0], spec) == 0
    assert choose_phase([pa, pb], [True, True], 1, 4.0, 0.0, [4.0, 4.0], spec) == 1
    # downstream queues count against a movement
    assert phase_pressure(a, queue, {**count, "a_out": 12}, {}) < 0
    # spillback guard: a jammed outgoing lane takes the phase out of the choice
    assert phase_pressure(a, queue, count, {"a_out": True}) is None
    assert choose_phase([None, pb], [False, True], 0, 10.0, 0.0, [10.0, 0.0], spec) == 1
    # starvation guard: waiting vehicles unserved for more than max red get the green
    assert choose_phase([pa, pb], [True, True], 0, 70.0, 0.0, [70.0, 5.0], spec) == 1
    assert choose_phase([pa, pb], [True, False], 0, 70.0, 0.0, [70.0, 5.0], spec) == 0
    # clearance: yellow then all-red only for the links that lose green
    steps = clearance("GGrr", "rGGr", 3.0, 2.0)
    assert steps == [("yGrr", 3.0), ("rGrr", 2.0)]
    assert pickle.loads(pickle.dumps(spec)) == spec


def _cross(tmp_path: Path, we_vph: float, ns_vph: float, until: float) -> tuple[Path, Path]:
    """One signalised crossing, one lane per arm, 300 m approaches (netconvert's default
    program: 42 s green, 3 s yellow per direction); straight flows only."""
    net = netconvert_plain(tmp_path / "cross.net.xml", """
        <node id="C" x="0" y="0" type="traffic_light"/>
        <node id="W" x="-300" y="0"/><node id="E" x="300" y="0"/><node id="N" x="0" y="300"/><node id="S" x="0" y="-300"/>
        """, "\n".join(f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.89"/>'
                       for a, b in [("W", "C"), ("C", "E"), ("E", "C"), ("C", "W"), ("N", "C"), ("C", "S"), ("S", "C"),
                                    ("C", "N")]), "--no-turnarounds", "true")
    rou = tmp_path / "cross.rou.xml"
    rou.write_text(f"""<routes>
    <flow id="we" begin="0" end="{until:g}" vehsPerHour="{we_vph:g}" from="WC" to="CE" departLane="best" departSpeed="max"/>
    <flow id="ns" begin="0" end="{until:g}" vehsPerHour="{ns_vph:g}" from="NC" to="CS" departLane="best" departSpeed="max"/>
</routes>\n""")
    return net, write_cfg(tmp_path / "cross.sumocfg", net, [rou], until)


@pytest.mark.sumo
def test_max_pressure_beats_fixed_time_on_unequal_demand(sumo_home, tmp_path):
    # 1,400 veh/h west-east is more than 42 s of a 90 s cycle can pass on one lane
    # (about 850 veh/h); 150 veh/h north-south needs little green
    net, cfg = _cross(tmp_path, 1400, 150, 600)
    sc = scenario("cross", cfg, net, [], 600)
    spec = MaxPressureSpec(max_red_s=60)
    fixed = run_plan(make_plan("original", sc, tmp_path), cfg, 900, watch="C")
    mp = run_plan(ReplayPlan("max_pressure", controller=spec), cfg, 900, watch="C")
    assert fixed["n"] == mp["n"] > 200
    # a clear reduction of the mean waiting time (measured: 50.6 s fixed, 4.8 s max
    # pressure; delay 188 s against 18 s, as the fixed split also delays insertions)
    assert mp["waiting_s"] < 0.5 * fixed["waiting_s"], (mp["waiting_s"], fixed["waiting_s"])
    assert mp["delay_s"] < 0.6 * fixed["delay_s"]
    tl = mp["timeline"][1:-1]
    # the scenario's 3 s yellow on every switch, greens of at least min green
    assert set(_runs(tl, lambda s: "y" in s)) == {3}
    assert min(_runs(tl, lambda s: "y" not in s)) >= spec.min_green_s
    # starvation guard: north-south is red for at most max red (+ the decision
    # interval and the clearance), and everybody gets through
    ns_red = _runs(tl, lambda s: s[1] not in "Gg")
    assert max(ns_red) <= spec.max_red_s + spec.decision_s + 3 + 1, max(ns_red)
    assert mp["arrived"] == mp["n"]
    # ... while west-east gets most of the green
    green_we = sum(n for s, n in tl if s[10] in "Gg")
    green_ns = sum(n for s, n in tl if s[1] in "Gg")
    assert green_we > 2 * green_ns


@pytest.mark.sumo
def test_max_pressure_spillback_guard_holds_a_blocked_exit(sumo_home, tmp_path):
    """West-east exits into a 70 m lane blocked by a stopped vehicle: with the guard
    the crossing stops giving west-east green while the exit is jammed, so north-south
    traffic gets it; without the guard (jam fraction above 1) the heavier west-east
    queue keeps the green it cannot use (the exit's 8 vehicles do not outweigh the
    40 waiting on the 300 m approach)."""
    net = netconvert_plain(tmp_path / "block.net.xml", """
        <node id="C" x="0" y="0" type="traffic_light"/>
        <node id="W" x="-300" y="0"/><node id="E" x="80" y="0"/><node id="N" x="0" y="300"/><node id="S" x="0" y="-300"/>
        """, """
        <edge id="WC" from="W" to="C" numLanes="1" speed="13.89"/><edge id="CE" from="C" to="E" numLanes="1" speed="13.89"/>
        <edge id="NC" from="N" to="C" numLanes="1" speed="13.89"/><edge id="CS" from="C" to="S" numLanes="1" speed="13.89"/>
        """, "--no-turnarounds", "true")
    rou = tmp_path / "block.rou.xml"
    rou.write_text("""<routes>
    <vehicle id="blocker" depart="0" departPos="0" departSpeed="max"><route edges="WC CE"/><stop lane="CE_0" endPos="60" duration="10000"/></vehicle>
    <flow id="we" begin="1" end="400" vehsPerHour="1200" from="WC" to="CE" departSpeed="max"/>
    <flow id="ns" begin="1" end="400" vehsPerHour="400" from="NC" to="CS" departSpeed="max"/>
</routes>\n""")
    cfg = write_cfg(tmp_path / "block.sumocfg", net, [rou], 400)
    runs = {}
    for name, guard in (("guard", True), ("no_guard", False)):
        spec = MaxPressureSpec(spillback_guard=guard, max_red_s=600)
        plan = ReplayPlan("max_pressure", controller=spec, sumo_args=("--time-to-teleport", "-1"))
        runs[name] = run_plan(plan, cfg, 400, watch="C")
    idx_we, idx_ns = _link_index(net, "WC", "CE"), _link_index(net, "NC", "CS")
    late = {k: r["timeline"] for k, r in runs.items()}
    we_green = {k: _green_after(tl, idx_we, 120) for k, tl in late.items()}
    ns_green = {k: _green_after(tl, idx_ns, 120) for k, tl in late.items()}
    # after the exit filled (within 2 minutes), the guard gives the usable phase the green
    assert we_green["guard"] < 0.3 * (400 - 120), we_green
    assert ns_green["guard"] > 0.6 * (400 - 120), ns_green
    assert ns_green["guard"] > ns_green["no_guard"] + 60, ns_green
    ns_done = {k: sum(1 for t in r["trips"] if t["id"].startswith("ns") and float(t["arrival"]) >= 0)
               for k, r in runs.items()}
    assert ns_done["guard"] > ns_done["no_guard"], ns_done


def _link_index(net: Path, a: str, b: str) -> int:
    for el in sumo_tools.top_level(net):
        if el.tag == "connection" and el.get("from") == a and el.get("to") == b and el.get("tl"):
            return int(el.get("linkIndex"))
    raise AssertionError(f"no tls link {a}->{b}")


def _green_after(timeline: list, idx: int, t0: float) -> int:
    t, green = 0, 0
    for s, n in timeline:
        for _ in range(n):
            t += 1
            if t > t0 and s[idx] in "Gg":
                green += 1
    return green


# --------------------------------------------------------------------------- shortest path

def _connected(net_file: Path):
    import sumolib

    net = sumolib.net.readNet(str(net_file))
    return lambda a, b: net.getEdge(b) in net.getEdge(a).getOutgoing()


@pytest.mark.sumo
def test_shortest_path_routes_every_trip(sumo_home, small_grid, tmp_path):
    plan = make_plan("shortest_path", small_grid, tmp_path)
    trips = {el.get("id"): el.attrib for el in sumo_tools.top_level(small_grid.route_files[0]) if el.tag == "trip"}
    routed = {v.id: v for v in sumo_tools.read_routed(plan.route_files[0])}
    assert set(routed) == set(trips) and len(trips) == 1200
    connected = _connected(small_grid.net_file)
    for vid, v in routed.items():
        assert v.edges[0] == trips[vid]["from"] and v.edges[-1] == trips[vid]["to"]
        assert float(v.depart) == float(trips[vid]["depart"])
        assert all(connected(a, b) for a, b in zip(v.edges, v.edges[1:])), vid
    res = run_plan(plan, small_grid.sumocfg, 660)
    assert res["n"] == 1200 and res["never_inserted"] == 0
    # SUMO itself routes trips at free flow on insertion: the same route lengths
    orig = run_plan(make_plan("original", small_grid, tmp_path), small_grid.sumocfg, 660)
    fin = lambda r: [float(t["routeLength"]) for t in r["trips"] if float(t["arrival"]) >= 0]
    assert sum(fin(res)) / len(fin(res)) == pytest.approx(sum(fin(orig)) / len(fin(orig)), rel=0.03)


@pytest.mark.sumo
def test_shortest_path_keeps_activity_stops(sumo_home, tmp_path):
    """SynthTown's vehicles come with routes and a parking stop at work: rerouted, they
    still stop there (in order) and arrive home; a detour in the given route is cut."""
    src = (SYNTHTOWN / "synthtown.rou.xml").read_text()
    detour = "1 6 15 20 21 22 23 1 6 15 20 21 22 23 1"
    k = 0

    def sub(m):  # every fifth vehicle takes an extra round before going to work
        nonlocal k
        k += 1
        return f'<route edges="{detour}"/>' if k % 5 == 0 else m.group(0)

    rou = tmp_path / "synthtown.rou.xml"
    rou.write_text(re.sub(r'<route edges="[^"]*"/>', sub, src))
    cfg = write_cfg(tmp_path / "st.sumocfg", SYNTHTOWN / "synthtown.net.xml", [rou], 108000)
    sc = scenario("synthtown", cfg, SYNTHTOWN / "synthtown.net.xml", [rou], 108000)
    plan = prepare_shortest_path(sc, tmp_path / "work")
    given = {el.get("id"): el for el in sumo_tools.top_level(rou) if el.tag == "vehicle"}
    routed = {v.id: v for v in sumo_tools.read_routed(plan.route_files[0])}
    assert set(routed) == set(given) and len(given) == 50
    connected = _connected(SYNTHTOWN / "synthtown.net.xml")
    for vid, v in routed.items():
        g = given[vid]
        gedges = g.find("route").get("edges").split()
        assert (v.edges[0], v.edges[-1]) == (gedges[0], gedges[-1])
        assert v.stop_edges == ("20",)
        assert "20" in v.edges and all(connected(a, b) for a, b in zip(v.edges, v.edges[1:]))
        assert len(v.edges) <= len(gedges)
        if len(gedges) == 15:
            assert len(v.edges) == 8  # the detour is gone
    res = run_plan(plan, cfg, 108000)
    assert res["arrived"] == 50
    # every vehicle parked at work until its plan's end time
    until = {vid: float(g.find("stop").get("until")) for vid, g in given.items()}
    for t in res["trips"]:
        assert float(t["stopTime"]) > 0.5 * (until[t["id"]] - float(t["depart"]))


# --------------------------------------------------------------------------- DUE

def _two_routes(tmp_path: Path) -> tuple[Scenario, Path]:
    """One origin, one destination, a short road (1.0 km) and a long one (1.1 km): at
    free flow everybody takes the short one, which narrows from two lanes to one
    200 m before its end, where merging vehicles cannot pass 2,400 veh/h: the queue forms on the short road's first
    edge, where edge travel times (and so duaIterate) see it."""
    net = netconvert_plain(tmp_path / "two.net.xml", """
        <node id="O" x="-200" y="0"/><node id="A" x="0" y="0"/><node id="B" x="1000" y="0"/><node id="D" x="1200" y="0"/>
        <node id="M" x="500" y="400"/>
        <node id="H" x="800" y="0"/>
        """, """
        <edge id="in" from="O" to="A" numLanes="2" speed="13.89"/>
        <edge id="short" from="A" to="H" numLanes="2" speed="13.89"/>
        <edge id="narrow" from="H" to="B" numLanes="1" speed="13.89"/>
        <edge id="up" from="A" to="M" numLanes="1" speed="13.89" length="550"/>
        <edge id="down" from="M" to="B" numLanes="1" speed="13.89" length="550"/>
        <edge id="out" from="B" to="D" numLanes="2" speed="13.89"/>
        """, "--no-turnarounds", "true")
    trips = tmp_path / "two.trips.xml"
    trips.write_text("<routes>\n" + "\n".join(
        f'    <trip id="t{i}" depart="{i * 1.5:.1f}" from="in" to="out" departLane="free" departSpeed="max"/>'
        for i in range(400)) + "\n</routes>\n")
    cfg = write_cfg(tmp_path / "two.sumocfg", net, [trips], 1200)
    return scenario("two", cfg, net, [trips], 1200), cfg


@pytest.mark.sumo
@pytest.mark.slow
def test_due_spreads_over_routes_and_beats_shortest_path(sumo_home, tmp_path):
    sc, cfg = _two_routes(tmp_path)
    sp = prepare_shortest_path(sc, tmp_path / "work")
    due = prepare_due(sc, tmp_path / "work", iterations=5)
    sp_routes = sumo_tools.read_routed(sp.route_files[0])
    due_routes = sumo_tools.read_routed(due.route_files[0])
    assert all(v.edges == ("in", "short", "narrow", "out") for v in sp_routes)
    assert [v.id for v in due_routes] == [v.id for v in sp_routes]
    assert [float(v.depart) for v in due_routes] == [float(v.depart) for v in sp_routes]  # departures kept
    long_share = sum(v.edges == ("in", "up", "down", "out") for v in due_routes) / len(due_routes)
    assert 0.15 < long_share < 0.85, long_share
    r_sp = run_plan(sp, cfg, 1200)
    r_due = run_plan(due, cfg, 1200)
    assert r_sp["arrived"] == r_due["arrived"] == 400
    travel = lambda r: sum(float(t["duration"]) + float(t["departDelay"]) for t in r["trips"]) / len(r["trips"])
    # measured: 223 s at free flow, 131 s after 5 iterations (48% on the long road)
    assert travel(r_due) < 0.9 * travel(r_sp), (travel(r_due), travel(r_sp))
    its = json.loads((tmp_path / "work" / "due" / "iterations.json").read_text())["iterations"]
    assert len(its) == 5 and its[-1]["mean_travel_time_s"] < its[0]["mean_travel_time_s"]


# --------------------------------------------------------------------------- cache and errors

@pytest.mark.sumo
def test_preparation_is_reused_until_an_input_changes(sumo_home, tmp_path):
    sc, _ = _two_routes(tmp_path)
    plan = prepare_shortest_path(sc, tmp_path / "work")
    out = plan.route_files[0]
    stamp = out.stat().st_mtime_ns
    assert prepare_shortest_path(sc, tmp_path / "work") == plan
    assert out.stat().st_mtime_ns == stamp  # reused, not rerouted
    trips = sc.route_files[0]
    trips.write_text(trips.read_text().replace('id="t0" depart="0.0"', 'id="t0" depart="5.0"'))
    prepare_shortest_path(sc, tmp_path / "work")
    assert out.stat().st_mtime_ns != stamp
    assert next(v for v in sumo_tools.read_routed(out) if v.id == "t0").depart.startswith("5")


@pytest.mark.sumo
def test_tool_failure_is_one_line_naming_tool_and_file(sumo_home, tmp_path):
    sc, _ = _two_routes(tmp_path)
    bad = tmp_path / "bad.trips.xml"
    bad.write_text('<routes><trip id="x" depart="0" from="in" to="nowhere"/></routes>\n')
    sc = Scenario("bad", sc.sumocfg, sc.net_file, (bad,), (), 0, 100)
    with pytest.raises(SimulationError) as e:
        make_plan("shortest_path", sc, tmp_path / "work")
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith("duarouter ") and "nowhere" in msg and "(log: " in msg
    assert not (tmp_path / "work" / "free_flow" / "free_flow.rou.xml").exists()
    with pytest.raises(SimulationError, match=r"^duaIterate\.py .*failed"):
        prepare_due(sc, tmp_path / "work", iterations=1)


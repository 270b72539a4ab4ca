"""``dedp_mpc``: the rolling-horizon controller's model (``rollout``) on hand-checked
cases, and the controller in SUMO against max-pressure and the fixed program."""
from __future__ import annotations

import pickle

import pytest

from dedp_sumo.replay.mpc import Approach, MpcSpec, rollout
from dedp_sumo.replay.plan import ReplayPlan
from test_baselines import _cross, _runs, make_plan, run_plan, scenario

SPEC = MpcSpec(horizon_s=30.0, headway_s=2.0, lost_time_s=1.0, terminal_s=0.0)
#: two green phases: phase 0 serves movement 0, phase 1 movement 1
GREEN = [[True, False], [False, True]]
CLEAR = [3.0, 3.0]


def _app(*lanes):
    """Lanes as lists of (arrival time, movement)."""
    return Approach([[e for e, _ in l] for l in lanes], [[m for _, m in l] for l in lanes], [2.0] * len(lanes))


def _delay(app, first, current=0, hold=5.0, blocked=(False, False), spec=SPEC):
    return rollout(app, GREEN, CLEAR, first, current, hold, list(blocked), spec)


def test_a_green_queue_discharges_one_vehicle_per_headway():
    # three queued vehicles leave at 0, 2 and 4 s
    assert _delay(_app([(0.0, 0)] * 3), first=0) == pytest.approx(0 + 2 + 4)
    # arriving vehicles cross on arrival when the lane is free
    assert _delay(_app([(3.0, 0), (10.0, 0)]), first=0) == pytest.approx(0.0)


def test_a_switch_costs_the_clearance_and_the_lost_time():
    # a queue of two on phase 1's movement: they leave at 3 + 1 and 3 + 1 + 2 s
    assert _delay(_app([(0.0, 1)] * 2), first=1) == pytest.approx(4 + 6)
    # keeping phase 0 (nothing to serve) for 5 s, the base policy then switches:
    # they leave at 5 + 3 + 1 and 5 + 3 + 1 + 2 s
    assert _delay(_app([(0.0, 1)] * 2), first=0) == pytest.approx(9 + 11)


def test_the_head_of_a_lane_blocks_those_behind_it():
    # a lane whose first vehicle turns on phase 1 holds the straight vehicle behind it
    shared = _app([(0.0, 1), (0.0, 0)])
    separate = _app([(0.0, 1)], [(0.0, 0)])
    assert _delay(separate, first=0) < _delay(shared, first=0)
    # the shared lane keeping phase 0: the base policy switches at 5 s (9 s to cross),
    # and the straight vehicle waits for the turner, then for phase 0 again
    assert _delay(shared, first=0, hold=5.0) > 9.0 + 9.0


def test_a_jammed_exit_discharges_nothing_and_vehicles_left_pay_the_terminal_cost():
    app = _app([(0.0, 0)] * 2)
    spec = MpcSpec(horizon_s=30.0, headway_s=2.0, lost_time_s=1.0, terminal_s=20.0)
    assert _delay(app, first=0, blocked=(True, False), spec=spec) == pytest.approx(2 * (30 + 20))
    assert _delay(app, first=0, spec=spec) == pytest.approx(2.0)


def test_the_controller_prefers_the_phase_whose_queue_pays_for_the_switch():
    # 8 waiting on phase 1, 1 arriving in 20 s on phase 0: switching wins
    app = _app([(20.0, 0)], [(0.0, 1)] * 8)
    assert _delay(app, first=1, current=0, hold=5.0) < _delay(app, first=0, current=0, hold=1.0)
    # 1 waiting on phase 1, a platoon of 8 reaching phase 0's line now: keeping wins
    app = _app([(float(i), 0) for i in range(0, 16, 2)], [(0.0, 1)])
    assert _delay(app, first=0, current=0, hold=1.0) < _delay(app, first=1, current=0, hold=5.0)


def test_the_spec_is_picklable_and_refuses_nonsense():
    assert pickle.loads(pickle.dumps(SPEC)) == SPEC
    with pytest.raises(Exception, match="horizon_s"):
        MpcSpec(horizon_s=0)


@pytest.mark.sumo
def test_mpc_beats_max_pressure_and_the_program_on_a_crossing(sumo_home, tmp_path):
    """1,400 veh/h west-east against 150 veh/h north-south on one lane each, as for
    max_pressure (tests/test_baselines.py).  Measured: 188.3 s of delay under the fixed
    program, 17.4 s under max pressure, 14.3 s under dedp_mpc."""
    net, cfg = _cross(tmp_path, 1400, 150, 600)
    sc = scenario("cross", cfg, net, [], 600)
    spec = MpcSpec()
    fixed = run_plan(make_plan("original", sc, tmp_path), cfg, 900, watch="C")
    mp = run_plan(make_plan("max_pressure", sc, tmp_path), cfg, 900, watch="C")
    mpc = run_plan(ReplayPlan("dedp_mpc", controller=spec), cfg, 900, watch="C")
    assert mpc["n"] == mp["n"] > 200 and mpc["arrived"] == mpc["n"]
    assert mpc["delay_s"] < mp["delay_s"] < fixed["delay_s"], (mpc["delay_s"], mp["delay_s"], fixed["delay_s"])
    tl = mpc["timeline"][1:-1]
    assert set(_runs(tl, lambda s: "y" in s)) == {3}  # the scenario's yellow on every switch
    assert min(_runs(tl, lambda s: "y" not in s)) >= spec.decisions.min_green_s


_PEDESTRIANS = r"""
import json, pickle, sys
import xml.etree.ElementTree as ET  # the test's own net
import libsumo as traci
spec, cfg, net, end = pickle.loads(bytes.fromhex(sys.argv[1])), sys.argv[2], sys.argv[3], float(sys.argv[4])
arms = {e.get("id"): set(e.get("crossingEdges").split()) for e in ET.parse(net).getroot().iter("edge")
        if e.get("function") == "crossing"}
traci.start(["sumo", "-c", cfg, "--no-step-log", "true", "--no-warnings", "true", "--seed", "1"])
ctl = spec.make(None)
ctl.start(traci)
edge = traci.lane.getEdgeID
links = [c[0] for c in traci.trafficlight.getControlledLinks("C")]
walks = {i: edge(b) for i, (a, b, _) in enumerate(links) if a.startswith(":")}
drives = {i: {edge(a), edge(b)} for i, (a, b, _) in enumerate(links) if not a.startswith(":")}
conflicts, walked, nxt = 0, 0, traci.simulation.getTime()
while traci.simulation.getTime() < end:
    traci.simulationStep()
    t = traci.simulation.getTime()
    if t + 1e-9 >= nxt:
        ctl.step(traci, t)
        nxt += ctl.interval_s
    walked += traci.simulation.getArrivedPersonNumber()
    state = traci.trafficlight.getRedYellowGreenState("C")
    for c in walks.values():
        if traci.edge.getLastStepPersonIDs(c):  # someone on it: no vehicle crossing its arm may have priority
            conflicts += any(state[i] == "G" and d & arms[c] for i, d in drives.items())
print("PED-JSON " + json.dumps({"conflicts": conflicts, "walked": walked}))
traci.close()
"""


@pytest.mark.sumo
def test_no_vehicle_gets_green_across_people_still_crossing(sumo_home, tmp_path):
    """A crossing with sidewalks and pedestrian crossings, people walking across both
    roads every 6 s: max_pressure gives vehicles a protected green across crossings people
    are still on (measured: 11 s of such conflicts in 700 s), dedp_mpc clears the
    crossings first (0 s; 140 people crossed).  The rule is dedp_mpc's own."""
    import json
    import subprocess
    import sys

    from conftest import REPO, netconvert_plain, sumo_env
    from dedp_sumo.replay.max_pressure import MaxPressureSpec

    arms = [("W", -200, 0), ("E", 200, 0), ("N", 0, 200), ("S", 0, -200)]
    net = netconvert_plain(tmp_path / "walk.net.xml", '<node id="C" x="0" y="0" type="traffic_light"/>' + "".join(
        f'<node id="{n}" x="{x}" y="{y}"/>' for n, x, y in arms), "".join(
        f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="13.89" sidewalkWidth="2"/>'
        for n, _, _ in arms for a, b in ((n, "C"), ("C", n))), "--crossings.guess", "true", "--no-turnarounds", "true")
    (tmp_path / "walk.rou.xml").write_text("""<routes>
    <flow id="we" begin="0" end="600" vehsPerHour="900" from="WC" to="CE" departSpeed="max"/>
    <flow id="ns" begin="0" end="600" vehsPerHour="300" from="NC" to="CS" departSpeed="max"/>
    <personFlow id="p_we" begin="0" end="600" period="6"><walk from="WC" to="CE"/></personFlow>
    <personFlow id="p_ns" begin="3" end="600" period="6"><walk from="NC" to="CS"/></personFlow>
</routes>
""")
    cfg = tmp_path / "walk.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="{net}"/><route-files value="{tmp_path / "walk.rou.xml"}"/>'
                   '</input><time><begin value="0"/><end value="700"/></time></configuration>')
    seen = {}
    for name, spec in (("max_pressure", MaxPressureSpec()), ("dedp_mpc", MpcSpec())):
        res = subprocess.run([sys.executable, "-c", _PEDESTRIANS, pickle.dumps(spec).hex(), str(cfg), str(net), "700"],
                             env={**sumo_env(), "PYTHONPATH": str(REPO)}, capture_output=True, text=True, timeout=300)
        line = next((l for l in res.stdout.splitlines() if l.startswith("PED-JSON ")), None)
        assert line is not None, res.stderr[-2000:]
        seen[name] = json.loads(line[len("PED-JSON "):])
    assert seen["max_pressure"]["conflicts"] > 0, seen  # the rule has something to prevent
    assert seen["dedp_mpc"]["conflicts"] == 0 and seen["dedp_mpc"]["walked"] > 100, seen

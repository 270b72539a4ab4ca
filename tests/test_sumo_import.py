"""The SUMO importer: generated and real-world scenarios, demand forms, signals
cross-checked against libsumo, and bad or hostile input through the CLI."""
from __future__ import annotations

import gzip
import http.server
import json
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from conftest import REPO, RAIL_TLS_TYPES, find_sumo_home, libsumo_tls, netconvert_plain, netgenerate, run_cli, sumo_binary, sumo_env
from dedp_sumo.errors import DemandError, InputError
from dedp_sumo.importers.sumo import import_sumo, parse_time
from dedp_sumo.model.io import load_model

pytestmark = pytest.mark.sumo

GRID = REPO / "networks" / "grid"
_HOME = find_sumo_home()
GAME = _HOME / "tools" / "game" if _HOME else Path("/nonexistent")


# --------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def nets(tmp_path_factory, sumo_home) -> dict[str, Path]:
    """Small generated networks shared by the tests of this module."""
    d = tmp_path_factory.mktemp("nets")
    grid = netgenerate(d / "g3.net.xml", "--grid", "--grid.number", "3", "--grid.length", "150",
                       "--default.lanenumber", "2", "--tls.guess", "true", "--seed", "1")
    spider = netgenerate(d / "spider.net.xml", "--spider", "--spider.arm-number", "5", "--spider.circle-number", "3",
                         "--spider.space-radius", "100", "--default.lanenumber", "2", "--tls.guess", "true", "--seed", "1")
    split = netconvert_plain(
        d / "split.net.xml",
        '<node id="a" x="0" y="0"/><node id="b" x="200" y="0"/><node id="c" x="0" y="800"/><node id="d" x="200" y="800"/>',
        '<edge id="ab" from="a" to="b" numLanes="1" speed="13.9"/><edge id="cd" from="c" to="d" numLanes="1" speed="13.9"/>',
    )
    trips = d / "g3.trips.xml"
    trips.write_text('<routes>\n  <trip id="t0" depart="0" from="A0B0" to="B1C1"/>\n  <trip id="t1" depart="5" from="C2B2" to="A1A0"/>\n</routes>\n')
    return {"grid": grid, "spider": spider, "split": split, "grid_trips": trips, "dir": d}


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


# --------------------------------------------------------------------------- the grid scenario

def test_grid_scenario_imports_through_cli(capsys, tmp_path):
    out = tmp_path / "grid.json"
    rc, stdout, err = run_cli(["import-network", GRID / "grid.sumocfg", "-o", out, "--json"], capsys)
    assert rc == 0, err
    s = json.loads(stdout)
    n_trips = (GRID / "grid.rou.xml").read_text().count("<trip ")
    assert s["signals"] == 16 and s["signal_phases"] == 64
    assert s["phases_per_signal"] == {f"{c}{r}": 4 for c in "ABCD" for r in range(4)}
    assert s["agents"] == n_trips == 7200
    assert s["road_links"] == 80 and s["begin_s"] == 0 and s["horizon_s"] == 3600
    assert s["step_s"] == 20.0  # the default is --step auto (test_step_auto_is_the_longest_step_that_resolves_the_trips)
    m = load_model(out)
    assert m.sumo_config and (out.parent / m.sumo_config).resolve() == (GRID / "grid.sumocfg").resolve()
    # trips are routed: each route starts at the trip's from edge and ends at its to edge
    want = dict(re.findall(r'<trip id="(\d+)" depart="[^"]*" from="([^"]*)"', (GRID / "grid.rou.xml").read_text()))
    for ag in m.agents[:200]:
        route = [m.locations[i].source_id for i in ag.legs[0].route]
        assert route[0] == want[ag.id]


def test_grid_signals_match_libsumo(sumo_home):
    model = import_sumo(GRID / "grid.sumocfg", [])
    tls = libsumo_tls(["-c", GRID / "grid.sumocfg"])
    assert {s.id for s in model.signals} == set(tls)
    for s in model.signals:
        assert (s.program_id, len(s.phases)) == (tls[s.id]["program"], tls[s.id]["phases"])
        assert [p.state for p in s.phases] == tls[s.id]["states"]


def test_make_grid_is_deterministic(tmp_path, sumo_home):
    subprocess.run([sys.executable, str(REPO / "tools" / "make_grid.py"), "--out", str(tmp_path)], check=True, env=sumo_env())
    for name in ("grid.net.xml", "grid.rou.xml", "grid.sumocfg"):
        assert (tmp_path / name).read_bytes() == (GRID / name).read_bytes(), name


# --------------------------------------------------------------------------- demand forms

SPIDER_ROUTES = """<routes>
    <vType id="car"/>
    <vType id="bike" vClass="bicycle"/>
    <route id="r1" edges="B1C1 C1D1"/>
    <vehicle id="v1" type="car" route="r1" depart="10"/>
    <vehicle id="v2" depart="0:00:20"><route edges="A1B2 B2C2"/></vehicle>
    <vehicle id="bike1" type="bike" route="r1" depart="21"/>
    <trip id="t1" depart="30" from="B1A1" to="A1B3"/>
    <trip id="t2" depart="31" from="C1B1" to="B3C3" via="B2B3"/>
    <flow id="f1" from="B1C1" to="C1C2" begin="0" end="100" period="10"/>
    <flow id="f2" route="r1" begin="0" end="50" number="5"/>
    <person id="p1" depart="40"><personTrip from="C2B2" to="B4A1"/></person>
    <person id="walker" depart="41"><walk from="C2B2" to="B2A1"/></person>
    <person id="p3" depart="42"><ride from="A1B1" to="B1C1" lines="ANY"/></person>
    <personFlow id="pf" begin="0" end="60" period="20"><personTrip from="B5A1" to="A1B2"/></personFlow>
</routes>
"""


@pytest.fixture(scope="module")
def spider_model(nets):
    routes = _write(nets["dir"] / "spider.rou.xml", SPIDER_ROUTES)
    return import_sumo(nets["spider"], [routes])


def _route(m, agent_id):
    ag = next(a for a in m.agents if a.id == agent_id)
    return [m.locations[i].source_id for i in ag.legs[0].route]


def test_spider_demand_forms(spider_model):
    m = spider_model
    ids = {a.id for a in m.agents}
    assert ids == {"v1", "v2", "t1", "t2", "p1", "p3"} | {f"f1.{i}" for i in range(10)} | {f"f2.{i}" for i in range(5)} \
        | {f"pf.{i}" for i in range(3)}
    assert _route(m, "v1") == ["B1C1", "C1D1"] and _route(m, "v2") == ["A1B2", "B2C2"]
    assert _route(m, "t2")[0] == "C1B1" and "B2B3" in _route(m, "t2") and _route(m, "t2")[-1] == "B3C3"
    assert _route(m, "p1")[0] == "C2B2" and _route(m, "p1")[-1] == "B4A1"
    assert _route(m, "p3")[0] == "A1B1" and _route(m, "p3")[-1] == "B1C1"
    deps = {a.id: a.legs[0].dep_s for a in m.agents}
    assert deps["v2"] == 20 and [deps[f"f1.{i}"] for i in range(10)] == [10.0 * i for i in range(10)]
    assert [deps[f"f2.{i}"] for i in range(5)] == [0.0, 10.0, 20.0, 30.0, 40.0]
    # SUMO trips: origin activity on the departure edge, destination on the arrival edge
    ag = next(a for a in m.agents if a.id == "t1")
    assert m.locations[ag.activities[0].facility].source_id == "B1A1" and ag.activities[0].end_s == 30
    assert m.locations[ag.activities[-1].facility].source_id == "A1B3"
    assert len(m.signals) == 16 and m.time.begin_s == 0 and m.time.end_s >= max(deps.values()) + 3600


def test_trips_take_the_free_flow_fastest_path(nets, spider_model):
    import sumolib

    net = sumolib.net.readNet(str(nets["spider"]))
    cost = {l.source_id: l.free_flow_time_s for l in spider_model.locations if l.is_link}
    for aid in ("t1", "p1", "pf.0"):
        r = _route(spider_model, aid)
        path, c = net.getFastestPath(net.getEdge(r[0]), net.getEdge(r[-1]), vClass="passenger")
        assert sum(cost[e] for e in r) == pytest.approx(c, rel=1e-9)
        assert len(r) == len(path)


@pytest.mark.parametrize("spec,count", [
    ('begin="0" end="100" period="10"', 10),
    ('begin="5" end="95" number="7"', 7),
    ('begin="0" end="100" vehsPerHour="90"', 3),
    ('begin="0" number="4" period="3"', 4),
    ('begin="0" end="1000" probability="0.05"', 50),  # expected count, evenly spaced
    ('begin="0" end="1000" period="exp(0.1)"', 100),
])
def test_flow_expansion_counts(nets, tmp_path, spec, count):
    r = _write(tmp_path / "f.rou.xml", f'<routes><flow id="f" from="A0B0" to="B0C0" {spec}/></routes>')
    m = import_sumo(nets["grid"], [r])
    assert len(m.agents) == count


def test_deterministic_flows_match_sumo(nets, tmp_path):
    specs = ['begin="0" end="100" period="10"', 'begin="5" end="95" number="7"', 'begin="0" end="100" vehsPerHour="90"',
             'begin="0" number="4" period="3"']
    files = [_write(tmp_path / f"f{i}.rou.xml", f'<routes><flow id="f{i}" from="A0B0" to="B0C0" {s}/></routes>')
             for i, s in enumerate(specs)]
    stats = tmp_path / "stats.xml"
    subprocess.run([sumo_binary("sumo"), "-n", str(nets["grid"]), "-r", ",".join(map(str, files)), "--end", "2000",
                    "--no-step-log", "--no-warnings", "--statistic-output", str(stats)], check=True, env=sumo_env(),
                   stdout=subprocess.DEVNULL)
    loaded = int(re.search(r'<vehicles loaded="(\d+)"', stats.read_text()).group(1))
    assert len(import_sumo(nets["grid"], files).agents) == loaded == 10 + 7 + 3 + 4


def test_window_begin_end_and_default_end(nets, tmp_path):
    r = _write(tmp_path / "f.rou.xml", '<routes><flow id="f" from="A0B0" to="B0C0" begin="0" end="3600" period="60"/></routes>')
    m = import_sumo(nets["grid"], [r], begin_s=600, end_s=1200, step_s=30)
    assert sorted(a.legs[0].dep_s for a in m.agents) == [600.0 + 60 * i for i in range(10)]
    assert (m.time.begin_s, m.time.step_s, m.time.steps) == (600, 30, 20)
    m = import_sumo(nets["grid"], [r])
    assert m.time.end_s == 3540 + 3600  # last departure + 1 h


def test_sumocfg_lists_times_and_relative_paths(nets, tmp_path):
    sub = tmp_path / "inputs"
    sub.mkdir()
    shutil.copy(nets["grid"], sub / "g.net.xml")
    _write(sub / "a.rou.xml", '<routes><trip id="a" depart="70" from="A0B0" to="B0C0"/></routes>')
    _write(sub / "b.rou.xml", '<routes><trip id="b" depart="80" from="A0B0" to="B0C0"/><trip id="late" depart="900" from="A0B0" to="B0C0"/></routes>')
    _write(sub / "x.add.xml", "<additional/>")
    _write(sub / "y.add.xml", '<additional><vType id="t"/></additional>')
    cfg = _write(tmp_path / "s.sumocfg", """<configuration><input>
        <net-file value="inputs/g.net.xml"/><route-files value="inputs/a.rou.xml, inputs/b.rou.xml"/>
        <additional-files value="inputs/x.add.xml inputs/y.add.xml"/></input>
        <time><begin value="0:01:00"/><end value="00:10:00"/></time></configuration>""")
    m = import_sumo(cfg, [])
    assert {a.id for a in m.agents} == {"a", "b"} and (m.time.begin_s, m.time.end_s) == (60, 600)
    assert parse_time("1:02:03:04", "x") == 86400 + 7200 + 184


def test_sample_factor_scales_capacity_and_storage(nets):
    m1 = import_sumo(nets["grid"], [nets["grid_trips"]])
    m2 = import_sumo(nets["grid"], [nets["grid_trips"]], sample_factor=0.25)
    l1, l2 = m1.locations[0], m2.locations[0]
    assert l1.flow_capacity_vps == pytest.approx(2 * 0.5) and l2.flow_capacity_vps == pytest.approx(0.25)
    assert l1.storage_veh == pytest.approx(l1.length_m * 2 / 7.5) and l2.storage_veh == pytest.approx(l1.storage_veh / 4)


def test_capacity_param_is_used(nets, tmp_path):
    text = nets["grid"].read_text()
    text = re.sub(r'(<edge id="A0B0" [^>]*>)', r'\1\n        <param key="capacity" value="900"/>', text, count=1)
    net = _write(tmp_path / "cap.net.xml", text)
    m = import_sumo(net, [nets["grid_trips"]])
    loc = next(l for l in m.locations if l.source_id == "A0B0")
    assert loc.flow_capacity_vps == pytest.approx(0.25)


# --------------------------------------------------------------------------- signals

def test_additional_file_program_replaces_the_net_program(nets, tmp_path):
    """A tls program from an additional file, with other phases than the net's, is the one used."""
    net_text = nets["grid"].read_text()
    block = re.search(r'<tlLogic id="B1".*?</tlLogic>', net_text, re.S).group(0)
    states = re.findall(r'state="([^"]*)"', block)
    n = len(states[0])
    green_all = "G" * n
    custom = [("G" * (n // 2) + "r" * (n - n // 2), 20), ("y" * (n // 2) + "r" * (n - n // 2), 3),
              ("r" * (n // 2) + "G" * (n - n // 2), 25), ("r" * (n // 2) + "y" * (n - n // 2), 3), (green_all, 10), ("r" * n, 2)]
    phases = "\n".join(f'        <phase duration="{d}" state="{s}"/>' for s, d in custom)
    add = _write(tmp_path / "b1.add.xml",
                 f'<additional>\n    <tlLogic id="B1" type="static" programID="custom" offset="5">\n{phases}\n    </tlLogic>\n</additional>\n')
    shutil.copy(nets["grid"], tmp_path / "g.net.xml")
    shutil.copy(nets["grid_trips"], tmp_path / "t.xml")
    cfg = _write(tmp_path / "s.sumocfg", '<configuration><input><net-file value="g.net.xml"/><route-files value="t.xml"/>'
                 '<additional-files value="b1.add.xml"/></input><time><begin value="0"/><end value="600"/></time></configuration>')
    m = import_sumo(cfg, [])
    b1 = next(s for s in m.signals if s.id == "B1")
    assert (b1.program_id, len(b1.phases), b1.offset_s) == ("custom", 6, 5.0) and len(states) != 6
    assert [p.state for p in b1.phases] == [s for s, _ in custom]
    tls = libsumo_tls(["-c", cfg])
    assert {s.id: (s.program_id, len(s.phases)) for s in m.signals} == {k: (v["program"], v["phases"]) for k, v in tls.items()}
    # movements through B1 are green in the phases whose state has G/g at their link index
    k = m.signals.index(b1)
    ev = [e for e in m.events if e.signal == k]
    assert ev and all(4 in e.phases and 5 not in e.phases for e in ev)
    for e in ev:
        fe, te = m.locations[e.src].source_id, m.locations[e.dst].source_id
        idx = [i for i, l in enumerate(b1.links) if (l[0], l[1]) == (fe, te)]
        assert set(e.phases) == {j for j, p in enumerate(b1.phases) if any(p.state[i] in "Gg" for i in idx)}


GAME_CASES = {
    # name: (sumocfg, sumo args for the libsumo cross-check (None: same cfg), routes override)
    "fkk_in": ("fkk_in.sumocfg", None),  # gzip OSM net, program "manual" from fkk_in.tls.add.xml
    "square": ("square.sumocfg", None),  # 12 tls, 4 programs from square.tll.xml, routes in additional-files
    "grid6": ("grid6.sumocfg", None),  # programs from grid6.tll.xml
    "fokr_bs_demo": ("fokr_bs_demo.sumocfg", None),  # root-level <tlLogic> file, HH:MM:SS times, bikes/pedestrians
    "A10KW": ("A10KW.sumocfg", None),  # OSM motorway junction, 7 route files, trucks
    "bs3d": ("bs3d.sumocfg", ["-n", "bs3d/bs.net.xml", "-r", "bs3d/bs3d.rou.xml"]),  # cfg has gui-only options
}


@pytest.mark.parametrize("name", sorted(GAME_CASES))
def test_real_world_scenarios_match_libsumo(name):
    cfg, sumo_args = GAME_CASES[name]
    if not (GAME / cfg).is_file():
        pytest.skip(f"{GAME / cfg} is not in this SUMO installation")
    m = import_sumo(GAME / cfg, [], trip_routing="free-flow")  # the signals are under test; SUMO's routing run takes minutes
    tls = libsumo_tls(sumo_args or ["-c", cfg], cwd=GAME)
    want = {k: v for k, v in tls.items() if v["type"] not in RAIL_TLS_TYPES}
    assert {s.id: (s.program_id, len(s.phases)) for s in m.signals} == {k: (v["program"], v["phases"]) for k, v in want.items()}
    for s in m.signals:
        assert [p.state for p in s.phases] == want[s.id]["states"]
    assert m.agents and m.summary()["phases_per_signal"] == {k: v["phases"] for k, v in want.items()}


def test_osm_city_net_with_rail_signals(tmp_path):
    """The DRT scenario's OSM city net: 15 actuated car signals plus rail signals and crossings."""
    cfg = GAME / "DRT.sumocfg"
    if not cfg.is_file():
        pytest.skip(f"{cfg} is not in this SUMO installation")
    trips = tmp_path / "car.trips.xml"
    subprocess.run([sys.executable, str(_HOME / "tools" / "randomTrips.py"), "-n", str(GAME / "DRT" / "osm.net.xml"),
                    "-o", str(trips), "-e", "60", "-p", "2", "--seed", "7", "--vehicle-class", "passenger"],
                   check=True, env=sumo_env(), cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # --routes replaces the cfg's route-files (DRT rides use bus-only stops); the signals are under test
    m = import_sumo(cfg, [trips], trip_routing="free-flow")
    tls = libsumo_tls(["-c", cfg, "-r", trips, "--tls.all-off", "false"], cwd=GAME)
    want = {k: v for k, v in tls.items() if v["type"] not in RAIL_TLS_TYPES}
    assert len(want) == 15 and len(tls) > 15
    assert {s.id: (s.program_id, len(s.phases), s.kind) for s in m.signals} == \
        {k: (v["program"], v["phases"], "actuated") for k, v in want.items()}
    assert len(m.agents) == trips.read_text().count("<trip ")


# --------------------------------------------------------------------------- bad input

def _case_files(nets, d: Path) -> dict[str, tuple[list, str, list[str]]]:
    """name -> (import-network arguments, error class, strings the message must contain)."""
    net, trips = nets["grid"], nets["grid_trips"]
    text = net.read_text()
    cases = {}
    bad = _write(d / "malformed.net.xml", text[: len(text) // 2])
    cases["malformed"] = ([bad, "--routes", trips], "XMLFormatError", [str(bad)])
    laughs = _write(d / "laughs.net.xml", '<?xml version="1.0"?>\n<!DOCTYPE net [\n<!ENTITY a "aaaaaaaaaa">\n'
                    + "".join(f'<!ENTITY {c} "{("&" + p + ";") * 10}">\n' for p, c in zip("abcdefgh", "bcdefghi"))
                    + ']>\n<net version="1.20">&i;</net>\n')
    cases["billion_laughs"] = ([laughs, "--routes", trips], "XMLFormatError", [str(laughs)])
    xxe = _write(d / "xxe.net.xml", '<?xml version="1.0"?>\n<!DOCTYPE net [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>\n<net>&xxe;</net>\n')
    cases["external_entity"] = ([xxe, "--routes", trips], "XMLFormatError", [str(xxe)])
    xxe_r = _write(d / "xxe.rou.xml", '<?xml version="1.0"?>\n<!DOCTYPE routes [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n<routes>&x;</routes>\n')
    cases["external_entity_routes"] = ([net, "--routes", xxe_r], "XMLFormatError", [str(xxe_r)])
    gz = gzip.compress(text.encode(), mtime=0)
    corrupt = d / "corrupt.net.xml.gz"
    corrupt.write_bytes(gz[:20] + bytes(b ^ 0x5A for b in gz[20:200]) + gz[200:])
    cases["corrupt_gzip"] = ([corrupt, "--routes", trips], "XMLFormatError", [str(corrupt)])
    truncated = d / "truncated.net.xml.gz"
    truncated.write_bytes(gz[: len(gz) // 2])
    cases["truncated_gzip"] = ([truncated, "--routes", trips], "XMLFormatError", [str(truncated)])
    notgz = _write(d / "plain.net.xml.gz", text)
    cases["not_gzip"] = ([notgz, "--routes", trips], "XMLFormatError", [str(notgz), "gzip"])
    cases["missing_net"] = ([d / "nope.net.xml.gz", "--routes", trips], "XMLFormatError", ["nope.net.xml.gz"])
    unknown = _write(d / "unknown.rou.xml", '<routes><vehicle id="car7" depart="0"><route edges="A0B0 B0XX"/></vehicle></routes>')
    cases["unknown_edge"] = ([net, "--routes", unknown], "DemandError", [str(unknown), "car7", "B0XX"])
    unknown_trip = _write(d / "unknown_trip.rou.xml", '<routes><trip id="t9" depart="0" from="A0B0" to="nowhere"/></routes>')
    cases["unknown_trip_edge"] = ([net, "--routes", unknown_trip], "DemandError", [str(unknown_trip), "t9", "nowhere"])
    gap = _write(d / "gap.rou.xml", '<routes><vehicle id="jump" depart="0"><route edges="A0B0 C2B2"/></vehicle></routes>')
    cases["unconnected_route"] = ([net, "--routes", gap], "DemandError", [str(gap), "jump", "A0B0", "C2B2"])
    split_trip = _write(d / "split.rou.xml", '<routes><trip id="island" depart="0" from="ab" to="cd"/></routes>')
    cases["disconnected_trip"] = ([nets["split"], "--routes", split_trip], "DemandError", [str(split_trip), "island", "'ab'", "'cd'"])
    zero = _write(d / "zero.net.xml", re.sub(r'(<lane id="A0B0_\d+"[^>]*? speed=")[^"]*"', r'\g<1>0"', text))
    cases["zero_speed"] = ([zero, "--routes", trips], "NetworkImportError", [str(zero), "A0B0"])
    cfg = _write(d / "missing.sumocfg", f'<configuration><input><net-file value="{net}"/>'
                 '<route-files value="gone.rou.xml"/></input></configuration>')
    cases["sumocfg_missing_file"] = ([cfg], "InputError", [str(cfg), "route-files", "gone.rou.xml"])
    empty = _write(d / "empty.rou.xml", "<routes/>\n")
    cases["empty_routes"] = ([net, "--routes", empty], "DemandError", [str(empty)])
    noprog = _write(d / "noprog.net.xml", re.sub(r'<tlLogic id="B1".*?</tlLogic>', "", text, flags=re.S))
    cases["missing_signal_program"] = ([noprog, "--routes", trips], "SignalProgramError", [str(noprog), "B1"])
    badprog = _write(d / "short.add.xml", '<additional><tlLogic id="B1" programID="x" offset="0"><phase duration="9" state="Gr"/></tlLogic></additional>')
    cfg2 = _write(d / "short.sumocfg", f'<configuration><input><net-file value="{net}"/><route-files value="{trips}"/>'
                  f'<additional-files value="{badprog}"/></input></configuration>')
    cases["program_too_short"] = ([cfg2], "SignalProgramError", [str(badprog), "B1"])
    stray = _write(d / "stray.add.xml", '<additional><tlLogic id="ZZ" programID="p" offset="0"><phase duration="5" state="G"/></tlLogic></additional>')
    cfg3 = _write(d / "stray.sumocfg", f'<configuration><input><net-file value="{net}"/><route-files value="{trips}"/>'
                  f'<additional-files value="{stray}"/></input></configuration>')
    cases["program_for_unknown_tls"] = ([cfg3], "SignalProgramError", [str(stray), "ZZ"])
    notnet = _write(d / "other.xml", "<kml/>")
    cases["not_a_sumo_file"] = ([notnet], "InputError", [str(notnet)])
    return cases


_CASES = ["malformed", "billion_laughs", "external_entity", "external_entity_routes", "corrupt_gzip", "truncated_gzip",
          "not_gzip", "missing_net", "unknown_edge", "unknown_trip_edge", "unconnected_route", "disconnected_trip",
          "zero_speed", "sumocfg_missing_file", "empty_routes", "missing_signal_program", "program_too_short",
          "program_for_unknown_tls", "not_a_sumo_file"]


@pytest.fixture(scope="module")
def bad_cases(nets, tmp_path_factory):
    return _case_files(nets, tmp_path_factory.mktemp("bad"))


@pytest.mark.parametrize("case", _CASES)
def test_bad_input_is_one_error_line(case, bad_cases, tmp_path, capsys):
    args, cls, needles = bad_cases[case]
    out = tmp_path / "m.json"
    rc, stdout, err = run_cli(["import-network", *args, "-o", out], capsys)
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1 and lines[0].startswith(f"{cls}: "), err
    for s in needles:
        assert s in lines[0], (s, lines[0])
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_dtd_url_is_never_fetched(nets, tmp_path, capsys):
    hits: list[str] = []

    class H(http.server.BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802
            hits.append(self.path)
            self.send_response(200)
            self.end_headers()
            self.wfile.write(b'<!ENTITY x "boom">')

        def log_message(self, *a):
            pass

    srv = http.server.HTTPServer(("127.0.0.1", 0), H)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    try:
        url = f"http://127.0.0.1:{srv.server_address[1]}"
        text = nets["grid"].read_text().replace("<net ", f'<!DOCTYPE net SYSTEM "{url}/net.dtd">\n<net ', 1)
        net = _write(tmp_path / "dtd.net.xml", text)
        rou = _write(tmp_path / "dtd.rou.xml", f'<?xml version="1.0"?>\n<!DOCTYPE routes PUBLIC "-//x//y" "{url}/routes.dtd">\n'
                     + nets["grid_trips"].read_text())
        rc, _, err = run_cli(["import-network", net, "--routes", rou, "-o", tmp_path / "m.json"], capsys)
        assert rc == 0, err
    finally:
        srv.shutdown()
    assert hits == []


def test_error_classes_are_input_errors():
    assert issubclass(DemandError, InputError)


def test_import_warns_when_the_step_cannot_resolve_the_links(tmp_path, capsys):
    """The grid's trips cross 5.4 links of 14 s each: at 60 s steps the model needs 5.4
    min for a 1.2 min trip, and import-network says so; at 10 s it does not warn."""
    cfg = GRID / "grid.sumocfg"
    rc, out, err = run_cli(["import-network", cfg, "--step", "60", "-o", tmp_path / "g60.json.gz"], capsys)
    assert rc == 0 and "warning: a trip crosses 5.4 links" in err and "at least 5.4 min in the model against 1.2 min" in err
    assert len(err.strip().splitlines()) == 1 and "import with --step 20 (or --step auto)" in err
    rc, out, err = run_cli(["import-network", cfg, "--step", "10", "-o", tmp_path / "g10.json.gz", "--json"], capsys)
    assert rc == 0 and err == ""
    res = json.loads(out)["resolution"]
    assert res["links_shorter_than_step"] == 0 and res["leg_model_min_s_mean"] < res["leg_free_flow_s_mean"]


def test_step_auto_is_the_longest_step_that_resolves_the_trips(tmp_path, capsys):
    """``--step auto`` imports with the step the warning names (see the test above):
    on the grid 20 s (5.4 links x 20 s = 108 s within twice the 72 s of free flow),
    while at the next longer step, 30 s, the trips would not be."""
    from dedp_sumo.model.core import STEP_LADDER

    from dedp_sumo.model.core import RESOLUTION_RATIO

    cfg = GRID / "grid.sumocfg"
    rc, out, err = run_cli(["import-network", cfg, "--step", "auto", "-o", tmp_path / "auto.json.gz", "--json"], capsys)
    assert rc == 0 and err == ""
    summary = json.loads(out)
    res = summary["resolution"]
    assert summary["step_s"] == 20.0 and summary["steps"] == 180 and res["resolving_step_s"] == 20.0
    # the model minimum (one step per link) against free flow, at 20 s and at the next longer step
    within = lambda step: res["leg_links_mean"] * step <= RESOLUTION_RATIO * res["leg_free_flow_s_mean"]
    assert within(20.0) and not within(STEP_LADDER[STEP_LADDER.index(20.0) - 1])
    with pytest.raises(SystemExit) as bad:
        run_cli(["import-network", cfg, "--step", "soon", "-o", tmp_path / "x.json.gz"], capsys)
    assert bad.value.code == 2 and "'soon' is not seconds or auto" in capsys.readouterr().err
    assert not (tmp_path / "x.json.gz").exists()


def test_optimize_repeats_the_resolution_warning(tmp_path, capsys, monkeypatch):
    # eagerly: the grid at 60 s steps is above the compile threshold, and compiling its
    # 6 support buckets (30-40 s cold) is not what is tested
    monkeypatch.setenv("DEDP_COMPILE", "0")
    model_file = tmp_path / "g60.json.gz"
    assert run_cli(["import-network", GRID / "grid.sumocfg", "--step", "60", "-o", model_file], capsys)[0] == 0
    rc, out, err = run_cli(["optimize", model_file, "--controls", "signals", "--epochs", "0", "--no-progress",
                            "-o", tmp_path / "run"], capsys)
    assert rc == 0 and err.startswith("warning: a trip crosses 5.4 links")

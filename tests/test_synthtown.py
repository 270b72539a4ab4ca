"""SynthTown: bundled files import, the generator reproduces them, SUMO runs them;
and the MATSim -> SUMO conversion of the equil scenario."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from dedp_sumo.errors import SimulationError
from dedp_sumo.importers import safexml
from dedp_sumo.importers.matsim import import_matsim

REPO = Path(__file__).resolve().parents[1]
ST = REPO / "networks" / "synthtown"
EQUIL = REPO.parent / "shared" / "data" / "matsim" / "equil"
GENERATED = ["network.xml", "plans.xml", "config.xml", "synthtown.net.xml", "synthtown.rou.xml", "synthtown.idmap.json", "synthtown.sumocfg"]


def _have(binary: str) -> bool:
    from dedp_sumo.importers.matsim_to_sumo import sumo_binary

    try:
        sumo_binary(binary)
        return True
    except SimulationError:
        return False


needs_sumo = pytest.mark.skipif(not (_have("sumo") and _have("netconvert")), reason="SUMO (sumo, netconvert) not installed")


def run_sumo(cfg: Path, tmp_path: Path, *extra: str) -> dict[str, int]:
    from dedp_sumo.importers.matsim_to_sumo import sumo_binary

    ti = tmp_path / "tripinfo.xml"
    res = subprocess.run([sumo_binary("sumo"), "-c", str(cfg), "--no-step-log", "--duration-log.statistics",
                          "--tripinfo-output", str(ti), *extra], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    out = res.stdout + res.stderr
    stats = {}
    for key in ("Inserted", "Running", "Waiting"):
        line = next(l for l in out.splitlines() if l.strip().startswith(key + ":"))
        stats[key] = int(line.split(":")[1].split()[0])
    stats["arrived"] = sum(1 for ev, el in safexml.iter_elements(ti) if ev == "end" and el.tag == "tripinfo")
    stats["stops"] = sum(1 for ev, el in safexml.iter_elements(ti) if ev == "end" and el.tag == "tripinfo" and el.get("stopTime") not in (None, "0.00"))
    return stats


def test_bundled_synthtown_imports():
    m = import_matsim(ST / "network.xml", ST / "plans.xml", sample_factor=0.2)
    s = m.summary()
    assert (s["road_links"], s["facilities"], s["agents"]) == (23, 2, 50)
    assert {m.locations[f].id for f in m.facilities} == {"fac:h@1", "fac:w@20"}
    assert (m.time.steps, m.time.step_s) == (1440, 60.0)
    h, w = m.scoring.params("h"), m.scoring.params("w")
    assert h.typical_duration_s == 16 * 3600 and w.typical_duration_s == 8 * 3600
    assert (w.opening_s, w.latest_start_s, w.earliest_end_s, w.closing_s) == (7 * 3600, 8 * 3600, 16 * 3600, 18 * 3600)
    l15 = m.locations[m.location_index()["link:15"]]
    assert l15.flow_capacity_vps == pytest.approx(1000 / 3600 * 0.2)
    deps = sorted(a.activities[0].end_s for a in m.agents)
    assert 6 * 3600 <= deps[0] and deps[-1] <= 9 * 3600 and deps[-1] - deps[0] > 2 * 3600
    routes = {tuple(m.locations[i].source_id for i in a.legs[0].route) for a in m.agents}
    assert routes == {("6", "15", "20")}


@pytest.mark.skipif(not (EQUIL / "network.xml").is_file(), reason=f"reference data not found at {EQUIL}")
def test_synthtown_network_has_the_equil_facts():
    def links(p):
        return {el.get("id"): tuple(float(el.get(k)) for k in ("length", "capacity", "freespeed", "permlanes")) + (el.get("from"), el.get("to"))
                for ev, el in safexml.iter_elements(p) if ev == "end" and el.tag == "link"}

    def nodes(p):
        return {el.get("id"): (float(el.get("x")), float(el.get("y"))) for ev, el in safexml.iter_elements(p) if ev == "end" and el.tag == "node"}

    assert links(ST / "network.xml") == links(EQUIL / "network.xml")
    assert nodes(ST / "network.xml") == nodes(EQUIL / "network.xml")


@needs_sumo
def test_generator_reproduces_bundled_files(tmp_path):
    out = tmp_path / "synthtown"
    res = subprocess.run([sys.executable, str(REPO / "tools" / "make_synthtown.py"), "--out", str(out)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(GENERATED)
    for name in GENERATED:
        assert (out / name).read_bytes() == (ST / name).read_bytes(), f"{name} differs: rerun tools/make_synthtown.py"


@needs_sumo
@pytest.mark.sumo
def test_synthtown_runs_in_sumo(tmp_path):
    s = run_sumo(ST / "synthtown.sumocfg", tmp_path)
    assert s == {"Inserted": 50, "Running": 0, "Waiting": 0, "arrived": 50, "stops": 50}
    scaled = run_sumo(ST / "synthtown.sumocfg", tmp_path, "--scale", "5")
    assert (scaled["Inserted"], scaled["arrived"]) == (250, 250)


@needs_sumo
@pytest.mark.sumo
@pytest.mark.skipif(not (EQUIL / "plans100.xml").is_file(), reason=f"reference data not found at {EQUIL}")
def test_equil_to_sumo(tmp_path):
    from dedp_sumo.importers.matsim_to_sumo import matsim_to_sumo

    cfg = matsim_to_sumo(EQUIL / "network.xml", EQUIL / "plans100.xml", tmp_path, "equil")
    assert cfg == tmp_path / "equil.sumocfg"
    idmap = json.loads((tmp_path / "equil.idmap.json").read_text())
    assert idmap == {str(i): str(i) for i in range(1, 24)}
    edges = {el.get("id"): el for ev, el in safexml.iter_elements(tmp_path / "equil.net.xml")
             if ev == "end" and el.tag == "edge" and el.get("function") != "internal"}
    assert float(edges["1"].get("length")) == 10000.0  # --matsim.keep-length (else 4,995 m)
    assert float(edges["22"].get("length")) == 35000.0
    # lanes carry the MATSim capacity at 1,800 veh/h each: 36,000 -> 20, 3,600 -> 2, 1,000 -> 1
    n_lanes = {e: sum(1 for c in el if c.tag == "lane") for e, el in edges.items()}
    assert (n_lanes["1"], n_lanes["20"], n_lanes["22"], n_lanes["6"], n_lanes["15"]) == (20, 20, 20, 2, 1)
    veh = [el for ev, el in safexml.iter_elements(tmp_path / "equil.rou.xml") if ev == "end" and el.tag == "vehicle"]
    assert len(veh) == 100
    departs = [float(v.get("depart")) for v in veh]
    assert departs == sorted(departs)
    v1 = next(v for v in veh if v.get("id") == "1")
    assert v1.find("route").get("edges") == "1 6 15 20 21 22 23 1"
    (stop,) = v1.findall("stop")
    assert (stop.get("lane"), stop.get("actType"), stop.get("parking"), float(stop.get("duration"))) == ("20_0", "w", "true", 13200.0)
    assert float(v1.get("depart")) == 6 * 3600
    # the work stops are spread round robin over edge 20's lanes, not queued at one spot
    stop_lanes = [v.find("stop").get("lane") for v in veh]
    assert sorted(set(stop_lanes)) == sorted(f"20_{i}" for i in range(20))
    assert max(stop_lanes.count(l) for l in set(stop_lanes)) == 5
    s = run_sumo(cfg, tmp_path)
    assert (s["Inserted"], s["Running"], s["Waiting"], s["arrived"]) == (100, 0, 0, 100)


def test_sumo_lanes_carry_the_matsim_capacity():
    from dedp_sumo.importers.matsim_to_sumo import MAX_LANES, stop_lane, sumo_lanes

    assert sumo_lanes(36000, 1) == 20
    assert sumo_lanes(3600, 1) == 2
    assert sumo_lanes(3600.0000001, 1) == 2  # float noise from capacity / capperiod * 3600
    assert sumo_lanes(3601, 1) == 3
    assert sumo_lanes(1000, 1) == 1
    assert sumo_lanes(1000, 3) == 3  # never fewer than MATSim's permlanes
    assert sumo_lanes(1000, 0.4) == 1
    assert sumo_lanes(1e9, 1) == MAX_LANES
    assert sumo_lanes(float("inf"), 2) == MAX_LANES
    assert [stop_lane("w", i, 3) for i in range(5)] == ["w_0", "w_1", "w_2", "w_0", "w_1"]


def test_exported_routes_stop_on_the_lanes_the_conversion_made(tmp_path):
    """optimize's routes.rou.xml (learned departures, the plans' routes) spreads the work
    stops over the lanes matsim_to_sumo gave edge 20, using only lanes the bundled net has;
    the model's sample-scaled capacity does not shrink the lane count."""
    from dedp_sumo.replay.sumo_outputs import write_routes

    lanes_in_net = {el.get("id") for ev, el in safexml.iter_elements(ST / "synthtown.net.xml") if ev == "end" and el.tag == "lane"}
    for f in (0.2, 1.0):
        m = import_matsim(ST / "network.xml", ST / "plans.xml", sample_factor=f)
        write_routes(m, {}, {}, tmp_path / "r.rou.xml")
        stops = [el.get("lane") for ev, el in safexml.iter_elements(tmp_path / "r.rou.xml") if ev == "end" and el.tag == "stop"]
        assert len(stops) == 50
        assert set(stops) <= lanes_in_net
        assert sorted(set(stops)) == sorted(f"20_{i}" for i in range(20)), f


@needs_sumo
@pytest.mark.sumo
def test_lanes_follow_capacity_per_hour_whatever_the_capperiod(tmp_path):
    """capperiod 2 h: 7,200 per period is 3,600 veh/h (2 lanes); permlanes 3 is kept
    where the capacity needs fewer; the activity's stop uses one of its edge's lanes."""
    from dedp_sumo.importers.matsim_to_sumo import matsim_to_sumo

    (tmp_path / "network.xml").write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n<network>\n<nodes>\n'
        '<node id="1" x="0" y="0"/><node id="2" x="1000" y="0"/><node id="3" x="1000" y="1000"/>\n</nodes>\n'
        '<links capperiod="02:00:00">\n'
        '<link id="a" from="1" to="2" length="1000" capacity="7200" freespeed="13.9" permlanes="1" modes="car"/>\n'
        '<link id="b" from="2" to="3" length="1000" capacity="2000" freespeed="13.9" permlanes="3" modes="car"/>\n'
        '<link id="c" from="3" to="1" length="1414" capacity="1000" freespeed="13.9" permlanes="1" modes="car"/>\n'
        '</links>\n</network>\n')
    (tmp_path / "plans.xml").write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n<plans>\n<person id="p"><plan selected="yes">\n'
        '<act type="h" link="a" x="1000" y="0" end_time="08:00:00"/><leg mode="car"><route>2</route></leg>\n'
        '<act type="w" link="b" x="1000" y="1000" end_time="16:00:00"/><leg mode="car"><route>3 1</route></leg>\n'
        '<act type="h" link="a" x="1000" y="0"/>\n</plan></person>\n</plans>\n')
    cfg = matsim_to_sumo(tmp_path / "network.xml", tmp_path / "plans.xml", tmp_path / "out", "tiny")
    edges = {el.get("id"): el for ev, el in safexml.iter_elements(tmp_path / "out" / "tiny.net.xml")
             if ev == "end" and el.tag == "edge" and el.get("function") != "internal"}
    assert {e: sum(1 for c in el if c.tag == "lane") for e, el in edges.items()} == {"a": 2, "b": 3, "c": 1}
    assert not list((tmp_path / "out").glob(".*"))  # the lanes-rewritten input is cleaned up
    (stop,) = [el for ev, el in safexml.iter_elements(tmp_path / "out" / "tiny.rou.xml") if ev == "end" and el.tag == "stop"]
    assert stop.get("lane") in {"b_0", "b_1", "b_2"}
    s = run_sumo(cfg, tmp_path)
    assert (s["Inserted"], s["arrived"]) == (1, 1)


def _tiny_matsim(folder: Path) -> tuple[Path, Path]:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "network.xml").write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n<network>\n<nodes>\n'
        '<node id="1" x="0" y="0"/><node id="2" x="1000" y="0"/><node id="3" x="1000" y="1000"/>\n</nodes>\n'
        '<links capperiod="01:00:00">\n'
        '<link id="a" from="1" to="2" length="1000" capacity="1800" freespeed="13.9" permlanes="1" modes="car"/>\n'
        '<link id="b" from="2" to="3" length="1000" capacity="1800" freespeed="13.9" permlanes="1" modes="car"/>\n'
        '<link id="c" from="3" to="1" length="1414" capacity="1800" freespeed="13.9" permlanes="1" modes="car"/>\n'
        '</links>\n</network>\n')
    (folder / "plans.xml").write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n<plans>\n<person id="p"><plan selected="yes">\n'
        '<act type="h" link="a" x="1000" y="0" end_time="08:00:00"/><leg mode="car"><route>2</route></leg>\n'
        '<act type="w" link="b" x="1000" y="1000" end_time="09:00:00"/><leg mode="car"><route>3 1</route></leg>\n'
        '<act type="h" link="a" x="1000" y="0"/>\n</plan></person>\n</plans>\n')
    return folder / "network.xml", folder / "plans.xml"


def test_safe_stem():
    from dedp_sumo.filenames import MAX_STEM, safe_stem

    assert safe_stem("equil test network") == "equil_test_network"
    assert safe_stem("synthtown") == "synthtown"
    assert safe_stem('a, b; "c" \'d\'') == "a_b_c_d"
    assert safe_stem("Zürich Straße Łódź") == "Zurich_Strae_odz"
    assert safe_stem("../etc/passwd") == "etc_passwd"
    assert safe_stem("-rf *") == "rf"
    assert safe_stem("") == safe_stem("東京") == safe_stem("...") == "scenario"
    long_a, long_b = "x" * 100 + "a", "x" * 100 + "b"
    assert len(safe_stem(long_a)) == MAX_STEM and safe_stem(long_a) != safe_stem(long_b)


@needs_sumo
@pytest.mark.sumo
@pytest.mark.parametrize("name", ["equil test network", 'a, b; "c" \'d\' & $HOME', "Zürich Straße 東京", "-x --y", "x" * 200])
def test_conversion_file_names_are_safe_and_sumo_runs_them(tmp_path, name):
    """SUMO splits a .sumocfg value at spaces and commas: the files are named by a
    safe stem, the scenario's name stays as a label in their headers."""
    import re

    from dedp_sumo.filenames import label
    from dedp_sumo.importers.matsim_to_sumo import matsim_to_sumo
    from dedp_sumo.importers.sumo import read_sumocfg

    net, plans = _tiny_matsim(tmp_path / "in")
    out = tmp_path / "out"
    cfg = matsim_to_sumo(net, plans, out, name)
    files = sorted(p.name for p in out.iterdir())
    assert len(files) == 4 and all(re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._-]*", f) for f in files), files
    sc = read_sumocfg(cfg)
    assert [p.name for p in sc.route_files] == [cfg.name.replace(".sumocfg", ".rou.xml")]
    for f in (cfg, sc.route_files[0], sc.net):
        assert label(name) in f.read_text(encoding="utf-8")[:3000], f
    s = run_sumo(cfg, tmp_path)
    assert (s["Inserted"], s["arrived"]) == (1, 1)


@needs_sumo
@pytest.mark.sumo
@pytest.mark.skipif(not (EQUIL / "plans100.xml").is_file(), reason=f"reference data not found at {EQUIL}")
def test_equil_as_shipped_converts_for_validate(tmp_path):
    """The equil network names itself 'equil test network'; validate's conversion used
    that as the file stem and SUMO never found '<route-files value="equil test network.rou.xml">'."""
    from dedp_sumo.model.io import save_model
    from dedp_sumo.replay.scenario import scenario_for_model

    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml")
    assert m.name == "equil test network"
    save_model(m, tmp_path / "equil.json.gz")
    sc = scenario_for_model(m, tmp_path / "equil.json.gz", tmp_path / "work")
    assert sc.name == "equil test network"
    assert sc.sumocfg.name == "equil_test_network.sumocfg"
    assert [p.name for p in sc.route_files] == ["equil_test_network.rou.xml"] and sc.route_files[0].is_file()

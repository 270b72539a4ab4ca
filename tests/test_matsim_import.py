"""MATSim importer: real equil / Sioux Falls files, plan conversion and bad inputs."""
from __future__ import annotations

import gzip
import json
import shutil
import time
from pathlib import Path

import pytest

from dedp_sumo.cli import main
from dedp_sumo.errors import DemandError, InputError
from dedp_sumo.importers.matsim import import_matsim, parse_time, read_config
from dedp_sumo.model.io import load_model, save_model

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data"
MATSIM = DATA / "matsim"
EQUIL = MATSIM / "equil"
SIOUX = MATSIM / "siouxfalls" / "Siouxfalls_network_PT.xml"

needs_data = pytest.mark.skipif(
    not (EQUIL / "network.xml").is_file(),
    reason=f"reference data not found at {DATA} (expected ../shared/data beside the repository)",
)


def cli_json(capsys, *args):
    assert main(["import-network", *map(str, args), "--json"]) == 0
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def fails(capsys, tmp_path, error: str, file: Path, *args):
    """Run import-network through the CLI and check the one-line error contract."""
    out = tmp_path / "model.json"
    rc = main(["import-network", *map(str, args), "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 2, err
    lines = [l for l in err.splitlines() if l.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith(f"{error}: "), err
    assert file.name in lines[0], err
    assert not out.exists()
    return lines[0]


def src(model, route):
    return [model.locations[i].source_id for i in route]


# --------------------------------------------------------------------------- real files


@needs_data
@pytest.mark.parametrize("plans,agents", [("plans100.xml", 100), ("plans100_v6.xml", 100), ("plans2000.xml.gz", 2000)])
def test_equil_counts(capsys, tmp_path, plans, agents):
    s = cli_json(capsys, EQUIL / "network.xml", "--plans", EQUIL / plans, "-o", tmp_path / "m.json")
    assert (s["road_links"], s["facilities"], s["agents"]) == (23, 2, agents)
    assert s["source_format"] == "matsim"
    assert (s["steps"], s["step_s"], s["horizon_s"]) == (1440, 60.0, 86400.0)


@needs_data
def test_plans2000_is_fast():
    t = time.perf_counter()
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans2000.xml.gz")
    assert len(m.agents) == 2000
    assert time.perf_counter() - t < 10.0


@needs_data
def test_siouxfalls_network_only(capsys, tmp_path):
    s = cli_json(capsys, SIOUX, "-o", tmp_path / "s.json")
    assert (s["road_links"], s["facilities"], s["agents"]) == (334, 0, 0)
    m = load_model(tmp_path / "s.json")
    assert len({l.from_node for l in m.locations} | {l.to_node for l in m.locations}) == 282


@needs_data
def test_equil_network_only(capsys, tmp_path):
    s = cli_json(capsys, EQUIL / "network.xml", "-o", tmp_path / "e.json")
    assert (s["road_links"], s["agents"]) == (23, 0)


@needs_data
def test_link_attributes_and_sample_factor():
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml")
    idx = m.location_index()
    l2 = m.locations[idx["link:2"]]
    assert (l2.source_id, l2.from_node, l2.to_node) == ("2", "2", "3")
    assert l2.flow_capacity_vps == pytest.approx(1.0)  # 3600 veh/h
    assert l2.storage_veh == pytest.approx(10000 / 7.5)
    assert (l2.length_m, l2.lanes, l2.freespeed_mps) == (10000.0, 1.0, 27.78)
    assert m.locations[idx["link:1"]].flow_capacity_vps == pytest.approx(10.0)
    assert m.locations[idx["link:15"]].flow_capacity_vps == pytest.approx(1000 / 3600)
    f = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml", sample_factor=0.2)
    l2f = f.locations[f.location_index()["link:2"]]
    assert l2f.flow_capacity_vps == pytest.approx(0.2)
    assert l2f.storage_veh == pytest.approx(10000 / 7.5 * 0.2)
    assert f.sample_factor == 0.2


@needs_data
def test_movements_per_node():
    m = import_matsim(EQUIL / "network.xml", None)
    moves = [e for e in m.events if e.kind == "move"]
    assert len(moves) == 9 + 9 + 9 + 4
    at2 = sorted(m.locations[e.dst].source_id for e in moves if e.via == "2")
    assert at2 == sorted(str(i) for i in range(2, 11))
    assert {m.locations[e.src].source_id for e in moves if e.via == "2"} == {"1"}
    at12 = [e for e in moves if e.via == "12"]
    assert len(at12) == 9 and {m.locations[e.dst].source_id for e in at12} == {"20"}


def test_u_turns_are_movements(tmp_path):
    net = tmp_path / "net.xml"
    net.write_text(
        '<network><nodes><node id="a" x="0" y="0"/><node id="b" x="100" y="0"/></nodes>'
        '<links capperiod="01:00:00"><link id="ab" from="a" to="b" length="100" capacity="600" freespeed="10" permlanes="1"/>'
        '<link id="ba" from="b" to="a" length="100" capacity="600" freespeed="10" permlanes="1"/></links></network>'
    )
    m = import_matsim(net, None)
    moves = {(m.locations[e.src].source_id, m.locations[e.dst].source_id, e.via) for e in m.events if e.kind == "move"}
    assert moves == {("ab", "ba", "b"), ("ba", "ab", "a")}
    assert m.locations[0].flow_capacity_vps == pytest.approx(600 / 3600)


@needs_data
def test_v4_and_v6_give_identical_plans():
    a = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml")
    b = import_matsim(EQUIL / "network.xml", EQUIL / "plans100_v6.xml")
    assert a.locations == b.locations and a.events == b.events and a.departures == b.departures

    def plans(m):
        return [
            (ag.id, [m.locations[x.facility].id for x in ag.activities], [(x.end_s, x.dur_s) for x in ag.activities],
             [(lg.mode, lg.dep_s, src(m, lg.route)) for lg in ag.legs])
            for ag in m.agents
        ]

    assert plans(a) == plans(b)
    ag = a.agents[1]
    assert ag.id == "2"
    assert [a.locations[x.facility].id for x in ag.activities] == ["fac:h@1", "fac:w@20", "fac:h@1"]
    assert src(a, ag.legs[0].route) == ["6", "15", "20"]
    assert src(a, ag.legs[1].route) == ["21", "22", "23", "1"]
    assert ag.legs[0].dep_s == parse_time("05:59") == 21540.0
    assert ag.activities[1].dur_s == 2.5 * 3600


@needs_data
def test_same_type_activities_at_one_link_are_merged():
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml")
    p1 = m.agents[0]
    assert p1.id == "1"
    assert [x.type for x in p1.activities] == ["h", "w", "h"]
    assert len(p1.legs) == 2
    assert p1.activities[1].dur_s == pytest.approx((10 + 210) * 60)  # 00:10 + 03:30
    assert p1.activities[1].end_s is None


@needs_data
def test_model_file_round_trip(tmp_path):
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100_v6.xml", sample_factor=0.5)
    for name in ("m.json", "m.json.gz"):
        save_model(m, tmp_path / name)
        assert load_model(tmp_path / name) == m


@needs_data
def test_scoring_from_config_and_defaults(tmp_path):
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100.xml")  # picks up equil/config.xml
    assert str(EQUIL / "config.xml") in m.source_files
    w = m.scoring.params("w")
    assert (w.typical_duration_s, w.opening_s, w.closing_s, w.latest_start_s) == (8 * 3600, 7 * 3600, 18 * 3600, 9 * 3600)
    assert m.scoring.params("h").typical_duration_s == 12 * 3600
    assert (m.scoring.performing, m.scoring.traveling, m.scoring.late_arrival) == (6.0, -6.0, -18.0)
    shutil.copy(EQUIL / "network.xml", tmp_path / "network.xml")  # no config beside it: defaults
    d = import_matsim(tmp_path / "network.xml", EQUIL / "plans100.xml")
    assert d.scoring.params("work").latest_start_s == 9 * 3600
    assert d.scoring.params("home").typical_duration_s == 12 * 3600
    cfg = read_config(EQUIL / "config.xml")
    assert cfg.end_s is None  # qsim endTime 00:00:00 = as long as needed


# --------------------------------------------------------------------------- plan conversion

NET = """<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE network SYSTEM "http://www.matsim.org/files/dtd/network_v1.dtd">
<network name="t">
 <nodes>
  <node id="1" x="0" y="0"/><node id="2" x="1000" y="0"/><node id="3" x="2000" y="0"/>
  <node id="4" x="3000" y="0"/><node id="5" x="2000" y="1000"/>{extra_nodes}
 </nodes>
 <links capperiod="00:30:00">
  <link id="a" from="1" to="2" length="{length}" capacity="{capacity}" freespeed="10" permlanes="1"/>
  <link id="b" from="2" to="3" length="1000" capacity="900" freespeed="10" permlanes="1"/>
  <link id="c" from="3" to="4" length="1000" capacity="900" freespeed="10" permlanes="1"/>
  <link id="d" from="2" to="5" length="400" capacity="900" freespeed="10" permlanes="1"/>
  <link id="e" from="5" to="3" length="400" capacity="900" freespeed="10" permlanes="1"/>
  <link id="back" from="4" to="1" length="3000" capacity="900" freespeed="10" permlanes="1"/>
  <link id="bus" from="1" to="3" length="100" capacity="900" freespeed="10" permlanes="1" modes="pt,bus"/>{extra_links}
 </links>
</network>
"""


def write_net(tmp_path, length="1000", capacity="900", extra_nodes="", extra_links=""):
    p = tmp_path / "network.xml"
    p.write_text(NET.format(length=length, capacity=capacity, extra_nodes=extra_nodes, extra_links=extra_links))
    return p


def person(pid, *items, selected=None):
    sel = f' selected="{selected}"' if selected else ""
    return f'<person id="{pid}"><plan{sel}>' + "".join(items) + "</plan></person>"


def act(t, link, end=None, dur=None, tag="act"):
    s = f'<{tag} type="{t}" link="{link}"'
    s += f' end_time="{end}"' if end else ""
    s += f' {"dur" if tag == "act" else "max_dur"}="{dur}"' if dur else ""
    return s + "/>"


def leg(route=None, mode="car", attrs=""):
    r = "" if route is None else f"<route{attrs}>{route}</route>"
    return f'<leg mode="{mode}">{r}</leg>'


def write_plans(tmp_path, *persons, v6=False, name="plans.xml"):
    p = tmp_path / name
    root = "population" if v6 else "plans"
    p.write_text(f'<?xml version="1.0"?>\n<!DOCTYPE {root} SYSTEM "http://www.matsim.org/files/dtd/{root}.dtd">\n<{root}>' + "".join(persons) + f"</{root}>")
    return p


def test_routes_node_link_empty_and_shortest(tmp_path):
    net = write_net(tmp_path)
    plans = write_plans(
        tmp_path,
        person("node", act("h", "a", "07:00"), leg("2 3"), act("w", "c", "16:00:00"), leg("4 1"), act("h", "a")),
        person("empty", act("h", "a", "07:00"), leg(" "), act("w", "c", "16:00:00"), leg(), act("h", "a")),
        person("adjacent", act("h", "a", "07:00"), leg(""), act("s", "b", dur="01:00"), leg("3"), act("w", "c")),
        person("walker", act("h", "a", "07:00"), leg("2 3", mode="walk"), act("w", "c")),
        person("stay", act("h", "a")),
    )
    m = import_matsim(net, plans)
    ags = {a.id: a for a in m.agents}
    assert set(ags) == {"node", "empty", "adjacent"}  # non-car and stay-at-home persons are skipped
    assert src(m, ags["node"].legs[0].route) == ["b", "c"]
    assert src(m, ags["node"].legs[1].route) == ["back", "a"]
    assert src(m, ags["empty"].legs[0].route) == ["d", "e", "c"]  # fastest free-flow path: d+e (80 s) beats b (100 s)
    assert src(m, ags["empty"].legs[1].route) == ["back", "a"]
    assert src(m, ags["adjacent"].legs[0].route) == ["b"]
    assert ags["adjacent"].activities[1].dur_s == 3600.0
    # capperiod 30 min: 900 veh per 30 min = 0.5 veh/s
    assert m.locations[m.location_index()["link:b"]].flow_capacity_vps == pytest.approx(0.5)
    # pt-only links are not road links of the car model
    assert "link:bus" not in m.location_index()


def test_selected_plan_and_v6_links(tmp_path):
    net = write_net(tmp_path)
    p = write_plans(
        tmp_path,
        '<person id="1"><plan score="1">' + act("h", "a", "06:00:00", tag="activity") + leg("a b c", attrs=' type="links" start_link="a" end_link="c"')
        + act("h", "c", tag="activity") + "</plan>"
        '<plan selected="yes">' + act("h", "a", "07:00:00", tag="activity")
        + '<leg mode="car" dep_time="07:05:00"><route type="links" start_link="a" end_link="c">a d e c</route></leg>'
        + act("w", "c", dur="08:00:00", tag="activity") + leg("c back a", attrs=' type="links"') + act("h", "a", tag="activity") + "</plan></person>",
        v6=True,
    )
    m = import_matsim(net, p)
    (ag,) = m.agents
    assert [x.type for x in ag.activities] == ["h", "w", "h"]
    assert ag.legs[0].dep_s == 7 * 3600 + 300
    assert src(m, ag.legs[0].route) == ["d", "e", "c"]
    assert src(m, ag.legs[1].route) == ["back", "a"]
    assert ag.activities[1].dur_s == 8 * 3600


def test_merge_keeps_end_times(tmp_path):
    net = write_net(tmp_path)
    p = write_plans(tmp_path, person("1", act("h", "a", "07:00"), leg("2 3"), act("w", "c", "12:00"), leg(""), act("w", "c", dur="04:00"),
                                     leg("4 1"), act("h", "a")))
    (ag,) = import_matsim(net, p).agents
    assert len(ag.activities) == 3
    assert (ag.activities[1].end_s, ag.activities[1].dur_s) == (16 * 3600, None)
    assert ag.legs[1].dep_s == 16 * 3600


def test_time_parsing():
    assert parse_time("06:00") == 21600 and parse_time("05:58:30") == 21510 and parse_time("25:00:00") == 90000
    assert parse_time("3600") == 3600 and parse_time("") is None and parse_time(None) is None
    assert parse_time("00:00:01.5") == 1.5
    with pytest.raises(ValueError):
        parse_time("soon")


# --------------------------------------------------------------------------- bad inputs through the CLI


@pytest.fixture
def good(tmp_path):
    net = write_net(tmp_path)
    plans = write_plans(tmp_path, person("p1", act("h", "a", "07:00"), leg("2 3"), act("w", "c")))
    return net, plans


def test_good_fixture_imports(capsys, tmp_path, good):
    net, plans = good
    s = cli_json(capsys, net, "--plans", plans, "-o", tmp_path / "ok.json")
    assert s["agents"] == 1


HOSTILE = {
    "malformed": '<?xml version="1.0"?><plans><person id="1"><plan></person></plans>',
    "billion_laughs": '<?xml version="1.0"?><!DOCTYPE plans [<!ENTITY a "lol"><!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">'
    '<!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">]><plans><person id="&c;"/></plans>',
    "external_entity": '<?xml version="1.0"?><!DOCTYPE plans [<!ENTITY xxe SYSTEM "file:///etc/passwd">]><plans><person id="&xxe;"/></plans>',
    "http_dtd_with_entity": '<?xml version="1.0"?><!DOCTYPE plans SYSTEM "http://www.matsim.org/files/dtd/plans_v4.dtd" [<!ENTITY x "y">]>'
    "<plans><person id=\"&x;\"/></plans>",
}


@pytest.mark.parametrize("kind", sorted(HOSTILE))
def test_hostile_or_malformed_xml(capsys, tmp_path, good, kind):
    net, _ = good
    p = tmp_path / f"{kind}.xml"
    p.write_text(HOSTILE[kind])
    line = fails(capsys, tmp_path, "XMLFormatError", p, net, "--plans", p)
    assert "passwd" not in line or "root:" not in line


def test_hostile_network(capsys, tmp_path):
    p = tmp_path / "evil_network.xml"
    p.write_text(HOSTILE["external_entity"].replace("plans", "network"))
    fails(capsys, tmp_path, "XMLFormatError", p, p)


def test_http_doctype_is_never_fetched(capsys, tmp_path, good, monkeypatch):
    import socket

    def no_network(*a, **k):  # any fetch attempt fails the test
        raise AssertionError("tried to open a network connection")

    monkeypatch.setattr(socket, "create_connection", no_network)
    monkeypatch.setattr(socket.socket, "connect", no_network)
    net, plans = good
    assert "http://www.matsim.org" in net.read_text() and "http://www.matsim.org" in plans.read_text()
    assert cli_json(capsys, net, "--plans", plans, "-o", tmp_path / "m.json")["agents"] == 1


@needs_data
def test_corrupt_gzip(capsys, tmp_path, good):
    data = (EQUIL / "plans2000.xml.gz").read_bytes()
    p = tmp_path / "truncated.xml.gz"
    p.write_bytes(data[: len(data) // 2])
    fails(capsys, tmp_path, "XMLFormatError", p, EQUIL / "network.xml", "--plans", p)


def test_missing_and_fake_gzip(capsys, tmp_path, good):
    net, plans = good
    missing = tmp_path / "missing_plans.xml.gz"
    fails(capsys, tmp_path, "XMLFormatError", missing, net, "--plans", missing)
    fake = tmp_path / "fake_plans.xml.gz"
    fake.write_bytes(plans.read_bytes())
    fails(capsys, tmp_path, "XMLFormatError", fake, net, "--plans", fake)
    gz = tmp_path / "real_plans.xml.gz"
    gz.write_bytes(gzip.compress(plans.read_bytes()))
    assert cli_json(capsys, net, "--plans", gz, "-o", tmp_path / "gz.json")["agents"] == 1


def test_unknown_link_in_plans(capsys, tmp_path, good):
    net, _ = good
    p = write_plans(tmp_path, person("bob", act("h", "a", "07:00"), leg("2 3"), act("w", "nowhere")), name="bad_link.xml")
    line = fails(capsys, tmp_path, "DemandError", p, net, "--plans", p)
    assert "bob" in line and "nowhere" in line


def test_unknown_link_in_v6_route(capsys, tmp_path, good):
    net, _ = good
    p = write_plans(tmp_path, person("eve", act("h", "a", "07:00:00", tag="activity"), leg("a zz c", attrs=' type="links"'), act("w", "c", tag="activity")),
                    v6=True, name="bad_route_link.xml")
    line = fails(capsys, tmp_path, "DemandError", p, net, "--plans", p)
    assert "eve" in line and "zz" in line


def test_unknown_node_in_v4_route(capsys, tmp_path, good):
    net, _ = good
    p = write_plans(tmp_path, person("ann", act("h", "a", "07:00"), leg("2 99 3"), act("w", "c")), name="bad_node.xml")
    line = fails(capsys, tmp_path, "DemandError", p, net, "--plans", p)
    assert "ann" in line and "99" in line


def test_node_route_without_links(capsys, tmp_path, good):
    net, _ = good
    p = write_plans(tmp_path, person("tom", act("h", "a", "07:00"), leg("2 4 3"), act("w", "c")), name="bad_node_route.xml")
    line = fails(capsys, tmp_path, "DemandError", p, net, "--plans", p)
    assert "tom" in line


@pytest.mark.parametrize("length,capacity,what", [("1000", "0", "capacity"), ("-5", "900", "length")])
def test_bad_link_values(capsys, tmp_path, length, capacity, what):
    net = write_net(tmp_path, length=length, capacity=capacity)
    bad = tmp_path / f"bad_{what}_network.xml"
    net.rename(bad)
    plans = write_plans(tmp_path, person("p1", act("h", "a", "07:00"), leg("2 3"), act("w", "c")))
    line = fails(capsys, tmp_path, "NetworkImportError", bad, bad, "--plans", plans)
    assert "'a'" in line and what in line


def test_empty_population(capsys, tmp_path, good):
    net, _ = good
    p = write_plans(tmp_path, name="nobody.xml")
    fails(capsys, tmp_path, "DemandError", p, net, "--plans", p)
    p6 = write_plans(tmp_path, v6=True, name="nobody_v6.xml")
    fails(capsys, tmp_path, "DemandError", p6, net, "--plans", p6)


def test_disconnected_od(capsys, tmp_path):
    net = write_net(
        tmp_path,
        extra_nodes='<node id="90" x="9000" y="9000"/><node id="91" x="9100" y="9000"/>',
        extra_links='<link id="i1" from="90" to="91" length="100" capacity="900" freespeed="10" permlanes="1"/>'
        '<link id="i2" from="91" to="90" length="100" capacity="900" freespeed="10" permlanes="1"/>',
    )
    p = write_plans(tmp_path, person("zed", act("h", "a", "07:00"), leg(), act("w", "i1")), name="island.xml")
    line = fails(capsys, tmp_path, "DemandError", p, net, "--plans", p)
    assert "zed" in line and "'a'" in line and "'i1'" in line
    with pytest.raises(DemandError):
        import_matsim(net, p)


def test_network_v2_with_attributes_gzip(tmp_path):
    net = tmp_path / "network_v2.xml.gz"
    net.write_bytes(gzip.compress(
        b'<?xml version="1.0" encoding="UTF-8"?>\n<!DOCTYPE network SYSTEM "http://www.matsim.org/files/dtd/network_v2.dtd">\n'
        b'<network><attributes><attribute name="coordinateReferenceSystem" class="java.lang.String">Atlantis</attribute></attributes>'
        b'<nodes><node id="1" x="0" y="0"/><node id="2" x="100" y="0"/><node id="3" x="200" y="0"/></nodes>'
        b'<links capperiod="00:15:00" effectivecellsize="5.0">'
        b'<link id="x" from="1" to="2" length="100" capacity="150" freespeed="10" permlanes="2" modes="car,bike">'
        b'<attributes><attribute name="type" class="java.lang.String">primary</attribute></attributes></link>'
        b'<link id="y" from="2" to="3" length="100" capacity="150" freespeed="10" permlanes="2" modes="bike"/></links></network>'))
    m = import_matsim(net, None)
    (x,) = m.locations
    assert x.source_id == "x" and x.flow_capacity_vps == pytest.approx(150 / 900) and x.storage_veh == pytest.approx(100 * 2 / 5.0)


def test_the_sample_factor_comes_from_the_configs_flow_capacity_factor(tmp_path):
    st = Path(__file__).resolve().parents[1] / "networks" / "synthtown"
    assert import_matsim(st / "network.xml", st / "plans.xml").sample_factor == 0.2  # config.xml: qsim flowCapacityFactor
    assert import_matsim(st / "network.xml", st / "plans.xml", sample_factor=0.5).sample_factor == 0.5
    cfg = tmp_path / "config.xml"
    cfg.write_text((st / "config.xml").read_text().replace('name="flowCapacityFactor" value="0.2"', 'name="flowCapacityFactor" value="-1"'))
    with pytest.raises(InputError, match="flowCapacityFactor"):
        import_matsim(st / "network.xml", st / "plans.xml", config=cfg)
    cfg.write_text((st / "config.xml").read_text().replace('<param name="flowCapacityFactor" value="0.2" />', ''))
    assert import_matsim(st / "network.xml", st / "plans.xml", config=cfg).sample_factor == 1.0

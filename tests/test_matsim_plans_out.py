"""MATSim out: ``plans.xml.gz`` (population v6) round-trips through the importer."""
from __future__ import annotations

import gzip
from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

from dedp_sumo.importers.matsim import import_matsim
from dedp_sumo.replay.matsim_outputs import HEADER, format_time, write_plans

EQUIL = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "matsim" / "equil"
needs_data = pytest.mark.skipif(not (EQUIL / "network.xml").is_file(), reason=f"reference data not found at {EQUIL}")

#: population_v6.dtd (matsim-libs, dtd/population_v6.dtd): children in order (None: text
#: only) and the attributes each element may have (required ones first, marked)
V6 = {
    "population": (("attributes", "person"), {"desc"}, set()),
    "person": (("attributes", "plan"), {"id", "sex", "age", "license", "car_avail", "employed"}, {"id"}),
    "attributes": (("attribute",), set(), set()),
    "attribute": (None, {"name", "class"}, {"name", "class"}),
    "plan": (("activity", "leg"), {"score", "type", "selected"}, set()),
    "activity": (("attributes",), {"type", "x", "y", "link", "facility", "start_time", "end_time", "max_dur"}, {"type"}),
    "leg": (("attributes", "route"), {"mode", "dep_time", "trav_time"}, {"mode"}),
    "route": (None, {"type", "start_link", "end_link", "trav_time", "distance", "vehicleRefId"}, set()),
}


def check_population_v6(path: Path) -> ET.Element:
    """The file is gzip, declares population_v6.dtd, and every element, attribute and
    child order is one the DTD allows; a plan alternates activities and legs."""
    raw = gzip.decompress(path.read_bytes()).decode("utf-8")
    assert raw.startswith(HEADER)
    root = ET.fromstring(raw)
    assert root.tag == "population"

    def walk(el: ET.Element) -> None:
        children, allowed, required = V6[el.tag]
        assert set(el.attrib) <= allowed, (el.tag, el.attrib)
        assert required <= set(el.attrib), (el.tag, el.attrib)
        kids = list(el)
        if children is None:
            assert not kids, el.tag
            return
        if el.tag == "plan":
            assert [k.tag for k in kids] == ["activity", "leg"] * (len(kids) // 2) + ["activity"]
        else:
            order = [children.index(k.tag) for k in kids]  # raises for a child the DTD does not allow
            assert order == sorted(order), el.tag
            if "attributes" in children:
                assert sum(k.tag == "attributes" for k in kids) <= 1
        for k in kids:
            walk(k)

    walk(root)
    return root


def plan_view(model):
    """Each agent as (id, [(type, link, end_s, dur_s)], [(dep_s, route link ids)])."""
    sid = lambda i: model.locations[i].source_id
    return {ag.id: ([(a.type, sid(a.facility), a.end_s, a.dur_s) for a in ag.activities],
                    [(lg.dep_s, [sid(i) for i in lg.route]) for lg in ag.legs]) for ag in model.agents}


def test_format_time():
    assert [format_time(s) for s in (0, 59.6, 3600, 21599.4, 90061)] == ["00:00:00", "00:01:00", "01:00:00", "05:59:59", "25:01:01"]


@needs_data
@pytest.mark.parametrize("plans", ["plans100_v6.xml", "plans100.xml"])
def test_equil_learned_round_trip(tmp_path, plans):
    """Learned departures and routes, written and read back against the same network,
    are what the importer gives; the activities keep their input coordinates."""
    net = EQUIL / "network.xml"
    m = import_matsim(net, EQUIL / plans)
    idx = {l.source_id: i for i, l in enumerate(m.locations) if l.is_link}
    deps, routes = {}, {}
    for ai, ag in enumerate(m.agents):
        for k in range(len(ag.legs)):
            deps[(ai, k)] = 6 * 3600.0 + 97.4 * ai + 3600.0 * k  # whole seconds after rounding
        if ai % 3 == 0:  # the first leg through node 3 (links 2, 11) instead of its own way
            routes[(ai, 0)] = [idx["2"], idx["11"], idx["20"]]
    out = tmp_path / "plans.xml.gz"
    write_plans(m, deps, routes, out, EQUIL / plans)
    root = check_population_v6(out)
    back = import_matsim(net, out)
    got, own = plan_view(back), plan_view(m)
    assert list(got) == list(own)  # the same persons, in the file's order
    for ai, ag in enumerate(m.agents):
        acts, legs = got[ag.id]
        assert [a[:2] for a in acts] == [a[:2] for a in own[ag.id][0]]
        assert [d for d, _ in legs] == [float(round(deps[(ai, k)])) for k in range(len(ag.legs))]
        # the activity before each leg ends when the leg departs; no max_dur can end it earlier
        assert [a[2:] for a in acts[:-1]] == [(float(round(deps[(ai, k)])), None) for k in range(len(ag.legs))]
        want = [own[ag.id][1][k][1] if (ai, k) not in routes else [m.locations[i].source_id for i in routes[(ai, k)]]
                for k in range(len(ag.legs))]
        assert [r for _, r in legs] == want
    xy = {(a.get("type"), a.get("x"), a.get("y")) for a in root.iter("activity")}
    assert xy == {("h", "-15050", "-150"), ("w", "4950", "-150")}
    first = root.find("person/plan/leg/route")
    assert first.get("type") == "links" and first.get("start_link") == "1" and first.text.split()[0] == "1"


@needs_data
def test_equil_fallback_keeps_own_plans(tmp_path):
    """Without learned departures or routes the file imports to the same agents."""
    m = import_matsim(EQUIL / "network.xml", EQUIL / "plans100_v6.xml")
    out = tmp_path / "plans.xml.gz"
    write_plans(m, {}, {}, out, EQUIL / "plans100_v6.xml")
    check_population_v6(out)
    back = import_matsim(EQUIL / "network.xml", out)
    assert back.agents == m.agents
    # without the input plans (moved away) the file still imports the same, just without coordinates
    write_plans(m, {}, {}, out, None)
    root = check_population_v6(out)
    assert import_matsim(EQUIL / "network.xml", out).agents == m.agents
    assert all(a.get("x") is None for a in root.iter("activity"))


NETWORK = """<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE network SYSTEM "http://www.matsim.org/files/dtd/network_v2.dtd">
<network name="odd &amp; ids">
  <nodes><node id="n1" x="0" y="0"/><node id="n2" x="1000" y="0"/><node id="n3" x="500" y="800"/></nodes>
  <links capperiod="01:00:00">
    <link id="a&amp;1" from="n1" to="n2" length="1000" capacity="1800" freespeed="15" permlanes="1" modes="car"/>
    <link id="b&quot;2" from="n2" to="n3" length="1000" capacity="1800" freespeed="15" permlanes="1" modes="car"/>
    <link id="ç&lt;3" from="n3" to="n1" length="1000" capacity="1800" freespeed="15" permlanes="1" modes="car,walk"/>
  </links>
</network>
"""

PLANS = """<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE population SYSTEM "http://www.matsim.org/files/dtd/population_v6.dtd">
<population desc="tiny">
  <attributes><attribute name="coordinateReferenceSystem" class="java.lang.String">EPSG:25832</attribute></attributes>
  <person id="p &quot;1&quot; &amp; &lt;ü&gt;">
    <attributes><attribute name="age" class="java.lang.Integer">42</attribute></attributes>
    <plan selected="no">
      <activity type="home office" link="a&amp;1" x="1" y="2" end_time="06:00:00"/>
      <leg mode="car"/>
      <activity type="home office" link="a&amp;1" x="1" y="2"/>
    </plan>
    <plan selected="yes">
      <activity type="home office" link="a&amp;1" x="1" y="2" end_time="07:00:00"/>
      <leg mode="car" dep_time="07:00:00"><route type="links" start_link="a&amp;1" end_link="b&quot;2">a&amp;1 b"2</route></leg>
      <activity type="wörk" link="b&quot;2" x="3" y="4" max_dur="08:00:00"/>
      <leg mode="car"><route type="links" start_link="b&quot;2" end_link="a&amp;1">b"2 ç&lt;3 a&amp;1</route></leg>
      <activity type="home office" link="a&amp;1" x="1" y="2"/>
    </plan>
  </person>
  <person id="walker">
    <plan selected="yes">
      <activity type="home office" link="ç&lt;3" x="5" y="6" end_time="08:00:00"/>
      <leg mode="walk"/>
      <activity type="wörk" link="b&quot;2" x="3" y="4"/>
    </plan>
  </person>
</population>
"""


def test_odd_ids_and_other_persons(tmp_path):
    """Ids and types with spaces, quotes, markup and non-ASCII survive; the population
    and person attributes are kept; a person the model has no agent for is copied."""
    (tmp_path / "network.xml").write_text(NETWORK, encoding="utf-8")
    (tmp_path / "plans.xml").write_text(PLANS, encoding="utf-8")
    m = import_matsim(tmp_path / "network.xml", tmp_path / "plans.xml")
    assert [a.id for a in m.agents] == ['p "1" & <ü>']
    out = tmp_path / "out" / "plans.xml.gz"
    write_plans(m, {(0, 0): 7 * 3600 + 30.0, (0, 1): 16 * 3600 + 5.0}, {}, out, tmp_path / "plans.xml")
    root = check_population_v6(out)
    assert root.get("desc") is None and root.find("attributes/attribute").text == "EPSG:25832"
    persons = root.findall("person")
    assert [p.get("id") for p in persons] == ['p "1" & <ü>', "walker"]
    assert persons[0].find("attributes/attribute").text == "42"
    assert len(persons[0].findall("plan")) == 1  # the selected plan, now the learned one
    assert persons[1].find("plan/leg").get("mode") == "walk"
    back = import_matsim(tmp_path / "network.xml", out)
    assert plan_view(back) == {'p "1" & <ü>': (
        [("home office", "a&1", 7 * 3600 + 30.0, None), ("wörk", 'b"2', 16 * 3600 + 5.0, None), ("home office", "a&1", None, None)],
        [(7 * 3600 + 30.0, ['b"2']), (16 * 3600 + 5.0, ["ç<3", "a&1"])])}
    assert [(a.get("x"), a.get("y")) for a in persons[0].iter("activity")] == [("1", "2"), ("3", "4"), ("1", "2")]


@needs_data
def test_optimize_writes_plans(tmp_path, monkeypatch, capsys):
    """``optimize`` on a MATSim model writes plans.xml.gz beside routes.rou.xml, and
    both carry the same departures."""
    from dedp_sumo.cli import main

    monkeypatch.setenv("DEDP_COMPILE", "0")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "equil").mkdir()
    for f in ("network.xml", "plans100_v6.xml", "config.xml"):
        (tmp_path / "equil" / f).write_bytes((EQUIL / f).read_bytes())
    assert main(["import-network", "equil/network.xml", "--plans", "equil/plans100_v6.xml", "--step", "600", "--end", "43200",
                 "-o", "eq.json.gz"]) == 0
    assert main(["optimize", "eq.json.gz", "--controls", "departures,routes", "--epochs", "0", "--no-fallback",
                 "--no-progress", "-o", "run"]) == 0
    assert "plans.xml.gz" in capsys.readouterr().out
    out = tmp_path / "run" / "plans.xml.gz"
    root = check_population_v6(out)
    assert all(a.get("x") is not None for a in root.iter("activity"))  # the input plans were found
    back = import_matsim(tmp_path / "equil" / "network.xml", out)
    rou = ET.parse(tmp_path / "run" / "routes.rou.xml").getroot()
    depart = {v.get("id"): float(v.get("depart")) for v in rou.iter("vehicle")}
    assert len(back.agents) == 100 == len(depart)
    for ag in back.agents:
        assert abs(ag.legs[0].dep_s - depart[ag.id]) <= 0.5

    # fallen back (nothing learned at epoch 0 gains over the margin): like the route
    # file, plans.xml.gz is left out, and a stale one is removed
    from dedp_sumo.commands.optimize import write_outputs
    from dedp_sumo.model.io import load_model
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig

    opt = EPOptimizer(load_model(tmp_path / "eq.json.gz"), OptimizeConfig(controls=("departures", "routes"), epochs=0))
    (tmp_path / "fb").mkdir()
    (tmp_path / "fb" / "plans.xml.gz").write_bytes(out.read_bytes())
    assert "plans.xml.gz" not in write_outputs(opt, tmp_path / "fb", "eq.json.gz")
    assert not (tmp_path / "fb" / "plans.xml.gz").exists()


PLANS_V4 = """<?xml version="1.0" ?>
<!DOCTYPE plans SYSTEM "http://www.matsim.org/files/dtd/plans_v4.dtd">
<plans>
  <person id="driver" sex="f" age="30" employed="yes">
    <plan selected="yes">
      <act type="h" link="a&amp;1" x="1" y="2" end_time="07:00"/>
      <leg mode="car"><route>n2</route></leg>
      <act type="w" link="b&quot;2" x="3" y="4" dur="08:00"/>
      <leg mode="car"><route>n3 n1</route></leg>
      <act type="h" link="a&amp;1" x="1" y="2"/>
    </plan>
  </person>
  <person id="rider" car_avail="never">
    <plan selected="yes">
      <act type="h" link="ç&lt;3" x="5" y="6" end_time="08:00"/>
      <leg mode="pt" trav_time="00:20"><route>n1 n2</route></leg>
      <act type="w" link="b&quot;2" x="3" y="4" dur="01:00"/>
    </plan>
  </person>
</plans>
"""


def test_v4_input_is_written_as_v6(tmp_path):
    """A v4 plans file's persons come out in v6 elements: ``act`` -> ``activity``,
    ``dur`` -> ``max_dur``, person attributes as ``<attributes>``, no node routes."""
    (tmp_path / "network.xml").write_text(NETWORK, encoding="utf-8")
    (tmp_path / "plans.xml").write_text(PLANS_V4, encoding="utf-8")
    m = import_matsim(tmp_path / "network.xml", tmp_path / "plans.xml")
    out = tmp_path / "plans.xml.gz"
    write_plans(m, {}, {}, out, tmp_path / "plans.xml")
    root = check_population_v6(out)
    driver, rider = root.findall("person")
    assert {a.get("name"): (a.get("class"), a.text) for a in driver.iter("attribute")} == {
        "sex": ("java.lang.String", "f"), "age": ("java.lang.Integer", "30"), "employed": ("java.lang.Boolean", "true")}
    assert [a.get("max_dur") for a in rider.iter("activity")] == [None, "01:00"]
    assert rider.find("plan/leg").attrib == {"mode": "pt", "trav_time": "00:20"} and rider.find("plan/leg/route") is None
    assert import_matsim(tmp_path / "network.xml", out).agents == m.agents

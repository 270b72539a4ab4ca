"""Turn a MATSim scenario (network + plans) into a runnable SUMO scenario.

Writes, into ``out_dir`` (``<stem>``: the scenario's name made a safe file name,
:func:`dedp_sumo.filenames.safe_stem`; the name itself is a label in the headers):

* ``<stem>.net.xml``: ``netconvert --matsim-files NETWORK --matsim.keep-length true
  --no-turnarounds.geometry false``
  (without keep-length netconvert recomputes lengths from the coordinates).  The
  header comment, which carries a time stamp and absolute paths, is replaced by a
  fixed one so that the output is reproducible byte for byte;
* ``<stem>.idmap.json``: MATSim link id -> SUMO edge id (netconvert keeps the link
  ids; the map is checked against the written net);
* ``<stem>.rou.xml``: one ``<vehicle>`` per person with a ``<route>`` over the whole
  day and a ``<stop parking="true" actType=...>`` at the end of the edge of every
  intermediate activity (``until`` its end_time, else for its duration), departing
  at the first activity's end time from the end of the first edge and arriving at
  the end of the last one;
* ``<stem>.sumocfg``: net + routes, begin 0, end 24:00 plus a margin.

Capacity: a SUMO lane carries about 1,800 veh/h, whatever the MATSim ``capacity``
says (netconvert keeps that only as an edge ``<param key="capacity">``).  So an edge
gets :func:`sumo_lanes` lanes: the link's ``permlanes``, or as many lanes as its
capacity needs at 1,800 veh/h each where that is more (netconvert's
``--matsim.lanes-from-capacity`` norm).  Without that, a MATSim link of 36,000 veh/h on
one "lane" (the equil network's unbounded links) becomes a one-lane SUMO road, and
SUMO replays bottlenecks that the MATSim scenario, and the model, do not have.  Stops
of the same edge are spread over its lanes (:func:`stop_lane`), because every stop
is a point where a vehicle halts to leave the road: on one lane, one spot is a
bottleneck, while MATSim's activities have no such capacity.

A population sample with sample factor ``f`` (each individual stands for ``1/f``
vehicles, the model's capacities are scaled by ``f``) is replayed with
``sumo -c <stem>.sumocfg --scale 1/f``, which multiplies the demand instead, so that
SUMO sees the same load as the model (ep-notes section 7).
"""
from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
from pathlib import Path
from xml.sax.saxutils import quoteattr

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import DemandError, SimulationError
from dedp_sumo.filenames import label, safe_stem
from dedp_sumo.importers import safexml
from dedp_sumo.importers.matsim import read_network, read_plans

#: the sumocfg runs this long after midnight so that late trips still arrive
END_MARGIN_S = 6 * 3600.0
#: vehicles per hour and lane that SUMO carries (netconvert's MATSim capacity norm)
LANE_CAPACITY_VPH = 1800.0
#: upper bound on the lanes of one edge: MATSim marks unbounded links with huge
#: capacities (99,999 veh/h and more), which would otherwise give hundreds of lanes
MAX_LANES = 20


def sumo_lanes(capacity_vph: float, permlanes: float) -> int:
    """SUMO lanes for a MATSim link of ``capacity_vph`` and ``permlanes``: enough to
    carry its capacity at :data:`LANE_CAPACITY_VPH` each, never fewer than its
    permlanes, at most :data:`MAX_LANES`."""
    by_cap = math.ceil(capacity_vph / LANE_CAPACITY_VPH - 1e-6) if math.isfinite(capacity_vph) else MAX_LANES
    by_perm = math.floor(permlanes + 0.5) if math.isfinite(permlanes) else 1
    return int(min(MAX_LANES, max(1, by_perm, by_cap)))


def stop_lane(edge: str, index: int, lanes: int) -> str:
    """The lane of the ``index``-th traveller's stop on ``edge``: round robin over its
    ``lanes``, so that arrivals at one activity place do not queue at one spot."""
    return f"{edge}_{index % max(lanes, 1)}"


def sumo_binary(name: str) -> str:
    """Path of a SUMO binary (``netconvert``, ``sumo``): the ``eclipse-sumo`` wheel's
    first, then ``$SUMO_HOME/bin``, then ``PATH``."""
    cands = []
    try:
        import sumo  # the eclipse-sumo wheel

        cands.append(os.path.join(sumo.SUMO_HOME, "bin", name))
    except ImportError:  # pragma: no cover - depends on the installation
        pass
    if os.environ.get("SUMO_HOME"):
        cands.append(os.path.join(os.environ["SUMO_HOME"], "bin", name))
    for c in cands:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    found = shutil.which(name)
    if found:
        return found
    raise SimulationError(f"{name}: SUMO binary not found; install eclipse-sumo (pip) or set SUMO_HOME")


def _fmt(t: float) -> str:
    return f"{t:.2f}"


def _c(text: str) -> str:
    """Text safe inside an XML comment (no ``--``)."""
    return re.sub("-{2,}", "-", text)


_HEADER = re.compile(rb"\A(<\?xml[^>]*\?>\s*)<!--.*?-->\s*", re.S)


def _hms(t: float) -> str:
    t = int(round(t))
    return f"{t // 3600:02d}:{t // 60 % 60:02d}:{t % 60:02d}"


def _lanes_network(net, out: Path) -> bool:
    """Write ``net`` to ``out`` (MATSim network v1) with every link's permlanes raised
    to :func:`sumo_lanes`; False (nothing written) when no link needs more lanes."""
    lanes = {lid: sumo_lanes(l.capacity * 3600.0 / net.capperiod_s, l.permlanes) for lid, l in net.links.items()}
    if all(lanes[lid] <= max(1, math.floor(l.permlanes + 0.5)) for lid, l in net.links.items()):
        return False
    with atomic_write(out) as fh:
        fh.write('<?xml version="1.0" encoding="utf-8"?>\n<network>\n<nodes>\n')
        for nid, (x, y) in net.nodes.items():
            fh.write(f'<node id={quoteattr(nid)} x="{x!r}" y="{y!r}"/>\n')
        fh.write(f'</nodes>\n<links capperiod="{_hms(net.capperiod_s)}">\n')
        for lid, l in net.links.items():
            fh.write(f'<link id={quoteattr(lid)} from={quoteattr(l.from_node)} to={quoteattr(l.to_node)} length="{l.length_m!r}" '
                     f'capacity="{l.capacity!r}" freespeed="{l.freespeed_mps!r}" permlanes="{lanes[lid]}" '
                     f'modes={quoteattr(",".join(l.modes))}/>\n')
        fh.write("</links>\n</network>\n")
    return True


def _netconvert(network: Path, net_out: Path, net=None, tag: str = "") -> None:
    exe = sumo_binary("netconvert")
    tmp = net_out.with_name(f".{net_out.name}.netconvert.xml")
    lanes_in = net_out.with_name(f".{net_out.name}.lanes.xml")
    source = lanes_in if net is not None and _lanes_network(net, lanes_in) else network
    # MATSim may turn around at any node; netconvert leaves out the turnarounds at
    # nodes that look like mere geometry (a link cut in two), and SUMO then rejects
    # the plans' routes that turn there
    cmd = [exe, "--matsim-files", str(source), "--matsim.keep-length", "true", "--no-turnarounds.geometry", "false",
           "--output-file", str(tmp),
           "--no-warnings", "true", "--xml-validation", "never"]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if res.returncode != 0 or not tmp.is_file():
            msg = " ".join((res.stderr or res.stdout or "").split())[-400:]
            raise SimulationError(f"{network}: netconvert failed (exit {res.returncode}): {msg}; check the network")
        data = tmp.read_bytes()
    finally:
        for t in (tmp, lanes_in):
            if t.exists():
                t.unlink()
    version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.splitlines()
    ver = version[0].strip() if version else "netconvert"
    scenario = f" (scenario {tag})" if tag else ""
    comment = (f"<!-- generated by dedp_sumo.importers.matsim_to_sumo from {_c(network.name)}{scenario} with {_c(ver)}: "
               f"options matsim-files={_c(network.name)} matsim.keep-length=true no-turnarounds.geometry=false"
               f"{', lanes from capacity at ' + format(LANE_CAPACITY_VPH, 'g') + ' veh/h' if source != network else ''} -->\n\n").encode()
    m = _HEADER.match(data)
    data = (m.group(1) + comment + data[m.end():]) if m else data
    with atomic_write(net_out, "wb") as fh:
        fh.write(data)


def _sumo_edges(net_file: Path) -> dict[str, tuple[str, str, float, int]]:
    """Non-internal edges of a SUMO net: id -> (from junction, to junction, lane 0 length, lanes)."""
    edges: dict[str, tuple[str, str, float]] = {}
    for ev, el in safexml.iter_elements(net_file):
        if ev != "end" or el.tag != "edge":
            continue
        if el.get("function") in (None, "normal", ""):
            lanes = [l for l in el if l.tag == "lane"]
            lane0 = next((l for l in lanes if l.get("index") == "0"), lanes[0] if lanes else None)
            length = float(lane0.get("length")) if lane0 is not None else float(el.get("length") or 0)
            edges[el.get("id")] = (el.get("from") or "", el.get("to") or "", length, max(len(lanes), 1))
        el.clear()
    return edges


def matsim_to_sumo(network: Path, plans: Path, out_dir: Path, name: str) -> Path:
    """Write ``<stem>.net.xml``, ``.rou.xml``, ``.idmap.json`` and ``.sumocfg`` into
    ``out_dir``; returns the ``.sumocfg`` path.  ``stem`` is :func:`safe_stem` of the
    scenario's ``name`` (SUMO splits a ``.sumocfg`` value at spaces and commas); the
    name itself is kept as a label in the files' header comments where it differs."""
    network, plans, out_dir = Path(network), Path(plans), Path(out_dir)
    stem = safe_stem(name)
    # where the stem is not the name itself, the name stays in the headers (bundled
    # conversions whose name is their stem keep their bytes)
    tag = label(name) if stem != name else ""
    net = read_network(network)
    raw = list(read_plans(plans, net))
    out_dir.mkdir(parents=True, exist_ok=True)
    net_file = out_dir / f"{stem}.net.xml"
    _netconvert(network, net_file, net, tag)
    edges = _sumo_edges(net_file)
    by_nodes: dict[tuple[str, str], list[str]] = {}
    for eid, (fr, to, *_) in edges.items():
        by_nodes.setdefault((fr, to), []).append(eid)
    idmap: dict[str, str] = {}
    for lid, l in net.links.items():
        if lid in edges and edges[lid][:2] == (l.from_node, l.to_node):
            idmap[lid] = lid
        elif len(by_nodes.get((l.from_node, l.to_node), [])) == 1:
            idmap[lid] = by_nodes[(l.from_node, l.to_node)][0]
    with atomic_write(out_dir / f"{stem}.idmap.json") as fh:
        fh.write(json.dumps(idmap, indent=1) + "\n")

    def edge(lid: str, pid: str) -> str:
        if lid not in idmap:
            raise DemandError(f"{plans} <person id='{pid}'>: link '{lid}' has no SUMO edge in {net_file.name}; check the network conversion")
        return idmap[lid]

    vehicles = []
    for order, p in enumerate(raw):
        first = p.activities[0]
        depart = first.end_s if first.end_s is not None else (first.dur_s if first.dur_s is not None else 0.0)
        route = [edge(first.link, p.id)]
        stops = []
        for i, leg in enumerate(p.legs):
            route += [edge(l, p.id) for l in leg.route]
            if i + 1 < len(p.activities) - 1:
                a = p.activities[i + 1]
                e = edge(a.link, p.id)
                if a.end_s is not None:
                    timing = f'until="{_fmt(a.end_s)}"'
                else:
                    timing = f'duration="{_fmt(a.dur_s if a.dur_s is not None else 0.0)}"'
                stops.append(f'        <stop lane={quoteattr(stop_lane(e, order, edges[e][3]))} {timing} actType={quoteattr(a.type)} parking="true"/>\n')
        dpos = edges[route[0]][2]
        vehicles.append((depart, order, (
            f'    <vehicle id={quoteattr(p.id)} type="car" depart="{_fmt(depart)}" departLane="best" '
            f'departPos="{_fmt(dpos)}" arrivalPos="max">\n'
            f'        <route edges={quoteattr(" ".join(route))}/>\n' + "".join(stops) + "    </vehicle>\n")))
    vehicles.sort(key=lambda v: (v[0], v[1]))
    scenario = f" (scenario {tag})" if tag else ""
    rou = out_dir / f"{stem}.rou.xml"
    with atomic_write(rou) as fh:
        fh.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        fh.write(f"<!-- generated by dedp_sumo.importers.matsim_to_sumo from {_c(plans.name)}{scenario}: one vehicle per person, "
                 "activities as parking stops; replay a sample factor f with the sumo option scale=1/f -->\n")
        fh.write("<routes>\n")
        fh.write('    <vType id="car" vClass="passenger"/>\n')
        for _, _, text in vehicles:
            fh.write(text)
        fh.write("</routes>\n")
    cfg = out_dir / f"{stem}.sumocfg"
    end = 24 * 3600.0 + END_MARGIN_S
    with atomic_write(cfg) as fh:
        fh.write(
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f"<!-- generated by dedp_sumo.importers.matsim_to_sumo{scenario}; replay a sample factor f with the option scale=1/f -->\n"
            "<configuration>\n"
            "    <input>\n"
            f'        <net-file value={quoteattr(net_file.name)}/>\n'
            f'        <route-files value={quoteattr(rou.name)}/>\n'
            "    </input>\n"
            "    <time>\n"
            '        <begin value="0"/>\n'
            f'        <end value="{end:.0f}"/>\n'
            "    </time>\n"
            "</configuration>\n"
        )
    return cfg

#!/usr/bin/env python3
"""Generate the SynthTown scenario (networks/synthtown/) from its published facts.

SynthTown (Yang, Liu & Dong 2019) is MATSim's *equil* network (15 nodes, 23 road
links) with one home facility at node 2 (the head of link 1), one work facility at
node 13 (the head of link 20) and 50 individuals; work is 8:00-16:00 and the
typical durations are home 16 h and work 8 h.  This script carries those facts
itself (no file is copied) and writes:

* ``network.xml``  MATSim network v1 (capperiod 1 h);
* ``plans.xml``    MATSim plans v4: 50 persons h(link 1) -> w(link 20) -> h(link 1),
  all on the node route 2 7 12 (links 6, 15, 20) out and 13 14 15 1 back; home
  ends between 06:00 and 09:00 and work between 15:30 and 16:30, spread
  deterministically per person, so the original schedule leaves room to improve
  (some arrive late, some wait for the opening, everyone shares one route);
* ``config.xml``   MATSim config with the SynthTown scoring;
* ``synthtown.net.xml``, ``synthtown.rou.xml``, ``synthtown.idmap.json``,
  ``synthtown.sumocfg``  the SUMO scenario made by
  :func:`dedp_sumo.importers.matsim_to_sumo.matsim_to_sumo`.

The output is deterministic: rerunning the script reproduces every file byte for
byte.  Congestion: import with ``--sample-factor 0.2`` (see the README there).

Usage: python tools/make_synthtown.py [--out networks/synthtown]
"""
from __future__ import annotations

import argparse
import hashlib
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

from dedp_sumo.atomic import atomic_write  # noqa: E402
from dedp_sumo.importers.matsim_to_sumo import matsim_to_sumo  # noqa: E402

SEED = 20190101
PERSONS = 50

#: equil nodes: id, x, y
NODES = [
    (1, -20000, 0), (2, -15000, 0), (3, -865, 5925), (4, -2498, 4331), (5, -3829, 3215),
    (6, -4698, 1711), (7, -5000, 0), (8, -4698, -1711), (9, -3829, -3215), (10, -2498, -4331),
    (11, -865, -5925), (12, 0, 0), (13, 5000, 0), (14, 5000, -10000), (15, -20000, -10000),
]

FREESPEED = 27.78  # m/s (100 km/h) on every link
PERMLANES = 1

#: equil links: id, from, to, length (m), capacity (veh/h)
LINKS = (
    [(1, 1, 2, 10000, 36000)]
    + [(i, 2, i + 1, 10000, 3600) for i in range(2, 11)]  # node 2 fans out to nodes 3..11
    + [(i, i - 8, 12, 5000, 1000) for i in range(11, 20)]  # nodes 3..11 merge at node 12
    + [(20, 12, 13, 10000, 36000), (21, 13, 14, 10000, 36000), (22, 14, 15, 35000, 36000), (23, 15, 1, 10000, 36000)]
)

HOME_LINK, WORK_LINK = 1, 20
HOME_XY, WORK_XY = (-15000, 0), (5000, 0)  # nodes 2 and 13, the heads of links 1 and 20
ROUTE_OUT, ROUTE_BACK = "2 7 12", "13 14 15 1"


def _u(tag: str, i: int) -> float:
    """A reproducible uniform number in [0, 1) (independent of Python's random)."""
    h = hashlib.sha256(f"synthtown:{SEED}:{tag}:{i}".encode()).digest()
    return int.from_bytes(h[:8], "big") / 2.0**64


def _hms(t: int) -> str:
    return f"{t // 3600:02d}:{t // 60 % 60:02d}:{t % 60:02d}"


def network_xml() -> str:
    out = [
        '<?xml version="1.0" encoding="utf-8"?>\n',
        '<!DOCTYPE network SYSTEM "http://www.matsim.org/files/dtd/network_v1.dtd">\n',
        "<!-- SynthTown: the MATSim equil network, written by tools/make_synthtown.py -->\n",
        '<network name="synthtown">\n',
        "   <nodes>\n",
    ]
    out += [f'      <node id="{n}" x="{x}" y="{y}"/>\n' for n, x, y in NODES]
    out += ["   </nodes>\n", '   <links capperiod="01:00:00">\n']
    out += [
        f'      <link id="{i}" from="{a}" to="{b}" length="{length:.2f}" capacity="{cap}" freespeed="{FREESPEED}" permlanes="{PERMLANES}" modes="car"/>\n'
        for i, a, b, length, cap in LINKS
    ]
    out += ["   </links>\n", "</network>\n"]
    return "".join(out)


def plans_xml() -> str:
    out = [
        '<?xml version="1.0" encoding="utf-8"?>\n',
        '<!DOCTYPE plans SYSTEM "http://www.matsim.org/files/dtd/plans_v4.dtd">\n',
        "<!-- SynthTown: 50 commuters, written by tools/make_synthtown.py -->\n",
        "<plans>\n",
    ]
    for i in range(1, PERSONS + 1):
        leave_home = 6 * 3600 + 60 * int(_u("home_end", i) * 181)  # 06:00 .. 09:00, whole minutes
        leave_work = 15 * 3600 + 1800 + 60 * int(_u("work_end", i) * 61)  # 15:30 .. 16:30
        hx, hy = HOME_XY
        wx, wy = WORK_XY
        out += [
            f'<person id="{i}">\n',
            '\t<plan selected="yes">\n',
            f'\t\t<act type="h" x="{hx}" y="{hy}" link="{HOME_LINK}" end_time="{_hms(leave_home)}"/>\n',
            f'\t\t<leg mode="car">\n\t\t\t<route>{ROUTE_OUT}</route>\n\t\t</leg>\n',
            f'\t\t<act type="w" x="{wx}" y="{wy}" link="{WORK_LINK}" end_time="{_hms(leave_work)}"/>\n',
            f'\t\t<leg mode="car">\n\t\t\t<route>{ROUTE_BACK}</route>\n\t\t</leg>\n',
            f'\t\t<act type="h" x="{hx}" y="{hy}" link="{HOME_LINK}"/>\n',
            "\t</plan>\n",
            "</person>\n",
        ]
    out.append("</plans>\n")
    return "".join(out)


def config_xml() -> str:
    return """<?xml version="1.0" ?>
<!DOCTYPE config SYSTEM "http://www.matsim.org/files/dtd/config_v2.dtd">
<!-- SynthTown scoring (work 8:00-16:00, typical durations home 16 h, work 8 h), written by tools/make_synthtown.py -->
<config>
	<module name="network">
		<param name="inputNetworkFile" value="network.xml" />
	</module>
	<module name="plans">
		<param name="inputPlansFile" value="plans.xml" />
	</module>
	<module name="qsim">
		<param name="startTime" value="00:00:00" />
		<param name="endTime" value="24:00:00" />
		<param name="timeStepSize" value="00:01:00" />
		<param name="flowCapacityFactor" value="0.2" />
		<param name="storageCapacityFactor" value="0.2" />
	</module>
	<module name="scoring">
		<parameterset type="scoringParameters">
			<param name="performing" value="+6" />
			<param name="lateArrival" value="-18" />
			<param name="earlyDeparture" value="-0" />
			<param name="waiting" value="-0" />
			<parameterset type="modeParams">
				<param name="mode" value="car" />
				<param name="marginalUtilityOfTraveling_util_hr" value="-6.0" />
			</parameterset>
			<parameterset type="activityParams">
				<param name="activityType" value="h" />
				<param name="priority" value="1" />
				<param name="typicalDuration" value="16:00:00" />
			</parameterset>
			<parameterset type="activityParams">
				<param name="activityType" value="w" />
				<param name="priority" value="1" />
				<param name="typicalDuration" value="08:00:00" />
				<param name="openingTime" value="07:00:00" />
				<param name="latestStartTime" value="08:00:00" />
				<param name="earliestEndTime" value="16:00:00" />
				<param name="closingTime" value="18:00:00" />
			</parameterset>
		</parameterset>
	</module>
</config>
"""


def generate(out: Path) -> list[Path]:
    """Write the scenario into ``out``; returns the files written."""
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for name, text in (("network.xml", network_xml()), ("plans.xml", plans_xml()), ("config.xml", config_xml())):
        with atomic_write(out / name) as fh:
            fh.write(text)
        files.append(out / name)
    matsim_to_sumo(out / "network.xml", out / "plans.xml", out, "synthtown")
    files += [out / f"synthtown{ext}" for ext in (".net.xml", ".rou.xml", ".idmap.json", ".sumocfg")]
    return files


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=REPO / "networks" / "synthtown", help="output folder (default networks/synthtown)")
    args = ap.parse_args(argv)
    for f in generate(args.out):
        print(f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

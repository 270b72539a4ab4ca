#!/usr/bin/env python3
"""Generate the congested 4x4 signalised grid scenario in ``networks/grid/``.

    python tools/make_grid.py [--out networks/grid] [--check]

Everything is seeded (netgenerate ``--seed``, randomTrips ``--seed``) and the
"generated on <date>" header comments SUMO writes are stripped, so a rerun gives
byte-identical files.  ``--check`` runs ``sumo`` on the result and prints the trip
statistics quoted in ``networks/grid/README.md``.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET  # only for SUMO's own statistics output
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: grid layout: 4x4 signalised junctions, 200 m blocks, 200 m approach edges from
#: the 16 dead-end fringe nodes, two lanes per direction (tls.guess needs them).
NET_ARGS = [
    "--grid", "--grid.number", "4", "--grid.length", "200", "--grid.attach-length", "200",
    "--default.lanenumber", "2", "--default.speed", "13.89", "--tls.guess", "true",
    "--no-turnarounds", "true", "--seed", "1",
]
BEGIN_S, END_S = 0, 3600
#: one trip every PERIOD_S seconds over [BEGIN_S, END_S), mostly fringe to fringe
PERIOD_S = 0.5
TRIP_ARGS = ["--seed", "42", "--fringe-factor", "20", "--min-distance", "400",
             "--trip-attributes", 'departLane="best" departSpeed="max"']
#: sumo keeps running past END_S until everybody arrived, at most this long
DRAIN_S = 1800

_HEADER = re.compile(rb"<!-- generated on .*?-->\s*", re.S)


def sumo_home() -> Path:
    """SUMO_HOME from the environment, else from the eclipse-sumo wheel."""
    env = os.environ.get("SUMO_HOME")
    if env and (Path(env) / "bin").is_dir():
        return Path(env)
    import sumo  # eclipse-sumo wheel

    return Path(sumo.SUMO_HOME)


def sumo_binary(name: str) -> str:
    exe = sumo_home() / "bin" / name
    if exe.is_file():
        return str(exe)
    found = shutil.which(name)
    if not found:
        raise SystemExit(f"{name}: SUMO binary not found (set SUMO_HOME)")
    return found


def _env() -> dict:
    return {**os.environ, "SUMO_HOME": str(sumo_home())}


def strip_header(path: Path) -> None:
    """Drop SUMO's "generated on <date>" comment so reruns are byte-identical."""
    data = path.read_bytes()
    path.write_bytes(_HEADER.sub(b"", data, count=1))


def netgenerate(out: Path, args: list[str]) -> None:
    subprocess.run([sumo_binary("netgenerate"), *args, "-o", out.name, "--no-warnings", "true"],
                   cwd=out.parent, env=_env(), check=True, stdout=subprocess.DEVNULL)
    strip_header(out)


def random_trips(net: Path, out: Path, *, begin: float, end: float, period: float, args: list[str]) -> None:
    script = sumo_home() / "tools" / "randomTrips.py"
    subprocess.run([sys.executable, str(script), "-n", net.name, "-o", out.name, "-b", str(begin), "-e", str(end),
                    "-p", str(period), *args], cwd=out.parent, env=_env(), check=True, stdout=subprocess.DEVNULL)
    strip_header(out)


SUMOCFG = """<?xml version="1.0" encoding="UTF-8"?>
<sumoConfiguration>
    <input>
        <net-file value="grid.net.xml"/>
        <route-files value="grid.rou.xml"/>
    </input>
    <time>
        <begin value="{begin}"/>
        <end value="{end}"/>
    </time>
</sumoConfiguration>
"""


def make_grid(out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    net = out_dir / "grid.net.xml"
    netgenerate(net, NET_ARGS)
    random_trips(net, out_dir / "grid.rou.xml", begin=BEGIN_S, end=END_S, period=PERIOD_S, args=TRIP_ARGS)
    (out_dir / "grid.sumocfg").write_text(SUMOCFG.format(begin=BEGIN_S, end=END_S))
    for junk in ("routes.rou.xml", "routes.rou.alt.xml", "grid.rou.alt.xml"):  # randomTrips' side outputs
        (out_dir / junk).unlink(missing_ok=True)


def check(out_dir: Path) -> dict:
    """Run sumo until END_S + DRAIN_S and return the tripinfo statistics."""
    with tempfile.TemporaryDirectory() as tmp:
        stats = Path(tmp) / "stats.xml"
        trips = Path(tmp) / "tripinfo.xml"
        subprocess.run([sumo_binary("sumo"), "-c", str(out_dir / "grid.sumocfg"), "--end", str(END_S + DRAIN_S),
                        "--no-step-log", "--no-warnings", "--duration-log.disable", "--statistic-output", str(stats),
                        "--tripinfo-output", str(trips)], env=_env(), check=True, stdout=subprocess.DEVNULL)
        root = ET.parse(stats).getroot()
        veh = root.find("vehicles").attrib
        ts = root.find("vehicleTripStatistics").attrib
        late = 0
        arrived_by_end = 0
        for t in ET.parse(trips).getroot().iter("tripinfo"):
            if float(t.get("arrival")) <= END_S + 900:
                arrived_by_end += 1
            else:
                late += 1
        loaded = int(veh["loaded"])
        return {
            "loaded": loaded,
            "inserted": int(veh["inserted"]),
            "arrived": int(ts["count"]),
            "arrived_within_end_plus_15min": arrived_by_end,
            "mean_travel_time_s": float(ts["duration"]),
            "mean_time_loss_s": float(ts["timeLoss"]),
            "mean_depart_delay_s": float(ts["departDelay"]),
            "mean_route_length_m": float(ts["routeLength"]),
            "teleports": int(root.find("teleports").get("total", "0")),
        }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "networks" / "grid")
    ap.add_argument("--check", action="store_true", help="run sumo and print trip statistics")
    a = ap.parse_args(argv)
    make_grid(a.out)
    if a.check:
        import json

        print(json.dumps(check(a.out), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

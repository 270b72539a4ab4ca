#!/usr/bin/env python3
"""The model's fidelity on SUMO's own OSM-derived example scenarios with traffic lights.

    python tools/bench_osm.py --out benchmarks/osm.json [--work runs/bench/osm] [--runs 3]

Scenarios from ``$SUMO_HOME/tools/game``, as shipped, except that the DRT city's demand
(bus rides) is replaced by an hour of passenger trips from ``randomTrips.py`` (seed 7):

* ``drt_city``: an OSM city net with 15 actuated signals, 2,400 trips without routes;
* ``fkk_in``: Ingolstadt (OSM), 2 signals, 3 minutes;
* ``A10KW``: an OSM motorway junction, 2 signals whose programs never switch, half an hour.

Each is imported with the defaults (``--step auto``, cells, SUMO's routes for trips),
evaluated with its own programs (``optimize --epochs 0 --confirm-runs 0``) and replayed
with ``validate --baselines ''`` on seeds 0..RUNS-1.  Each step is skipped when its
output is already in WORK.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchinfo import ROOT, run_cli, write_result  # noqa: E402

sys.path.insert(0, str(ROOT))
from dedp_sumo.baselines.sumo_tools import sumo_home, tool_env  # noqa: E402

GAME = sumo_home() / "tools" / "game"


def drt_city(work: Path) -> Path:
    """The DRT scenario's OSM net with an hour of passenger trips (a name with a space)."""
    d = work / "drt city"
    cfg = d / "drt city.sumocfg"
    if cfg.is_file():
        return cfg
    d.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, str(sumo_home() / "tools" / "randomTrips.py"), "-n", str(GAME / "DRT" / "osm.net.xml"),
                    "-o", str(d / "trips.xml"), "-e", "3600", "-p", "1.5", "--seed", "7", "--vehicle-class", "passenger",
                    "--fringe-factor", "5", "--min-distance", "300"], check=True, env=tool_env(), cwd=d,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cfg.write_text(f'<configuration><input><net-file value="{GAME / "DRT" / "osm.net.xml"}"/>'
                   '<route-files value="trips.xml"/></input><time><begin value="0"/><end value="3600"/></time></configuration>\n')
    return cfg


SCENARIOS = {"drt_city": drt_city, "fkk_in": lambda work: GAME / "fkk_in.sumocfg", "A10KW": lambda work: GAME / "A10KW.sumocfg"}


def one(work: Path, name: str, runs: int) -> dict:
    cfg = SCENARIOS[name](work)
    base = work / name
    base.mkdir(parents=True, exist_ok=True)
    model, run, rep = base / "model.json.gz", base / "run", base / "report"
    walls = {}
    if not model.is_file():
        walls["import_s"] = run_cli(["import-network", str(cfg), "--step", "auto", "--json", "-o", str(model)], base / "import.log")
    if not (run / "prediction.csv").is_file():
        walls["optimize_s"] = run_cli(["optimize", str(model), "--epochs", "0", "--confirm-runs", "0", "--no-progress", "-o", str(run)],
                                      base / "optimize.log")
    if not (rep / "report.json").is_file():
        walls["validate_s"] = run_cli(["validate", str(run), "--baselines", "", "--runs", str(runs), "--no-progress", "-o", str(rep)],
                                      base / "validate.log")
    summary = json.loads((base / "import.log").read_text().splitlines()[0])
    r = json.loads((rep / "report.json").read_text())
    fid, dedp = r["fidelity"], r["policies"].get("dedp", {})
    pick = lambda d: {k: d.get(k) for k in ("r2", "mae")}
    return {"scenario": str(cfg.relative_to(work) if cfg.is_relative_to(work) else cfg.relative_to(sumo_home())),
            "road_links": summary["road_links"], "cells": summary["cells"], "signals": summary["signals"],
            "agents": summary["agents"], "driven_routes": summary["driven_routes"], "step_s": summary["step_s"],
            "fidelity": {"overall": pick(fid), "link": pick(fid.get("link", {}))}, "delay_s": fid.get("delay_s"),
            "sumo": {k: dedp.get(k) for k in ("delay_s", "teleports")}, "wall_s": walls}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "bench" / "osm")
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args(argv)
    results = {}
    for name in SCENARIOS:
        results[name] = one(a.work, name, a.runs)
        print(name, json.dumps(results[name]["fidelity"]), flush=True)
    write_result(a.out, {"figure": "fidelity on SUMO's OSM-derived example scenarios, their own programs", "runs": a.runs,
                         "results": results})
    return 0


if __name__ == "__main__":
    sys.exit(main())

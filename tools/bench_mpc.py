#!/usr/bin/env python3
"""``dedp_mpc`` against SUMO's controllers and max-pressure, on the bundled grid and on
SUMO's example scenarios with traffic lights and trips-only demand.

    python tools/bench_mpc.py --out benchmarks/mpc.json [--work runs/bench/mpc] [--runs 5] [--scenarios grid,cross]

Scenarios: the bundled ``grid``; from ``$SUMO_HOME/tools/game`` as shipped, ``cross``
(one junction), ``corridor`` (three lights in a row), ``fkk_in`` (Ingolstadt, OSM) and
``square`` (12 lights), whose own programs never switch (they are games: the player
switches the lights); and ``drt_city`` (an OSM city with 15 actuated lights, an hour of
``randomTrips.py`` trips; tools/bench_osm.py); and ``A10KW`` (an OSM motorway junction
whose 2 lights never switch, half an hour).  Each is imported with the defaults
but ``--step auto``, evaluated with its own programs (``optimize --epochs 0
--confirm-runs 0``), and replayed by ``validate`` with ``original``, ``webster``
(``tlsCycleAdaptation.py``), ``actuated``, ``delay_based``, ``max_pressure``, ``dedp``
(what optimize wrote: the programs, or the Webster plans that replace programs that
never switch) and ``dedp_mpc`` on seeds 0..RUNS-1.  Steps whose output is in WORK
are skipped.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_osm import GAME, drt_city  # noqa: E402
from benchinfo import ROOT, run_cli, write_result  # noqa: E402

sys.path.insert(0, str(ROOT))

SCENARIOS = {"grid": lambda work: ROOT / "networks" / "grid" / "grid.sumocfg",
             "cross": lambda work: GAME / "cross.sumocfg", "corridor": lambda work: GAME / "corridor.sumocfg",
             "fkk_in": lambda work: GAME / "fkk_in.sumocfg", "square": lambda work: GAME / "square.sumocfg",
             "drt_city": drt_city, "A10KW": lambda work: GAME / "A10KW.sumocfg"}
BASELINES = ("original", "webster", "actuated", "delay_based", "max_pressure")


def one(work: Path, name: str, runs: int) -> dict:
    from dedp_sumo.commands.validate import validate
    from dedp_sumo.replay import mpc
    from dedp_sumo.rundir import RunDir

    cfg = SCENARIOS[name](work)
    base = work / name
    base.mkdir(parents=True, exist_ok=True)
    model, run, rep = base / "model.json.gz", base / "run", base / "report"
    if not model.is_file():
        run_cli(["import-network", str(cfg), "--step", "auto", "--json", "-o", str(model)], base / "import.log")
    if not (run / "prediction.csv").is_file():
        run_cli(["optimize", str(model), "--epochs", "0", "--confirm-runs", "0", "--no-progress", "-o", str(run)],
                base / "optimize.log")
    if not (rep / "report.json").is_file():
        info = RunDir(run).load()
        validate(run, rep, runs=runs, baselines=BASELINES, workers=2, progress=False,
                 extra_plans=[mpc.prepare(info)])
    summary = json.loads((base / "import.log").read_text().splitlines()[0])
    r = json.loads((rep / "report.json").read_text())
    pol = {}
    for p, d in r["policies"].items():
        pol[p] = {k: d.get(k) for k in ("delay_s", "travel_time_s", "arrived", "teleports", "runs_ok")}
        pol[p]["delay_s_interval95"] = d.get("interval95", {}).get("delay_s")
        if d.get("decision_ms"):
            pol[p]["decision_ms"] = d["decision_ms"]
    # paired by seed: on how many seeds dedp_mpc's delay is below each other policy's
    by: dict[str, dict[int, float]] = {}
    for x in r["per_run"]:
        if x["ok"]:
            by.setdefault(x["policy"], {})[x["seed"]] = x["metrics"]["delay_s"]
    ours = by.get("dedp_mpc", {})
    lower = {p: sum(ours[s] < d[s] for s in ours if s in d) for p, d in by.items() if p != "dedp_mpc"}
    fid = r["fidelity"]
    link = fid.get("link", {})
    return {"scenario": str(cfg), "signals": summary["signals"], "agents": summary["agents"], "step_s": summary["step_s"],
            "seeds": r.get("seeds"), "policies": pol, "seeds_dedp_mpc_lower": lower,
            "fidelity": {"link_r2": link.get("r2"), "link_ceiling_r2": link["ceiling_r2"] if "ceiling_r2" in link else link_ceiling(run, rep),
                         "delay_s": fid.get("delay_s")}}


def link_ceiling(run: Path, rep: Path) -> float | None:
    """The road links' ceiling_r2 (replay/fidelity.py) from a report's dedp runs, for
    reports validate wrote before it recorded one."""
    import numpy as np

    from dedp_sumo.replay.fidelity import fidelity, read_prediction
    from dedp_sumo.rundir import RunDir

    model = RunDir(run).load().model
    runs, ids, times = [], None, None
    for f in sorted((rep / "runs" / "dedp").glob("seed*/counts.npz")):
        with np.load(f) as z:
            runs.append(z["counts"].astype(float))
            ids, times = [str(x) for x in z["locations"]], z["times"]
    if len(runs) < 2:
        return None
    p_times, p_ids, pred = read_prediction(run / "prediction.csv")
    R = np.stack(runs) * model.sample_factor
    fid = fidelity(p_times, p_ids, pred, times, ids, R.mean(0), {l.id: l.kind for l in model.locations}, runs=R)
    return fid.get("link", {}).get("ceiling_r2")


def scenario_args(description: str) -> argparse.ArgumentParser:
    """--out, --work (shared with tools/bench_never_worse.py), --runs and --scenarios."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "bench" / "mpc")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--scenarios", default=",".join(SCENARIOS))
    return ap


def main(argv=None) -> int:
    a = scenario_args(__doc__.splitlines()[0]).parse_args(argv)
    results = {}
    for name in a.scenarios.split(","):
        results[name] = one(a.work, name, a.runs)
        print(name, json.dumps({p: d["delay_s"] and round(d["delay_s"], 1) for p, d in results[name]["policies"].items()}),
              flush=True)
    write_result(a.out, {"figure": "mean delay per vehicle (s) in SUMO: dedp_mpc against the scenarios' programs and "
                                   "SUMO's controllers", "runs": a.runs, "results": results})
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The paths the model's trips take against those SUMO drives, and what it does to fidelity.

    python tools/bench_paths.py --out benchmarks/paths.json [--work runs/bench/paths] [--runs 5]

On the bundled grid (7,200 trips without routes, which SUMO routes at insertion on its
live travel times):

* **paths:** SUMO drives the scenario on validate's seeds 0..RUNS-1 (``--vehroute-output``).
  For each seed, the share of trips whose model path is the one SUMO drove, with the
  importer's free-flow paths (``--trip-routing free-flow``) and with the routes SUMO
  drove when the scenario was imported (``--trip-routing sumo``, the scenario's own
  seed), and between two seeds of SUMO itself: the most any static path can match.
* **fidelity:** for each routing and signal timing (``optimize --epochs 0
  --signal-timing share|cycle``), ``validate --baselines ''`` on the same seeds: the
  road links' R^2 (per location and 10 s step, and of each link's mean count) and the
  model's delay against SUMO's.

With ``--steps 20,15,10,5`` it measures instead the fidelity of the defaults (SUMO's
routes, ``--signal-timing auto``) at each model step, into ``by_step``.

Each import, optimize and validate is skipped when its output is already in WORK.
"""
from __future__ import annotations

import argparse
import itertools
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchinfo import ROOT, run_cli, write_result  # noqa: E402

sys.path.insert(0, str(ROOT))

SCENARIO = "networks/grid/grid.sumocfg"
ROUTINGS = ("free-flow", "sumo")
TIMINGS = ("share", "cycle")


def sumo_paths(seed: int) -> dict[str, tuple[str, ...]]:
    """The route of every vehicle SUMO drives on ``seed`` (the replay's options)."""
    from dedp_sumo.baselines.sumo_tools import run_tool
    from dedp_sumo.importers.sumo import resolve_scenario
    from dedp_sumo.importers.sumo_routing import read_vehroutes, routing_command

    sc = resolve_scenario(ROOT / SCENARIO)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "vehroutes.xml"
        cmd = routing_command(sc, sc.begin_s or 0.0, sc.end_s, out, Path(tmp) / "sumo.log") + ["--seed", str(seed)]
        run_tool("sumo", cmd, cwd=sc.net.parent, input_file=sc.config, timeout_s=600, log_path=Path(tmp) / "run.log",
                 fix="check the scenario")
        return read_vehroutes(out)


def model_paths(model: Path) -> dict[str, tuple[str, ...]]:
    from dedp_sumo.model.io import load_model

    m = load_model(model)
    ids = [l.source_id for l in m.locations]
    return {ag.id: tuple(ids[i] for i in ag.legs[0].route) for ag in m.agents if ag.legs}


def agreement(a: dict, b: dict) -> float:
    both = [v for v in a if v in b]
    return sum(a[v] == b[v] for v in both) / len(both) if both else float("nan")


def link_means_r2(run: Path, report: Path) -> float | None:
    """R^2 of each road link's mean count over the horizon (where the traffic goes, not when)."""
    import glob

    import numpy as np

    from dedp_sumo.replay.fidelity import r2_mae, read_prediction

    _, ids, pred = read_prediction(run / "prediction.csv")
    runs = [np.load(f, allow_pickle=False) for f in sorted(glob.glob(str(report / "runs" / "dedp" / "seed*" / "counts.npz")))]
    if not runs:
        return None
    locs = list(runs[0]["locations"])
    meas = np.mean([r["counts"] for r in runs], axis=0)[: len(pred)]
    sf = json.loads((run / "run.json").read_text()).get("sample_factor", 1.0) or 1.0
    cols = [(i, locs.index(l)) for i, l in enumerate(ids) if l.startswith("link:") and l in locs]
    p = pred[:, [c[0] for c in cols]].mean(0)
    m = meas[:, [c[1] for c in cols]].mean(0) * sf
    return r2_mae(m, p)["r2"]


def fidelity(work: Path, routing: str, timing: str, runs: int, step: str = "10") -> dict:
    base = work / (f"{routing}-{timing}" if step == "10" else f"step{step}")
    base.mkdir(parents=True, exist_ok=True)
    model = work / (f"{routing}.json.gz" if step == "10" else f"step{step}.json.gz")
    run, rep = base / "run", base / "report"
    walls = {}
    if not model.is_file():
        walls["import_s"] = run_cli(["import-network", SCENARIO, "--step", step, "--trip-routing", routing, "-o", str(model)],
                                    base / "import.log")
    if not (run / "prediction.csv").is_file():
        walls["optimize_s"] = run_cli(["optimize", str(model), "--epochs", "0", "--signal-timing", timing, "--confirm-runs", "0",
                                       "-o", str(run)], base / "optimize.log")
    if not (rep / "report.json").is_file():
        walls["validate_s"] = run_cli(["validate", str(run), "--baselines", "", "--runs", str(runs), "-o", str(rep)],
                                      base / "validate.log")
    fid = json.loads((rep / "report.json").read_text())["fidelity"]
    return {"link_r2": fid["link"]["r2"], "link_mae": fid["link"]["mae"], "link_mean_r2": link_means_r2(run, rep),
            "overall_r2": fid["r2"], "delay_s": fid.get("delay_s"), "wall_s": walls}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "bench" / "paths")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--steps", default="", help="comma list of model steps (s): fidelity of the defaults at each")
    a = ap.parse_args(argv)
    a.work.mkdir(parents=True, exist_ok=True)
    if a.steps:
        by_step = {s: fidelity(a.work, "sumo", "auto", a.runs, s) for s in a.steps.split(",")}
        print(json.dumps(by_step), flush=True)
        write_result(a.out, {"figure": "link fidelity of the bundled grid's own programs by model step", "scenario": SCENARIO,
                             "seeds": list(range(a.runs)), "by_step": by_step})
        return 0
    fid = {f"{r}, {t} timing": fidelity(a.work, r, t, a.runs) for r in ROUTINGS for t in TIMINGS}
    print(json.dumps(fid), flush=True)
    driven = {s: sumo_paths(s) for s in range(a.runs)}
    model = {r: model_paths(a.work / f"{r}.json.gz") for r in ROUTINGS}
    shares = {r: [agreement(model[r], driven[s]) for s in range(a.runs)] for r in ROUTINGS}
    pairs = [agreement(driven[s], driven[t]) for s, t in itertools.combinations(range(a.runs), 2)]
    paths = {"trips": len(model["sumo"]),
             "model_equals_sumo": {r: {"per_seed": v, "mean": sum(v) / len(v)} for r, v in shares.items()},
             "sumo_seed_pairs": {"per_pair": pairs, "mean": sum(pairs) / len(pairs) if pairs else None}}
    print(json.dumps(paths), flush=True)
    write_result(a.out, {"figure": "model paths against SUMO's driven paths, and link fidelity, on the bundled grid",
                         "scenario": SCENARIO, "seeds": list(range(a.runs)), "paths": paths, "fidelity": fid})
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The model's fidelity against SUMO with links as cells and as memoryless locations.

    python tools/bench_cells.py --out benchmarks/cells.json [--work runs/bench/cells] [--runs 5]
        [--scenarios synthtown,grid]

For each scenario and variant (``import-network --road-model cells|memoryless``, and on
the grid ``optimize --signal-timing share|cycle``): import, ``optimize`` (SynthTown: its
defaults; the grid: ``--epochs 0``, the scenario's own programs), and ``validate
--baselines ''`` on seeds 0..RUNS-1, which replays the ``dedp`` policy and compares the
model's prediction with SUMO's counts.  Each step is skipped when its output is already
in WORK, so an interrupted run resumes.

Writes per scenario and road model: the fidelity (R^2 and MAE overall, for the road
links and for the facilities), SUMO's delay and score under ``dedp`` beside the model's
value, the model's size (locations, kernel entries per step) and the wall times.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchinfo import ROOT, run_cli, write_result  # noqa: E402

sys.path.insert(0, str(ROOT))

ST = ["networks/synthtown/network.xml", "--plans", "networks/synthtown/plans.xml", "--sample-factor", "0.2"]
GRID = ["networks/grid/grid.sumocfg", "--step", "10"]
#: scenario -> variant -> (import-network arguments, optimize arguments)
SCENARIOS = {
    "synthtown": {
        "memoryless": (ST + ["--road-model", "memoryless"], []),
        "cells": (ST, []),
    },
    "grid": {
        "memoryless": (GRID + ["--road-model", "memoryless"], ["--epochs", "0"]),
        "cells": (GRID, ["--epochs", "0"]),
        "memoryless, cycle timing": (GRID + ["--road-model", "memoryless"], ["--epochs", "0", "--signal-timing", "cycle"]),
        "cells, cycle timing": (GRID, ["--epochs", "0", "--signal-timing", "cycle"]),
    },
}


def model_summary(model: Path) -> str:
    from dedp_sumo.model.io import load_model

    return json.dumps(load_model(model).summary())


def one(work: Path, scenario: str, variant: str, runs: int) -> dict:
    imp, opt = SCENARIOS[scenario][variant]
    base = work / f"{scenario}-{variant.replace(', ', '-').replace(' ', '_')}"
    base.mkdir(parents=True, exist_ok=True)
    model, run, rep = base / "model.json.gz", base / "run", base / "report"
    walls = {}
    if not model.is_file():
        walls["import_s"] = run_cli(["import-network", *imp, "-o", str(model)], base / "import.log")
    if not (run / "prediction.csv").is_file():
        walls["optimize_s"] = run_cli(["optimize", str(model), *opt, "-o", str(run)], base / "optimize.log")
    if not (rep / "report.json").is_file():
        walls["validate_s"] = run_cli(["validate", str(run), "--baselines", "", "--runs", str(runs), "-o", str(rep)],
                                   base / "validate.log")
    r = json.loads((rep / "report.json").read_text())
    summary = json.loads(model_summary(model))
    fid = r["fidelity"]
    dedp = r["policies"]["dedp"]
    run_doc = json.loads((run / "run.json").read_text())
    pick = lambda d: {k: d.get(k) for k in ("r2", "mae")}
    return {
        "fidelity": {"overall": pick(fid), "link": pick(fid.get("link", {})), "facility": pick(fid.get("facility", {}))},
        "sumo": {k: dedp.get(k) for k in ("delay_s", "score", "travel_time_s", "teleports")},
        "model_value_per_agent": r.get("model_value_per_agent"),
        "delay_s": fid.get("delay_s"),
        "import": imp, "optimize": opt,
        "epochs": run_doc.get("epochs"),
        "road_links": summary["road_links"],
        "cells": summary["cells"],
        "wall_s": walls,
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "bench" / "cells")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--scenarios", default=",".join(SCENARIOS))
    a = ap.parse_args(argv)
    results = {}
    for sc in a.scenarios.split(","):
        results[sc] = {v: one(a.work, sc, v, a.runs) for v in SCENARIOS[sc]}
        print(sc, json.dumps({k: v["fidelity"] for k, v in results[sc].items()}), flush=True)
    write_result(a.out, {"figure": "fidelity against SUMO by road model", "runs": a.runs, "results": results})
    return 0


if __name__ == "__main__":
    sys.exit(main())

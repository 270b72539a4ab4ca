#!/usr/bin/env python3
"""Is what ``optimize`` writes never worse in SUMO than the scenario's own programs?

    python tools/bench_never_worse.py --out benchmarks/never_worse.json [--work runs/bench/mpc] [--runs 5]
        [--scenarios grid,cross,corridor,fkk_in,square,A10KW,drt_city] [--controls signals]

The scenarios and their models are ``tools/bench_mpc.py``'s (the same work folder, so
its imports are reused).  Each is optimized with the defaults (``--controls signals``
until converged, ``--confirm-runs 3``: SUMO's last word), and ``validate`` replays the
scenario's own programs (``original``) and what optimize wrote (``dedp``) on seeds
0..RUNS-1, apart from the confirmation's seeds.  Recorded per scenario: the
confirmation's decision and figures, the fallback, and both policies' delay per vehicle
with the per-seed pairs.  Steps whose output is in WORK are skipped.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_mpc import SCENARIOS, scenario_args  # noqa: E402
from benchinfo import ROOT, run_cli, write_result  # noqa: E402

sys.path.insert(0, str(ROOT))


def one(work: Path, name: str, runs: int, controls: str) -> dict:
    from dedp_sumo.commands.validate import validate

    cfg = SCENARIOS[name](work)
    base = work / name
    base.mkdir(parents=True, exist_ok=True)
    model = base / "model.json.gz"
    tag = controls.replace(",", "_")
    run, rep = base / f"learned_{tag}", base / f"learned_{tag}_report"
    if not model.is_file():
        run_cli(["import-network", str(cfg), "--step", "auto", "--json", "-o", str(model)], base / "import.log")
    if not (run / "run.json").is_file():
        run_cli(["optimize", str(model), "--controls", controls, "--no-progress", "-o", str(run)],
                base / f"optimize_{tag}.log")
    if not (rep / "report.json").is_file():
        validate(run, rep, runs=runs, baselines=("original",), workers=2, progress=False)
    meta = json.loads((run / "run.json").read_text())
    r = json.loads((rep / "report.json").read_text())
    by: dict[str, dict[int, float]] = {}
    for x in r["per_run"]:
        if x["ok"]:
            by.setdefault(x["policy"], {})[x["seed"]] = x["metrics"]["delay_s"]
    own, ours = by.get("original", {}), by.get("dedp", {})
    pol = {p: {"delay_s": d.get("delay_s"), "delay_s_interval95": d.get("interval95", {}).get("delay_s"),
               "runs_ok": d.get("runs_ok")} for p, d in r["policies"].items()}
    confirm = meta.get("confirm") or {}
    return {"scenario": str(cfg), "controls": controls, "epochs": meta.get("epochs"),
            "fallback": (meta.get("fallback") or {}).get("fallen_back"),
            "confirm": {k: confirm.get(k) for k in ("decision", "reason", "seeds", "learned", "programs") if k in confirm},
            "policies": pol, "per_seed_delay_s": {"original": own, "dedp": ours},
            "dedp_not_worse_on_mean": bool(ours and own and sum(ours.values()) / len(ours) <= sum(own.values()) / len(own)),
            "fidelity_link_r2": r["fidelity"].get("link", {}).get("r2")}


def main(argv=None) -> int:
    ap = scenario_args(__doc__.splitlines()[0])
    ap.add_argument("--controls", default="signals")
    a = ap.parse_args(argv)
    results = {}
    for name in a.scenarios.split(","):
        results[name] = one(a.work, name, a.runs, a.controls)
        d = results[name]
        print(name, d["confirm"].get("decision"), {p: v["delay_s"] and round(v["delay_s"], 1) for p, v in d["policies"].items()},
              flush=True)
    write_result(a.out, {"figure": "mean delay per vehicle (s) in SUMO: what optimize writes (dedp, with SUMO's "
                                   "confirmation) against the scenario's own programs (original)", "runs": a.runs,
                         "results": results})
    return 0


if __name__ == "__main__":
    sys.exit(main())

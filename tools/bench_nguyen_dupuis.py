#!/usr/bin/env python3
"""Baseline figures on the bundled Nguyen-Dupuis scenario, and what ``optimize`` does there today.

    python tools/bench_nguyen_dupuis.py --out benchmarks/nguyen_dupuis.json [--work runs/bench/nguyen_dupuis]
        [--runs 5] [--workers 2] [--epochs N] [--epochs-any N] [--runs-dedp N]

Steps, each skipped when its output is already in WORK (so an interrupted run resumes,
and the steps can be run in separate processes):

1. ``import-network networks/nguyen_dupuis/nguyen_dupuis.sumocfg`` twice, with
   ``--route-choice destination`` and ``any`` (``nd-CHOICE.json.gz``);
2. the baselines ``original``, ``shortest_path`` and ``due`` replayed in SUMO on seeds
   0..N-1 by validate's own machinery (``baselines/report.json``; the duaIterate
   routes are cached under ``baselines/work``);
3. ``optimize --controls routes`` on each model (departures stay the trips' own;
   ``optimize-CHOICE``);
4. ``validate --baselines ''`` of each run on seeds 0..M-1 (``validate-CHOICE``): the
   ``dedp`` policy and the fidelity report.

Writes per policy the mean travel time, delay (timeLoss + departDelay) and teleports
over the seeds with 95% intervals, each run's fidelity (R^2, MAE) and the model's own
prediction of the mean trip time beside SUMO's, the optimizer's epochs, value and
fallbacks, the engine's size, wall times, machine and commit.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchinfo import ROOT, commit, cpu_name, run_cli  # noqa: E402

sys.path.insert(0, str(ROOT))
from dedp_sumo.atomic import atomic_write  # noqa: E402

SCENARIO = ROOT / "networks" / "nguyen_dupuis" / "nguyen_dupuis.sumocfg"
BASELINES = ("original", "shortest_path", "due")
CHOICES = ("destination", "any")
KEYS = ("travel_time_s", "delay_s", "teleports", "arrived", "never_inserted", "time_loss_s", "depart_delay_s")


def baselines(work: Path, runs: int, workers: int) -> dict:
    """The route baselines on seeds 0..runs-1, as validate replays them."""
    from dedp_sumo.baselines.registry import make_plan
    from dedp_sumo.model.io import load_model
    from dedp_sumo.replay import report as rep
    from dedp_sumo.replay.backends import run_all
    from dedp_sumo.replay.plan import RunSpec
    from dedp_sumo.replay.scenario import scenario_for_model

    model_file = work / "nd-destination.json.gz"
    model = load_model(model_file)
    folder = work / "baselines"
    scenario = scenario_for_model(model, model_file, folder / "work")
    t0 = time.time()
    plans = [make_plan(n, scenario, folder / "work" / "baselines" / n) for n in BASELINES]
    prepared = time.time() - t0
    specs = [RunSpec(scenario, p, s, (folder / "runs" / p.policy / f"seed{s}").resolve(), 3600.0, model)
             for p in plans for s in range(runs)]
    results = run_all(specs, workers, progress=False)
    return {"policies": rep.policy_table(results, BASELINES, {p.policy: p.notes for p in plans}),
            "seeds": list(range(runs)), "prepare_s": round(prepared, 1), "wall_s": round(time.time() - t0, 1),
            "per_run": [{"policy": r.policy, "seed": r.seed, "ok": r.ok, "reason": r.reason, "wall_s": r.wall_s,
                         "metrics": r.metrics} for r in results]}


def predicted_trip_s(model_file: Path, prediction: Path) -> float:
    """The model's mean time on the roads per agent under the learned policy: the
    expected count on links summed over steps (Little's law), divided by the agents."""
    import numpy as np

    from dedp_sumo.model.io import load_model
    from dedp_sumo.replay.fidelity import read_prediction

    model = load_model(model_file)
    _, ids, pred = read_prediction(prediction)
    links = [j for j, i in enumerate(ids) if i.startswith("link:")]
    return float(np.asarray(pred)[:, links].sum() * model.time.step_s / (len(model.agents) * model.sample_factor))


def engine_size(model_file: Path) -> dict:
    """What makes an epoch expensive: the compiled model's kernel entries per step."""
    from dedp_sumo.inference.compiled import compile_model
    from dedp_sumo.model.cells import with_cells
    from dedp_sumo.model.io import load_model

    cm = compile_model(with_cells(load_model(model_file)).model)
    return {"kernel_entries_per_step": int(cm.kernel_entries), "steps": int(cm.H), "locations": int(cm.M),
            "support_buckets": len(cm.buckets)}


def _row(p: dict) -> dict:
    return {**{k: p.get(k) for k in KEYS}, "interval95": {k: p["interval95"].get(k) for k in KEYS},
            "runs_ok": p.get("runs_ok")}


def run(work: Path, runs: int, runs_dedp: int, workers: int, epochs: dict[str, int | None],
        choices: tuple[str, ...] = CHOICES) -> dict:
    work.mkdir(parents=True, exist_ok=True)
    walls: dict[str, float] = {}
    for choice in CHOICES:
        model = work / f"nd-{choice}.json.gz"
        if not model.is_file():
            walls[f"import_{choice}_s"] = run_cli(["import-network", str(SCENARIO), "--step", "60", "--route-choice", choice,
                                                "-o", str(model)], work / f"import-{choice}.log")
    base_file = work / "baselines" / "report.json"
    if not base_file.is_file():
        doc = baselines(work, runs, workers)
        with atomic_write(base_file) as fh:
            json.dump(doc, fh, indent=1, default=str)
    base = json.loads(base_file.read_text())
    out: dict = {"baselines": {"seeds": base["seeds"], "policies": {n: _row(p) for n, p in base["policies"].items()},
                               "notes": {n: p.get("notes") for n, p in base["policies"].items()},
                               "how": base.get("note", "one batch")},
                 "dedp": {}}
    for choice in choices:
        model = work / f"nd-{choice}.json.gz"
        run_dir, report = work / f"optimize-{choice}", work / f"validate-{choice}"
        if not (run_dir / "run.json").is_file():
            cmd = ["optimize", str(model), "--controls", "routes", "--no-progress", "-o", str(run_dir)]
            if epochs[choice] is not None:
                cmd += ["--epochs", str(epochs[choice])]
            walls[f"optimize_{choice}_s"] = run_cli(cmd, work / f"optimize-{choice}.log")
        if not (report / "report.json").is_file():
            walls[f"validate_{choice}_s"] = run_cli(["validate", str(run_dir), "--runs", str(runs_dedp), "--workers",
                                                  str(workers), "--baselines", "", "--no-progress", "-o", str(report)],
                                                 work / f"validate-{choice}.log")
        meta = json.loads((run_dir / "run.json").read_text())
        training = [dict(zip(("epoch", "value", "wall_s"), map(float, line.split(","))))
                    for line in (run_dir / "training.csv").read_text().splitlines()[1:] if line.strip()]
        doc = json.loads((report / "report.json").read_text())
        dedp = doc["policies"]["dedp"]
        summary = json.loads(subprocess.run(
            [sys.executable, "-m", "dedp_sumo", "import-network", str(SCENARIO), "--step", "60", "--route-choice", choice,
             "-o", str(work / "summary.json"), "--json"], cwd=ROOT, capture_output=True, text=True, check=True,
            env={**os.environ, "PYTHONPATH": str(ROOT)}).stdout.strip().splitlines()[-1])
        out["dedp"][choice] = {
            "optimize": {k: meta[k] for k in ("epochs", "value", "value_per_agent", "fallback", "fell_back", "interrupted")
                         if k in meta},
            "training": training,
            "engine": engine_size(model),
            "diverges": summary["diverges"],
            "seeds": doc["seeds"],
            "dedp": _row(dedp),
            "fidelity": {k: doc["fidelity"].get(k) for k in ("r2", "mae", "facility", "link", "worst_locations", "runs")
                         if k in doc["fidelity"]},
            "model_trip_s": round(predicted_trip_s(model, run_dir / "prediction.csv"), 1),
            "sumo_travel_time_s": dedp["travel_time_s"],
            "sumo_travel_time_plus_depart_delay_s": (dedp["travel_time_s"] + dedp["depart_delay_s"]
                                                      if dedp["travel_time_s"] is not None else None),
        }
    out["wall_s"] = walls
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "nguyen_dupuis.json")
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "bench" / "nguyen_dupuis")
    ap.add_argument("--runs", type=int, default=5, help="seeds of the baselines")
    ap.add_argument("--runs-dedp", type=int, default=None, help="seeds of the dedp runs (default: --runs)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--epochs", type=int, default=None, help="optimize epochs (default: until converged)")
    ap.add_argument("--epochs-any", type=int, default=None, help="... for the --route-choice any run (default: --epochs)")
    ap.add_argument("--choices", default=",".join(CHOICES),
                    help="route choices to optimize and validate ('' for the baselines alone)")
    a = ap.parse_args(argv)
    res = run(a.work.resolve(), a.runs, a.runs_dedp or a.runs, a.workers,
              {"destination": a.epochs, "any": a.epochs if a.epochs_any is None else a.epochs_any},
              tuple(c for c in a.choices.split(",") if c))
    doc = {
        "figure": "Nguyen-Dupuis (networks/nguyen_dupuis, 3,100 trips, departures fixed): SUMO mean travel time, "
                  "delay (timeLoss + departDelay) and teleports per policy over the seeds, 95% intervals; dedp is "
                  "optimize --controls routes under each --route-choice; model_trip_s is the model's predicted mean "
                  "time on the roads per trip under the learned policy, beside SUMO's under the same policy",
        "scenario": str(SCENARIO.relative_to(ROOT)),
        **res,
        "machine": {"cpu": cpu_name(), "cpu_count": os.cpu_count(), "python": platform.python_version(),
                    "loadavg": [round(x, 2) for x in os.getloadavg()],
                    "shared": "2 cores shared with other jobs; wall times vary with the load"},
        "commit": commit(),
    }
    a.out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(a.out, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    rows = {**res["baselines"]["policies"], **{f"dedp ({c})": d["dedp"] for c, d in res["dedp"].items()}}
    for name, p in rows.items():
        if p["travel_time_s"] is not None:
            print(f"{name}: {p['travel_time_s']:.1f} s travel, {p['delay_s']:.1f} s delay, {p['teleports']:g} teleports")
    for c, d in res["dedp"].items():
        print(f"dedp ({c}): model trip {d['model_trip_s']:.1f} s against SUMO {d['sumo_travel_time_s']} s; "
              f"fidelity R^2 {d['fidelity'].get('r2')}")
    print(f"{a.out}: written")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``dedp-sumo validate``: replay an optimize run's policies in SUMO, next to the baselines.

Every policy (the baselines, ``dedp`` = RUN_DIR's ``signals.add.xml`` and/or
``routes.rou.xml``, and with ``--closed-loop`` ``dedp_closed_loop``, for runs that
optimized signals ``dedp_value``, and for models with traffic lights ``dedp_mpc``) runs on the
same seeds ``seed .. seed + runs - 1``, each run in its own process
(:mod:`dedp_sumo.replay.pool`).  REPORT_DIR receives ``report.json``, ``report.md``,
``distribution.png`` / ``.csv`` (vehicles at each activity and on roads over the day
per policy), ``fidelity.png`` (the model's predicted counts against SUMO's, dedp
policy: road links, the headline, and all locations), ``comparison.png``, and
``runs/<policy>/seed<k>/`` with each run's SUMO outputs.  ``report.json``'s
``fidelity`` also sets the model's mean delay per vehicle (RUN_DIR's run.json,
:mod:`dedp_sumo.model.delay`) against SUMO's under dedp (``delay_s``).  A run that crashes or hangs is listed with its reason; the report is
written anyway.  ``--backend ray`` runs the same runs as Ray tasks, on the cluster at
``--ray-address`` or on a local Ray (:mod:`dedp_sumo.replay.ray_backend`).
"""
from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Sequence

import numpy as np

from dedp_sumo.errors import ConfigError, DedpError
from dedp_sumo.replay.plan import ReplayPlan, RunResult, RunSpec, Scenario

#: which control a baseline stands in for, when the registry does not say
BASELINE_CONTROLS = {
    "original": "all",
    "actuated": "signals", "delay_based": "signals", "webster": "signals", "max_pressure": "signals",
    "shortest_path": "routes", "due": "routes",
}
DEFAULT_TIMEOUT_S = 1800.0


@dataclass(frozen=True)
class ValidateResult:
    report_dir: Path
    report: dict
    failed: int
    outputs: tuple[str, ...]


def _baseline_control(name: str) -> str | None:
    from dedp_sumo.baselines import registry

    for attr in ("BASELINE_CONTROLS", "CONTROLS", "KINDS"):
        table = getattr(registry, attr, None)
        if isinstance(table, dict) and name in table:
            return str(table[name])
    return BASELINE_CONTROLS.get(name)


def default_baselines(info, scenario: Scenario) -> tuple[str, ...]:
    """The registered baselines that apply to this run: signal baselines when the
    scenario has signals, route baselines when the run optimized routes."""
    from dedp_sumo.baselines.registry import BASELINES  # read now: the registry grows

    applies = {"all": True, "signals": bool(info.model.signals),
               "routes": "routes" in info.controls and info.output("routes.rou.xml") is not None,
               "departures": "departures" in info.controls}
    return tuple(n for n in BASELINES if applies.get(_baseline_control(n) or "", False))


def dedp_plan(info) -> ReplayPlan:
    routes, signals = info.output("routes.rou.xml"), info.output("signals.add.xml")
    what = [f for f, p in (("routes.rou.xml", routes), ("signals.add.xml", signals)) if p is not None]
    notes = f"open loop: {', '.join(what) if what else 'no SUMO outputs (nothing to change)'} of {info.run_dir}"
    fb = info.meta.get("fallback") or {}
    if fb.get("fallen_back"):
        from dedp_sumo.optim.fallback import describe

        notes += f"; fallback: {describe(fb)}"
    if fb.get("adaptive_signals_kept"):
        notes += f"; {len(fb['adaptive_signals_kept'])} adaptive signal program(s) kept as they are"
    return ReplayPlan("dedp", route_files=(routes,) if routes is not None else None,
                      additional_files=(signals,) if signals is not None else (), notes=notes)


def _run_counts(results: Sequence[RunResult], specs: Sequence[RunSpec], policy: str):
    """A policy's successful runs' counts.npz: (times, ids, counts [R, T, M])."""
    runs, times, ids = [], None, None
    for r, s in zip(results, specs):
        if r.policy != policy or not r.ok:
            continue
        f = Path(s.out_dir) / "counts.npz"
        if not f.is_file():
            continue
        with np.load(f) as z:
            runs.append(z["counts"].astype(float))
            times, ids = z["times"], [str(x) for x in z["locations"]]
    return (times, ids, np.stack(runs)) if runs else (None, None, None)


def _mean_counts(report_dir: Path, results: Sequence[RunResult], specs: Sequence[RunSpec], policy: str):
    """Mean over a policy's successful runs of counts.npz: (times, ids, counts [T, M])."""
    times, ids, runs = _run_counts(results, specs, policy)
    return (times, ids, runs.mean(0)) if runs is not None else (None, None, None)


def _by_kind(model, counts: np.ndarray) -> dict[str, np.ndarray]:
    """Vehicles per activity type (facilities) and on roads, [T] each."""
    out: dict[str, np.ndarray] = {}
    for i, loc in enumerate(model.locations):
        if not loc.is_link:
            out[loc.activity or "facility"] = out.get(loc.activity or "facility", 0) + np.nan_to_num(counts[:, i])
    links = [i for i, l in enumerate(model.locations) if l.is_link]
    out["on roads"] = np.nansum(counts[:, links], axis=1) if links else np.zeros(len(counts))
    return out


def validate(
    run_dir: Path,
    report_dir: Path,
    *,
    runs: int = 5,
    seed: int = 0,
    baselines: Sequence[str] | None = None,
    workers: int | None = None,
    closed_loop: bool = False,
    timeout_s: float = DEFAULT_TIMEOUT_S,
    end_s: float | None = None,
    backend: str = "local",
    ray_address: str | None = None,
    progress: bool = True,
    extra_plans: Sequence[ReplayPlan] = (),
) -> ValidateResult:
    """Replay RUN_DIR's policies and the baselines in SUMO and write the report.

    ``end_s`` shortens the simulation (quick checks); ``extra_plans`` adds plans
    (e.g. other methods' outputs, or fault injection) replayed like the others;
    ``backend``/``ray_address``: see :func:`dedp_sumo.replay.backends.run_all`."""
    from dedp_sumo.baselines.registry import BASELINES, make_plan
    from dedp_sumo.replay import report as rep
    from dedp_sumo.replay.fidelity import fidelity, read_prediction
    from dedp_sumo.replay.backends import run_all
    from dedp_sumo.replay.scenario import scenario_for_model
    from dedp_sumo.rundir import RunDir

    if runs < 1:
        raise ConfigError(f"--runs {runs}: give at least one seed")
    if timeout_s <= 0:
        raise ConfigError(f"--timeout {timeout_s:g}: give a positive number of seconds")
    from dedp_sumo.replay.ray_backend import check_backend

    check_backend(backend, ray_address)  # before any baseline is prepared
    report_dir = Path(report_dir)
    work = report_dir / "work"
    info = RunDir(run_dir).load()
    model = info.model
    scenario = scenario_for_model(model, info.model_file, work, info.scenario_bases)
    if end_s is not None:
        if end_s <= scenario.begin_s:
            raise ConfigError(f"--end {end_s:g}: must be after the scenario's begin {scenario.begin_s:g} s")
        scenario = replace(scenario, end_s=float(end_s))
    names = list(default_baselines(info, scenario) if baselines is None else baselines)
    for n in names:
        if n not in BASELINES:
            raise ConfigError(f"--baselines {n}: unknown baseline; choose from {', '.join(BASELINES)}")
    if len(set(names)) != len(names):
        raise ConfigError(f"--baselines {','.join(names)}: a baseline is named twice")

    failed: list[dict] = []
    plans: list[ReplayPlan] = []
    for n in names:
        try:
            plans.append(make_plan(n, scenario, work / "baselines" / n))
        except DedpError as e:  # a baseline that cannot be prepared is reported, not fatal
            failed.append({"policy": n, "seed": None, "reason": f"preparation failed: {type(e).__name__}: {e}"})
    plans.append(dedp_plan(info))
    if closed_loop:
        from dedp_sumo.replay import mpc, value_control
        from dedp_sumo.replay.closed_loop import prepare

        plans.append(prepare(info, scenario, work / "closed_loop"))
        if value_control.applies(info):
            plans.append(value_control.prepare(info, scenario, work / "value_control"))
        if mpc.applies(info):
            plans.append(mpc.prepare(info))
    plans.extend(extra_plans)
    order = [p.policy for p in plans]
    if len(set(order)) != len(order):
        raise ConfigError(f"two plans are named alike ({', '.join(order)}); give every policy its own name")

    seeds = [seed + k for k in range(runs)]
    specs = [RunSpec(scenario, p, s, (report_dir / "runs" / p.policy / f"seed{s}").resolve(), float(timeout_s), model)
             for p in plans for s in seeds]
    # every policy, baselines and ours alike, on exactly the same seeds
    for p in plans:
        if sorted(s.seed for s in specs if s.plan.policy == p.policy) != seeds:
            raise AssertionError(f"policy {p.policy} is not replayed on the seeds {seeds}")
    # on a cluster Ray schedules the runs over its CPUs; elsewhere one run per local CPU
    n_workers = workers if workers is not None else \
        (len(specs) if ray_address else max(1, min(len(specs), os.cpu_count() or 1)))
    if n_workers < 1:
        raise ConfigError(f"--workers {n_workers}: give at least one worker")
    results = run_all(specs, n_workers, backend=backend, progress=progress, address=ray_address)
    failed += [{"policy": r.policy, "seed": r.seed, "reason": r.reason} for r in results if not r.ok]

    notes = {p.policy: p.notes for p in plans}
    policies = rep.policy_table(results, order, notes)
    for f in failed:
        if f["seed"] is None:
            policies[f["policy"]] = {**{k: None for k in rep.METRIC_KEYS}, "interval95": {}, "runs_ok": 0,
                                     "runs_failed": runs, "seeds": [], "notes": f["reason"]}

    # fidelity: the model's prediction under the learned policy against SUMO under dedp
    kinds = {l.id: l.kind for l in model.locations}
    fid: dict = {"r2": None, "mae": None, "note": "no prediction.csv in RUN_DIR or no successful dedp run"}
    times, ids, dedp_runs = _run_counts(results, specs, "dedp")
    measured = dedp_runs.mean(0) if dedp_runs is not None else None
    pred_file = info.output("prediction.csv")
    outputs = []
    series = {}
    pred = None
    if measured is not None and pred_file is not None:
        p_times, p_ids, pred = read_prediction(pred_file)
        fid = fidelity(p_times, p_ids, pred, times, ids, measured * model.sample_factor, kinds,
                       runs=dedp_runs * model.sample_factor)
        fid["runs"] = sum(1 for r in results if r.policy == "dedp" and r.ok)
        fid["units"] = "model individuals (SUMO vehicles x sample factor)"
    # the model's mean delay per vehicle (optimize's run.json) against SUMO's under dedp
    fid["delay_s"] = {"model": (info.meta.get("predicted_delay") or {}).get("delay_s"),
                      "sumo": policies.get("dedp", {}).get("delay_s")}
    predicted_reward = None
    if pred_file is not None and model.agents:
        from dedp_sumo.model.reward import reward_weights

        p_times, p_ids, pred = read_prediction(pred_file)
        col = {l: j for j, l in enumerate(p_ids)}
        w = reward_weights(model)
        if pred.shape[0] == w.shape[1] and all(l.id in col for l in model.locations):
            x = pred[:, [col[l.id] for l in model.locations]]
            # the optimizer's value per agent under its final policy, from its own prediction
            predicted_reward = float((w.T * x).sum() / len(model.agents))
    for name in order:
        t_, _, c = _mean_counts(report_dir, results, specs, name)
        if c is not None:
            series[name] = _by_kind(model, c)
            times = t_
    doc = {
        "scenario": {"name": scenario.name, "sumocfg": str(scenario.sumocfg), "model_file": str(scenario.model_file),
                     "scale": scenario.scale, "has_plans": scenario.has_plans, "begin_s": scenario.begin_s, "end_s": scenario.end_s},
        "run_dir": str(info.run_dir),
        "runs": runs,
        "seeds": seeds,
        "controls": list(info.controls),
        "policies": policies,
        "fidelity": fid,
        "failed": failed,
        "model_value_per_agent": info.meta.get("value_per_agent"),
        "model_reward": info.meta.get("reward", "linear"),
        # the model's travel times cannot be SUMO's where its step is too coarse for the links
        "model_warning": model.resolution_warning(),
        "model_reward_per_agent": predicted_reward,
        "per_run": [{"policy": r.policy, "seed": r.seed, "ok": r.ok, "reason": r.reason, "wall_s": r.wall_s, "metrics": r.metrics}
                    for r in results],
    }
    report_dir.mkdir(parents=True, exist_ok=True)
    if series:
        predicted_kinds = None
        if pred is not None and "dedp" in series:
            pm = np.full((len(p_times), len(model.locations)), np.nan)
            col = {l: j for j, l in enumerate(p_ids)}
            for i, loc in enumerate(model.locations):
                if loc.id in col:
                    pm[:, i] = pred[:, col[loc.id]] / model.sample_factor  # in SUMO vehicles, like the panels
            predicted_kinds = _by_kind(model, pm) if len(p_times) == len(times) else None
        rep.plot_distribution(report_dir / "distribution.png", times, series, predicted_kinds)
        rep.write_distribution_csv(report_dir / "distribution.csv", times, series)
        outputs += ["distribution.png", "distribution.csv"]
    if fid.get("r2") is not None and pred is not None:
        t_idx = {round(float(t), 3): i for i, t in enumerate(times)}
        rows = [(i, t_idx[round(float(t), 3)]) for i, t in enumerate(p_times) if round(float(t), 3) in t_idx]
        col = {l: j for j, l in enumerate(ids)}
        pc = [j for j, l in enumerate(p_ids) if l in col]
        P = pred[np.ix_([r[0] for r in rows], pc)]
        Mm = measured[np.ix_([r[1] for r in rows], [col[p_ids[j]] for j in pc])] * model.sample_factor
        rep.plot_fidelity(report_dir / "fidelity.png", P, Mm, [kinds.get(p_ids[j], "other") for j in pc], fid)
        outputs.append("fidelity.png")
    rep.plot_comparison(report_dir / "comparison.png", policies)
    outputs.append("comparison.png")
    rep.write_json(report_dir / "report.json", doc)
    with rep.atomic_write(report_dir / "report.md") as fh:
        fh.write(rep.markdown(rep._clean(doc)))
    outputs += ["report.json", "report.md"]
    return ValidateResult(report_dir, rep._clean(doc), len(failed), tuple(outputs))


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir", type=Path, help="RUN_DIR of 'dedp-sumo optimize'")
    p.add_argument("--runs", type=int, default=5, help="seeds per policy (default 5)")
    p.add_argument("--seed", type=int, default=0, help="first seed; runs use seed .. seed+runs-1")
    p.add_argument("--baselines", default=None,
                   help="comma list of baselines (default: those that apply to the run's controls); '' for none")
    p.add_argument("--workers", type=int, default=None, help="parallel SUMO processes (default: CPU count)")
    p.add_argument("--closed-loop", action="store_true", help="also query the policy through libsumo (dedp_closed_loop); where the run optimized signals, switch them "
                        "greedily on EP's value function (dedp_value); where the model has traffic lights, drive them by "
                        "the rolling-horizon controller (dedp_mpc)")
    p.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S, help="seconds before a SUMO run counts as hung")
    p.add_argument("--end", type=float, default=None, help="simulate only until this time (s), for quick checks")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="where the runs execute: local processes (default) or Ray tasks (pip install 'dedp-sumo[ray]')")
    p.add_argument("--ray-address", default=None, metavar="ADDRESS",
                   help="with --backend ray: an existing cluster (ray://HEAD:10001, HEAD:6379 or auto); default: a local Ray "
                        "with --workers CPUs")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("-o", "--output", type=Path, required=True, help="REPORT_DIR")
    p.set_defaults(run=_run)


def _run(args) -> int:
    from dedp_sumo.replay import report as rep

    baselines = None if args.baselines is None else tuple(b.strip() for b in args.baselines.split(",") if b.strip())
    res = validate(args.run_dir, args.output, runs=args.runs, seed=args.seed, baselines=baselines, workers=args.workers,
                   closed_loop=args.closed_loop, timeout_s=args.timeout, end_s=args.end, backend=args.backend,
                   ray_address=args.ray_address, progress=not args.no_progress)
    rows = []
    for name, p in res.report["policies"].items():
        d = p.get("delay_s")
        sc = p.get("score")
        rows.append(f"{name}: delay {d:.1f} s" if d is not None else f"{name}: no successful run")
        if sc is not None:
            rows[-1] += f", score {sc:.2f}"
    print("; ".join(rows))
    line = rep.fidelity_line(res.report["fidelity"])
    if line:
        print(line)
    if res.failed:
        print(f"{res.failed} run(s) failed; see {res.report_dir / 'report.md'}", file=sys.stderr)
    print(f"{res.report_dir}: wrote {', '.join(res.outputs)}")
    return 0

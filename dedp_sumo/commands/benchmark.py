"""``dedp-sumo benchmark``: the paper's comparison (Table 1, Figs. 5-6) of EP with the
PG, AC and GPS baselines on one model and one reward.

Every method learns on the same DEDP (the model file, or a scenario folder imported
with its own configuration) and is scored the same way: the **value** is the Monte
Carlo mean total reward per episode of the learned deterministic policy under the
stochastic sampler of the DEDP (:class:`dedp_sumo.learners.common.Evaluator`), on
common random numbers.  During training each method is evaluated every
``eval_every`` epochs on ``eval_runs`` runs (the curves and the epochs to converge);
after training on ``final_runs`` fresh runs (``trpe``).  The EP forward pass's
value of each final policy (the model's own opinion) is reported beside it.

DIR receives (each written atomically):

* ``table.json``: ``{"methods": {NAME: {"trpe_mean", "trpe_std", "epochs_to_converge",
  "wall_s", "sumo_score", ...}}, "convergence": "<definition>", ...}``;
* ``table.md``: the same table for a person to read;
* ``curves.png``: value per epoch, mean +- sd over seeds, all methods; ``curves.csv``
  holds the numbers;
* ``distribution.png``: individuals at home, at work and on roads over the day under
  each learned policy (the paper's Fig. 6);
* ``replay/NAME/``: a RUN_DIR per method (seed 0's policy) with ``signals.add.xml``
  / ``routes.rou.xml`` (:func:`write_replay_dir`);
* ``sumo/``: ``validate``'s report of those RUN_DIRs replayed in SUMO
  (:func:`sumo_scores`), every method and the scenario's ``original`` on the same
  seeds.  ``sumo_score`` is SUMO's mean Charypar-Nagel score per agent where the
  scenario has activity plans, else the model's reward per agent on SUMO's counts.
  The runs go to local processes or to Ray (``--backend ray``), with the same results.

The (method, seed) training pairs run one after the other, in ``--jobs`` processes, or
with ``--backend ray`` as Ray tasks (:mod:`dedp_sumo.commands.benchmark_ray`); every
pair is seeded by itself, so all three give the same outputs but for the wall times.
"""
from __future__ import annotations

import argparse
import csv
import importlib
import json
import sys
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Callable

import numpy as np
import torch

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ConfigError, InputError, ModelFormatError
from dedp_sumo.model.core import Model
from dedp_sumo.model.io import load_model
from dedp_sumo.rundir import POLICY, PREDICTION, RUN_JSON, SIGNALS, TRAINING, RunDir, policy_document
from dedp_sumo.commands.validate import DEFAULT_TIMEOUT_S

if TYPE_CHECKING:  # the learners (stable-baselines3, gymnasium) load only when a benchmark runs
    from dedp_sumo.learners.common import TrainResult
    from dedp_sumo.learners.task import DedpTask

METHODS = ("ep", "pg", "ac", "gps")


def _importable(module: str) -> bool:
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True
LABELS = {"ep": "EP (this tool)", "pg": "PG (REINFORCE)", "ac": "AC (DDPG)", "gps": "GPS (iLQR + NN)"}


@dataclass(frozen=True)
class BenchmarkConfig:
    methods: tuple[str, ...] = METHODS
    seeds: int = 5
    epochs: int = 100
    eval_runs: int = 16
    eval_every: int = 5
    final_runs: int = 200
    controls: tuple[str, ...] | None = None  # None: every control the model has
    ep_value: bool = True  # also report the EP forward pass's value of each final policy
    replay: bool = True  # write replay/NAME RUN_DIRs
    #: how the ep method evaluates its policy: EP (the paper's) or mean field (optimize's default)
    ep_inference: str = "ep"

    def validate(self) -> None:
        if self.ep_inference not in ("ep", "meanfield"):
            raise ConfigError(f"--ep-inference {self.ep_inference}: choose ep or meanfield")
        bad = [m for m in self.methods if m not in METHODS]
        if bad or not self.methods:
            raise ConfigError(f"--methods {','.join(self.methods)}: choose from {','.join(METHODS)}")
        if "ac" in self.methods:
            missing = [m for m in ("stable_baselines3", "gymnasium") if not _importable(m)]
            if missing:
                raise ConfigError(f"--methods ac: needs {' and '.join(missing)}; install the extra (pip install 'dedp-sumo[rl]') "
                                  "or leave ac out of --methods")
        if self.seeds < 1 or self.epochs < 1:
            raise ConfigError("--seeds and --epochs must be at least 1")
        if self.eval_runs < 2 or self.final_runs < 2:
            raise ConfigError("--eval-runs and --final-runs must be at least 2 (a standard error needs two runs)")


@dataclass(frozen=True)
class SumoScoring:
    """How each method's learned policy is replayed in SUMO (``validate``'s machinery)."""

    runs: int = 5
    seed: int = 0
    workers: int | None = None
    backend: str = "local"
    ray_address: str | None = None
    timeout_s: float = DEFAULT_TIMEOUT_S
    end_s: float | None = None
    #: replayed beside the methods as the reference row (the scenario's own schedule)
    baselines: tuple[str, ...] = ("original",)

    def validate(self) -> None:
        if self.runs < 1:
            raise ConfigError(f"--sumo-runs {self.runs}: give at least one seed, or 0 to skip SUMO")
        if self.backend not in ("local", "ray"):
            raise ConfigError(f"--backend {self.backend}: choose local or ray")


@dataclass
class MethodRun:
    train: TrainResult
    final_value: float
    final_se: float
    ep_value: float | None
    mean_counts: np.ndarray  # [H+1, M] model order, Monte Carlo mean of the final evaluation
    replay_dir: Path | None = None
    local_value: float | None = None  # GPS only: its iLQR local controller, same evaluation


@dataclass(frozen=True)
class BenchmarkResult:
    out_dir: Path
    table: dict
    outputs: tuple[str, ...]


# ----------------------------------------------------------------------------- scenario
def _first(folder: Path, names) -> Path | None:
    for n in names:
        if (folder / n).is_file():
            return folder / n
    return None


def resolve_scenario(scenario: Path, out_dir: Path, sample_factor: float | None = None) -> tuple[Model, Path]:
    """A model file, or a scenario folder (MATSim network + plans, whose config.xml
    gives the sample factor, or one .sumocfg) imported into ``out_dir/model.json.gz``."""
    from dedp_sumo.commands.import_network import import_network

    # absolute: the model records its sources, and the SUMO replay finds them from anywhere
    scenario = Path(scenario).resolve()
    if scenario.is_file():
        if scenario.name.endswith((".json", ".json.gz")):
            return load_model(scenario), scenario
        target = out_dir / "model.json.gz"
        return import_network(scenario, target, sample_factor=sample_factor), target
    if not scenario.is_dir():
        raise InputError(f"{scenario}: no such scenario folder or model file; pass e.g. networks/synthtown or a model from import-network")
    f = sample_factor
    target = out_dir / "model.json.gz"
    net = _first(scenario, ("network.xml", "network.xml.gz"))
    plans = _first(scenario, ("plans.xml", "plans.xml.gz", "population.xml", "population.xml.gz"))
    if net is not None and plans is not None:
        return import_network(net, target, plans=plans, sample_factor=f), target
    cfgs = sorted(scenario.glob("*.sumocfg"))
    if len(cfgs) == 1:
        return import_network(cfgs[0], target, sample_factor=f), target
    raise InputError(f"{scenario}: found neither network.xml + plans.xml nor exactly one .sumocfg; pass a model file from import-network")


# ----------------------------------------------------------------------------- methods
class EPMethod:
    """The EP optimizer (``dedp-sumo optimize`` with ``--inference ep``, the paper's
    method) behind the Method protocol, on the paper's linear reward, the one every
    method here optimizes and is scored on."""

    name = "ep"

    def __init__(self, model: Model, controls: tuple[str, ...], seed: int, config=None):
        from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig

        cfg = config or OptimizeConfig(reward="linear", inference="ep")
        self.opt = EPOptimizer(model, replace(cfg, controls=controls, seed=seed, epochs=None))

    def epoch(self) -> dict:
        return {"train_value": self.opt.epoch()}

    def sampler_policy(self):
        from dedp_sumo.simulate.sampler import BatchedTablePolicy

        return BatchedTablePolicy(self.opt.policy)

    def ep_policy(self):
        return self.opt.policy


def make_method(name: str, model: Model, task: DedpTask, seed: int, ep_inference: str = "ep"):
    if name == "ep":
        from dedp_sumo.optim.driver import OptimizeConfig

        return EPMethod(model, task.control_kinds, seed, OptimizeConfig(reward="linear", inference=ep_inference))
    if name == "pg":
        from dedp_sumo.learners.pg import PG

        return PG(task, seed=seed)
    if name == "ac":
        from dedp_sumo.learners.ac import AC

        return AC(task, seed=seed)
    from dedp_sumo.learners.gps import GPS

    return GPS(task, seed=seed)


# ----------------------------------------------------------------------------- replay hook
def write_replay_dir(model: Model, model_file: str, name: str, tables: dict, run_dir: Path, *,
                     value: float | None = None, history: list[dict] | None = None,
                     mean_counts: np.ndarray | None = None, controls: tuple[str, ...] = ()) -> tuple[str, ...]:
    """A RUN_DIR for one learned policy, as ``optimize`` writes it, from its tables
    (layout of :func:`dedp_sumo.optim.export.policy_tables`): ``signals.add.xml``,
    ``routes.rou.xml``, ``policy.pt`` (format ``dedp-sumo-policy`` with the tables),
    ``training.csv``, ``prediction.csv`` and ``run.json``, so that ``validate`` can
    replay it in SUMO."""
    rd = RunDir(run_dir)
    rd.path.mkdir(parents=True, exist_ok=True)
    written = _write_replay_files(rd, model, model_file, tables, controls)
    rd.write_policy(policy_document(config={"controls": list(controls), "policy": name}, policy_kind=name, tables=tables,
                                    model_file=model_file, model_summary=model.summary(),
                                    epochs=history[-1]["epoch"] if history else 0, value=value))
    written.append(POLICY)
    if history:
        rd.write_training(history)
        written.append(TRAINING)
    if mean_counts is not None:
        rd.write_prediction(model, mean_counts)
        written.append(PREDICTION)
    written.append(RUN_JSON)
    rd.write_meta({"method": name, "value": value, "config": {"controls": list(controls)}, "outputs": written}, Path(model_file))
    return tuple(written)


def _write_replay_files(rd: RunDir, model: Model, model_file: str, tables: dict, controls) -> list[str]:
    """The SUMO-native (and for MATSim models MATSim-native) files of a policy's tables."""
    from dedp_sumo.commands.optimize import write_trips
    from dedp_sumo.replay.sumo_outputs import write_signal_programs

    written = []
    if "signals" in controls and model.signals:
        write_signal_programs(model, tables["green"], tables["signal_interval_s"], rd.file(SIGNALS),
                              tables.get("cycle_scale"), tables.get("offset_shift"))
        written.append(SIGNALS)
    if ("departures" in controls or "routes" in controls) and model.agents:
        written += write_trips(rd, model, tables, model_file, departures="departures" in controls)
    return written


def _replay(method, name: str, model: Model, model_file: str, task: DedpTask, sample, run_dir: Path, tr: TrainResult, mean_counts) -> None:
    from dedp_sumo.learners.common import sampled_tables

    if name == "ep":
        from dedp_sumo.commands.optimize import write_outputs

        # the learned controls as they are (no fallback): the policy whose value the table reports
        write_outputs(method.opt, run_dir, model_file, fallback_margin_s=None)
        return
    tables = sampled_tables(task, method.sampler_policy(), sample)
    write_replay_dir(model, model_file, name, tables, run_dir, value=sample.value, history=tr.history,
                     mean_counts=mean_counts, controls=task.control_kinds)


# ----------------------------------------------------------------------------- SUMO scores
def replayable(model: Model) -> bool:
    """Whether the model names a scenario SUMO can run: a .sumocfg, or MATSim network + plans."""
    return bool(model.sumo_config) or (model.source_format == "matsim" and len(model.source_files) >= 2)


def check_replayable(model: Model, model_file: Path, sumo: SumoScoring) -> None:
    """Raise ConfigError (with the fix) when SUMO cannot replay the model, or Ray is missing."""
    from dedp_sumo.filenames import find_path
    from dedp_sumo.replay.scenario import scenario_for_model

    fix = "or pass --sumo-runs 0 to benchmark in the model only"
    if not replayable(model):
        raise ConfigError(f"{model_file}: the model names no SUMO scenario nor MATSim network and plans, so SUMO cannot "
                          f"score it; import it from a .sumocfg or MATSim files, {fix}")
    if model.sumo_config:
        try:
            scenario_for_model(model, model_file, model_file.parent)
        except ConfigError as e:
            raise ConfigError(f"{e}; {fix}") from None
    else:  # validate converts MATSim to SUMO later; its sources must be there
        bases = (model_file.parent, *model_file.parent.parents)
        missing = [f for f in model.source_files[:2] if find_path(f, *bases) is None]
        if missing:
            raise ConfigError(f"{model_file}: its MATSim source '{missing[0]}' is not found (paths are relative to where "
                              f"import-network ran); run benchmark from there, {fix}")
    from dedp_sumo.replay.ray_backend import check_backend

    check_backend(sumo.backend, sumo.ray_address)


def sumo_scores(replay_dirs: dict[str, Path], report_dir: Path, sumo: SumoScoring, *, progress: bool = True) -> dict:
    """Replay every method's RUN_DIR in SUMO on the same seeds, beside ``sumo.baselines``,
    with ``validate`` (one report in ``report_dir``), and read each method's score.

    Returns ``{"metric", "scores": {method: value}, "policies": {name: metrics}, ...}``;
    a method whose runs all failed scores None (its reason is in the report)."""
    from dedp_sumo.commands.validate import dedp_plan, validate

    if not replay_dirs:
        raise ConfigError("no replay RUN_DIRs to score in SUMO")
    lead = "ep" if "ep" in replay_dirs else next(iter(replay_dirs))
    # validate calls RUN_DIR's own policy "dedp"; the other methods ride along under their names
    extra = [replace(dedp_plan(RunDir(d).load()), policy=name) for name, d in replay_dirs.items() if name != lead]
    res = validate(replay_dirs[lead], report_dir, runs=sumo.runs, seed=sumo.seed, baselines=sumo.baselines,
                   workers=sumo.workers, timeout_s=sumo.timeout_s, end_s=sumo.end_s, backend=sumo.backend,
                   ray_address=sumo.ray_address, progress=progress, extra_plans=extra)
    rep = res.report
    metric = "score" if rep["scenario"]["has_plans"] else "reward"
    keep = ("delay_s", "travel_time_s", "waiting_time_s", "arrived", "never_inserted", "score", "reward")
    policies = {}
    for pol, entry in rep["policies"].items():
        name = lead if pol == "dedp" else pol
        policies[name] = {**{k: entry.get(k) for k in keep}, "interval95": {k: entry.get("interval95", {}).get(k) for k in keep},
                          "runs_ok": entry.get("runs_ok"), "runs_failed": entry.get("runs_failed")}
    return {
        "metric": metric,
        "scores": {name: policies[name][metric] for name in replay_dirs if name in policies},
        "policies": policies,
        "runs": sumo.runs,
        "seeds": rep["seeds"],
        "backend": sumo.backend,
        "fidelity_r2": rep["fidelity"].get("r2"),
        "failed": rep["failed"],
        "report": str(report_dir / "report.json"),
    }


# ----------------------------------------------------------------------------- benchmark
def _train_pair(model: Model, task: DedpTask, config: BenchmarkConfig, name: str, seed: int,
                tick: Callable[[TrainResult, int], None] | None = None) -> tuple[MethodRun, object, object]:
    """Train and evaluate one method and seed: (its MethodRun, the trained method, the
    final evaluation's sample), everything fixed by (name, seed) alone."""
    from dedp_sumo.learners.common import Evaluator, seed_all, train

    seed_all(seed)
    method = make_method(name, model, task, seed, config.ep_inference)
    ev = Evaluator(task, runs=config.eval_runs, seed=1000 + seed)
    tr = train(method, config.epochs, ev, seed, config.eval_every, tick)
    sample = ev.sample(method.sampler_policy(), runs=config.final_runs, seed=2000 + seed)
    mean_counts = task.cells.to_links(task.cm.to_model_order(sample.mean.T).T.cpu().numpy())
    epv = ev.ep_value(method.ep_policy()) if config.ep_value else None
    run = MethodRun(tr, sample.value, sample.value_se, epv, mean_counts)
    if hasattr(method, "local_policy"):
        run.local_value = ev.evaluate(method.local_policy(), runs=config.final_runs, seed=2000 + seed).value
    return run, method, sample


def _run_one(model: Model, model_file: str, task: DedpTask, config: BenchmarkConfig, name: str, seed: int, out_dir: Path,
             tick: Callable[[TrainResult, int], None] | None = None) -> MethodRun:
    """Train, evaluate and (seed 0) write the replay RUN_DIR of one method and seed."""
    run, method, sample = _train_pair(model, task, config, name, seed, tick)
    if config.replay and seed == 0:
        run.replay_dir = out_dir / "replay" / name
        _replay(method, name, model, model_file, task, sample, run.replay_dir, run.train, run.mean_counts)
    return run


def _worker(model_file: str, config: BenchmarkConfig, name: str, seed: int, out_dir: str, ticks=None) -> MethodRun:
    from dedp_sumo.learners.task import DedpTask

    torch.set_num_threads(1)
    model = load_model(model_file)
    task = DedpTask(model, config.controls, action_mode="residual")

    def tick(res: TrainResult, e: int) -> None:
        if ticks is not None:
            ticks.put((name, seed, res.history[-1]["value"] / max(task.population, 1.0)))

    return _run_one(model, model_file, task, config, name, seed, Path(out_dir), tick)


def benchmark(scenario: Path, out_dir: Path, config: BenchmarkConfig = BenchmarkConfig(), *, sample_factor: float | None = None,
              progress: bool = True, jobs: int | None = None, sumo: SumoScoring | None = None, backend: str = "local",
              ray_address: str | None = None) -> BenchmarkResult:
    """Train every method for every seed, evaluate, and write DIR (see the module doc).

    ``backend="local"``: ``jobs > 1`` runs the (method, seed) pairs in that many
    processes, else (None or 1) one after the other.  ``backend="ray"``: every pair is
    one Ray task (:mod:`dedp_sumo.commands.benchmark_ray`) on a local Ray with ``jobs``
    CPUs (default the CPU count) or the cluster at ``ray_address`` (at most ``jobs``
    in flight there, default all).  The results are
    the same either way (every pair is seeded on its own).  ``sumo``, when given,
    replays every method's seed-0 policy in SUMO (:func:`sumo_scores`); the table's
    ``sumo_score`` is null without it."""
    config.validate()
    if jobs is not None and jobs < 1:
        raise ConfigError("--jobs must be at least 1")
    if backend not in ("local", "ray"):
        raise ConfigError(f"--backend {backend}: choose local or ray")
    from dedp_sumo.replay.ray_backend import check_backend

    check_backend(backend, ray_address)  # before the scenario is imported
    if sumo is not None:
        sumo.validate()
        if not config.replay:
            raise ConfigError("--no-replay leaves SUMO nothing to replay; drop it, or pass --sumo-runs 0")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    model, model_file = resolve_scenario(scenario, out_dir, sample_factor)
    if sumo is not None:  # fail now, not after hours of training, when SUMO cannot replay the model
        check_replayable(model, Path(model_file), sumo)
    from dedp_sumo.learners.task import DedpTask

    torch.set_num_threads(1)  # small tensors: threads only contend (see conftest / Engine)
    task = DedpTask(model, config.controls, action_mode="residual")
    from tqdm.auto import tqdm

    if "gps" in config.methods:  # fail before hours of the other methods, not after
        from dedp_sumo.learners.gps import GPSConfig, choose_ilqr

        choose_ilqr(task, GPSConfig())
    pairs = [(name, seed) for name in config.methods for seed in range(config.seeds)]
    bar = tqdm(total=len(pairs) * config.epochs, desc="benchmark" + (" (ray)" if backend == "ray" else ""), unit="epoch",
               disable=not progress, file=sys.stderr)
    done: dict[tuple[str, int], MethodRun] = {}
    try:
        if backend == "ray":
            from dedp_sumo.commands.benchmark_ray import train_ray

            done = train_ray(model, str(model_file), task, config, pairs, out_dir, jobs=jobs, address=ray_address, bar=bar)
        elif (jobs or 1) == 1:
            for name, seed in pairs:
                def tick(res: TrainResult, e: int, name=name, seed=seed) -> None:
                    bar.update(1)
                    bar.set_postfix(method=name, seed=seed, value_per_agent=f"{res.history[-1]['value'] / max(task.population, 1):.3f}")

                done[(name, seed)] = _run_one(model, str(model_file), task, config, name, seed, out_dir, tick)
        else:
            import multiprocessing as mp
            from concurrent.futures import ProcessPoolExecutor

            import queue

            ctx = mp.get_context("spawn")
            with ctx.Manager() as manager, ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
                ticks = manager.Queue()
                futs = {pool.submit(_worker, str(model_file), config, name, seed, str(out_dir), ticks): (name, seed) for name, seed in pairs}
                pending = set(futs)
                while pending:
                    try:
                        name, seed, v = ticks.get(timeout=0.5)
                        bar.update(1)
                        bar.set_postfix(method=name, seed=seed, value_per_agent=f"{v:.3f}")
                    except queue.Empty:
                        pass
                    for f in [f for f in pending if f.done()]:
                        pending.discard(f)
                        done[futs[f]] = f.result()
                while not ticks.empty():
                    ticks.get()
                    bar.update(1)
    finally:
        bar.close()
    runs = {name: [done[(name, seed)] for seed in range(config.seeds)] for name in config.methods}
    replay_dirs = {name: rs[0].replay_dir for name, rs in runs.items() if rs[0].replay_dir is not None}
    sumo_doc = sumo_scores(replay_dirs, out_dir / "sumo", sumo, progress=progress) if sumo is not None else None
    table = _table(model, str(model_file), config, task, runs, sumo_doc)
    outputs = _write_outputs(out_dir, model, task, config, runs, table)
    return BenchmarkResult(out_dir, table, outputs)


def _table(model: Model, model_file: str, config: BenchmarkConfig, task: DedpTask, runs: dict[str, list[MethodRun]],
           sumo_doc: dict | None) -> dict:
    from dedp_sumo.learners.common import CONVERGENCE

    pop = max(task.population, 1.0)
    methods = {}
    for name, rs in runs.items():
        vals = np.array([r.final_value for r in rs])
        ec = [r.train.epochs_to_converge() for r in rs]
        std = float(vals.std(ddof=1)) if len(vals) > 1 else 0.0
        epv = [r.ep_value for r in rs if r.ep_value is not None]
        local = [r.local_value for r in rs if r.local_value is not None]
        methods[name] = {
            "label": LABELS[name],
            "trpe_mean": float(vals.mean()),
            "trpe_std": std,
            "epochs_to_converge": float(np.mean(ec)),
            "wall_s": float(np.mean([r.train.wall_s for r in rs])),
            **_sumo_fields(name, sumo_doc),
            "trpe_per_agent_mean": float(vals.mean() / pop),
            "trpe_per_agent_std": std / pop,
            "trpe_se_mean": float(np.mean([r.final_se for r in rs])),
            "trpe_initial": float(np.mean([r.train.values[0] for r in rs])),
            "trpe_ep_mean": float(np.mean(epv)) if epv else None,
            **({"trpe_local_mean": float(np.mean(local)), "trpe_local_std": float(np.std(local, ddof=1)) if len(local) > 1 else 0.0}
               if local else {}),
            "per_seed": {"trpe": vals.tolist(), "trpe_se": [r.final_se for r in rs], "epochs_to_converge": ec,
                         "wall_s": [r.train.wall_s for r in rs], "trpe_ep": [r.ep_value for r in rs]},
        }
    return {
        "scenario": model.name,
        "model_file": model_file,
        "model": {k: v for k, v in model.summary().items() if k != "phases_per_signal"},
        "controls": list(task.control_kinds),
        "seeds": config.seeds,
        "epochs": config.epochs,
        "trpe": ("total reward per episode (all individuals, Charypar-Nagel weights of model/reward.py): the Monte Carlo mean "
                 f"over {config.final_runs} runs of the stochastic DEDP sampler under the learned deterministic policy, seed "
                 "2000+s for benchmark seed s (common random numbers across methods); trpe_mean/trpe_std are the mean and "
                 "sample standard deviation over seeds; trpe_ep_mean is the EP forward pass's value of the same policies"),
        "convergence": CONVERGENCE + f"; evaluated every {config.eval_every} epochs on {config.eval_runs} runs (seed 1000+s)",
        "wall_s": "training time per seed in seconds, evaluation excluded",
        "epoch": {"ep": f"one {config.ep_inference} evaluation + gradient step (optimize's other defaults)", "pg": "one batch of 32 sampler runs + one Adam step",
                  "ac": "one batch of 8 parallel episodes with DDPG updates", "gps": "one iLQR iteration on the fluid model + one supervised fit"},
        "sumo_score": _sumo_definition(sumo_doc),
        "sumo": sumo_doc,
        "trpe_local": "GPS only: the same evaluation of iLQR's time-varying local controller (a diagnosis, not a global policy)",
        "config": {k: (list(v) if isinstance(v, tuple) else v) for k, v in asdict(config).items()},
        "methods": methods,
    }


def _sumo_fields(name: str, sumo_doc: dict | None) -> dict:
    """A method's columns measured in SUMO (None where SUMO was not run)."""
    row = (sumo_doc or {}).get("policies", {}).get(name, {})
    ci = row.get("interval95", {})
    return {"sumo_score": (sumo_doc or {}).get("scores", {}).get(name),
            "sumo_score_ci95": ci.get(sumo_doc["metric"]) if sumo_doc else None,
            "sumo_delay_s": row.get("delay_s"),
            "sumo_trpe_per_agent": row.get("reward"),
            "sumo_trpe_per_agent_ci95": ci.get("reward")}


def _sumo_definition(sumo_doc: dict | None) -> str:
    if sumo_doc is None:
        return "not measured (--sumo-runs 0, or the model names no SUMO or MATSim scenario)"
    what = ("Charypar-Nagel score per agent (activity plans replayed as stops)" if sumo_doc["metric"] == "score"
            else "model reward per agent on the counts SUMO measured")
    return (f"SUMO's mean {what} of seed 0's learned policy (replay/NAME), over SUMO seeds {sumo_doc['seeds']} "
            f"({sumo_doc['backend']} backend); sumo_score_ci95 is its 95% interval over those seeds; sumo_trpe_per_agent "
            "is the total reward per episode measured in SUMO: the model's reward (model/reward.py) on the counts per "
            "location and minute that SUMO measured, per agent; sumo_delay_s the average delay (timeLoss + departDelay); "
            "the full report is sumo/report.md")


def rescore(out_dir: Path, sumo: SumoScoring, *, progress: bool = True) -> BenchmarkResult:
    """Replay a finished benchmark DIR's policies in SUMO again, without training.

    Every ``replay/NAME`` RUN_DIR's SUMO-native files are rewritten from the tables in
    its ``policy.pt`` (so that they follow the current export, for example after the
    MATSim -> SUMO conversion changed), then :func:`sumo_scores` replays them, and
    ``table.json`` / ``table.md`` get the new SUMO columns; everything learned stays
    as it was."""
    sumo.validate()
    out_dir = Path(out_dir)
    tf = out_dir / "table.json"
    try:
        table = json.loads(tf.read_text())
        model_file, controls, names = table["model_file"], table["controls"], list(table["methods"])
    except FileNotFoundError:
        raise ConfigError(f"{tf}: not found; pass the DIR of a finished 'dedp-sumo benchmark'") from None
    except (json.JSONDecodeError, KeyError, TypeError) as e:
        raise ModelFormatError(f"{tf}: unreadable benchmark table ({type(e).__name__}: {e}); rerun the benchmark") from None
    model = load_model(Path(model_file))
    check_replayable(model, Path(model_file), sumo)
    replay_dirs = {}
    for name in names:
        rd = RunDir(out_dir / "replay" / name)
        if rd.output(POLICY) is None:
            raise ConfigError(f"{rd.file(POLICY)}: not found; the benchmark ran with --no-replay, rerun it without")
        tables = {k: (v.cpu().numpy() if isinstance(v, torch.Tensor) else v) for k, v in rd.read_policy()["tables"].items()}
        _write_replay_files(rd, model, model_file, tables, controls)
        replay_dirs[name] = rd.path
    sumo_doc = sumo_scores(replay_dirs, out_dir / "sumo", sumo, progress=progress)
    for name in names:
        table["methods"][name].update(_sumo_fields(name, sumo_doc))
    table["sumo_score"], table["sumo"] = _sumo_definition(sumo_doc), sumo_doc
    with atomic_write(tf) as fh:
        json.dump(table, fh, indent=2)
    with atomic_write(out_dir / "table.md") as fh:
        fh.write(_markdown(table))
    return BenchmarkResult(out_dir, table, ("table.json", "table.md", "sumo"))


# ----------------------------------------------------------------------------- outputs
def location_groups(model: Model) -> dict[str, list[int]]:
    """Model location indices per class for the distribution plot: "at home" (the
    facilities where tours start and end), "at work", any other activity type, and
    "on roads"."""
    tour_types = {model.locations[a.activities[0].facility].activity for a in model.agents
                  if len(a.activities) > 2 and a.activities[0].type == a.activities[-1].type}
    names = {"w": "work", "work": "work", "h": "home", "home": "home"}
    groups: dict[str, list[int]] = {}
    for i, loc in enumerate(model.locations):
        if loc.is_link:
            continue
        label = "at home" if loc.activity in tour_types else f"at {names.get(loc.activity, loc.activity) or 'facilities'}"
        groups.setdefault(label, []).append(i)
    if len(groups) > 4:
        keep = dict(list(groups.items())[:3])
        keep["at other activities"] = [i for k, v in groups.items() if k not in keep for i in v]
        groups = keep
    groups["on roads"] = list(model.road_links)
    return groups


def _write_outputs(out_dir: Path, model: Model, task: DedpTask, config: BenchmarkConfig, runs: dict, table: dict) -> tuple[str, ...]:
    with atomic_write(out_dir / "table.json") as fh:
        json.dump(table, fh, indent=2)
    with atomic_write(out_dir / "table.md") as fh:
        fh.write(_markdown(table))
    with atomic_write(out_dir / "curves.csv") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "seed", "epoch", "value", "se", "train_value", "wall_s"])
        for name, rs in runs.items():
            for r in rs:
                for h in r.train.history:
                    w.writerow([name, r.train.seed, h["epoch"], repr(h["value"]), repr(h["se"]),
                                "" if h["train_value"] is None else repr(h["train_value"]), f"{h['wall_s']:.3f}"])
    _plot_curves(out_dir / "curves.png", model, task, runs)
    _plot_distribution(out_dir / "distribution.png", model, runs)
    return ("table.json", "table.md", "curves.csv", "curves.png", "distribution.png") + (("replay",) if config.replay else ())


def _markdown(table: dict) -> str:
    n = table["model"]["agents"]
    lines = [f"# Benchmark: {table['scenario']} ({table['model']['locations']} locations, {n} individuals, "
             f"{table['model']['steps']} steps), {table['seeds']} seeds x {table['epochs']} epochs", "",
             "| method | TRPE (mean +- sd over seeds) | per individual | MC s.e. | EP-model value | epochs to converge | wall s / seed "
             "| SUMO score | SUMO TRPE per individual | SUMO delay s |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, m in table["methods"].items():
        epv = "-" if m["trpe_ep_mean"] is None else f"{m['trpe_ep_mean']:.1f}"
        sumo = "-" if m["sumo_score"] is None else f"{m['sumo_score']:.3f}"
        ci = m.get("sumo_score_ci95")
        if m["sumo_score"] is not None and ci and ci[0] is not None:
            sumo += f" [{ci[0]:.3f}, {ci[1]:.3f}]"
        delay = "-" if m.get("sumo_delay_s") is None else f"{m['sumo_delay_s']:.1f}"
        strpe = "-" if m.get("sumo_trpe_per_agent") is None else f"{m['sumo_trpe_per_agent']:.2f}"
        ci = m.get("sumo_trpe_per_agent_ci95")
        if m.get("sumo_trpe_per_agent") is not None and ci and ci[0] is not None:
            strpe += f" [{ci[0]:.2f}, {ci[1]:.2f}]"
        lines.append(f"| {m['label']} | {m['trpe_mean']:.1f} +- {m['trpe_std']:.1f} | {m['trpe_per_agent_mean']:.3f} +- {m['trpe_per_agent_std']:.3f} "
                     f"| {m['trpe_se_mean']:.1f} | {epv} | {m['epochs_to_converge']:.1f} | {m['wall_s']:.0f} | {sumo} | {strpe} | {delay} |")
    sumo_doc = table.get("sumo")
    if sumo_doc:
        for ref, row in sumo_doc["policies"].items():
            if ref not in table["methods"] and row.get(sumo_doc["metric"]) is not None:
                lines += ["", f"SUMO reference `{ref}` (the scenario's own schedule, same seeds): score {row[sumo_doc['metric']]:.3f}, "
                              + (f"TRPE per individual {row['reward']:.2f}, " if row.get("reward") is not None else "")
                              + f"delay {row['delay_s']:.1f} s."]
        for f in sumo_doc.get("failed") or []:
            lines += ["", f"SUMO run failed: {f['policy']} seed {f['seed']}: {f['reason']}"]
    local = {n: m for n, m in table["methods"].items() if "trpe_local_mean" in m}
    for n, m in local.items():
        lines += ["", f"GPS's iLQR local controller (time-varying, not a global policy; a diagnosis of the supervised fit): "
                      f"TRPE {m['trpe_local_mean']:.1f} +- {m['trpe_local_std']:.1f}."]
    lines += ["", f"Initial policy (the scenario's own schedule, epoch 0): TRPE {next(iter(table['methods'].values()))['trpe_initial']:.1f} "
              f"on the evaluation runs.", "", f"* TRPE: {table['trpe']}.", f"* Convergence: {table['convergence']}.",
              f"* Wall time: {table['wall_s']}.", f"* SUMO score: {table['sumo_score']}.", ""]
    return "\n".join(lines)


def _plot_curves(path: Path, model: Model, task: DedpTask, runs: dict) -> None:
    from dedp_sumo.plotting import pyplot, save_png

    plt = pyplot()

    pop = max(task.population, 1.0)
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, rs in runs.items():
        ep = np.asarray(rs[0].train.epochs)
        v = np.array([r.train.values for r in rs]) / pop
        m, s = v.mean(0), (v.std(0, ddof=1) if len(rs) > 1 else np.zeros(v.shape[1]))
        line, = ax.plot(ep, m, label=LABELS[name], marker="." if len(ep) < 40 else None)
        ax.fill_between(ep, m - s, m + s, color=line.get_color(), alpha=0.2)
    ax.set_xlabel("epoch")
    ax.set_ylabel("total reward per episode, per individual")
    ax.set_title(f"{model.name}: value per epoch (mean +- sd over {len(next(iter(runs.values())))} seeds)")
    ax.grid(alpha=0.3)
    ax.legend()
    save_png(fig, path)


def _plot_distribution(path: Path, model: Model, runs: dict) -> None:
    from dedp_sumo.plotting import pyplot, save_png

    plt = pyplot()

    groups = location_groups(model)
    n = len(runs)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n + 0.5, 3.4), sharey=True, squeeze=False)
    hours = (model.time.begin_s + model.time.step_s * np.arange(model.time.steps + 1)) / 3600.0
    for ax, (name, rs) in zip(axes[0], runs.items()):
        mean = np.mean([r.mean_counts for r in rs], axis=0)  # [H+1, M]
        for label, idx in groups.items():
            ax.plot(hours, mean[:, idx].sum(1), label=label)
        ax.set_title(LABELS[name])
        ax.set_xlabel("hour of day")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("individuals (Monte Carlo mean)")
    axes[0][-1].legend(fontsize=8)
    fig.suptitle(f"{model.name}: where people are under each learned policy")
    save_png(fig, path)


# ----------------------------------------------------------------------------- CLI
def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", type=Path, nargs="?", help="a bundled scenario folder (e.g. networks/synthtown) or a model file")
    p.add_argument("--rescore", action="store_true",
                   help="train nothing: replay the policies of the finished benchmark DIR (-o) in SUMO again and update its table")
    p.add_argument("--methods", default=",".join(METHODS), help=f"comma list of {','.join(METHODS)} (default all)")
    p.add_argument("--seeds", type=int, default=5, help="seeds per method (default 5)")
    p.add_argument("--epochs", type=int, default=100, help="training epochs per method and seed (default 100)")
    p.add_argument("--eval-every", type=int, default=5, help="epochs between evaluations for the curves (default 5)")
    p.add_argument("--eval-runs", type=int, default=16, help="sampler runs per curve evaluation (default 16)")
    p.add_argument("--final-runs", type=int, default=200, help="sampler runs for the final value (default 200)")
    p.add_argument("--controls", default=None, help="comma list of departures,routes,signals (default: all the model has)")
    p.add_argument("--sample-factor", type=float, default=None, help="for a scenario folder: override its config.xml's qsim flowCapacityFactor (default 1 without it)")
    p.add_argument("--ep-inference", choices=("ep", "meanfield"), default="ep",
                   help="how the ep method evaluates its policy: EP (default, the paper's) or mean field (optimize's default)")
    p.add_argument("--no-ep-value", action="store_true", help="skip the EP forward-pass value of each final policy")
    p.add_argument("--no-replay", action="store_true", help="do not write replay/NAME RUN_DIRs")
    p.add_argument("--jobs", type=int, default=None,
                   help="(method, seed) pairs trained at once, same results: processes (default 1), or with --backend ray "
                        "the CPUs of the local Ray (default: CPU count) or the most tasks in flight on a cluster (default: all)")
    p.add_argument("--sumo-runs", type=int, default=None,
                   help="SUMO seeds per method for sumo_score (default 5 when the model has a SUMO or MATSim scenario; 0: skip SUMO)")
    p.add_argument("--sumo-seed", type=int, default=0, help="first SUMO seed")
    p.add_argument("--sumo-end", type=float, default=None, help="simulate only until this time (s), for quick checks")
    p.add_argument("--sumo-timeout", type=float, default=DEFAULT_TIMEOUT_S, help="seconds before a SUMO run counts as hung")
    p.add_argument("--workers", type=int, default=None, help="parallel SUMO runs (default: CPU count)")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="where the training pairs and the SUMO runs execute: local processes (default) or Ray tasks, one per "
                        "(method, seed) and per SUMO run, with the same results (pip install 'dedp-sumo[ray]')")
    p.add_argument("--ray-address", default=None, metavar="ADDRESS",
                   help="with --backend ray: an existing cluster (ray://HEAD:10001, HEAD:6379 or auto); default: a local Ray")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("-o", "--output", type=Path, required=True, help="DIR for table.json, table.md, curves.png, distribution.png")
    p.set_defaults(run=_run)


def _scenario_replayable(scenario: Path, sample_factor: float | None) -> bool:
    """Whether the SCENARIO argument leads to a model SUMO can replay (cheap: a folder
    or source file always does; a model file is read)."""
    scenario = Path(scenario)
    if scenario.is_dir() or (scenario.is_file() and not scenario.name.endswith((".json", ".json.gz"))):
        return True
    return scenario.is_file() and replayable(load_model(scenario))


def _run(args) -> int:
    if args.rescore:
        return _run_rescore(args)
    if args.scenario is None:
        raise ConfigError("benchmark: give a SCENARIO (a bundled scenario folder or a model file), or --rescore -o DIR")
    cfg = BenchmarkConfig(
        methods=tuple(m.strip() for m in args.methods.split(",") if m.strip()), seeds=args.seeds, epochs=args.epochs,
        eval_runs=args.eval_runs, eval_every=args.eval_every, final_runs=args.final_runs,
        controls=tuple(c.strip() for c in args.controls.split(",") if c.strip()) if args.controls else None,
        ep_value=not args.no_ep_value, replay=not args.no_replay, ep_inference=args.ep_inference,
    )
    if args.ray_address and args.backend != "ray":
        raise ConfigError(f"--ray-address {args.ray_address}: needs --backend ray")
    if args.sumo_runs and args.no_replay:
        raise ConfigError("--no-replay leaves SUMO nothing to replay; drop it, or pass --sumo-runs 0")
    runs = 0 if args.no_replay else args.sumo_runs
    if runs is None:  # SUMO by default, where there is a scenario to replay
        runs = 5 if _scenario_replayable(args.scenario, args.sample_factor) else 0
        if runs == 0:
            print(f"{args.scenario}: no SUMO or MATSim scenario behind it; sumo_score stays null (import it from one to score in SUMO)",
                  file=sys.stderr)
    sumo = None if runs == 0 else _sumo_scoring(args, runs)
    t0 = time.perf_counter()
    res = benchmark(args.scenario, args.output, cfg, sample_factor=args.sample_factor, progress=not args.no_progress, jobs=args.jobs,
                    sumo=sumo, backend=args.backend, ray_address=args.ray_address)
    for name, m in res.table["methods"].items():
        print(f"{name}: trpe {m['trpe_mean']:.2f} +- {m['trpe_std']:.2f} ({m['trpe_per_agent_mean']:.3f} per individual), "
              f"converged in {m['epochs_to_converge']:.1f} epochs, {m['wall_s']:.1f} s per seed"
              + ("" if m["sumo_score"] is None else f", SUMO score {m['sumo_score']:.3f}"))
    print(f"{res.out_dir}: wrote {', '.join(res.outputs)} in {time.perf_counter() - t0:.0f} s")
    return 0


def _sumo_scoring(args, runs: int) -> SumoScoring:
    return SumoScoring(runs=runs, seed=args.sumo_seed, workers=args.workers, backend=args.backend, ray_address=args.ray_address,
                       timeout_s=args.sumo_timeout, end_s=args.sumo_end)


def _run_rescore(args) -> int:
    if args.scenario is not None:
        raise ConfigError(f"--rescore replays the policies of -o {args.output}; drop the SCENARIO '{args.scenario}'")
    if args.sumo_runs == 0 or args.no_replay:
        raise ConfigError("--rescore replays in SUMO; drop --sumo-runs 0 / --no-replay")
    t0 = time.perf_counter()
    res = rescore(args.output, _sumo_scoring(args, args.sumo_runs or 5), progress=not args.no_progress)
    for name, m in res.table["methods"].items():
        print(f"{name}: SUMO score {m['sumo_score']}, SUMO TRPE per individual {m['sumo_trpe_per_agent']}")
    print(f"{res.out_dir}: rewrote {', '.join(res.outputs)} in {time.perf_counter() - t0:.0f} s")
    return 0

"""``dedp-sumo optimize``: learn control rates with the EP optimizer.

RUN_DIR receives the policy file, ``training.csv`` (epoch,value,wall_s),
``prediction.csv`` (expected count per location and step under the final policy),
``training.png`` and SUMO-native ``signals.add.xml`` / ``routes.rou.xml`` for the
controls optimised (and, for a MATSim model, ``plans.xml.gz``: MATSim's population).
A checkpoint is written atomically after every epoch; Ctrl-C or SIGTERM stops at the end of the running epoch (a second one at once, back to the
last complete epoch) and writes the outputs of the last complete epoch, and
``--resume`` continues from the checkpoint.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import sys
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np

from dedp_sumo.errors import ConfigError, XMLFormatError
from dedp_sumo.filenames import find_path
from dedp_sumo.inference.options import ENGINE_ENV, ENGINES, EngineOptions
from dedp_sumo.model.delay import predicted_delay
from dedp_sumo.model.io import load_model
from dedp_sumo.optim.driver import REWARDS, SIGNAL_TIMINGS, EPOptimizer, OptimizeConfig, resolve_signal_timing, saved_config
from dedp_sumo.optim.export import policy_doc, policy_tables
from dedp_sumo.optim.confirm import DEFAULT_RUNS, Confirmation, ConfirmOptions, confirm_seeds, skip_reason, skipped
from dedp_sumo.optim.confirm import confirm as confirm_in_sumo
from dedp_sumo.optim.fallback import MIN_GAIN_S_PER_AGENT
from dedp_sumo.optim.policies import CONTROLS, CYCLES
from dedp_sumo.rundir import CHECKPOINT, PLANS, PLOT, POLICY, PREDICTION, ROUTES, RUN_JSON, SIGNALS, TRAINING, RunDir, check_model


@dataclass(frozen=True)
class OptimizeResult:
    run_dir: Path
    epochs: int
    value: float
    interrupted: bool
    outputs: tuple[str, ...]


def optimize(model_file: Path, run_dir: Path, config: OptimizeConfig, *, resume: bool = False, progress: bool = True,
             fallback_margin_s: float | None = MIN_GAIN_S_PER_AGENT,
             notify: Callable[[str], None] | None = None, bundle_model: bool = False,
             engine: str | None = None, confirm: ConfirmOptions = ConfirmOptions()) -> OptimizeResult:
    """``fallback_margin_s``: see :func:`write_outputs` (None keeps the learned controls
    whatever the model predicts).  ``confirm``: how learned signals are confirmed in
    SUMO before they are written (:mod:`dedp_sumo.optim.confirm`; ``runs`` 0 trusts the
    model).  ``engine``: ``fused`` or ``torch`` (None: the environment's
    :class:`~dedp_sumo.inference.options.EngineOptions`; a resumed run keeps its own,
    see :func:`_resumed_engine`).  ``notify`` receives warnings
    about the model (its time step too coarse for its links) before the run starts, and
    the confirmation's progress line.  ``bundle_model``
    copies the model file into RUN_DIR (a resumed run that bundled keeps doing so)."""
    if resume:
        bundle_model = _check_same_model(Path(run_dir), Path(model_file)) or bundle_model
    model = load_model(model_file)
    warning = model.resolution_warning()
    if warning and notify:
        notify(warning)
    run_dir = Path(run_dir)
    rd = RunDir(run_dir)
    _check_scenario(model, Path(model_file), config, confirm, fallback_margin_s)
    if resume:
        state = rd.read_checkpoint()
        saved = saved_config(state["config"])
        for k in ("controls", "policy", "method", "inference", "objective", "seed", "route_interval_s", "signal_interval_s",
                  "signal_timing", "lost_time_s"):
            if k == "signal_timing" and config.signal_timing == "auto":
                continue  # the run's own, as it resolved it
            if getattr(saved, k) != getattr(config, k):
                raise ConfigError(f"--resume: {k} was {getattr(saved, k)!r} in {rd.file(CHECKPOINT)}, now {getattr(config, k)!r}; use the same options")
        if config.reward is not None and config.reward != saved.reward:
            raise ConfigError(f"--resume: reward was {saved.reward!r} in {rd.file(CHECKPOINT)}, now {config.reward!r}; use the same options")
        config = replace(saved, epochs=config.epochs, max_epochs=config.max_epochs, device=config.device)
    elif rd.has_checkpoint():
        raise ConfigError(f"{run_dir}: holds a run already; pass --resume to continue it or choose another -o")
    else:
        config = replace(config, signal_timing=resolve_signal_timing(model, config))  # run.json records what ran
    options = EngineOptions.from_env()
    options = replace(options, engine=engine) if engine is not None else options
    if resume:
        chose = engine is not None or bool(os.environ.get(ENGINE_ENV, "").strip())
        options = _resumed_engine(state.get("engine"), options, chose, rd.file(CHECKPOINT))
    opt = EPOptimizer(model, config, options)  # checks the options before RUN_DIR exists: a bad one leaves nothing
    run_dir.mkdir(parents=True, exist_ok=True)
    if resume:
        opt.load_state_dict(state)

    interrupted = False
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    stop_requested = []

    def on_stop(signum, frame):
        # the first Ctrl-C or SIGTERM stops at the end of the running epoch, after its
        # checkpoint (an exception raised anywhere in an epoch could land inside torch's
        # or the checkpoint writer's own code); a second one stops at once
        if stop_requested:
            raise KeyboardInterrupt
        stop_requested.append(signum)

    for sig in previous:
        signal.signal(sig, on_stop)
    bar = None
    try:
        from tqdm.auto import tqdm

        target = config.epochs if config.epochs is not None else config.max_epochs
        bar = tqdm(total=target, initial=opt.epoch_index, desc="optimize", unit="epoch", disable=not progress, file=sys.stderr)

        def on_epoch(o: EPOptimizer) -> None:
            rd.write_checkpoint({**o.state_dict(), "model_file": str(model_file)})
            bar.update(1)
            bar.set_postfix(value=f"{o.history[-1]['value']:.2f}", per_agent=f"{o.history[-1]['value'] / o.population:.3f}")
            if stop_requested:
                raise KeyboardInterrupt

        opt.run(on_epoch)
    except KeyboardInterrupt:
        interrupted = True
        # roll back to the last complete epoch so outputs match the checkpoint
        if rd.has_checkpoint():
            opt.load_state_dict(rd.read_checkpoint())
    finally:
        if bar is not None:
            bar.close()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    outputs = write_outputs(opt, run_dir, str(model_file), fallback_margin_s=fallback_margin_s, bundle_model=bundle_model,
                            confirm=confirm, progress=progress, notify=notify)
    value = rd.read_meta()["value"]  # the initial policy's after no epoch
    return OptimizeResult(run_dir, opt.epoch_index, value, interrupted, outputs)


def _resumed_engine(saved: str | None, options: EngineOptions, chose: bool, where) -> EngineOptions:
    """``--resume`` continues on the engine the run began with (``saved``, from the
    checkpoint): the torch and fused paths differ in rounding, so a run continued on the
    other would not be the uninterrupted one.  ``chose``: --engine or DEDP_ENGINE gave
    ``options.engine``; a different choice is refused.  A checkpoint without the record
    predates the fused default: its run took torch unless one was chosen (and is again)."""
    if saved is None:
        return options if chose else replace(options, engine="torch")
    if chose and options.engine != saved:
        raise ConfigError(f"--resume: engine was {saved!r} in {where}, now {options.engine!r}; use the same engine")
    return replace(options, engine=saved)


def _check_scenario(model, model_file: Path, config: OptimizeConfig, confirm: ConfirmOptions,
                    fallback_margin_s: float | None) -> None:
    """Before the first epoch: the SUMO scenario that will confirm learned signals must
    be found (a one-line error now, not after the optimization)."""
    if confirm.runs == 0 or fallback_margin_s is None or not model.signals or skip_reason(model) is not None:
        return
    if not {"signals", CYCLES} & set(config.controls):
        return
    import tempfile

    from dedp_sumo.replay.scenario import scenario_for_model

    with tempfile.TemporaryDirectory(prefix="dedp-sumo-confirm-") as tmp:
        try:
            scenario_for_model(model, model_file, Path(tmp))
        except ConfigError as e:
            raise ConfigError(f"{e}; or pass --confirm-runs 0 to trust the model") from None


def write_outputs(opt: EPOptimizer, run_dir: Path, model_file: str, *, fallback_margin_s: float | None = MIN_GAIN_S_PER_AGENT,
                  bundle_model: bool = False, confirm: ConfirmOptions = ConfirmOptions(0), progress: bool = True,
                  notify: Callable[[str], None] | None = None) -> tuple[str, ...]:
    """Write RUN_DIR's outputs for the optimizer's current policy.

    Unless ``fallback_margin_s`` is None, the learned controls are first compared in
    the model with the scenario's own (:mod:`dedp_sumo.optim.fallback`): a control kind
    whose predicted gain is not above the margin (seconds of travel per agent) falls
    back, so that replaying RUN_DIR runs the scenario's own programs, routes or
    schedule: ``signals.add.xml`` then holds the programs' own timings (a comment says
    why), and a route file that would carry only the scenario's own is not written (a
    stale one is removed).
    Learned signals the fallback kept are then replayed in SUMO beside the programs on
    ``confirm.runs`` seeds (:mod:`dedp_sumo.optim.confirm`; 0, the default here, trusts
    the model) and fall back too unless SUMO confirms their gain; SUMO writes into a
    temporary folder, and RUN_DIR is written only afterwards, so a failure there leaves
    it as it was.  ``notify`` receives the progress line and why a model is not confirmed.
    ``prediction.csv`` is the model's prediction under what the outputs hold, and
    run.json's ``predicted_delay`` its mean delay per vehicle (:mod:`dedp_sumo.model.delay`).
    ``run.json`` records the decision under ``fallback`` (and SUMO's under ``confirm``), and the model file relative
    to RUN_DIR with its sha256 (``bundle_model``: a copy in RUN_DIR;
    :meth:`dedp_sumo.rundir.RunDir.model_record`)."""
    from dedp_sumo.optim.fallback import adaptive_signals, decide, overrule

    model = opt.model
    decision = decide(opt, fallback_margin_s) if fallback_margin_s is not None else None
    signal_kinds = [k for k in ("signals", CYCLES) if k in opt.config.controls]
    # adaptive programs are kept as they are unless the fallback is off
    adaptive = set(adaptive_signals(model)) if decision is not None and signal_kinds else set()
    # the decision evaluated what the outputs hold already (the learned policy where nothing changed)
    traj = decision.trajectory if decision is not None else opt.evaluate()
    tables = policy_tables(opt, traj)
    confirmation = None
    learned_signals = [k for k in signal_kinds if decision is not None and k in decision.kinds and k not in decision.fallen_back]
    if confirm.runs > 0 and learned_signals and model.signals and len(adaptive) < len(model.signals):
        confirmation = _confirm_signals(opt, decision, tables, model_file, confirm, learned_signals, adaptive,
                                        progress=progress, notify=notify)
        if confirmation.refuted:
            decision = overrule(opt, decision, learned_signals)
            traj = decision.trajectory
            tables = policy_tables(opt, traj)
    fallen = decision.fallen_back if decision is not None else ()
    if fallen or adaptive:
        tables = _own_tables(opt, tables, fallen)
    rd = RunDir(run_dir)
    rd.write_policy(policy_doc(opt, tables, model_file))
    rd.write_training(opt.history)
    counts = opt.link_counts(traj.mean)
    rd.write_prediction(model, counts)
    _plot_training(opt, rd.file(PLOT))
    written, omitted = _write_sumo_files(opt, rd, model_file, decision, tables, adaptive, confirmation)
    written = [POLICY, TRAINING, PREDICTION, PLOT] + written
    rd.remove(*omitted)  # a stale file would be replayed as dedp
    # without an epoch (--epochs 0) the value is the initial policy's, as evaluated above
    value = float(opt.history[-1]["value"]) if opt.history else \
        float(decision.value_learned if decision is not None else traj.value)
    doc = {"epochs": opt.epoch_index, "value": value, "value_per_agent": value / opt.population,
           "reward": opt.reward, "config": asdict(opt.config), "engine": {**asdict(opt.engine_options), "ran": opt.engine.ran()},
           "outputs": written,
           # what validate sets against SUMO's delay of the replayed dedp policy
           "predicted_delay": predicted_delay(model, counts, tables["planned_curve"], tables["departure_curve"],
                                              _replayed_routes(opt, tables, decision))}
    if opt.ep_refreshes:
        doc["ep_sweeps"] = opt.ep_refreshes  # per message refresh: the sweeps EP ran to converge
    if decision is not None:
        doc["fallback"] = {**decision.to_json(), "omitted": omitted}
    if signal_kinds and model.signals:
        doc["confirm"] = confirmation.to_json() if confirmation is not None else \
            {"runs": confirm.runs, "decision": "not run", "reason": _why_not_confirmed(confirm, decision, adaptive, model)}
    if opt.cycle_search is not None:
        doc["cycle_search"] = opt.cycle_search
    rd.write_meta(doc, Path(model_file), bundle=bundle_model)
    return tuple(written)


def _replayed_routes(opt, tables: dict, decision) -> dict | None:
    """The routes the route file gives the legs where the run learned them (None: every
    leg drives the demand's own), as :func:`_write_sumo_files` writes them."""
    fallen = decision.fallen_back if decision is not None else ()
    if "routes" not in opt.config.controls or "routes" in fallen or not opt.model.diverges or not opt.model.agents:
        return None
    from dedp_sumo.replay.sumo_outputs import learned_trips

    departures = "departures" in opt.config.controls and "departures" not in fallen
    return learned_trips(opt.model, tables, departures=departures)[1]


def _own_tables(opt, tables, fallen):
    from dedp_sumo.optim.fallback import own_tables

    return own_tables(opt, tables, fallen)


def _why_not_confirmed(confirm: ConfirmOptions, decision, adaptive, model) -> str:
    if confirm.runs == 0:
        return "--confirm-runs 0: the model is trusted"
    if decision is None:
        return "--no-fallback: the learned controls are written whatever the model or SUMO says"
    if len(adaptive) == len(model.signals):
        return "every signal keeps its own adaptive program"
    return "no learned signal plan was kept by the fallback: the programs are written"


def _confirm_signals(opt, decision, tables: dict, model_file: str, options: ConfirmOptions, kinds, adaptive, *,
                     progress: bool, notify: Callable[[str], None] | None) -> Confirmation:
    """Replay the learned signals and the programs in SUMO (:mod:`dedp_sumo.optim.confirm`)."""
    import tempfile

    from dedp_sumo.replay.scenario import scenario_for_model

    reason = skip_reason(opt.model)
    if reason is not None:
        if notify is not None:
            notify(f"confirm: {reason}")
        return skipped(options.runs, reason, kinds)
    seeds = confirm_seeds(opt.config.seed, options.runs)
    with tempfile.TemporaryDirectory(prefix="dedp-sumo-confirm-") as tmp:
        tmp = Path(tmp)
        scenario = scenario_for_model(opt.model, Path(model_file), tmp / "work")
        learned, programs = RunDir(tmp / "learned"), RunDir(tmp / "programs")
        learned.path.mkdir()
        programs.path.mkdir()
        # what RUN_DIR would hold either way: the same route file, the two signal files
        held = _own_tables(opt, tables, decision.fallen_back) if decision.fallen_back or adaptive else tables
        files, _ = _write_sumo_files(opt, learned, model_file, decision, held, adaptive, None)
        own = _own_tables(opt, tables, tuple(decision.fallen_back) + tuple(kinds))
        _write_sumo_files(opt, programs, model_file, replace(decision, fallen_back=tuple(decision.fallen_back) + tuple(kinds)),
                          own, adaptive, None, trips=False)
        return confirm_in_sumo(scenario, opt.model, learned.file(SIGNALS), programs.file(SIGNALS),
                               learned.file(ROUTES) if ROUTES in files else None, seeds, tmp / "runs", options, kinds,
                               progress=progress, notify=notify)


def _write_sumo_files(opt, rd: RunDir, model_file: str, decision, tables: dict, adaptive: set,
                      confirmation: Confirmation | None, *, trips: bool = True) -> tuple[list[str], list[str]]:
    """``signals.add.xml`` and the trip files for what ``decision`` keeps, into ``rd``;
    returns (the names written, the trip files to remove)."""
    model = opt.model
    fallen = decision.fallen_back if decision is not None else ()
    signal_kinds = [k for k in ("signals", CYCLES) if k in opt.config.controls]
    written: list[str] = []
    omitted: list[str] = []
    if signal_kinds and model.signals:
        # always a file SUMO loads: the learned programs, or the scenario's own with why
        from dedp_sumo.replay.sumo_outputs import write_signal_programs

        kept_own = all(k in fallen for k in signal_kinds)
        sig_model, green = model, tables["green"]
        scale, shift = tables.get("cycle_scale"), tables.get("offset_shift")
        if adaptive:
            # only the fixed-time programs are rewritten; SUMO keeps running the others
            keep = [i for i in range(len(model.signals)) if i not in adaptive]
            rows = np.concatenate([np.arange(sum(len(s.green_phases) for s in model.signals[:i]),
                                             sum(len(s.green_phases) for s in model.signals[:i + 1])) for i in keep] or
                                  [np.zeros(0, dtype=int)])
            sig_model, green = replace(model, signals=tuple(model.signals[i] for i in keep)), np.asarray(green)[rows]
            scale, shift = (None if a is None else np.asarray(a)[keep] for a in (scale, shift))
        write_signal_programs(sig_model, green, tables["signal_interval_s"], rd.file(SIGNALS), scale, shift,
                              why=_signals_note(decision, kept_own, [model.signals[i].id for i in sorted(adaptive)],
                                                confirmation, _programs_run(model)))
        written.append(SIGNALS)
    if trips and ("departures" in opt.config.controls or "routes" in opt.config.controls) and model.agents:
        # the route file carries departures and routes; it is left out when every
        # kind it would carry is the scenario's own; so is a MATSim model's plans.xml.gz
        carried = [k for k in ("departures", "routes") if decision is not None and k in decision.kinds]
        trip_files = [ROUTES] + ([PLANS] if model.source_format == "matsim" else [])
        if carried and all(k in fallen for k in carried):
            omitted += trip_files
        else:
            learned_deps = "departures" in opt.config.controls and "departures" not in fallen
            # fallen-back routes: every leg keeps the demand's own route
            written += write_trips(rd, model, tables, model_file, departures=learned_deps, routes="routes" not in fallen)
    return written, omitted


def _programs_run(model) -> str:
    """What the model runs without learned signals: the scenario's programs, or those
    with Webster's plans where they never switch or leave demand unserved."""
    from dedp_sumo.model.webster import replaced

    ids = [sp.id for sp in replaced(model)]
    if not ids:
        return "the scenario's own programs"
    return (f"the scenario's own programs but Webster's plans for the demand for {len(ids)} light(s) whose programs "
            f"never switch or serve no phase to some of it ({', '.join(ids[:5])}{', ...' if len(ids) > 5 else ''})")


def _signals_note(decision, kept_own: bool, adaptive: list[str], confirmation: Confirmation | None = None,
                  own: str = "the scenario's own programs") -> str:
    """The comment at the top of ``signals.add.xml``: whose programs it holds, and why."""
    if kept_own and confirmation is not None and confirmation.refuted:
        note = (f"{own}, kept: {confirmation.reason} "
                f"(the model predicted a gain; run.json confirm)")
    elif kept_own:
        gains = ", ".join(f"{k} {decision.per_kind[k]['gain']:.4g}" for k in decision.fallen_back if k in ("signals", CYCLES)
                          and k in decision.per_kind)
        note = (f"{own}, kept: the model predicts no gain above the margin {decision.margin:.4g} "
                f"utils ({gains}; run.json fallback)")
    else:
        note = "learned signal programs"
        if confirmation is not None and confirmation.decision == "adopted":
            note += f"; {confirmation.reason}"
    if adaptive:
        note += f"; adaptive programs SUMO keeps running as the scenario has them: {', '.join(adaptive)}"
    return note


def write_trips(rd: RunDir, model, tables: dict, model_file: str, *, departures: bool, routes: bool = True) -> list[str]:
    """The learned departures and routes as ``routes.rou.xml`` and, for a MATSim model,
    ``plans.xml.gz``; returns the names written."""
    from dedp_sumo.replay.sumo_outputs import learned_trips, write_routes

    deps, legs = learned_trips(model, tables, departures=departures, routes=routes)
    write_routes(model, deps, legs, rd.file(ROUTES), _id_map(model_file, model))
    if model.source_format != "matsim":
        return [ROUTES]
    from dedp_sumo.replay.matsim_outputs import write_plans

    write_plans(model, deps, legs, rd.file(PLANS), _source_plans(model_file, model))
    return [ROUTES, PLANS]


def _check_same_model(run_dir: Path, model_file: Path) -> bool:
    """Before ``--resume``: the model file must be the one RUN_DIR's run.json names by
    its sha256 (a one-line error otherwise); True where that run bundled its model."""
    rd = RunDir(run_dir)
    meta = rd.read_meta(missing_ok=True)  # empty: interrupted before its first outputs, the checkpoint alone
    if meta.get("model_sha256") and Path(model_file).is_file():
        check_model(rd.file(RUN_JSON), Path(model_file), str(meta["model_sha256"]))
    return bool(meta.get("model_bundled"))


def _id_map(model_file: str, model) -> dict[str, str] | None:
    if not model.sumo_config:
        return None
    base = Path(model_file).resolve().parent / model.sumo_config
    cand = base.with_name(base.name.replace(".sumocfg", ".idmap.json"))
    if cand.is_file():
        return json.loads(cand.read_text())
    return None


def _source_plans(model_file: str, model) -> Path | None:
    """The MATSim plans a model was imported from, if they are still where
    import-network read them (their persons' coordinates and attributes are kept)."""
    from dedp_sumo.importers import safexml
    base = Path(model_file).resolve().parent
    for f in model.source_files[1:]:
        p = find_path(f, base, *base.parents)
        try:
            if p is not None and safexml.root_tag(p) in ("plans", "population"):
                return p
        except (OSError, XMLFormatError):
            continue
    return None


def _plot_training(opt: EPOptimizer, path: Path) -> None:
    from dedp_sumo.plotting import pyplot, save_png

    plt = pyplot()

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ep = [h["epoch"] for h in opt.history]
    val = [h["value"] / opt.population for h in opt.history]
    ax.plot(ep, val, marker="." if len(ep) < 50 else None)
    ax.set_xlabel("epoch")
    ax.set_ylabel("total reward per episode, per agent")
    ax.set_title(f"EP optimizer: {opt.model.name} ({opt.reward} reward)")
    ax.grid(alpha=0.3)
    save_png(fig, path)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", type=Path, help="model file from import-network")
    p.add_argument("--controls", default=",".join(CONTROLS),
                   help="comma list of departures,routes,signals (green shares) (default all), and cycles (every signal "
                        "program's cycle length and offset; needs --signal-timing cycle)")
    p.add_argument("--policy", choices=("table", "nn"), default="table", help="time-varying table or neural network mu(s_t)")
    p.add_argument("--epochs", type=int, default=None, help="epochs to run (default: until converged, at most --max-epochs)")
    p.add_argument("--max-epochs", type=int, default=200)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--device", default="cpu", help="cpu or cuda")
    p.add_argument("--engine", choices=ENGINES, default=None,
                   help="fused (default): a table policy's mean-field pass and its gradient in one numba call on the "
                        "CPU, every other pass (EP tilts, nn policies, CUDA) on torch; torch: a torch graph per step "
                        "for every pass (the reference). --resume continues on the run's own engine")
    p.add_argument("--method", choices=("adam", "em"), default="adam", help="gradient ascent (adam) or over-relaxed EM step")
    p.add_argument("--lr", type=float, default=OptimizeConfig.lr, help="Adam step size (NN policies use 1%% of it)")
    p.add_argument("--inference", choices=("meanfield", "ep"), default="meanfield",
                   help="how a policy is evaluated: mean-field marginals (default), or EP's views reweighted by the "
                        "backward messages (the paper's; less accurate on every model measured, docs/ep.md)")
    p.add_argument("--objective", choices=("finite", "discounted"), default="finite")
    p.add_argument("--gamma", type=float, default=1.0, help="discount factor for --objective discounted")
    p.add_argument("--reward", choices=REWARDS, default=OptimizeConfig.reward,
                   help="durations: Charypar-Nagel's log score of each facility's mean activity duration inside opening "
                        "hours (default with activity plans over a whole day and --method adam); linear: presence in fixed activity "
                        "windows (the paper's reward; default with --method em or --objective discounted)")
    p.add_argument("--route-interval", type=float, default=900.0, help="seconds per route-split control interval")
    p.add_argument("--signal-interval", type=float, default=900.0, help="seconds per signal control interval")
    p.add_argument("--signal-timing", choices=SIGNAL_TIMINGS, default=OptimizeConfig.signal_timing,
                   help="share: each step sees a phase's green share of the cycle (fluid average); cycle: the part of "
                        "each step the phase is green as the program runs (red time, offsets, start-up lost time); auto "
                        "(default): cycle where the step is at most half the shortest cycle or --controls has cycles, "
                        "else share")
    p.add_argument("--lost-time", type=float, default=OptimizeConfig.lost_time_s, metavar="SECONDS",
                   help="under --signal-timing cycle: seconds at the start of every green that discharge no queue "
                        f"(default {OptimizeConfig.lost_time_s:g}, measured in SUMO: tools/calibrate_lost_time.py)")
    p.add_argument("--fallback-margin", type=float, default=MIN_GAIN_S_PER_AGENT, metavar="SECONDS",
                   help="write the scenario's own controls of a kind unless the model predicts the learned ones save "
                        f"more than this much travel per agent (default {MIN_GAIN_S_PER_AGENT:g} s)")
    p.add_argument("--no-fallback", action="store_true", help="always write the learned controls")
    p.add_argument("--confirm-runs", type=int, default=DEFAULT_RUNS, metavar="N",
                   help="SUMO scenarios: adopt learned signals only if SUMO measures a lower mean delay than under the "
                        f"programs on N seeds (default {DEFAULT_RUNS}); 0 trusts the model")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("-o", "--output", type=Path, required=True, help="RUN_DIR")
    p.add_argument("--resume", action="store_true", help="continue the run in RUN_DIR from its checkpoint")
    p.add_argument("--bundle-model", action="store_true",
                   help="copy the model file into RUN_DIR (run.json names it there), so RUN_DIR moves and validates alone "
                        "wherever the scenario files the model names are found")
    p.set_defaults(run=_run)


def _run(args) -> int:
    cfg = OptimizeConfig(
        controls=tuple(c.strip() for c in args.controls.split(",") if c.strip()), policy=args.policy, epochs=args.epochs,
        max_epochs=args.max_epochs, seed=args.seed, device=args.device, method=args.method, lr=args.lr,
        inference=args.inference, objective=args.objective, gamma=args.gamma, reward=args.reward, route_interval_s=args.route_interval,
        signal_interval_s=args.signal_interval, signal_timing=args.signal_timing,
        lost_time_s=args.lost_time,
    )
    if args.fallback_margin < 0:
        raise ConfigError(f"--fallback-margin {args.fallback_margin:g}: give a non-negative number of seconds")
    confirm = ConfirmOptions(runs=args.confirm_runs)  # checks N before any epoch
    res = optimize(args.model, args.output, cfg, resume=args.resume, progress=not args.no_progress,
                   fallback_margin_s=None if args.no_fallback else args.fallback_margin,
                   notify=lambda m: print(m, file=sys.stderr), bundle_model=args.bundle_model, engine=args.engine,
                   confirm=confirm)
    state = "interrupted; resume with --resume" if res.interrupted else "done"
    initial = " of the initial policy" if res.epochs == 0 else ""
    print(f"{res.run_dir}: {res.epochs} epochs, value{initial} {res.value:.3f} ({state}); wrote {', '.join(res.outputs)}")
    meta = RunDir(res.run_dir).read_meta(missing_ok=True)
    conf = meta.get("confirm") or {}
    if conf.get("decision") in ("adopted", "refuted"):
        verdict = "learned signals adopted" if conf["decision"] == "adopted" else "the programs kept"
        print(f"confirm: {conf['reason']}; {verdict}")
    fb = meta.get("fallback")
    if fb and fb.get("fallen_back"):
        from dedp_sumo.optim.fallback import describe

        print(f"fallback: {describe(fb)}; see run.json")
    return 130 if res.interrupted else 0

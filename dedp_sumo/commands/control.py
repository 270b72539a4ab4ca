"""``dedp-sumo control RUN_DIR``: run a scenario in SUMO with the run's controller
driving it, live.

The controller is one of those ``validate --closed-loop`` replays, built the same way
(:mod:`dedp_sumo.replay.mpc`, :mod:`dedp_sumo.replay.value_control`,
:mod:`dedp_sumo.replay.closed_loop`):

* ``mpc`` (``dedp_mpc``): drives every traffic light of the model by the rolling-horizon
  controller on the model's stop-line dynamics, with the run's routes and departures;
* ``value`` (``dedp_value``): switches every traffic light of the model greedily on EP's
  value function of the run's policy; for runs that optimized signals;
* ``policy`` (``dedp_closed_loop``): queries ``policy.pt`` every model step with the
  counts measured in SUMO and applies its greens, departures and splits.

``auto`` (the default) takes ``mpc`` where the model has traffic lights, else ``policy``.  SUMO
options after ``--`` go to SUMO unchanged (``--seed``, ``--tripinfo-output``,
``--statistic-output``, ``-l``, ...), so SUMO writes its own output files where the
user asks; ``--gui`` runs sumo-gui through TraCI instead of libsumo.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Sequence

from dedp_sumo import clock
from dedp_sumo.errors import ConfigError, SimulationError

CONTROLLERS = ("auto", "mpc", "value", "policy")
#: SUMO's short and long names of the options the tool sets itself
_SYNONYMS = {"-c": "--configuration-file", "-b": "--begin", "-e": "--end", "-r": "--route-files", "-a": "--additional-files",
             "-n": "--net-file"}


@dataclass(frozen=True)
class ControlResult:
    controller: str  # the policy name of the controller that ran (dedp_value, dedp_closed_loop)
    sim_end_s: float
    decisions: int
    decision_ms_mean: float
    decision_ms_max: float
    command: tuple[str, ...]


def _given(options: Sequence[str]) -> dict[str, int]:
    """Option name (long form) -> index in ``options`` of each option the user gave."""
    out = {}
    for i, tok in enumerate(options):
        if tok.startswith("-") and not _is_number(tok):
            name = tok.split("=", 1)[0]
            out[_SYNONYMS.get(name, name)] = i
    return out


def _is_number(tok: str) -> bool:
    try:
        float(tok)
        return True
    except ValueError:
        return False


def _value_of(options: Sequence[str], given: dict[str, int], name: str) -> str | None:
    i = given.get(name)
    if i is None:
        return None
    tok = options[i]
    if "=" in tok:
        return tok.split("=", 1)[1]
    return options[i + 1] if i + 1 < len(options) else None


def sumo_command(binary: str, scenario, plan, options: Sequence[str]) -> list[str]:
    """SUMO's command line: the scenario, the plan's files, then the user's options;
    an option the user gives is not given twice (SUMO refuses that)."""
    options = list(options)
    given = _given(options)
    if "--configuration-file" in given or "--net-file" in given:
        raise ConfigError("control: pass the scenario as -c SCENARIO.sumocfg before '--', not among the SUMO options")
    cmd = [binary, "-c", str(scenario.sumocfg)]
    if "--begin" not in given:
        cmd += ["--begin", f"{scenario.begin_s:g}"]
    if "--end" not in given:
        cmd += ["--end", f"{scenario.end_s:g}"]
    if scenario.scale != 1.0 and "--scale" not in given:
        cmd += ["--scale", repr(float(scenario.scale))]
    if plan.route_files is not None:
        if "--route-files" in given:
            raise ConfigError("control --route-files: this controller adds the scenario's vehicles itself; "
                              "put other demand into the scenario's .sumocfg instead")
        cmd += ["--route-files", ",".join(str(p) for p in plan.route_files)]
    if plan.additional_files:
        adds = [str(p) for p in (*scenario.additional_files, *plan.additional_files)]
        if "--additional-files" in given:  # the user's files load after the controller's
            i = given["--additional-files"]
            adds += [a for a in _value_of(options, given, "--additional-files").split(",") if a]
            del options[i:i + (1 if "=" in options[i] else 2)]
        cmd += ["--additional-files", ",".join(adds)]
    return cmd + options


def _scenario(info, work: Path, config: Path | None):
    from dedp_sumo.importers.sumo import read_sumocfg
    from dedp_sumo.replay.scenario import scenario_for_model

    sc = scenario_for_model(info.model, info.model_file, work, info.scenario_bases)
    if config is None:
        return sc
    config = Path(config)
    if not config.is_file():
        raise ConfigError(f"{config}: no such SUMO configuration; pass the .sumocfg of the scenario to run")
    cfg = read_sumocfg(config)
    return replace(sc, sumocfg=config.resolve(), net_file=cfg.net.resolve(),
                   route_files=tuple(p.resolve() for p in cfg.route_files),
                   additional_files=tuple(p.resolve() for p in cfg.additional_files),
                   begin_s=cfg.begin_s if cfg.begin_s is not None else sc.begin_s,
                   end_s=cfg.end_s if cfg.end_s is not None else sc.end_s)


def _plan(info, scenario, work: Path, controller: str):
    from dedp_sumo.replay import closed_loop, mpc, value_control

    if controller not in CONTROLLERS:
        raise ConfigError(f"control --controller {controller}: choose from {', '.join(CONTROLLERS)}")
    if controller == "auto":
        controller = "mpc" if mpc.applies(info) else "policy"
    if controller == "mpc":
        return mpc.prepare(info)
    if controller == "value":
        if not value_control.applies(info):
            raise ConfigError(f"{info.run_dir}: --controller value needs a run that optimized signals "
                              "(optimize --controls signals or cycles on a model with traffic lights)")
        return value_control.prepare(info, scenario, work / "value_control")
    return closed_loop.prepare(info, scenario, work / "closed_loop")


def _check_matches(traci, info, scenario) -> None:
    """The run's model must be this scenario's: its road links and signals in SUMO's network."""
    edge_of = dict(scenario.id_map)
    edges = set(traci.edge.getIDList())
    for i in info.model.road_links:
        sid = info.model.locations[i].source_id
        if edge_of.get(sid, sid) not in edges:
            raise ConfigError(f"{scenario.sumocfg}: edge '{edge_of.get(sid, sid)}' of the run's model is not in the network; "
                              f"pass the scenario {info.run_dir} was optimized on")
    lights = set(traci.trafficlight.getIDList())
    for s in info.model.signals:
        if s.id not in lights:
            raise ConfigError(f"{scenario.sumocfg}: traffic light '{s.id}' of the run's model is not in the network; "
                              f"pass the scenario {info.run_dir} was optimized on")


@contextlib.contextmanager
def _stderr_lines():
    """Standard error (file descriptor 2, where SUMO's C++ side prints) caught while
    the block runs; yields a list that holds its lines after the block."""
    lines: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as fh:
        os.dup2(fh.fileno(), 2)
        try:
            yield lines
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            fh.seek(0)
            lines += [l.strip() for l in fh.read().decode(errors="replace").splitlines() if l.strip()]


def control(run_dir: Path, *, config: Path | None = None, gui: bool = False, controller: str = "auto",
            sumo_options: Sequence[str] = ()) -> ControlResult:
    """Run the scenario in SUMO with the run's controller; SUMO writes what
    ``sumo_options`` ask for."""
    from dedp_sumo.replay.worker import drive
    from dedp_sumo.rundir import RunDir

    info = RunDir(run_dir).load()
    decision_ms: list[float] = []
    work = Path(tempfile.mkdtemp(prefix="dedp-sumo-control-"))
    try:
        scenario = _scenario(info, work, config)
        plan = _plan(info, scenario, work, controller)
        binary = "sumo-gui" if gui else "sumo"
        if gui and shutil.which("sumo-gui") is None:
            raise ConfigError("control --gui: sumo-gui is not on PATH; install SUMO with its GUI, or run without --gui")
        cmd = sumo_command(binary, scenario, plan, sumo_options)
        opts = list(sumo_options)
        seed = _value_of(opts, _given(opts), "--seed")
        ctl = plan.controller.make(scenario)
        ctl.set_seed(int(seed) if seed is not None and seed.lstrip("-").isdigit() else 0)
        if gui:
            import traci
        else:
            import libsumo as traci
        with _stderr_lines() as said:
            try:
                traci.start(cmd)
                failed = None
            except Exception as e:  # SUMO's own message: a bad option, a missing file
                failed = e
        if failed is not None:
            first = next((i for i, l in enumerate(said) if l.startswith("Error")), len(said))
            why = " ".join(l.removeprefix("Error:").strip() for l in said[first:]) or " ".join(str(failed).split())
            raise SimulationError(f"sumo {' '.join(sumo_options)}: {why}; check the SUMO options after '--' (sumo --help)")
        for line in said:  # SUMO's warnings while loading, as SUMO prints them
            print(line, file=sys.stderr)
        try:
            _check_matches(traci, info, scenario)
            ctl.start(traci)
            end_given = _value_of(opts, _given(opts), "--end")
            end = clock.seconds(end_given) if end_given is not None else scenario.end_s
            now, _ = drive(traci, ctl, end, decision_ms=decision_ms)
            ctl.finish(traci)
        finally:
            try:
                traci.close()
            except Exception:
                pass
    finally:
        shutil.rmtree(work, ignore_errors=True)
    ms = decision_ms or [0.0]
    return ControlResult(plan.policy, float(now), len(decision_ms), sum(ms) / len(ms), max(ms), tuple(cmd))


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir", type=Path, help="RUN_DIR of 'dedp-sumo optimize'")
    p.add_argument("-c", "--config", type=Path, default=None,
                   help="the scenario's .sumocfg (default: the one the run was optimized on)")
    p.add_argument("--gui", action="store_true", help="run sumo-gui through TraCI instead of libsumo")
    p.add_argument("--controller", choices=CONTROLLERS, default="auto",
                   help="mpc: drive the traffic lights by the rolling-horizon controller on the model; value: switch them on "
                        "EP's value function (runs that optimized signals); policy: query policy.pt every model step; "
                        "auto (default): mpc where the model has traffic lights, else policy")
    p.epilog = "Options after '--' go to SUMO unchanged: --seed, --tripinfo-output, --statistic-output, -l, ..."
    p.set_defaults(run=_run, sumo_options=[])


def _run(args) -> int:
    res = control(args.run_dir, config=args.config, gui=args.gui, controller=args.controller, sumo_options=args.sumo_options)
    print(f"{res.controller}: simulated to {res.sim_end_s:g} s; {res.decisions} decisions, "
          f"{res.decision_ms_mean:.1f} ms mean, {res.decision_ms_max:.1f} ms max", file=sys.stdout)
    return 0

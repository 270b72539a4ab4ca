"""One SUMO run: ``python -m dedp_sumo.replay.worker SPEC.pkl``.

libsumo runs one simulation per process, and a simulation may segfault, be killed or
hang; so every :class:`~dedp_sumo.replay.plan.RunSpec` runs in a fresh process
(:mod:`dedp_sumo.replay.pool`) and this module is that process.  It

* starts libsumo on the scenario's ``.sumocfg`` with the plan's route files (they
  replace the scenario's) and additional files (loaded after the scenario's own), the
  run's ``--seed`` and the scenario's ``--scale``, and writes ``tripinfo.xml`` (with
  unfinished and never-inserted vehicles), ``stops.xml`` (activities as parking stops)
  and ``stats.xml``;
* calls the plan's controller every ``interval_s`` of simulated time;
* measures the count of vehicles per model location at every model time step: road
  links are the vehicles on the link's SUMO edge (libsumo subscriptions; parked
  vehicles are off the road), facilities are counted afterwards from the tripinfo and
  stop output (:func:`dedp_sumo.replay.metrics.facility_counts`);
* writes ``counts.npz`` and ``metrics.json`` into ``out_dir``.  SUMO writes into a
  staging folder; files move into ``out_dir`` when complete and ``metrics.json`` comes
  last, so a run either has all of its outputs or is reported as failed.

A failure prints one line ``SimulationError: <SUMO's error line>`` to stderr and exits
with status 3.
"""
from __future__ import annotations

import json
import math
import os
import pickle
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import SimulationError
from dedp_sumo.replay.plan import RunSpec, Scenario

EXIT_SIMULATION_ERROR = 3
#: the pid of the process that launched this worker (the pool, or a Ray worker)
PARENT_ENV = "DEDP_WORKER_PARENT"
#: "ray" in the environment of a worker that a Ray task launched
BACKEND_ENV = "DEDP_REPLAY_BACKEND"
#: ``--scale`` names the clones of vehicle ``v`` ``v.1``, ``v.2``, ... (SUMO's default suffix)
SCALE_SUFFIX = "."
#: simulated seconds between checks whether every vehicle is done
CHUNK_S = 300.0
#: metrics that time the machine, not the simulation: they differ between equal runs
WALL_CLOCK_KEYS = ("wall_s", "decision_ms_mean", "decision_ms_max")


def sumo_command(spec: RunSpec, out: Path) -> list[str]:
    sc, plan = spec.scenario, spec.plan
    cmd = ["sumo", "-c", str(sc.sumocfg), "--begin", f"{sc.begin_s:g}", "--end", f"{sc.end_s:g}", "--seed", str(int(spec.seed)),
           "--tripinfo-output", str(out / "tripinfo.xml"), "--tripinfo-output.write-unfinished", "true",
           "--tripinfo-output.write-undeparted", "true", "--stop-output", str(out / "stops.xml"),
           "--stop-output.write-unfinished", "true", "--statistic-output", str(out / "stats.xml"),
           "--error-log", str(out / "sumo.log"), "--no-step-log", "true", "--duration-log.disable", "true",
           "--xml-validation", "never", "--scale-suffix", SCALE_SUFFIX]
    if sc.scale != 1.0:
        cmd += ["--scale", repr(float(sc.scale))]
    if plan.route_files is not None:
        cmd += ["--route-files", ",".join(str(p) for p in plan.route_files)]
    adds = list(sc.additional_files) + list(plan.additional_files)
    if plan.additional_files:
        cmd += ["--additional-files", ",".join(str(p) for p in adds)]
    cmd += list(plan.sumo_args)
    return cmd


def _error_line(log: Path, exc: BaseException | None) -> str:
    lines = []
    if log.is_file():
        lines = [l.strip() for l in log.read_text(errors="replace").splitlines() if l.strip().startswith("Error")]
    if lines:
        return lines[0]
    text = " ".join(str(exc).split()) if exc is not None else ""
    return text or (type(exc).__name__ if exc is not None else "SUMO stopped")


@dataclass
class _Sampler:
    """Vehicles on the model's road links at the model's time points."""

    times: np.ndarray  # [T] seconds
    link_cols: list[int]  # model location indices of the links
    edges: list[str]
    counts: np.ndarray  # [T, M]
    next: int = 0

    def due(self, now: float) -> bool:
        return self.next < len(self.times) and self.times[self.next] <= now + 1e-6

    def record(self, traci: Any, now: float) -> None:
        res = traci.edge.getAllSubscriptionResults()
        key = traci.constants.LAST_STEP_VEHICLE_NUMBER
        row = np.array([res.get(e, {}).get(key, math.nan) for e in self.edges], dtype=float)
        while self.due(now):
            self.counts[self.next, self.link_cols] = row
            self.next += 1


def drive(traci: Any, controller: Any, end: float, sampler: "_Sampler | None" = None,
          decision_ms: list[float] | None = None) -> tuple[float, bool]:
    """Advance a started simulation to ``end``: the controller every ``interval_s`` (the
    wall time of each decision appended to ``decision_ms``), the sampler at its time
    points.  Stops early once no vehicle is left, in SUMO or held by the controller.
    Returns (the simulated time reached, whether it stopped early)."""
    now = traci.simulation.getTime()
    iv = float(controller.interval_s) if controller is not None else math.inf
    next_ctrl = next_chunk = now
    while True:
        cands = [next_chunk]
        if sampler is not None and sampler.next < len(sampler.times):
            cands.append(float(sampler.times[sampler.next]))
        if controller is not None:
            cands.append(next_ctrl)
        target = min(cands)
        if target > end + 1e-6:
            break
        if target > now + 1e-6:
            traci.simulationStep(target)
            now = traci.simulation.getTime()
        if sampler is not None and sampler.due(now):
            sampler.record(traci, now)
        if controller is not None and next_ctrl <= now + 1e-6:
            t0 = time.perf_counter()
            controller.step(traci, now)
            if decision_ms is not None:
                decision_ms.append((time.perf_counter() - t0) * 1e3)
            next_ctrl += iv
        if next_chunk <= now + 1e-6:
            next_chunk += CHUNK_S
        pending = controller.pending() if controller is not None else 0
        if traci.simulation.getMinExpectedNumber() == 0 and not pending:
            return now, True
    if now < end - 1e-6:
        traci.simulationStep(end)
        now = traci.simulation.getTime()
    return now, False


def run(spec: RunSpec) -> dict:
    """Run ``spec`` in this process; returns the metrics (also in ``out_dir/metrics.json``)."""
    import libsumo as traci

    from dedp_sumo.replay.metrics import facility_counts, read_stops, read_tripinfo, run_metrics

    t_wall = time.perf_counter()
    sc: Scenario = spec.scenario
    out = Path(spec.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    for stale in ("metrics.json", "counts.npz"):
        (out / stale).unlink(missing_ok=True)
    stage = out / ".partial"
    shutil.rmtree(stage, ignore_errors=True)
    stage.mkdir()
    model = spec.model
    if model is None and sc.model_file is not None:
        from dedp_sumo.model.io import load_model

        model = load_model(sc.model_file)
    controller = spec.plan.controller.make(sc) if spec.plan.controller is not None else None
    if controller is not None:
        controller.set_seed(spec.seed)

    try:
        traci.start(sumo_command(spec, stage))
    except Exception as e:  # libsumo raises its own types, with SUMO's message
        raise SimulationError(_error_line(stage / "sumo.log", e)) from None
    sampler = None
    controller_info: dict = {}
    decision_ms: list[float] = []
    end = sc.end_s
    try:
        begin = traci.simulation.getTime()
        if model is not None:
            tg = model.time
            times = tg.begin_s + tg.step_s * np.arange(tg.steps + 1)
            edge_of = dict(sc.id_map)
            links = list(model.road_links)
            edges = [edge_of.get(model.locations[i].source_id, model.locations[i].source_id) for i in links]
            known = set(traci.edge.getIDList())
            for e in edges:
                if e in known:
                    traci.edge.subscribe(e, [traci.constants.LAST_STEP_VEHICLE_NUMBER])
            counts = np.full((len(times), len(model.locations)), math.nan)
            sampler = _Sampler(times, links, edges, counts)
            while sampler.next < len(times) and times[sampler.next] < begin - 1e-6:
                sampler.next += 1  # before the simulation starts: not measured
        if controller is not None:
            controller.start(traci)
        now, early = drive(traci, controller, end, sampler, decision_ms)
        if sampler is not None and early:
            # nobody is left on the road: the remaining link counts are exactly zero
            sampler.counts[sampler.next:, sampler.link_cols] = 0.0
        if controller is not None:
            controller_info = controller.finish(traci)
        end_time = now
    except SimulationError:
        raise
    except Exception as e:
        try:
            traci.close()
        except Exception:
            pass
        raise SimulationError(_error_line(stage / "sumo.log", e)) from None
    traci.close()

    for name in ("tripinfo.xml", "stops.xml", "stats.xml", "sumo.log"):
        if (stage / name).exists():
            os.replace(stage / name, out / name)
    shutil.rmtree(stage, ignore_errors=True)
    trips = read_tripinfo(out / "tripinfo.xml", end_time)
    stops = read_stops(out / "stops.xml")
    metrics = run_metrics(trips, stops, end_time, model, sc.has_plans, SCALE_SUFFIX)
    metrics["teleports"] = _teleports(out / "stats.xml")
    if sampler is not None and model is not None:
        src = {v: k for k, v in sc.id_map}
        fac, mapped = facility_counts(trips, stops, model, sampler.times, src, SCALE_SUFFIX)
        fcols = list(model.facilities)
        sampler.counts[:, fcols] = fac[:, fcols]
        if model.agents:
            from dedp_sumo.model.reward import reward_weights

            # the optimizer's objective (sum over steps and locations of reward x count)
            # evaluated on SUMO's counts, per modelled individual: comparable to the
            # optimize run's value_per_agent
            x = np.nan_to_num(sampler.counts) * model.sample_factor
            metrics["reward"] = float((reward_weights(model).T * x).sum() / len(model.agents))
        with atomic_write(out / "counts.npz", "wb") as fh:
            np.savez_compressed(fh, times=sampler.times, counts=sampler.counts.astype(np.float32), mapped=mapped,
                                locations=np.array([l.id for l in model.locations]))
    if decision_ms:
        metrics.update(decisions=len(decision_ms), decision_ms_mean=float(np.mean(decision_ms)),
                       decision_ms_max=float(np.max(decision_ms)), decision_interval_s=float(controller.interval_s))
    metrics["sim_end_s"] = end_time
    metrics["wall_s"] = time.perf_counter() - t_wall
    doc = {"policy": spec.plan.policy, "seed": spec.seed, "metrics": metrics, "controller": controller_info,
           "command": sumo_command(spec, out)}
    with atomic_write(out / "metrics.json") as fh:
        json.dump(doc, fh, indent=1, allow_nan=True)
    return metrics


def _teleports(stats: Path) -> int | None:
    if not stats.is_file():
        return None
    from dedp_sumo.importers import safexml

    for ev, el in safexml.iter_elements(stats, {"teleports"}):
        if ev == "end":
            return int(float(el.get("total", 0)))
    return None


def die_with_parent() -> None:
    """Have the kernel SIGKILL this worker when its launcher dies (Linux).

    A validation that is killed, or a Ray worker that is lost, would otherwise leave
    SUMO running; and a retried Ray task reuses the run's folder, which a stale run must
    not write into."""
    parent = os.environ.get(PARENT_ENV)
    if not parent or not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        import signal

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL), 0, 0, 0)  # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != int(parent):  # the launcher died before prctl took effect
        os._exit(EXIT_SIMULATION_ERROR)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    die_with_parent()
    if len(argv) != 1:
        print("usage: python -m dedp_sumo.replay.worker SPEC.pkl", file=sys.stderr)
        return 2
    try:
        with open(argv[0], "rb") as fh:
            spec: RunSpec = pickle.load(fh)
    except Exception as e:
        print(f"SimulationError: {argv[0]}: unreadable run spec ({type(e).__name__}: {e})", file=sys.stderr)
        return EXIT_SIMULATION_ERROR
    try:
        run(spec)
    except SimulationError as e:
        print(f"SimulationError: {e}", file=sys.stderr)
        return EXIT_SIMULATION_ERROR
    except Exception as e:
        from dedp_sumo.errors import DedpError

        if isinstance(e, DedpError):
            print(f"{type(e).__name__}: {e}", file=sys.stderr)
            return EXIT_SIMULATION_ERROR
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main())

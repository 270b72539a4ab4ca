"""``benchmark --backend ray``: every (method, seed) training pair is one Ray task.

A task runs :func:`dedp_sumo.commands.benchmark._train_pair`, the very code of the
sequential and ``--jobs`` runs, so a pair gives the same values wherever it runs (it
is seeded by (method, seed) alone, and every pair builds its own task and sampler).

What travels is plain data, never a file to unpickle: the driver sends the model as
its JSON document (:func:`dedp_sumo.model.io.to_jsonable`, put once) and the config
as a dict; a task sends back tensors and plain data (:func:`dedp_sumo.tensorfile.plain`):
the training history and values and, for seed 0, what the replay RUN_DIR is written
from (the policy's tables, or the EP optimizer's state, as ``optimize --resume`` reads
it).  The driver writes every output itself (atomically, as the other runs do), so a
node needs neither the scenario nor the output folder: only the driver's version of
dedp-sumo (the tasks import it; the ``[rl]`` extra for ``ac``), see docs/cluster.md.

A lost Ray worker or node is retried (:data:`dedp_sumo.replay.ray_backend.RETRIES`;
the result is fixed by the pair, so a retry changes nothing); a task that raises,
or is lost every time, stops the benchmark with one line (:class:`RemoteError`, or
the task's own DedpError).  Ctrl-C cancels the tasks in flight.  Finished pairs'
replay RUN_DIRs stay, as with the other runs; table.json is written only at the end.

Ray is imported only here and in :mod:`dedp_sumo.replay.ray_backend`, only when chosen.
"""
from __future__ import annotations

import os
from dataclasses import asdict
from pathlib import Path
from typing import Any

import torch

from dedp_sumo.commands.benchmark import BenchmarkConfig, MethodRun, _train_pair, make_method, write_replay_dir
from dedp_sumo.errors import DedpError, RemoteError
from dedp_sumo.model.core import Model
from dedp_sumo.replay.ray_backend import RETRIES, WAIT_S, _first_line, _raylet_messages_to_stderr, _start, import_ray
from dedp_sumo.tensorfile import plain


def _numpy(v: Any) -> Any:
    return v.numpy() if isinstance(v, torch.Tensor) else v


def train_on_node(model_doc: dict, config_doc: dict, name: str, seed: int) -> dict:
    """The body of one Ray task: train (name, seed) and return its results as tensors
    and plain data (``{"run": ..., "replay": ... or None}``)."""
    from dedp_sumo.learners.common import sampled_tables
    from dedp_sumo.learners.task import DedpTask
    from dedp_sumo.model.io import from_jsonable

    torch.set_num_threads(1)  # one CPU per task (num_cpus=1): threads only contend
    model = from_jsonable(Model, model_doc)
    config = BenchmarkConfig(**config_doc)
    task = DedpTask(model, config.controls, action_mode="residual")
    run, method, sample = _train_pair(model, task, config, name, seed)
    tr = run.train
    doc = {"run": {"history": tr.history, "wall_s": tr.wall_s, "train_values": tr.train_values, "final_value": run.final_value,
                   "final_se": run.final_se, "ep_value": run.ep_value, "mean_counts": run.mean_counts,
                   "local_value": run.local_value},
           "replay": None}
    if config.replay and seed == 0:
        if name == "ep":
            # the optimizer's checkpoint state rebuilds it on the driver (EP's messages bit for
            # bit, as --resume does); its message-refresh log and its engine's record of the
            # passes it ran are not part of that state
            doc["replay"] = {"state": method.opt.state_dict(), "ep_refreshes": method.opt.ep_refreshes,
                             "ran": method.opt.engine.ran()}
        else:
            doc["replay"] = {"tables": sampled_tables(task, method.sampler_policy(), sample), "value": sample.value}
    return plain(doc)


def _method_run(name: str, seed: int, doc: dict) -> MethodRun:
    from dedp_sumo.learners.common import TrainResult

    tr = TrainResult(name, seed, list(doc["history"]), float(doc["wall_s"]), list(doc["train_values"]))
    return MethodRun(tr, doc["final_value"], doc["final_se"], doc["ep_value"], _numpy(doc["mean_counts"]),
                     local_value=doc["local_value"])


def _write_replay(model: Model, model_file: str, task, config: BenchmarkConfig, name: str, run: MethodRun, replay: dict,
                  run_dir: Path) -> None:
    """seed 0's replay RUN_DIR, as :func:`dedp_sumo.commands.benchmark._replay` writes it on a worker."""
    if name == "ep":
        from dedp_sumo.commands.optimize import write_outputs

        method = make_method("ep", model, task, 0, config.ep_inference)
        method.opt.load_state_dict(replay["state"])
        method.opt.ep_refreshes = list(replay["ep_refreshes"])
        # run.json's engine record counts the passes the task ran, not the rebuild's
        method.opt.engine.passes = dict(replay["ran"]["passes"])
        method.opt.engine.torch_because = dict(replay["ran"]["torch_because"])
        write_outputs(method.opt, run_dir, model_file, fallback_margin_s=None)
        return
    tables = {k: _numpy(v) for k, v in replay["tables"].items()}
    write_replay_dir(model, model_file, name, tables, run_dir, value=replay["value"], history=run.train.history,
                     mean_counts=run.mean_counts, controls=task.control_kinds)


def _failure(ray, name: str, seed: int, exc: BaseException) -> DedpError:
    """The one-line error of a pair whose task raised or was lost."""
    what = f"benchmark --backend ray: {name} seed {seed}"
    if isinstance(exc, ray.exceptions.RayTaskError):
        cause = getattr(exc, "cause", None) or exc
        if isinstance(cause, DedpError):  # the tool's own error on the node keeps its kind and fix
            return type(cause)(f"{what}: {cause}")
        return RemoteError(f"{what} failed on its Ray node ({type(cause).__name__}: {_first_line(cause) or _first_line(exc)}); "
                           f"rerun without --backend ray to see the traceback")
    # the failures Ray retries (a worker or node lost) have used all their attempts
    retried = tuple(getattr(ray.exceptions, n) for n in ("WorkerCrashedError", "NodeDiedError", "OutOfMemoryError",
                                                           "LocalRayletDiedError") if hasattr(ray.exceptions, n))
    when = f" after {RETRIES + 1} attempts" if isinstance(exc, retried) else ""
    return RemoteError(f"{what}: lost on Ray{when} ({type(exc).__name__}: {_first_line(exc)}); "
                       f"give its node more memory, or rerun without --backend ray")


def train_ray(model: Model, model_file: str, task, config: BenchmarkConfig, pairs: list[tuple[str, int]], out_dir: Path, *,
              jobs: int | None, address: str | None, bar) -> dict[tuple[str, int], MethodRun]:
    """Train ``pairs`` as Ray tasks (num_cpus=1 each) on a local Ray with ``jobs`` CPUs
    (default the CPU count) or the cluster at ``address`` (at most ``jobs`` in flight,
    default all); write seed 0's replay RUN_DIRs as they finish; ``bar`` counts epochs."""
    ray = import_ray()
    started = _start(ray, jobs or os.cpu_count() or 1, address)
    restore = _raylet_messages_to_stderr(ray)
    pending: dict[Any, tuple[str, int]] = {}
    done: dict[tuple[str, int], MethodRun] = {}
    try:
        remote = ray.remote(num_cpus=1, max_retries=RETRIES, retry_exceptions=False)(train_on_node)
        from dedp_sumo.model.io import to_jsonable

        model_ref = ray.put(to_jsonable(model))  # once, not with every task
        config_doc = asdict(config)
        todo = list(pairs)
        limit = jobs or len(pairs)
        pop = max(task.population, 1.0)
        while todo or pending:
            while todo and len(pending) < limit:
                name, seed = todo.pop(0)
                pending[remote.remote(model_ref, config_doc, name, seed)] = (name, seed)
            ready, _ = ray.wait(list(pending), num_returns=1, timeout=WAIT_S)
            for ref in ready:
                name, seed = pending.pop(ref)
                try:
                    doc = ray.get(ref)
                except ray.exceptions.RayError as e:
                    raise _failure(ray, name, seed, e) from None
                run = _method_run(name, seed, doc["run"])
                if doc["replay"] is not None:
                    run.replay_dir = out_dir / "replay" / name
                    _write_replay(model, model_file, task, config, name, run, doc["replay"], run.replay_dir)
                done[(name, seed)] = run
                bar.update(config.epochs)
                bar.set_postfix(method=name, seed=seed, value_per_agent=f"{run.train.values[-1] / pop:.3f}")
    finally:
        for ref in pending:  # Ctrl-C or a failed pair: the others stop too
            try:
                ray.cancel(ref, force=True)
            except Exception:
                pass
        if started:
            ray.shutdown()
        restore()
    return done

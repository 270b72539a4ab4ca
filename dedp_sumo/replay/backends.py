"""The replay backends by name, and the one entry point that runs a batch on one.

A backend is ``callable(specs, workers, progress, address=None) -> list[RunResult]``
(in the order of ``specs``): ``local`` is the process pool of
:mod:`dedp_sumo.replay.pool`, ``ray`` runs every run as a Ray task
(:mod:`dedp_sumo.replay.ray_backend`, imported only when chosen).
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable, Sequence

from dedp_sumo.errors import ConfigError
from dedp_sumo.replay.plan import RunResult, RunSpec
from dedp_sumo.replay.pool import run_local


def run_ray(specs: Sequence[RunSpec], workers: int, progress: bool = True, address: str | None = None) -> list[RunResult]:
    from dedp_sumo.replay.ray_backend import run_ray as run  # imports ray, only now

    return run(specs, workers, progress, address=address)


#: name -> callable(specs, workers, progress, address=None) -> list[RunResult] (in the order of specs)
BACKENDS: dict[str, Callable[..., list[RunResult]]] = {"local": run_local, "ray": run_ray}


def run_all(specs: Sequence[RunSpec], workers: int, backend: str = "local", progress: bool = True,
            address: str | None = None) -> list[RunResult]:
    """``address``: the Ray cluster of ``backend="ray"`` (None: a local one)."""
    try:
        fn = BACKENDS[backend]
    except KeyError:
        raise ConfigError(f"--backend {backend}: unknown backend; choose from {', '.join(BACKENDS)}") from None
    outs = [Path(s.out_dir).resolve() for s in specs]
    if len(set(outs)) != len(outs):
        raise ConfigError("run specs share an out_dir; give every run its own folder")
    return fn(list(specs), workers, progress, address=address)

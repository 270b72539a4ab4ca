"""The base class of every libsumo controller the worker runs.

The worker calls ``set_seed`` once, ``start`` after SUMO has loaded, ``step`` every
``interval_s`` of simulated time, ``pending`` to learn whether the controller still
holds vehicles SUMO does not know of (the run may not end early then), and ``finish``
before SUMO closes; what ``finish`` returns is stored under ``controller`` in
``metrics.json``.  A controller overrides what it needs.
"""
from __future__ import annotations

from typing import Any


class Controller:
    interval_s: float = 60.0

    def set_seed(self, seed: int) -> None:
        pass

    def start(self, traci: Any) -> None:
        pass

    def step(self, traci: Any, time_s: float) -> None:
        raise NotImplementedError

    def pending(self) -> int:
        return 0

    def finish(self, traci: Any) -> dict:
        return {}

"""Controllers that make a run fail on purpose: the tests and the fault report use them
to show that a crashed, hung or lost SUMO run is reported and the others finish."""
from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dedp_sumo.replay.controller import Controller
from dedp_sumo.replay.plan import Scenario
from dedp_sumo.replay.worker import BACKEND_ENV, PARENT_ENV


@dataclass(frozen=True)
class KillAt(Controller):
    """Kill the worker process with ``signum`` once the simulation reaches ``time_s``."""

    time_s: float
    signum: int = 9
    interval_s: float = 60.0

    def make(self, scenario: Scenario) -> "KillAt":
        return self

    def step(self, traci: Any, time_s: float) -> None:
        if time_s >= self.time_s:
            os.kill(os.getpid(), self.signum)


@dataclass(frozen=True)
class HangAt(Controller):
    """Stop making progress (as a deadlocked SUMO would) at ``time_s``."""

    time_s: float
    interval_s: float = 60.0

    def make(self, scenario: Scenario) -> "HangAt":
        return self

    def step(self, traci: Any, time_s: float) -> None:
        while time_s >= self.time_s:
            time.sleep(3600)


@dataclass(frozen=True)
class KillRayWorkerAt(Controller):
    """Lose the Ray worker that executes this run (SIGKILL, as the OOM killer or a lost
    node would) once the simulation reaches ``time_s``: the first ``attempts`` attempts
    (0: every attempt), counted by files in ``marker_dir``.  Outside Ray it does nothing."""

    time_s: float
    marker_dir: str = ""
    attempts: int = 0
    interval_s: float = 60.0

    def make(self, scenario: Scenario) -> "KillRayWorkerAt":
        return self

    def step(self, traci: Any, time_s: float) -> None:
        import signal

        if time_s < self.time_s or os.environ.get(BACKEND_ENV) != "ray" or not os.environ.get(PARENT_ENV):
            return
        if self.attempts:
            d = Path(self.marker_dir)
            d.mkdir(parents=True, exist_ok=True)
            n = len(list(d.glob("attempt*")))
            (d / f"attempt{n}").touch()
            if n >= self.attempts:
                return
        os.kill(int(os.environ[PARENT_ENV]), signal.SIGKILL)
        time.sleep(60)  # die_with_parent ends this process with its Ray worker

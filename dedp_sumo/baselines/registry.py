"""Traffic-engineering baselines for ``validate``, by the name the report shows.

Each entry turns a scenario into a ``ReplayPlan``: the files and controller that make
SUMO run that baseline.  Preparation (duarouter, duaIterate.py, tlsCycleAdaptation.py)
happens once per scenario in ``work_dir``; the plan is then replayed on every seed.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from dedp_sumo.baselines.routes import prepare_due, prepare_shortest_path
from dedp_sumo.baselines.signals import prepare_actuated, prepare_delay_based, prepare_max_pressure, prepare_webster
from dedp_sumo.errors import ConfigError
from dedp_sumo.replay.plan import ReplayPlan, Scenario


def _original(scenario: Scenario, work_dir: Path) -> ReplayPlan:
    return ReplayPlan("original", notes="the scenario's own signal programs, routes and departures")


#: name -> prepare(scenario, work_dir) -> ReplayPlan
BASELINES: dict[str, Callable[[Scenario, Path], ReplayPlan]] = {
    "original": _original,
    "actuated": prepare_actuated,
    "delay_based": prepare_delay_based,
    "webster": prepare_webster,
    "max_pressure": prepare_max_pressure,
    "shortest_path": prepare_shortest_path,
    "due": prepare_due,
}


def make_plan(name: str, scenario: Scenario, work_dir: Path) -> ReplayPlan:
    try:
        prepare = BASELINES[name]
    except KeyError:
        raise ConfigError(f"--baselines {name}: unknown baseline; choose from {', '.join(BASELINES)}") from None
    work_dir.mkdir(parents=True, exist_ok=True)
    return prepare(scenario, work_dir)

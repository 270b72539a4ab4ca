"""Value objects shared by the SUMO replay: what is simulated, with which policy, and
what came out.

A ``ReplayPlan`` says how one policy differs from the scenario as the user wrote it:
route files that replace the scenario's own, additional files loaded after the
scenario's (a later ``tlLogic`` with a new programID, or a WAUT, overrides), extra
sumo options, and optionally a controller that is called through libsumo every
``interval_s`` of simulated time.  Plans and controller specs are picklable, because
every run happens in its own worker process (libsumo runs one simulation per
process).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from dedp_sumo.replay.controller import Controller


@dataclass(frozen=True)
class Scenario:
    """A runnable SUMO scenario and how it relates to the model it was imported as."""

    name: str
    sumocfg: Path
    net_file: Path
    route_files: tuple[Path, ...]
    additional_files: tuple[Path, ...]
    begin_s: float
    end_s: float
    #: demand multiplier given to ``sumo --scale`` (1 / the model's sample factor)
    scale: float = 1.0
    #: model location source id (MATSim link id) -> SUMO edge id, when they differ
    id_map: tuple[tuple[str, str], ...] = ()
    #: the scenario carries activity plans (MATSim-derived): agents get a score
    has_plans: bool = False
    model_file: Path | None = None


class ControllerSpec(Protocol):
    """Picklable description of a controller; builds it in the worker process."""

    def make(self, scenario: Scenario) -> Controller: ...


@dataclass(frozen=True)
class ReplayPlan:
    policy: str
    #: None keeps the scenario's own route files
    route_files: tuple[Path, ...] | None = None
    additional_files: tuple[Path, ...] = ()
    sumo_args: tuple[str, ...] = ()
    controller: ControllerSpec | None = None
    #: how the plan was made (tool, options), copied into the report
    notes: str = ""


@dataclass(frozen=True)
class RunSpec:
    scenario: Scenario
    plan: ReplayPlan
    seed: int
    out_dir: Path
    timeout_s: float = 1800.0
    #: the scenario's :class:`~dedp_sumo.model.core.Model`, handed to the worker so that it
    #: need not parse the model file again (None: the worker reads ``scenario.model_file``)
    model: Any = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class RunResult:
    policy: str
    seed: int
    ok: bool
    #: why a failed run failed (crash signal, timeout, SUMO's error line)
    reason: str = ""
    metrics: dict[str, float] = field(default_factory=dict)
    wall_s: float = 0.0

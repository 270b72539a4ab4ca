"""``dedp-sumo import-network``: a SUMO or MATSim scenario becomes a model file."""
from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Sequence

from dedp_sumo.errors import ConfigError, InputError
from dedp_sumo.importers.safexml import root_tag
from dedp_sumo.model.core import Model
from dedp_sumo.model.io import save_model


def detect_format(source: Path) -> str:
    tag = root_tag(source)
    if tag in ("net", "configuration", "sumoConfiguration"):
        return "sumo"
    if tag == "network":
        return "matsim"
    raise InputError(f"{source} <{tag}>: not a SUMO <net>/<configuration> or MATSim <network> file; pass one of those")


def import_network(
    source: Path,
    output: Path,
    *,
    plans: Path | None = None,
    routes: Sequence[Path] = (),
    begin_s: float | None = None,
    end_s: float | None = None,
    step_s: float = 60.0,
    sample_factor: float = 1.0,
    route_choice: str = "destination",
) -> Model:
    """Read ``source`` (+ demand), build the model and write it atomically to ``output``."""
    if step_s <= 0:
        raise ConfigError(f"--step {step_s}: the time step must be positive seconds")
    fmt = detect_format(Path(source))
    if fmt == "matsim":
        from dedp_sumo.importers.matsim import import_matsim

        if routes:
            raise ConfigError("--routes is for SUMO networks; MATSim demand goes in --plans")
        model = import_matsim(Path(source), plans, begin_s=begin_s, end_s=end_s, step_s=step_s, sample_factor=sample_factor,
                              route_choice=route_choice)
    else:
        from dedp_sumo.importers.sumo import import_sumo

        if plans is not None:
            raise ConfigError("--plans is for MATSim networks; SUMO demand goes in --routes")
        model = import_sumo(Path(source), [Path(r) for r in routes], begin_s=begin_s, end_s=end_s, step_s=step_s,
                            sample_factor=sample_factor, route_choice=route_choice)
    if model.sumo_config and os.path.isabs(model.sumo_config):
        # the model file names its scenario relative to itself (Model.sumo_config)
        model = dataclasses.replace(model, sumo_config=os.path.relpath(model.sumo_config, Path(output).resolve().parent))
    save_model(model, output)
    return model

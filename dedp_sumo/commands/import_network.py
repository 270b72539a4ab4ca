"""``dedp-sumo import-network``: a SUMO or MATSim scenario becomes a model file."""
from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Sequence

from dedp_sumo.errors import ConfigError, InputError
from dedp_sumo.filenames import relative_to
from dedp_sumo.importers.safexml import root_tag
from dedp_sumo.model.core import Model
from dedp_sumo.model.io import save_model
from dedp_sumo.model.webster import replace_never_switching, serve_unserved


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
    step_s: float | str = 60.0,
    sample_factor: float | None = None,
    route_choice: str = "destination",
    road_cells: bool = True,
    trip_routing: str = "sumo",
) -> Model:
    """Read ``source`` (+ demand), build the model and write it atomically to ``output``.

    ``step_s="auto"``: the longest step (of :data:`~dedp_sumo.model.core.STEP_LADDER`)
    at which the demand's trips take at most RESOLUTION_RATIO times their free-flow
    time in the model (:meth:`Model.step_resolution`).  ``trip_routing``: a SUMO
    scenario's trips without routes take the routes SUMO drives ("sumo") or free-flow paths."""
    routing = {"trip_routing": trip_routing, "routing_cache": {}}  # one SUMO run for both builds of --step auto
    if step_s == "auto":
        # routes and link times do not depend on the step, so a first build finds it
        model = _import(Path(source), plans, routes, begin_s, end_s, 60.0, sample_factor, route_choice, routing)
        step_s = dataclasses.replace(model, road_cells=bool(road_cells)).step_resolution()["resolving_step_s"]
        if step_s != model.time.step_s:
            model = _import(Path(source), plans, routes, begin_s, end_s, step_s, sample_factor, route_choice, routing)
    else:
        if not isinstance(step_s, (int, float)) or not step_s > 0:
            raise ConfigError(f"--step {step_s}: the time step must be positive seconds or auto")
        model = _import(Path(source), plans, routes, begin_s, end_s, float(step_s), sample_factor, route_choice, routing)
    # a program that never switches, or never serves some demand, cannot be retimed into
    # one that works: the model runs Webster's instead (with a phase for that demand)
    model = dataclasses.replace(replace_never_switching(serve_unserved(model)), road_cells=bool(road_cells))
    if model.sumo_config and os.path.isabs(model.sumo_config):
        # the model file names its scenario relative to itself (Model.sumo_config)
        model = dataclasses.replace(model, sumo_config=os.path.relpath(model.sumo_config, Path(output).resolve().parent))
    if model.source_format == "matsim":
        # so do MATSim models their network, plans and config: validate then finds them
        # from any working directory, and after the model moved together with them
        model = dataclasses.replace(model, source_files=tuple(relative_to(f, Path(output).resolve().parent)
                                                              for f in model.source_files))
    save_model(model, output)
    return model


def _import(source: Path, plans, routes, begin_s, end_s, step_s: float, sample_factor: float | None, route_choice: str,
            routing: dict) -> Model:
    fmt = detect_format(source)
    if fmt == "matsim":
        from dedp_sumo.importers.matsim import import_matsim

        if routes:
            raise ConfigError("--routes is for SUMO networks; MATSim demand goes in --plans")
        # MATSim plans carry their routes; the few legs without one are routed at free flow
        return import_matsim(source, plans, begin_s=begin_s, end_s=end_s, step_s=step_s, sample_factor=sample_factor,
                             route_choice=route_choice)
    from dedp_sumo.importers.sumo import import_sumo

    if plans is not None:
        raise ConfigError("--plans is for MATSim networks; SUMO demand goes in --routes")
    return import_sumo(source, [Path(r) for r in routes], begin_s=begin_s, end_s=end_s, step_s=step_s,
                       sample_factor=sample_factor, route_choice=route_choice, **routing)

"""The runnable SUMO scenario behind an ``optimize`` run.

The run's model (:class:`dedp_sumo.rundir.RunDir` finds it) says where its SUMO
scenario is:

* **SUMO-imported** models carry ``sumo_config`` (relative to the model file, or
  absolute in older files): that ``.sumocfg`` is replayed as the user wrote it.
* **MATSim-imported** models carry none.  Next to the MATSim network we look for a
  bundled conversion (``<name>.sumocfg`` with its ``<name>.idmap.json``, as
  ``networks/synthtown`` ships) whose vehicles are the model's agents; otherwise the
  network and plans are converted with :func:`~dedp_sumo.importers.matsim_to_sumo.matsim_to_sumo`
  into ``work_dir``.  MATSim scenarios have activity plans, so their agents get a
  Charypar-Nagel score.

A model imported with sample factor ``f`` is replayed with ``sumo --scale 1/f``
(SynthTown: ``f = 0.2``, 50 agents, 250 SUMO vehicles), so SUMO sees the load the
model's scaled capacities stand for.
"""
from __future__ import annotations

import json
from pathlib import Path

from dedp_sumo.errors import ConfigError, InputError
from dedp_sumo.filenames import find_path
from dedp_sumo.importers import safexml
from dedp_sumo.model.core import Model
from dedp_sumo.replay.plan import Scenario
from dedp_sumo.rundir import RunDir


def _vehicle_ids(route_files) -> set[str]:
    ids: set[str] = set()
    for f in route_files:
        for ev, el in safexml.iter_elements(f, {"vehicle", "trip", "person"}):
            if ev == "end":
                if el.get("id") is not None:
                    ids.add(el.get("id"))
                el.clear()
    return ids


def _read_cfg(cfg: Path):
    from dedp_sumo.importers.sumo import read_sumocfg

    return read_sumocfg(cfg)


def _matsim_sumocfg(model: Model, model_file: Path, work_dir: Path, bases: tuple[Path, ...] = ()) -> tuple[Path, dict[str, str]]:
    if len(model.source_files) < 2:
        raise ConfigError(f"{model_file}: a MATSim model without plans has no demand to replay in SUMO; import it with --plans")
    # the sources are named relative to the model file (older model files: as
    # import-network was given them, relative to where it ran, which is usually the
    # model file's folder or one of its ancestors)
    bases = tuple(x for b in (bases or (model_file.parent,)) for x in (b, *b.parents))
    net = find_path(model.source_files[0], *bases, cwd_first=False)
    plans = find_path(model.source_files[1], *bases, cwd_first=False)
    if net is None or plans is None:
        missing = model.source_files[0] if net is None else model.source_files[1]
        raise ConfigError(f"{model_file}: its MATSim source '{missing}' is not found (relative to the model file; in older "
                          f"model files to where import-network ran); keep the MATSim files beside the model file as they were, or re-import")
    agents = {a.id for a in model.agents}
    link_ids = {l.source_id for l in model.locations if l.is_link}
    for cfg in sorted(net.parent.glob("*.sumocfg")):
        idmap_file = cfg.with_name(cfg.name[: -len(".sumocfg")] + ".idmap.json")
        if not idmap_file.is_file():
            continue
        try:
            idmap = json.loads(idmap_file.read_text())
            sc = _read_cfg(cfg)
        except (json.JSONDecodeError, InputError):
            continue
        # a bundled conversion only stands for this model if it runs exactly its agents
        # on its links (a re-import with other plans must not replay stale routes)
        if set(idmap) >= link_ids and _vehicle_ids(sc.route_files) == agents:
            return cfg, idmap
    from dedp_sumo.importers.matsim_to_sumo import matsim_to_sumo

    out = Path(work_dir) / "sumo"
    cfg = matsim_to_sumo(net, plans, out, model.name or "scenario")
    return cfg, json.loads(cfg.with_name(cfg.name[: -len(".sumocfg")] + ".idmap.json").read_text())


def scenario_for_model(model: Model, model_file: Path, work_dir: Path, bases: tuple[Path, ...] = ()) -> Scenario:
    """``bases``: folders the model's relative names resolve against, first hit wins
    (default: the model file's; :attr:`RunInfo.scenario_bases` for a bundled copy)."""
    model_file = Path(model_file).resolve()
    bases = tuple(Path(b) for b in bases) or (model_file.parent,)
    idmap: dict[str, str] = {}
    if model.sumo_config:
        cfg = Path(model.sumo_config)
        if not cfg.is_absolute():
            cfg = next((b / cfg for b in bases if (b / cfg).is_file()), bases[0] / cfg)
        if not cfg.is_file():
            raise ConfigError(f"{model_file} sumo_config: '{model.sumo_config}' ({cfg}) not found; keep the scenario next to the model file or re-import")
        cfg_idmap = cfg.with_name(cfg.name[: -len(".sumocfg")] + ".idmap.json") if cfg.name.endswith(".sumocfg") else None
        if cfg_idmap is not None and cfg_idmap.is_file():
            idmap = json.loads(cfg_idmap.read_text())
    elif model.source_format == "matsim":
        cfg, idmap = _matsim_sumocfg(model, model_file, work_dir, bases)
    else:
        raise ConfigError(f"{model_file}: the model names no SUMO scenario (sumo_config is empty); import it from a .sumocfg to validate it")
    sc = _read_cfg(cfg)
    begin = sc.begin_s if sc.begin_s is not None else 0.0
    end = sc.end_s if sc.end_s is not None else model.time.end_s
    # the measured counts must cover the model's horizon
    end = max(end, model.time.end_s)
    return Scenario(
        name=model.name,
        sumocfg=cfg.resolve(),
        net_file=sc.net.resolve(),
        route_files=tuple(p.resolve() for p in sc.route_files),
        additional_files=tuple(p.resolve() for p in sc.additional_files),
        begin_s=float(begin),
        end_s=float(end),
        scale=1.0 / model.sample_factor,
        id_map=tuple(sorted((k, v) for k, v in idmap.items() if k != v)),
        has_plans=model.source_format == "matsim",
        model_file=model_file,
    )


def scenario_for_run(run_dir: Path, work_dir: Path) -> Scenario:
    """The scenario that replays RUN_DIR's model in SUMO (see the module docstring)."""
    info = RunDir(run_dir).load()
    return scenario_for_model(info.model, info.model_file, work_dir, info.scenario_bases)


"""The runnable SUMO scenario behind an ``optimize`` run.

``RUN_DIR/run.json`` names the model file relative to RUN_DIR and by its sha256
(:func:`model_record`), so a RUN_DIR moved together with its model file, or validated
from any working directory, still finds it; ``optimize --bundle-model`` keeps a copy
in RUN_DIR.  The model says where its SUMO scenario is:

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
from dataclasses import dataclass
from pathlib import Path

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ConfigError, InputError, ModelFormatError
from dedp_sumo.filenames import relative_to, sha256_file
from dedp_sumo.importers import safexml
from dedp_sumo.model.core import Model
from dedp_sumo.model.io import load_model
from dedp_sumo.replay.plan import Scenario


@dataclass(frozen=True)
class RunInfo:
    """What an ``optimize`` RUN_DIR holds, resolved."""

    run_dir: Path
    model_file: Path
    model: Model
    controls: tuple[str, ...]
    policy_kind: str
    outputs: tuple[str, ...]
    meta: dict
    #: where a bundled model was when the run was optimized (its relative names point from there)
    model_origin: Path | None = None

    def output(self, name: str) -> Path | None:
        p = self.run_dir / name
        return p if p.is_file() else None

    @property
    def scenario_bases(self) -> tuple[Path, ...]:
        """Folders the model's relative names (its SUMO or MATSim files) resolve against."""
        return ((self.model_origin.parent,) if self.model_origin is not None else ()) + (self.model_file.parent,)


def _resolve(p: str, *bases: Path, cwd_first: bool = True) -> Path | None:
    """``p`` as given (absolute, or relative to the working directory), else relative
    to each of ``bases``: older run.json and model files store paths as the user typed
    them.  ``cwd_first=False`` tries the working directory last."""
    path = Path(p)
    if path.is_absolute():
        return path if path.exists() else None
    cands = [b / path for b in bases]
    cands.insert(0 if cwd_first else len(cands), Path.cwd() / path)
    for cand in cands:
        if cand.exists():
            return cand.resolve()
    return None


def bundled_name(model_file: Path) -> str:
    """The name of a model file's copy in RUN_DIR (``optimize --bundle-model``)."""
    return "model.json.gz" if Path(model_file).name.endswith(".gz") else "model.json"


def model_record(model_file: Path, run_dir: Path, *, bundle: bool = False) -> dict:
    """run.json's keys for the model file: its path relative to RUN_DIR and its sha256;
    with ``bundle`` a copy in RUN_DIR (:func:`bundled_name`) and where it came from."""
    model_file, run_dir = Path(model_file).resolve(), Path(run_dir)
    digest = sha256_file(model_file)
    if not bundle:
        return {"model_file": relative_to(model_file, run_dir), "model_sha256": digest, "model_bundled": False}
    dest = run_dir / bundled_name(model_file)
    origin = relative_to(model_file, run_dir)
    if dest.resolve() == model_file:  # resumed from the bundled copy itself: keep where it came from
        try:
            origin = json.loads((run_dir / "run.json").read_text()).get("model_origin") or origin
        except (OSError, ValueError):
            pass
    elif not (dest.is_file() and sha256_file(dest) == digest):
        with open(model_file, "rb") as src, atomic_write(dest, "wb") as fh:
            for block in iter(lambda: src.read(1 << 20), b""):
                fh.write(block)
    return {"model_file": dest.name, "model_sha256": digest, "model_bundled": True, "model_origin": origin}


def check_model(rj: Path, model_file: Path, digest: str) -> None:
    """The one-line error for a model file that is not the one a run was optimized on."""
    actual = sha256_file(model_file)
    if actual != digest:
        raise InputError(f"{rj} <model_file>: {model_file} has sha256 {actual}, not the run's {digest}; "
                         f"give the model file the run was optimized on, or rerun optimize")


def _model_path(rj: Path, run_dir: Path, meta: dict) -> tuple[Path, Path | None]:
    """The model file run.json names (checked against its sha256) and, for a bundled
    copy, where the original was."""
    ref, digest = str(meta["model_file"]), meta.get("model_sha256")
    if not digest:
        # an older run.json: the path as typed where optimize ran
        found = _resolve(ref, run_dir, run_dir.parent, run_dir.parent.parent)
        if found is None:
            raise ConfigError(f"{rj} <model_file>: '{ref}' not found (tried the working directory and {run_dir}); "
                              f"run validate from where optimize ran, or rerun optimize to record the model relative to RUN_DIR")
        return found, None
    path = Path(ref) if Path(ref).is_absolute() else run_dir / ref
    if not path.is_file():
        raise InputError(f"{rj} <model_file>: '{ref}' ({path.resolve()}) not found; put the model file with sha256 {digest} "
                         f"there (move RUN_DIR together with its model file), or rerun optimize with --bundle-model")
    check_model(rj, path, digest)
    origin = meta.get("model_origin") if meta.get("model_bundled") else None
    return path.resolve(), ((run_dir / origin).resolve() if origin else None)


def load_run(run_dir: Path) -> RunInfo:
    run_dir = Path(run_dir)
    rj = run_dir / "run.json"
    if not rj.is_file():
        raise ConfigError(f"{rj}: not found; pass the RUN_DIR of a finished 'dedp-sumo optimize'")
    try:
        meta = json.loads(rj.read_text())
        meta["model_file"]
    except (json.JSONDecodeError, KeyError, TypeError) as e:
        raise ModelFormatError(f"{rj}: unreadable run description ({type(e).__name__}: {e}); rerun optimize") from None
    model_file, origin = _model_path(rj, run_dir, meta)
    model = load_model(model_file)
    cfg = meta.get("config") or {}
    return RunInfo(run_dir=run_dir.resolve(), model_file=model_file, model=model, controls=tuple(cfg.get("controls") or ()),
                   policy_kind=str(cfg.get("policy") or "table"), outputs=tuple(meta.get("outputs") or ()), meta=meta,
                   model_origin=origin)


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
    net = _resolve(model.source_files[0], *bases, cwd_first=False)
    plans = _resolve(model.source_files[1], *bases, cwd_first=False)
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
    info = load_run(run_dir)
    return scenario_for_model(info.model, info.model_file, work_dir, info.scenario_bases)


"""A run directory (RUN_DIR): what ``optimize`` and ``benchmark`` write there and what
``validate`` reads back, through one typed object.

* ``policy.pt``: the policy document (tables a replay needs, the torch state of the
  policy), ``checkpoint.pt``: the optimizer's state after the last epoch; both hold
  tensors and plain data only (:mod:`dedp_sumo.tensorfile`);
* ``run.json``: what the run was (format :data:`RUN_FORMAT`, version
  :data:`RUN_VERSION`), with the model file relative to RUN_DIR and its sha256, so a
  RUN_DIR moved together with its model file, or validated from any working
  directory, still finds it; ``optimize --bundle-model`` keeps a copy in RUN_DIR;
* ``training.csv`` (``epoch,value,wall_s``), ``prediction.csv`` (expected count per
  location and time point), ``training.png``;
* the SUMO-native and MATSim-native outputs (:data:`SIGNALS`, :data:`ROUTES`,
  :data:`PLANS`), written by their format's writer at :meth:`RunDir.file`.
"""
from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dedp_sumo import tensorfile
from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ConfigError, InputError, ModelFormatError
from dedp_sumo.filenames import find_path, relative_to, sha256_file
from dedp_sumo.model.core import Model
from dedp_sumo.model.io import load_model

RUN_FORMAT = "dedp-sumo-run"
#: 1: run.json without a format, its model path as typed where optimize ran (still read)
RUN_VERSION = 2
POLICY_FORMAT = "dedp-sumo-policy"
POLICY_VERSION = 1

POLICY = "policy.pt"
CHECKPOINT = "checkpoint.pt"
RUN_JSON = "run.json"
TRAINING = "training.csv"
PREDICTION = "prediction.csv"
PLOT = "training.png"
SIGNALS = "signals.add.xml"
ROUTES = "routes.rou.xml"
PLANS = "plans.xml.gz"


def policy_document(*, config: dict, policy_kind: str, tables: dict, model_file: str | os.PathLike,
                    model_summary: dict, state_dict: dict | None = None, epochs: int = 0,
                    value: float | None = None) -> dict:
    """The self-describing policy file's content: the configuration, the model it was
    learned on, the tables a replay needs and the torch state to rebuild the policy."""
    return {"format": POLICY_FORMAT, "version": POLICY_VERSION, "config": config, "model_file": str(model_file),
            "model_summary": model_summary, "policy_kind": policy_kind, "state_dict": dict(state_dict or {}),
            "tables": tables, "epochs": epochs, "value": value}


def read_policy(path: str | os.PathLike) -> dict:
    """A policy file's document, checked to be one this version reads."""
    p = Path(path)
    doc = tensorfile.load(p, what="policy file", fix="rerun optimize")
    if not isinstance(doc, dict) or doc.get("format") != POLICY_FORMAT:
        raise ModelFormatError(f"{p}: not a dedp-sumo policy file; pass the policy.pt of an optimize run")
    if doc.get("version") != POLICY_VERSION:
        raise ModelFormatError(f"{p}: policy format version {doc.get('version')} is not supported "
                               f"(this dedp-sumo reads {POLICY_VERSION}); rerun optimize")
    return doc


def bundled_name(model_file: Path) -> str:
    """The name of a model file's copy in RUN_DIR (``optimize --bundle-model``)."""
    return "model.json.gz" if Path(model_file).name.endswith(".gz") else "model.json"


def check_model(rj: Path, model_file: Path, digest: str) -> None:
    """The one-line error for a model file that is not the one a run was optimized on."""
    actual = sha256_file(model_file)
    if actual != digest:
        raise InputError(f"{rj} <model_file>: {model_file} has sha256 {actual}, not the run's {digest}; "
                         f"give the model file the run was optimized on, or rerun optimize")


@dataclass(frozen=True)
class RunInfo:
    """What a RUN_DIR holds, resolved."""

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


@dataclass(frozen=True)
class RunDir:
    path: Path

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path))

    def file(self, name: str) -> Path:
        return self.path / name

    def output(self, name: str) -> Path | None:
        p = self.path / name
        return p if p.is_file() else None

    def remove(self, *names: str) -> None:
        for name in names:
            (self.path / name).unlink(missing_ok=True)

    # -- torch files -------------------------------------------------------------------
    def write_policy(self, doc: dict) -> None:
        tensorfile.save(self.file(POLICY), doc)

    def read_policy(self) -> dict:
        return read_policy(self.file(POLICY))

    def has_checkpoint(self) -> bool:
        return self.file(CHECKPOINT).exists()

    def write_checkpoint(self, state: dict) -> None:
        tensorfile.save(self.file(CHECKPOINT), state)

    def read_checkpoint(self) -> dict:
        p = self.file(CHECKPOINT)
        if not p.is_file():
            raise ConfigError(f"{p}: no checkpoint to resume; run without --resume first")
        return tensorfile.load(p, what="checkpoint", fix="delete it and rerun without --resume")

    # -- tables ------------------------------------------------------------------------
    def write_training(self, history: list[dict]) -> None:
        """``training.csv``: ``epoch,value,wall_s`` per epoch (value: total reward per episode)."""
        with atomic_write(self.file(TRAINING)) as fh:
            w = csv.writer(fh)
            w.writerow(["epoch", "value", "wall_s"])
            for h in history:
                w.writerow([h["epoch"], repr(h["value"]), f"{h['wall_s']:.4f}"])

    def write_prediction(self, model: Model, mean: np.ndarray) -> None:
        """``prediction.csv``: the expected count per location (columns, model order) per
        time point (rows, ``mean[t]``)."""
        times = model.time.begin_s + model.time.step_s * np.arange(mean.shape[0])
        with atomic_write(self.file(PREDICTION)) as fh:
            w = csv.writer(fh)
            w.writerow(["time_s"] + [l.id for l in model.locations])
            for t in range(mean.shape[0]):
                w.writerow([f"{times[t]:g}"] + [f"{x:.6g}" for x in mean[t]])

    # -- run.json ----------------------------------------------------------------------
    def model_record(self, model_file: Path, *, bundle: bool = False) -> dict:
        """run.json's keys for the model file: its path relative to RUN_DIR and its sha256;
        with ``bundle`` a copy in RUN_DIR (:func:`bundled_name`) and where it came from."""
        model_file = Path(model_file).resolve()
        digest = sha256_file(model_file)
        if not bundle:
            return {"model_file": relative_to(model_file, self.path), "model_sha256": digest, "model_bundled": False}
        dest = self.file(bundled_name(model_file))
        origin = relative_to(model_file, self.path)
        if dest.resolve() == model_file:  # resumed from the bundled copy itself: keep where it came from
            origin = self.read_meta(missing_ok=True).get("model_origin") or origin
        elif not (dest.is_file() and sha256_file(dest) == digest):
            with open(model_file, "rb") as src, atomic_write(dest, "wb") as fh:
                for block in iter(lambda: src.read(1 << 20), b""):
                    fh.write(block)
        return {"model_file": dest.name, "model_sha256": digest, "model_bundled": True, "model_origin": origin}

    def write_meta(self, doc: dict, model_file: Path, *, bundle: bool = False) -> None:
        """``run.json``: ``doc`` with the format, its version and the model record."""
        full = {"format": RUN_FORMAT, "version": RUN_VERSION, **self.model_record(model_file, bundle=bundle), **doc}
        with atomic_write(self.file(RUN_JSON)) as fh:
            json.dump(full, fh, indent=2)

    def read_meta(self, *, missing_ok: bool = False) -> dict:
        rj = self.file(RUN_JSON)
        try:
            meta = json.loads(rj.read_text())
        except FileNotFoundError:
            if missing_ok:
                return {}
            raise ConfigError(f"{rj}: not found; pass the RUN_DIR of a finished 'dedp-sumo optimize'") from None
        except (OSError, ValueError) as e:
            if missing_ok:
                return {}
            raise ModelFormatError(f"{rj}: unreadable run description ({type(e).__name__}: {e}); rerun optimize") from None
        if not isinstance(meta, dict) or "model_file" not in meta:
            raise ModelFormatError(f"{rj}: not a run description (no model_file); rerun optimize")
        version = meta.get("version", 1) if meta.get("format", RUN_FORMAT) == RUN_FORMAT else None
        if version not in (1, RUN_VERSION):
            raise ModelFormatError(f"{rj}: run format {meta.get('format')!r} version {meta.get('version')!r} is not supported "
                                   f"(this dedp-sumo reads {RUN_FORMAT} 1 to {RUN_VERSION}); rerun optimize with this version")
        return meta

    def _model_path(self, meta: dict) -> tuple[Path, Path | None]:
        """The model file run.json names (checked against its sha256) and, for a bundled
        copy, where the original was."""
        rj, run_dir = self.file(RUN_JSON), self.path
        ref, digest = str(meta["model_file"]), meta.get("model_sha256")
        if not digest:
            # version 1: the path as typed where optimize ran
            found = find_path(ref, run_dir, run_dir.parent, run_dir.parent.parent)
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

    def load(self) -> RunInfo:
        meta = self.read_meta()
        model_file, origin = self._model_path(meta)
        cfg = meta.get("config") or {}
        return RunInfo(run_dir=self.path.resolve(), model_file=model_file, model=load_model(model_file),
                       controls=tuple(cfg.get("controls") or ()), policy_kind=str(cfg.get("policy") or "table"),
                       outputs=tuple(meta.get("outputs") or ()), meta=meta, model_origin=origin)

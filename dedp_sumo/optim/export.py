"""The learned policy as plain tables, and its versioned policy file.

The policy file is self-describing: the configuration, the model it was learned on,
the tables a replay needs (departure curves, splits, green shares per interval), and
the torch state to rebuild an NN policy for closed-loop control.
"""
from __future__ import annotations

import csv
import os
from dataclasses import asdict
from pathlib import Path

import numpy as np
import torch

from dedp_sumo import tensorfile
from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import ModelFormatError

POLICY_FORMAT = "dedp-sumo-policy"
POLICY_VERSION = 1


@torch.no_grad()
def policy_tables(opt, traj=None) -> dict:
    """Departure curves [n_dep, H], splits [E, n_route_int], greens [P, n_sig_int],
    and per signal the learned factor on its green time and offset shift (s).

    Closed-loop quantities are read along the expected trajectory (``traj``)."""
    cm, cmap, pol = opt.cm, opt.cmap, opt.policy
    traj = traj or opt.evaluate()
    pol.begin_pass()
    n_r, n_s = cmap.n_intervals("routes"), cmap.n_intervals("signals")
    split = np.zeros((cm.E, n_r))
    green = np.zeros((len(cm.phase_signal), n_s))
    for k in range(max(n_r, n_s)):
        if k < n_r:
            t = min(k * cmap.route_interval, cm.H - 1)
            split[:, k] = pol(t, traj.mean[t], traj.departed[t]).split.cpu().numpy()
        if k < n_s:
            t = min(k * cmap.signal_interval, cm.H - 1)
            green[:, k] = pol(t, traj.mean[t], traj.departed[t]).green.cpu().numpy()
    scale, shift = getattr(pol, "_timing", (None, None))
    return {
        "departure_curve": traj.departed[1:].T.cpu().numpy() if traj.departed.numel() else np.zeros((0, cm.H)),
        "planned_curve": cmap._curve.cpu().numpy() if cmap._curve is not None else None,
        "split": split,
        "green": green,
        # learned cycles and offsets (cycle timing; None: the programs' own)
        "cycle_scale": None if scale is None else scale.detach().cpu().numpy(),
        "offset_shift": None if shift is None else shift.detach().cpu().numpy(),
        "route_interval_s": cmap.route_interval * cm.dt,
        "signal_interval_s": cmap.signal_interval * cm.dt,
    }


def save_policy(path: Path, opt, tables: dict, model_file: str) -> None:
    tensorfile.save(path, {
        "format": POLICY_FORMAT,
        "version": POLICY_VERSION,
        "config": asdict(opt.config),
        "model_file": model_file,
        "model_summary": opt.model.summary(),
        "policy_kind": opt.config.policy,
        "state_dict": {k: v.cpu() for k, v in opt.policy.state_dict().items()},
        "tables": tables,
        "epochs": opt.epoch_index,
        "value": opt.history[-1]["value"] if opt.history else None,
    })


def write_training_csv(path: Path, history: list[dict]) -> None:
    """``training.csv``: ``epoch,value,wall_s`` per epoch (value: total reward per episode)."""
    with atomic_write(path) as fh:
        w = csv.writer(fh)
        w.writerow(["epoch", "value", "wall_s"])
        for h in history:
            w.writerow([h["epoch"], repr(h["value"]), f"{h['wall_s']:.4f}"])


def write_prediction_csv(path: Path, model, mean: np.ndarray) -> None:
    """``prediction.csv``: the expected count per location (columns, model order) per
    time point (rows, ``mean[t]``)."""
    times = model.time.begin_s + model.time.step_s * np.arange(mean.shape[0])
    with atomic_write(path) as fh:
        w = csv.writer(fh)
        w.writerow(["time_s"] + [l.id for l in model.locations])
        for t in range(mean.shape[0]):
            w.writerow([f"{times[t]:g}"] + [f"{x:.6g}" for x in mean[t]])


def load_policy(path: str | os.PathLike) -> dict:
    p = Path(path)
    doc = tensorfile.load(p, what="policy file", fix="rerun optimize")
    if not isinstance(doc, dict) or doc.get("format") != POLICY_FORMAT:
        raise ModelFormatError(f"{p}: not a dedp-sumo policy file; pass the policy.pt of an optimize run")
    if doc.get("version") != POLICY_VERSION:
        raise ModelFormatError(f"{p}: policy format version {doc.get('version')} is not supported (this dedp-sumo reads {POLICY_VERSION}); rerun optimize")
    return doc

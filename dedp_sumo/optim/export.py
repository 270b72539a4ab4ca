"""The learned policy as plain tables, and as the document of its policy file
(:mod:`dedp_sumo.rundir` writes and reads it): the configuration, the model it was
learned on, the tables a replay needs (departure curves, splits, green shares per
interval), and the torch state to rebuild an NN policy for closed-loop control.
"""
from __future__ import annotations

from dataclasses import asdict

import numpy as np
import torch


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


def policy_doc(opt, tables: dict, model_file: str) -> dict:
    """The optimizer's policy as the policy file holds it (:func:`dedp_sumo.rundir.policy_document`)."""
    from dedp_sumo.rundir import policy_document

    return policy_document(config=asdict(opt.config), policy_kind=opt.config.policy, tables=tables, model_file=model_file,
                           model_summary=opt.model.summary(), state_dict=opt.policy.state_dict(), epochs=opt.epoch_index,
                           value=opt.history[-1]["value"] if opt.history else None)

"""How well the model predicted what SUMO measured.

The model's prediction is ``RUN_DIR/prediction.csv``: the expected count per location
and time step under the learned policy, in model units (one modelled individual
stands for ``1/f`` vehicles).  SUMO's measurement is the count of vehicles per
location at the same times under the ``dedp`` plan, averaged over the seeds and
scaled to model units (``measured * f``).

``R^2 = 1 - sum (measured - predicted)^2 / sum (measured - mean(measured))^2`` over all
(location, time) pairs, and the mean absolute error, overall and per location kind
(``link``, ``facility``).  R^2 is 1 for a perfect prediction, 0 for one no better than
the measured mean, and negative for worse.

SUMO's own runs disagree with each other (seeds insert, route and queue differently),
so even the expected count itself would not reach R^2 1 against a mean of a few runs:
``ceiling_r2`` estimates the R^2 it would reach, ``1 - sum(s^2 / R) / ss_tot``, with
``s^2`` the runs' variance at each (location, time) and R the runs.  On the bundled
grid with 5 runs it is about 0.8 for the road links.
"""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from dedp_sumo.errors import ModelFormatError


def read_prediction(path: Path) -> tuple[np.ndarray, list[str], np.ndarray]:
    """``(times [T], location ids [M], expected counts [T, M])`` of a prediction.csv."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
        head, body = rows[0], rows[1:]
        if head[0] != "time_s":
            raise ValueError("the first column is not time_s")
        data = np.array([[float(x) for x in r] for r in body if r], dtype=float)
    except (OSError, IndexError, ValueError) as e:
        raise ModelFormatError(f"{path}: not a prediction.csv of optimize ({type(e).__name__}: {e}); rerun optimize") from None
    return data[:, 0], head[1:], data[:, 1:]


def r2_mae(measured: np.ndarray, predicted: np.ndarray) -> dict[str, float | int | None]:
    m, p = np.asarray(measured, float).ravel(), np.asarray(predicted, float).ravel()
    ok = np.isfinite(m) & np.isfinite(p)
    m, p = m[ok], p[ok]
    if m.size == 0:
        return {"r2": None, "mae": None, "n": 0}
    ss_res = float(np.sum((m - p) ** 2))
    ss_tot = float(np.sum((m - m.mean()) ** 2))
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else (1.0 if ss_res == 0 else None)
    return {"r2": r2, "mae": float(np.mean(np.abs(m - p))), "n": int(m.size)}


def ceiling_r2(runs: np.ndarray) -> float | None:
    """The R^2 the expected counts would reach against the mean of ``runs`` [R, ...]:
    what the runs' own scatter leaves (None for fewer than 2 runs)."""
    runs = np.asarray(runs, float)
    if runs.shape[0] < 2:
        return None
    mean = runs.mean(0)
    ok = np.isfinite(mean)
    ss_tot = float(np.sum((mean[ok] - mean[ok].mean()) ** 2))
    if ss_tot <= 0:
        return None
    noise = float(np.sum(runs.var(0, ddof=1)[ok])) / runs.shape[0]
    return 1.0 - noise / ss_tot


def fidelity(pred_times: np.ndarray, pred_ids: Sequence[str], predicted: np.ndarray, meas_times: np.ndarray,
             meas_ids: Sequence[str], measured: np.ndarray, kinds: Mapping[str, str],
             runs: np.ndarray | None = None) -> dict:
    """Compare on the common times and locations; ``measured`` is in model units.

    ``kinds`` maps a location id to its kind ("link" / "facility"); the result has
    ``r2``, ``mae``, ``n`` overall and the same per kind under the kind's name.  With
    ``runs`` [R, T, M] (the runs ``measured`` is the mean of, in model units), each also
    has ``ceiling_r2`` (:func:`ceiling_r2`)."""
    t_index = {round(float(t), 3): i for i, t in enumerate(meas_times)}
    rows = [(i, t_index[round(float(t), 3)]) for i, t in enumerate(pred_times) if round(float(t), 3) in t_index]
    m_index = {l: j for j, l in enumerate(meas_ids)}
    cols = [(i, m_index[l]) for i, l in enumerate(pred_ids) if l in m_index]
    if not rows or not cols:
        return {"r2": None, "mae": None, "n": 0}
    pi, mi = np.array([r[0] for r in rows]), np.array([r[1] for r in rows])
    pc, mc = np.array([c[0] for c in cols]), np.array([c[1] for c in cols])
    P = predicted[np.ix_(pi, pc)]
    Mm = measured[np.ix_(mi, mc)]
    Rr = np.asarray(runs, float)[:, mi][:, :, mc] if runs is not None else None
    out = r2_mae(Mm, P)
    if Rr is not None:
        out["ceiling_r2"] = ceiling_r2(Rr)
    ids = [pred_ids[i] for i in pc]
    for kind in sorted({kinds.get(l, "other") for l in ids}):
        sel = np.array([kinds.get(l, "other") == kind for l in ids])
        out[kind] = r2_mae(Mm[:, sel], P[:, sel])
        if Rr is not None:
            out[kind]["ceiling_r2"] = ceiling_r2(Rr[:, :, sel])
    # the locations that miss most, so a reader sees where model and SUMO disagree
    err = np.nanmean(np.abs(Mm - P), axis=0)
    worst = np.argsort(-np.nan_to_num(err))[:5]
    out["worst_locations"] = [{"location": ids[j], "mae": float(err[j])} for j in worst if np.isfinite(err[j])]
    return out

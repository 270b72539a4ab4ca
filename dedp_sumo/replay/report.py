"""``report.json``, ``report.md`` and the plots of a validation.

Everything is written atomically, and a report is written whatever failed: a
policy whose runs all failed appears with ``null`` metrics and its reasons.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from dedp_sumo.atomic import atomic_write
from dedp_sumo.plotting import pyplot, save_png
from dedp_sumo.replay.metrics import METRIC_KEYS, interval
from dedp_sumo.replay.plan import RunResult

#: extra per-run metrics carried into the report (with their intervals)
EXTRA_KEYS = ("reward", "time_loss_s", "depart_delay_s", "unfinished", "vehicles", "teleports")

LABELS = {
    "delay_s": "delay (s)", "travel_time_s": "travel time (s)", "waiting_time_s": "waiting (s)", "arrived": "arrived",
    "never_inserted": "never inserted", "score": "score / agent", "reward": "model reward / agent",
}


def _clean(x):
    """JSON without NaN/inf (they become null)."""
    if isinstance(x, float):
        return x if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.floating, np.integer)):
        return _clean(x.item())
    return x


def policy_table(results: Sequence[RunResult], order: Sequence[str], notes: Mapping[str, str] | None = None) -> dict:
    """Per policy: the mean of every metric over its successful runs, and 95 % intervals."""
    out = {}
    for name in order:
        rs = [r for r in results if r.policy == name]
        ok = [r for r in rs if r.ok]
        entry: dict = {}
        ci: dict = {}
        for k in METRIC_KEYS + EXTRA_KEYS:
            iv = interval(r.metrics.get(k) for r in ok)
            entry[k] = iv["mean"]
            ci[k] = [iv["lo"], iv["hi"]]
        entry["interval95"] = ci
        timed = [r.metrics for r in ok if r.metrics.get("decisions")]
        if timed:
            # a controller's wall time per decision: the mean over runs, and the longest
            iv_s = timed[0]["decision_interval_s"]
            longest = max(m["decision_ms_max"] for m in timed)
            entry["decision_ms"] = {"mean": float(np.mean([m["decision_ms_mean"] for m in timed])), "max": longest,
                                    "interval_s": iv_s, "max_share_of_interval": longest / (1e3 * iv_s)}
        entry["runs_ok"] = len(ok)
        entry["runs_failed"] = len(rs) - len(ok)
        entry["seeds"] = sorted(r.seed for r in rs)
        if notes and name in notes:
            entry["notes"] = notes[name]
        out[name] = entry
    return out


def _fmt(v, ci=None, digits=1) -> str:
    if v is None:
        return "n/a"
    s = f"{v:.{digits}f}"
    if ci and ci[0] is not None and ci[1] is not None:
        s += f" ± {(ci[1] - ci[0]) / 2:.{digits}f}"
    return s


def markdown(report: dict) -> str:
    sc = report["scenario"]
    lines = [f"# Validation of {report.get('run_dir', '')} in SUMO", "",
             f"Scenario `{sc['name']}` ({sc['sumocfg']}), SUMO `--scale {sc['scale']:g}`, {report['runs']} seeds "
             f"({', '.join(map(str, report['seeds']))}), simulated {sc['begin_s']:g}-{sc['end_s']:g} s.  "
             "Mean ± half-width of the 95 % t-interval over the seeds; delay = timeLoss + departDelay "
             "(never inserted: end - depart), in SUMO vehicles.", ""]
    if report.get("model_warning"):
        lines += [f"**Model resolution**: {report['model_warning']}", ""]
    keys = ["delay_s", "travel_time_s", "waiting_time_s", "arrived", "never_inserted"]
    if any(p.get("score") is not None for p in report["policies"].values()):
        keys.append("score")
    if any(p.get("reward") is not None for p in report["policies"].values()):
        keys.append("reward")
    lines.append("| policy | runs ok | " + " | ".join(LABELS[k] for k in keys) + " |")
    lines.append("|---|---|" + "---|" * len(keys))
    for name, p in report["policies"].items():
        cells = [_fmt(p.get(k), p["interval95"].get(k), 2 if k in ("score", "reward") else 1) for k in keys]
        lines.append(f"| {name} | {p['runs_ok']}/{p['runs_ok'] + p['runs_failed']} | " + " | ".join(cells) + " |")
    timed = {n: p["decision_ms"] for n, p in report["policies"].items() if p.get("decision_ms")}
    if timed:
        lines += ["", "Controllers' wall time per decision (2 cores are what SUMO and the controller share): " + "; ".join(
            f"{n} {d['mean']:.1f} ms mean, {d['max']:.1f} ms max, every {d['interval_s']:g} s" for n, d in timed.items())]
    fid = report.get("fidelity") or {}
    lines += ["", "## Fidelity (model prediction vs SUMO, dedp policy, model units)", ""]
    if fid.get("r2") is not None or fid.get("mae") is not None:
        link = fid.get("link") or {}
        if link.get("n"):
            lines += [f"Road links (the headline): **R^2 {_fmt(link.get('r2'), digits=3)}**, MAE {_fmt(link.get('mae'), digits=3)}; "
                      f"all locations R^2 {_fmt(fid.get('r2'), digits=3)} (facilities' cumulative counts raise it).", ""]
        lines.append("| locations | R^2 | R^2 SUMO's own runs allow | MAE | points |")
        lines.append("|---|---|---|---|---|")
        for label, k in _fidelity_rows(fid):
            lines.append(f"| {label} | {_fmt(k.get('r2'), digits=3)} | {_fmt(k.get('ceiling_r2'), digits=3)} | "
                         f"{_fmt(k.get('mae'), digits=3)} | {k.get('n')} |")
        lines += ["", "SUMO's runs disagree with each other, so even the expected counts would not reach R^2 1 "
                      "against their mean: the third column is the R^2 they would reach (docs/model.md)."]
        if fid.get("worst_locations"):
            lines += ["", "Largest mean absolute errors: " + ", ".join(f"`{w['location']}` {w['mae']:.2f}" for w in fid["worst_locations"])]
        if report.get("model_reward") == "durations" and report.get("model_value_per_agent") is not None:
            lines += ["", f"The optimizer's objective (`--reward durations`, the Charypar-Nagel score of mean activity durations) "
                          f"per agent under its policy: {report['model_value_per_agent']:.2f} predicted by the model; SUMO's "
                          f"Charypar-Nagel score under dedp: {_fmt(report['policies'].get('dedp', {}).get('score'), digits=2)}."]
        elif report.get("model_reward_per_agent") is not None:
            lines += ["", f"The optimizer's reward per agent under its policy: {report['model_reward_per_agent']:.2f} predicted by the model; "
                          f"the same reward of SUMO's counts under dedp: {_fmt(report['policies'].get('dedp', {}).get('reward'), digits=2)}."]
    else:
        lines.append(fid.get("note", "not computed"))
    d = fid.get("delay_s") or {}
    if d.get("model") is not None or d.get("sumo") is not None:
        lines += ["", f"Mean delay per vehicle (timeLoss + departDelay, docs/model.md): {_fmt(d.get('model'))} s predicted by "
                      f"the model, {_fmt(d.get('sumo'))} s measured in SUMO under dedp."]
    if report.get("failed"):
        lines += ["", "## Failed runs", "", "| policy | seed | reason |", "|---|---|---|"]
        for f in report["failed"]:
            lines.append(f"| {f['policy']} | {f['seed'] if f['seed'] is not None else '-'} | {f['reason']} |")
    lines += ["", "Plots: `distribution.png` (vehicles at each activity and on roads over the day), "
                  "`fidelity.png` (predicted vs measured counts: road links, all locations), `comparison.png` (policies with 95 % intervals)."]
    return "\n".join(lines) + "\n"


#: the fidelity's rows, headline first: facilities' cumulative counts make the overall
#: R^2 look near-perfect whatever the roads do
FIDELITY_ROWS = (("link", "road links"), (None, "all locations"), ("facility", "facilities"))


def _fidelity_rows(fid: dict) -> list[tuple[str, dict]]:
    rows = [(label, fid if key is None else fid.get(key)) for key, label in FIDELITY_ROWS]
    return [(label, f) for label, f in rows if f and f.get("n")]


def fidelity_line(fid: dict) -> str | None:
    """validate's one-line summary of the fidelity: the road links' R^2 first, and the
    model's mean delay per vehicle against SUMO's."""
    # the headline's ceiling only: the overall and facilities' are near 1 wherever counts accumulate
    ceiling = lambda label, f: (f" (SUMO's runs allow {f['ceiling_r2']:.3f})"
                                if label == "road links" and f.get("ceiling_r2") is not None else "")
    parts = [f"{label} R^2 {_fmt(f.get('r2'), digits=3)}{ceiling(label, f)}, MAE {_fmt(f.get('mae'), digits=3)}"
             for label, f in _fidelity_rows(fid)]
    d = fid.get("delay_s") or {}
    if d.get("model") is not None and d.get("sumo") is not None:
        parts.append(f"delay per vehicle: model {d['model']:.1f} s, SUMO {d['sumo']:.1f} s")
    return "fidelity: " + "; ".join(parts) if parts else None


def write_json(path: Path, doc: dict) -> None:
    with atomic_write(path) as fh:
        json.dump(_clean(doc), fh, indent=1)
        fh.write("\n")


def plot_distribution(path: Path, times: np.ndarray, series: Mapping[str, Mapping[str, np.ndarray]],
                      predicted: Mapping[str, np.ndarray] | None = None) -> None:
    """The paper's Fig. 6: vehicles at each activity type and on roads over the day,
    one panel per policy (``series[policy][kind] -> [T]``); the model's prediction for
    ``dedp`` dashed."""
    plt = pyplot()
    n = max(1, len(series))
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False, sharey=True)
    h = times / 3600.0
    for ax, (name, kinds) in zip(axes.flat, series.items()):
        for j, (kind, y) in enumerate(kinds.items()):
            ax.plot(h, y, label=kind, color=f"C{j}")
            if predicted and name == "dedp" and kind in predicted:
                ax.plot(h, predicted[kind], ls="--", color=f"C{j}", alpha=0.7, label=f"{kind} (model)")
        ax.set_title(name)
        ax.set_xlabel("time of day (h)")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    axes[0][0].set_ylabel("vehicles (SUMO)")
    axes[0][0].legend(fontsize=7)
    save_png(fig, path)


def plot_fidelity(path: Path, predicted: np.ndarray, measured: np.ndarray, kinds: Sequence[str], fid: dict) -> None:
    """Predicted against measured counts: the road links in their own panel and scale
    (the headline), all locations by kind beside them."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 4.5))
    kinds = np.asarray(kinds)
    order = sorted(set(kinds))
    panels = ((axes[0], kinds == "link", fid.get("link") or {}, "road links"), (axes[1], np.ones(len(kinds), bool), fid, "all locations"))
    for ax, cols, f, label in panels:
        for j, kind in enumerate(order):
            sel = cols & (kinds == kind)
            if sel.any():
                ax.scatter(predicted[:, sel].ravel(), measured[:, sel].ravel(), s=3, alpha=0.3, color=f"C{j}", label=kind)
        if cols.any():
            hi = float(np.nanmax([np.nanmax(predicted[:, cols]), np.nanmax(measured[:, cols]), 1e-9]))
            ax.plot([0, hi], [0, hi], color="k", lw=0.8)
            ax.legend(fontsize=7)
        r2, top = f.get("r2"), f.get("ceiling_r2")
        allow = f" (SUMO's runs allow {top:.3f})" if top is not None else ""
        ax.set_title(f"{label}: R^2 = {r2:.3f}{allow}, MAE = {f.get('mae', float('nan')):.3f}" if r2 is not None
                     else f"{label}: no R^2", fontsize=9)
        ax.set_xlabel("model prediction (individuals)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("SUMO measured x sample factor")
    save_png(fig, path)


def plot_comparison(path: Path, policies: Mapping[str, dict]) -> None:
    plt = pyplot()
    keys = ["delay_s"] + (["score"] if any(p.get("score") is not None for p in policies.values()) else [])
    fig, axes = plt.subplots(1, len(keys), figsize=(4.5 * len(keys), 3.4), squeeze=False)
    names = list(policies)
    for ax, k in zip(axes[0], keys):
        vals = [policies[n].get(k) for n in names]
        err = []
        for n, v in zip(names, vals):
            lo, hi = policies[n]["interval95"].get(k, [None, None])
            err.append((hi - lo) / 2 if lo is not None and hi is not None else 0.0)
        x = np.arange(len(names))
        ax.bar(x, [v if v is not None else 0.0 for v in vals], yerr=err, capsize=3,
               color=["C3" if n.startswith("dedp") else "C0" for n in names])
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(LABELS.get(k, k))
        ax.grid(alpha=0.3, axis="y")
    save_png(fig, path)


def write_distribution_csv(path: Path, times: np.ndarray, series: Mapping[str, Mapping[str, np.ndarray]]) -> None:
    cols = [(p, k) for p, ks in series.items() for k in ks]
    with atomic_write(path) as fh:
        w = csv.writer(fh)
        w.writerow(["time_s"] + [f"{p}:{k}" for p, k in cols])
        for i, t in enumerate(times):
            w.writerow([f"{t:g}"] + [f"{series[p][k][i]:.4g}" for p, k in cols])

#!/usr/bin/env python3
"""EP and mean field against the exact enumeration oracle on tiny models.

    python tools/ep_accuracy.py --out benchmarks/ep_accuracy.json

Models (``tests/models.py: ACCURACY_MODELS``, 3-4 agents, float64, every location
with its full kernel, an open-loop policy so that the oracle's state is the counts):
four chosen to couple strongly (a bottleneck with spillback, two approaches competing
for a signal's discharge into a short link, a merge into a short link, a facility
whose departures wait for a congested exit) and the test models of
``tests/test_exact_oracle.py``.

Per model one record: ``meanfield_max_abs`` / ``ep_max_abs``, the largest error of an
expected count (any location, any step) against the oracle's
(:func:`dedp_sumo.simulate.exact.exact_chain`), ``meanfield_value_rel`` /
``ep_value_rel``, the relative error of the value, the sweeps EP ran to converge, the
largest error per step (``*_by_step``), and ``variants``: the same errors for EP
with the Doob-transform weights ``b(k - 1) / b(k)``, ``b(y + 1) / b(y)`` in place of
the notes' ``/ Z`` (measured, not shipped).  ``claim`` says whether "EP's largest
error is at most half of mean field's on at least 3 strongly coupled models and never
worse" holds.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import torch  # noqa: E402

from benchinfo import commit, cpu_name  # noqa: E402
from dedp_sumo.inference import ep as ep_mod  # noqa: E402
from dedp_sumo.inference.compiled import compile_model  # noqa: E402
from dedp_sumo.inference.ep import Engine, ep_messages, forward_messages  # noqa: E402
from dedp_sumo.optim.policies import ControlMap  # noqa: E402
from dedp_sumo.simulate.dynamics import OpenLoopTable, as_policy  # noqa: E402
from dedp_sumo.simulate.exact import exact_chain  # noqa: E402
from models import ACCURACY_MODELS  # noqa: E402

F64 = torch.float64


def setup(model):
    cm = compile_model(model, dtype=F64, binomial_facility_states=None)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False)
    cmap = ControlMap(model, cm, ("departures", "routes", "signals"), route_interval_s=1e9, signal_interval_s=1e9,
                      departure_interval_s=5 * model.time.step_s)
    return cm, eng, cmap


def doob_tilts(cm, alphas, betas):
    """The variant's weights: each side's message one count away over its message now."""
    out = []
    for bk, a, be in zip(cm.buckets, alphas, betas):
        w = (be / be.amax(-1, keepdim=True).clamp(min=1e-30)).clamp(min=1e-30)
        k = torch.arange(bk.size, device=a.device)
        up = torch.minimum(k[None, :] + 1, bk.K[:, None]).expand(a.shape[0], bk.size)
        out.append((torch.cat([w[:, :1], w[:, :-1]], -1) / w, w.gather(1, up) / w))
    return out


def errors(tr, ex_mean, ex_value) -> dict:
    by_step = (tr.mean - ex_mean).abs().amax(1)
    return {"max_abs": float(by_step.max()), "value_rel": abs(tr.value - ex_value) / abs(ex_value),
            "by_step": [round(float(x), 6) for x in by_step]}


def evaluate(name: str) -> dict:
    mk, dep, strong = ACCURACY_MODELS[name]
    model = mk()
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, dep)
    ex = exact_chain(cm, eng, pol)
    ex_mean, ex_value = ex.mean.detach(), float(ex.value.detach())
    P = as_policy(pol)
    with torch.no_grad():
        mf = errors(forward_messages(eng, P), ex_mean, ex_value)
        msg = ep_messages(eng, P, info=True)
        ep = errors(forward_messages(eng, P, msg.betas), ex_mean, ex_value)
        real = ep_mod.event_tilts
        try:
            ep_mod.event_tilts = doob_tilts
            dmsg = ep_messages(eng, P, info=True)
            doob = errors(forward_messages(eng, P, dmsg.betas), ex_mean, ex_value)
        finally:
            ep_mod.event_tilts = real
    return {
        "model": name, "strongly_coupled": strong, "agents": int(round(float(cm.x0.sum()))), "locations": cm.M,
        "steps": cm.H, "exact_states": int(ex.states.shape[0]), "dep_prob": dep,
        "meanfield_max_abs": round(mf["max_abs"], 6), "ep_max_abs": round(ep["max_abs"], 6),
        "meanfield_value_rel": float(f"{mf['value_rel']:.4g}"), "ep_value_rel": float(f"{ep['value_rel']:.4g}"),
        "ep_sweeps": msg.sweeps, "ep_converged": msg.converged,
        "meanfield_max_abs_by_step": mf["by_step"], "ep_max_abs_by_step": ep["by_step"],
        "variants": {"doob": {"max_abs": round(doob["max_abs"], 6), "value_rel": float(f"{doob['value_rel']:.4g}"),
                              "sweeps": dmsg.sweeps}},
    }


def claim(records: list[dict]) -> dict:
    strong = [r for r in records if r["strongly_coupled"]]
    halved = [r["model"] for r in strong if r["ep_max_abs"] <= 0.5 * r["meanfield_max_abs"]]
    worse = [r["model"] for r in records if r["ep_max_abs"] > r["meanfield_max_abs"] * (1 + 1e-9) + 1e-12]
    return {"statement": "EP's largest error at most half of mean field's on >= 3 strongly coupled models, never worse",
            "ep_at_most_half": halved, "ep_worse": worse, "reproduced": len(halved) >= 3 and not worse}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "ep_accuracy.json")
    ap.add_argument("--models", default=",".join(ACCURACY_MODELS))
    a = ap.parse_args(argv)
    torch.set_num_threads(1)
    records = []
    for name in a.models.split(","):
        r = evaluate(name)
        records.append(r)
        print(f"{name:18s} mean field {r['meanfield_max_abs']:.4f} ({r['meanfield_value_rel']:.1e})  "
              f"EP {r['ep_max_abs']:.4f} ({r['ep_value_rel']:.1e}, {r['ep_sweeps']} sweeps)  "
              f"Doob {r['variants']['doob']['max_abs']:.4f}", flush=True)
    doc = {"figure": "ep_accuracy",
           "machine": {"platform": platform.platform(), "cpu": cpu_name(), "cpu_count": os.cpu_count(),
                       "python": platform.python_version(), "torch": torch.__version__, "threads": 1},
           "commit": commit(), "records": records, "claim": claim(records)}
    a.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = a.out.with_suffix(".tmp")
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    tmp.replace(a.out)
    print(json.dumps(doc["claim"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

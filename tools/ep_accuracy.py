#!/usr/bin/env python3
"""EP and mean field against the exact enumeration oracle on tiny models.

    python tools/ep_accuracy.py --out benchmarks/ep_accuracy.json

Models (``tests/models.py: ACCURACY_MODELS``, 3-4 agents, float64, every location
with its full kernel, an open-loop policy so that the oracle's state is the counts):
four chosen to couple strongly (a bottleneck with spillback, two approaches competing
for a signal's discharge into a short link, a merge into a short link, a facility
whose departures wait for a congested exit) and the test models of
``tests/test_exact_oracle.py``.

Per model one record: ``meanfield_max_abs`` / ``ep_max_abs``, the largest error of a
posterior mean ``E_q[x_m]`` (any location, any step), where the method's posterior is
``alpha_t^m * beta_t^m`` normalised per location and the exact one is
``q_t(x) ~ alpha_t(x) V_t(x)`` with the backward messages' rescaled reward
(:func:`dedp_sumo.simulate.exact.exact_posterior`); ``meanfield_value_rel`` /
``ep_value_rel``, the relative error of the value (the forward value; ``alpha_0 .
beta_0`` is recorded as ``*_value_ab_rel`` and agrees with it to rounding);
``*_prior_max_abs``, the largest error of the forward (prior) expected counts; the
sweeps EP ran; the largest posterior error per step (``*_by_step``); and ``variants``
(measured, not shipped): ``doob``, EP with the weights ``b(k - 1) / b(k)``,
``b(y + 1) / b(y)``; ``agent``, mean field's forward marginals with per-individual
messages ``beta^m(k) = k u(m) + (N - k) u_rest`` (:func:`agent_messages`).  ``claim``
says whether "EP's largest error is at most half of mean field's on at least 3
strongly coupled models and never worse" holds on the posterior.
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
from dedp_sumo.inference.ep import Engine, backward_messages, ep_messages, forward_messages  # noqa: E402
from dedp_sumo.optim.policies import ControlMap  # noqa: E402
from dedp_sumo.simulate.dynamics import OpenLoopTable, as_policy  # noqa: E402
from dedp_sumo.simulate.exact import exact_chain, exact_posterior  # noqa: E402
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


def posterior_means(cm, alphas, betas) -> torch.Tensor:
    """[M] E_q[x_m] with q^m(k) proportional to alpha^m(k) beta^m(k) (flat order)."""
    out = []
    for b, a, be in zip(cm.buckets, alphas, betas):
        w = a * be
        w = w / w.sum(-1, keepdim=True).clamp(min=1e-300)
        out.append((w * torch.arange(b.size, dtype=a.dtype, device=a.device)).sum(-1))
    return torch.cat(out)


def agent_messages(cm, tr):
    """The ``agent`` variant's messages: each individual's value-to-go u_t(m) of the
    rescaled reward on the per-capita chain of the trajectory's flows, and
    ``beta_t^m(k) = k u_t(m) + (N - k) u_rest``, u_rest the mean u of the individuals
    elsewhere.  Exact for independent individuals, where the paper's constant
    "others' share" misses that an individual here is one fewer elsewhere."""
    rew = cm.reward.to(F64)
    lo, hi = float(rew.min()), float(rew.max())
    rt = (rew - lo) / (hi - lo if hi > lo else 1.0) / (cm.H + 1)
    N = float(cm.x0.sum())
    src, dst = cm.src.long(), cm.dst.long()
    u = [None] * (cm.H + 1)
    u[cm.H] = rt[:, cm.H]
    for t in range(cm.H - 1, -1, -1):
        pc = tr.flows[t] / tr.mean[t][src].clamp(min=1e-12)
        u[t] = rt[:, t] + u[t + 1] + torch.zeros(cm.M, dtype=F64).index_add(0, src, pc * (u[t + 1][dst] - u[t + 1][src]))
    out = []
    for t in range(cm.H + 1):
        tot = float((tr.mean[t] * u[t]).sum())
        row = []
        for b in cm.buckets:
            k = torch.arange(b.size, dtype=F64)[None, :]
            um, em = u[t][b.start:b.stop, None], tr.mean[t][b.start:b.stop, None]
            row.append(k * um + (N - k).clamp(min=0) * (tot - em * um) / (N - em).clamp(min=1e-12))
        out.append(row)
    return out


def errors(cm, tr, betas, ex_mean, ex_value, post, scale) -> dict:
    """Posterior, prior and value errors of a trajectory and its backward messages."""
    pm = torch.stack([posterior_means(cm, tr.alphas[t], betas[t]) for t in range(cm.H + 1)])
    by_step = (pm - post.mean).abs().amax(1)
    ab = float((tr.alphas[0][0][0] * betas[0][0][0]).sum()) * scale[0] + scale[1]
    return {"max_abs": float(by_step.max()), "value_rel": abs(tr.value - ex_value) / abs(ex_value),
            "value_ab_rel": abs(ab - ex_value) / abs(ex_value),
            "prior_max_abs": float((tr.mean - ex_mean).abs().max()),
            "by_step": [round(float(x), 6) for x in by_step]}


def evaluate(name: str) -> dict:
    mk, dep, strong = ACCURACY_MODELS[name]
    model = mk()
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, dep)
    ex = exact_chain(cm, eng, pol)
    post = exact_posterior(cm, ex)
    ex_mean, ex_value = ex.mean.detach(), float(ex.value.detach())
    # alpha_0 . beta_0 (rescaled, weights 1 / (H + 1)) back in the value's units
    W, N = cm.H + 1, float(cm.x0.sum())
    scale = (post.span * W, post.lo * N * W)
    P = as_policy(pol)

    def run(betas=None):
        tr = forward_messages(eng, P, betas)
        return tr, backward_messages(eng, P, tr)

    with torch.no_grad():
        tr_mf, b_mf = run()
        mf = errors(cm, tr_mf, b_mf, ex_mean, ex_value, post, scale)
        msg = ep_messages(eng, P, info=True)
        ep = errors(cm, *run(msg.betas), ex_mean, ex_value, post, scale)
        agent = errors(cm, tr_mf, agent_messages(cm, tr_mf), ex_mean, ex_value, post, scale)
        real = ep_mod.event_tilts
        try:
            ep_mod.event_tilts = doob_tilts
            dmsg = ep_messages(eng, P, info=True)
            doob = errors(cm, *run(dmsg.betas), ex_mean, ex_value, post, scale)
        finally:
            ep_mod.event_tilts = real
    return {
        "model": name, "strongly_coupled": strong, "agents": int(round(float(cm.x0.sum()))), "locations": cm.M,
        "steps": cm.H, "exact_states": int(ex.states.shape[0]), "dep_prob": dep,
        "meanfield_max_abs": round(mf["max_abs"], 6), "ep_max_abs": round(ep["max_abs"], 6),
        "meanfield_value_rel": float(f"{mf['value_rel']:.4g}"), "ep_value_rel": float(f"{ep['value_rel']:.4g}"),
        "meanfield_prior_max_abs": round(mf["prior_max_abs"], 6), "ep_prior_max_abs": round(ep["prior_max_abs"], 6),
        "meanfield_value_ab_rel": float(f"{mf['value_ab_rel']:.4g}"), "ep_value_ab_rel": float(f"{ep['value_ab_rel']:.4g}"),
        "ep_sweeps": msg.sweeps, "ep_converged": msg.converged,
        "meanfield_max_abs_by_step": mf["by_step"], "ep_max_abs_by_step": ep["by_step"],
        "variants": {"doob": {"max_abs": round(doob["max_abs"], 6), "prior_max_abs": round(doob["prior_max_abs"], 6),
                              "value_rel": float(f"{doob['value_rel']:.4g}"), "sweeps": dmsg.sweeps},
                     "agent": {"max_abs": round(agent["max_abs"], 6)}},
    }


def claim(records: list[dict]) -> dict:
    strong = [r for r in records if r["strongly_coupled"]]
    halved = [r["model"] for r in strong if r["ep_max_abs"] <= 0.5 * r["meanfield_max_abs"]]
    worse = [r["model"] for r in records if r["ep_max_abs"] > r["meanfield_max_abs"] * (1 + 1e-9) + 1e-12]
    return {"statement": "EP's largest error of a posterior mean E_q[x_m] at most half of mean field's on >= 3 strongly "
                         "coupled models, never worse",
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
        print(f"{name:18s} posterior: mean field {r['meanfield_max_abs']:.4f} ({r['meanfield_value_rel']:.1e})  "
              f"EP {r['ep_max_abs']:.4f} ({r['ep_value_rel']:.1e}, {r['ep_sweeps']} sweeps)  "
              f"Doob {r['variants']['doob']['max_abs']:.4f}  agent {r['variants']['agent']['max_abs']:.4f}  "
              f"prior: mean field {r['meanfield_prior_max_abs']:.4f} EP {r['ep_prior_max_abs']:.4f}", flush=True)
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

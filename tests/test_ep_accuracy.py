"""EP against mean field and the exact oracle (tools/ep_accuracy.py, benchmarks/ep_accuracy.json).

The issue's target, "EP's largest error at most half of mean field's on 3 strongly
coupled models and never worse", measured on the reward-weighted posterior means
E_q[x_m] (and on the prior means), is not reproduced (docs/ep.md).  These tests keep
the committed figures honest, the exact posterior right and the EP semantics in place."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
import torch

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tools"))

import ep_accuracy  # noqa: E402
from dedp_sumo.inference.ep import ep_messages, forward_messages  # noqa: E402
from dedp_sumo.simulate.dynamics import OpenLoopTable, as_policy  # noqa: E402
from dedp_sumo.simulate.exact import exact_chain, exact_posterior  # noqa: E402

BENCH = json.loads((REPO / "benchmarks" / "ep_accuracy.json").read_text())


@pytest.mark.parametrize("name", ["bottleneck", "chain_linear"])
def test_benchmark_figures_are_what_the_code_computes(name):
    rec = next(r for r in BENCH["records"] if r["model"] == name)
    now = ep_accuracy.evaluate(name)
    for k in ("meanfield_max_abs", "ep_max_abs", "ep_sweeps", "meanfield_prior_max_abs", "ep_prior_max_abs"):
        assert now[k] == pytest.approx(rec[k], rel=1e-4, abs=1e-6), k
    assert now["meanfield_value_rel"] == pytest.approx(rec["meanfield_value_rel"], rel=1e-3, abs=1e-12)
    assert now["ep_value_rel"] == pytest.approx(rec["ep_value_rel"], rel=1e-3)


def test_the_claim_as_recorded():
    claim = ep_accuracy.claim(BENCH["records"])
    assert claim == BENCH["claim"]
    assert len(BENCH["records"]) == len(ep_accuracy.ACCURACY_MODELS)
    assert sum(r["strongly_coupled"] for r in BENCH["records"]) == 4
    assert not claim["reproduced"]
    # mean field's prior means are exact where no min() binds, its posterior is not (the
    # constant "others' share" of the messages); per-individual messages are
    lin = next(r for r in BENCH["records"] if r["model"] == "chain_linear")
    assert lin["meanfield_prior_max_abs"] < 1e-9 < lin["ep_prior_max_abs"]
    assert lin["variants"]["agent"]["max_abs"] < 1e-9 < lin["meanfield_max_abs"]
    # the backward pass's value alpha_0 . beta_0 is the forward value (same kernels)
    for r in BENCH["records"]:
        assert r["ep_value_ab_rel"] == pytest.approx(r["ep_value_rel"], rel=1e-3, abs=1e-9)


def test_exact_posterior_is_the_reward_weighted_one():
    """alpha_0 . V_0 in the value's units is the exact value; P(x_m = k) E[V_t | x_m = k]
    normalised is the posterior marginal (the quantity alpha^m beta^m approximates)."""
    cm, eng, cmap = ep_accuracy.setup(ep_accuracy.ACCURACY_MODELS["congested_exit"][0]())
    ex = exact_chain(cm, eng, OpenLoopTable(cmap, 0.6))
    post = exact_posterior(cm, ex)
    W, N = cm.H + 1, float(cm.x0.sum())
    assert float(post.value) * post.span * W + post.lo * N * W == pytest.approx(float(ex.value.detach()), rel=1e-12)
    for t in (1, cm.H // 2, cm.H):
        for m in range(cm.M):
            p, v = ex.marginals(t, m).detach(), post.marginal_value[t][m]
            k = torch.arange(len(p), dtype=p.dtype)
            assert float((k * p * v).sum() / (p * v).sum()) == pytest.approx(float(post.mean[t, m]), abs=1e-12)
    # the last step's posterior is the prior tilted by the reward alone
    q = ex.probs[cm.H].detach() * post.V[cm.H]
    assert torch.allclose(post.mean[cm.H], (q / q.sum()) @ ex.states, atol=1e-12)


def test_ep_conserves_population_and_converges():
    """The sender loses what its receivers gain: the expected counts sum to N at every
    step although the views move (EP's counts differ from mean field's by 0.1 or more)."""
    cm, eng, cmap = ep_accuracy.setup(ep_accuracy.ACCURACY_MODELS["merge"][0]())
    P = as_policy(OpenLoopTable(cmap, 0.5))
    msg = ep_messages(eng, P, info=True)
    assert msg.converged and 2 < msg.sweeps < 20
    ep, mf = forward_messages(eng, P, msg.betas), forward_messages(eng, P)
    assert float((ep.mean - mf.mean).abs().max()) > 0.1
    N = float(cm.x0.sum())
    assert torch.allclose(ep.mean.sum(1), torch.full((cm.H + 1,), N, dtype=ep.mean.dtype), atol=1e-9)
    assert ep_messages(eng, P, sweeps=1) is not None  # a fixed number of sweeps still runs

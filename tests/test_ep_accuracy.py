"""EP against mean field and the exact oracle (tools/ep_accuracy.py, benchmarks/ep_accuracy.json).

The issue's target, "EP's largest error at most half of mean field's on 3 strongly
coupled models and never worse", is not reproduced: with the event-shifted views of
ep-notes section 2 EP is worse than mean field on every model (docs/ep.md says why).
These tests keep the committed figures honest and the EP semantics in place."""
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

BENCH = json.loads((REPO / "benchmarks" / "ep_accuracy.json").read_text())


@pytest.mark.parametrize("name", ["bottleneck", "chain_linear"])
def test_benchmark_figures_are_what_the_code_computes(name):
    rec = next(r for r in BENCH["records"] if r["model"] == name)
    now = ep_accuracy.evaluate(name)
    for k in ("meanfield_max_abs", "ep_max_abs", "ep_sweeps"):
        assert now[k] == pytest.approx(rec[k], rel=1e-4, abs=1e-6), k
    assert now["meanfield_value_rel"] == pytest.approx(rec["meanfield_value_rel"], rel=1e-3, abs=1e-12)
    assert now["ep_value_rel"] == pytest.approx(rec["ep_value_rel"], rel=1e-3)


def test_the_claim_as_recorded():
    claim = ep_accuracy.claim(BENCH["records"])
    assert claim == BENCH["claim"]
    assert len(BENCH["records"]) == len(ep_accuracy.ACCURACY_MODELS)
    assert sum(r["strongly_coupled"] for r in BENCH["records"]) == 4
    # mean field is exact where no min() binds; EP's reward-tilted views are not
    lin = next(r for r in BENCH["records"] if r["model"] == "chain_linear")
    assert lin["meanfield_max_abs"] < 1e-9 < lin["ep_max_abs"]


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

"""The fused (numba) sampler and log-likelihood (:mod:`dedp_sumo.simulate.fast_kernels`)
against the torch reference and the exact oracle.

* rates: the same ``event_rates`` to 1e-12 (float64) for random states and controls;
* log-likelihood: the same values (1e-10) and gradients in the controls (1e-9) as
  autograd through the torch expression, on the sampler's own proposals;
* law: the joint state after a few steps, over 20,000 fused runs, against the exact
  oracle's distribution by a chi-square goodness-of-fit test (pooled cells of at
  least 5 expected runs; the seeds are fixed, so the p-value bound 1e-4 is a
  deterministic check that fails for a wrong law, e.g. arrivals sent back
  non-uniformly);
* the bound K holds, populations are conserved, only arrivals are sent back;
* a seed reproduces the draws, another seed changes them.
"""
from __future__ import annotations

import logging

import numpy as np
import pytest
import torch

from dedp_sumo.inference.kernel import StepControls
from dedp_sumo.optim.policies import TablePolicy
from dedp_sumo.simulate import fast_model
from dedp_sumo.simulate.dynamics import OpenLoopTable, event_rates, transition_log_prob
from dedp_sumo.simulate.exact import exact_chain
from dedp_sumo.simulate.fast_kernels import rates_row, rates_workspace
from dedp_sumo.simulate.fast_model import flat_model
from dedp_sumo.simulate.sampler import BatchedTablePolicy, Sampler, sample_trajectories

from models import chain_model, parallel_routes_model, shared_lane_model, signal_model
from test_exact_oracle import congested_model, diverge_model, setup

pytestmark = pytest.mark.skipif(not fast_model.AVAILABLE, reason="numba is not installed")

MODELS = {
    "overflow": lambda: chain_model(n_agents=3, steps=30, speed=5.0, cap=1.0, storage=1.5),
    "congested": congested_model,
    "signal": lambda: signal_model(n_a=30, n_b=15, steps=40),
    "parallel": lambda: parallel_routes_model(n_agents=40, steps=40),
    "diverge": lambda: diverge_model(cap=(1000.0, 0.2, 0.4, 1000.0)),
}


def _perturbed_controls(cm, cmap, B: int, gen: torch.Generator) -> StepControls:
    """Per-row controls around the scenario's own: departures in [0, 1] (0 and 1
    included), splits and greens scaled (a green sum may pass 1, a kink)."""
    with torch.no_grad():
        c = OpenLoopTable(cmap, 0.3)(0)
    u = lambda *shape: torch.rand(*shape, generator=gen, dtype=cm.dtype)
    dep = (c.dep_prob[None, :] + 1.2 * u(B, c.dep_prob.shape[0]) - 0.4).clamp(0.0, 1.0)
    split = c.split[None, :] * (0.7 + 0.6 * u(B, cm.E))
    green = c.green[None, :] * (0.5 + u(B, c.green.shape[0]))
    return StepControls(dep, split, green)


def _sampled_rows(cm, eng, cmap, runs=16, steps=25, seed=0):
    """States, per-row controls and the torch sampler's proposals along its runs."""
    s = Sampler(cm, eng, torch.Generator().manual_seed(seed), impl="torch")
    gen = torch.Generator().manual_seed(seed + 1)
    x, d = s.initial(runs)
    X, P, C = [], [], []
    for t in range(steps):
        c = _perturbed_controls(cm, cmap, runs, gen)
        o = s.step(x, d, t, c)
        X.append(x)
        P.append(o.proposed)
        C.append(c)
        x, d = o.x, o.departed
    cat = lambda k: torch.cat([getattr(c, k) for c in C])
    return torch.cat(X), torch.cat(P), StepControls(cat("dep_prob"), cat("split"), cat("green"))


@pytest.mark.parametrize("name", sorted(MODELS))
def test_event_rates_equal_torch(name):
    cm, eng, cmap = setup(MODELS[name]())
    gen = torch.Generator().manual_seed(3)
    B = 64
    K = cm.K.to(cm.dtype)
    x = (torch.rand(B, cm.M, generator=gen, dtype=cm.dtype) * (K + 1)).floor().clamp(max=K)
    x[:8] = 0  # empty locations: the where branches
    c = _perturbed_controls(cm, cmap, B, gen)
    ref = event_rates(cm, eng.dep_of_loc, x, c)
    A, W = flat_model(cm, eng.dep_of_loc), rates_workspace(cm.M, cm.E)
    for b in range(B):
        rates_row(A, x[b].numpy(), c.dep_prob[b].numpy(), c.split[b].numpy(), c.green[b].numpy(), W)
        for got, want in ((W[8], ref.F[b]), (W[10], ref.q[b]), (W[11], ref.pi[b]), (W[9], ref.out[b])):
            np.testing.assert_allclose(got, want.numpy(), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_log_prob_and_gradient_equal_torch(name):
    cm, eng, cmap = setup(MODELS[name]())
    X, P, c = _sampled_rows(cm, eng, cmap)
    w = torch.randn(X.shape[0], generator=torch.Generator().manual_seed(7), dtype=cm.dtype)
    out = {}
    for impl in ("torch", "fused"):
        leaves = [c.dep_prob.clone().requires_grad_(), c.split.clone().requires_grad_(), c.green.clone().requires_grad_()]
        lp = transition_log_prob(cm, eng.dep_of_loc, X, StepControls(*leaves), P, impl=impl)
        grads = torch.autograd.grad((lp * w).sum(), leaves, allow_unused=True)
        out[impl] = (lp.detach(), [torch.zeros_like(v) if g is None else g for g, v in zip(grads, leaves)])
    (lp_t, g_t), (lp_f, g_f) = out["torch"], out["fused"]
    assert torch.isfinite(lp_t).all() and (lp_t < 0).any()
    torch.testing.assert_close(lp_f, lp_t, rtol=1e-10, atol=1e-10)
    for a, b in zip(g_f, g_t):
        scale = float(b.abs().max()) if b.numel() else 1.0
        torch.testing.assert_close(a, b, rtol=1e-9, atol=1e-9 * max(scale, 1.0))
    assert float(g_t[1].abs().max()) > 0  # the splits do move the likelihood


def test_log_prob_float32_close_to_float64():
    cm, eng, cmap = setup(MODELS["signal"](), dtype=torch.float32)
    X, P, c = _sampled_rows(cm, eng, cmap)
    lp32 = transition_log_prob(cm, eng.dep_of_loc, X, c, P, impl="fused")
    lpt = transition_log_prob(cm, eng.dep_of_loc, X, c, P, impl="torch")
    assert lp32.dtype == torch.float32
    torch.testing.assert_close(lp32, lpt, rtol=1e-5, atol=1e-4)


def _chi_square_p(counts: np.ndarray, probs: np.ndarray, runs: int) -> tuple[float, int]:
    """Goodness of fit of observed state counts to the exact probabilities; cells with
    fewer than 5 expected runs are pooled into one."""
    exp = probs * runs
    big = exp >= 5
    obs_c = np.append(counts[big], counts[~big].sum())
    exp_c = np.append(exp[big], exp[~big].sum())
    keep = exp_c > 0
    obs_c, exp_c = obs_c[keep], exp_c[keep]
    chi2 = float(((obs_c - exp_c) ** 2 / exp_c).sum())
    df = len(obs_c) - 1
    p = float(torch.special.gammaincc(torch.tensor(df / 2.0, dtype=torch.float64), torch.tensor(chi2 / 2.0, dtype=torch.float64)))
    return p, df


def _law_check(cm, eng, policy, ex, runs, seed, times, step_path=False):
    pol = policy
    if step_path:  # a closed-loop wrapper: the per-step kernel instead of the whole pass
        class Wrapped:
            batched = True

            def begin_pass(self):
                policy.begin_pass()

            def __call__(self, t, x, d):
                return policy(t, x, d)

        pol = Wrapped()
    mc = sample_trajectories(cm, eng, pol, runs=runs, seed=seed, keep=True, impl="fused")
    states = ex.states.to(torch.float64).numpy()
    keys = {}
    for i, row in enumerate(states):  # closed loop: several (x, departed) states share x
        keys.setdefault(tuple(row.tolist()), []).append(i)
    uniq = list(keys)
    index = {k: j for j, k in enumerate(uniq)}
    ps = []
    for t in times:
        p_ex = np.array([float(ex.probs[t, keys[k]].detach().sum()) for k in uniq])
        counts = np.zeros(len(uniq))
        for row in mc.counts[:, t].to(torch.float64).numpy():
            counts[index[tuple(row.tolist())]] += 1  # a KeyError: a state the oracle cannot reach
        p, df = _chi_square_p(counts, p_ex, runs)
        assert df >= 1
        ps.append(p)
    return mc, ps


@pytest.mark.parametrize("case", ["overflow-open", "overflow-table", "overflow-table-step", "diverge-open"])
def test_law_matches_exact_oracle(case):
    model = MODELS["overflow" if case.startswith("overflow") else "diverge"]()
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, 0.5) if "open" in case else BatchedTablePolicy(TablePolicy(cmap))
    ex = exact_chain(cm, eng, pol.policy if isinstance(pol, BatchedTablePolicy) else pol)
    mc, ps = _law_check(cm, eng, pol, ex, runs=20000, seed=4, times=(1, 2, 3, 5, 8, 12), step_path=case.endswith("step"))
    print(f"\n{case}: chi-square p-values {[f'{p:.3g}' for p in ps]}, resolved {mc.resolved}")
    assert min(ps) > 1e-4
    if case.startswith("overflow"):
        assert mc.resolved > 100


def test_chi_square_check_can_fail():
    """The law test rejects a wrong law: the oracle of another departure probability."""
    cm, eng, cmap = setup(MODELS["overflow"]())
    ex_wrong = exact_chain(cm, eng, OpenLoopTable(cmap, 0.4))
    _, ps = _law_check(cm, eng, OpenLoopTable(cmap, 0.5), ex_wrong, runs=20000, seed=4, times=(1, 2, 3))
    assert min(ps) < 1e-6


def test_bound_k_conservation_and_proposals():
    cm, eng, cmap = setup(congested_model(), dtype=torch.float32)
    K = cm.K.to(cm.dtype)
    N = float(cm.x0.sum())
    res = sample_trajectories(cm, eng, BatchedTablePolicy(TablePolicy(cmap)), runs=200, seed=1, keep=True)
    x = res.counts
    assert torch.all(x.sum(-1) == N) and torch.all(x >= 0) and torch.all(x <= K) and torch.all(x == x.round())
    assert res.resolved > 0
    # per step, with per-run controls: the resolution only turns proposed moves into stays
    s = Sampler(cm, eng, torch.Generator().manual_seed(2), impl="fused")
    gen = torch.Generator().manual_seed(3)
    x, d = s.initial(64)
    for t in range(cm.H):
        o = s.step(x, d, t, _perturbed_controls(cm, cmap, 64, gen))
        assert torch.all(o.events <= o.proposed) and torch.all(o.events >= 0)
        assert torch.all(o.x <= K) and torch.all(o.x >= 0) and torch.all(o.x.sum(1) == N)
        leave = torch.zeros_like(x).index_add(1, cm.src, o.events)
        assert torch.all(leave <= x)
        x, d = o.x, o.departed
    assert s.resolved > 0


def test_seeds_reproduce_and_differ():
    cm, eng, cmap = setup(MODELS["signal"]())
    ctrl = OpenLoopTable(cmap, 0.4)(0)

    def steps(seed):
        s = Sampler(cm, eng, torch.Generator().manual_seed(seed), impl="fused")
        x, d = s.initial(50)
        for t in range(8):
            o = s.step(x, d, t, ctrl)
            x, d = o.x, o.departed
        return x

    assert torch.equal(steps(5), steps(5))
    assert not torch.equal(steps(5), steps(6))
    pol = BatchedTablePolicy(TablePolicy(cmap))
    a, b, c = (sample_trajectories(cm, eng, pol, runs=50, seed=s, keep=True, impl="fused") for s in (1, 1, 2))
    assert torch.equal(a.counts, b.counts) and not torch.equal(a.counts, c.counts)


def test_impl_choice_and_fallback(monkeypatch, caplog):
    cm, eng, cmap = setup(MODELS["signal"]())
    monkeypatch.delenv(fast_model.IMPL_ENV, raising=False)
    assert Sampler(cm, eng).impl == "fused"  # the default on the CPU (see fast_model.resolve_impl)
    monkeypatch.setenv(fast_model.IMPL_ENV, "torch")
    assert Sampler(cm, eng).impl == "torch"
    monkeypatch.setenv(fast_model.IMPL_ENV, "fused")
    assert Sampler(cm, eng).impl == "fused"
    assert Sampler(cm, eng, impl="torch").impl == "torch"
    with pytest.raises(ValueError):
        Sampler(cm, eng, impl="numba")
    monkeypatch.setattr(fast_model, "AVAILABLE", False)
    monkeypatch.setattr(fast_model, "_warned", set())
    with caplog.at_level(logging.WARNING):
        assert Sampler(cm, eng).impl == "torch"
    assert "numba is not installed" in caplog.text


def test_fused_paths_leave_numba_threading_layer_unstarted():
    """Sampling and the log-likelihood with its gradient do not start numba's threading
    layer: its OpenMP start-up slowed every later small torch op of the process (a PG
    epoch went 11 s -> 57-61 s CPU after the first; benchmarks/README.md).  A fresh
    interpreter, since another test in this process may have started it."""
    import subprocess
    import sys
    import textwrap
    from pathlib import Path

    code = textwrap.dedent("""
        import sys, torch
        sys.path.insert(0, sys.argv[1])
        from numba.np.ufunc import parallel
        from dedp_sumo.inference.kernel import StepControls
        from dedp_sumo.optim.policies import TablePolicy
        from dedp_sumo.simulate.dynamics import OpenLoopTable, transition_log_prob
        from dedp_sumo.simulate.sampler import BatchedTablePolicy, Sampler, sample_trajectories
        from models import signal_model
        from test_exact_oracle import setup
        cm, eng, cmap = setup(signal_model(n_a=30, n_b=15, steps=40))
        sample_trajectories(cm, eng, BatchedTablePolicy(TablePolicy(cmap)), runs=4, seed=0, impl="fused")
        s = Sampler(cm, eng, torch.Generator().manual_seed(0), impl="fused")
        x, d = s.initial(4)
        c = OpenLoopTable(cmap, 0.4)(0)
        o = s.step(x, d, 0, c)
        leaves = [v.clone()[None, :].expand(4, -1).clone().requires_grad_() for v in (c.dep_prob, c.split, c.green)]
        transition_log_prob(cm, eng.dep_of_loc, x, StepControls(*leaves), o.proposed, impl="fused").sum().backward()
        print("started" if parallel._is_initialized else "not started")
    """)
    here = Path(__file__).resolve().parent
    res = subprocess.run([sys.executable, "-c", code, str(here)], capture_output=True, text=True, timeout=600,
                         cwd=str(here.parent))
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip().splitlines()[-1] == "not started"


def _task_rows(task, runs=8, steps=20, seed=0, spread=1.0):
    """States, times, actions and the torch sampler's proposals along runs under
    random residual actions (``spread`` > 1 drives departures past their clamps)."""
    s = Sampler(task.cm, task.engine, torch.Generator().manual_seed(seed), impl="torch")
    gen = torch.Generator().manual_seed(seed + 1)
    x, d = task.initial(runs)
    X, D, A, P, T = [], [], [], [], []
    for t in range(min(steps, task.H)):
        a = (spread * (2 * torch.rand(runs, task.act_dim, generator=gen, dtype=task.cm.dtype) - 1)).clamp(-1.0, 1.0)
        o = s.step(x, d, t, task.controls(t, x, d, a))
        X.append(x), D.append(d), A.append(a), P.append(o.proposed), T.append(torch.full((runs,), t))
        x, d = o.x, o.departed
    return torch.cat(T), torch.cat(X), torch.cat(D), torch.cat(A), torch.cat(P)


TASKS = {
    "signal": lambda: signal_model(n_a=30, n_b=15, steps=40),
    "shared_lane": lambda: shared_lane_model(),
    "parallel": lambda: parallel_routes_model(n_agents=40, steps=40),
    "congested": congested_model,
}


@pytest.mark.parametrize("name", sorted(TASKS))
def test_action_log_prob_and_gradient_equal_torch(name):
    """DedpTask.log_prob on the fused path (controls, likelihood and the gradient in
    the actions in one call) against autograd through task.controls and the torch
    likelihood, float64."""
    from dedp_sumo.learners.task import DedpTask

    task = DedpTask(TASKS[name](), action_mode="residual", dtype=torch.float64)
    T, X, D, A, P = _task_rows(task, spread=1.5)
    w = torch.randn(X.shape[0], generator=torch.Generator().manual_seed(7), dtype=torch.float64)
    out = {}
    for impl in ("torch", "fused"):
        a = A.clone().requires_grad_()
        lp = task.log_prob(T, X, D, a, P, impl=impl)
        (g,) = torch.autograd.grad((lp * w).sum(), [a])
        out[impl] = (lp.detach(), g)
    (lp_t, g_t), (lp_f, g_f) = out["torch"], out["fused"]
    assert torch.isfinite(lp_t).all() and (lp_t < 0).any()
    torch.testing.assert_close(lp_f, lp_t, rtol=1e-10, atol=1e-10)
    scale = float(g_t.abs().max())
    assert scale > 0
    torch.testing.assert_close(g_f, g_t, rtol=1e-9, atol=1e-9 * max(scale, 1.0))
    for kind, sl in task.segments.items():  # every controlled kind moves the likelihood
        assert float(g_t[:, sl].abs().max()) > 0, kind


@pytest.mark.parametrize("name", sorted(TASKS))
def test_step_actions_equal_step_under_task_controls(name):
    """The fused step that maps actions itself draws what the fused step draws under
    task.controls of the same actions (same seeds), and takes the torch path on it."""
    from dedp_sumo.learners.task import DedpTask

    task = DedpTask(TASKS[name](), action_mode="residual", dtype=torch.float64)
    gen = torch.Generator().manual_seed(5)
    sa, sc = (Sampler(task.cm, task.engine, torch.Generator().manual_seed(9), impl="fused") for _ in range(2))
    st = Sampler(task.cm, task.engine, torch.Generator().manual_seed(9), impl="torch")
    x, d = task.initial(16)
    moved = 0
    for t in range(task.H):
        a = 2 * torch.rand(16, task.act_dim, generator=gen, dtype=torch.float64) - 1
        oa, oc = sa.step_actions(task, x, d, t, a), sc.step(x, d, t, task.controls(t, x, d, a))
        for f in ("x", "departed", "events", "proposed"):
            assert torch.equal(getattr(oa, f), getattr(oc, f)), (t, f)
        ot = st.step_actions(task, x, d, t, a)  # the reference path: a draw of the same law
        assert torch.equal(ot.x.sum(1), oa.x.sum(1))
        moved += int(oa.events.sum())
        x, d = oa.x, oa.departed
    assert moved > 0 and sa.resolved == sc.resolved


def test_action_log_prob_float32_close_to_torch():
    from dedp_sumo.learners.task import DedpTask

    task = DedpTask(TASKS["parallel"](), action_mode="residual", dtype=torch.float32)
    T, X, D, A, P = _task_rows(task)
    a = A.clone().requires_grad_()
    lp = task.log_prob(T, X, D, a, P, impl="fused")
    (g,) = torch.autograd.grad(lp.sum(), [a])
    a_t = A.clone().requires_grad_()
    lp_t = task.log_prob(T, X, D, a_t, P, impl="torch")
    (g_t,) = torch.autograd.grad(lp_t.sum(), [a_t])
    assert lp.dtype == g.dtype == torch.float32
    torch.testing.assert_close(lp, lp_t, rtol=1e-5, atol=1e-4)
    torch.testing.assert_close(g, g_t, rtol=1e-4, atol=1e-4 * float(g_t.abs().max()))

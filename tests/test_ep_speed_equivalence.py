"""The fast paths of the EP step against the reference computations they replace.

* Acceptance (spillback): ``E_q[min(1, R_j(Y) / x)]`` is looked up in per-link
  prefix/suffix sums (:func:`dedp_sumo.inference.kernel.acceptance`) instead of
  summing the ratio over every receiver count.  It is an identity, not an
  approximation, so in float64 the EP value and gradient must equal the dense sum's
  to rounding (1e-10 relative; measured ~1e-15), on models where the receiving
  limit binds (storage of 2-3 vehicles, so the link really fills).
"""
from __future__ import annotations

from dataclasses import replace

import pytest
import torch

from dedp_sumo.inference.compiled import compile_model
from dedp_sumo.inference.ep import Engine, ep_value, forward_messages, backward_messages
from dedp_sumo.inference.kernel import acceptance, acceptance_tables
from dedp_sumo.inference.options import EngineOptions
from dedp_sumo.optim.policies import ControlMap, TablePolicy

from dedp_sumo.model.build import RawMovement, build_model
from dedp_sumo.model.core import Scoring, TimeGrid

from models import chain_model, link, parallel_routes_model, trips

F64 = torch.float64


def _setup(model, dtype=F64):
    cm = compile_model(model, dtype=dtype)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
    # the torch path: these tests compare its own implementations (the fused engine has tests/test_fused_engine.py)
    eng = Engine(cm, pos, options=replace(EngineOptions.from_env(), compile=False, engine="torch"))
    cmap = ControlMap(model, cm, ("departures", "routes"), route_interval_s=100.0, departure_interval_s=5 * model.time.step_s)
    return cm, eng, TablePolicy(cmap)


def spaced_chain(n_agents=8, steps=40, storage=2.5):
    """o -> a -> b -> d with departures planned one per second, b slower than a."""
    links = [link("a", 10.0, 4.0, 1.0, storage=storage), link("b", 10.0, 1.0, 0.4, storage=storage)]
    return build_model(name="chain", source_format="test", source_files=["chain"], links=links,
                       movements=[RawMovement("a", "b")], plans=trips(n_agents, ["a", "b"], spacing=1.0), signals=[],
                       time=TimeGrid(0.0, 1.0, steps), scoring=Scoring())


SPILLBACK = {
    # 8 agents into a chain whose links hold 2.5 vehicles and b drains slower than a fills
    "chain": spaced_chain,
    # both routes short of storage: the diverge's acceptance binds per branch
    "routes": lambda: parallel_routes_model(n_agents=12, cap_fast=0.3, cap_slow=0.15, steps=40, step_s=5.0),
}


def _value_and_grad(model_fn, impl, betas_ep):
    cm, eng, pol = _setup(model_fn())
    eng.index.accept_impl = impl
    betas = None
    if betas_ep:
        tr = forward_messages(eng, pol)
        betas = backward_messages(eng, pol, tr)
    v = ep_value(eng, pol, betas)
    v.backward()
    g = torch.cat([p.grad.flatten() for p in pol.parameters() if p.grad is not None])
    return float(v.detach()), g


@pytest.mark.parametrize("name", sorted(SPILLBACK))
@pytest.mark.parametrize("betas_ep", [False, True])
def test_prefix_acceptance_equals_dense_sum(name, betas_ep, monkeypatch):
    import dedp_sumo.inference.kernel as K

    lowest = []
    real = K.acceptance
    monkeypatch.setattr(K, "acceptance", lambda *a: lowest.append(float((r := real(*a)).min())) or r)
    v_d, g_d = _value_and_grad(SPILLBACK[name], "dense", betas_ep)
    v_p, g_p = _value_and_grad(SPILLBACK[name], "prefix", betas_ep)
    print(f"\n{name}: value {v_d:.6f}, |grad| {g_d.abs().max():.3e}; prefix - dense: value {v_p - v_d:.2e}, "
          f"grad {(g_p - g_d).abs().max():.2e}")
    assert min(lowest) < 0.5  # the receiving limit really binds somewhere
    assert abs(v_p - v_d) <= 1e-10 * abs(v_d)
    assert g_d.abs().max() > 1e-6
    assert (g_p - g_d).abs().max() <= 1e-10 * g_d.abs().max()


def test_prefix_acceptance_tables_on_random_marginals():
    """Random receiver marginals and demands spanning 1e-12 .. 10 x capacity, and x <= 0."""
    model = chain_model(n_agents=20, steps=5, step_s=1.0, length=30.0, speed=2.0, cap=1.5, storage=6.3)
    cm, eng, _ = _setup(model)
    ix = eng.index
    g = torch.Generator().manual_seed(0)
    qs = []
    for b in cm.buckets:
        q = torch.rand(b.stop - b.start, b.size, generator=g, dtype=F64) * b.valid
        qs.append((q / q.sum(-1, keepdim=True)).requires_grad_(True))
    j = ix.link_rows.repeat(50)
    x = torch.cat([torch.zeros(len(j), 1, dtype=F64), -torch.ones(len(j), 1, dtype=F64),
                   10 ** (torch.rand(len(j), 6, generator=g, dtype=F64) * 13 - 12) * 15], 1).requires_grad_(True)
    rho = acceptance(cm, acceptance_tables(cm, qs, ix), ix, j, x)
    Q = torch.cat([torch.nn.functional.pad(q, (0, ix.link_size - q.shape[1])) if q.shape[1] <= ix.link_size
                   else q[:, :ix.link_size] for q in qs])[j]
    R = ix.receive[j][:, None, :]
    ratio = torch.where(x[:, :, None] > 0, R / torch.maximum(x[:, :, None], R).clamp(min=1e-30), torch.ones_like(R))
    ref = (Q[:, None, :] * ratio).sum(-1)
    assert (rho - ref).abs().max() <= 1e-12
    w = torch.rand(rho.shape, generator=g, dtype=F64)
    ga = torch.autograd.grad((rho * w).sum(), [x, *qs])
    gr = torch.autograd.grad((ref * w).sum(), [x, *qs])
    for a, b in zip(ga, gr):
        assert torch.allclose(a, b, rtol=1e-9, atol=1e-12)


def test_bucket_ladder_changes_only_the_padding():
    """Padded states carry no probability: the 4, 6, 8, 12, ... ladder, the
    power-of-two one and buckets fitted to their members' largest support give the
    same value and gradient (float64, 1e-10 relative), with fewer kernel entries."""
    from dedp_sumo.inference.compiled import _bucket_sizes

    model = parallel_routes_model(n_agents=20, cap_fast=0.3, cap_slow=0.15, steps=30, step_s=5.0)
    out = {}
    for ladder in ("pow2", "pow1.5", "fit"):
        cm = compile_model(model, dtype=F64, bucket_ladder="pow1.5" if ladder == "fit" else ladder, fit_buckets=ladder == "fit")
        pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
        eng = Engine(cm, pos, compile=False)
        pol = TablePolicy(ControlMap(model, cm, ("departures", "routes"), route_interval_s=50.0, departure_interval_s=25.0))
        tr = forward_messages(eng, pol)
        v = ep_value(eng, pol, backward_messages(eng, pol, tr))
        v.backward()
        g = torch.cat([p.grad.flatten() for p in pol.parameters() if p.grad is not None])
        out[ladder] = (float(v.detach()), g, cm.kernel_entries, sorted({b.size for b in cm.buckets}))
    (v2, g2, n2, s2), (v15, g15, n15, s15), (vf, gf, nf, sf) = out["pow2"], out["pow1.5"], out["fit"]
    assert s2 != s15 != sf and nf < n15 < n2
    for v, g in ((v15, g15), (vf, gf)):
        assert abs(v - v2) <= 1e-10 * abs(v2)
        assert g2.abs().max() > 1e-6 and (g - g2).abs().max() <= 1e-10 * g2.abs().max()
    assert list(_bucket_sizes(torch.arange(0, 26).numpy(), "pow1.5")) == [4] * 4 + [6] * 2 + [8] * 2 + [12] * 4 + [16] * 4 + [24] * 8 + [32] * 2


@pytest.mark.slow
def test_compiled_step_core_equals_eager_and_one_graph_serves_every_pass():
    """The compiled step core (what every long-horizon run uses) against the eager one.

    float32 as in production: the compiled kernels reorder sums, so the forward value
    and the EP gradient may differ by float32 rounding accumulated over 40 steps
    (1e-4 relative; measured ~1e-7), never by a different formula.  The no-grad sweeps
    of a message refresh (mean field, then EP) must run on the graph the
    differentiable objective compiles: one forward graph for the step core, so a
    cold start compiles it once."""
    torch._dynamo.reset()
    results = {}
    for compiled in (False, True):
        model = spaced_chain()
        cm = compile_model(model, dtype=torch.float32)
        pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
        eng = Engine(cm, pos, compile=compiled)
        cmap = ControlMap(model, cm, ("departures", "routes"), route_interval_s=100.0, departure_interval_s=5 * model.time.step_s)
        pol = TablePolicy(cmap)
        with torch.no_grad():
            pol.dep.add_(torch.linspace(-1.0, 1.0, pol.dep.numel()).reshape(pol.dep.shape))
        before = torch._dynamo.utils.counters["stats"]["unique_graphs"]
        tr_mf = forward_messages(eng, pol)
        betas = backward_messages(eng, pol, tr_mf)
        tr_ep = forward_messages(eng, pol, betas)
        v = ep_value(eng, pol, betas)
        v.backward()
        graphs = torch._dynamo.utils.counters["stats"]["unique_graphs"] - before
        results[compiled] = (tr_mf.value, tr_ep.value, float(v.detach()), pol.dep.grad.clone(), tr_ep.mean, graphs)
        assert eng.compiled == compiled
    eager, comp = results[False], results[True]
    for a, b in zip(eager[:3], comp[:3]):
        assert abs(a - b) <= 1e-4 * abs(a)
    assert torch.allclose(comp[4], eager[4], atol=1e-4)
    g0, g1 = eager[3].flatten(), comp[3].flatten()
    assert float((g0 - g1).norm()) <= 1e-3 * float(g0.norm()) + 1e-6
    # step core + backward step: two graphs whatever the pass (grad or not, MF or EP)
    assert comp[5] == 2, comp[5]


def test_compile_decision_counts_the_support_buckets(monkeypatch):
    """Compiling costs per support bucket, so a short horizon over many buckets runs
    eagerly (the city cut of test_signals_validate at 6 s steps: 5.5e6 entry-steps in
    13 buckets, 7 epochs in 47 s eagerly against 387 s compiled), while the same work
    in two buckets (SynthTown's kind) is compiled."""
    from types import SimpleNamespace

    from dedp_sumo.inference.ep import _want_compile

    from dedp_sumo.inference.options import EngineOptions

    auto, on, off = EngineOptions(), EngineOptions(compile=True), EngineOptions(compile=False)
    cm = lambda entries, H, n: SimpleNamespace(kernel_entries=entries, H=H, buckets=[None] * n)
    assert not _want_compile(cm(110_499, 50, 13), auto)
    assert _want_compile(cm(110_499, 50, 2), auto)
    assert _want_compile(cm(59_951, 1440, 2), auto) and _want_compile(cm(239_504, 720, 6), auto)
    assert not _want_compile(cm(1000, 1440, 2), auto)  # unit-test size
    assert _want_compile(cm(1000, 10, 1), on) and not _want_compile(cm(10**6, 1440, 2), off)
    assert EngineOptions.from_env({"DEDP_COMPILE": "0", "DEDP_COMPILE_WORK": "1e3"}) == EngineOptions(compile=False, compile_work=1e3)
    assert EngineOptions.from_env({}) == auto


def test_schedule_inside_the_step_equals_the_policy_applying_it():
    """A table policy hands the EP engine its departures as the planned curve
    (``step_controls``), and the step applies the release rule itself; through the
    policy's own call (the state-dependent path every other caller takes) the same
    rule runs outside the step.  In float64 the messages, value and gradient of both
    paths must agree to rounding (1e-12 relative), on a curve moved off the plans'."""
    model = spaced_chain()
    vals = {}
    for path in ("schedule", "state"):
        cm, eng, pol = _setup(model)
        with torch.no_grad():
            pol.dep.add_(torch.linspace(-2.0, 2.0, pol.dep.numel()).reshape(pol.dep.shape))
        run = pol if path == "schedule" else (lambda t, m, d, pol=pol: pol(t, m, d))
        if path == "state":
            run.begin_pass = pol.begin_pass
        tr = forward_messages(eng, run)
        betas = backward_messages(eng, run, tr)
        v = ep_value(eng, run, betas)
        v.backward()
        vals[path] = (tr.value, tr.departed, torch.cat([b.flatten() for b in betas[0]]), float(v.detach()), pol.dep.grad.clone())
    (v0, d0, b0, e0, g0), (v1, d1, b1, e1, g1) = vals["schedule"], vals["state"]
    assert float(d0[-1].sum()) > 1.0  # people did leave
    assert abs(v0 - v1) <= 1e-12 * abs(v0) and abs(e0 - e1) <= 1e-12 * abs(e0)
    assert torch.allclose(d0, d1, rtol=1e-12, atol=1e-12) and torch.allclose(b0, b1, rtol=1e-12, atol=1e-12)
    assert g0.abs().max() > 1e-8 and (g0 - g1).abs().max() <= 1e-12 * g0.abs().max()

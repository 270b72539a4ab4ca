"""EP / mean-field inference against the exact oracle on tiny models (N = 3).

The exact oracle (:mod:`dedp_sumo.simulate.exact`) propagates the full joint
distribution of the DEDP dynamics (:mod:`dedp_sumo.simulate.dynamics`).  The EP kernel
is the mean-field / EP projection of the same dynamics, so

* with linear rates (no min() binds) its expected counts are exact: tolerance 1e-4,
  float64 rounding is ~1e-14 (measured 7e-15);
* with saturating rates they differ by a small amount (mean-field error);
* its gradient must point the way the exact gradient does.

Open-loop policies (:class:`OpenLoopTable`) are used wherever EP and exact must agree
exactly: a closed-loop policy evaluated at the expected state (EP) differs from the
same policy evaluated per state (exact) whenever it is nonlinear.
"""
from __future__ import annotations

import torch
import pytest

from dedp_sumo.inference.compiled import compile_model
from dedp_sumo.inference.ep import Engine, backward_messages, ep_messages, ep_value, forward_messages
from dedp_sumo.inference.kernel import _binomial_pmf, _binomial_step, event_flows, event_tilts, own_kernels
from dedp_sumo.model.build import RawMovement, RawPlan, build_model
from dedp_sumo.model.core import Scoring, TimeGrid
from dedp_sumo.optim.policies import ControlMap, TablePolicy
from dedp_sumo.simulate.dynamics import OpenLoopTable, as_policy, transition_log_prob
from dedp_sumo.simulate.exact import exact_chain

from models import chain_model, diverge_model, link, parallel_routes_model, signal_model, trips

F64 = torch.float64


def setup(model, dtype=F64, controls=("departures", "routes", "signals")):
    cm = compile_model(model, dtype=dtype)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False)  # eager: same maths, no compile time in tests
    # one route / signal parameter for the whole horizon, departures per 5 steps
    cmap = ControlMap(model, cm, controls, route_interval_s=1e9, signal_interval_s=1e9,
                      departure_interval_s=5 * model.time.step_s)
    return cm, eng, cmap


def linear_chain():
    # cap 1000 veh/s and storage 1000 >> N = 3: no min() binds; p_ff = 1 - exp(-1/5)
    return chain_model(n_agents=3, steps=30, step_s=1.0, length=10.0, speed=2.0, cap=1000.0, storage=1000.0)


def policy_for(pol):
    return as_policy(pol) if isinstance(pol, OpenLoopTable) else pol


def flat_grad(pol) -> torch.Tensor:
    return torch.cat([(p.grad if p.grad is not None else torch.zeros_like(p)).flatten()
                      for p in pol.parameters() if p.requires_grad])


def cosine(a, b) -> float:
    return float(a @ b / (a.norm() * b.norm()))


# ----------------------------------------------------------------------------- oracle
def test_exact_distribution_is_proper_and_conserves_population():
    cm, eng, cmap = setup(diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0)))
    ex = exact_chain(cm, eng, OpenLoopTable(cmap, 0.4))
    P = ex.probs.detach()
    assert torch.allclose(P.sum(1), torch.ones(cm.H + 1, dtype=F64), atol=1e-12)
    assert float(P.min()) >= -1e-15
    assert torch.all(ex.states.sum(1) == 3) and torch.all(ex.states <= cm.K.to(F64))
    assert torch.allclose(ex.mean.detach().sum(1), torch.full((cm.H + 1,), 3.0, dtype=F64), atol=1e-12)


def test_exact_gradient_matches_finite_differences():
    """The oracle's autograd gradient is the derivative of its own value (central
    differences, h = 1e-5: truncation ~h^2 * f''' ~ 1e-10, rounding ~1e-16 / h)."""
    cm, eng, cmap = setup(diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0)))
    pol = OpenLoopTable(cmap, 0.3)
    ex = exact_chain(cm, eng, pol)
    ex.value.backward()
    g = flat_grad(pol)
    params = [p for p in pol.parameters() if p.requires_grad]
    fd, h = [], 1e-5
    with torch.no_grad():
        for p in params:
            for i in range(p.numel()):
                old = p.view(-1)[i].item()
                p.view(-1)[i] = old + h
                up = float(exact_chain(cm, eng, pol).value)
                p.view(-1)[i] = old - h
                dn = float(exact_chain(cm, eng, pol).value)
                p.view(-1)[i] = old
                fd.append((up - dn) / (2 * h))
    fd = torch.tensor(fd, dtype=F64)
    assert torch.allclose(g, fd, rtol=1e-5, atol=1e-9 * float(fd.abs().max())), (g, fd)


# ----------------------------------------------------------------------------- linear
@pytest.mark.parametrize("name", ["chain", "diverge", "signal"])
def test_linear_rates_ep_means_equal_exact(name):
    """No min() binds: E[x_{t+1}] is linear in E[x_t], so mean field is exact."""
    if name == "chain":
        model = linear_chain()
    elif name == "diverge":
        model = diverge_model()
    else:  # green * cap far above the sending flow: the signal min() never binds
        model = signal_model(n_a=2, n_b=1, steps=30, step_s=1.0, cap=1000.0)
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, 0.3)
    ex = exact_chain(cm, eng, pol)
    tr = forward_messages(eng, as_policy(pol))
    gap = (tr.mean - ex.mean.detach()).abs().max().item()
    print(f"\n{name}: linear max |EP - exact| mean = {gap:.2e}, values {tr.value:.10f} {ex.value.item():.10f}")
    assert gap < 1e-4
    assert abs(tr.value - ex.value.item()) <= 1e-4 * abs(ex.value.item())
    # the EP expected flows are the exact expected events too
    assert (tr.flows - ex.flows.detach()).abs().max().item() < 1e-4


def test_beta_one_is_mean_field():
    """betas = 1 reweights nothing: views = alpha, so EP = the mean-field pass."""
    cm, eng, cmap = setup(diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0)))
    pol = TablePolicy(cmap)
    mf = forward_messages(eng, pol)
    ones = [[torch.ones_like(a) for a in al] for al in mf.alphas]
    ep1 = forward_messages(eng, pol, betas=ones)
    assert torch.allclose(mf.mean, ep1.mean, atol=1e-12, rtol=0)
    assert abs(mf.value - ep1.value) <= 1e-12 * abs(mf.value)
    for a, b in zip(mf.alphas, ep1.alphas):
        for x, y in zip(a, b):
            assert torch.allclose(x, y, atol=1e-12, rtol=0)
    assert ep_value(eng, pol, betas=ones).item() == pytest.approx(mf.value, rel=1e-12)


# ----------------------------------------------------------------------------- saturating
SATURATION_BOUND = 0.1  # counts, for N = 3 (ep-notes: ~0.04 for a saturating birth-death chain)


def _gap(model, dep_prob):
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, dep_prob)
    ex = exact_chain(cm, eng, pol)
    tr = forward_messages(eng, as_policy(pol))
    return (tr.mean - ex.mean.detach()).abs().max().item(), tr.value, ex.value.item()


@pytest.mark.parametrize("speed,cap,dep", [(5.0, 0.4, 0.1), (20.0, 0.5, 0.1), (20.0, 1.0, 0.3)])
def test_sending_saturation_means_close_to_exact(speed, cap, dep):
    """The links' sending min(k p_ff, cap) binds (p_ff = 0.63 / 0.98 / 0.98 with cap 0.4 /
    0.5 / 1 veh per step), the departure demand stays below the receiving cap.  The
    remaining gap is the mean-field error of the projected arrivals (measured 0.009,
    0.012, 0.068); 0.1 of 3 individuals bounds it."""
    model = chain_model(n_agents=3, steps=40, speed=speed, cap=cap, storage=1000.0)
    gap, v_ep, v_ex = _gap(model, dep)
    print(f"\nsending-saturated chain (speed {speed}, cap {cap}, dep {dep}): max |EP - exact| = {gap:.4f}; "
          f"values EP {v_ep:.5f} exact {v_ex:.5f}")
    assert gap < SATURATION_BOUND
    assert abs(v_ep - v_ex) <= 0.05 * abs(v_ex)


@pytest.mark.parametrize("speed,cap,dep", [(5.0, 0.4, 0.5), (1.0, 0.2, 0.3), (5.0, 1.0, 0.5)])
def test_receiving_saturation_means_close_to_exact(speed, cap, dep):
    """The departure demand dep * x_o exceeds the first link's receiving cap."""
    model = chain_model(n_agents=3, steps=40, speed=speed, cap=cap, storage=1000.0)
    gap, v_ep, v_ex = _gap(model, dep)
    print(f"\nreceiving-saturated chain (speed {speed}, cap {cap}, dep {dep}): max |EP - exact| = {gap:.4f}")
    assert gap < SATURATION_BOUND


# ----------------------------------------------------------------------------- gradients
GRAD_CASES = {
    # sending-saturated chain, departure logits only
    "chain": (lambda: chain_model(n_agents=3, steps=30, speed=5.0, cap=0.4, storage=1000.0), 0.1),
    # route choice with both branches capacity-limited (r1 fast, 0.3 veh/s; r2 slow, 0.6 veh/s)
    "diverge": (lambda: diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0)), 0.2),
    # a signal whose green * cap binds: green logits and departure logits
    "signal": (lambda: signal_model(n_a=2, n_b=1, steps=30, step_s=2.0, cap=0.3), 0.2),
}


def _grads(model, dep, betas_ep: bool):
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, dep)
    ex = exact_chain(cm, eng, pol)
    ex.value.backward()
    g_ex = flat_grad(pol).clone()
    pol.zero_grad()
    P = as_policy(pol)
    betas = ep_messages(eng, P) if betas_ep else None
    ep_value(eng, P, betas=betas).backward()
    return g_ex, flat_grad(pol).clone()


#: the model's gradient against the exact chain's (measured, mean field / EP: cosines
#: 1.00000 / 0.99999 chain, 1.00000 / 0.99998 diverge, 0.99998 / 0.99998 signal; norm
#: of the difference 0.3-4.7% of the exact one's).  A gradient with one of its larger
#: components' sign wrong scores below 0.999 (checked in the test).
GRAD_COSINE, GRAD_REL = 0.999, 0.1


def _assert_same_direction(g_ex, g_ep, label):
    cos = cosine(g_ex, g_ep)
    rel = float((g_ep - g_ex).norm() / g_ex.norm())
    big = g_ex.abs() > 0.05 * g_ex.abs().max()  # "not ~0": 5% of the largest component
    agree = torch.sign(g_ex[big]) == torch.sign(g_ep[big])
    print(f"\n{label}: cosine(model, exact gradient) = {cos:.6f}, |difference| / |exact| = {rel:.4f}, "
          f"signs agree on {int(agree.sum())}/{int(big.sum())}")
    assert cos > GRAD_COSINE and rel < GRAD_REL
    assert bool(agree.all()), (g_ex, g_ep)
    # the tolerance tells a wrong gradient: the second-largest component with its sign flipped
    wrong = g_ep.clone()
    i = int(g_ep.abs().argsort()[-2])
    wrong[i] = -wrong[i]
    assert cosine(g_ex, wrong) < GRAD_COSINE


@pytest.mark.parametrize("name", list(GRAD_CASES))
@pytest.mark.parametrize("betas_ep", [False, True], ids=["meanfield", "ep"])
def test_gradient_direction_matches_exact(name, betas_ep):
    mk, dep = GRAD_CASES[name]
    g_ex, g_ep = _grads(mk(), dep, betas_ep)
    _assert_same_direction(g_ex, g_ep, name)


def test_route_gradient_sign_receiving_limited():
    g_ex, g_ep = _grads(diverge_model(cap=(1000.0, 0.2, 0.4, 1000.0)), 0.2, False)
    _assert_same_direction(g_ex, g_ep, "receiving-limited diverge")


@pytest.mark.parametrize("kind", ["open", "table"])
@pytest.mark.parametrize("betas_ep", [False, True], ids=["meanfield", "ep"])
def test_ep_gradient_matches_finite_differences(kind, betas_ep):
    """autograd of ep_value (checkpointed) = central differences of ep_value in float64,
    to 1e-6 relative (to the largest component).  h = 1e-5: truncation ~h^2 ~ 1e-10
    relative, rounding ~1e-16 / h ~ 1e-11 (measured with EP: 4e-10 open loop, 1.3e-9
    table).  Under EP the converged messages really move the views: the value differs
    from mean field's by 6%."""
    model = diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0), steps=20)
    cm, eng, cmap = setup(model)
    pol = OpenLoopTable(cmap, 0.3) if kind == "open" else TablePolicy(cmap)
    P = policy_for(pol)
    betas = ep_messages(eng, P) if betas_ep else None
    if betas_ep:
        v_mf, v_ep = float(ep_value(eng, P).detach()), float(ep_value(eng, P, betas=betas).detach())
        assert abs(v_ep - v_mf) > 0.01 * abs(v_mf)
    ep_value(eng, P, betas=betas, chunk=7).backward()  # chunk 7: several checkpoint segments
    g = flat_grad(pol)
    fd, h = [], 1e-5
    with torch.no_grad():
        for p in [p for p in pol.parameters() if p.requires_grad]:
            for i in range(p.numel()):
                old = p.view(-1)[i].item()
                p.view(-1)[i] = old + h
                up = float(ep_value(eng, P, betas=betas))
                p.view(-1)[i] = old - h
                dn = float(ep_value(eng, P, betas=betas))
                p.view(-1)[i] = old
                fd.append((up - dn) / (2 * h))
    fd = torch.tensor(fd, dtype=F64)
    err = float((g - fd).abs().max() / fd.abs().max())
    print(f"\n{kind}/{'ep' if betas_ep else 'mf'}: max |autograd - FD| / max |FD| = {err:.2e}")
    assert err < 1e-6


# ----------------------------------------------------------------------------- marginals
def congested_model(in_cap=10.0, in_storage=30):
    # 24 agents released at once, 10 s steps, r1/r2 pass 2 / 1 veh per step and store
    # 6 / 4 (K = 6 / 4): several events per step, supports truncated at K < N
    links = [link("in", 100, 20, in_cap, storage=in_storage), link("r1", 400, 10, 0.2, storage=6),
             link("r2", 400, 10, 0.1, storage=4), link("out", 100, 20, 10.0, storage=30)]
    mv = [RawMovement("in", "r1"), RawMovement("in", "r2"), RawMovement("r1", "out"), RawMovement("r2", "out")]
    plans = trips(16, ["in", "r1", "out"]) + [RawPlan(f"u{i}", p.activities, p.legs)
                                              for i, p in enumerate(trips(8, ["in", "r2", "out"]))]
    return build_model(name="congested", source_format="test", source_files=["c"], links=links, movements=mv,
                       plans=plans, signals=[], time=TimeGrid(0.0, 10.0, 30), scoring=Scoring())


@pytest.mark.parametrize("betas_ep", [False, True], ids=["meanfield", "ep"])
def test_marginals_stay_proper_distributions(betas_ep):
    cm, eng, cmap = setup(congested_model(), dtype=torch.float32)
    pol = TablePolicy(cmap)
    tr = forward_messages(eng, pol)
    betas = backward_messages(eng, pol, tr) if betas_ep else None
    if betas is not None:
        tr = forward_messages(eng, pol, betas=betas)
    assert float(tr.flows.sum(1).max()) > 3.0  # several events per step
    for t, al in enumerate(tr.alphas):
        for b, a in zip(cm.buckets, al):
            assert float(a.min()) >= 0.0
            assert torch.allclose(a.sum(-1), torch.ones(a.shape[0]), atol=1e-5)
            assert float(a[~b.valid].abs().sum()) == 0.0  # nothing above K_m
    # the kernel is stochastic before the final renormalisation: check the raw step
    for t in range(cm.H):
        al = tr.alphas[t]
        tilts = None if betas is None else event_tilts(cm, al, betas[t + 1])
        ctrl = pol(t, tr.mean[t], tr.departed[t])
        flows, leave = event_flows(cm, al, ctrl, eng.dep_of_loc, eng.index, tilts)
        inflow = torch.zeros(cm.M).index_add(0, cm.dst, flows)
        for b, a, lv in zip(cm.buckets, al, leave):
            sl = slice(b.start, b.stop)
            if b.family == "binomial":
                raw = _binomial_pmf(b, _binomial_step(b, a, lv, inflow[sl])[0])
            else:
                B, A, surv = own_kernels(b, a, lv, inflow[sl])
                raw = torch.bmm(surv[:, None, :], A)[:, 0, :]
            assert torch.allclose(raw.sum(-1), torch.ones(raw.shape[0]), atol=1e-5)
            assert float(raw.min()) >= 0.0 and float(raw[~b.valid].abs().sum()) == 0.0
    assert {b.family for b in cm.buckets} == {"exact", "binomial"}  # the 24-user origin is binomial


def test_binomial_facilities_against_full_kernel_and_monte_carlo():
    """The binomial facility family against the full kernel, on the congested model
    with a congested exit from the origin: its departures given its own count are
    thinned by spillback, so the spread of its marginal matters (without congestion the
    two agree to 1e-14).  Measured: counts differ by at most 0.66 individuals (of 24),
    values by 0.14%; against 20,000 Monte Carlo runs the mean absolute count error is
    0.181 (binomial) vs 0.170 (full kernel), both dominated by the mean-field
    projection itself.  Bounds: 1.0 individual, 0.5%, and at most 1.25x the full
    kernel's error."""
    from dedp_sumo.simulate.sampler import BatchedTablePolicy, sample_trajectories

    model = congested_model(in_cap=0.3, in_storage=8)
    res = {}
    for fam in ("binomial", "exact"):
        cm = compile_model(model, dtype=F64, binomial_facility_states=32 if fam == "binomial" else None)
        pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
        eng = Engine(cm, pos, compile=False)
        cmap = ControlMap(model, cm, ("departures", "routes"), route_interval_s=1e9, departure_interval_s=50.0)
        pol = TablePolicy(cmap)
        tr = forward_messages(eng, pol)
        tr_ep = forward_messages(eng, pol, betas=backward_messages(eng, pol, tr))
        res[fam] = (cm.to_model_order(tr.mean.T).T, tr.value, cm.to_model_order(tr_ep.mean.T).T, tr_ep.value)
        if fam == "exact":
            mc = sample_trajectories(cm, eng, BatchedTablePolicy(pol), 20000, seed=1)
            mc_mean = cm.to_model_order(mc.mean.T).T
    (mb, vb, eb, veb), (mx, vx, ex, vex) = res["binomial"], res["exact"]
    assert {b.family for b in compile_model(model, binomial_facility_states=32).buckets} == {"exact", "binomial"}
    assert float((mb - mx).abs().max()) < 1.0 and float((eb - ex).abs().max()) < 1.0
    assert vb == pytest.approx(vx, rel=5e-3) and veb == pytest.approx(vex, rel=5e-3)
    err_b, err_x = float((mb - mc_mean).abs().mean()), float((mx - mc_mean).abs().mean())
    assert err_b <= 1.25 * err_x, (err_b, err_x)


# ----------------------------------------------------------------------------- log-likelihood
def test_transition_log_prob_normalises():
    """exp(transition_log_prob) summed over every proposal from a state is 1."""
    from dedp_sumo.simulate.exact import _Structure

    cm, eng, cmap = setup(diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0)))
    ctrl = OpenLoopTable(cmap, 0.4)(0)
    st = _Structure(cm, eng)
    for x in [(1, 1, 0, 0, 1, 0), (0, 2, 0, 1, 0, 0), (0, 0, 1, 1, 0, 1)]:
        props = [n for n, _, _, _ in st.transitions(x)]
        X = torch.tensor([x] * len(props), dtype=F64)
        lp = transition_log_prob(cm, eng.dep_of_loc, X, ctrl, torch.tensor(props, dtype=F64))
        assert lp.exp().sum().item() == pytest.approx(1.0, abs=1e-12)

"""The fused engine (inference/fused.py) against the torch eager path it replaces.

Same maths, other code: in float64 a whole mean-field pass's marginals, means,
departures, flows and value agree to 1e-10 relative (each array against its largest
entry), the gradient of the value to 1e-9, on every model in tests/models.py, a
congested model with a binomial facility (its acceptance on the interpolation
grid), a signal model under fluid and cycle timing, with the departures as a
schedule (the release rule inside the pass) and as probabilities.  Central finite
differences check the adjoint independently of torch; float32 agrees to 1e-5.
"""
from __future__ import annotations

from dataclasses import replace

import pytest
import torch

pytest.importorskip("numba")

import models as M  # noqa: E402
from dedp_sumo.inference import fused  # noqa: E402
from dedp_sumo.inference.compiled import compile_model  # noqa: E402
from dedp_sumo.inference.fused_layout import FLUSH  # noqa: E402
from dedp_sumo.inference.ep import ActivityScore, Engine, Objective, ep_value, forward_messages  # noqa: E402
from dedp_sumo.inference.kernel import ACCEPT_GRID, StepControls  # noqa: E402
from dedp_sumo.inference.options import EngineOptions  # noqa: E402
from dedp_sumo.inference.signal_timing import SignalTiming  # noqa: E402
from dedp_sumo.model.build import RawMovement, build_model  # noqa: E402
from dedp_sumo.model.core import Scoring, TimeGrid  # noqa: E402
from dedp_sumo.model.reward import activity_terms  # noqa: E402
from dedp_sumo.optim.policies import ControlMap, TablePolicy  # noqa: E402

F64 = torch.float64


def congested_binomial(n_agents=40, steps=40):
    """40 agents leave one origin (a binomial facility: 64 states, acceptance on the
    grid), planned two a second, into a link that stores 3 vehicles and drains slower
    than they come."""
    links = [M.link("a", 10.0, 5.0, 0.5, storage=3.0), M.link("b", 10.0, 5.0, 0.5, storage=3.0)]
    return build_model(name="congested_binomial", source_format="test", source_files=["congested_binomial"], links=links,
                       movements=[RawMovement("a", "b")], plans=M.trips(n_agents, ["a", "b"], spacing=0.5), signals=[],
                       time=TimeGrid(0.0, 1.0, steps), scoring=Scoring())


MODELS = {
    "chain": M.chain_model,
    "parallel": M.parallel_routes_model,
    "signal": M.signal_model,
    "commute": M.commute_model,
    "bottleneck": M.bottleneck_model,
    "merge": M.merge_model,
    "competing_signal": M.competing_signal_model,
    "shared_lane": M.shared_lane_model,
    "congested_exit": M.congested_exit_model,
    "diverge": M.diverge_model,
    "congested_binomial": congested_binomial,
    **{f"acc_{k}": v[0] for k, v in M.ACCURACY_MODELS.items()},
}


class DepProbSchedule:
    """A schedule policy with the departures as per-step probabilities (no release
    rule): dep_prob [H, D], split [H, E], green [H, P] are its parameters."""

    def __init__(self, cm, seed=0):
        g = torch.Generator().manual_seed(seed)
        H, D = cm.H, cm.n_departures
        self.dep = (0.1 + 0.4 * torch.rand(H, D, generator=g, dtype=cm.dtype)).requires_grad_()
        # splits at most the scenario's, so that a link never sends more than its vehicles
        # (leave / k above 1 is clamped: a kink that rounding decides)
        self.split = (cm.split0 * (0.6 + 0.4 * torch.rand(H, cm.E, generator=g, dtype=cm.dtype))).requires_grad_()
        self.green = (cm.phase_default * (0.7 + 0.6 * torch.rand(H, len(cm.phase_default), generator=g, dtype=cm.dtype))).requires_grad_()

    def parameters(self):
        return [self.dep, self.split, self.green]

    def step_controls(self, t):
        return StepControls(self.dep[t], self.split[t], self.green[t])

    def __call__(self, t, mean, departed):
        return self.step_controls(t)


def _setup(model, dtype=F64, cycle=False, dep_prob=False, seed=1):
    cm = compile_model(model, dtype=dtype)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
    timing = SignalTiming(model, cm) if cycle and model.signals else None
    eng = Engine(cm, pos, timing=timing, options=EngineOptions(compile=False, engine="torch"))
    if dep_prob:
        return cm, eng, DepProbSchedule(cm, seed)
    cmap = ControlMap(model, cm, ("departures", "routes", "signals", "cycles"), route_interval_s=5 * model.time.step_s,
                      signal_interval_s=3 * model.time.step_s, departure_interval_s=2 * model.time.step_s,
                      cycle_control=timing is not None)
    pol = TablePolicy(cmap)
    g = torch.Generator().manual_seed(seed)
    with torch.no_grad():  # away from the scenario's own controls, so that every kind of control has a gradient
        for p in pol.parameters():
            if p.requires_grad:
                p.add_(0.5 * torch.randn(p.shape, generator=g, dtype=p.dtype))
    return cm, eng, pol


def _objective(model, cm):
    terms = activity_terms(model)
    return Objective(activity=ActivityScore(terms, cm)) if terms is not None else Objective()


def _on(eng, impl):
    eng.options = replace(eng.options, engine=impl)
    return eng


def _rel(a, b):
    a, b = torch.as_tensor(a, dtype=F64), torch.as_tensor(b, dtype=F64)
    if not b.numel():
        return 0.0
    return float((a - b).abs().max() / b.abs().max().clamp(min=1e-300))


def _forward_both(model, **kw):
    cm, eng, pol = _setup(model, **kw)
    obj = _objective(model, cm)
    tr = forward_messages(_on(eng, "torch"), pol, None, obj)
    tf = forward_messages(_on(eng, "fused"), pol, None, obj)
    return cm, tr, tf


def _flat(alphas):
    return torch.cat([a.reshape(-1) for a in alphas])


def _forward_errors(tr, tf):
    return {"mean": _rel(tf.mean, tr.mean), "departed": _rel(tf.departed, tr.departed), "flows": _rel(tf.flows, tr.flows),
            "alphas": max(_rel(_flat(x), _flat(y)) for x, y in zip(tf.alphas, tr.alphas)),
            "value": abs(tf.value - tr.value) / max(abs(tr.value), 1e-300)}


CASES = [(name, False, False) for name in sorted(MODELS)] + [
    ("signal", True, False), ("competing_signal", True, False), ("acc_signal", True, False), ("shared_lane", True, False),
    ("signal", False, True), ("signal", True, True), ("parallel", False, True), ("congested_binomial", False, True)]


def _id(case):
    name, cycle, dep_prob = case
    return f"{name}{'-cycle' if cycle else ''}{'-dep_prob' if dep_prob else ''}"


def test_the_fused_path_runs():
    """The agreement tests compare something: the option routes these passes to numba."""
    model = M.signal_model(steps=10)
    cm, eng, pol = _setup(model)
    from dedp_sumo.inference.ep import begin_pass

    begin_pass(pol)
    assert fused.fused_for(_on(eng, "fused"), pol, None) is not None
    assert fused.fused_for(_on(eng, "torch"), pol, None) is None
    assert fused.fused_for(_on(eng, "fused"), pol, [[]]) is None  # EP tilts: torch


def test_the_default_is_fused_and_the_passes_left_to_torch_are_recorded():
    """The default engine is fused; the passes it cannot take run on torch, each counted
    with its reason (run.json's engine record): EP tilts, a state-dependent policy."""
    assert EngineOptions().engine == "fused"
    model = M.signal_model(steps=10)
    cm, eng, pol = _setup(model)
    eng = _on(eng, "fused")
    forward_messages(eng, pol)
    ep_value(eng, pol)
    forward_messages(eng, pol, betas=[[torch.ones_like(a) for a in alphas] for alphas in forward_messages(eng, pol).alphas])
    forward_messages(eng, lambda t, mean, departed: pol.step_controls(t).released(mean[pol.cmap.dep_pos], departed))
    assert eng.ran() == {"passes": {"fused": 3, "torch": 2},
                         "torch_because": {"EP-tilted pass": 1, "state-dependent policy": 1}, "kernels": fused.kernels()[0]}
    forward_messages(_on(eng, "torch"), pol)  # the reference: no reason to record
    assert eng.ran()["passes"]["torch"] == 3 and sum(eng.ran()["torch_because"].values()) == 2


def test_congested_binomial_model_is_what_it_claims(monkeypatch):
    """A binomial bucket on the acceptance grid, and a receiving limit that binds."""
    import dedp_sumo.inference.kernel as K

    model = congested_binomial()
    cm = compile_model(model, dtype=F64)
    assert any(b.family == "binomial" and b.size > ACCEPT_GRID for b in cm.buckets)
    lowest = []
    real = K.acceptance
    monkeypatch.setattr(K, "acceptance", lambda *a: lowest.append(float((r := real(*a)).min())) or r)
    _, eng, pol = _setup(model)
    forward_messages(eng, pol)
    assert min(lowest) < 0.5


@pytest.mark.parametrize("case", CASES, ids=_id)
def test_forward_agrees_with_torch_float64(case):
    name, cycle, dep_prob = case
    _, tr, tf = _forward_both(MODELS[name](), cycle=cycle, dep_prob=dep_prob)
    err = _forward_errors(tr, tf)
    print(f"\n{_id(case)}: " + ", ".join(f"{k} {v:.1e}" for k, v in err.items()))
    assert all(v <= 1e-10 for v in err.values()), err
    assert float(tr.flows.abs().max()) > 0


def test_entries_below_the_flush_are_zero_and_the_rest_agree():
    """20 agents on links that store 30: the arrivals' binomial tails fill the supports
    with entries far below FLUSH.  The fused pass holds those as exact zeros (its
    loops skip them) and still agrees with torch to 1e-10."""
    _, tr, tf = _forward_both(M.chain_model(n_agents=20, steps=80, cap=2.0, storage=30.0))
    t, f = (torch.cat([_flat(x) for x in r.alphas]) for r in (tr, tf))
    tiny = (t > 0) & (t < FLUSH)
    assert int(tiny.sum()) > 500
    assert bool((f[tiny] == 0).all())
    assert bool((f[t >= 1e-20] > 0).all())
    assert all(v <= 1e-10 for v in _forward_errors(tr, tf).values())


def _value_grad(eng, pol, obj):
    params = [p for p in pol.parameters() if p.requires_grad]
    for p in params:
        p.grad = None
    v = ep_value(eng, pol, None, obj)
    v.backward()
    return float(v.detach()), torch.cat([p.grad.reshape(-1) if p.grad is not None else torch.zeros(p.numel(), dtype=p.dtype)
                                         for p in params])


#: the table policy's controls do not move these models' value (their departures wait
#: for a full link whatever the plan): their gradients are checked with dep_prob
STILL = ("congested_binomial", "congested_exit", "acc_congested_exit", "acc_chain_saturated")
GRAD_CASES = [c for c in CASES if not (c[0] in STILL and not c[2])] + [(n, False, True) for n in STILL[1:]]


@pytest.mark.parametrize("case", GRAD_CASES, ids=_id)
def test_gradient_agrees_with_torch_autograd(case):
    name, cycle, dep_prob = case
    model = MODELS[name]()
    cm, eng, pol = _setup(model, cycle=cycle, dep_prob=dep_prob)
    obj = _objective(model, cm)
    vt, gt = _value_grad(_on(eng, "torch"), pol, obj)
    vf, gf = _value_grad(_on(eng, "fused"), pol, obj)
    scale = float(gt.abs().max())
    err = float((gf - gt).abs().max()) / max(scale, 1e-300)
    print(f"\n{_id(case)}: value {abs(vf - vt) / abs(vt):.1e}, grad {err:.1e} (|grad| {scale:.2e})")
    assert abs(vf - vt) <= 1e-10 * abs(vt)
    assert scale > 1e-9 * abs(vt)  # a gradient to compare
    assert float((gf - gt).abs().max()) <= 1e-9 * scale


@pytest.mark.parametrize("case", [("parallel", False, False), ("signal", True, False), ("congested_binomial", False, True),
                                  ("signal", False, True), ("diverge", False, False)], ids=_id)
def test_gradient_matches_central_differences(case):
    """Random coordinates with a gradient worth checking, away from kinks: a
    coordinate whose one-sided differences disagree sits on a clamp or a minimum,
    where central differences average two slopes, and is passed over."""
    name, cycle, dep_prob = case
    model = MODELS[name]()
    cm, eng, pol = _setup(model, cycle=cycle, dep_prob=dep_prob, seed=3)
    obj = _objective(model, cm)
    _on(eng, "fused")
    v0, g = _value_grad(eng, pol, obj)
    params = [p for p in pol.parameters() if p.requires_grad]
    flat = [(p, i) for p in params for i in range(p.numel())]
    scale = float(g.abs().max())
    big = torch.nonzero(g.abs() > 1e-3 * scale).flatten()
    order = big[torch.randperm(len(big), generator=torch.Generator().manual_seed(0))[:12]]
    h, checked = 1e-5, 0
    with torch.no_grad():
        for j in order.tolist():
            p, i = flat[j]
            x = p.view(-1)
            x0 = float(x[i])
            x[i] = x0 + h
            vp = float(ep_value(eng, pol, None, obj))
            x[i] = x0 - h
            vm = float(ep_value(eng, pol, None, obj))
            x[i] = x0
            if abs((vp - v0) - (v0 - vm)) / h > 2e-6 * scale:
                continue  # a kink within h
            fd = (vp - vm) / (2 * h)
            print(f"\n{_id(case)} [{j}]: adjoint {float(g[j]):.8e}, central differences {fd:.8e}")
            assert abs(fd - float(g[j])) <= 1e-6 * scale
            checked += 1
            if checked == 4:
                break
    assert checked >= 3


@pytest.mark.parametrize("case", [("parallel", False, False), ("signal", True, False), ("congested_binomial", False, False),
                                  ("commute", False, False), ("acc_merge", False, False)], ids=_id)
def test_float32_agrees(case):
    name, cycle, dep_prob = case
    model = MODELS[name]()
    _, tr, tf = _forward_both(model, dtype=torch.float32, cycle=cycle, dep_prob=dep_prob)
    assert tf.mean.dtype == torch.float32
    err = _forward_errors(tr, tf)
    err.pop("alphas")  # tail probabilities: float32 rounding of numbers far below the means' precision
    print(f"\n{_id(case)} float32: " + ", ".join(f"{k} {v:.1e}" for k, v in err.items()))
    assert all(v <= 1e-5 for v in err.values()), err


def test_engine_option_from_env():
    assert EngineOptions.from_env({"DEDP_ENGINE": "fused"}).engine == "fused"
    assert EngineOptions.from_env({}).engine == EngineOptions().engine
    from dedp_sumo.errors import ConfigError

    with pytest.raises(ConfigError):
        EngineOptions.from_env({"DEDP_ENGINE": "numba"})
    assert EngineOptions.from_env({"DEDP_FUSED_KERNELS": " Numba "}).kernels == "numba"
    assert EngineOptions().kernels == "auto"
    with pytest.raises(ConfigError, match="DEDP_FUSED_KERNELS=cuda: choose one of auto, native, numba"):
        EngineOptions.from_env({"DEDP_FUSED_KERNELS": "cuda"})


def test_without_the_cpp_kernels_numba_serves_and_says_so_once(monkeypatch, caplog):
    """An install without a C++ compiler (or a build older than its source) runs
    numba's kernels, with one log line that says why and how to fix it."""
    for err, says in (("ImportError: cannot import name '_fused_native'", "not built at install (no C++ compiler?)"),
                      ("ImportError: stale: x.so is older than fused_native.cpp; rebuild it", "stale: x.so is older")):
        monkeypatch.setitem(fused._MODULES, "native", None)
        monkeypatch.setitem(fused._ERRORS, "native", err)
        monkeypatch.setattr(fused, "_SAID", set())
        caplog.clear()
        assert fused.kernels()[0] == "numba" and fused.kernels("auto")[0] == "numba"
        lines = [r.getMessage() for r in caplog.records if r.name == fused.log.name]
        assert len(lines) == 1 and says in lines[0] and "\n" not in lines[0], lines
        assert fused.kernels("native") is None  # asked for, not there: the torch path


def test_each_kernels_choice_runs_on_its_kernels_or_says_why_not(monkeypatch):
    """kernels="numba" runs numba's; "native" the C++ ones where built, else the torch
    path with the reason recorded; "auto" the C++ ones where built, else numba's."""
    model = M.signal_model(steps=10)
    built = fused._load("native") is not None
    for kind, want in (("numba", "numba"), ("native", "native" if built else None), ("auto", "native" if built else "numba")):
        cm, eng, pol = _setup(model)
        eng.options = replace(eng.options, engine="fused", kernels=kind)
        forward_messages(eng, pol)
        assert eng.ran().get("kernels") == want, kind
        if want is None:
            assert eng.ran()["torch_because"] == {"no fused kernels": 1}


def test_optimize_engine_flag_runs_the_same_optimization(tmp_path, capsys):
    """``optimize --engine fused`` learns what the torch path learns (float32 model:
    the fused kernels sum in float64, so the values agree to float32 rounding), and
    run.json records the engine."""
    import json

    from conftest import run_cli
    from dedp_sumo.model.io import save_model

    f = tmp_path / "parallel.json"
    save_model(M.parallel_routes_model(n_agents=20, steps=30, step_s=15.0), f)
    values = {}
    for engine in ("torch", "fused"):
        rc, _, err = run_cli(["optimize", f, "--controls", "routes", "--route-interval", "1e9", "--epochs", "5",
                              "--engine", engine, "--no-fallback", "--no-progress", "-o", tmp_path / engine], capsys)
        assert rc == 0, err
        doc = json.loads((tmp_path / engine / "run.json").read_text())
        assert doc["engine"]["engine"] == engine
        values[engine] = doc["value"]
    assert values["fused"] == pytest.approx(values["torch"], rel=1e-5)
    with pytest.raises(SystemExit) as e:
        run_cli(["optimize", f, "--engine", "numba", "-o", tmp_path / "x"], capsys)
    assert e.value.code == 2 and "invalid choice" in capsys.readouterr().err


def test_per_entry_helpers_take_no_tuples():
    """Helpers inlined into the per-entry loops must take arrays and scalars, not the
    Static or Work tuples: numba increfs every array of a tuple on each call, which made
    the Berlin-size adjoint 5x slower (benchmarks/README.md, fused engine)."""
    import ast
    import inspect

    from dedp_sumo.inference import fused_kernels

    tree = ast.parse(inspect.getsource(fused_kernels))
    inlined = []
    for fn in tree.body:
        if not isinstance(fn, ast.FunctionDef):
            continue
        for dec in fn.decorator_list:
            if isinstance(dec, ast.Call) and any(k.arg == "inline" and getattr(k.value, "value", None) == "always"
                                                 for k in dec.keywords):
                inlined.append(fn)
    assert len(inlined) >= 3, "the kernels' inlined helpers were not found"
    for fn in inlined:
        args = {a.arg for a in fn.args.args}
        assert not args & {"st", "w"}, f"{fn.name} takes the Static/Work tuple: pass its arrays instead"


def test_a_support_above_the_fused_limit_runs_on_torch():
    """A facility of 1,100 users (SUMO's A10KW has such) has a bucket of 1,536 states:
    the pass runs on torch, with its reason, instead of overflowing the fused engine's
    binomial coefficients while it is built."""
    m = M.chain_model(n_agents=1100, steps=3, cap=1000.0, storage=2000.0)
    cm = compile_model(m, dtype=F64)
    assert max(b.size for b in cm.buckets) > fused.MAX_STATES
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in m.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False, options=EngineOptions(engine="fused"))
    pol = TablePolicy(ControlMap(m, cm, ("departures",), 1e9, 1e9, 1e9))
    assert fused.plan(eng, pol, None) == f"a support above {fused.MAX_STATES} states"
    tr = forward_messages(eng, pol)
    assert float(tr.mean[-1].sum()) == pytest.approx(1100.0)

"""The exact oracle: the full joint distribution of a tiny DEDP, step by step.

:func:`exact_chain` enumerates the joint states reachable from the initial state
within the horizon (``{x in N^M : sum x = N, x_m <= K_m}``, and, for a closed-loop
policy, the cumulative departures per control as well), and propagates the exact
distribution over ``H`` steps of the dynamics of :mod:`dedp_sumo.simulate.dynamics`
in float64 torch.  Everything that depends on the policy is built with torch ops, so
``torch.autograd`` on :attr:`ExactResult.value` gives the exact gradient of the exact
value with respect to the policy's parameters (the "exact oracle" gradient).

Open or closed loop: ``policy`` is either a policy ``(t, x_flat, departed) ->
StepControls``, called per joint state with the state's own counts and cumulative
departures (so the departures are part of the state, which grows the state space),
or an open-loop callable ``t -> StepControls`` (or a
:func:`dedp_sumo.simulate.dynamics.as_policy` adapter of one), whose controls do not
depend on the state; then the state is just ``x``.  See
:func:`dedp_sumo.simulate.dynamics.open_loop_of` for how this is decided.

The transition of one step: per location the leavers per event are multinomial
(structurally possible events only: a split that is, or can become, positive, and a
source that can send); the resulting arrivals are resolved against the bounds ``K``
exactly as the dynamics say, enumerating the uniformly random choice of the arrivals
sent back (multivariate hypergeometric, with its probability).
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import torch

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.inference.ep import Engine, Objective, begin_pass
from dedp_sumo.inference.kernel import StepControls
from dedp_sumo.simulate.dynamics import event_rates, open_loop_of, stack_controls

DT = torch.float64


@dataclass
class ExactResult:
    states: torch.Tensor  # [S, M] counts per joint state (flat order)
    departed_states: torch.Tensor  # [S, n_dep] cumulative departures (zeros when open loop)
    probs: torch.Tensor  # [H+1, S] P(state at t)
    mean: torch.Tensor  # [H+1, M] exact expected counts (flat order)
    var: torch.Tensor  # [H+1, M] exact variances
    flows: torch.Tensor  # [H, E] exact expected events per step (after the K resolution)
    departed: torch.Tensor  # [H+1, n_dep] exact expected cumulative departures
    value: torch.Tensor  # scalar: sum_t w_t sum_m reward[m, t] E[x_m,t] (differentiable)
    open_loop: bool
    #: the transition table: row i goes from state rows_from[i] to rows_to[i] with
    #: rows_events[i] events per event type, with probability rows_prob[t][i] at step t
    rows_from: torch.Tensor | None = None
    rows_to: torch.Tensor | None = None
    rows_events: torch.Tensor | None = None
    rows_prob: list | None = None

    def marginals(self, t: int, m: int) -> torch.Tensor:
        """The exact marginal P(x_m = k) at time t, k = 0..max count."""
        k = self.states[:, m].long()
        return torch.zeros(int(k.max()) + 1, dtype=self.probs.dtype).index_add(0, k, self.probs[t])


def _compositions(total: int, parts: int):
    """All tuples of ``parts`` non-negative ints with sum <= total."""
    if parts == 0:
        yield ()
        return
    for first in range(total + 1):
        for rest in _compositions(total - first, parts - 1):
            yield (first,) + rest


def _exact_compositions(total: int, caps: tuple[int, ...]):
    """All tuples r with 0 <= r_i <= caps_i and sum r = total."""
    if not caps:
        if total == 0:
            yield ()
        return
    for first in range(min(total, caps[0]) + 1):
        for rest in _exact_compositions(total - first, caps[1:]):
            yield (first,) + rest


class _Structure:
    """Index tables of the model as Python lists (for the enumeration)."""

    def __init__(self, cm: CompiledModel, engine: Engine):
        self.M, self.E = cm.M, cm.E
        self.src = cm.src.tolist()
        self.dst = cm.dst.tolist()
        self.K = cm.K.tolist()
        is_link = cm.is_link.tolist()
        dep_loc = engine.dep_of_loc.tolist()
        split0 = cm.split0.tolist()
        div = cm.diverge.tolist()
        possible = [
            (split0[v] > 0 or div[v] >= 0) and (is_link[self.src[v]] or dep_loc[self.src[v]] < engine.n_dep)
            for v in range(self.E)
        ]
        self.possible = possible
        self.out_ev = [[v for v in range(self.E) if self.src[v] == m and possible[v]] for m in range(self.M)]
        self.in_ev = [[v for v in range(self.E) if self.dst[v] == m] for m in range(self.M)]
        self.dep_ctrl = cm.departure.tolist()  # event -> departure control or -1

    def resolve(self, x: tuple[int, ...], n: list[int]):
        """Step 5: the bound-K resolution of proposed moves ``n``.  Yields (final n, prob)."""
        new = list(x)
        for v, c in enumerate(n):
            if c:
                new[self.src[v]] -= c
                new[self.dst[v]] += c
        over = [j for j in range(self.M) if new[j] > self.K[j]]
        if not over:
            yield n, 1.0
            return
        j = over[0]
        e = new[j] - self.K[j]
        evs = [v for v in self.in_ev[j] if n[v] > 0]
        caps = tuple(n[v] for v in evs)
        A = sum(caps)
        denom = math.comb(A, e)
        for r in _exact_compositions(e, caps):
            p = math.prod(math.comb(c, ri) for c, ri in zip(caps, r)) / denom
            n2 = list(n)
            for v, ri in zip(evs, r):
                n2[v] -= ri
            for nf, pf in self.resolve(x, n2):
                yield nf, p * pf

    def transitions(self, x: tuple[int, ...]):
        """Yields (proposed n, stay, log multinomial coefficient, [(final n, prob)])."""
        per_loc = []
        for m in range(self.M):
            evs = self.out_ev[m]
            if x[m] == 0 or not evs:
                per_loc.append([()])
            else:
                per_loc.append(list(_compositions(x[m], len(evs))))
        for combo in itertools.product(*per_loc):
            n = [0] * self.E
            stay = list(x)
            lc = 0.0
            for m, part in enumerate(combo):
                if not part:
                    continue
                for v, c in zip(self.out_ev[m], part):
                    n[v] = c
                    lc -= math.lgamma(c + 1)
                stay[m] = x[m] - sum(part)
                lc += math.lgamma(x[m] + 1) - math.lgamma(stay[m] + 1)
            yield n, stay, lc, list(self.resolve(x, n))


def _as_double(c: StepControls) -> StepControls:
    return c.map(lambda v: v.to(DT))


def exact_chain(cm: CompiledModel, engine: Engine, policy, objective: Objective | None = None, *,
                open_loop: bool | None = None, max_states: int = 50_000, max_rows: int = 2_000_000) -> ExactResult:
    """Exact expected counts and value of ``policy`` on a tiny model (see the module doc).

    ``open_loop``: None decides from ``policy`` (see
    :func:`~dedp_sumo.simulate.dynamics.open_loop_of`); True/False forces it.  Raises
    ValueError when the reachable state space exceeds ``max_states`` (or the transition
    table ``max_rows`` rows).
    """
    obj = objective or Objective()
    st = _Structure(cm, engine)
    ol = open_loop_of(policy, open_loop)
    n_dep = engine.n_dep
    track_dep = ol is None and n_dep > 0
    x0 = tuple(int(round(v)) for v in cm.x0.tolist())
    s0 = x0 + ((0,) * n_dep if track_dep else ())

    # breadth-first enumeration of the states reachable within H steps
    index = {s0: 0}
    keys = [s0]
    first = [0]
    rows_from, rows_to, rows_n, rows_stay, rows_lc, rows_c, rows_nf = [], [], [], [], [], [], []
    frontier = [s0]
    for t in range(cm.H):
        nxt = []
        for s in frontier:
            i = index[s]
            x = s[: st.M]
            dep = s[st.M:]
            for n, stay, lc, outs in st.transitions(x):
                for nf, p in outs:
                    if p == 0.0:
                        continue
                    new = list(x)
                    for v, c in enumerate(nf):
                        if c:
                            new[st.src[v]] -= c
                            new[st.dst[v]] += c
                    if track_dep:
                        d2 = list(dep)
                        for v, c in enumerate(nf):
                            if c and st.dep_ctrl[v] >= 0:
                                d2[st.dep_ctrl[v]] += c
                        key = tuple(new) + tuple(d2)
                    else:
                        key = tuple(new)
                    j = index.get(key)
                    if j is None:
                        j = index[key] = len(keys)
                        keys.append(key)
                        first.append(t + 1)
                        nxt.append(key)
                        if len(keys) > max_states:
                            raise ValueError(f"exact_chain: more than {max_states} reachable states; use a smaller model")
                    rows_from.append(i)
                    rows_to.append(j)
                    rows_n.append(n)
                    rows_stay.append(stay)
                    rows_lc.append(lc)
                    rows_c.append(p)
                    rows_nf.append(nf)
                    if len(rows_from) > max_rows:
                        raise ValueError(f"exact_chain: more than {max_rows} transitions; use a smaller model")
        frontier = nxt
        if not frontier:
            break

    dev = cm.device
    S = len(keys)
    karr = np.array(keys, dtype=np.int64).reshape(S, -1)
    X = torch.as_tensor(karr[:, : st.M], dtype=DT, device=dev)
    Dp = torch.as_tensor(karr[:, st.M:], dtype=DT, device=dev) if track_dep else torch.zeros(S, n_dep, dtype=DT, device=dev)
    first_t = torch.as_tensor(first, device=dev)
    fr = torch.as_tensor(rows_from, dtype=torch.long, device=dev)
    to = torch.as_tensor(rows_to, dtype=torch.long, device=dev)
    N = torch.as_tensor(np.array(rows_n, dtype=np.float64).reshape(len(rows_n), st.E), device=dev)
    NF = torch.as_tensor(np.array(rows_nf, dtype=np.float64).reshape(len(rows_nf), st.E), device=dev)
    STAY = torch.as_tensor(np.array(rows_stay, dtype=np.float64).reshape(len(rows_stay), st.M), device=dev)
    COEF = torch.as_tensor(np.exp(np.array(rows_lc)) * np.array(rows_c), dtype=DT, device=dev)

    wt = obj.weights(cm.H, dev, DT)
    reward = cm.reward.to(DT)
    impossible = torch.as_tensor([not v for v in st.possible], device=dev)
    begin_pass(policy)
    p = torch.zeros(S, dtype=DT, device=dev)
    p[0] = 1.0
    probs = [p]
    value = wt[0] * (reward[:, 0] * (p @ X)).sum()
    flows, step_rows = [], []
    for t in range(cm.H):
        if ol is not None:
            ctrl = _as_double(ol(t))
            rows_ctrl = ctrl
        else:
            active = torch.nonzero(first_t <= t).flatten().tolist()
            per = {}
            for i in active:
                per[i] = _as_double(policy(t, X[i].to(cm.dtype), Dp[i].to(cm.dtype)))
            fill = per[active[0]]
            fill = fill.map(torch.Tensor.detach)
            rows_ctrl = stack_controls([per.get(i, fill) for i in range(S)])
        r = event_rates(cm, engine.dep_of_loc, X, engine.timed(rows_ctrl, t))
        if bool(impossible.any()) and float(r.q[:, impossible].abs().max()) > 0:
            raise ValueError("exact_chain: the policy gives a positive rate to an event that the enumeration treats as "
                             "impossible (split 0 and not a diverge, or a facility without departure control)")
        q_rows = r.q[fr]
        stay_rows = (1 - r.pi)[fr]
        pr = COEF * torch.pow(q_rows, N).prod(-1) * torch.pow(stay_rows, STAY).prod(-1)
        mass = p[fr] * pr
        step_rows.append(pr)
        p = torch.zeros(S, dtype=DT, device=dev).index_add(0, to, mass)
        flows.append((mass[:, None] * NF).sum(0))
        probs.append(p)
        value = value + wt[t + 1] * (reward[:, t + 1] * (p @ X)).sum()
    P = torch.stack(probs)
    mean = P @ X
    var = P @ (X * X) - mean * mean
    F = torch.stack(flows) if flows else torch.zeros(0, cm.E, dtype=DT, device=dev)
    dep_flow = torch.zeros(F.shape[0], n_dep, dtype=DT, device=dev).index_add(1, engine.dep_events_ctrl, F[:, engine.dep_events])
    departed = torch.cat([torch.zeros(1, n_dep, dtype=DT, device=dev), torch.cumsum(dep_flow, 0)])
    return ExactResult(states=X, departed_states=Dp, probs=P, mean=mean, var=var, flows=F, departed=departed,
                       value=value, open_loop=ol is not None, rows_from=fr, rows_to=to, rows_events=NF,
                       rows_prob=step_rows)


@dataclass
class ExactPosterior:
    """The reward-weighted posterior of the planning-as-inference view, with the
    reward rescaled into [0, 1] exactly as :func:`dedp_sumo.inference.ep.backward_messages`
    rescales it, so ``alpha_t^m * beta_t^m`` of EP approximates ``marginals``."""

    V: torch.Tensor  # [H+1, S] value-to-go of the rescaled reward, V_t = r~_t + P_t V_{t+1}
    value: torch.Tensor  # scalar: alpha_0 . V_0 (the rescaled value)
    mean: torch.Tensor  # [H+1, M] E_{q_t}[x_m], q_t(x) proportional to alpha_t(x) V_t(x)
    marginal_value: list  # [H+1] x [M] tensors: E[V_t | x_m = k], the exact beta_t^m(k)
    events: torch.Tensor  # [H, E] E_q[N_v] at step t: sum alpha_t P n_v V_{t+1} / sum alpha_{t+1} V_{t+1}
    lo: float
    span: float


@torch.no_grad()
def exact_posterior(cm: CompiledModel, ex: ExactResult, objective: Objective | None = None) -> ExactPosterior:
    """The exact posterior of :class:`ExactResult` ``ex`` (open or closed loop): the
    same rescaled reward (lo, span over the whole [M, H+1] table, step weights
    q(t) = w_t / sum w) as the backward messages, a linear reward in the counts."""
    obj = objective or Objective()
    dev = ex.probs.device
    wt = obj.weights(cm.H, dev, DT)
    reward = cm.reward.to(DT).to(dev)
    lo, hi = float(reward.min()), float(reward.max())
    span = hi - lo if hi > lo else 1.0
    q_t = wt / wt.sum()
    X = ex.states
    R = (X @ ((reward - lo) / span)) * q_t[None, :]  # [S, H+1]
    P = ex.probs.detach()
    S = X.shape[0]
    V = [None] * (cm.H + 1)
    V[cm.H] = R[:, cm.H]
    events = [None] * cm.H
    for t in range(cm.H - 1, -1, -1):
        pr = ex.rows_prob[t].detach()
        to_v = pr * V[t + 1][ex.rows_to]
        V[t] = R[:, t] + torch.zeros(S, dtype=DT, device=dev).index_add(0, ex.rows_from, to_v)
        w = P[t][ex.rows_from] * to_v
        events[t] = (w[:, None] * ex.rows_events).sum(0) / w.sum().clamp(min=1e-300)
    V = torch.stack(V)
    q = P * V
    q = q / q.sum(1, keepdim=True).clamp(min=1e-300)
    mean = q @ X
    marg = []
    for t in range(cm.H + 1):
        row = []
        for m in range(cm.M):
            k = X[:, m].long()
            num = torch.zeros(int(k.max()) + 1, dtype=DT, device=dev).index_add(0, k, P[t] * V[t])
            den = torch.zeros(int(k.max()) + 1, dtype=DT, device=dev).index_add(0, k, P[t])
            row.append(num / den.clamp(min=1e-300))
        marg.append(row)
    E = torch.stack(events) if events else torch.zeros(0, cm.E, dtype=DT, device=dev)
    return ExactPosterior(V=V, value=(P[0] * V[0]).sum(), mean=mean, marginal_value=marg, events=E, lo=lo, span=span)

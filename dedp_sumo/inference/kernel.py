"""The projected marginal kernel: one step of every location's count distribution.

Each location evolves in the average effect of all the others (the paper's
projected marginal kernel).  One step of ``dt`` seconds allows many events per
location and stays a proper distribution by construction:

* **sending**: a link with ``k`` vehicles sends ``sigma(k) = min(k p_ff, Q dt)`` in
  expectation (free-flow exit probability, capped by capacity); a facility sends
  ``k p`` with its departure probability ``p = 1 - exp(-c dt)`` (rate ``c``);
* **event demand**: ``d_v = s_v E[sigma(X_src)]`` with the split ``s_v``; for a
  signalized movement ``E[min(s_v sigma(X_src), g_v Q dt)]`` with the green share ``g_v``;
* **receiving (spillback)**: a link with ``y`` vehicles accepts at most
  ``R(y) = min(Q dt, N - y)``; inflows are scaled by ``E[min(1, R(Y) / D)]`` with the
  total demand ``D`` on it;
* **own update**: departures given ``k`` are Binomial(k, delta(k)/k) with the sending
  function scaled to the accepted flow; arrivals are Binomial(K - s, p_in) on the free
  slots left by the ``s`` survivors, with ``p_in`` matching the expected inflow.  Both
  factors are stochastic matrices, so no probability is ever clipped away and the
  count never exceeds its bound ``K``.

Every expectation is over the marginals (never a rate evaluated at the mean count).
The *neighbour view* ``q`` used for the statistics is the forward marginal in mean
field, and the forward x backward reweighted marginal in EP.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch

from dedp_sumo.inference.compiled import CompiledModel


@dataclass
class StepControls:
    """The actions at one step, already mapped to event-rate coefficients."""

    dep_prob: torch.Tensor  # [n_departures] probability that one individual leaves in the step
    split: torch.Tensor  # [E] share of the source's sending flow per event
    green: torch.Tensor  # [P] green share of the cycle per green phase


@dataclass
class StepStats:
    flow: torch.Tensor  # [E] expected events in the step
    mean: torch.Tensor  # [M] expected count before the step (forward marginal)


def _sending(cm: CompiledModel, b, k: torch.Tensor, p_dep_flat: torch.Tensor) -> torch.Tensor:
    """sigma(k) for the bucket's locations: [n, S]."""
    sl = slice(b.start, b.stop)
    link = cm.is_link[sl][:, None]
    link_send = torch.minimum(k[None, :] * cm.p_ff[sl][:, None], cm.cap_step[sl][:, None].clamp(max=1e12))
    fac_send = k[None, :] * p_dep_flat[sl][:, None]
    return torch.where(link, link_send, fac_send)


def departure_probability(cm: CompiledModel, dep_prob: torch.Tensor, dep_of_loc: torch.Tensor) -> torch.Tensor:
    """Per flat location: probability that one individual leaves within the step."""
    p_full = torch.cat([dep_prob.clamp(0.0, 1.0), dep_prob.new_zeros(1)])
    return p_full[dep_of_loc]  # dep_of_loc uses -1 for "none" -> the appended 0


def event_flows(cm: CompiledModel, qs: list[torch.Tensor], ctrl: StepControls, dep_of_loc: torch.Tensor, sig_idx):
    """Expected events per event in one step under neighbour view ``qs``.

    Returns (flows[E], expected sending E[sigma][M], per-bucket sigma tables).
    """
    p_dep = departure_probability(cm, ctrl.dep_prob, dep_of_loc)
    sig_tabs, es_parts = [], []
    for b, q in zip(cm.buckets, qs):
        k = torch.arange(b.size, device=q.device, dtype=q.dtype)
        sig = _sending(cm, b, k, p_dep)
        sig_tabs.append(sig)
        es_parts.append((q * sig).sum(-1))
    es = torch.cat(es_parts)
    demand = ctrl.split * es[cm.src]
    if cm.ev_phase_e.numel():
        g = torch.zeros(cm.E, dtype=es.dtype, device=es.device).index_add(0, cm.ev_phase_e, ctrl.green[cm.ev_phase_p]).clamp(max=1.0)
        parts = []
        for (ev_idx, local), sig, q in zip(sig_idx, sig_tabs, qs):
            if ev_idx.numel() == 0:
                continue
            capv = (g[ev_idx] * cm.cap_step[cm.src[ev_idx]])[:, None]
            sv = ctrl.split[ev_idx][:, None] * sig[local]
            parts.append((ev_idx, (q[local] * torch.minimum(sv, capv)).sum(-1)))
        if parts:
            idx = torch.cat([p[0] for p in parts])
            val = torch.cat([p[1] for p in parts])
            demand = demand.index_put((idx,), val)
    D = torch.zeros(cm.M, dtype=es.dtype, device=es.device).index_add(0, cm.dst, demand)
    rho_parts = []
    for b, q in zip(cm.buckets, qs):
        sl = slice(b.start, b.stop)
        k = torch.arange(b.size, device=q.device, dtype=q.dtype)
        R = torch.minimum(cm.cap_step[sl][:, None].clamp(max=1e12), cm.storage[sl][:, None].clamp(max=1e12) - k[None, :]).clamp(min=0)
        Dj = D[sl][:, None]
        ratio = torch.where(Dj > 0, R / torch.maximum(Dj, R).clamp(min=1e-30), torch.ones_like(R))  # min(1, R/D), finite gradients
        rho = (q * ratio).sum(-1)
        rho_parts.append(torch.where(cm.is_link[sl], rho, torch.ones_like(rho)))
    rho = torch.cat(rho_parts)
    return demand * rho[cm.dst], es, sig_tabs


def _log(x: torch.Tensor) -> torch.Tensor:
    """log clamped at 1e-30: exact zeros stay (numerically) zero and never make NaNs."""
    return torch.log(x.clamp(min=1e-30))


def location_rates(cm: CompiledModel, flows: torch.Tensor, es: torch.Tensor):
    """Per location: accepted share of the sending flow, and expected inflow."""
    out_m = torch.zeros(cm.M, dtype=flows.dtype, device=flows.device).index_add(0, cm.src, flows)
    in_m = torch.zeros(cm.M, dtype=flows.dtype, device=flows.device).index_add(0, cm.dst, flows)
    scale = torch.where(es > 0, out_m / es.clamp(min=1e-30), torch.zeros_like(es)).clamp(max=1.0)
    return scale, in_m


def own_kernels(b, a: torch.Tensor, sig: torch.Tensor, scale: torch.Tensor, inflow: torch.Tensor):
    """The two stochastic matrices of one bucket's step: thinning B and arrivals A.

    ``B[k, s] = Binom(s; k, 1 - p_k)`` keeps ``s`` of ``k`` (``p_k`` = delta(k)/k);
    ``A[s, k'] = Binom(k' - s; K - s, p_in)`` fills free slots.  Also returns the
    survivors' distribution ``a B``.
    """
    S = b.size
    k = torch.arange(S, device=a.device, dtype=a.dtype)
    p = (sig * scale[:, None] / k.clamp(min=1)[None, :]).clamp(0.0, 1.0)  # [n, S] leave prob given k
    kk, ss = k[None, :, None], k[None, None, :]
    B = torch.exp(b.log_binom_thin[None] + ss * _log(1 - p)[:, :, None] + (kk - ss).clamp(min=0) * _log(p)[:, :, None])
    surv = torch.bmm(a[:, None, :], B)[:, 0, :]
    Kf = b.K.to(a.dtype)
    free_k = (Kf[:, None] - k[None, :]).clamp(min=0)
    free = (free_k * surv).sum(-1)
    pin = (inflow / free.clamp(min=1e-30)).clamp(0.0, 1.0)
    j = (k[None, None, :] - k[None, :, None]).clamp(min=0)  # k' - s
    A = torch.exp(b.log_binom_arrive + j * _log(pin)[:, None, None] + (free_k[:, :, None] - j).clamp(min=0) * _log(1 - pin)[:, None, None])
    return B, A, surv


def propagate(cm: CompiledModel, alphas: list[torch.Tensor], flows: torch.Tensor, es: torch.Tensor, sig_tabs) -> list[torch.Tensor]:
    """Apply every location's projected kernel to its forward marginal."""
    scale, in_m = location_rates(cm, flows, es)
    new = []
    for b, a, sig in zip(cm.buckets, alphas, sig_tabs):
        sl = slice(b.start, b.stop)
        _, A, surv = own_kernels(b, a, sig, scale[sl], in_m[sl])
        nxt = torch.bmm(surv[:, None, :], A)[:, 0, :]
        new.append(nxt / nxt.sum(-1, keepdim=True).clamp(min=1e-30))
    return new


def propagate_transposed(cm: CompiledModel, alphas, flows, es, sig_tabs, beta_next):
    """Each location's projected kernel applied backwards: (B A) beta."""
    scale, in_m = location_rates(cm, flows, es)
    res = []
    for b, a, sig, bn in zip(cm.buckets, alphas, sig_tabs, beta_next):
        sl = slice(b.start, b.stop)
        B, A, _ = own_kernels(b, a, sig, scale[sl], in_m[sl])
        res.append(torch.bmm(B, torch.bmm(A, bn[:, :, None]))[:, :, 0])
    return res


def means(cm: CompiledModel, alphas: list[torch.Tensor]) -> torch.Tensor:
    return torch.cat([(a * torch.arange(b.size, device=a.device, dtype=a.dtype)).sum(-1) for b, a in zip(cm.buckets, alphas)])


def initial_marginals(cm: CompiledModel) -> list[torch.Tensor]:
    out = []
    for b in cm.buckets:
        x = cm.x0[b.start:b.stop].round().long().clamp(max=b.size - 1)
        a = torch.zeros(b.stop - b.start, b.size, dtype=cm.dtype, device=cm.device)
        a[torch.arange(len(x), device=cm.device), x] = 1.0
        out.append(a)
    return out


def signal_event_index(cm: CompiledModel):
    """Per bucket: (signalized event ids whose source lies in it, local source rows)."""
    sig = torch.nonzero(cm.signal_event).flatten()
    res = []
    for b in cm.buckets:
        s = cm.src[sig]
        m = (s >= b.start) & (s < b.stop)
        res.append((sig[m], s[m] - b.start))
    return res

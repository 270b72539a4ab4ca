"""The exact per-step dynamics of the DEDP for full integer states (shared by the
exact oracle :mod:`dedp_sumo.simulate.exact` and the sampler
:mod:`dedp_sumo.simulate.sampler`).

For a state ``x`` (counts per location, flat order) and controls ``c`` one step is:

1. sending ``sigma_m(x_m)``: ``min(x_m p_ff[m], cap_step[m])`` on a link,
   ``x_m p_dep`` at a facility (``p_dep = c.dep_prob[d]`` for its departure control,
   0 without one);
2. demand ``d_v = split_v sigma_src(v)``; for a signalized event
   ``min(split_v sigma_src, g_v split_v x_src p_ff[src], g_v sig_cap_v)`` (a free-flowing
   vehicle leaves only if it reaches the stop line while it is green, a queue at the
   green's flow) with ``g_v`` the summed green share of
   the phases serving ``v`` (capped at 1) and ``sig_cap_v`` its lanes' share of
   ``cap_step[src]`` (``compiled.lane_shares``);
3. ``D_j = sum_{v -> j} d_v``; ``rho_j = min(1, R_j(x_j) / D_j)`` on links with
   ``R_j(y) = clamp(min(cap_step_j, storage_j - y), 0)``; 1 at facilities and where
   ``D_j = 0``;
4. ``F_v = d_v rho_dst(v)``, ``out_m = sum_{v from m} F_v``; each of the ``x_m``
   individuals leaves independently with probability ``pi_m = min(1, out_m / x_m)`` and a
   leaver takes ``v`` with probability ``F_v / out_m``: per individual, event ``v`` has
   probability ``q_v = F_v / max(x_m, out_m)`` and staying ``1 - pi_m``, so the leavers
   per event are multinomial;
5. arrivals add up at their destinations.  No count may exceed ``K_m``: while some
   location ``j`` would exceed it, the lowest such ``j`` (flat order) sends back
   ``excess`` of its arrivals, chosen uniformly at random among them, to their sources
   (they stay where they were).  This is repeated until no location exceeds its bound;
   it always ends (each round turns moves back into stays, and ``x`` itself is valid)
   and the staying population of a location never exceeds its bound, so the excess is
   never larger than the arrivals.

The EP kernel (:mod:`dedp_sumo.inference.kernel`) is the mean-field / EP projection of
exactly these dynamics.

Also here: helpers to treat *open-loop* controls (a callable ``t -> StepControls``)
as policies, and :class:`OpenLoopTable`, a differentiable open-loop policy whose
departure probabilities, splits and green shares are per-interval tables (the exact
oracle stays small with it, because cumulative departures need not be part of the
state).
"""
from __future__ import annotations

import inspect
from dataclasses import dataclass
from typing import Callable

import torch
from torch import nn

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.inference.kernel import StepControls

#: finite stand-in for an infinite capacity/storage (keeps gradients free of inf/inf)
BIG = 1e12

OpenLoop = Callable[[int], StepControls]


# --------------------------------------------------------------------------- controls
def batch_controls(ctrl: StepControls) -> StepControls:
    """Controls with a leading batch axis (size 1 when they are shared by all states)."""
    return ctrl.map(lambda v: v if v.dim() == 2 else v.unsqueeze(0))


def stack_controls(ctrls: list[StepControls]) -> StepControls:
    """Stack per-state (or per-run) controls into one batched :class:`StepControls`."""
    fields = ("dep_prob", "split", "green", "cycle_scale", "offset_shift")
    return StepControls(*(None if getattr(ctrls[0], k) is None else torch.stack([getattr(c, k) for c in ctrls]) for k in fields))


def _positional_arity(fn) -> int | None:
    target = fn.forward if isinstance(fn, nn.Module) else fn
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):
        return None
    n = 0
    for p in sig.parameters.values():
        if p.kind == p.VAR_POSITIONAL:
            return None
        if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty:
            n += 1
    return n


def open_loop_of(policy, open_loop: bool | None = None) -> OpenLoop | None:
    """The open-loop control function behind ``policy``, or None if it is closed loop.

    ``policy`` is either a policy ``(t, mean_flat, departed) -> StepControls`` or an
    open-loop callable ``t -> StepControls``.  ``open_loop=None`` decides by the
    callable: an :class:`OpenLoopPolicy` adapter or a callable with exactly one
    required positional argument is open loop.  ``open_loop=True`` with a 3-argument
    policy treats it as open loop (it is then called as ``policy(t, None, None)``,
    which the policy must accept).
    """
    inner = getattr(policy, "open_loop_fn", None)
    if inner is not None:
        return inner
    arity = _positional_arity(policy)
    if open_loop is None:
        open_loop = arity == 1
    if not open_loop:
        return None
    if arity == 1:
        return policy
    return lambda t: policy(t, None, None)


class OpenLoopPolicy:
    """Adapts an open-loop control function ``t -> StepControls`` to the policy
    signature ``(t, mean, departed)`` used by :mod:`dedp_sumo.inference.ep`."""

    def __init__(self, fn: OpenLoop):
        self.open_loop_fn = fn

    def begin_pass(self) -> None:
        hook = getattr(self.open_loop_fn, "begin_pass", None)
        if hook is not None:
            hook()

    def __call__(self, t: int, mean=None, departed=None) -> StepControls:
        return self.open_loop_fn(t)


def as_policy(fn: OpenLoop) -> OpenLoopPolicy:
    """``policy = as_policy(open_loop)`` for ``ep.forward_messages`` / ``ep.ep_value``."""
    return OpenLoopPolicy(fn)


class OpenLoopTable(nn.Module):
    """An open-loop table policy ``t -> StepControls``.

    Departure probabilities per step are ``sigmoid(logit(p0) + dep[d, t // interval])``
    (``p0``: ``dep_prob``, a float, a ``[n_dep]`` or an ``[n_dep, n_intervals]``
    tensor); splits and green shares use the same parameterisation as
    :class:`dedp_sumo.optim.policies.TablePolicy` (``div``, ``sig`` logit offsets on the
    ControlMap's base logits).  All offsets start at zero; those of controls not in
    ``cmap.controls`` are frozen.
    """

    def __init__(self, cmap, dep_prob=0.2):
        super().__init__()
        self.cmap = cmap
        cm = cmap.cm
        n_dep = cmap.base_dep_logit.shape[0]
        n_int = cmap.n_intervals("departures")
        p0 = torch.as_tensor(dep_prob, dtype=cm.dtype, device=cm.device)
        if p0.dim() == 0:
            p0 = p0.expand(n_dep)
        if p0.dim() == 1:
            p0 = p0[:, None].expand(n_dep, n_int)
        p0 = p0.clamp(1e-6, 1 - 1e-6)
        self.register_buffer("base_dep", (torch.log(p0) - torch.log1p(-p0)).clone())
        z = lambda rows, n: nn.Parameter(torch.zeros(rows, n, dtype=cm.dtype, device=cm.device))
        self.dep = z(n_dep, n_int)
        self.div = z(cmap.base_div_logit.shape[0], cmap.n_intervals("routes"))
        self.sig = z(cmap.base_sig_logit.shape[0], cmap.n_intervals("signals"))
        for name, kind in (("dep", "departures"), ("div", "routes"), ("sig", "signals")):
            getattr(self, name).requires_grad_(kind in cmap.controls)

    def forward(self, t: int) -> StepControls:
        c = self.cmap
        d = torch.sigmoid(self.base_dep[:, t // c.dep_interval] + self.dep[:, t // c.dep_interval])
        v = c.base_div_logit + self.div[:, t // c.route_interval] if self.div.numel() else c.base_div_logit
        s = c.base_sig_logit + self.sig[:, t // c.signal_interval] if self.sig.numel() else c.base_sig_logit
        return c.to_controls(d, v, s)


# --------------------------------------------------------------------------- rates
@dataclass
class Rates:
    """Per state (batch row): flows and per-individual move probabilities."""

    F: torch.Tensor  # [B, E] expected events
    q: torch.Tensor  # [B, E] probability that one individual at src takes the event
    pi: torch.Tensor  # [B, M] probability that one individual leaves its location
    out: torch.Tensor  # [B, M] expected leavers


def event_rates(cm: CompiledModel, dep_of_loc: torch.Tensor, x: torch.Tensor, ctrl: StepControls) -> Rates:
    """Steps 1-4 of the dynamics for a batch of states ``x`` [B, M] (differentiable in
    the controls).  ``ctrl`` is shared ([n]) or per state ([B, n]); ``dep_of_loc`` is
    ``Engine.dep_of_loc`` (``n_dep`` meaning no departure control)."""
    c = batch_controls(ctrl)
    x = x.to(c.split.dtype)
    B = x.shape[0]
    dep = c.dep_prob.clamp(0.0, 1.0)
    p_full = torch.cat([dep, dep.new_zeros(dep.shape[0], 1)], dim=1)
    p_dep = p_full[:, dep_of_loc]  # [B', M]
    cap = cm.cap_step.clamp(max=BIG).to(x.dtype)
    sto = cm.storage.clamp(max=BIG).to(x.dtype)
    sigma = torch.where(cm.is_link, torch.minimum(x * cm.p_ff.to(x.dtype), cap), x * p_dep)
    d = c.split * sigma[:, cm.src]
    if cm.ev_phase_e.numel():
        g = torch.zeros(c.green.shape[0], cm.E, dtype=x.dtype, device=x.device)
        g = g.index_add(1, cm.ev_phase_e, c.green[:, cm.ev_phase_p]).clamp(max=1.0)
        at_line = g * c.split * (x * cm.p_ff.to(x.dtype))[:, cm.src]
        d = torch.where(cm.signal_event, torch.minimum(torch.minimum(d, at_line), g * cm.sig_cap.to(x.dtype)), d)
    d = d.expand(B, cm.E)
    D = torch.zeros(B, cm.M, dtype=x.dtype, device=x.device).index_add(1, cm.dst, d)
    R = torch.minimum(cap, sto - x).clamp(min=0)
    ratio = torch.where(D > 0, R / torch.maximum(D, R).clamp(min=1e-30), torch.ones_like(R))
    rho = torch.where(cm.is_link, ratio, torch.ones_like(ratio))
    F = d * rho[:, cm.dst]
    out = torch.zeros(B, cm.M, dtype=x.dtype, device=x.device).index_add(1, cm.src, F)
    denom = torch.maximum(x, out)
    q = torch.where(denom[:, cm.src] > 0, F / denom[:, cm.src].clamp(min=1e-30), torch.zeros_like(F))
    pi = torch.where(x > 0, (out / x.clamp(min=1e-30)).clamp(max=1.0), torch.zeros_like(x))
    return Rates(F=F, q=q, pi=pi, out=out)


def move_counts(cm: CompiledModel, n: torch.Tensor):
    """Leavers and arrivals per location [B, M] for event counts ``n`` [B, E]."""
    z = torch.zeros(n.shape[0], cm.M, dtype=n.dtype, device=n.device)
    return z.index_add(1, cm.src, n), z.index_add(1, cm.dst, n)


def transition_log_prob(cm: CompiledModel, dep_of_loc: torch.Tensor, x: torch.Tensor, ctrl: StepControls,
                        proposed: torch.Tensor, impl: str | None = None) -> torch.Tensor:
    """log P(proposed event counts | x, controls) [B], differentiable in the controls.

    ``proposed`` are the multinomial draws of step 4 *before* the bound-K resolution
    of step 5 (whose probabilities do not depend on the controls), i.e. the
    ``proposed`` field of :meth:`dedp_sumo.simulate.sampler.Sampler.step`.  This is the
    score-function (REINFORCE) log-likelihood.

    ``impl``: "torch" (this expression, any device), "fused" (numba, CPU: one call
    forward and a hand-written reverse sweep, :mod:`dedp_sumo.simulate.fast_log_prob`;
    gradients in the controls only) or None: ``$DEDP_SUMO_SAMPLER`` (else torch) when
    neither ``x`` nor ``proposed`` needs a gradient.
    """
    from dedp_sumo.simulate.fast_model import resolve_impl

    if impl is None and (x.requires_grad or proposed.requires_grad):
        impl = "torch"
    if resolve_impl(impl, x.device, "transition_log_prob") == "fused":
        from dedp_sumo.simulate.fast_log_prob import transition_log_prob_fused

        return transition_log_prob_fused(cm, dep_of_loc, x, ctrl, proposed)
    r = event_rates(cm, dep_of_loc, x, ctrl)
    x = x.to(r.q.dtype)
    n = proposed.to(r.q.dtype)
    leave, _ = move_counts(cm, n)
    stay = x - leave
    lg = lambda v: torch.lgamma(v + 1)
    coef = lg(x).sum(-1) - lg(n).sum(-1) - lg(stay).sum(-1)
    tiny = torch.finfo(r.q.dtype).tiny
    lq = torch.where(n > 0, n * torch.log(r.q.clamp(min=tiny)), torch.zeros_like(n))
    ls = torch.where(stay > 0, stay * torch.log((1 - r.pi).clamp(min=tiny)), torch.zeros_like(stay))
    return coef + lq.sum(-1) + ls.sum(-1)

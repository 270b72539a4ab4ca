"""The projected marginal kernel: one step of every location's count distribution.

Each location evolves in the average effect of all the others (the paper's
projected marginal kernel).  One step of ``dt`` seconds allows many events per
location and stays a proper distribution by construction:

* **sending**: a link with ``k`` vehicles sends ``sigma(k) = min(k p_ff, Q dt)`` in
  expectation (free-flow exit probability, capped by capacity); a facility sends
  ``k p`` with its departure probability ``p = 1 - exp(-c dt)`` (rate ``c``);
* **event demand**: ``d_v = s_v E[sigma(X_src)]`` with the split ``s_v``; for a
  signalized movement ``E[min(s_v sigma(X_src), g_v s_v X_src p_ff, g_v l_v Q dt)]``
  with the green share ``g_v`` of the step and the movement's share ``l_v`` of the
  link's lanes (``compiled.lane_shares``): a queue discharges the green's flow, and a
  free-flowing vehicle leaves only if it reaches the stop line while it is green;
* **receiving (spillback)**: a link with ``y`` vehicles accepts at most
  ``R(y) = min(Q dt, N - y)``; a movement's demand is scaled by
  ``E[min(1, R(Y) / D)]`` with the total demand ``D`` on the link, conditioned on the
  sender's own count;
* **own update**: departures given ``k`` are Binomial(k, delta(k)/k) with delta(k)
  the accepted flow given the own count; arrivals are Binomial(K - s, p_in) on the free
  slots left by the ``s`` survivors, with ``p_in`` matching the expected inflow.  Both
  factors are stochastic matrices, so no probability is ever clipped away and the
  count never exceeds its bound ``K``.

Every expectation is over the marginals (never a rate evaluated at the mean count).
In mean field the neighbours are seen through their forward marginals.  In EP
(:func:`event_tilts`, ``../shared/design/ep-notes.md`` section 2) each side of an event
is weighted by its backward message one count away: a sender by ``b(k - 1) / Z``
("can send one"), a receiver by ``b(y + 1) / Z`` ("can receive one"), with
``Z = sum_k a(k) b(k)``.  The sender's own departures carry its weight too, so what it
loses is exactly what its receivers gain.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import torch

from dedp_sumo.inference.compiled import CompiledModel


@dataclass
class StepControls:
    """The actions at one step, already mapped to event-rate coefficients."""

    #: [n_departures] probability that one individual leaves in the step; None when
    #: ``planned`` gives the departures as a schedule instead (see :meth:`released`)
    dep_prob: torch.Tensor | None
    split: torch.Tensor  # [E] share of the source's sending flow per event
    green: torch.Tensor  # [P] green share of the cycle per green phase
    #: with cycle timing (inference/signal_timing.py) only: [n_signals] factor on each
    #: program's green time (its cycle changes by the same green time) and seconds
    #: added to its offset; None: the program's own
    cycle_scale: torch.Tensor | None = None
    offset_shift: torch.Tensor | None = None
    #: [n_departures] cumulative planned departures by the end of the step, when the
    #: departures follow a schedule: the step's rate then depends on its state, so the
    #: EP engine computes it inside its compiled step
    planned: torch.Tensor | None = None

    def map(self, fn) -> "StepControls":
        """``fn`` applied to every control that is set."""
        return StepControls(*(None if v is None else fn(v) for v in
                              (self.dep_prob, self.split, self.green, self.cycle_scale, self.offset_shift, self.planned)))

    def released(self, present: torch.Tensor, departed: torch.Tensor) -> "StepControls":
        """These controls with ``dep_prob`` set: from ``planned`` by the release rule
        (:func:`backlog_fraction`) for the people ``present`` at the departure
        facilities and the departures made so far."""
        if self.dep_prob is not None or self.planned is None:
            return self
        return replace(self, dep_prob=backlog_fraction(self.planned, present, departed))


def backlog_fraction(planned: torch.Tensor, present: torch.Tensor, departed: torch.Tensor) -> torch.Tensor:
    """The schedule's release rule, as SUMO releases a schedule: the planned departures
    due by now and not yet made leave, as far as people are there, so the share of
    those present that leaves is ``min(1, (planned - departed) / present)`` (0 where
    nobody is)."""
    due = planned - departed
    return torch.where(present > 1e-9, due / present.clamp(min=1e-9), torch.zeros_like(due)).clamp(0.0, 1.0)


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


@dataclass
class EventIndex:
    """Per bucket, the events whose source lies in it (precomputed once per model)."""

    events: list[torch.Tensor]  # per bucket: event ids
    local: list[torch.Tensor]  # per bucket: source row within the bucket
    signal: list[torch.Tensor]  # per bucket: bool, signalised
    to_link: list[torch.Tensor]  # per bucket: positions (within the bucket's events) whose target is a link
    receive: torch.Tensor  # [M, S_link] receiving capacity R(y) of every location at count y
    link_size: int
    #: binomial buckets' support size -> (grid counts [G], hat-function weights [G, S]):
    #: their acceptance given the own count is evaluated on G counts and interpolated
    accept_grid: dict[int, tuple[torch.Tensor, torch.Tensor]]
    #: links only (for :func:`acceptance_tables`): flat positions, a location's row
    #: among them (-1 off links), and each link's R(y), capacity C and storage N
    link_rows: torch.Tensor
    link_row: torch.Tensor
    receive_links: torch.Tensor
    link_cap: torch.Tensor
    link_storage: torch.Tensor
    #: "prefix" (O(1) lookups in prefix sums) or "dense" (the ratio summed over every
    #: receiver count: the reference the prefix form is tested against)
    accept_impl: str = "prefix"


#: own counts at which a binomial bucket's acceptance is evaluated (then interpolated):
#: acceptance is a smooth average over the receiver's count, while binomial buckets
#: have up to hundreds of states
ACCEPT_GRID = 16


def _hat_interpolation(S: int, G: int, device, dtype) -> tuple[torch.Tensor, torch.Tensor]:
    grid = torch.linspace(0, S - 1, G, device=device, dtype=torch.float64).round().long().unique()
    k = torch.arange(S, device=device, dtype=torch.float64)
    g = grid.to(torch.float64)
    hi = torch.searchsorted(g, k).clamp(1, len(g) - 1)
    w_hi = ((k - g[hi - 1]) / (g[hi] - g[hi - 1])).clamp(0, 1)
    W = torch.zeros(len(g), S, dtype=torch.float64, device=device)
    W[hi - 1, torch.arange(S)] += 1 - w_hi
    W[hi, torch.arange(S)] += w_hi
    return grid, W.to(dtype)


def event_index(cm: CompiledModel) -> EventIndex:
    evs, locs, sigs, tol = [], [], [], []
    for b in cm.buckets:
        ev = torch.nonzero((cm.src >= b.start) & (cm.src < b.stop)).flatten()
        evs.append(ev)
        locs.append(cm.src[ev] - b.start)
        sigs.append(cm.signal_event[ev])
        tol.append(torch.nonzero(cm.is_link[cm.dst[ev]]).flatten())
    link_buckets = [b.size for b in cm.buckets if bool(cm.is_link[b.start:b.stop].any())]
    S = max(link_buckets) if link_buckets else 1
    y = torch.arange(S, device=cm.device, dtype=cm.dtype)
    R = torch.minimum(cm.cap_step.clamp(max=1e12)[:, None], cm.storage.clamp(max=1e12)[:, None] - y[None, :]).clamp(min=0)
    grids = {b.size: _hat_interpolation(b.size, ACCEPT_GRID, cm.device, cm.dtype)
             for b in cm.buckets if b.family == "binomial" and b.size > ACCEPT_GRID}
    rows = torch.nonzero(cm.is_link).flatten()
    row_of = torch.full((cm.M,), -1, dtype=torch.long, device=cm.device)
    row_of[rows] = torch.arange(len(rows), device=cm.device)
    return EventIndex(evs, locs, sigs, tol, R, S, grids, rows, row_of, R[rows],
                      cm.cap_step.clamp(max=1e12)[rows], cm.storage.clamp(max=1e12)[rows])


def acceptance_tables(cm: CompiledModel, qs: list[torch.Tensor], ix: "EventIndex"):
    """Per link j the prefix sums that make ``E_q[min(1, R_j(Y) / x)]`` an O(1) lookup.

    With ``R(y) = min(C, N - y)^+`` and ``x > 0``, ``min(1, R(y) / x) = 1`` exactly when
    ``C >= x`` and ``y <= N - x``, and ``R(y) / x`` above that count, so

        E[min(1, R(Y) / x)] = P(Y <= y*) + sum_{y > y*} q(y) R(y) / x,
        y* = floor(N - x)  (-1 if C < x)

    The same value as summing the ratio over every count y (and, the function being
    continuous in x, the same derivative almost everywhere), at O(S) per link instead
    of O(S) per (event, own count).  The tail is a suffix sum of terms each below x,
    so it keeps its relative precision however small x is (a difference of prefix
    sums would not).  Rows are the links in ``ix.link_rows``; column i holds
    ``P(Y < i)`` and ``sum_{y >= i} q(y) R(y)``, i = 0..S."""
    S = ix.link_size
    Q = torch.cat([torch.nn.functional.pad(q, (0, S - b.size)) if b.size <= S else q[:, :S]
                   for b, q in zip(cm.buckets, qs)])[ix.link_rows]  # [L, S]
    z = Q.new_zeros(Q.shape[0], 1)
    F = torch.cat([z, torch.cumsum(Q, -1)], -1)  # [L, S + 1]
    T = torch.cat([torch.flip(torch.cumsum(torch.flip(Q * ix.receive_links, (-1,)), -1), (-1,)), z], -1)
    return F, T


def acceptance(cm: CompiledModel, tables, ix: "EventIndex", j: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    """``E_q[min(1, R_j(Y) / x)]`` for links ``j`` [e] and demands ``x`` [e, G] (total mass where x <= 0)."""
    F, T = tables
    S1 = ix.link_size + 1
    r = ix.link_row[j][:, None]  # [e, 1] row of each target link in the tables
    xp = x.clamp(min=1e-30)
    with torch.no_grad():
        C, N = ix.link_cap[r], ix.link_storage[r]
        ystar = torch.where(C >= xp, torch.floor(N - xp), torch.full_like(xp, -1.0)).clamp(-1, S1 - 2)
        flat = r * S1 + (ystar + 1).long()
        last = r * S1 + (S1 - 1)
    Ff, Tf = F.reshape(-1), T.reshape(-1)
    rho = Ff[flat] + Tf[flat] / xp
    return torch.where(x > 0, rho, Ff[last].expand_as(rho))


def event_tilts(cm: CompiledModel, alphas: list[torch.Tensor], betas: list[torch.Tensor]):
    """EP's event-shifted weights per bucket: (send [n, S], receive [n, S]), with
    ``send(k) = b(k - 1) / Z`` and ``receive(y) = b(y + 1) / Z`` for the backward
    message ``b = beta_{t+1}`` and ``Z = sum_k a(k) b(k)``.  At the top count ``K`` the
    receiving weight keeps ``b(K)`` (no state above it).  All ones when b is constant."""
    out = []
    for bk, a, be in zip(cm.buckets, alphas, betas):
        # normalise beta per location first so a * b cannot underflow
        w = be / be.amax(-1, keepdim=True).clamp(min=1e-30)
        z = (a * w).sum(-1, keepdim=True)
        ok = z > 1e-12
        z = z.clamp(min=1e-12)
        k = torch.arange(bk.size, device=a.device)
        up = torch.minimum(k[None, :] + 1, bk.K[:, None]).expand(a.shape[0], bk.size)
        down = torch.cat([w[:, :1], w[:, :-1]], -1)
        one = torch.ones_like(w)
        out.append((torch.where(ok, down / z, one), torch.where(ok, w.gather(1, up) / z, one)))
    return out


def event_flows(cm: CompiledModel, qs: list[torch.Tensor], ctrl: StepControls, dep_of_loc: torch.Tensor, ix: EventIndex,
                tilts=None):
    """Expected events in one step from the forward marginals ``qs`` (and, in EP,
    the event-shifted weights ``tilts`` of :func:`event_tilts`).

    The acceptance of a movement into link j is conditioned on the sender's own count
    k: ``rho_v(k) = E_q[min(1, R_j(Y) / (D_j - d_v + d_v(k)))]``, so a lone sender
    feels exactly the congestion it causes.  Returns (flows [E], and per bucket the
    expected departures given the own count, [n, S]); the flows are the departures
    weighted by the senders' marginals, so population is conserved.
    """
    p_dep = departure_probability(cm, ctrl.dep_prob, dep_of_loc)
    dev, dt = qs[0].device, qs[0].dtype
    g = None
    if cm.ev_phase_e.numel():
        g = torch.zeros(cm.E, dtype=dt, device=dev).index_add(0, cm.ev_phase_e, ctrl.green[cm.ev_phase_p]).clamp(max=1.0)
    dem = torch.zeros(cm.E, dtype=dt, device=dev)
    tabs = []
    for b, q, ev, loc, sg in zip(cm.buckets, qs, ix.events, ix.local, ix.signal):
        k = torch.arange(b.size, device=dev, dtype=dt)
        d = ctrl.split[ev][:, None] * _sending(cm, b, k, p_dep)[loc]  # [e, S] demand given own count
        if g is not None:
            gv = g[ev][:, None]
            at_line = gv * ctrl.split[ev][:, None] * k[None, :] * cm.p_ff[b.start:b.stop][loc][:, None]
            d = torch.where(sg[:, None], torch.minimum(torch.minimum(d, at_line), gv * cm.sig_cap[ev][:, None]), d)
        tabs.append(d)
        qd = q if tilts is None else q * tilts[len(tabs) - 1][0]  # the sender as "can send one"
        dem = dem.index_put((ev,), (qd[loc] * d).sum(-1))
    D = torch.zeros(cm.M, dtype=dt, device=dev).index_add(0, cm.dst, dem)
    # receivers as "can receive one": unnormalised views whose mass is the notes' I_m
    qr = qs if tilts is None else [q * r for q, (_, r) in zip(qs, tilts)]
    recv_mass = None if tilts is None else torch.cat([q.sum(-1) for q in qr])
    accept = acceptance_tables(cm, qr, ix) if ix.accept_impl == "prefix" else None
    Q = None
    if accept is None:
        S = ix.link_size
        Q = torch.cat([torch.nn.functional.pad(q, (0, S - b.size)) if b.size <= S else q[:, :S] for b, q in zip(cm.buckets, qr)])
    flows = torch.zeros(cm.E, dtype=dt, device=dev)
    leave = []
    for i, (b, q, ev, loc, tl, d) in enumerate(zip(cm.buckets, qs, ix.events, ix.local, ix.to_link, tabs)):
        acc = d
        if tl.numel():
            e, j = ev[tl], cm.dst[ev[tl]]
            interp = ix.accept_grid.get(b.size) if b.family == "binomial" else None
            d_tl = d[tl] if interp is None else d[tl][:, interp[0]]  # [e', S or G]
            dv = (D[j] - dem[e])[:, None] + d_tl
            if accept is None:
                R = ix.receive[j][:, None, :]
                ratio = torch.where(dv[:, :, None] > 0, R / torch.maximum(dv[:, :, None], R).clamp(min=1e-30), torch.ones_like(R))
                rho = (Q[j][:, None, :] * ratio).sum(-1)
            else:
                rho = acceptance(cm, accept, ix, j, dv)
            if interp is not None:
                rho = rho @ interp[1]
            acc = d.index_put((tl,), d[tl] * rho)
        if tilts is not None:
            # a receiver without a receiving limit (a facility) still weighs the event
            # by its "can receive one" mass I_j (a link's acceptance view carries it)
            # (no Python branch on the mask: it would break the compiled graph)
            fac = ~cm.is_link[cm.dst[ev]]
            acc = torch.where(fac[:, None], acc * recv_mass[cm.dst[ev]][:, None], acc)
            # the sender's own departures carry its send weight (its loss is then the
            # receivers' gain), capped so that no more than k of k leave
            k = torch.arange(b.size, device=dev, dtype=dt)
            raw = torch.zeros(b.stop - b.start, b.size, dtype=dt, device=dev).index_add(0, loc, acc)
            f = torch.minimum(tilts[i][0], k[None, :] / raw.clamp(min=1e-30))
            acc = acc * f[loc]
        flows = flows.index_put((ev,), (q[loc] * acc).sum(-1))
        leave.append(torch.zeros(b.stop - b.start, b.size, dtype=dt, device=dev).index_add(0, loc, acc))
    return flows, leave


def _log(x: torch.Tensor) -> torch.Tensor:
    """log clamped at 1e-30: exact zeros stay (numerically) zero and never make NaNs."""
    return torch.log(x.clamp(min=1e-30))


def inflows(cm: CompiledModel, flows: torch.Tensor) -> torch.Tensor:
    return torch.zeros(cm.M, dtype=flows.dtype, device=flows.device).index_add(0, cm.dst, flows)


def own_kernels(b, a: torch.Tensor, leave: torch.Tensor, inflow: torch.Tensor):
    """The two stochastic matrices of one bucket's step: thinning B and arrivals A.

    ``B[k, s] = Binom(s; k, 1 - p_k)`` keeps ``s`` of ``k`` (``p_k`` = expected
    departures given k, over k); ``A[s, k'] = Binom(k' - s; K - s, p_in)`` fills free
    slots.  Also returns the survivors' distribution ``a B``.
    """
    S = b.size
    k = torch.arange(S, device=a.device, dtype=a.dtype)
    p = (leave / k.clamp(min=1)[None, :]).clamp(0.0, 1.0)  # [n, S] leave prob given k
    B = torch.exp(b.log_binom_thin[None] + k[None, None, :] * _log(1 - p)[:, :, None] + b.departing[None] * _log(p)[:, :, None])
    surv = torch.bmm(a[:, None, :], B)[:, 0, :]
    Kf = b.K.to(a.dtype)
    free_k = (Kf[:, None] - k[None, :]).clamp(min=0)
    free = (free_k * surv).sum(-1)
    pin = inflow / torch.maximum(free, inflow).clamp(min=1e-30)  # min(1, inflow/free), finite gradients
    j = b.arriving[None]  # k' - s
    A = torch.exp(b.log_binom_arrive + j * _log(pin)[:, None, None] + (free_k[:, :, None] - j).clamp(min=0) * _log(1 - pin)[:, None, None])
    return B, A, surv


def _binomial_step(b, a: torch.Tensor, leave: torch.Tensor, inflow: torch.Tensor):
    """Binomial bucket: the mean after thinning and arrivals, and E[X' | X = k].

    Same arrival law as the exact kernel: the survivors' free slots fill with
    probability ``p_in = min(1, inflow / E[free])``."""
    k = torch.arange(b.size, device=a.device, dtype=a.dtype)
    Kf = b.K.to(a.dtype)
    kept = (k[None, :] - leave).clamp(min=0)  # [n, S] survivors given k
    surv = (a * kept).sum(-1)
    free = (Kf - surv).clamp(min=0)
    pin = inflow / torch.maximum(free, inflow).clamp(min=1e-30)
    return surv + free * pin, kept + (Kf[:, None] - kept) * pin[:, None]


def _binomial_pmf(b, mean: torch.Tensor) -> torch.Tensor:
    Kf = b.K.to(mean.dtype)
    th = (mean / Kf.clamp(min=1)).clamp(0.0, 1.0)[:, None]
    k = torch.arange(b.size, device=mean.device, dtype=mean.dtype)[None, :]
    return torch.exp(b.log_binom_K + k * _log(th) + (Kf[:, None] - k).clamp(min=0) * _log(1 - th))


def propagate(cm: CompiledModel, alphas: list[torch.Tensor], flows: torch.Tensor, leave) -> list[torch.Tensor]:
    """Apply every location's projected kernel to its forward marginal."""
    in_m = inflows(cm, flows)
    new = []
    for b, a, lv in zip(cm.buckets, alphas, leave):
        if b.family == "binomial":
            nxt = _binomial_pmf(b, _binomial_step(b, a, lv, in_m[b.start:b.stop])[0])
        else:
            _, A, surv = own_kernels(b, a, lv, in_m[b.start:b.stop])
            nxt = torch.bmm(surv[:, None, :], A)[:, 0, :]
        new.append(nxt / nxt.sum(-1, keepdim=True).clamp(min=1e-30))
    return new


def propagate_transposed(cm: CompiledModel, alphas, flows, leave, beta_next):
    """Each location's projected kernel applied backwards: (B A) beta.

    Binomial buckets take ``E[beta(X') | X = k]`` as beta at ``E[X' | X = k]``
    (linear interpolation on the grid): exact while beta is affine in the count,
    which it is for the linear rewards and linear facility rates."""
    in_m = inflows(cm, flows)
    res = []
    for b, a, lv, bn in zip(cm.buckets, alphas, leave, beta_next):
        if b.family == "binomial":
            x = _binomial_step(b, a, lv, in_m[b.start:b.stop])[1].clamp(0, b.size - 1)
            lo = x.floor().clamp(max=b.size - 2).long() if b.size > 1 else x.floor().long()
            w = x - lo.to(x.dtype)
            res.append(bn.gather(1, lo) * (1 - w) + bn.gather(1, (lo + 1).clamp(max=b.size - 1)) * w)
        else:
            B, A, _ = own_kernels(b, a, lv, in_m[b.start:b.stop])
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

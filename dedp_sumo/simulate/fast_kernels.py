"""The fused (numba) kernels of the simulator, in one module: the event rates of one
state (:func:`rates_row`, shared), the sampler's steps and passes (:func:`step_runs`,
:func:`pass_runs`) and the transition log-likelihood with its reverse sweep
(:func:`log_prob_rows`, :func:`log_prob_grad_rows`).

One module because numba's on-disk cache (``cache=True``) checks only the source
file of the function it loads: a kernel cached in one file would keep an old copy of
a helper changed in another.

Rates.  :func:`rates_row` computes steps 1-4 of :mod:`dedp_sumo.simulate.dynamics`
for one state in float64, following ``event_rates`` operation for operation (the
same clamps, the same ``where`` branches, sums in event order), so the two agree to
rounding; it keeps every intermediate that the reverse sweep needs.  The model comes
as the tuple of :func:`dedp_sumo.simulate.fast_model.flat_model`.

Sampling.  The draws are those of :class:`dedp_sumo.simulate.sampler.Sampler` in
law, not draw for draw: per run and source, the leavers per event are the same
multinomial (drawn as the number of leavers, then a chain of conditional binomials
over the source's events), and the bound-K resolution sends back a uniformly chosen
subset of the arrivals of the lowest overflowing location, round by round, as
:meth:`Sampler._resolve` does.  The random numbers come from numba's own generator
(NumPy's legacy Mersenne Twister behind ``np.random.binomial`` and
``np.random.randint`` in compiled code), seeded at every call with the ``seed``
argument, which the sampler draws from its ``torch.Generator`` (:func:`step_runs`
seeds each run from it, so that a run's draws depend on its seed alone): a seeded generator gives the same draws every time, and reseeding it
reproduces them.

Log-likelihood.  The reverse sweep recomputes a row's rates (cheaper than keeping
``[B, E]`` intermediates of a policy-gradient chunk) and follows torch's derivative
conventions at the kinks, so the gradient equals autograd's through the torch
expression: a ``clamp`` passes the gradient on its closed interval,
``minimum``/``maximum`` split it in halves at a tie, ``where`` sends it to the chosen
branch only.
"""
from __future__ import annotations

import math

import numpy as np

from dedp_sumo.simulate.fast_model import njit, numba


# --------------------------------------------------------------------------- rates
@njit(cache=True)
def rates_row(A, x, dep, split, green, W):
    """Steps 1-4 for one state ``x`` [M] under controls ``dep`` [n_dep], ``split`` [E],
    ``green`` [P] into the work arrays ``W`` (:func:`rates_workspace`, float64)."""
    src, dst, is_link, p_ff, cap, sto, dep_of_loc, sig_ev, sig_ph, is_signal = A[0], A[1], A[2], A[3], A[4], A[5], A[6], A[7], A[8], A[9]
    sig_cap = A[15]
    sigma, gsum, d0, d, D, Rr, ratio, rho, F, out, q, pi = W
    M, E, n_dep = x.shape[0], src.shape[0], dep.shape[0]
    for m in range(M):
        xm = float(x[m])
        if is_link[m]:
            sigma[m] = min(xm * p_ff[m], cap[m])
        else:
            k = dep_of_loc[m]
            p = 0.0
            if k < n_dep:
                p = min(max(float(dep[k]), 0.0), 1.0)
            sigma[m] = xm * p
    for v in range(E):
        d0[v] = float(split[v]) * sigma[src[v]]
        gsum[v] = 0.0
    for k in range(sig_ev.shape[0]):
        gsum[sig_ev[k]] += float(green[sig_ph[k]])
    for j in range(M):
        D[j] = 0.0
    for v in range(E):
        dv = d0[v]
        if is_signal[v]:  # as dynamics.event_rates: min(d0, g split x p_ff, g sig_cap)
            gm = min(gsum[v], 1.0)
            dv = min(min(dv, gm * float(split[v]) * float(x[src[v]]) * p_ff[src[v]]), gm * sig_cap[v])
        d[v] = dv
        D[dst[v]] += dv
    for j in range(M):
        xj = float(x[j])
        Rr[j] = max(min(cap[j], sto[j] - xj), 0.0)
        if D[j] > 0:
            ratio[j] = Rr[j] / max(max(D[j], Rr[j]), 1e-30)
        else:
            ratio[j] = 1.0
        rho[j] = ratio[j] if is_link[j] else 1.0
        out[j] = 0.0
    for v in range(E):
        F[v] = d[v] * rho[dst[v]]
        out[src[v]] += F[v]
    for v in range(E):
        s = src[v]
        den = max(float(x[s]), out[s])
        q[v] = F[v] / max(den, 1e-30) if den > 0 else 0.0
    for m in range(M):
        xm = float(x[m])
        pi[m] = min(out[m] / max(xm, 1e-30), 1.0) if xm > 0 else 0.0


@njit(cache=True)
def rates_workspace(M, E):
    """The work arrays of :func:`rates_row`: (sigma, gsum, d0, d, D, Rr, ratio, rho, F, out, q, pi)."""
    return (np.zeros(M), np.zeros(E), np.zeros(E), np.zeros(E), np.zeros(M), np.zeros(M), np.zeros(M), np.zeros(M),
            np.zeros(E), np.zeros(M), np.zeros(E), np.zeros(M))


# --------------------------------------------------------------------------- sampling
@njit(cache=True)
def _seed(seed):
    np.random.seed(seed)


@njit(cache=True)
def _resolve_row(A, x, n, new, labels):
    """Step 5 for one run, in place: ``n`` [E] realised events (int64), ``new`` [M] the
    counts after them (int64), ``labels`` a buffer of at least the population.
    Returns whether anything was sent back.

    ``lo`` is a lower bound of the overflowing locations: a round only lowers the
    resolved location and raises sources, so the next lowest one is found by a scan
    from ``min(j, raised sources)`` instead of from 0."""
    src, K, in_ptr, in_ev = A[0], A[10], A[11], A[12]
    M = new.shape[0]
    lo = 0
    sent = False
    while True:
        j = lo
        while j < M and new[j] <= K[j]:
            j += 1
        if j == M:
            return sent
        sent = True
        e = new[j] - K[j]
        L = 0
        for p in range(in_ptr[j], in_ptr[j + 1]):
            v = in_ev[p]
            for _ in range(n[v]):
                labels[L] = v
                L += 1
        lo = j
        # partial Fisher-Yates: the first e labels are a uniform e-subset
        for k in range(e):
            r = k + np.random.randint(0, L - k)
            v = labels[r]
            labels[r] = labels[k]
            labels[k] = v
            n[v] -= 1
            new[j] -= 1
            s = src[v]
            new[s] += 1
            if new[s] > K[s] and s < lo:
                lo = s


@njit(cache=True)
def _step_row(A, dep_ev, dep_ctrl, x, dep, split, green, W, n, prop, new, departed, mass, labels):
    """One step of one run: ``x`` [M] counts, ``departed`` [n_dep] (updated in place);
    writes ``prop`` (the binomial chain's draws), ``n`` (after step 5) and ``new``.
    Returns whether the bound-K resolution ran."""
    src, dst = A[0], A[1]
    M, E = x.shape[0], src.shape[0]
    rates_row(A, x, dep, split, green, W)
    q = W[10]
    out_ptr, out_ev = A[13], A[14]
    # the multinomial per source (stay, or take one of its events) in two stages: the
    # leavers ~ Bin(x, sum q), then a chain of binomials over the events in event
    # order, event v taking Bin(leavers left, q_v / sum of q over v and later events).
    # Same law as the reference's chain over all events, and one draw per source
    # whose people all stay instead of one per event.
    for v in range(E):
        n[v] = 0
    for m in range(M):
        xm = np.int64(x[m])
        a, b = out_ptr[m], out_ptr[m + 1]
        if xm <= 0 or a == b:
            continue
        Q = 0.0
        for p in range(b - 1, a - 1, -1):  # suffix sums: the last positive q has ratio 1
            Q += q[out_ev[p]]
            mass[out_ev[p]] = Q
        if Q <= 0.0:
            continue
        left = np.random.binomial(xm, min(Q, 1.0))
        for p in range(a, b):
            if left == 0:
                break
            v = out_ev[p]
            if q[v] <= 0.0:
                continue
            k = np.random.binomial(left, min(q[v] / mass[v], 1.0))
            n[v] = k
            left -= k
    for v in range(E):
        prop[v] = n[v]
    for m in range(M):
        new[m] = np.int64(x[m])
    for v in range(E):
        new[src[v]] -= n[v]
        new[dst[v]] += n[v]
    resolved = _resolve_row(A, x, n, new, labels)
    for i in range(dep_ev.shape[0]):
        departed[dep_ctrl[i]] += n[dep_ev[i]]
    return resolved


@njit(cache=True)
def run_seed(seed, r):
    """Run ``r``'s own seed from the call's: each run draws from its own stream, so
    its draws do not depend on which thread runs it."""
    return (seed + (r + 1) * 2654435761) % 4294967296


@njit(cache=True)
def step_runs(A, dep_ev, dep_ctrl, x, departed, dep, split, green, seed, n_pop):
    """One step for every run: ``x`` [R, M], ``departed`` [R, n_dep] (float64);
    controls ``dep`` [Rc, n_dep], ``split`` [Rc, E], ``green`` [Rc, P] with Rc = 1
    (shared) or R.  Returns (counts, departed, events, proposed, resolved runs).
    Each run is seeded with :func:`run_seed`, so a run's draws do not depend on the
    others (nor on threads, should the loop go parallel)."""
    R, M = x.shape
    E = A[0].shape[0]
    new_x = np.empty((R, M))
    new_d = departed.copy()
    events = np.empty((R, E))
    proposed = np.empty((R, E))
    resolved = 0
    W = rates_workspace(M, E)
    n = np.empty(E, dtype=np.int64)
    prop = np.empty(E, dtype=np.int64)
    new = np.empty(M, dtype=np.int64)
    mass = np.empty(E)
    labels = np.empty(max(n_pop, 1), dtype=np.int64)
    for r in range(R):
        c = r if dep.shape[0] > 1 else np.int64(0)
        cs = r if split.shape[0] > 1 else np.int64(0)
        cg = r if green.shape[0] > 1 else np.int64(0)
        resolved += _run_step(A, dep_ev, dep_ctrl, x, dep[c], split[cs], green[cg], seed, r, W, n, prop, new, mass, labels,
                              new_x, new_d, events, proposed)
    return new_x, new_d, events, proposed, resolved


@njit(cache=True)
def _run_step(A, dep_ev, dep_ctrl, x, dep, split, green, seed, r, W, n, prop, new, mass, labels, new_x, new_d, events,
              proposed):
    """Run ``r``'s step of :func:`step_runs` (seeded with :func:`run_seed`) into row r
    of the outputs; the work arrays are reused across runs (each run overwrites them)."""
    M, E = x.shape[1], A[0].shape[0]
    _seed(run_seed(seed, r))
    resolved = _step_row(A, dep_ev, dep_ctrl, x[r], dep, split, green, W, n, prop, new, new_d[r], mass, labels)
    for m in range(M):
        new_x[r, m] = new[m]
    for v in range(E):
        events[r, v] = n[v]
        proposed[r, v] = prop[v]
    return resolved


@njit(cache=True)
def step_runs_actions(A, C, dep_ev, dep_ctrl, t, x, departed, a, seed, n_pop):
    """:func:`step_runs` with each run's controls mapped from its actions ``a`` [R, act]
    by :func:`controls_row` (DedpTask.controls of a residual task at step ``t``): the
    same draws as step_runs given those controls."""
    R, M = x.shape
    E = A[0].shape[0]
    n_dep, P = C[0].shape[1], C[7].shape[0]
    new_x = np.empty((R, M))
    new_d = departed.copy()
    events = np.empty((R, E))
    proposed = np.empty((R, E))
    W = rates_workspace(M, E)
    S = controls_workspace(C)
    dep, split, green = np.empty(n_dep), np.empty(E), np.empty(P)
    n = np.empty(E, dtype=np.int64)
    prop = np.empty(E, dtype=np.int64)
    new = np.empty(M, dtype=np.int64)
    mass = np.empty(E)
    labels = np.empty(max(n_pop, 1), dtype=np.int64)
    resolved = 0
    for r in range(R):
        controls_row(C, t, x[r], departed[r], a[r], dep, split, green, S)
        resolved += _run_step(A, dep_ev, dep_ctrl, x, dep, split, green, seed, r, W, n, prop, new, mass, labels,
                              new_x, new_d, events, proposed)
    return new_x, new_d, events, proposed, resolved


@njit(cache=True)
def pass_runs(A, dep_ev, dep_ctrl, x0, R, dep_tab, planned, dep_pos, split_tab, green_tab, reward_w, wt, keep, seed,
              n_pop):
    """A whole pass of ``R`` runs from ``x0`` [M] over ``H = split_tab.shape[0]`` steps
    with per-step shared controls: ``split_tab`` [H, E], ``green_tab`` [H, P] and
    either ``dep_tab`` [H, n_dep] (``planned`` empty) or, by the schedule's release
    rule per run, ``min(1, (planned[t] - departed) / present)`` with ``planned``
    [H, n_dep] and ``dep_pos`` [n_dep] the departure facilities.

    Returns (sum and sum of squares of the counts over runs [H+1, M], the per-run
    weighted reward [R] ``sum_t wt[t] reward_w[:, t] . x_t``, cumulative departures
    [R, n_dep], summed realised events [H, E], the counts [R, H+1, M] when ``keep``
    (else [0, 0, 0]), resolved run-steps)."""
    M = x0.shape[0]
    E = A[0].shape[0]
    H = split_tab.shape[0]
    n_dep = dep_pos.shape[0]
    scheduled = planned.shape[0] > 0
    _seed(seed)
    W = rates_workspace(M, E)
    S1 = np.zeros((H + 1, M))
    S2 = np.zeros((H + 1, M))
    total = np.zeros(R)
    departed = np.zeros((R, n_dep))
    ev_sum = np.zeros((H, E))
    kept = np.zeros((R if keep else 0, H + 1 if keep else 0, M if keep else 0))
    n = np.empty(E, dtype=np.int64)
    prop = np.empty(E, dtype=np.int64)
    new = np.empty(M, dtype=np.int64)
    mass = np.empty(E)
    labels = np.empty(max(n_pop, 1), dtype=np.int64)
    x = np.empty(M)
    dep = np.empty(n_dep)
    resolved = 0
    for r in range(R):
        for m in range(M):
            x[m] = x0[m]
        acc = 0.0
        for m in range(M):
            acc += reward_w[m, 0] * x[m]
        total[r] = wt[0] * acc
        for t in range(H + 1):
            if t > 0:
                if scheduled:
                    for k in range(n_dep):
                        present = x[dep_pos[k]]
                        due = planned[t - 1, k] - departed[r, k]
                        p = due / max(present, 1e-9) if present > 1e-9 else 0.0
                        dep[k] = min(max(p, 0.0), 1.0)
                else:
                    for k in range(n_dep):
                        dep[k] = dep_tab[t - 1, k]
                resolved += _step_row(A, dep_ev, dep_ctrl, x, dep, split_tab[t - 1], green_tab[t - 1], W, n, prop, new,
                                      departed[r], mass, labels)
                acc = 0.0
                for m in range(M):
                    x[m] = new[m]
                    acc += reward_w[m, t] * x[m]
                total[r] += wt[t] * acc
                for v in range(E):
                    ev_sum[t - 1, v] += n[v]
            for m in range(M):
                S1[t, m] += x[m]
                S2[t, m] += x[m] * x[m]
                if keep:
                    kept[r, t, m] = x[m]
    return S1, S2, total, departed, ev_sum, kept, resolved


# --------------------------------------------------------------------------- log-likelihood
@njit(cache=True)
def _tie(a, b):
    """d min(a, b) / da as torch's minimum backward: 1, 1/2 at a tie, 0."""
    if a < b:
        return 1.0
    if a == b:
        return 0.5
    return 0.0


@njit(cache=True)
def _log_factorial(v, table):
    """lgamma(v + 1): from the table for the integer counts it holds (a lookup instead
    of an lgamma per entry), else computed."""
    if v >= 0.0 and v < table.shape[0] and v == math.floor(v):
        return table[int(v)]
    return math.lgamma(v + 1.0)


@njit(cache=True)
def _row_log_prob(A, x, n, W, leave, tiny, table):
    src = A[0]
    M, E = x.shape[0], src.shape[0]
    q, pi = W[10], W[11]
    for m in range(M):
        leave[m] = 0.0
    for v in range(E):
        leave[src[v]] += n[v]
    lp = 0.0
    for m in range(M):
        xm = float(x[m])
        stay = xm - leave[m]
        lp += _log_factorial(xm, table) - _log_factorial(stay, table)
        if stay > 0:
            lp += stay * math.log(max(1.0 - pi[m], tiny))
    for v in range(E):
        nv = float(n[v])
        lp -= _log_factorial(nv, table)
        if nv > 0:
            lp += nv * math.log(max(q[v], tiny))
    return lp


@njit(cache=True)
def _blocks(B, threads):
    """Row blocks: a block allocates its work arrays once.  The loops over blocks run
    serially: numba's parallel threads spin between calls and slowed the torch work
    around them on a shared two-core machine; blocks keep the loops ready for
    ``prange``."""
    nb = max(1, min(B, 8 * threads))
    return nb, (B + nb - 1) // nb


@njit(cache=True)
def log_prob_rows(A, x, dep, split, green, n, tiny, table, threads):
    """log P(n[b] | x[b], controls[b]) for every row: [B] (controls [B, ...] or [1, ...];
    ``table``: lgamma(k + 1) for k up to the counts, or beyond).  Each row is computed
    alone (blocks for ``threads``)."""
    B, M = x.shape
    E = A[0].shape[0]
    lp = np.empty(B)
    nblk, size = _blocks(B, threads)
    for blk in range(nblk):
        W = rates_workspace(M, E)
        leave = np.empty(M)
        for b in range(blk * size, min(B, (blk + 1) * size)):
            c, cs, cg = (b if dep.shape[0] > 1 else 0), (b if split.shape[0] > 1 else 0), (b if green.shape[0] > 1 else 0)
            rates_row(A, x[b], dep[c], split[cs], green[cg], W)
            lp[b] = _row_log_prob(A, x[b], n[b], W, leave, tiny, table)
    return lp


@njit(cache=True)
def _row_grad(A, xb, dep, split, green, nb, gb, tiny, W, leave, gF, gd, gout, grho, gD, gsig, g_dep, g_split, g_green):
    """The reverse sweep of one row, into ``g_dep``, ``g_split``, ``g_green`` (zeroed)."""
    src, dst, is_link, p_ff, cap, sto, dep_of_loc, sig_ev, sig_ph, is_signal = A[0], A[1], A[2], A[3], A[4], A[5], A[6], A[7], A[8], A[9]
    M, E, n_dep = xb.shape[0], src.shape[0], dep.shape[0]
    sigma, gsum, d0, d, D, Rr, ratio, rho, F, out, q, pi = W
    rates_row(A, xb, dep, split, green, W)
    for m in range(M):
        leave[m] = 0.0
        gout[m] = 0.0
        grho[m] = 0.0
        gsig[m] = 0.0
    for v in range(E):
        leave[src[v]] += nb[v]
    # log-likelihood -> pi (the stays' term) -> out
    for m in range(M):
        xm = float(xb[m])
        stay = xm - leave[m]
        if stay > 0 and 1.0 - pi[m] >= tiny and xm > 0:
            gpi = -gb * stay / (1.0 - pi[m])
            xc = max(xm, 1e-30)
            if out[m] / xc <= 1.0:
                gout[m] += gpi / xc
    # -> q (the events' term) -> F and out through max(x, out)
    for v in range(E):
        gF[v] = 0.0
        nv = float(nb[v])
        s = src[v]
        xs = float(xb[s])
        den = max(xs, out[s])
        if nv > 0 and q[v] >= tiny and den > 0:
            gq = gb * nv / q[v]
            dc = max(den, 1e-30)
            gF[v] += gq / dc
            if den >= 1e-30:
                # d max(x, out) / d out
                gout[s] += -gq * F[v] / (dc * dc) * _tie(xs, out[s])
    # out = sum of F over the source's events
    for v in range(E):
        gF[v] += gout[src[v]]
    # F = d rho[dst]
    for v in range(E):
        j = dst[v]
        gd[v] = gF[v] * rho[j]
        grho[j] += gF[v] * d[v]
    # rho (links) = R / max(D, R) where D > 0 -> D
    for j in range(M):
        gD[j] = 0.0
        if is_link[j] and D[j] > 0:
            mx = max(D[j], Rr[j])
            mc = max(mx, 1e-30)
            if mx >= 1e-30:
                gD[j] = -grho[j] * Rr[j] / (mc * mc) * _tie(Rr[j], D[j])  # d max(D, R) / d D
    for v in range(E):
        gd[v] += gD[dst[v]]
    # d = min(min(d0, g split x p_ff), g sig_cap) on signalised events -> d0, split, green
    sig_cap = A[15]
    p_ff = A[3]
    for v in range(E):
        s = src[v]
        gd0 = gd[v]
        g_at = 0.0  # d loss / d split through the stop-line term
        if is_signal[v]:
            gm = min(gsum[v], 1.0)
            free = float(xb[s]) * p_ff[s]
            at = gm * float(split[v]) * free
            t1 = _tie(d0[v], at)
            t2 = _tie(min(d0[v], at), gm * sig_cap[v])
            gd0 = gd[v] * t2 * t1
            g_b = gd[v] * t2 * (1.0 - t1)
            g_at = g_b * gm * free
            if gsum[v] <= 1.0:  # reused: now d loss / d gsum
                gsum[v] = g_b * float(split[v]) * free + gd[v] * (1.0 - t2) * sig_cap[v]
            else:
                gsum[v] = 0.0
        # d0 = split sigma[src]
        g_split[v] = gd0 * sigma[s] + g_at
        gsig[s] += gd0 * float(split[v])
    for k in range(sig_ev.shape[0]):
        v = sig_ev[k]
        if is_signal[v]:
            g_green[sig_ph[k]] += gsum[v]
    # sigma = x p_dep at facilities -> dep_prob (clamped to [0, 1])
    for m in range(M):
        if not is_link[m]:
            k = dep_of_loc[m]
            if k < n_dep:
                p = float(dep[k])
                if p >= 0.0 and p <= 1.0:
                    g_dep[k] += gsig[m] * float(xb[m])


@njit(cache=True)
def log_prob_grad_rows(A, x, dep, split, green, n, tiny, g, threads):
    """The gradient of ``sum_b g[b] log P(n[b] | x[b], controls[b])`` in the controls,
    per row: (d dep [B, n_dep], d split [B, E], d green [B, P]) in the controls' dtype.
    Each row is computed alone (blocks for ``threads``)."""
    B, M = x.shape
    E, n_dep, P = A[0].shape[0], dep.shape[1], green.shape[1]
    g_dep = np.zeros((B, n_dep), dep.dtype)
    g_split = np.zeros((B, E), split.dtype)
    g_green = np.zeros((B, P), green.dtype)
    nblk, size = _blocks(B, threads)
    for blk in range(nblk):
        W = rates_workspace(M, E)
        leave, gout, grho, gD, gsig = np.empty(M), np.empty(M), np.empty(M), np.empty(M), np.empty(M)
        gF, gd = np.empty(E), np.empty(E)
        for b in range(blk * size, min(B, (blk + 1) * size)):
            c, cs, cg = (b if dep.shape[0] > 1 else 0), (b if split.shape[0] > 1 else 0), (b if green.shape[0] > 1 else 0)
            _row_grad(A, x[b], dep[c], split[cs], green[cg], n[b], g[b], tiny, W, leave, gF, gd, gout, grho, gD, gsig,
                      g_dep[b], g_split[b], g_green[b])
    return g_dep, g_split, g_green


# --------------------------------------------------------------------------- actions -> controls
# DedpTask.controls for residual actions, per row, and its reverse sweep: the PG
# chunk's log-likelihood then takes the actions, and torch keeps only the network
# (the controls' torch graph over [B, E] cost more than the log-likelihood itself).
# The map comes as the tuple of fast_model.flat_controls.
@njit(cache=True)
def controls_row(C, t, x, departed, a, dep, split, green, S):
    """Controls of one row (step ``t``, counts ``x`` [M], ``departed`` [n_dep],
    actions ``a``) into ``dep``, ``split``, ``green``; keeps in ``S``
    (:func:`controls_workspace`) what :func:`controls_row_grad` needs."""
    curve, dep_pos, split0, div_ev, div_seg, div_tot, base_div, ph_sig, base_sig, sig_free, ph_min, ph_max, offs, sc = C
    e_div, z_div, e_sig, z_sig, gval = S
    H, n_dep = curve.shape[0], curve.shape[1]
    tt = min(t, H - 1)
    for k in range(n_dep):
        if offs[0] >= 0:  # curve read shifted, linearly interpolated (DedpTask.backlog_fraction)
            pos = min(max(tt + sc[0] * float(a[offs[0] + k]), 0.0), H - 1.0)
            i0 = min(int(math.floor(pos)), H - 1)
            i1 = min(i0 + 1, H - 1)
            w = pos - i0
            planned = curve[i0, k] * (1.0 - w) + curve[i1, k] * w
        else:
            planned = curve[tt, k]
        present = float(x[dep_pos[k]])
        due = planned - float(departed[k])
        p = due / max(present, 1e-9) if present > 1e-9 else 0.0
        dep[k] = min(max(p, 0.0), 1.0)
    for v in range(split0.shape[0]):
        split[v] = split0[v]
    _seg_softmax(base_div, sc[1], offs[1], a, div_seg, div_tot.shape[0], e_div, z_div)
    for i in range(div_ev.shape[0]):
        split[div_ev[i]] = e_div[i] / z_div[div_seg[i]] * div_tot[div_seg[i]]
    if ph_sig.shape[0]:
        _seg_softmax(base_sig, sc[2], offs[2], a, ph_sig, sig_free.shape[0], e_sig, z_sig)
        for j in range(ph_sig.shape[0]):
            gval[j] = ph_min[j] + sig_free[ph_sig[j]] * (e_sig[j] / z_sig[ph_sig[j]])
            green[j] = min(gval[j], ph_max[j])


@njit(cache=True)
def _seg_softmax(base, scale, off, a, seg, n, e, z):
    """``e`` = exp(logit - its segment's max), ``z`` their sums per segment, with
    logit = base + scale a[off:] (base alone when off < 0): segment_softmax's terms."""
    mx = np.full(n, -np.inf)
    L = base.shape[0]
    for i in range(L):
        li = base[i] + scale * float(a[off + i]) if off >= 0 else base[i]
        e[i] = li
        if li > mx[seg[i]]:
            mx[seg[i]] = li
    for g in range(n):
        z[g] = 0.0
    for i in range(L):
        e[i] = math.exp(e[i] - mx[seg[i]])
        z[seg[i]] += e[i]


@njit(cache=True)
def _seg_softmax_grad(gs, seg, e, z, scale, off, ga, gz):
    """Reverse of s = e / z[seg] (``gs`` = d loss / d s) through e = exp(logit) into
    ``ga[off + i]`` += d loss / d logit_i * scale, as autograd through segment_softmax."""
    for g in range(z.shape[0]):
        gz[g] = 0.0
    for i in range(e.shape[0]):
        zi = z[seg[i]]
        gz[seg[i]] += -gs[i] * e[i] / (zi * zi)
    for i in range(e.shape[0]):
        ge = gs[i] / z[seg[i]] + gz[seg[i]]
        ga[off + i] += ge * e[i] * scale


@njit(cache=True)
def controls_workspace(C):
    """Work arrays of :func:`controls_row`: (e_div, z_div, e_sig, z_sig, gval)."""
    n_div, n_grp, P, nsig = C[3].shape[0], C[5].shape[0], C[7].shape[0], C[9].shape[0]
    return np.zeros(n_div), np.zeros(n_grp), np.zeros(P), np.zeros(nsig), np.zeros(P)


@njit(cache=True)
def controls_row_grad(C, t, x, departed, a, S, g_dep, g_split, g_green, ga, gs_div, gs_sig, gz_div, gz_sig):
    """Reverse sweep of :func:`controls_row` (its ``S`` filled for this row): the
    gradients in the controls -> ``ga`` (added), with torch's conventions at kinks (a
    clamp passes on its closed interval, a minimum halves at a tie)."""
    curve, dep_pos, split0, div_ev, div_seg, div_tot, base_div, ph_sig, base_sig, sig_free, ph_min, ph_max, offs, sc = C
    e_div, z_div, e_sig, z_sig, gval = S
    H, n_dep = curve.shape[0], curve.shape[1]
    tt = min(t, H - 1)
    if offs[0] >= 0:
        for k in range(n_dep):
            present = float(x[dep_pos[k]])
            if not present > 1e-9:
                continue
            raw = tt + sc[0] * float(a[offs[0] + k])
            pos = min(max(raw, 0.0), H - 1.0)
            i0 = min(int(math.floor(pos)), H - 1)
            i1 = min(i0 + 1, H - 1)
            w = pos - i0
            planned = curve[i0, k] * (1.0 - w) + curve[i1, k] * w
            p = (planned - float(departed[k])) / max(present, 1e-9)
            if p < 0.0 or p > 1.0 or raw < 0.0 or raw > H - 1.0:
                continue
            gp = g_dep[k] / max(present, 1e-9)  # -> planned
            ga[offs[0] + k] += (gp * curve[i1, k] - gp * curve[i0, k]) * sc[0]
    if offs[1] >= 0:
        for i in range(div_ev.shape[0]):
            gs_div[i] = g_split[div_ev[i]] * div_tot[div_seg[i]]
        _seg_softmax_grad(gs_div, div_seg, e_div, z_div, sc[1], offs[1], ga, gz_div)
    if offs[2] >= 0 and ph_sig.shape[0]:
        for j in range(ph_sig.shape[0]):
            gs_sig[j] = g_green[j] * _tie(gval[j], ph_max[j]) * sig_free[ph_sig[j]]
        _seg_softmax_grad(gs_sig, ph_sig, e_sig, z_sig, sc[2], offs[2], ga, gz_sig)


@njit(cache=True)
def action_log_prob_rows(A, C, t, x, departed, a, n, tiny, table, J):
    """log P(n[b] | x[b], controls(t[b], x[b], departed[b], a[b])) per row [B] and,
    when ``J`` has B rows, its gradient in the actions per row into ``J`` [B, act]:
    one rates pass per row serves both, and the backward only scales the rows.

    The inputs come in the caller's dtype (no float64 copies of [B, E] chunks); each
    row is copied into float64 buffers, so that the helpers compile once."""
    B, M = x.shape
    E, act = A[0].shape[0], a.shape[1]
    n_dep, P = C[0].shape[1], C[7].shape[0]
    want_grad = J.shape[0] == B
    lp = np.empty(B)
    W = rates_workspace(M, E)
    S = controls_workspace(C)
    xb, db, ab, nb, gab = np.empty(M), np.empty(n_dep), np.empty(act), np.empty(E), np.empty(act)
    dep, split, green = np.empty(n_dep), np.empty(E), np.empty(P)
    leave, gout, grho, gD, gsig = np.empty(M), np.empty(M), np.empty(M), np.empty(M), np.empty(M)
    gF, gd = np.empty(E), np.empty(E)
    g_dep, g_split, g_green = np.empty(n_dep), np.empty(E), np.empty(P)
    gs_div, gz_div = np.empty(C[3].shape[0]), np.empty(C[5].shape[0])
    gs_sig, gz_sig = np.empty(P), np.empty(C[9].shape[0])
    for b in range(B):
        for m in range(M):
            xb[m] = x[b, m]
        for k in range(n_dep):
            db[k] = departed[b, k]
        for i in range(act):
            ab[i] = a[b, i]
        for v in range(E):
            nb[v] = n[b, v]
        controls_row(C, t[b], xb, db, ab, dep, split, green, S)
        if not want_grad:
            rates_row(A, xb, dep, split, green, W)
            lp[b] = _row_log_prob(A, xb, nb, W, leave, tiny, table)
            continue
        g_dep[:] = 0.0
        g_split[:] = 0.0
        g_green[:] = 0.0
        gab[:] = 0.0
        _row_grad(A, xb, dep, split, green, nb, 1.0, tiny, W, leave, gF, gd, gout, grho, gD, gsig, g_dep, g_split,
                  g_green)
        lp[b] = _row_log_prob(A, xb, nb, W, leave, tiny, table)  # W holds this row's rates
        controls_row_grad(C, t[b], xb, db, ab, S, g_dep, g_split, g_green, gab, gs_div, gs_sig, gz_div, gz_sig)
        for i in range(act):
            J[b, i] = gab[i]
    return lp

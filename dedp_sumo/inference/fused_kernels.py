"""The fused engine's numba kernels: a whole mean-field pass and its adjoint.

Each function reproduces one step of ``Engine._core_eager`` (betas None) on flat
arrays, in float64: the release rule, the event demand with the signal cap, the
prefix-form acceptance (with the binomial buckets' grid interpolation), the leave
tables, the thinning and arrival kernels of the exact buckets, the binomial buckets'
step and projection, the normalisation, means and departures.  The adjoint is the
reverse sweep of the same steps; each step's intermediates are recomputed from the
stored marginals.  At every non-smooth point it takes the branch torch autograd
takes: clamp passes the gradient on its closed interval, minimum and maximum split
it on ties, where() sends it to the selected branch only, and the acceptance's
floor index carries none.

Binomial pmfs are built as ``C(n, k) x^k y^(n - k)`` from power tables rather than
``exp`` of their logarithm (the same function to rounding, an order of magnitude
cheaper); a power below TINY ends its table, so denormals never enter the loops.

After each step's normalisation an entry below FLUSH (1e-30) is set to zero, and the
loops of the next step cover only each location's counts with mass (``_active``):
with the storage a link needs at a long step, most of a marginal's support carries
nothing.  The flushed entries carry no gradient; the pass stays within 1e-10 of
the torch path.

The tables and the workspace are the namedtuples of
:mod:`~dedp_sumo.inference.fused_layout`.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from dedp_sumo.inference.fused_layout import CUT, EPS, FLUSH, PRESENT_EPS, TINY
from dedp_sumo.simulate.fast_kernels import _tie  # d min(a, b) / da as torch's minimum backward


@njit(cache=True)
def _powers(out, x, n):
    """out[0..n] = x^0..x^n, zero once below TINY."""
    v = 1.0
    for i in range(n + 1):
        out[i] = v
        v = v * x
        if v < TINY:
            v = 0.0
    return out


# the small per-step helpers take arrays, not the tuples: each tuple argument costs
# a function about a second of compiling


@njit(cache=True)
def _means(loc_off, loc_S, a, out):
    for i in range(loc_off.shape[0]):
        o = loc_off[i]
        s = 0.0
        for k in range(loc_S[i]):
            s += k * a[o + k]
        out[i] = s


@njit(cache=True)
def _active(loc_off, loc_S, loc_G, loc_goff, grid_soff, grid_k, grid_c0, grid_c1, a, lo, hi, glo, ghi):
    """Per location, the range of counts with mass: the loops skip the rest, whose
    entries are zero (flushed) and carry no gradient.  A grid location's range runs
    out to the grid points whose hats cover it (glo, ghi), so that the demand at
    those points is computed too."""
    for i in range(loc_off.shape[0]):
        o, S = loc_off[i], loc_S[i]
        l = 0
        while l < S and a[o + l] == 0.0:
            l += 1
        h = S - 1
        while h > l and a[o + h] == 0.0:
            h -= 1
        if l == S:
            l, h = 0, -1
        if loc_G[i] > 0:
            if h < l:
                l, h = 0, 0
            so, go = grid_soff[i], loc_goff[i]
            gl, gh = grid_c0[so + l], grid_c1[so + h]
            glo[i], ghi[i] = gl, gh
            l, h = grid_k[go + gl], grid_k[go + gh]
        lo[i], hi[i] = l, h


# the helpers called per entry take scalars and are inlined: a call passing the
# Static namedtuple copies all of its array structs every time


@njit(cache=True, inline="always")
def _sending(link, p_ff, capc, k, pdep):
    if link:
        x = k * p_ff
        return x if x < capc else capc
    return k * pdep


@njit(cache=True, inline="always")
def _ystar_index(cap, stor, SL, xp, lo, hi):
    """Column of the acceptance tables for demand xp (no gradient: the floor).  The
    tables hold the receiver's counts lo..hi only; the columns outside repeat their ends."""
    if cap >= xp:
        y = np.floor(stor - xp)
    else:
        y = -1.0
    if y < -1.0:
        y = -1.0
    if y > SL - 1:
        y = SL - 1.0
    c = int(y) + 1
    return lo if c < lo else (hi + 1 if c > hi + 1 else c)


@njit(cache=True)
def flows_forward(st, w, a, split, green, dep, departed, mean_t, flows):
    """event_flows in mean field: fills w (d, dem, D, tables, rho, leave) and flows [E]."""
    M, E, SL = st.M, st.E, st.SL
    _active(st.loc_off, st.loc_S, st.loc_G, st.loc_goff, st.grid_soff, st.grid_k, st.grid_c0, st.grid_c1, a,
            w.lo, w.hi, w.glo, w.ghi)
    D = st.D
    # departure probabilities: given, or by the release rule (kernel.backlog_fraction)
    for c in range(D):
        if st.planned:
            pres = mean_t[st.dep_pos[c]]
            w.present[c] = pres
            due = dep[c] - departed[c]
            raw = due / (pres if pres > PRESENT_EPS else PRESENT_EPS) if pres > PRESENT_EPS else 0.0
            w.dprob_raw[c] = raw
        else:
            w.dprob_raw[c] = dep[c]
    for i in range(M):
        c = st.dep_of_loc[i]
        if c >= 0:
            raw = w.dprob_raw[c]
            if st.planned:  # backlog_fraction's clamp, then departure_probability's
                raw = min(max(raw, 0.0), 1.0)
            w.pdep_raw[i] = raw
            w.pdep[i] = min(max(raw, 0.0), 1.0)
        else:
            w.pdep_raw[i] = 0.0
            w.pdep[i] = 0.0
    if st.has_g:
        for e in range(E):
            w.gE_raw[e] = 0.0
        for q in range(len(st.ph_e)):
            w.gE_raw[st.ph_e[q]] += green[st.ph_p[q]]
        for e in range(E):
            w.gE[e] = min(w.gE_raw[e], 1.0)
    # demand given the own count, and the expected demand
    GM = st.GM
    for i in range(M):
        if st.loc_fast[i]:
            w.mean_src[i] = mean_t[i]
            o, S, so, gb = st.loc_off[i], st.loc_S[i], st.grid_soff[i], i * GM
            for g in range(GM):
                w.m1[gb + g] = 0.0
                w.racc[gb + g] = 0.0
            for k in range(w.lo[i], w.hi[i] + 1):
                v = k * a[o + k]
                w.m1[gb + st.grid_c0[so + k]] += st.grid_w0[so + k] * v
                w.m1[gb + st.grid_c1[so + k]] += st.grid_w1[so + k] * v
    for e in range(E):
        i = st.ev_src[e]
        if st.ev_fast[e]:  # d_k = split pdep k: the demand is split pdep times the mean
            w.dem[e] = split[e] * w.pdep[i] * mean_t[i]
            continue
        o, S, doff = st.loc_off[i], st.loc_S[i], st.ev_doff[e]
        sig_ev = st.has_g and st.ev_sig[e]
        gv = w.gE[e] if sig_ev else 0.0
        capv = gv * st.ev_cap[e]
        s = 0.0
        for k in range(w.lo[i], w.hi[i] + 1):
            x = split[e] * _sending(st.is_link[i], st.p_ff[i], st.capc[i], k, w.pdep[i])
            if sig_ev:  # as kernel.event_flows: min(min(x, g split k p_ff), g cap)
                x = min(min(x, gv * split[e] * k * st.p_ff[i]), capv)
            w.d[doff + k] = x
            s += a[o + k] * x
        w.dem[e] = s
    for i in range(M):
        w.Dm[i] = 0.0
    for e in range(E):
        w.Dm[st.ev_dst[e]] += w.dem[e]
    # acceptance tables: P(Y < i) and sum_{y >= i} q(y) R(y) per link
    S1 = SL + 1
    # over the receiver's counts with mass, lo..hi: columns lo..hi+1
    for r in range(len(st.link_loc)):
        i = st.link_loc[r]
        o, l, h = st.loc_off[i], w.lo[i], w.hi[i]
        cum = 0.0
        w.F[r * S1 + l] = 0.0
        for y in range(l, h + 1):
            cum += a[o + y]
            w.F[r * S1 + y + 1] = cum
        tail = 0.0
        w.T[r * S1 + h + 1] = 0.0
        for y in range(h, l - 1, -1):
            tail += a[o + y] * st.recv[r, y]
            w.T[r * S1 + y] = tail
    for i in range(M):  # only the counts the loops below write and read
        o = st.loc_off[i]
        for k in range(w.lo[i], w.hi[i] + 1):
            w.leave[o + k] = 0.0
    for e in range(E):
        i, j = st.ev_src[e], st.ev_dst[e]
        o, S, doff = st.loc_off[i], st.loc_S[i], st.ev_doff[e]
        nc = st.ev_nc[e]
        s = 0.0
        if st.ev_fast[e]:
            # the moment form: rhof_k = sum_g W[g, k] rho_g and d_k = c k, so
            # flows = c sum_g rho_g m1_g and leave_k += c k rhof_k (per location, below)
            r = st.linkrow[j]
            roff = st.ev_roff[e]
            base = w.Dm[j] - w.dem[e]
            goff, gb = st.loc_goff[i], i * GM
            sp, pd = split[e], w.pdep[i]
            cc = sp * pd
            for c in range(w.glo[i], w.ghi[i] + 1):  # m1 is zero at the others
                x = base + sp * (st.grid_k[goff + c] * pd)
                w.dv[roff + c] = x
                if x > 0:
                    xp = x if x > EPS else EPS
                    idx = _ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j])
                    rh = w.F[r * S1 + idx] + w.T[r * S1 + idx] / xp
                else:
                    rh = w.F[r * S1 + w.hi[j] + 1]
                w.rho[roff + c] = rh
                s += rh * w.m1[gb + c]
                w.racc[gb + c] += cc * rh
            flows[e] = cc * s
            continue
        if nc > 0:
            r = st.linkrow[j]
            roff = st.ev_roff[e]
            base = w.Dm[j] - w.dem[e]
            G = st.loc_G[i]
            c0, c1 = (w.glo[i], w.ghi[i] + 1) if G > 0 else (w.lo[i], w.hi[i] + 1)
            for c in range(c0, c1):
                kk = st.grid_k[st.loc_goff[i] + c] if G > 0 else c
                x = base + w.d[doff + kk]
                w.dv[roff + c] = x
                if x > 0:
                    xp = x if x > EPS else EPS
                    idx = _ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j])
                    w.rho[roff + c] = w.F[r * S1 + idx] + w.T[r * S1 + idx] / xp
                else:
                    w.rho[roff + c] = w.F[r * S1 + w.hi[j] + 1]
            so = st.grid_soff[i]
            for k in range(w.lo[i], w.hi[i] + 1):
                if G > 0:
                    rk = (w.rho[roff + st.grid_c0[so + k]] * st.grid_w0[so + k]
                          + w.rho[roff + st.grid_c1[so + k]] * st.grid_w1[so + k])
                else:
                    rk = w.rho[roff + k]
                w.rhof[doff + k] = rk
                acc = w.d[doff + k] * rk
                w.leave[o + k] += acc
                s += a[o + k] * acc
        else:
            for k in range(w.lo[i], w.hi[i] + 1):
                acc = w.d[doff + k]
                w.leave[o + k] += acc
                s += a[o + k] * acc
        flows[e] = s
    for i in range(M):
        if st.loc_fast[i]:
            o, S, so, gb = st.loc_off[i], st.loc_S[i], st.grid_soff[i], i * GM
            for k in range(w.lo[i], w.hi[i] + 1):
                w.leave[o + k] += k * (w.racc[gb + st.grid_c0[so + k]] * st.grid_w0[so + k]
                                       + w.racc[gb + st.grid_c1[so + k]] * st.grid_w1[so + k])


@njit(cache=True, inline="always")
def _pin(free, inflow):
    mx = free if free > inflow else inflow
    den = mx if mx > EPS else EPS
    return inflow / den


@njit(cache=True)
def _inflows(ev_dst, flows, inm):
    for i in range(inm.shape[0]):
        inm[i] = 0.0
    for e in range(ev_dst.shape[0]):
        inm[ev_dst[e]] += flows[e]


@njit(cache=True)
def _survivors(a, leave, o, S, K, lo, hi, B, pw1, pw2, surv):
    """A full-kernel location's survivors after thinning, ``a B``, into surv [S]; returns
    the expected free slots they leave (forward pass and adjoint both need them)."""
    for s in range(S):
        surv[s] = 0.0
    for k in range(lo, hi + 1):
        ak = a[o + k]
        if ak == 0.0:
            continue
        p = leave[o + k] / (k if k > 1 else 1)
        p = min(max(p, 0.0), 1.0)
        q = 1.0 - p
        _powers(pw1, p if p > EPS else EPS, k)
        _powers(pw2, q if q > EPS else EPS, k)
        for s in range(k + 1):
            surv[s] += ak * B[k, s] * pw2[s] * pw1[k - s]
    free = 0.0
    for s in range(S):
        f = K - s
        free += (f if f > 0 else 0) * surv[s]
    return free


@njit(cache=True)
def propagate_forward(st, w, a, flows, out, zs):
    """propagate: every location's projected kernel, normalised, into out [NS]; each
    location's mass before the normalisation into zs [M] (the adjoint needs it)."""
    M = st.M
    _inflows(st.ev_dst, flows, w.inm)
    pw1, pw2, surv, B = w.pw1, w.pw2, w.surv, st.binom
    for i in range(M):
        o, S, K = st.loc_off[i], st.loc_S[i], st.loc_K[i]
        inflow = w.inm[i]
        nK = K if K < S - 1 else S - 1  # highest valid count
        for k in range(S):
            out[o + k] = 0.0
        if st.loc_fam[i] == 1:  # binomial bucket: mean, then Binomial(K, m / K)
            sv = 0.0
            for k in range(w.lo[i], w.hi[i] + 1):
                kept = k - w.leave[o + k]
                sv += a[o + k] * (kept if kept > 0.0 else 0.0)
            free = K - sv
            free = free if free > 0.0 else 0.0
            mean = sv + free * _pin(free, inflow)
            th = mean / (K if K > 1 else 1)
            th = min(max(th, 0.0), 1.0)
            _powers(pw1, th if th > EPS else EPS, nK)
            u = 1.0 - th
            _powers(pw2, u if u > EPS else EPS, K)
            for k in range(nK + 1):
                out[o + k] = B[K, k] * pw1[k] * pw2[K - k]
        else:
            free = _survivors(a, w.leave, o, S, K, w.lo[i], w.hi[i], B, pw1, pw2, surv)
            pin = _pin(free, inflow)
            _powers(pw1, pin if pin > EPS else EPS, nK)
            u = 1.0 - pin
            _powers(pw2, u if u > EPS else EPS, nK)
            for s in range(min(nK, w.hi[i]) + 1):
                sv = surv[s]
                if sv < CUT:  # what it would add is flushed
                    continue
                F = K - s
                mode = F * pin
                for jj in range(F + 1):
                    tj = B[F, jj] * pw1[jj] * pw2[F - jj]
                    out[o + s + jj] += sv * tj
                    if tj < CUT and jj > mode:
                        break
        z = 0.0
        for k in range(S):
            z += out[o + k]
        zs[i] = z
        zc = z if z > EPS else EPS
        for k in range(S):
            v = out[o + k] / zc
            out[o + k] = v if v >= FLUSH else 0.0


@njit(cache=True)
def forward_pass(st, w, alpha0, split, green, dep, alphas, means, departed, flows, zs):
    """The whole horizon: alphas [H+1, NS], means [H+1, M], departed [H+1, D], flows
    [H, E], and the normalisers zs [H, M]."""
    H = split.shape[0]
    # element loops rather than slice assignments, whose shape-mismatch messages
    # compile numba's string formatting (seconds of a cold start)
    for x in range(alpha0.shape[0]):
        alphas[0, x] = alpha0[x]
    _means(st.loc_off, st.loc_S, alphas[0], means[0])
    for c in range(st.D):
        departed[0, c] = 0.0
    for t in range(H):
        flows_forward(st, w, alphas[t], split[t], green[t], dep[t], departed[t], means[t], flows[t])
        propagate_forward(st, w, alphas[t], flows[t], alphas[t + 1], zs[t])
        _means(st.loc_off, st.loc_S, alphas[t + 1], means[t + 1])
        for c in range(st.D):
            departed[t + 1, c] = departed[t, c]
        for q in range(len(st.dep_ev)):
            departed[t + 1, st.dep_ctrl[q]] += flows[t, st.dep_ev[q]]


# --------------------------------------------------------------------------- adjoint


@njit(cache=True, inline="always")
def _pin_backward(free, inflow, g_pin):
    """(g_free, g_inflow) of pin = inflow / max(max(free, inflow), EPS)."""
    mx = free if free > inflow else inflow
    den = mx if mx > EPS else EPS
    g_in = g_pin / den
    g_mx = -g_pin * inflow / (den * den) if mx >= EPS else 0.0
    if free > inflow:
        return g_mx, g_in
    if inflow > free:
        return 0.0, g_in + g_mx
    return 0.5 * g_mx, g_in + 0.5 * g_mx


@njit(cache=True)
def propagate_backward(st, w, a, anew, zs, g_new, g_a):
    """Adjoint of propagate_forward: g_new (w.r.t. the normalised marginals) into
    g_a (added) and w.g_leave, w.g_inm (set)."""
    M = st.M
    pw1, pw2, surv, B = w.pw1, w.pw2, w.surv, st.binom
    gs, gn = w.g_surv, w.g_nxt
    for i in range(M):
        o, S, K = st.loc_off[i], st.loc_S[i], st.loc_K[i]
        inflow = w.inm[i]
        nK = K if K < S - 1 else S - 1
        z = zs[i]
        zc = z if z > EPS else EPS
        # normalisation: new = nxt / zc, nxt = new * zc
        dot = 0.0
        for k in range(S):
            dot += g_new[o + k] * anew[o + k]
        corr = dot / zc if z >= EPS else 0.0  # sum g_new nxt / zc^2
        for k in range(S):  # a flushed entry passes no gradient
            gn[k] = (g_new[o + k] if anew[o + k] != 0.0 else 0.0) / zc - corr
            w.g_leave[o + k] = 0.0
        if st.loc_fam[i] == 1:
            sv = 0.0
            for k in range(w.lo[i], w.hi[i] + 1):
                kept = k - w.leave[o + k]
                sv += a[o + k] * (kept if kept > 0.0 else 0.0)
            free_raw = K - sv
            free = free_raw if free_raw > 0.0 else 0.0
            pin = _pin(free, inflow)
            mean = sv + free * pin
            Kc = K if K > 1 else 1
            th_raw = mean / Kc
            th = min(max(th_raw, 0.0), 1.0)
            tc = th if th > EPS else EPS
            u = 1.0 - th
            uc = u if u > EPS else EPS
            _powers(pw1, tc, nK)
            _powers(pw2, uc, K)
            gk, gm = 0.0, 0.0
            for k in range(nK + 1):
                v = gn[k] * B[K, k] * pw1[k] * pw2[K - k]
                gk += v * k
                gm += v * (K - k)
            g_th = (gk / tc if th >= EPS else 0.0) - (gm / uc if u >= EPS else 0.0)
            g_mean = g_th / Kc if (th_raw >= 0.0 and th_raw <= 1.0) else 0.0
            g_sv = g_mean
            g_free = g_mean * pin
            gf2, g_in = _pin_backward(free, inflow, g_mean * free)
            g_free += gf2
            if free_raw >= 0.0:
                g_sv -= g_free
            w.g_inm[i] = g_in
            for k in range(w.lo[i], w.hi[i] + 1):
                kept = k - w.leave[o + k]
                g_a[o + k] += g_sv * (kept if kept > 0.0 else 0.0)
                if kept >= 0.0:
                    w.g_leave[o + k] = -g_sv * a[o + k]
        else:
            # forward again: survivors
            free = _survivors(a, w.leave, o, S, K, w.lo[i], w.hi[i], B, pw1, pw2, surv)
            pin = _pin(free, inflow)
            pc = pin if pin > EPS else EPS
            u = 1.0 - pin
            uc = u if u > EPS else EPS
            _powers(pw1, pc, nK)
            _powers(pw2, uc, nK)
            g_pc, g_uc = 0.0, 0.0
            for s in range(S):
                gs[s] = 0.0
            for s in range(min(nK, w.hi[i]) + 1):
                if surv[s] < CUT:  # skipped by the forward: no gradient
                    continue
                F = K - s
                mode = F * pin
                U, Vj, Wj = 0.0, 0.0, 0.0
                for jj in range(F + 1):  # the forward's terms, to its cut
                    tj = B[F, jj] * pw1[jj] * pw2[F - jj]
                    v = gn[s + jj] * tj
                    U += v
                    Vj += v * jj
                    Wj += v * (F - jj)
                    if tj < CUT and jj > mode:
                        break
                gs[s] = U
                g_pc += surv[s] * Vj
                g_uc += surv[s] * Wj
            g_pin = (g_pc / pc if pin >= EPS else 0.0) - (g_uc / uc if u >= EPS else 0.0)
            g_free, g_in = _pin_backward(free, inflow, g_pin)
            w.g_inm[i] = g_in
            for s in range(S):
                f = K - s
                gs[s] += g_free * (f if f > 0 else 0)
            # thinning: B[k, s] = C(k, s) q^s p^(k - s)
            for k in range(w.lo[i], w.hi[i] + 1):
                ak = a[o + k]
                lv = w.leave[o + k]
                kc = k if k > 1 else 1
                p_raw = lv / kc
                p = min(max(p_raw, 0.0), 1.0)
                q = 1.0 - p
                pp = p if p > EPS else EPS
                qq = q if q > EPS else EPS
                _powers(pw1, pp, k)
                _powers(pw2, qq, k)
                U, Vs, Wk = 0.0, 0.0, 0.0
                for s in range(k + 1):
                    v = gs[s] * B[k, s] * pw2[s] * pw1[k - s]
                    U += v
                    Vs += v * s
                    Wk += v * (k - s)
                g_a[o + k] += U
                if ak == 0.0:
                    continue
                g_p = (ak * Wk / pp if p >= EPS else 0.0) - (ak * Vs / qq if q >= EPS else 0.0)
                if p_raw >= 0.0 and p_raw <= 1.0:
                    w.g_leave[o + k] = g_p / kc


@njit(cache=True)
def flows_backward(st, w, a, split, green, dep, departed, g_a, g_split, g_green, g_dep, g_departed):
    """Adjoint of flows_forward given w.g_leave, w.g_flows: gradients added to g_a
    (sender and receiver views, the release rule's present), g_split, g_green, g_dep
    and g_departed (the departures so far, read by the release rule)."""
    M, E, SL = st.M, st.E, st.SL
    S1 = SL + 1
    for r in range(len(st.link_loc)):  # the columns flows_forward filled
        i = st.link_loc[r]
        for y in range(w.lo[i], w.hi[i] + 2):
            w.g_F[r * S1 + y] = 0.0
            w.g_T[r * S1 + y] = 0.0
    for i in range(M):
        w.g_D[i] = 0.0
        w.g_pdep[i] = 0.0
    for e in range(E):
        w.g_dem[e] = 0.0
        w.g_gE[e] = 0.0
    GM = st.GM
    for i in range(M):
        if st.loc_fast[i]:
            o, S, so, gb = st.loc_off[i], st.loc_S[i], st.grid_soff[i], i * GM
            for g in range(GM):
                w.l1[gb + g] = 0.0
                w.aacc[gb + g] = 0.0
            w.bacc[i] = 0.0
            for k in range(w.lo[i], w.hi[i] + 1):
                v = k * w.g_leave[o + k]
                w.l1[gb + st.grid_c0[so + k]] += st.grid_w0[so + k] * v
                w.l1[gb + st.grid_c1[so + k]] += st.grid_w1[so + k] * v
    # flows[e] = sum_k q acc; leave[k] += acc; acc = d rhof (into links) or d
    for e in range(E):
        i, j = st.ev_src[e], st.ev_dst[e]
        o, S, doff = st.loc_off[i], st.loc_S[i], st.ev_doff[e]
        gf = w.g_flows[e]
        nc = st.ev_nc[e]
        if st.ev_fast[e]:
            # g_rhof_k = c k (g_leave_k + gf a_k), so g_rho_g = c (l1_g + gf m1_g); the
            # sender's gradient gf c k rhof_k gathers per location in aacc
            r = st.linkrow[j]
            roff = st.ev_roff[e]
            goff, gb = st.loc_goff[i], i * GM
            sp, pd = split[e], w.pdep[i]
            cc = sp * pd
            kd = 0.0
            for c in range(w.glo[i], w.ghi[i] + 1):
                rh = w.rho[roff + c]
                lm = w.l1[gb + c] + gf * w.m1[gb + c]
                kd += rh * lm
                w.aacc[gb + c] += gf * cc * rh
                gr = cc * lm
                # the acceptance lookup's adjoint, written out here and in the per-count
                # loop below: as a helper it took the tuples and ran 5x slower (see the test)
                x = w.dv[roff + c]
                if x > 0:
                    xp = x if x > EPS else EPS
                    idx = _ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j])
                    w.g_F[r * S1 + idx] += gr
                    w.g_T[r * S1 + idx] += gr / xp
                    gx = -gr * w.T[r * S1 + idx] / (xp * xp) if x >= EPS else 0.0
                    w.g_D[j] += gx
                    w.g_dem[e] -= gx
                    kd += st.grid_k[goff + c] * gx
                else:
                    w.g_F[r * S1 + w.hi[j] + 1] += gr
            w.g_kd[e] = kd
            continue
        for k in range(w.lo[i], w.hi[i] + 1):
            gacc = w.g_leave[o + k] + gf * a[o + k]
            if nc > 0:
                rk = w.rhof[doff + k]
                g_a[o + k] += gf * w.d[doff + k] * rk
                w.g_d[doff + k] = gacc * rk
                w.g_rhof[doff + k] = gacc * w.d[doff + k]
            else:
                g_a[o + k] += gf * w.d[doff + k]
                w.g_d[doff + k] = gacc
        if nc > 0:
            r = st.linkrow[j]
            roff = st.ev_roff[e]
            G = st.loc_G[i]
            grho = w.g_rho
            if G > 0:  # the hat interpolation, transposed
                so = st.grid_soff[i]
                for c in range(nc):
                    grho[c] = 0.0
                for k in range(w.lo[i], w.hi[i] + 1):
                    g = w.g_rhof[doff + k]
                    grho[st.grid_c0[so + k]] += g * st.grid_w0[so + k]
                    grho[st.grid_c1[so + k]] += g * st.grid_w1[so + k]
            c0, c1 = (w.glo[i], w.ghi[i] + 1) if G > 0 else (w.lo[i], w.hi[i] + 1)
            for c in range(c0, c1):
                if G > 0:
                    gr = grho[c]
                    kk = st.grid_k[st.loc_goff[i] + c]
                else:
                    gr = w.g_rhof[doff + c]
                    kk = c
                x = w.dv[roff + c]
                if x > 0:
                    xp = x if x > EPS else EPS
                    idx = _ystar_index(st.link_cap[r], st.link_stor[r], SL, xp, w.lo[j], w.hi[j])
                    w.g_F[r * S1 + idx] += gr
                    w.g_T[r * S1 + idx] += gr / xp
                    gx = -gr * w.T[r * S1 + idx] / (xp * xp) if x >= EPS else 0.0
                    w.g_D[j] += gx
                    w.g_dem[e] -= gx
                    w.g_d[doff + kk] += gx
                else:
                    w.g_F[r * S1 + w.hi[j] + 1] += gr
    # the tables' cumulative sums, back to the receivers' marginals
    for r in range(len(st.link_loc)):
        i = st.link_loc[r]
        o, l, h = st.loc_off[i], w.lo[i], w.hi[i]
        acc = 0.0
        for y in range(h, l - 1, -1):
            acc += w.g_F[r * S1 + y + 1]
            g_a[o + y] += acc
        acc = 0.0
        for y in range(l, h + 1):
            acc += w.g_T[r * S1 + y]
            g_a[o + y] += acc * st.recv[r, y]
    # D[j] = sum dem; dem[e] = sum_k q d
    for e in range(E):
        gdm = w.g_dem[e] + w.g_D[st.ev_dst[e]]
        i = st.ev_src[e]
        if st.ev_fast[e]:  # sum_k k g_d[k], then d_k = split pdep k
            kd = w.g_kd[e] + gdm * w.mean_src[i]
            g_split[e] += kd * w.pdep[i]
            w.g_pdep[i] += kd * split[e]
            w.bacc[i] += gdm * split[e] * w.pdep[i]
            continue
        o, S, doff = st.loc_off[i], st.loc_S[i], st.ev_doff[e]
        for k in range(w.lo[i], w.hi[i] + 1):
            w.g_d[doff + k] += gdm * a[o + k]
            g_a[o + k] += gdm * w.d[doff + k]
    # d = min(split sigma, g cap) (signalised) or split sigma
    for i in range(M):
        if st.loc_fast[i]:
            o, S, so, gb = st.loc_off[i], st.loc_S[i], st.grid_soff[i], i * GM
            bb = w.bacc[i]
            for k in range(w.lo[i], w.hi[i] + 1):
                g_a[o + k] += k * (w.aacc[gb + st.grid_c0[so + k]] * st.grid_w0[so + k]
                                   + w.aacc[gb + st.grid_c1[so + k]] * st.grid_w1[so + k] + bb)
    for e in range(E):
        if st.ev_fast[e]:
            continue
        i = st.ev_src[e]
        S, doff = st.loc_S[i], st.ev_doff[e]
        sig_ev = st.has_g and st.ev_sig[e]
        gv = w.gE[e] if sig_ev else 0.0
        capv = gv * st.ev_cap[e]
        gsp, ggv = 0.0, 0.0
        link = st.is_link[i]
        for k in range(w.lo[i], w.hi[i] + 1):
            gd = w.g_d[doff + k]
            sg = _sending(st.is_link[i], st.p_ff[i], st.capc[i], k, w.pdep[i])
            x = split[e] * sg
            if sig_ev:  # d = min(min(x, at), capv), ties split as torch's minimum
                free = k * st.p_ff[i]
                at = gv * split[e] * free
                t1 = _tie(x, at)
                t2 = _tie(min(x, at), capv)
                graw = gd * t2 * t1
                g_at = gd * t2 * (1.0 - t1)
                gsp += g_at * gv * free
                ggv += g_at * split[e] * free + gd * (1.0 - t2) * st.ev_cap[e]
            else:
                graw = gd
            gsp += graw * sg
            if not link:
                w.g_pdep[i] += graw * split[e] * k
        g_split[e] += gsp
        if sig_ev:
            w.g_gE[e] += ggv
    if st.has_g:
        for q in range(len(st.ph_e)):
            e = st.ph_e[q]
            if w.gE_raw[e] <= 1.0:
                g_green[st.ph_p[q]] += w.g_gE[e]
    # departure probabilities
    for i in range(M):
        c = st.dep_of_loc[i]
        if c < 0:
            continue
        raw = w.pdep_raw[i]
        if not (raw >= 0.0 and raw <= 1.0):
            continue
        g = w.g_pdep[i]
        if st.planned:
            br = w.dprob_raw[c]
            if not (br >= 0.0 and br <= 1.0):
                continue
            pres = w.present[c]
            if pres > PRESENT_EPS:
                g_due = g / pres
                g_dep[c] += g_due
                g_departed[c] -= g_due
                g_pres = -g * (dep[c] - departed[c]) / (pres * pres)
                io = st.loc_off[st.dep_pos[c]]
                for k in range(st.loc_S[st.dep_pos[c]]):
                    g_a[io + k] += g_pres * k
        else:
            g_dep[c] += g


@njit(cache=True)
def adjoint_pass(st, w, alphas, means, departed, flows, zs, split, green, dep, g_means, g_departed, g_flows,
                 g_split, g_green, g_dep):
    """Reverse sweep: dL/d split [H, E], green [H, P], dep [H, D] (set) from dL/d
    means [H+1, M], departed [H+1, D], flows [H, E]."""
    H = split.shape[0]
    NS = alphas.shape[1]
    gA = np.zeros(NS)  # w.r.t. alpha_{t+1}
    gA_t = np.zeros(NS)
    gdep = np.zeros(st.D)  # w.r.t. departed_{t+1}
    for c in range(st.D):
        gdep[c] = g_departed[H, c]
    flows_t = np.zeros(st.E)
    for t in range(H - 1, -1, -1):
        # the means of alpha_{t+1}
        for i in range(st.M):
            o = st.loc_off[i]
            gm = g_means[t + 1, i]
            for k in range(st.loc_S[i]):
                gA[o + k] += gm * k
        flows_forward(st, w, alphas[t], split[t], green[t], dep[t], departed[t], means[t], flows_t)
        _inflows(st.ev_dst, flows[t], w.inm)
        for x in range(NS):
            gA_t[x] = 0.0
        propagate_backward(st, w, alphas[t], alphas[t + 1], zs[t], gA, gA_t)
        for e in range(st.E):
            w.g_flows[e] = g_flows[t, e] + w.g_inm[st.ev_dst[e]]
        for q in range(len(st.dep_ev)):
            w.g_flows[st.dep_ev[q]] += gdep[st.dep_ctrl[q]]
        for x in range(g_split.shape[1]):  # element loops: see forward_pass
            g_split[t, x] = 0.0
        for x in range(g_green.shape[1]):
            g_green[t, x] = 0.0
        for x in range(g_dep.shape[1]):
            g_dep[t, x] = 0.0
        flows_backward(st, w, alphas[t], split[t], green[t], dep[t], departed[t], gA_t, g_split[t], g_green[t], g_dep[t], gdep)
        for c in range(st.D):
            gdep[c] += g_departed[t, c]
        gA, gA_t = gA_t, gA

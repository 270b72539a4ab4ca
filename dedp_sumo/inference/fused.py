"""The fused engine: a whole mean-field forward pass in one compiled call, and its adjoint.

For a policy that gives every step's controls without the state (``step_controls(t)``,
the table policy), the pass needs no Python per step: the controls of all steps are
stacked into ``split [H, E]``, ``green [H, P]`` (through ``SignalTiming.green_at`` in
torch when cycle timing is on) and ``dep_prob`` or ``planned [H, D]``, and the
kernels loop over steps and buckets: the C++ ones (:mod:`~dedp_sumo.inference.native`,
built at install where a compiler is found) or their numba twin
(:mod:`~dedp_sumo.inference.fused_kernels`, compiled at the first pass and cached).  The pass is
one ``torch.autograd.Function`` whose backward is the hand-written reverse sweep, so
the objective built on its means and departures differentiates as before.

The kernels compute in float64 whatever the model's dtype; outputs come back in it.
:func:`fused_for` decides whether a pass can run here (see there); otherwise the
caller keeps the torch path, the reference and the CUDA path.
"""
from __future__ import annotations

import logging
import math

import numpy as np
import torch

from dedp_sumo.inference.fused_layout import Static, Work

log = logging.getLogger(__name__)

#: exact buckets above this many states stay on the torch path: their binomial
#: coefficients (built as floats) would overflow
MAX_STATES = 1024

_MODULES: dict = {}  # kind -> the kernels module, or None once its import failed
_ERRORS: dict[str, str] = {}  # kind -> why its import failed
_SAID: set[str] = set()  # the fallbacks already said


def _load(kind: str):
    if kind not in _MODULES:
        try:
            if kind == "native":
                from dedp_sumo.inference import native as mod
            else:
                from dedp_sumo.inference import fused_kernels as mod
            _MODULES[kind] = mod
        except Exception as e:  # not built, or numba missing or broken
            _MODULES[kind] = None
            _ERRORS[kind] = f"{type(e).__name__}: {e}"
    return _MODULES[kind]


def _say(key: str, line: str):
    if key not in _SAID:
        _SAID.add(key)
        log.warning(line)


def kernels(kind: str = "auto"):
    """(kind, module) of the kernels that run a fused pass, or None: the torch path.
    "auto" takes the C++ kernels where the install built them, else numba's; each
    fallback is said once, in one log line."""
    if kind in ("auto", "native") and _load("native"):
        return "native", _MODULES["native"]
    if kind in ("auto", "numba") and _load("numba"):
        if kind == "auto":
            err = _ERRORS["native"]
            why = err.split(": ", 1)[1] if ": stale: " in err else (
                "not built at install (no C++ compiler?); to build them, install one and rerun pip install")
            _say("numba", f"fused engine: the C++ kernels are {why}; numba's compile at the first pass instead "
                          "(about 30 s, then cached)")
        return "numba", _MODULES["numba"]
    tried = [k for k in ("native", "numba") if kind in ("auto", k)]
    _say("torch", f"fused engine unavailable ({'; '.join(_ERRORS[k] for k in tried)}); using the torch path")
    return None


def _np(x, dtype=np.float64):
    if isinstance(x, torch.Tensor):
        x = x.detach().cpu().numpy()
    return np.ascontiguousarray(np.asarray(x), dtype=dtype)


def _hats(W: np.ndarray):
    """Per own count k, the (at most two) grid points whose hat functions cover it in
    the interpolation weights W [G, S]: (c0, c1, w0, w1), each [S]."""
    G, S = W.shape
    c0, c1 = np.zeros(S, np.int64), np.zeros(S, np.int64)
    w0, w1 = np.zeros(S), np.zeros(S)
    for k in range(S):
        nz = np.nonzero(W[:, k])[0]
        if len(nz) > 2:
            raise ValueError("an interpolation column with more than two weights")
        if len(nz):
            c0[k], w0[k] = nz[0], W[nz[0], k]
            c1[k] = nz[-1]
            w1[k] = W[nz[-1], k] if len(nz) == 2 else 0.0
    return c0, c1, w0, w1


class FusedEngine:
    """An Engine's static tables as numpy arrays, with the workspace of one step."""

    def __init__(self, engine, kind: str, kernels):
        #: "native" or "numba", and its module (forward_pass, adjoint_pass)
        self.kind, self.kernels = kind, kernels
        cm, ix = engine.cm, engine.index
        self.cm, self.engine = cm, engine
        M, E = cm.M, cm.E
        loc_off = np.zeros(M, np.int64)
        loc_S = np.zeros(M, np.int64)
        loc_fam = np.zeros(M, np.int64)
        loc_G = np.zeros(M, np.int64)
        loc_goff = np.zeros(M, np.int64)
        grid_soff = np.zeros(M, np.int64)
        grid_k, hats = [], []
        ng = ns = 0
        Gmax = 1
        off = 0
        self.blocks = []  # per bucket: (offset, n, S) in the flat state vector
        for b in cm.buckets:
            n, S = b.stop - b.start, b.size
            self.blocks.append((off, n, S))
            loc_off[b.start:b.stop] = off + S * np.arange(n)
            loc_S[b.start:b.stop] = S
            if b.family == "binomial":
                loc_fam[b.start:b.stop] = 1
                grid = ix.accept_grid.get(b.size)
                if grid is not None:
                    gk, W = _np(grid[0], np.int64), _np(grid[1])
                    loc_G[b.start:b.stop] = len(gk)
                    loc_goff[b.start:b.stop] = ng
                    grid_soff[b.start:b.stop] = ns
                    grid_k.append(gk)
                    hats.append(_hats(W))
                    ng += len(gk)
                    ns += S
                    Gmax = max(Gmax, len(gk))
            off += n * S
        self.NS = off
        self.Smax = max(b.size for b in cm.buckets)
        src, dst = _np(cm.src, np.int64), _np(cm.dst, np.int64)
        is_link = _np(cm.is_link, np.bool_)
        ev_doff = np.concatenate([[0], np.cumsum(loc_S[src])]).astype(np.int64)
        to_link = is_link[dst]
        ev_nc = np.where(to_link, np.where(loc_G[src] > 0, loc_G[src], loc_S[src]), 0).astype(np.int64)
        ev_roff = np.concatenate([[0], np.cumsum(ev_nc)]).astype(np.int64)
        dep_of_loc = _np(engine.dep_of_loc, np.int64)
        dep_of_loc = np.where(dep_of_loc >= engine.n_dep, -1, dep_of_loc)
        Sb = self.Smax
        binom = np.zeros((Sb, Sb))
        for nn in range(Sb):
            for kk in range(nn + 1):
                binom[nn, kk] = float(math.comb(nn, kk))
        SL = int(ix.link_size)
        L = int(ix.link_rows.numel())
        ND, NR = int(ev_doff[-1]), int(ev_roff[-1])
        D = engine.n_dep
        P = int(cm.phase_signal.numel())
        f64 = lambda n: np.zeros(n)
        has_g = bool(cm.ev_phase_e.numel())
        sig = _np(cm.signal_event, np.bool_)
        # the moment form: binomial facilities with a grid, sending into links unsignalised
        loc_fast = (loc_fam == 1) & (loc_G > 0) & ~is_link
        ev_fast = loc_fast[src] & (ev_nc > 0) & ~(sig & has_g)
        loc_fast = np.zeros(M, np.bool_)
        loc_fast[src[ev_fast]] = True
        GM = Gmax
        self.static = Static(
            M=M, E=E, P=P, D=D, NS=self.NS, SL=SL, has_g=has_g, planned=False,
            loc_off=loc_off, loc_S=loc_S, loc_K=_np(cm.K, np.int64), loc_fam=loc_fam, loc_G=loc_G, loc_goff=loc_goff,
            is_link=is_link, p_ff=_np(cm.p_ff), capc=_np(cm.cap_step.clamp(max=1e12)), linkrow=_np(ix.link_row, np.int64),
            dep_of_loc=dep_of_loc, ev_src=src, ev_dst=dst, ev_sig=sig, ev_cap=_np(cm.sig_cap), ev_doff=ev_doff[:-1].copy(),
            ev_roff=ev_roff[:-1].copy(), ev_nc=ev_nc, ph_e=_np(cm.ev_phase_e, np.int64), ph_p=_np(cm.ev_phase_p, np.int64),
            link_loc=_np(ix.link_rows, np.int64), recv=_np(ix.receive_links).reshape(L, SL), link_cap=_np(ix.link_cap),
            link_stor=_np(ix.link_storage), dep_pos=_np(engine.dep_pos, np.int64), dep_ev=_np(engine.dep_events, np.int64),
            dep_ctrl=_np(engine.dep_events_ctrl, np.int64), binom=binom,
            grid_k=np.concatenate(grid_k) if grid_k else np.zeros(0, np.int64),
            **{f"grid_{x}": (np.concatenate([h[j] for h in hats]) if hats else np.zeros(0, np.int64 if j < 2 else np.float64))
               for j, x in enumerate(("c0", "c1", "w0", "w1"))}, grid_soff=grid_soff,
            ev_fast=ev_fast, loc_fast=loc_fast, GM=GM,
        )
        T1 = L * (SL + 1)
        self.work = Work(
            pdep=f64(M), pdep_raw=f64(M), gE=f64(E), gE_raw=f64(E), d=f64(ND), dem=f64(E), Dm=f64(M), F=f64(T1), T=f64(T1),
            dv=f64(NR), rho=f64(NR), rhof=f64(ND), leave=f64(self.NS), inm=f64(M), pw1=f64(Sb + 1), pw2=f64(Sb + 1),
            surv=f64(Sb), dprob_raw=f64(D), present=f64(D),
            g_d=f64(ND), g_dem=f64(E), g_D=f64(M), g_F=f64(T1), g_T=f64(T1), g_rhof=f64(ND), g_leave=f64(self.NS),
            g_inm=f64(M), g_pdep=f64(M), g_gE=f64(E), g_flows=f64(E), g_surv=f64(Sb), g_nxt=f64(Sb), g_rho=f64(Gmax),
            m1=f64(M * GM), racc=f64(M * GM), l1=f64(M * GM), aacc=f64(M * GM), bacc=f64(M), g_kd=f64(E), mean_src=f64(M),
            lo=np.zeros(M, np.int64), hi=np.zeros(M, np.int64), glo=np.zeros(M, np.int64), ghi=np.zeros(M, np.int64),
        )
        a0 = np.zeros(self.NS)
        x0 = _np(cm.x0)
        for i in range(M):
            a0[loc_off[i] + min(int(round(x0[i])), loc_S[i] - 1)] = 1.0
        self.alpha0 = a0

    def run(self, planned: bool, split: torch.Tensor, green: torch.Tensor, dep: torch.Tensor):
        """(means [H+1, M], departed [H+1, D], flows [H, E], alphas [H+1, NS] float64
        numpy); differentiable in split, green and dep."""
        return _FusedPass.apply(self, planned, split, green, dep)

    def alphas_per_bucket(self, alphas: np.ndarray) -> list[list[torch.Tensor]]:
        """[H+1] x buckets x [n, S] views of the flat marginals, in the model's dtype."""
        A = torch.from_numpy(alphas).to(self.cm.dtype)
        per_b = [A[:, o:o + n * S].view(-1, n, S) for o, n, S in self.blocks]
        return [[pb[t] for pb in per_b] for t in range(A.shape[0])]


class _FusedPass(torch.autograd.Function):
    @staticmethod
    def forward(ctx, fe: FusedEngine, planned: bool, split, green, dep):
        K = fe.kernels
        st = fe.static._replace(planned=bool(planned))
        sp, gr, dp = _np(split), _np(green), _np(dep)
        H, cm = sp.shape[0], fe.cm
        alphas = np.empty((H + 1, fe.NS))
        means = np.empty((H + 1, cm.M))
        departed = np.empty((H + 1, st.D))
        flows = np.empty((H, cm.E))
        zs = np.empty((H, cm.M))
        K.forward_pass(st, fe.work, fe.alpha0, sp, gr, dp, alphas, means, departed, flows, zs)
        ctx.fe, ctx.st = fe, st
        ctx.saved = (alphas, means, departed, flows, zs, sp, gr, dp)
        ctx.dtypes = (split.dtype, green.dtype, dep.dtype)
        out = lambda x: torch.from_numpy(x).to(cm.dtype)
        ctx.mark_non_differentiable(alphas_t := torch.from_numpy(alphas))
        return out(means), out(departed), out(flows), alphas_t

    @staticmethod
    def backward(ctx, g_means, g_departed, g_flows, _g_alphas):
        K = ctx.fe.kernels
        alphas, means, departed, flows, zs, sp, gr, dp = ctx.saved
        z = lambda g, like: np.zeros_like(like) if g is None else _np(g)
        gm, gd, gf = z(g_means, means), z(g_departed, departed), z(g_flows, flows)
        g_split, g_green, g_dep = np.zeros_like(sp), np.zeros_like(gr), np.zeros_like(dp)
        K.adjoint_pass(ctx.st, ctx.fe.work, alphas, means, departed, flows, zs, sp, gr, dp, gm, gd, gf,
                       g_split, g_green, g_dep)
        t = lambda x, dt: torch.from_numpy(x).to(dt)
        return None, None, t(g_split, ctx.dtypes[0]), t(g_green, ctx.dtypes[1]), t(g_dep, ctx.dtypes[2])


def schedule(engine, policy):
    """All steps' controls of a policy that gives them without the state, stacked:
    (planned, split [H, E], green [H, P] as each step sees it, dep [H, D]); None when
    some step's controls depend on the state."""
    fn = getattr(policy, "step_controls", None)
    if fn is None:
        return None
    cm = engine.cm
    ctrls = []
    for t in range(cm.H):
        c = fn(t)
        if c is None:
            return None
        ctrls.append(c)
    if not ctrls:
        return None
    planned = ctrls[0].dep_prob is None
    if any((c.dep_prob is None) != planned for c in ctrls) or (planned and any(c.planned is None for c in ctrls)):
        return None
    split = torch.stack([c.split for c in ctrls])
    green = torch.stack([c.green for c in ctrls])
    dep = torch.stack([c.planned if planned else c.dep_prob for c in ctrls])
    if engine.timing is not None and green.numel():
        stack = lambda xs: None if xs[0] is None else torch.stack(xs)
        scale = stack([c.cycle_scale for c in ctrls])
        shift = stack([c.offset_shift for c in ctrls])
        t = torch.arange(cm.H, dtype=green.dtype, device=green.device)[:, None]
        green = engine.timing.green_at(green, t, scale, shift)
    return planned, split, green, dep


def plan(engine, policy, betas):
    """(FusedEngine, schedule) when this pass runs fused, else why it runs on the
    torch path (a short phrase, or None where the engine option is "torch"): it runs
    fused with the engine option "fused", in mean field (betas None), on the CPU, with
    the prefix-form acceptance, where fused kernels load, the supports are within
    MAX_STATES and the policy's controls form a schedule."""
    if getattr(engine.options, "engine", "torch") != "fused":
        return None
    if betas is not None:
        return "EP-tilted pass"
    if engine.cm.device.type != "cpu":
        return f"device {engine.cm.device.type}"
    if engine.index.accept_impl != "prefix":  # the dense acceptance is the torch path's reference
        return "dense acceptance"
    if getattr(policy, "step_controls", None) is None:  # before the tables and numba are built
        return "state-dependent policy"
    ks = kernels(getattr(engine.options, "kernels", "auto"))
    if ks is None:
        return "no fused kernels"
    if any(b.size > MAX_STATES for b in engine.cm.buckets):  # before FusedEngine builds its coefficients
        return f"a support above {MAX_STATES} states"
    fe = getattr(engine, "_fused", None)
    if fe is None or fe.kind != ks[0]:
        fe = engine._fused = FusedEngine(engine, *ks)
    sched = schedule(engine, policy)
    return "state-dependent policy" if sched is None else (fe, sched)


def fused_for(engine, policy, betas):
    """(FusedEngine, schedule) when this pass can run fused (see :func:`plan`), else
    None: the torch path."""
    p = plan(engine, policy, betas)
    return p if isinstance(p, tuple) else None

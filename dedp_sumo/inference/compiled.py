"""The model as tensors: what the inference and the samplers compute with.

Locations are reordered into *buckets* of similar support size (the count of a
location lives on 0..K_m), so that each bucket's marginals form one dense
``[n_b, S_b]`` tensor and its kernels one batched matrix product.  All flat
per-location vectors use the bucketed order; ``order`` maps back to model indices.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from dedp_sumo.inference.options import EngineOptions
from dedp_sumo.model.core import Model
from dedp_sumo.model.reward import reward_weights


@dataclass
class Bucket:
    """Locations ``start:stop`` of the flat order, with supports padded to ``size``."""

    start: int
    stop: int
    size: int  # number of states (K_max + 1)
    K: torch.Tensor  # [n] per-location max count
    log_binom_thin: torch.Tensor  # [S, S] log C(k, s), -inf above the diagonal
    log_binom_arrive: torch.Tensor  # [n, S, S] log C(K-s, k'-s), -inf where impossible ([0] for binomial buckets)
    valid: torch.Tensor  # [n, S] bool, k <= K
    #: "exact": the full projected kernel (thinning x arrivals, [n, S, S]);
    #: "binomial": the marginal is projected on Binomial(K, m / K) after every step
    family: str = "exact"
    log_binom_K: torch.Tensor | None = None  # [n, S] log C(K, k), -inf above K (binomial buckets)

    def __post_init__(self):
        # [S, S] constants of the own kernels: ``departing[k, s] = (k - s)^+`` leave when
        # s of k stay, ``arriving[s, k'] = (k' - s)^+`` arrive.  Inductor vectorises a
        # loaded operand but computes such an index expression lane by lane, so loading
        # them is faster for the same values
        s = torch.arange(self.size, device=self.log_binom_thin.device, dtype=self.log_binom_thin.dtype)
        self.departing = (s[:, None] - s[None, :]).clamp(min=0)
        self.arriving = self.departing.T.contiguous()

    @property
    def kernel_entries(self) -> int:
        """Kernel entries one step computes: the cost unit of a step."""
        n = self.stop - self.start
        return n * self.size * self.size if self.family == "exact" else n * self.size


@dataclass
class CompiledModel:
    M: int
    E: int
    H: int  # steps
    dt: float
    order: np.ndarray  # flat position -> model location index
    position: np.ndarray  # model location index -> flat position
    buckets: list[Bucket]
    is_link: torch.Tensor  # [M] bool
    p_ff: torch.Tensor  # [M] free-flow probability of leaving a link within one step
    cap_step: torch.Tensor  # [M] vehicles per step a link can send (inf for facilities)
    storage: torch.Tensor  # [M] vehicles a link holds (inf for facilities)
    K: torch.Tensor  # [M]
    src: torch.Tensor  # [E] flat positions
    dst: torch.Tensor  # [E]
    split0: torch.Tensor  # [E] demand splits
    departure: torch.Tensor  # [E] departure control index or -1
    diverge: torch.Tensor  # [E] diverge index or -1
    signal_event: torch.Tensor  # [E] bool
    x0: torch.Tensor  # [M] initial counts
    reward: torch.Tensor  # [M, H+1] reward per individual
    n_departures: int
    n_diverges: int
    # signals: per green phase (flattened over all signals)
    phase_signal: torch.Tensor  # [P] signal index of each green phase
    phase_min: torch.Tensor  # [P] min green share of the cycle
    phase_max: torch.Tensor  # [P]
    phase_default: torch.Tensor  # [P] the program's own green share
    signal_green: torch.Tensor  # [n_signals] share of the cycle that is green time
    # event -> phase incidence (COO): event e is green during phase p
    ev_phase_e: torch.Tensor
    ev_phase_p: torch.Tensor
    #: [E] vehicles per step a signalised move discharges in a whole cycle of green: its
    #: share of its link's lanes (lane_shares) times the link's capacity
    sig_cap: torch.Tensor
    device: torch.device
    dtype: torch.dtype

    @property
    def kernel_entries(self) -> int:
        return sum(b.kernel_entries for b in self.buckets)

    def to_model_order(self, flat: torch.Tensor) -> torch.Tensor:
        """Reorder a tensor whose first axis is flat order into model order."""
        return flat[torch.as_tensor(self.position, device=flat.device)]


def link_storage(loc, step_s: float) -> float:
    """The vehicles a link holds in the model: its jam storage, and for a link shorter
    than half a step at least what its capacity passes in one step.  An OSM fragment of
    0.2 m stores 0.1 vehicles; as its own location it would pass 0.1 a step where SUMO's
    vehicles overlap it at full flow.  Longer links and cells keep their storage."""
    per_step = loc.flow_capacity_vps * step_s
    if loc.free_flow_time_s < 0.5 * step_s and math.isfinite(per_step):
        return max(loc.storage_veh, per_step)
    return loc.storage_veh


def support_sizes(model: Model) -> np.ndarray:
    """K_m: the largest count a location can hold.

    Facilities hold at most the agents whose plans use them; links at most their
    storage, and never more than the population (the truncation is the physical
    bound, not a guess from observed counts).
    """
    users = np.zeros(len(model.locations))
    for ag in model.agents:
        for f in {a.facility for a in ag.activities}:
            users[f] += 1
    total = max(len(model.agents), 1)
    K = np.empty(len(model.locations), dtype=np.int64)
    for i, l in enumerate(model.locations):
        if l.is_link:
            K[i] = max(1, min(total, int(math.ceil(link_storage(l, model.time.step_s)))))
        else:
            K[i] = max(1, int(users[i]))
    return K


#: the least share of a shared lane's flow a move gets by its turning share (so that a
#: move the scenario's demand does not use still discharges when a policy sends traffic)
MIN_LANE_SHARE = 0.05


def lane_shares(model: Model) -> np.ndarray:
    """``[E]``: each move's share of its source link's saturation flow at a signal.

    Movements that share an approach's lanes share their flow (the HCM's lane groups):
    a lane's flow goes to the moves it serves by their turning shares (at least
    MIN_LANE_SHARE each), and a move gets its lanes' parts over the link's lanes.  A
    move with lanes of its own (a turn pocket) gets their whole flow.  Where the lanes
    are not known (MATSim, older model files) a move gets the link's whole flow."""
    share = np.ones(len(model.events))
    by_src: dict[int, list[int]] = {}
    for i, e in enumerate(model.events):
        if e.lanes:
            by_src.setdefault(e.src, []).append(i)
    for src, evs in by_src.items():
        lanes = sorted({ln for i in evs for ln in model.events[i].lanes})
        n = max(len(lanes), int(round(model.locations[src].lanes)) or 1)
        w = {i: max(model.events[i].split, MIN_LANE_SHARE) for i in evs}
        on = {ln: sum(w[i] for i in evs if ln in model.events[i].lanes) for ln in lanes}
        for i in evs:
            share[i] = sum(w[i] / on[ln] for ln in model.events[i].lanes) / n
    return share


#: facilities with this many states or more use the binomial family (see compile_model)
BINOMIAL_FACILITY_STATES = 32


def _bucket_sizes(K: np.ndarray, ladder: str = "pow2") -> np.ndarray:
    """Round supports up to form buckets: to the next power of two (``"pow2"``), or to
    the next of 4, 6, 8, 12, 16, 24, ... (``"pow1.5"``, powers of two and 3/4 of them;
    at least 4 either way).  Padded states carry no probability, so the ladder changes
    only the work: a full kernel costs S^2 entries, and the finer ladder cuts the
    padding of the links' kernels."""
    x = np.asarray(K, dtype=np.int64) + 1
    p = (2 ** np.ceil(np.log2(np.maximum(x, 1)))).astype(np.int64)
    if ladder == "pow1.5":
        p = np.where((x <= 3 * p // 4) & (p % 4 == 0), 3 * p // 4, p)
    elif ladder != "pow2":
        raise ValueError(f"bucket ladder {ladder!r}: choose pow2 or pow1.5")
    return np.maximum(4, p)


#: the default bucket ladder (see _bucket_sizes)
BUCKET_LADDER = "pow1.5"
#: full-kernel buckets take their members' largest support, not the ladder's size



def compile_model(model: Model, device: str | torch.device = "cpu", dtype=torch.float32,
                  binomial_facility_states: int | None = BINOMIAL_FACILITY_STATES,
                  bucket_ladder: str | None = None, fit_buckets: bool | None = None) -> CompiledModel:
    """``binomial_facility_states``: facilities whose support, rounded up to a power of
    two, has at least this many states carry a
    Binomial(K, m / K) marginal instead of a free one (``None``: every location exact).

    A facility's rates are linear in its count (each occupant leaves on its own), so
    its mean evolves exactly under the projection and the reward, linear in the count,
    only sees the mean; what the projection changes is the spread, and the binomial
    is the widest spread with that mean.  It turns the facility's O(S^2) kernel into
    O(S): on a city the facilities, whose supports are their number of users, hold
    most of the kernel entries.
    """
    if model.road_cells and not model.cell_model:
        raise ValueError(f"model {model.name}: its links move as cells; compile with_cells(model).model (model/cells.py)")
    dev = torch.device(device)
    M = len(model.locations)
    K = support_sizes(model)
    pow2 = _bucket_sizes(K, "pow2")
    is_fac = np.array([not l.is_link for l in model.locations])
    binom = is_fac & (pow2 >= binomial_facility_states) if binomial_facility_states is not None else np.zeros(M, bool)
    # the ladder applies to the full kernels (S^2 entries) only: a binomial bucket costs
    # O(S), and its acceptance grid spans its padded support, so keeping those on
    # powers of two keeps every number of the power-of-two layout
    sizes = np.where(binom, pow2, _bucket_sizes(K, bucket_ladder or BUCKET_LADDER))
    order = np.lexsort((np.arange(M), binom, sizes))
    position = np.empty(M, dtype=np.int64)
    position[order] = np.arange(M)
    buckets = []
    start = 0
    lg = lambda x: torch.lgamma(x.to(torch.float64) + 1)
    for size, fam_binom in sorted({(int(sizes[i]), bool(binom[i])) for i in range(M)}):
        n = int(((sizes == size) & (binom == fam_binom)).sum())
        Kb = torch.as_tensor(K[order[start:start + n]], device=dev)
        if not fam_binom and (EngineOptions.from_env().fit_buckets if fit_buckets is None else fit_buckets):
            # the ladder groups the locations; a full kernel needs only its members'
            # largest support, and its entries grow with the square of the states
            size = max(4, int(Kb.max()) + 1)
        s = torch.arange(size, device=dev)
        kk, ss = s[:, None], s[None, :]
        thin = lg(kk) - lg(ss) - lg((kk - ss).clamp(min=0))
        thin = torch.where(ss <= kk, thin, torch.tensor(-math.inf, dtype=torch.float64, device=dev))
        valid = s[None, :] <= Kb[:, None]
        if fam_binom:
            KK = Kb[:, None]
            lbk = torch.where(valid, lg(KK) - lg(s[None, :]) - lg((KK - s[None, :]).clamp(min=0)), torch.tensor(-math.inf, dtype=torch.float64, device=dev))
            buckets.append(Bucket(start, start + n, int(size), Kb, thin.to(dtype), torch.zeros(0, dtype=dtype, device=dev), valid,
                                  family="binomial", log_binom_K=lbk.to(dtype)))
        else:
            free = (Kb[:, None] - s[None, :])  # [n, S] free slots after s survivors
            j = s[None, None, :] - s[None, :, None]  # k' - s
            F = free[:, :, None]
            arr = lg(F.clamp(min=0)) - lg(j.clamp(min=0)) - lg((F - j).clamp(min=0))
            ok = (j >= 0) & (j <= F) & (F >= 0)
            arr = torch.where(ok, arr, torch.tensor(-math.inf, dtype=torch.float64, device=dev))
            buckets.append(Bucket(start, start + n, int(size), Kb, thin.to(dtype), arr.to(dtype), valid))
        start += n

    locs = [model.locations[i] for i in order]
    dt = model.time.step_s
    is_link = torch.tensor([l.is_link for l in locs], device=dev)
    tff = np.array([l.free_flow_time_s if l.is_link else 0.0 for l in locs])
    tff_ = np.where(tff > 0, tff, 1.0)
    p_ff = np.where(tff > 0, np.minimum(1.0, dt / tff_) if model.road_cells else -np.expm1(-dt / tff_), 1.0)
    cap = np.array([l.flow_capacity_vps * dt if l.is_link else math.inf for l in locs])
    storage = np.array([link_storage(l, dt) if l.is_link else math.inf for l in locs])
    ev = model.events
    src = np.array([position[e.src] for e in ev], dtype=np.int64)
    dst = np.array([position[e.dst] for e in ev], dtype=np.int64)
    x0 = np.zeros(M)
    for ag in model.agents:
        x0[position[ag.activities[0].facility]] += 1
    w = reward_weights(model)[order]

    # signals: green phases and their shares of the cycle
    ph_sig, ph_min, ph_max, ph_def, sig_green = [], [], [], [], []
    phase_flat: dict[tuple[int, int], int] = {}
    for si, sp in enumerate(model.signals):
        cyc = max(sp.cycle_s, 1e-9)
        green = sp.cycle_s - sp.fixed_time_s
        sig_green.append(green / cyc)
        for pi in sp.green_phases:
            ph = sp.phases[pi]
            phase_flat[(si, pi)] = len(ph_sig)
            ph_sig.append(si)
            ph_min.append(min(ph.min_dur_s, ph.duration_s) / cyc)
            ph_max.append(max(ph.max_dur_s, ph.duration_s) / cyc)
            ph_def.append(ph.duration_s / cyc)
    ev_e, ev_p = [], []
    for ei, e in enumerate(ev):
        if e.signal >= 0:
            for pi in e.phases:
                if (e.signal, pi) in phase_flat:
                    ev_e.append(ei)
                    ev_p.append(phase_flat[(e.signal, pi)])
    sig_event = np.zeros(len(ev), dtype=bool)
    sig_event[ev_e] = True
    sig_cap = lane_shares(model) * np.array([cap[s] for s in src]) if len(ev) else np.zeros(0)
    f = lambda a, dt_=dtype: torch.as_tensor(np.asarray(a), dtype=dt_, device=dev)
    i64 = lambda a: torch.as_tensor(np.asarray(a, dtype=np.int64), device=dev)
    return CompiledModel(
        M=M, E=len(ev), H=model.time.steps, dt=dt, order=order, position=position, buckets=buckets,
        is_link=is_link, p_ff=f(p_ff), cap_step=f(cap), storage=f(storage), K=i64(K[order]),
        src=i64(src), dst=i64(dst), split0=f([e.split for e in ev]),
        departure=i64([e.departure for e in ev]), diverge=i64([e.diverge for e in ev]),
        signal_event=torch.as_tensor(sig_event, device=dev), x0=f(x0), reward=f(w),
        n_departures=len(model.departures), n_diverges=len(model.diverges),
        phase_signal=i64(ph_sig), phase_min=f(ph_min), phase_max=f(ph_max), phase_default=f(ph_def),
        signal_green=f(sig_green), ev_phase_e=i64(ev_e), ev_phase_p=i64(ev_p), sig_cap=f(np.minimum(sig_cap, 1e12)),
        device=dev, dtype=dtype,
    )

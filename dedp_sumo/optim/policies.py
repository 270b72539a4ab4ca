"""Policies: time-varying tables of rates, or a neural network ``a_t = mu(s_t; theta)``.

Both map (step, expected counts, departures so far) to :class:`StepControls` and
start from the scenario's own schedule, splits and signal programs, so epoch 0
evaluates the ``original`` policy.

Departures are controlled the way SUMO releases them: each facility has a planned
cumulative departure curve ``P(t)`` (its agents' departure times); in each step the
backlog ``P(t+1) - departed`` leaves, as far as people are there.  So the per-person
departure probability (the event rate) is ``min(1, backlog / present)``, a function
of the state, and a learned curve is exactly a list of SUMO departure times.  The
curve is parameterised by logits over the control intervals (a softmax).
Parameters live in unconstrained space: departure-time logits, split logits per
diverge and green-time logits per signal.
"""
from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.inference.kernel import StepControls, backlog_fraction
from dedp_sumo.model.core import Model
from dedp_sumo.model.schedule import planned_departures

CONTROLS = ("departures", "routes", "signals")
#: the optimizer's extra control kind: every signal program's cycle length and offset
#: (``--controls cycles``, under ``--signal-timing cycle``, where the model sees them)
CYCLES = "cycles"
MIN_SHARE = 0.02  # unused alternatives start slightly open so their gradient is alive
#: bounds of a learned cycle, which scales all green phases of a program by one factor:
#: no green below MIN_GREEN_S (SUMO's usual minDur of actuated phases), no cycle above
#: MAX_CYCLE_S
MIN_GREEN_S = 5.0
MAX_CYCLE_S = 180.0
#: seconds of offset per unit of its parameter: the table's Adam steps are about its
#: learning rate (1.0) per epoch, a few seconds of offset
OFFSET_PARAM_S = 5.0
#: share of a facility's departures spread evenly over the day in the initial curve,
#: so that every interval's logit has a gradient
CURVE_FLOOR = 1e-5


def contiguous_columns(x: torch.Tensor) -> tuple[torch.Tensor, ...]:
    """The columns of ``x`` [n, m], each contiguous, through one transpose and one
    unbind (a column view is strided, and the compiled step copies strided inputs)."""
    return x.T.contiguous().unbind(0)


def segment_softmax(logits: torch.Tensor, seg: torch.Tensor, n: int) -> torch.Tensor:
    # the shift only guards exp against overflow; softmax is invariant to it, so it
    # carries no gradient
    with torch.no_grad():
        mx = torch.full((n,) + logits.shape[1:], -math.inf, dtype=logits.dtype, device=logits.device)
        mx = mx.scatter_reduce(0, seg.view(-1, *([1] * (logits.dim() - 1))).expand_as(logits), logits, "amax", include_self=True)
    e = torch.exp(logits - mx[seg])
    z = torch.zeros((n,) + logits.shape[1:], dtype=logits.dtype, device=logits.device).index_add(0, seg, e)
    return e / z[seg]


class ControlMap(nn.Module):
    """Turns unconstrained parameters into rates, splits and green shares."""

    def __init__(self, model: Model, cm: CompiledModel, controls=CONTROLS, route_interval_s=900.0, signal_interval_s=900.0,
                 departure_interval_s=None, cycle_control: bool = False):
        super().__init__()
        self.cm = cm
        self.controls = tuple(controls)
        #: the signals' cycles and offsets are controls too (they matter under cycle
        #: timing only: the fluid green share sees neither)
        self.cycle_control = bool(cycle_control) and CYCLES in self.controls and bool(model.signals)
        H, dt = cm.H, cm.dt
        self.dep_interval = max(1, int(round((departure_interval_s or dt) / dt)))
        self.route_interval = max(1, int(round(route_interval_s / dt)))
        self.signal_interval = max(1, int(round(signal_interval_s / dt)))
        f = lambda a: torch.as_tensor(np.asarray(a), dtype=cm.dtype, device=cm.device)
        nd = math.ceil(H / self.dep_interval)
        counts = np.zeros((len(model.departures), nd))
        tg = model.time
        for c, spells in enumerate(planned_departures(model)):
            for _, dep in spells:
                if dep >= tg.end_s:
                    continue  # planned after the horizon: not part of this episode
                step = int(np.clip((dep - tg.begin_s) // tg.step_s, 0, H - 1))
                counts[c, step // self.dep_interval] += 1
        total = counts.sum(1)
        floor = CURVE_FLOOR * np.maximum(total, 1)[:, None] / nd
        self.register_buffer("dep_total", f(total))
        self.register_buffer("base_dep_logit", f(np.log(counts + floor)))
        fac_pos = [int(cm.position[d.facility]) for d in model.departures]
        self.register_buffer("dep_pos", torch.as_tensor(fac_pos, dtype=torch.long, device=cm.device))
        self._curve = None
        div = cm.diverge
        self.div_events = torch.nonzero(div >= 0).flatten()
        self.div_seg = div[self.div_events]
        s0 = cm.split0[self.div_events]
        total = torch.zeros(cm.n_diverges, dtype=cm.dtype, device=cm.device).index_add(0, self.div_seg, s0)
        self.register_buffer("div_total", total)
        share = s0 / total[self.div_seg].clamp(min=1e-30)
        share = share.clamp(min=MIN_SHARE)
        self.register_buffer("base_div_logit", torch.log(share))
        # signals: g = min + (avail - sum(min)) * softmax
        P = len(cm.phase_signal)
        nsig = len(cm.signal_green)
        self.nsig = nsig
        if P:
            mins = torch.zeros(nsig, dtype=cm.dtype, device=cm.device).index_add(0, cm.phase_signal, cm.phase_min)
            free = (cm.signal_green - mins).clamp(min=1e-9)
            extra = ((cm.phase_default - cm.phase_min) / free[cm.phase_signal]).clamp(min=1e-3)
            self.register_buffer("sig_free", free)
            self.register_buffer("base_sig_logit", torch.log(extra))
        else:
            self.register_buffer("sig_free", torch.zeros(0, dtype=cm.dtype))
            self.register_buffer("base_sig_logit", torch.zeros(0, dtype=cm.dtype))
        lo, hi = [], []
        for sp in model.signals:
            greens = [sp.phases[j].duration_s for j in sp.green_phases]
            g = sum(greens)
            # adaptive programs are deployed as they are (optim/fallback.py): their cycles stay
            fixed = g <= 0 or sp.kind != "static"
            lo.append(1.0 if fixed else min(1.0, max(MIN_GREEN_S / max(d, 1e-9) for d in greens)))
            hi.append(1.0 if fixed else max(1.0, (MAX_CYCLE_S - (sp.cycle_s - g)) / g))
        # derived from the model, so not saved: policy files from before stay loadable
        self.register_buffer("cycle_lo", f(lo), persistent=False)
        self.register_buffer("cycle_hi", f(hi), persistent=False)

    def n_intervals(self, kind: str) -> int:
        iv = {"departures": self.dep_interval, "routes": self.route_interval, "signals": self.signal_interval}[kind]
        return math.ceil(self.cm.H / iv)

    def set_curve(self, dep_logit: torch.Tensor) -> None:
        """Planned cumulative departures at the end of every step: [n_dep, H]."""
        w = torch.softmax(dep_logit, dim=1) * self.dep_total[:, None]
        cum = torch.cumsum(w, dim=1)
        self._curve = torch.repeat_interleave(cum, self.dep_interval, dim=1)[:, : self.cm.H] if self.dep_interval > 1 else cum
        # one column per step through a single unbind: indexing ``_curve[:, t]`` per step
        # would make every step's backward materialise a zero [n_dep, H] gradient; rows
        # of the transpose, so that each is contiguous (what the compiled step takes)
        self._curve_cols = contiguous_columns(self._curve)

    def backlog_fraction(self, t: int, mean: torch.Tensor, departed: torch.Tensor) -> torch.Tensor:
        return backlog_fraction(self._curve_cols[t], mean[self.dep_pos], departed)

    def cycle_timing(self, cyc: torch.Tensor, off: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Per signal: the factor on its green time (within [cycle_lo, cycle_hi]) and
        the seconds added to its offset."""
        return torch.minimum(torch.maximum(cyc, self.cycle_lo), self.cycle_hi), OFFSET_PARAM_S * off

    def to_controls(self, dep_prob: torch.Tensor, div_logit: torch.Tensor, sig_logit: torch.Tensor) -> StepControls:
        cm = self.cm
        split = cm.split0 if div_logit.dim() == 1 else cm.split0[:, None].expand(-1, div_logit.shape[1])
        if self.div_events.numel():
            tot = self.div_total[self.div_seg]
            sh = segment_softmax(div_logit, self.div_seg, cm.n_diverges) * (tot if div_logit.dim() == 1 else tot[:, None])
            split = split.index_put((self.div_events,), sh)
        if sig_logit.numel():
            soft = segment_softmax(sig_logit, cm.phase_signal, self.nsig)
            col = (lambda x: x) if sig_logit.dim() == 1 else (lambda x: x[:, None])
            green = torch.minimum(col(cm.phase_min) + col(self.sig_free[cm.phase_signal]) * soft, col(cm.phase_max))
        else:
            green = cm.phase_default
        return StepControls(dep_prob=dep_prob, split=split, green=green)


class TablePolicy(nn.Module):
    """A time-varying table: one parameter per control and control interval."""

    def __init__(self, cmap: ControlMap):
        super().__init__()
        self.cmap = cmap
        z = lambda base, n: nn.Parameter(torch.zeros(base.shape[0], n, dtype=base.dtype, device=base.device))
        self.dep = z(cmap.base_dep_logit, cmap.base_dep_logit.shape[1])
        self.div = z(cmap.base_div_logit, cmap.n_intervals("routes"))
        self.sig = z(cmap.base_sig_logit, cmap.n_intervals("signals"))
        for name, kind in (("dep", "departures"), ("div", "routes"), ("sig", "signals")):
            getattr(self, name).requires_grad_(kind in cmap.controls)
        # one cycle and offset per signal for the whole horizon: a coordinated plan.  The
        # offsets follow the gradient; the cycles are searched (EPOptimizer.search_cycles):
        # a cycle's change shifts every later cycle, so the step greens at the end of a
        # day oscillate in it, and their pathwise gradient says nothing of the value's
        # trend (it can differ from finite differences in sign and in orders of magnitude)
        self.cyc = nn.Parameter(torch.ones_like(cmap.cycle_lo), requires_grad=False)
        self.off = nn.Parameter(torch.zeros_like(cmap.cycle_lo), requires_grad=cmap.cycle_control)
        self._timing = (None, None)

    def load_state_dict(self, state_dict, strict: bool = True, assign: bool = False):
        # policy files from before cycle control have no cycles or offsets: the programs' own
        state = dict(state_dict)
        state.setdefault("cyc", torch.ones_like(self.cyc))
        state.setdefault("off", torch.zeros_like(self.off))
        return super().load_state_dict(state, strict=strict, assign=assign)

    def begin_pass(self) -> None:
        """Map every interval's parameters to splits and green shares once per pass."""
        c = self.cmap
        c.set_curve(c.base_dep_logit + self.dep)
        ctl = c.to_controls(c.dep_total, c.base_div_logit[:, None] + self.div, c.base_sig_logit[:, None] + self.sig)
        self._split, self._green = ctl.split, ctl.green
        # per-interval columns through one unbind each (see ControlMap.set_curve)
        self._split_cols = contiguous_columns(ctl.split) if ctl.split.dim() == 2 else None
        self._green_cols = contiguous_columns(ctl.green) if ctl.green.dim() == 2 else None
        self._timing = c.cycle_timing(self.cyc, self.off) if c.cycle_control else (None, None)

    def step_controls(self, t: int) -> StepControls:
        """Step t's controls with the departures as the planned curve (``planned``):
        nothing here depends on the state, so the EP engine applies the release rule
        inside its compiled step instead of in a dozen small operations per step."""
        c = self.cmap
        split = self._split_cols[t // c.route_interval] if self._split_cols is not None else self._split
        green = self._green_cols[t // c.signal_interval] if self._green_cols is not None else self._green
        return StepControls(None, split, green, *self._timing, planned=c._curve_cols[t])

    def forward(self, t: int, mean: torch.Tensor, departed: torch.Tensor) -> StepControls:
        return self.step_controls(t).released(mean[self.cmap.dep_pos], departed)


def mlp(n_in: int, n_out: int, hidden: int = 64, layers: int = 4) -> nn.Sequential:
    """``layers`` linear layers, tanh between them.  The last layer starts at zero, so
    that a fresh network's policy is the scenario's own (its residual is zero)."""
    mods: list[nn.Module] = []
    d = n_in
    for _ in range(layers - 1):
        mods += [nn.Linear(d, hidden), nn.Tanh()]
        d = hidden
    last = nn.Linear(d, n_out)
    nn.init.zeros_(last.weight)
    nn.init.zeros_(last.bias)
    mods.append(last)
    return nn.Sequential(*mods)


class NNPolicy(nn.Module):
    """``a_t = mu(s_t; theta)``: an MLP of the state (expected counts at facilities,
    vehicles on roads, time of day) whose outputs offset the scenario's own controls.

    The last layer starts at zero, so the initial policy is the original one.  The
    base schedule enters as an input so one network serves the whole day.
    """

    def __init__(self, cmap: ControlMap, hidden: int = 64, layers: int = 4):
        super().__init__()
        self.cmap = cmap
        cm = cmap.cm
        self.fac = torch.nonzero(~cm.is_link).flatten()
        self.pop = float(cm.x0.sum().clamp(min=1))
        n_in = 4 + len(self.fac)
        self.n_dep = cmap.base_dep_logit.shape[0] if "departures" in cmap.controls else 0
        self.n_div = cmap.base_div_logit.shape[0] if "routes" in cmap.controls else 0
        self.n_sig = cmap.base_sig_logit.shape[0] if "signals" in cmap.controls else 0
        n_out = max(1, self.n_dep + self.n_div + self.n_sig)
        self.net = mlp(n_in, n_out, hidden, layers).to(device=cm.device, dtype=cm.dtype)

    def features(self, t: int, mean: torch.Tensor) -> torch.Tensor:
        cm = self.cmap.cm
        tod = 2 * math.pi * (t * cm.dt) / 86400.0
        on_road = mean[cm.is_link].sum() / self.pop
        head = torch.stack([
            torch.tensor(math.sin(tod), dtype=cm.dtype, device=cm.device),
            torch.tensor(math.cos(tod), dtype=cm.dtype, device=cm.device),
            torch.tensor(t / max(cm.H, 1), dtype=cm.dtype, device=cm.device),
            on_road,
        ])
        return torch.cat([head, mean[self.fac] / self.pop])

    def begin_pass(self) -> None:
        self.cmap.set_curve(self.cmap.base_dep_logit)

    def forward(self, t: int, mean: torch.Tensor, departed: torch.Tensor) -> StepControls:
        c = self.cmap
        out = self.net(self.features(t, mean))
        d = c.backlog_fraction(t, mean, departed)
        v, s = c.base_div_logit, c.base_sig_logit
        i = 0
        if self.n_dep:
            f = d.clamp(1e-6, 1 - 1e-6)
            d = torch.sigmoid(torch.log(f) - torch.log1p(-f) + out[: self.n_dep])
            i = self.n_dep
        if self.n_div:
            v = v + out[i : i + self.n_div]
            i += self.n_div
        if self.n_sig:
            s = s + out[i : i + self.n_sig]
        return c.to_controls(d, v, s)

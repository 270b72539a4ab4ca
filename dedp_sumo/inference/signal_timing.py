"""Signal timing inside the cycle: the share of each step a phase is green.

By default the kernel caps a signalised movement at its phase's green share of the
cycle times the capacity, every step: the fluid average, which sees no red time.  With
steps shorter than the cycle that average hides what a driver waits for: at the
bundled grid's 10 s steps (90 s cycles) the model had 201 vehicles on roads where SUMO
measured 350.  :class:`SignalTiming` instead lays the program out as SUMO runs a
static ``tlLogic``: the first phase starts at ``offset``, each green phase lasts its
share times the program's cycle, yellow and all-red phases keep their durations, and
the cycle repeats.  The green seen by step ``[t, t + dt)`` is the part of the step
inside the phase's green windows, which is piecewise linear, and so differentiable
almost everywhere, in the shares (and in the phase starts they shift).
"""
from __future__ import annotations

import numpy as np
import torch

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.model.core import Model


class SignalTiming:
    """Maps green shares of the cycle [P] to green shares of one step [P]."""

    def __init__(self, model: Model, cm: CompiledModel):
        dev, dt = cm.device, cm.dtype
        n = max((len(s.phases) for s in model.signals), default=0)
        fixed = np.zeros((len(model.signals), n))
        slot_sig, slot_pos = [], []
        for si, sp in enumerate(model.signals):
            gp = set(sp.green_phases)
            for j, ph in enumerate(sp.phases):
                if j in gp:
                    slot_sig.append(si)
                    slot_pos.append(j)
                else:
                    fixed[si, j] = ph.duration_s
        self.fixed = torch.as_tensor(fixed, dtype=dt, device=dev)
        self.sig = torch.as_tensor(slot_sig, dtype=torch.long, device=dev)
        self.pos = torch.as_tensor(slot_pos, dtype=torch.long, device=dev)
        self.cycle = torch.as_tensor([s.cycle_s for s in model.signals], dtype=dt, device=dev)
        self.offset = torch.as_tensor([s.offset_s for s in model.signals], dtype=dt, device=dev)
        self.begin_s, self.step_s = model.time.begin_s, model.time.step_s

    def green_at(self, shares: torch.Tensor, t: int) -> torch.Tensor:
        """The share of step t (``[begin + t dt, begin + (t + 1) dt)``) each green phase
        is green, for green shares of the cycle ``shares`` ([P], or [B, P] per run)."""
        if not shares.numel():
            return shares
        d = shares * self.cycle[self.sig]
        D = self.fixed.expand(*shares.shape[:-1], *self.fixed.shape).clone()
        D[..., self.sig, self.pos] = d
        start = (D.cumsum(-1) - D)[..., self.sig, self.pos]
        cycle = D.sum(-1)[..., self.sig].clamp(min=1e-9)
        a = self.begin_s + t * self.step_s - self.offset[self.sig] - start

        def green_before(u):  # green time of the phase in [0, u) of its periodic layout
            k = torch.floor(u / cycle)
            return k * d + (u - k * cycle).clamp(min=0.0).minimum(d)

        return (green_before(a + self.step_s) - green_before(a)) / self.step_s

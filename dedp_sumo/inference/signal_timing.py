"""Signal timing inside the cycle: the share of each step a phase is green.

By default the kernel caps a signalised movement at its phase's green share of the
cycle times the capacity, every step: the fluid average, which sees no red time.  With
steps shorter than the cycle that average hides what a driver waits for, and the
model counts far fewer vehicles on the roads than SUMO.  :class:`SignalTiming`
instead lays the program out as SUMO runs a static ``tlLogic``: the first phase
starts at ``offset``, each green phase lasts its share times the program's cycle,
yellow and all-red phases keep their durations, and the cycle repeats.  The green
seen by step ``[t, t + dt)`` is the part of the step inside the phase's green windows,
which is piecewise linear, and so differentiable almost everywhere, in the shares (and
in the phase starts they shift).

The same holds for a program's cycle and offset, which the optimizer may learn under
cycle timing (:class:`~dedp_sumo.inference.kernel.StepControls` ``cycle_scale`` and
``offset_shift``): every green phase's time is multiplied by the signal's scale, the
yellow and all-red phases keep theirs, and the offset moves by the shift.  The model
then sees the red time a long cycle costs and the start-up lost time a short one costs,
but not what SUMO loses at the shortest cycles: not waiting, but the stops and starts a
short cycle causes, each costing braking and accelerating beyond the waiting, which the
model's queues do not count.  So the cycle search keeps the least change among cycles
the model values alike (optim/driver.py).
"""
from __future__ import annotations

import numpy as np
import torch

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.model.core import Model


#: seconds at the start of every green that a queue does not discharge, measured in
#: SUMO (``tools/calibrate_lost_time.py``, ``benchmarks/lost_time.json``) on a junction
#: as the grid's, where a green of G seconds discharges ``N = s (G - L)`` (the yellow
#: counted as red; the vehicles SUMO lets through on yellow make up part of the start-up
#: loss).  SUMO's value, not the Highway Capacity Manual's, makes the model discharge
#: what SUMO does; without any lost time the model favours the shortest cycle allowed
STARTUP_LOST_S = 1.1


class SignalTiming:
    """Maps green shares of the cycle [P] to green shares of one step [P].

    ``lost_s``: the first seconds of every green count as red (STARTUP_LOST_S; 0 gives
    the signal states SUMO shows)."""

    def __init__(self, model: Model, cm: CompiledModel, lost_s: float = STARTUP_LOST_S):
        dev, dt = cm.device, cm.dtype
        self.lost_s = float(lost_s)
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

    def green_at(self, shares: torch.Tensor, t: int, scale: torch.Tensor | None = None,
                 shift: torch.Tensor | None = None) -> torch.Tensor:
        """The share of step t (``[begin + t dt, begin + (t + 1) dt)``) each green phase
        is green, for green shares of the cycle ``shares`` ([P], or [B, P] per run), the
        signals' green time scaled by ``scale`` and offsets moved by ``shift`` seconds
        ([n_signals] each, or [B, n_signals]; None: the programs' own)."""
        if not shares.numel():
            return shares
        d = shares * self.cycle[self.sig]
        if scale is not None:
            d = d * scale[..., self.sig]
        D = self.fixed.expand(*d.shape[:-1], *self.fixed.shape).clone()
        D[..., self.sig, self.pos] = d
        start = (D.cumsum(-1) - D)[..., self.sig, self.pos]
        cycle = D.sum(-1)[..., self.sig].clamp(min=1e-9)
        offset = self.offset[self.sig] if shift is None else self.offset[self.sig] + shift[..., self.sig]
        a = self.begin_s + t * self.step_s - offset - start - self.lost_s
        d = (d - self.lost_s).clamp(min=0.0)  # the effective green, from lost_s into the phase

        def green_before(u):  # green time of the phase in [0, u) of its periodic layout
            k = torch.floor(u / cycle)
            return k * d + (u - k * cycle).clamp(min=0.0).minimum(d)

        return (green_before(a + self.step_s) - green_before(a)) / self.step_s

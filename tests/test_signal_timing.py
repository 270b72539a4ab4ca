"""Signal timing inside the cycle (``optimize --signal-timing cycle``).

The share of each step a phase is green must be what SUMO runs: a static program
whose first phase starts at its offset, green phases lasting share x cycle, yellow
kept.  The oracle is SUMO itself: its tls-state output over 450 s of one grid
junction with an offset and unequal greens.  And the EP value stays differentiable in
the shares (autograd against finite differences).
"""
from __future__ import annotations

import dataclasses
import subprocess

import numpy as np
import pytest
import torch

from conftest import REPO, sumo_binary
from dedp_sumo.importers.safexml import iter_elements
from dedp_sumo.importers.sumo import import_sumo
from dedp_sumo.inference.compiled import compile_model
from dedp_sumo.inference.signal_timing import SignalTiming
from dedp_sumo.model.core import TimeGrid

PROGRAM = """<additional>
<tlLogic id="A0" type="static" programID="t" offset="{offset}">
<phase duration="{g0}" state="GGGgrrrrGGGgrrrr"/><phase duration="3" state="yyyyrrrryyyyrrrr"/>
<phase duration="{g1}" state="rrrrGGGgrrrrGGGg"/><phase duration="3" state="rrrryyyyrrrryyyy"/>
</tlLogic>
<timedEvent type="SaveTLSStates" source="A0" dest="{out}"/>
</additional>
"""


@pytest.mark.sumo
def test_step_green_is_what_sumo_runs(tmp_path):
    sumo = sumo_binary("sumo")
    if sumo is None:
        pytest.skip("sumo not installed")
    offset, g0, g1, end, dt = 17.0, 30.0, 54.0, 450, 10.0  # 5 whole cycles
    add = tmp_path / "t.add.xml"
    out = tmp_path / "tls.xml"
    add.write_text(PROGRAM.format(offset=offset, g0=g0, g1=g1, out=out))
    net = REPO / "networks" / "grid" / "grid.net.xml"
    subprocess.run([sumo, "-n", str(net), "-a", str(add), "--end", str(end), "--no-step-log", "true"], check=True,
                   capture_output=True, timeout=120)
    # SUMO writes the state at every switch: per second, is phase 0 (resp. 2) showing?
    switches = [(float(el.get("time")), el.get("state")) for ev, el in iter_elements(out) if ev == "end" and el.tag == "tlsState"]
    per_s = np.zeros((2, end))
    for (t0, st), (t1, _) in zip(switches, switches[1:] + [(float(end), "")]):
        for k, want in enumerate(("GGGgrrrrGGGgrrrr", "rrrrGGGgrrrrGGGg")):
            if st == want:
                per_s[k, int(t0):int(t1)] = 1.0
    first = int(switches[0][0])  # SUMO writes from its first switch on
    measured = per_s.reshape(2, -1, int(dt)).mean(2)  # [2, steps]

    model = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    sp = next(s for s in model.signals if s.id == "A0")
    sp = dataclasses.replace(sp, offset_s=offset, phases=tuple(dataclasses.replace(p, duration_s=d)
                                                              for p, d in zip(sp.phases, (g0, 3.0, g1, 3.0))))
    model = dataclasses.replace(model, signals=(sp,) + tuple(s for s in model.signals if s.id != "A0"),
                                time=TimeGrid(0.0, dt, end // int(dt)))
    cm = compile_model(model, dtype=torch.float64)
    timing = SignalTiming(model, cm)
    shares = torch.zeros(len(cm.phase_signal), dtype=torch.float64)
    shares[0], shares[1] = g0 / 90.0, g1 / 90.0  # A0 is signal 0: its green phases come first
    got = torch.stack([timing.green_at(shares, t)[:2] for t in range(cm.H)], 1).numpy()
    steps = slice(first // int(dt) + 1, None)  # whole steps after SUMO's first record
    assert np.abs(got[:, steps] - measured[:, steps]).max() < 1e-9, (got[:, :12], measured[:, :12])
    assert got.sum(0).max() <= 1.0 + 1e-12 and abs(got[0].mean() - g0 / 90.0) < 1e-9


def test_step_green_gradient_and_average():
    """Over whole cycles the step greens average to the cycle shares, and their
    gradient in the shares matches finite differences."""
    model = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    # 10 cycles of 90 s; steps begin 3 s off the cycle starts, whose ends (a kink of the
    # step green in the shares, as every switch inside a step is) would else fall on
    # step boundaries
    model = dataclasses.replace(model, time=TimeGrid(3.0, 10.0, 90))
    cm = compile_model(model, dtype=torch.float64)
    timing = SignalTiming(model, cm)
    # +-0.03 on each signal's two greens: the cycles stay 90 s
    alt = torch.tensor([0.03, -0.03], dtype=torch.float64).repeat(len(cm.phase_default) // 2)
    assert torch.equal(cm.phase_signal[::2], cm.phase_signal[1::2])
    shares = (cm.phase_default.clone() + alt).requires_grad_()
    w = torch.linspace(0.5, 2.0, cm.H, dtype=torch.float64)
    total = lambda s: sum(w[t] * timing.green_at(s, t).square().sum() for t in range(cm.H))
    mean = torch.stack([timing.green_at(shares, t) for t in range(cm.H)]).mean(0)
    assert torch.allclose(mean, shares, atol=1e-12)
    g, = torch.autograd.grad(total(shares), shares)
    h = 1e-6
    for i in (0, 1, 5, 17):
        e = torch.zeros_like(shares)
        e[i] = h
        fd = (float(total(shares + e)) - float(total(shares - e))) / (2 * h)
        assert fd == pytest.approx(float(g[i]), rel=1e-5, abs=1e-8)

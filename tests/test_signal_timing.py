"""Signal timing inside the cycle (``optimize --signal-timing cycle``).

The share of each step a phase is green must be what SUMO runs: a static program
whose first phase starts at its offset, green phases lasting share x cycle, yellow
kept.  The oracle is SUMO itself: its tls-state output over 450 s of one grid
junction with an offset and unequal greens.  And the EP value stays differentiable in
the shares (autograd against finite differences).  The start-up lost time is SUMO's
too: the queue discharge per green that ``tools/calibrate_lost_time.py`` measures.
"""
from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
import torch

from conftest import REPO, sumo_binary
from dedp_sumo.importers.safexml import iter_elements
from dedp_sumo.importers.sumo import import_sumo
from dedp_sumo.inference.compiled import compile_model
from dedp_sumo.inference.signal_timing import STARTUP_LOST_S, SignalTiming
from dedp_sumo.model.core import TimeGrid

from models import signal_model

PROGRAM = """<additional>
<tlLogic id="A0" type="static" programID="t" offset="{offset}">
<phase duration="{g0}" state="GGGgrrrrGGGgrrrr"/><phase duration="3" state="yyyyrrrryyyyrrrr"/>
<phase duration="{g1}" state="rrrrGGGgrrrrGGGg"/><phase duration="3" state="rrrryyyyrrrryyyy"/>
</tlLogic>
<timedEvent type="SaveTLSStates" source="A0" dest="{out}"/>
</additional>
"""


@pytest.mark.sumo
@pytest.mark.parametrize("scale, shift", [(None, None), (0.5, 23.0)])
def test_step_green_is_what_sumo_runs(tmp_path, scale, shift):
    """Without a learned cycle, A0 runs its own program (offset 17 s, greens 30/54 s);
    with one, the program ``optimize`` exports for it (greens x 0.5, offset + 23 s: whole seconds, as SUMO steps)."""
    from dedp_sumo.replay.sumo_outputs import write_signal_programs

    sumo = sumo_binary("sumo")
    if sumo is None:
        pytest.skip("sumo not installed")
    offset, g0, g1, end, dt = 17.0, 30.0, 54.0, 450, 10.0  # 5 whole cycles of 90 s
    add = tmp_path / "t.add.xml"
    out = tmp_path / "tls.xml"
    add.write_text(PROGRAM.format(offset=offset, g0=g0, g1=g1, out=out))
    files = [add]
    model = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    sp = next(s for s in model.signals if s.id == "A0")
    sp = dataclasses.replace(sp, offset_s=offset, phases=tuple(dataclasses.replace(p, duration_s=d)
                                                              for p, d in zip(sp.phases, (g0, 3.0, g1, 3.0))))
    model = dataclasses.replace(model, signals=(sp,) + tuple(s for s in model.signals if s.id != "A0"),
                                time=TimeGrid(0.0, dt, end // int(dt)))
    cm = compile_model(model, dtype=torch.float64)
    timing = SignalTiming(model, cm, lost_s=0.0)
    shares = cm.phase_default.clone()
    shares[0], shares[1] = g0 / 90.0, g1 / 90.0  # A0 is signal 0: its green phases come first
    sc = sh = None
    if scale is not None:
        n = len(model.signals)
        sc = torch.ones(n, dtype=torch.float64)
        sh = torch.zeros(n, dtype=torch.float64)
        sc[0], sh[0] = scale, shift
        learned = tmp_path / "learned.add.xml"
        write_signal_programs(model, shares[:, None].numpy(), float(end), learned, sc.numpy(), sh.numpy())
        files.insert(0, learned)  # A0's learned program, then the state recorder
        add.write_text(f'<additional><timedEvent type="SaveTLSStates" source="A0" dest="{out}"/></additional>')
    net = REPO / "networks" / "grid" / "grid.net.xml"
    subprocess.run([sumo, "-n", str(net), "-a", ",".join(map(str, files)), "--end", str(end), "--no-step-log", "true"],
                   check=True, capture_output=True, timeout=120)
    # SUMO writes the state at every switch: per second, is phase 0 (resp. 2) showing?
    switches = [(float(el.get("time")), el.get("state")) for ev, el in iter_elements(out) if ev == "end" and el.tag == "tlsState"]
    per_s = np.zeros((2, end))
    for (t0, st), (t1, _) in zip(switches, switches[1:] + [(float(end), "")]):
        for k, want in enumerate(("GGGgrrrrGGGgrrrr", "rrrrGGGgrrrrGGGg")):
            if st == want:
                per_s[k, int(t0):int(t1)] = 1.0
    first = int(switches[0][0])  # SUMO writes from its first switch on
    measured = per_s.reshape(2, -1, int(dt)).mean(2)  # [2, steps]
    got = torch.stack([timing.green_at(shares, t, sc, sh)[:2] for t in range(cm.H)], 1).numpy()
    steps = slice(first // int(dt) + 1, None)  # whole steps after SUMO's first record
    assert np.abs(got[:, steps] - measured[:, steps]).max() < 1e-9, (got[:, :12], measured[:, :12])
    assert got.sum(0).max() <= 1.0 + 1e-12
    if scale is None:
        assert abs(got[0].mean() - g0 / 90.0) < 1e-9
    else:
        # the learned program: greens 15 and 27 s in a 48 s cycle
        assert abs(got[0, steps].mean() - per_s[0, first + 10:].mean()) < 0.02 and got[0].mean() < g0 / 90.0


def test_step_green_gradient_and_average():
    """Over whole cycles the step greens average to the cycle shares, and their
    gradient in the shares matches finite differences."""
    model = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    # 10 cycles of 90 s; steps begin 3 s off the cycle starts, whose ends (a kink of the
    # step green in the shares, as every switch inside a step is) would else fall on
    # step boundaries
    model = dataclasses.replace(model, time=TimeGrid(3.0, 10.0, 90))
    cm = compile_model(model, dtype=torch.float64)
    timing = SignalTiming(model, cm, lost_s=0.0)
    # +-0.03 on each signal's two greens: the cycles stay 90 s
    alt = torch.tensor([0.03, -0.03], dtype=torch.float64).repeat(len(cm.phase_default) // 2)
    assert torch.equal(cm.phase_signal[::2], cm.phase_signal[1::2])
    shares = (cm.phase_default.clone() + alt).requires_grad_()
    w = torch.linspace(0.5, 2.0, cm.H, dtype=torch.float64)
    total = lambda s: sum(w[t] * timing.green_at(s, t).square().sum() for t in range(cm.H))
    mean = torch.stack([timing.green_at(shares, t) for t in range(cm.H)]).mean(0)
    assert torch.allclose(mean, shares, atol=1e-12)
    g, = torch.autograd.grad(total(shares), shares)
    _assert_matches_finite_differences(total, shares, g, (0, 1, 5, 17))


def _assert_matches_finite_differences(total, x, g, coords, h=1e-6):
    for i in coords:
        e = torch.zeros_like(x)
        e[i] = h
        fd = (float(total(x + e)) - float(total(x - e))) / (2 * h)
        assert fd == pytest.approx(float(g[i]), rel=1e-5, abs=1e-8)


def test_lost_time_and_offset_gradient():
    """With the start-up lost time every green loses its first seconds (over whole
    cycles the step greens average to (share x cycle - lost) / cycle), and the value
    is differentiable in the offsets: autograd against finite differences."""
    model = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    model = dataclasses.replace(model, time=TimeGrid(3.0, 10.0, 90))
    cm = compile_model(model, dtype=torch.float64)
    timing = SignalTiming(model, cm)
    assert timing.lost_s == STARTUP_LOST_S
    shares = cm.phase_default.clone()
    mean = torch.stack([timing.green_at(shares, t) for t in range(cm.H)]).mean(0)
    assert torch.allclose(mean, shares - STARTUP_LOST_S / 90.0, atol=1e-12)
    n = len(model.signals)
    scale = torch.full((n,), 0.5, dtype=torch.float64)  # 48 s cycles: steps cut the greens anywhere
    # offsets that put no switch on a step boundary, where the step green has a kink
    shift = (0.37 + 2.3 * torch.arange(n, dtype=torch.float64)).requires_grad_()
    w = torch.linspace(0.5, 2.0, cm.H, dtype=torch.float64)
    total = lambda o: sum(w[t] * timing.green_at(shares, t, scale, o).square().sum() for t in range(cm.H))
    g, = torch.autograd.grad(total(shift), shift)
    assert float(g.abs().max()) > 1e-4  # the offsets matter
    _assert_matches_finite_differences(total, shift, g, (0, 3, 9, 15))


def test_cycles_need_cycle_timing_and_a_table():
    from dedp_sumo.errors import ConfigError
    from dedp_sumo.optim.driver import OptimizeConfig

    with pytest.raises(ConfigError, match="add --signal-timing cycle"):
        OptimizeConfig(controls=("cycles",), signal_timing="share").validate()
    OptimizeConfig(controls=("cycles",)).validate()  # auto: cycle timing
    with pytest.raises(ConfigError, match="use --policy table"):
        OptimizeConfig(controls=("signals", "cycles"), signal_timing="cycle", policy="nn").validate()
    with pytest.raises(ConfigError, match="--lost-time -1: give a non-negative"):
        OptimizeConfig(controls=("cycles",), signal_timing="cycle", lost_time_s=-1.0).validate()
    OptimizeConfig(controls=("signals", "cycles"), signal_timing="cycle").validate()


def test_auto_timing_sees_the_cycle_where_a_step_can_be_red():
    """The default resolves per model: cycle timing at steps up to half the shortest
    cycle (66 s here) or with cycles controlled, the cycle's average above; what was
    asked for stays."""
    import dataclasses

    from dedp_sumo.optim.driver import OptimizeConfig, resolve_signal_timing

    m = signal_model(steps=4)  # 10 s steps
    coarse = dataclasses.replace(m, time=dataclasses.replace(m.time, step_s=60.0))
    auto = OptimizeConfig()
    assert resolve_signal_timing(m, auto) == "cycle"
    assert resolve_signal_timing(coarse, auto) == "share"
    assert resolve_signal_timing(coarse, OptimizeConfig(controls=("cycles",))) == "cycle"
    assert resolve_signal_timing(m, OptimizeConfig(signal_timing="share")) == "share"
    assert resolve_signal_timing(dataclasses.replace(m, signals=()), auto) == "share"


def test_the_cycle_kept_is_the_least_change_among_equal_values():
    from dedp_sumo.optim.driver import choose_cycle_factor

    # the grid's search at 5 s steps (values in utils, margin 12)
    grid = {0.1: -8779.3, 0.15: -8723.1, 0.2: -8725.8, 0.27: -8726.9, 0.35: -8742.5, 1.0: -8848.4, 2.0: -9186.1}
    assert choose_cycle_factor(grid, 12.0) == 0.27
    assert choose_cycle_factor(grid, 0.0) == 0.15
    assert choose_cycle_factor(grid, 500.0) == 1.0
    # nearness is a ratio: x1.6 is nearer the own cycle than x0.6, and of equal ones the higher value wins
    assert choose_cycle_factor({0.6: 10.0, 1.6: 9.5, 0.8: 0.0}, 1.0) == 1.6
    assert choose_cycle_factor({0.5: 9.0, 2.0: 10.0}, 2.0) == 2.0


@pytest.mark.sumo
def test_a_green_discharges_in_the_model_what_it_discharges_in_sumo(tmp_path):
    """One junction as the grid's (2 lanes, 13.89 m/s, 3 s yellow) with queues at every
    green: per 10 s and 42 s green, SUMO's vehicles across the stop line against the
    model's capacity x effective green.  The lost time fitted to SUMO's discharge is
    STARTUP_LOST_S within 0.3 s, and the model discharges 95-102% of what SUMO does (its
    1,800 veh/h per lane against SUMO's ~1,870).  2 s, the Highway Capacity Manual's
    figure, gave 88% at 10 s greens."""
    out = tmp_path / "lost.json"
    subprocess.run([sys.executable, str(REPO / "tools" / "calibrate_lost_time.py"), "--greens", "10,42", "--seeds", "1",
                    "--sim-s", "900", "--out", str(out)], check=True, capture_output=True, timeout=300)
    doc = json.loads(out.read_text())
    assert doc["model_lost_s"] == STARTUP_LOST_S
    assert abs(doc["sumo_lost_s"] - STARTUP_LOST_S) < 0.3, doc
    assert 1750 < doc["sumo_saturation_vph_per_lane"] < 2000, doc
    for p in doc["per_green"]:
        assert 0.95 < p["model_over_sumo"] < 1.02, p


@pytest.mark.sumo
def test_the_lost_time_is_measured_for_other_roads(tmp_path):
    """``--lanes``/``--speed`` build the junction netgenerate would, with its own
    program (a 5 s yellow at 19.44 m/s); one lane at that speed discharges faster per
    lane and loses more at the start (2.2 s at 2,083 veh/h on this machine), and a
    slow-accelerating truck loses far more (4.7 s)."""
    tool = [sys.executable, str(REPO / "tools" / "calibrate_lost_time.py"), "--greens", "10,42", "--seeds", "1", "--sim-s", "900"]
    out = tmp_path / "fast.json"
    subprocess.run([*tool, "--lanes", "1", "--speed", "19.44", "--out", str(out)], check=True, capture_output=True, timeout=300)
    fast = json.loads(out.read_text())
    assert "1 lanes, 19.44 m/s" in fast["junction"] and "yellow 5 s" in fast["junction"]
    assert 1.7 < fast["sumo_lost_s"] < 3.0 and 1950 < fast["sumo_saturation_vph_per_lane"] < 2250, fast
    out = tmp_path / "truck.json"
    subprocess.run([*tool, "--vtype", 'accel="1.0" decel="4.0" length="12" minGap="2.5" tau="1.0"', "--out", str(out)],
                   check=True, capture_output=True, timeout=300)
    truck = json.loads(out.read_text())
    assert truck["sumo_lost_s"] > 3.5 and truck["sumo_saturation_vph_per_lane"] < 1500, truck

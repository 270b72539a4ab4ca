#!/usr/bin/env python3
"""How the model ranks the grid's progression offsets, beside SUMO's ranking.

    python tools/bench_offsets.py --out benchmarks/offsets.json [--work runs/bench/offsets] [--steps 10,5,2,1] [--cycle 28.7]

The bundled grid imported at each of ``--steps`` (cells, SUMO's routes), every program's green
time scaled to a ``--cycle`` s cycle, under cycle timing; the model's value and
predicted delay per vehicle (``dedp_sumo/model/delay.py``, without and with the driver
loss) for the programs' equal offsets and the three patterns of
``dedp_sumo/optim/coordination.py`` (``forward``, ``backward``, ``two_way``).  SUMO's
figures for the same plans (28.7 s cycles, 5 seeds) are docs/signals.md's.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchinfo import ROOT, run_cli, write_result  # noqa: E402

sys.path.insert(0, str(ROOT))

#: SUMO's mean delay per vehicle under these plans at 28.7 s cycles, seeds 0-4 (docs/signals.md)
SUMO_DELAY_S = {"own": 83.4, "forward": 70.0, "backward": 70.9, "two_way": 68.8}


def held_stops(opt, traj) -> float:
    """Stops per vehicle in the model: per signalised approach's last cell and step, the
    vehicles that entered it in the step before times the share of its free-flow
    leavers the signal or its queue held back (a prototype, not the model's delay)."""
    import numpy as np

    cmod, dt = opt.cells.model, opt.model.time.step_s
    X = opt.cm.to_model_order(traj.mean.T).T.cpu().numpy()
    F = traj.flows.cpu().numpy()
    stops = 0.0
    for s in sorted({e.src for e in cmod.events if e.kind == "move" and e.signal >= 0}):
        loc = cmod.locations[s]
        p_ff = min(1.0, dt / loc.free_flow_time_s) if loc.free_flow_time_s > 0 else 1.0
        out = F[:, [i for i, e in enumerate(cmod.events) if e.src == s]].sum(1)
        inflow = F[:, [i for i, e in enumerate(cmod.events) if e.dst == s]].sum(1)
        demand = p_ff * X[:-1, s]
        held = np.where(demand > 1e-9, np.clip(1.0 - out / np.maximum(demand, 1e-12), 0.0, 1.0), 0.0)
        stops += float((inflow[:-1] * held[1:]).sum())
    return stops / max(len(opt.model.agents), 1)


def model_delays(model_file: Path, cycle_s: float) -> dict:
    import numpy as np
    import torch

    from dedp_sumo.model.delay import predicted_delay
    from dedp_sumo.model.io import load_model
    from dedp_sumo.optim.coordination import Progression
    from dedp_sumo.optim.driver import OFFSET_PARAM_S, EPOptimizer, OptimizeConfig
    from dedp_sumo.optim.export import policy_tables

    m = load_model(model_file)
    opt = EPOptimizer(m, OptimizeConfig(controls=("cycles",), epochs=0, signal_timing="cycle"))
    pol = opt.policy
    greens = np.array([sum(sp.phases[j].duration_s for j in sp.green_phases) for sp in m.signals])
    fixed = np.array([sp.cycle_s for sp in m.signals]) - greens
    own = np.array([sp.offset_s for sp in m.signals])
    scale = (cycle_s - fixed) / greens
    with torch.no_grad():
        pol.cyc.copy_(torch.as_tensor(scale, dtype=pol.cyc.dtype))
    out = {}
    for name, off in {"own": own, **Progression.of(m).offsets(scale * greens + fixed)}.items():
        with torch.no_grad():
            pol.off.copy_(torch.as_tensor((off - own) / OFFSET_PARAM_S, dtype=pol.off.dtype))
        traj = opt.evaluate()
        tables = policy_tables(opt, traj)
        d = predicted_delay(m, opt.link_counts(traj.mean), tables["planned_curve"], tables["departure_curve"])
        out[name] = {"value": float(traj.value), "delay_s": d["delay_s"], "queue_delay_s": d["delay_s"] - d["driver_loss_s"],
                     "stops_per_vehicle": held_stops(opt, traj)}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--work", type=Path, default=ROOT / "runs" / "bench" / "offsets")
    ap.add_argument("--steps", default="10,5,2,1")
    ap.add_argument("--cycle", type=float, default=28.7)
    a = ap.parse_args(argv)
    a.work.mkdir(parents=True, exist_ok=True)
    rank = lambda d: sorted(d, key=d.get)
    by_step = {}
    for step in a.steps.split(","):
        model = a.work / f"grid_step{step}.json.gz"
        if not model.is_file():
            run_cli(["import-network", str(ROOT / "networks" / "grid" / "grid.sumocfg"), "--step", step, "-o", str(model)],
                    a.work / f"import{step}.log")
        delays = model_delays(model, a.cycle)
        model_d = {k: v["delay_s"] for k, v in delays.items()}
        by_step[step] = {"model": delays, "model_order": rank(model_d),
                         "two_way_gain_s": model_d["own"] - model_d["two_way"]}
        print(f"--step {step}: " + ", ".join(f"{k} {v['delay_s']:.2f} s, {v['stops_per_vehicle']:.2f} stops"
                                             for k, v in delays.items()), flush=True)
    doc = {"figure": f"the grid's offsets at {a.cycle:g} s cycles: the model's delay per vehicle by step, against SUMO's",
           "cycle_s": a.cycle, "by_step": by_step, "sumo_delay_s": SUMO_DELAY_S, "sumo_order": rank(SUMO_DELAY_S),
           "sumo_two_way_gain_s": SUMO_DELAY_S["own"] - SUMO_DELAY_S["two_way"]}
    write_result(a.out, doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The DEDP's delay at one signal by model step: mean field, Monte Carlo and a fluid queue.

    python tools/bench_signal_queue.py --out benchmarks/signal_queue.json [--steps 1,2,5,10] [--runs 400]

One approach of 300 m at 10 m/s (cells), one lane of 0.5 veh/s, a signal green for
30 of every 66 s (30 s green, 3 s yellow, 30 s red, 3 s yellow), 120 vehicles
departing 5 s apart (0.2 veh/s: a degree of saturation of 0.91).  Per model step the
queue delay per vehicle (the predicted delay less the driver loss) under mean field,
and under the exact DEDP by Monte Carlo (``simulate/sampler.py``), against the fluid
queue of the same arrivals (first in, first out at 0.5 veh/s while green) and SUMO's
(the same junction by netconvert, SUMO's default car, ``--sumo-seeds`` seeds): its
timeLoss less the driver loss the model's delay adds (``model/delay.py``).
"""
from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from benchinfo import ROOT, write_result  # noqa: E402
from make_grid import sumo_binary  # noqa: E402

sys.path.insert(0, str(ROOT))

CYCLE_S, GREEN_S, SAT_VPS, SPACING_S, VEHICLES, LENGTH_M, SPEED_MPS = 66.0, 30.0, 0.5, 5.0, 120, 300.0, 10.0


def model(dt: float):
    from dedp_sumo.model.build import RawActivity, RawLeg, RawMovement, RawPlan, build_model
    from dedp_sumo.model.core import Location, Scoring, SignalPhase, SignalPlan, TimeGrid

    def link(lid, length, cap):
        return Location(id=f"link:{lid}", kind="link", source_id=lid, length_m=length, lanes=1.0,
                        freespeed_mps=SPEED_MPS, flow_capacity_vps=cap, storage_veh=1000.0)

    half = (CYCLE_S - 2 * 3.0) / 2
    phases = (SignalPhase("Gr", GREEN_S, 5, 55), SignalPhase("yr", 3, 3, 3), SignalPhase("rG", half, 5, 55),
              SignalPhase("ry", 3, 3, 3))
    sp = SignalPlan("J", "0", 0.0, phases, links=(("a", "c", 0, 0), ("x", "c", 0, 0)))
    plans = [RawPlan(f"v{i}", (RawActivity("origin", "a", end_s=i * SPACING_S), RawActivity("destination", "c")),
                     (RawLeg("car", i * SPACING_S, ("a", "c")),)) for i in range(VEHICLES)]
    m = build_model(name="queue", source_format="test", source_files=["queue"],
                    links=[link("a", LENGTH_M, SAT_VPS), link("c", 100.0, 10.0)],
                    movements=[RawMovement("a", "c", signal=0, phases=(0,))], plans=plans, signals=[sp],
                    time=TimeGrid(0.0, dt, int(1200 / dt)), scoring=Scoring())
    return dataclasses.replace(m, road_cells=True)


def fluid_delay_s() -> float:
    """First in, first out at SAT_VPS while green: the mean wait of the arrivals."""
    prev, waits = -1e9, []
    for i in range(VEHICLES):
        arrive = i * SPACING_S + LENGTH_M / SPEED_MPS
        t = max(arrive, prev + 1.0 / SAT_VPS)
        if t % CYCLE_S >= GREEN_S:
            t = (t // CYCLE_S + 1) * CYCLE_S
        prev = t
        waits.append(t - arrive)
    return sum(waits) / len(waits)


def sumo_delay_s(seeds: int) -> dict:
    """SUMO on the same junction: the approach W->C, a cross road N->C for the other
    green; mean timeLoss and waiting time per vehicle over ``seeds`` runs."""
    from dedp_sumo.model.delay import DRIVER_LOSS

    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        (d / "q.nod.xml").write_text(f'<nodes><node id="W" x="-{LENGTH_M:g}" y="0"/><node id="C" x="0" y="0" '
                                     'type="traffic_light"/><node id="E" x="100" y="0"/><node id="N" x="0" y="100"/>'
                                     '<node id="S" x="0" y="-100"/></nodes>\n')
        (d / "q.edg.xml").write_text("<edges>" + "".join(
            f'<edge id="{a}{b}" from="{a}" to="{b}" numLanes="1" speed="{SPEED_MPS:g}"/>'
            for a, b in (("W", "C"), ("C", "E"), ("N", "C"), ("C", "S"))) + "</edges>\n")
        net = d / "q.net.xml"
        subprocess.run([sumo_binary("netconvert"), "--node-files", str(d / "q.nod.xml"), "--edge-files",
                        str(d / "q.edg.xml"), "--no-turnarounds", "true", "-o", str(net), "--no-warnings", "true"],
                       check=True, capture_output=True)
        root = ET.parse(net).getroot()
        n = len(root.find("tlLogic").find("phase").get("state"))
        approach = {int(c.get("linkIndex")): c.get("from") == "WC" for c in root.iter("connection") if c.get("tl")}
        state = lambda we, ns: "".join(we if approach.get(i) else ns for i in range(n))
        half = (CYCLE_S - 2 * 3.0) / 2
        (d / "p.add.xml").write_text(
            '<additional><tlLogic id="C" type="static" programID="q" offset="0">'
            f'<phase duration="{GREEN_S:g}" state="{state("G", "r")}"/><phase duration="3" state="{state("y", "r")}"/>'
            f'<phase duration="{half:g}" state="{state("r", "G")}"/><phase duration="3" state="{state("r", "y")}"/>'
            "</tlLogic></additional>\n")
        (d / "r.rou.xml").write_text(f'<routes><flow id="f" begin="0" end="{VEHICLES * SPACING_S:g}" '
                                     f'period="{SPACING_S:g}" from="WC" to="CE" departSpeed="max"/></routes>\n')
        loss, wait = [], []
        for seed in range(1, seeds + 1):
            out = d / "trips.xml"
            subprocess.run([sumo_binary("sumo"), "-n", str(net), "-r", str(d / "r.rou.xml"), "-a", str(d / "p.add.xml"),
                            "--tripinfo-output", str(out), "--no-step-log", "true", "--no-warnings", "true",
                            "--seed", str(seed), "--end", "2000"], check=True, capture_output=True)
            trips = ET.parse(out).getroot().findall("tripinfo")
            loss += [float(t.get("timeLoss")) for t in trips]
            wait += [float(t.get("waitingTime")) for t in trips]
    speeds, deficits = zip(*DRIVER_LOSS)
    ff = (LENGTH_M + 100.0) / SPEED_MPS
    import numpy as np

    driver = float(np.interp(SPEED_MPS, speeds, deficits)) / SPEED_MPS * ff
    return {"time_loss_s": sum(loss) / len(loss), "waiting_s": sum(wait) / len(wait), "driver_loss_s": driver,
            "queue_delay_s": sum(loss) / len(loss) - driver, "vehicles": len(loss), "seeds": seeds}


def queue_delays(dt: float, runs: int) -> dict:
    from dedp_sumo.model.delay import predicted_delay
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
    from dedp_sumo.optim.export import policy_tables
    from dedp_sumo.simulate.sampler import BatchedTablePolicy, sample_trajectories

    m = model(dt)
    opt = EPOptimizer(m, OptimizeConfig(controls=("signals",), epochs=0, signal_timing="cycle"))
    traj = opt.evaluate()
    tables = policy_tables(opt, traj)
    queue = lambda mean: (lambda d: d["delay_s"] - d["driver_loss_s"])(
        predicted_delay(m, opt.link_counts(mean), tables["planned_curve"], tables["departure_curve"]))
    mc = sample_trajectories(opt.cm, opt.engine, BatchedTablePolicy(opt.policy), runs, seed=1)
    return {"mean_field_s": queue(traj.mean), "monte_carlo_s": queue(mc.mean.to(traj.mean.dtype)), "runs": runs}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--steps", default="1,2,5,10")
    ap.add_argument("--runs", type=int, default=400)
    ap.add_argument("--sumo-seeds", type=int, default=3)
    a = ap.parse_args(argv)
    fluid = fluid_delay_s()
    sumo = sumo_delay_s(a.sumo_seeds)
    print(f"SUMO: timeLoss {sumo['time_loss_s']:.1f} s, less the driver loss {sumo['queue_delay_s']:.1f} s, "
          f"waiting {sumo['waiting_s']:.1f} s", flush=True)
    rows = {}
    for s in a.steps.split(","):
        rows[s] = queue_delays(float(s), a.runs)
        print(f"--step {s}: mean field {rows[s]['mean_field_s']:.1f} s, Monte Carlo {rows[s]['monte_carlo_s']:.1f} s, "
              f"fluid {fluid:.1f} s", flush=True)
    write_result(a.out, {"figure": "queue delay per vehicle at one signal (degree of saturation 0.91) by model step: "
                                   "mean field and Monte Carlo of the DEDP against a fluid queue and SUMO",
                         "fluid_s": fluid, "sumo": sumo, "by_step": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())

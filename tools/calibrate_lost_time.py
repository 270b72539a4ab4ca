#!/usr/bin/env python3
"""Measure in SUMO how many vehicles a green discharges: the start-up lost time.

    python tools/calibrate_lost_time.py --out benchmarks/lost_time.json [--greens 8,12,20,30,42] [--seeds 3]
        [--lanes 2] [--speed 13.89] [--vtype 'accel="2.6" decel="4.5" ...']

One junction as ``tools/make_grid.py`` builds them (netgenerate, by default two lanes
per direction, 13.89 m/s, 200 m approaches, SUMO's default car), with a static program
of two greens of G seconds, each followed by netgenerate's yellow (3 s here), and every
approach fed far beyond its capacity straight on, so that a queue waits at every
green.  An ``instantInductionLoop`` on each lane just past the junction records
every vehicle that crossed.  Per G, the vehicles per approach and cycle in the
steady state (after ``--warmup-s``) are averaged over the approaches, cycles and
seeds, and the line ``N = s (G - L)`` is fitted: ``s`` is SUMO's saturation flow
and ``L`` the start-up lost time as the model counts it (the green phase minus what
its queue discharges at ``s``, with the yellow counted as red; the vehicles SUMO
lets through on yellow make up part of the start-up loss).

The model side is what ``optimize --signal-timing cycle`` computes for the same
junction: the approach's capacity (the importer's 1,800 veh/h per lane) times its
green in a cycle as :class:`~dedp_sumo.inference.signal_timing.SignalTiming` lays
it out, less ``STARTUP_LOST_S``.  ``tests/test_signal_timing.py`` runs this tool and
checks the two agree.

The lost time depends on the road and the fleet (docs/figures.md has other roads'
and fleets'), so a scenario unlike the grid measures its own and passes it
to ``optimize --lost-time``.
"""
from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "tools"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))
from benchinfo import commit, cpu_name  # noqa: E402
from make_grid import sumo_binary  # noqa: E402

#: straight-on movements (approach, exit); phase 0 serves the first two
MOVES = (("left0A0", "A0right0"), ("right0A0", "A0left0"), ("bottom0A0", "A0top0"), ("top0A0", "A0bottom0"))
FEED_VPH_PER_LANE = 2000  # about what a lane discharges at all-green: queues wait at every green
#: SUMO's default passenger car (Krauss), as a vType's attributes
DEFAULT_VTYPE = 'accel="2.6" decel="4.5" sigma="0.5" tau="1.0" length="5.0" minGap="2.5"'


@dataclass(frozen=True)
class Junction:
    """One netgenerate junction and its own two-phase program (green, yellow, green, yellow)."""

    net: Path
    lanes: int
    states: tuple[str, str, str, str]
    yellow_s: float


def build_net(work: Path, lanes: int = 2, speed: float = 13.89) -> Junction:
    """The junction as tools/make_grid.py builds them (netgenerate, tls.guess), with
    ``lanes`` lanes per direction at ``speed`` m/s; netgenerate picks the yellow."""
    from dedp_sumo.importers import safexml

    net = work / "junction.net.xml"
    subprocess.run([sumo_binary("netgenerate"), "--grid", "--grid.number", "1", "--grid.length", "200",
                    "--grid.attach-length", "200", "--default.lanenumber", str(lanes), "--default.speed", f"{speed:g}",
                    "--tls.guess", "true", "--no-turnarounds", "true", "--seed", "1", "-o", str(net)],
                   check=True, capture_output=True)
    phases = [(float(el.get("duration")), el.get("state")) for ev, el in safexml.iter_elements(net, {"phase"})
              if ev == "end" and el.tag == "phase"]
    if len(phases) != 4 or "y" not in phases[1][1]:
        raise SystemExit(f"{net}: netgenerate gave a program of {len(phases)} phases; the calibration needs its usual "
                         f"green, yellow, green, yellow (try another --lanes)")
    return Junction(net, lanes, tuple(st for _, st in phases), phases[1][0])


def _program(j: Junction, G: float) -> str:
    durations = (G, j.yellow_s, G, j.yellow_s)
    return ('<tlLogic id="A0" type="static" programID="calibration" offset="0">'
            + "".join(f'<phase duration="{d:g}" state="{st}"/>' for d, st in zip(durations, j.states)) + "</tlLogic>")


def write_demand(j: Junction, sim_s: float, vtype: str = DEFAULT_VTYPE) -> Path:
    rou = j.net.parent / "feed.rou.xml"
    rou.write_text(f'<routes>\n    <vType id="calibration" {vtype}/>\n' + "".join(
        f'    <flow id="f{i}" type="calibration" from="{a}" to="{b}" begin="0" end="{sim_s:g}" '
        f'vehsPerHour="{FEED_VPH_PER_LANE * j.lanes}" departLane="best" departSpeed="max"/>\n'
        for i, (a, b) in enumerate(MOVES)) + "</routes>\n")
    return rou


def discharge(j: Junction, rou: Path, G: float, seed: int, sim_s: float, warmup_s: float) -> dict:
    """Vehicles each approach discharges per cycle under greens of G s (SUMO run)."""
    work = j.net.parent
    tag = f"g{G:g}_s{seed}"
    out = work / f"{tag}.det.xml"
    add = work / f"{tag}.add.xml"
    loops = "".join(f'<instantInductionLoop id="{b}_{ln}" lane="{b}_{ln}" pos="1" file="{out.name}"/>'
                    for _, b in MOVES for ln in range(j.lanes))
    add.write_text(f"<additional>{_program(j, G)}{loops}</additional>\n")
    subprocess.run([sumo_binary("sumo"), "-n", str(j.net), "-r", str(rou), "-a", str(add), "--seed", str(seed),
                    "--end", f"{sim_s:g}", "--no-step-log", "--no-warnings", "--duration-log.disable"],
                   cwd=work, check=True, capture_output=True)
    from dedp_sumo.importers import safexml

    crossed: dict[str, set[tuple[str, float]]] = {b: set() for _, b in MOVES}
    for ev, el in safexml.iter_elements(out, {"instantOut"}):
        if ev == "end" and el.tag == "instantOut" and el.get("state") == "enter":
            crossed[el.get("id").rsplit("_", 1)[0]].add((el.get("vehID"), float(el.get("time"))))
    C = 2 * (G + j.yellow_s)
    first, last = int(warmup_s // C) + 1, int(sim_s // C) - 1  # whole cycles in the steady state
    per_cycle = []
    for i, (_, b) in enumerate(MOVES):
        start = 0.0 if i < 2 else G + j.yellow_s  # the approach's green starts here in each cycle
        # a vehicle crosses the loop a few seconds after the stop line: count it in the
        # cycle whose green (or the red after it) it left in
        cyc = [int((t - start) // C) for _, t in crossed[b]]
        per_cycle += [sum(1 for k in cyc if k == c) for c in range(first, last)]
    return {"green_s": G, "seed": seed, "cycles": last - first, "per_cycle": sum(per_cycle) / max(len(per_cycle), 1)}


def fit(points: list[tuple[float, float]]) -> tuple[float, float]:
    """Least squares N = s (G - L): (s in veh/s per approach, L in s)."""
    n = len(points)
    gx = sum(g for g, _ in points) / n
    ny = sum(v for _, v in points) / n
    s = sum((g - gx) * (v - ny) for g, v in points) / sum((g - gx) ** 2 for g, _ in points)
    return s, gx - ny / s


def model_discharge(j: Junction, rou: Path, greens: list[float]) -> dict:
    """Per G: what the model's cycle timing lets the same approach discharge per cycle."""
    import dataclasses

    import torch

    from dedp_sumo.importers.sumo import import_sumo
    from dedp_sumo.inference.compiled import compile_model
    from dedp_sumo.inference.signal_timing import STARTUP_LOST_S, SignalTiming
    from dedp_sumo.model.core import TimeGrid

    out = {}
    for G in greens:
        add = j.net.parent / f"model_g{G:g}.add.xml"
        add.write_text(f"<additional>{_program(j, G)}</additional>\n")
        cfg = j.net.parent / f"model_g{G:g}.sumocfg"
        cfg.write_text(f'<configuration><input><net-file value="{j.net.name}"/><route-files value="{rou.name}"/>'
                       f'<additional-files value="{add.name}"/></input></configuration>\n')
        model = import_sumo(cfg, [], begin_s=0.0, end_s=600.0)
        C = 2 * (G + j.yellow_s)
        model = dataclasses.replace(model, time=TimeGrid(0.0, 1.0, int(C)))  # one cycle in 1 s steps
        cm = compile_model(model, dtype=torch.float64)
        timing = SignalTiming(model, cm)
        green_s = sum(timing.green_at(cm.phase_default, t) for t in range(cm.H))  # [P] seconds per cycle
        link = next(l for l in model.locations if l.is_link and l.source_id == MOVES[0][0])
        out[G] = {"per_cycle": float(green_s.max()) * link.flow_capacity_vps, "capacity_vps": link.flow_capacity_vps,
                  "lost_s": STARTUP_LOST_S}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--greens", default="8,12,20,30,42", help="green times to run, seconds")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--sim-s", type=float, default=1800.0)
    ap.add_argument("--warmup-s", type=float, default=300.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--lanes", type=int, default=2, help="lanes per direction (default 2, as the bundled grid)")
    ap.add_argument("--speed", type=float, default=13.89, help="speed limit, m/s (default 13.89)")
    ap.add_argument("--vtype", default=DEFAULT_VTYPE,
                    help=f"the vehicles' vType attributes, as in a route file (default SUMO's car: {DEFAULT_VTYPE})")
    a = ap.parse_args(argv)
    greens = [float(g) for g in a.greens.split(",")]
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="lost-time-") as tmp:
        j = build_net(Path(tmp), a.lanes, a.speed)
        rou = write_demand(j, a.sim_s, a.vtype)
        with ThreadPoolExecutor(a.jobs) as pool:  # each run is its own sumo process
            runs = list(pool.map(lambda gs: discharge(j, rou, gs[0], gs[1], a.sim_s, a.warmup_s),
                                 [(g, s) for g in greens for s in range(a.seeds)]))
        model = model_discharge(j, rou, greens)
    by_g = {g: sum(r["per_cycle"] for r in runs if r["green_s"] == g) / a.seeds for g in greens}
    s, L = fit(list(by_g.items()))
    doc = {
        "figure": f"vehicles one approach ({a.lanes} lanes) discharges per green, SUMO against the model",
        "junction": (f"netgenerate 1x1 grid as tools/make_grid.py: {a.lanes} lanes, {a.speed:g} m/s, 200 m approaches, "
                     f"yellow {j.yellow_s:g} s"),
        "vtype": a.vtype,
        "sumo_saturation_vph_per_lane": round(s * 3600 / a.lanes, 1), "sumo_lost_s": round(L, 3),
        "model_capacity_vph_per_lane": round(next(iter(model.values()))["capacity_vps"] * 3600 / a.lanes, 1),
        "model_lost_s": next(iter(model.values()))["lost_s"],
        "per_green": [{"green_s": g, "sumo_per_cycle": round(by_g[g], 3), "model_per_cycle": round(model[g]["per_cycle"], 3),
                       "model_over_sumo": round(model[g]["per_cycle"] / by_g[g], 4)} for g in greens],
        "runs": runs, "seeds": a.seeds, "sim_s": a.sim_s, "warmup_s": a.warmup_s, "wall_s": round(time.perf_counter() - t0, 1),
        "machine": {"cpu": cpu_name(), "python": platform.python_version()}, "commit": commit(),
    }
    from dedp_sumo.atomic import atomic_write

    with atomic_write(a.out) as fh:
        fh.write(json.dumps(doc, indent=1) + "\n")
    print(json.dumps({k: doc[k] for k in ("sumo_saturation_vph_per_lane", "sumo_lost_s", "model_capacity_vph_per_lane",
                                          "model_lost_s", "per_green")}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

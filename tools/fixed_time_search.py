#!/usr/bin/env python3
"""How good can a fixed-time plan be in SUMO itself?  A reference for `optimize`'s plan.

    python tools/fixed_time_search.py RUN_DIR [--cycles 28.8,31,36,45] [--levels 8]
        [--top 5] [--runs 5] [--workers 2] [--out benchmarks/grid_fixed_time.json]

The model chooses a plan from its own prediction; this searches SUMO directly, in a
family that holds the textbook coordinations.  Every fixed-time program of RUN_DIR's
scenario runs one common cycle C (green phases stretched or cut in proportion, yellow
and all-red kept) with offsets linear in the junction's coordinates,
``offset = C (a x / dx + b y / dy) / levels`` modulo C, for a, b = 0 .. levels - 1
(dx, dy: the smallest spacing between the signals' x and y coordinates).  On a grid
that is every green wave along a diagonal, including the two-way pattern (a = b =
levels / 2: neighbours half a cycle apart).  Each plan is replayed once (seed
``--seed``) by ``dedp-sumo validate``'s own machinery; the ``--top`` best are replayed
again on ``--runs`` seeds, side by side with RUN_DIR's ``dedp`` plan and
``delay_based``, so that the figures compare on the same seeds.

The bundled grid (RUN_DIR: the README's ``--step 5 --controls cycles`` run):
``benchmarks/grid_fixed_time.json``.
"""
from __future__ import annotations

import argparse
import json
import platform
import sys
import tempfile
import time
from pathlib import Path
from xml.sax.saxutils import quoteattr

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "tools"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))
from benchinfo import commit, cpu_name  # noqa: E402


def junction_xy(net_file: Path, ids) -> dict[str, tuple[float, float]]:
    import sumolib

    net = sumolib.net.readNet(str(net_file), withPrograms=False)
    return {i: net.getNode(i).getCoord() for i in ids if net.hasNode(i)}


def spacing(values) -> float:
    v = sorted(set(round(x, 3) for x in values))
    gaps = [b - a for a, b in zip(v, v[1:]) if b - a > 1.0]
    return min(gaps) if gaps else 1.0


def write_plan(programs, xy, cycle_s: float, a: int, b: int, levels: int, dx: float, dy: float, path: Path) -> None:
    from dedp_sumo.atomic import atomic_write
    from dedp_sumo.baselines.signals import is_green

    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<additional>"]
    for tid, p in sorted(programs.items()):
        if p.type != "static" or tid not in xy:
            continue
        greens = sum(ph.duration_s for ph in p.phases if is_green(ph.state))
        fixed = p.cycle_s - greens
        factor = max(cycle_s - fixed, 1.0) / max(greens, 1e-9)
        x, y = xy[tid]
        offset = (cycle_s * (a * x / dx + b * y / dy) / levels) % cycle_s
        lines.append(f"    <tlLogic id={quoteattr(tid)} type=\"static\" programID=\"search\" offset=\"{offset:.2f}\">")
        for ph in p.phases:
            d = ph.duration_s * factor if is_green(ph.state) else ph.duration_s
            lines.append(f"        <phase duration=\"{d:.2f}\" state={quoteattr(ph.state)}/>")
        lines.append("    </tlLogic>")
    lines.append("</additional>")
    with atomic_write(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--cycles", default="28.8,31,36,45")
    ap.add_argument("--levels", type=int, default=8)
    ap.add_argument("--top", type=int, default=5)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "grid_fixed_time.json")
    args = ap.parse_args(argv)

    from dedp_sumo.atomic import atomic_write
    from dedp_sumo.baselines.signals import read_programs
    from dedp_sumo.commands.validate import validate
    from dedp_sumo.replay.plan import ReplayPlan
    from dedp_sumo.replay.scenario import scenario_for_run

    t0 = time.time()
    with tempfile.TemporaryDirectory(prefix="fixed_time_") as tmp:
        work = Path(tmp)
        scenario = scenario_for_run(args.run_dir, work / "scenario")
        programs = read_programs(scenario)
        xy = junction_xy(scenario.net_file, programs)
        dx, dy = spacing(v[0] for v in xy.values()), spacing(v[1] for v in xy.values())
        plans = {}
        for c in (float(x) for x in args.cycles.split(",")):
            for a in range(args.levels):
                for b in range(args.levels):
                    name = f"C{c:g}_a{a}_b{b}"
                    path = work / "plans" / f"{name}.add.xml"
                    path.parent.mkdir(parents=True, exist_ok=True)
                    write_plan(programs, xy, c, a, b, args.levels, dx, dy, path)
                    plans[name] = {"cycle_s": c, "a": a, "b": b, "file": path}
        extra = [ReplayPlan(n, additional_files=(p["file"],), notes="fixed-time search") for n, p in plans.items()]
        first = validate(args.run_dir, work / "search", runs=1, seed=args.seed, baselines=(), workers=args.workers,
                         progress=True, extra_plans=extra).report["policies"]
        ranked = sorted(plans, key=lambda n: first[n]["delay_s"] if first[n]["delay_s"] is not None else float("inf"))
        top = ranked[:args.top]
        confirm = validate(args.run_dir, work / "confirm", runs=args.runs, seed=args.seed,
                           baselines=("original", "delay_based"), workers=args.workers, progress=True,
                           extra_plans=[e for e in extra if e.policy in top]).report["policies"]

    def row(pol):
        return {"delay_s": pol["delay_s"], "interval95": pol["interval95"].get("delay_s"), "runs_ok": pol["runs_ok"]}

    doc = {
        "figure": "average delay (s) of fixed-time plans searched in SUMO: one common cycle, offsets linear in the "
                  "junction coordinates; the best again on more seeds beside the run's dedp plan and delay_based",
        "run_dir": str(args.run_dir), "scenario": scenario.name, "signals": len(xy),
        "family": {"cycles_s": [float(x) for x in args.cycles.split(",")], "levels": args.levels, "dx_m": dx, "dy_m": dy},
        "search": {"seed": args.seed, "plans": len(plans),
                   "delay_s": {n: first[n]["delay_s"] for n in ranked}},
        "confirm": {"seeds": list(range(args.seed, args.seed + args.runs)),
                    "policies": {n: {**row(confirm[n]), **({k: plans[n][k] for k in ("cycle_s", "a", "b")}
                                                             if n in plans else {})} for n in confirm}},
        "wall_s": round(time.time() - t0, 1),
        "machine": {"cpu": cpu_name(), "python": platform.python_version()}, "commit": commit(),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(args.out, "w") as fh:
        json.dump(doc, fh, indent=1)
    best = min((n for n in top), key=lambda n: confirm[n]["delay_s"] or float("inf"))
    print(f"{args.out}: best fixed-time plan {best} {confirm[best]['delay_s']:.1f} s over {args.runs} seeds; "
          f"dedp {confirm['dedp']['delay_s']:.1f} s, delay_based {confirm['delay_based']['delay_s']:.1f} s, "
          f"original {confirm['original']['delay_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Benchmark ``import_sumo`` on a generated network of >= 2,000 edges and 10,000 trips.

    python tools/bench_import.py --out benchmarks/import.json [--grid 23] [--trips 10000]

The network (netgenerate, seeded) and the trips (randomTrips, seeded) are made in a
temporary folder; the import runs in a fresh subprocess so that its peak RSS
(``resource.getrusage``) is the importer's own.  Writes a JSON list of records
``{"figure": "import_sumo", "edges", "trips", "import_s", "peak_rss_mb", "machine", "commit"}``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_grid import ROOT, netgenerate, random_trips  # noqa: E402
from benchinfo import commit, cpu_name  # noqa: E402

_CHILD = r"""
import json, resource, sys, time
from pathlib import Path
import dedp_sumo.importers.sumo as S
spent = {"build_model_s": 0.0, "routing_s": 0.0}
def timed(fn, key):
    def wrapper(*a, **kw):
        t = time.perf_counter()
        try:
            return fn(*a, **kw)
        finally:
            spent[key] += time.perf_counter() - t
    return wrapper
S.build_model = timed(S.build_model, "build_model_s")  # model assembly (dedp_sumo.model.build)
# the demand reader streams (plans is a generator), so time the routing itself
S.Router.tree = timed(S.Router.tree, "routing_s")  # shortest-path trees of the trips' origins
S.Router.path = timed(S.Router.path, "routing_s")
t0 = time.perf_counter()
m = S.import_sumo(Path(sys.argv[1]), [Path(sys.argv[2])])
dt = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux
print(json.dumps({"import_s": dt, "peak_rss_mb": rss, "edges": len(m.road_links), "agents": len(m.agents),
                  "signals": len(m.signals), "events": len(m.events), **spent}))
"""


def _machine() -> str:
    cpu = cpu_name()
    return f"{platform.system()} {platform.machine()}, {cpu}, {os.cpu_count()} CPUs, Python {platform.python_version()}"


def run(grid: int, trips: int, repeats: int) -> list[dict]:
    with tempfile.TemporaryDirectory() as tmp:
        net = Path(tmp) / "bench.net.xml"
        netgenerate(net, ["--grid", "--grid.number", str(grid), "--grid.length", "200", "--default.lanenumber", "2",
                          "--tls.guess", "true", "--seed", "1"])
        rou = Path(tmp) / "bench.trips.xml"
        horizon = 3600.0
        random_trips(net, rou, begin=0, end=horizon, period=horizon / trips, args=["--seed", "42"])
        n_trips = rou.read_text().count("<trip ")
        out = []
        for _ in range(repeats):
            res = subprocess.run([sys.executable, "-c", _CHILD, str(net), str(rou)], capture_output=True, text=True, check=True)
            r = json.loads(res.stdout.strip().splitlines()[-1])
            out.append({
                "figure": "import_sumo", "edges": r["edges"], "trips": n_trips, "agents": r["agents"], "signals": r["signals"],
                "events": r["events"], "import_s": round(r["import_s"], 3), "peak_rss_mb": round(r["peak_rss_mb"], 1),
                # build_model pulls the streamed plans, so its time includes the routing
                "routing_s": round(r["routing_s"], 3), "build_model_s": round(r["build_model_s"] - r["routing_s"], 3),
                "read_s": round(r["import_s"] - r["build_model_s"], 3),
                "net_mb": round(net.stat().st_size / 2**20, 2), "machine": _machine(), "commit": commit(),
            })
        return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "import.json")
    ap.add_argument("--grid", type=int, default=23, help="grid junctions per side (23 gives 2,024 edges)")
    ap.add_argument("--trips", type=int, default=10000)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args(argv)
    records = run(a.grid, a.trips, a.repeats)
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(records, indent=1) + "\n")
    for r in records:
        print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())

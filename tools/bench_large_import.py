#!/usr/bin/env python3
"""Large inputs: a ~100 MB SUMO network and 1,000,000-trip demand files import by
streaming, in bounded memory.

    python tools/bench_large_import.py --out benchmarks/large_import.json [--dir DIR] [--cases net,trips,plans]
        [--net-mb 100] [--trips 250000,500000,1000000] [--seed 1] [--append]

Everything is generated deterministically (``--seed``) into ``--dir`` (default: a
temporary folder, removed afterwards; a given folder keeps the files and reuses
them on the next run):

* ``net``: a netgenerate grid (2 lanes, guessed traffic lights, 200 m blocks) sized
  to about ``--net-mb`` MB, imported plain and gzip-compressed with 10,000 trips
  between 500 zone edges;
* ``trips``: ``--trips`` SUMO ``<trip>``\\ s (from/to drawn from every edge, departures
  over one hour) on the 2,024-edge grid of ``tools/bench_import.py``, plain and gzip;
* ``plans``: MATSim plans v4 on SynthTown's network (the equil network): persons
  with h-w-h plans and node routes over the 9 parallel routes, two trips each, so
  ``--trips`` trips are ``trips / 2`` persons, plain and gzip.

Each import (``import_network``, model file written as ``.json.gz``) runs in a fresh
child process; its wall time and peak RSS (the child's own ``VmHWM``: ``ru_maxrss``
of a child also counts the parent's RSS at the fork) are recorded, with the peak
RSS of a child that only imports the modules as the baseline.  Writes a JSON list of records ``{"figure": "large_import", "case",
"format", "compressed", "input_mb", "edges", "trips", "agents", "import_s",
"peak_rss_mb", "baseline_rss_mb", "rss_per_trip_kb", "phases_s", "machine",
"commit"}`` followed by one ``{"figure": "large_import_scaling", ...}`` record per
case with the fitted RSS growth per trip.
"""
from __future__ import annotations

import argparse
import gzip
import json
import math
import os
import platform
import random
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from dedp_sumo.atomic import atomic_write  # noqa: E402
from benchinfo import commit, cpu_name  # noqa: E402
from make_grid import ROOT, netgenerate  # noqa: E402

SYNTH_NET = ROOT / "networks" / "synthtown" / "network.xml"

_CHILD = r"""
import json, sys, time
from pathlib import Path
import dedp_sumo.model.build as B
import dedp_sumo.model.io as IO
import dedp_sumo.importers.sumo as S
import dedp_sumo.importers.matsim as M
from dedp_sumo.commands import import_network as C
spent = {}
def timed(mod, name, key):
    fn = getattr(mod, name)
    def wrapper(*a, **kw):
        t = time.perf_counter()
        try:
            return fn(*a, **kw)
        finally:
            spent[key] = spent.get(key, 0.0) + time.perf_counter() - t
    setattr(mod, name, wrapper)
timed(S, "_read_net", "read_net_s")
timed(M, "read_network", "read_net_s")
timed(C, "save_model", "save_model_s")
def peak_rss_mb():
    # VmHWM belongs to this process's own address space (new at exec); ru_maxrss
    # would also count the parent's RSS at the fork
    with open("/proc/self/status") as fh:
        return int(fh.read().split("VmHWM:")[1].split()[0]) / 1024
args = json.loads(sys.argv[1])
if args.get("noop"):
    print(json.dumps({"peak_rss_mb": peak_rss_mb()}))
    raise SystemExit(0)
t0 = time.perf_counter()
m = C.import_network(Path(args["source"]), Path(args["out"]), plans=Path(args["plans"]) if args.get("plans") else None,
                     routes=[Path(r) for r in args.get("routes", [])])
dt = time.perf_counter() - t0
print(json.dumps({"peak_rss_mb": peak_rss_mb(), "import_s": dt, "edges": len(m.road_links), "agents": len(m.agents), "events": len(m.events),
                  "locations": len(m.locations), "phases_s": {k: round(v, 2) for k, v in spent.items()}}))
"""


def _machine() -> str:
    return f"{platform.system()} {platform.machine()}, {cpu_name()}, {os.cpu_count()} CPUs, Python {platform.python_version()}"


def run_child(args: dict, timeout: float = 3600) -> dict:
    """Run one import in a fresh interpreter; returns its result, with ``peak_rss_mb``
    the child's own peak RSS (VmHWM) and ``maxrss_mb`` its ``os.wait4`` ru_maxrss."""
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        p = subprocess.Popen([sys.executable, "-c", _CHILD, json.dumps(args)], stdout=out, stderr=err, env=env, cwd=ROOT)
        t0 = time.monotonic()
        while True:
            pid, status, usage = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() - t0 > timeout:
                p.kill()
                pid, status, usage = os.wait4(p.pid, 0)
                break
            time.sleep(0.05)
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        if p.returncode != 0:
            raise RuntimeError(f"import child failed (rc {p.returncode}): {err.read()[-3000:]}")
        res = json.loads(out.read().strip().splitlines()[-1])
    res["maxrss_mb"] = usage.ru_maxrss / 1024.0  # KiB on Linux; includes the parent's RSS at the fork
    res["wall_s"] = time.monotonic() - t0
    return res


# --------------------------------------------------------------------------- inputs


def _gzip_copy(src: Path) -> Path:
    dst = src.with_name(src.name + ".gz")
    if not dst.exists():
        with open(src, "rb") as fi, gzip.open(dst.with_suffix(".tmp"), "wb", compresslevel=6) as fo:
            shutil.copyfileobj(fi, fo, 1 << 20)
        dst.with_suffix(".tmp").replace(dst)
    return dst


def _grid_net(path: Path, n: int) -> Path:
    if not path.exists():
        tmp = path.with_name("." + path.name)
        netgenerate(tmp, ["--grid", "--grid.number", str(n), "--grid.length", "200", "--default.lanenumber", "2",
                          "--tls.guess", "true", "--seed", "1"])
        tmp.replace(path)
    return path


def _edges(net: Path) -> list[str]:
    """Normal edges of a generated grid net (all allow cars), in file order."""
    from dedp_sumo.importers.sumo import _top_level  # streams, dropping each element

    return [el.get("id") for _, el in _top_level(net) if el.tag == "edge" and not el.get("function")]


def _write_trips(path: Path, edges: list[str], trips: int, seed: int, zones: int | None = None) -> Path:
    """``trips`` trips over one hour between random distinct edges (of ``zones``
    edges drawn once, when given: one Dijkstra per zone keeps routing a big net short)."""
    if path.exists():
        return path
    rng = random.Random(seed)
    pool = rng.sample(edges, zones) if zones else edges
    tmp = path.with_name("." + path.name)
    with open(tmp, "w") as fh:
        fh.write('<?xml version="1.0" encoding="UTF-8"?>\n<routes>\n')
        for i in range(trips):
            o = rng.choice(pool)
            d = rng.choice(pool)
            while d == o:
                d = rng.choice(pool)
            fh.write(f'    <trip id="t{i}" depart="{3600.0 * i / trips:.2f}" from="{o}" to="{d}"/>\n')
        fh.write("</routes>\n")
    tmp.replace(path)
    return path


def _write_plans(path: Path, persons: int, seed: int) -> Path:
    """SynthTown-style plans v4: home at link 1, work at link 20, a node route over
    one of the 9 parallel routes each way, end times spread over the morning/afternoon."""
    if path.exists():
        return path
    rng = random.Random(seed)
    tmp = path.with_name("." + path.name)
    with open(tmp, "w") as fh:
        fh.write('<?xml version="1.0" encoding="utf-8"?>\n<!DOCTYPE plans SYSTEM "http://www.matsim.org/files/dtd/plans_v4.dtd">\n<plans>\n')
        for i in range(persons):
            k = rng.randint(3, 11)
            leave = 6 * 3600 + rng.randint(0, 7200)
            back = 16 * 3600 + rng.randint(0, 7200)
            fh.write(
                f'<person id="{i}"><plan selected="yes">'
                f'<act type="h" link="1" end_time="{leave // 3600:02d}:{leave % 3600 // 60:02d}:{leave % 60:02d}"/>'
                f'<leg mode="car"><route>2 {k} 12</route></leg>'
                f'<act type="w" link="20" end_time="{back // 3600:02d}:{back % 3600 // 60:02d}:{back % 60:02d}"/>'
                f'<leg mode="car"><route>13 14 15 1</route></leg>'
                f'<act type="h" link="1"/></plan></person>\n'
            )
        fh.write("</plans>\n")
    tmp.replace(path)
    return path


# --------------------------------------------------------------------------- cases


def _record(case: str, fmt: str, files: list[Path], r: dict, trips: int, baseline: float) -> dict:
    size = sum(f.stat().st_size for f in files) / 2**20
    grow = r["peak_rss_mb"] - baseline
    return {
        "figure": "large_import", "case": case, "format": fmt, "compressed": files[-1].suffix == ".gz",
        "input_mb": round(size, 1), "files_mb": {f.name: round(f.stat().st_size / 2**20, 1) for f in files},
        "edges": r["edges"], "locations": r["locations"], "events": r["events"], "trips": trips, "agents": r["agents"],
        "import_s": round(r["import_s"], 2), "peak_rss_mb": round(r["peak_rss_mb"], 1), "baseline_rss_mb": round(baseline, 1),
        "rss_per_trip_kb": round(grow * 1024 / trips, 3) if trips else None, "phases_s": r["phases_s"],
        "machine": _machine(), "commit": commit(),
    }


def _fit(records: list[dict]) -> dict | None:
    """Least-squares peak RSS = a + b * trips over the records of one case."""
    pts = [(r["trips"], r["peak_rss_mb"]) for r in records]
    if len(pts) < 2:
        return None
    n = len(pts)
    mx = sum(x for x, _ in pts) / n
    my = sum(y for _, y in pts) / n
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    b = sum((x - mx) * (y - my) for x, y in pts) / sxx
    a = my - b * mx
    # log-log exponent of the RSS growth above the baseline (1.0 = linear in the trips)
    base = records[0]["baseline_rss_mb"]
    lx = [math.log(x) for x, _ in pts]
    ly = [math.log(max(y - base, 1e-3)) for _, y in pts]
    lmx, lmy = sum(lx) / n, sum(ly) / n
    expo = sum((u - lmx) * (v - lmy) for u, v in zip(lx, ly)) / sum((u - lmx) ** 2 for u in lx)
    return {"intercept_mb": round(a, 1), "mb_per_100k_trips": round(b * 1e5, 1), "growth_exponent": round(expo, 3)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "large_import.json")
    ap.add_argument("--dir", type=Path, help="where the inputs go (kept and reused); default a temporary folder")
    ap.add_argument("--cases", default="net,trips,plans")
    ap.add_argument("--net-mb", type=float, default=100.0)
    ap.add_argument("--trips", default="250000,500000,1000000")
    ap.add_argument("--net-trips", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--append", action="store_true", help="keep the records of the other cases already in --out")
    a = ap.parse_args(argv)
    cases = [c for c in a.cases.split(",") if c]
    sizes = [int(s) for s in a.trips.split(",") if s]
    tmp = None
    if a.dir is None:
        tmp = tempfile.mkdtemp(prefix="dedp-large-")
        d = Path(tmp)
    else:
        d = a.dir
        d.mkdir(parents=True, exist_ok=True)
    records: list[dict] = []
    try:
        work = d / "out"
        work.mkdir(exist_ok=True)
        base = run_child({"noop": True})["peak_rss_mb"]
        print(f"baseline (interpreter + dedp_sumo imported): {base:.1f} MB", file=sys.stderr)

        def measure(case, fmt, args, files, trips):
            r = run_child(args)
            rec = _record(case, fmt, files, r, trips, base)
            records.append(rec)
            print(json.dumps(rec), flush=True)
            for f in work.iterdir():
                f.unlink()

        if "net" in cases:
            n = max(2, round(23 * math.sqrt(a.net_mb / 7.22)))  # 23x23 junctions give 7.22 MB
            net = _grid_net(d / f"grid{n}.net.xml", n)
            trips = _write_trips(d / f"grid{n}.trips{a.net_trips}.xml", _edges(net), a.net_trips, a.seed, zones=500)
            for src in (net, _gzip_copy(net)):
                measure("net", "sumo", {"source": str(src), "routes": [str(trips)], "out": str(work / "m.json.gz")},
                        [trips, src], a.net_trips)
        if "trips" in cases:
            net = _grid_net(d / "grid23.net.xml", 23)
            edges = _edges(net)
            for n_trips in sizes:
                trips = _write_trips(d / f"grid23.trips{n_trips}.xml", edges, n_trips, a.seed)
                for src in (trips, _gzip_copy(trips)):
                    measure("trips", "sumo", {"source": str(net), "routes": [str(src)], "out": str(work / "m.json.gz")},
                            [net, src], n_trips)
                for f in (trips, trips.with_name(trips.name + ".gz")):
                    if tmp:
                        f.unlink()
        if "plans" in cases:
            for n_trips in sizes:
                plans = _write_plans(d / f"plans{n_trips // 2}.xml", n_trips // 2, a.seed)
                for src in (plans, _gzip_copy(plans)):
                    measure("plans", "matsim", {"source": str(SYNTH_NET), "plans": str(src), "out": str(work / "m.json.gz")},
                            [SYNTH_NET, src], n_trips)
                for f in (plans, plans.with_name(plans.name + ".gz")):
                    if tmp:
                        f.unlink()
        for case in ("trips", "plans"):
            for compressed in (False, True):
                rs = [r for r in records if r["case"] == case and r["compressed"] == compressed]
                fit = _fit(rs)
                if fit:
                    rec = {"figure": "large_import_scaling", "case": case, "compressed": compressed,
                           "trips": [r["trips"] for r in rs], "peak_rss_mb": [r["peak_rss_mb"] for r in rs],
                           "import_s": [r["import_s"] for r in rs], **fit, "machine": _machine(), "commit": commit()}
                    records.append(rec)
                    print(json.dumps(rec), flush=True)
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
    if a.append and a.out.is_file():
        kept = [r for r in json.loads(a.out.read_text()) if r.get("case") not in cases]
        records = kept + records
    with atomic_write(a.out) as fh:
        fh.write(json.dumps(records, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

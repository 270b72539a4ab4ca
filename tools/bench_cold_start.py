#!/usr/bin/env python3
"""The README's first command on a fresh clone: what the fused engine's kernels cost
before and during the first ``optimize``, the C++ kernels against numba's, side by side.

    python tools/bench_cold_start.py --out benchmarks/cold_start.json [--repeats 2]

``build_s``: ``setup.py build_ext --force`` of the C++ kernels into a temporary
folder (what ``pip install`` adds, once).  ``optimize_s``: the wall time of
``dedp-sumo optimize`` on SynthTown (``--sample-factor 0.2``, as the README's first
command) in a fresh process with empty numba and inductor caches, with
``DEDP_FUSED_KERNELS=native`` and ``=numba``, alternated ``--repeats`` times.  The
cold figure of the C++ kernels is ``build_s + optimize_s``: build time counts.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from benchinfo import commit, cpu_name  # noqa: E402

TARGET_S = 15.0


def build_s(tmp: Path) -> float:
    t = time.perf_counter()
    subprocess.run([sys.executable, "setup.py", "-q", "build_ext", "--force", "--build-temp", str(tmp / "bt"),
                    "--build-lib", str(tmp / "bl")], cwd=ROOT, check=True, capture_output=True)
    return round(time.perf_counter() - t, 2)


def optimize_s(model: Path, out: Path, kernels: str) -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, DEDP_FUSED_KERNELS=kernels, NUMBA_CACHE_DIR=cache, TORCHINDUCTOR_CACHE_DIR=cache,
                   PYTHONPATH=str(ROOT))
        t = time.perf_counter()
        res = subprocess.run([sys.executable, "-m", "dedp_sumo", "optimize", str(model), "-o", str(out)], env=env,
                             capture_output=True, text=True)
        wall = time.perf_counter() - t
    if res.returncode:
        return {"error": (res.stderr.strip().splitlines() or [""])[-1]}
    run = json.loads((out / "run.json").read_text())
    m = re.search(r"(\d+) epochs", res.stdout + res.stderr)
    return {"optimize_s": round(wall, 2), "epochs": int(m.group(1)) if m else None,
            "kernels_ran": run.get("engine", {}).get("ran", {}).get("kernels"), "value": run.get("value"),
            "loadavg": [round(x, 2) for x in os.getloadavg()]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "cold_start.json")
    ap.add_argument("--repeats", type=int, default=2)
    a = ap.parse_args(argv)
    doc = {"figure": "cold_start_optimize_synthtown", "commit": commit(),
           "machine": {"cpu": cpu_name(), "cpu_count": os.cpu_count(), "shared": "see loadavg per record"},
           "target_s": TARGET_S, "records": []}
    with tempfile.TemporaryDirectory(prefix="bench-cold-") as tmp:
        tmp = Path(tmp)
        st = ROOT / "networks" / "synthtown"
        model = tmp / "synthtown.json.gz"
        subprocess.run([sys.executable, "-m", "dedp_sumo", "import-network", str(st / "network.xml"), "--plans",
                        str(st / "plans.xml"), "--sample-factor", "0.2", "-o", str(model)], check=True, capture_output=True,
                       env=dict(os.environ, PYTHONPATH=str(ROOT)))
        for rep in range(a.repeats):
            for kernels in ("native", "numba"):
                r = {"kernels": kernels, "repeat": rep, **optimize_s(model, tmp / f"run-{kernels}-{rep}", kernels)}
                if kernels == "native":
                    r["build_s"] = build_s(tmp / f"build-{rep}")
                    if "optimize_s" in r:
                        r["cold_s"] = round(r["build_s"] + r["optimize_s"], 2)
                elif "optimize_s" in r:
                    r["cold_s"] = r["optimize_s"]
                doc["records"].append(r)
                print(json.dumps(r), flush=True)
    best = {}
    for r in doc["records"]:
        if "cold_s" in r:
            best[r["kernels"]] = min(best.get(r["kernels"], 1e9), r["cold_s"])
    doc["summary"] = {"cold_s": best, "met": {k: v <= TARGET_S for k, v in best.items()}}
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(doc, indent=1) + "\n")
    print(json.dumps(doc["summary"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

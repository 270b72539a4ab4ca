#!/usr/bin/env python3
"""Time the fused engine against the torch path, side by side in one run.

    python tools/bench_fused.py --out benchmarks/fused.json [--epochs 2] [--scenarios synthtown,berlin,tiny]

One epoch is what an optimizer epoch computes in mean field: ``ep_value`` of the
table policy (``EPOptimizer(model, OptimizeConfig(reward="linear"))``) and its
``backward()``, on the torch path and on the fused engine with each of its kernels
(numba's and the C++ ones).  Each (scenario, variant) runs in a fresh subprocess, so ``peak_rss_mb``
is that run's own peak and every cache starts empty: ``first_epoch_s`` includes
torch.compile (torch, an empty inductor cache) or the numba jit (fused, an empty
NUMBA_CACHE_DIR); ``first_epoch_cached_s`` is a second process's first epoch on the
numba cache the first one wrote (what every later run pays).  ``epoch_s`` is the
fastest of ``--epochs`` timed epochs after the first.

Scenarios: ``synthtown`` (``networks/synthtown`` at ``--sample-factor 0.2``),
``berlin`` (``networks/berlin_size``, 1,647 locations, 1,440 steps, the paper's
aggregate splits as in bench_ep.py), ``tiny`` (tests/models.py's chain at 1,440
steps: its epoch per step is the per-step fixed cost of each impl).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))
from benchinfo import commit, cpu_name  # noqa: E402

TARGETS = {"berlin_fused_epoch_s": 1.0, "berlin_speedup": 10.0, "fixed_cost_per_step_us": 20.0}


#: (impl, the fused engine's kernels) side by side
VARIANTS = (("torch", None), ("fused", "numba"), ("fused", "native"))


def child(model_path: str, impl: str, kernels: str | None, epochs: int) -> dict:
    import torch

    torch.set_num_threads(1)
    from dedp_sumo.inference.ep import ep_value
    from dedp_sumo.inference.options import EngineOptions
    from dedp_sumo.model.io import load_model
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig

    model = load_model(model_path)
    opt = EPOptimizer(model, OptimizeConfig(reward="linear"), engine_options=EngineOptions(engine=impl, kernels=kernels or "auto"))

    cpu = []  # process CPU time per epoch: less sensitive than wall time to other processes

    def epoch():
        for p in opt.params:
            p.grad = None
        t, c = time.perf_counter(), time.process_time()
        v = ep_value(opt.engine, opt.policy, None, opt.objective)
        t1 = time.perf_counter()
        (-v / opt.population).backward()
        t2 = time.perf_counter()
        cpu.append(time.process_time() - c)
        return float(v.detach()), t1 - t, t2 - t1

    v0, f0, b0 = epoch()
    runs = [epoch() for _ in range(epochs)]
    best = min(runs, key=lambda r: r[1] + r[2])
    grad = torch.cat([p.grad.flatten() for p in opt.params if p.grad is not None])
    cm = opt.cm
    fe = getattr(opt.engine, "_fused", None)
    return {"impl": impl, "kernels": fe.kind if fe is not None else None, "locations": cm.M, "agents": len(model.agents), "steps": cm.H, "kernel_entries": cm.kernel_entries,
            "fused_used": fe is not None,
            "first_epoch_s": round(f0 + b0, 3), "epoch_s": round(best[1] + best[2], 4),
            "forward_s": round(best[1], 4), "backward_s": round(best[2], 4), "epoch_s_all": [round(r[1] + r[2], 4) for r in runs],
            "epoch_cpu_s": round(min(cpu[1:]), 4),
            "value": v0, "grad_norm": float(grad.norm()), "grad_finite": bool(torch.isfinite(grad).all()),
            "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1),
            "loadavg": [round(x, 2) for x in os.getloadavg()]}


def _run(args, env_extra) -> dict:
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", PYTHONPATH=str(ROOT), **env_extra)
    res = subprocess.run([sys.executable, str(Path(__file__).resolve()), *args], capture_output=True, text=True, env=env)
    lines = [x for x in res.stdout.splitlines() if x.startswith("{")]
    if res.returncode or not lines:
        return {"error": (res.stderr.strip().splitlines() or [""])[-1]}
    return json.loads(lines[-1])


def _models(tmp: Path, names) -> dict[str, Path]:
    from dedp_sumo.commands.import_network import import_network
    from dedp_sumo.model.io import save_model

    out = {}
    if "synthtown" in names:
        st = ROOT / "networks" / "synthtown"
        import_network(st / "network.xml", tmp / "st.json", plans=st / "plans.xml", sample_factor=0.2)
        out["synthtown"] = tmp / "st.json"
    if "berlin" in names:
        d = ROOT / "networks" / "berlin_size"
        import_network(d / "network.xml.gz", tmp / "berlin.json.gz", plans=d / "plans.xml.gz", route_choice="any")
        out["berlin"] = tmp / "berlin.json.gz"
    if "tiny" in names:
        sys.path.insert(0, str(ROOT / "tests"))
        from models import chain_model

        save_model(chain_model(n_agents=3, steps=1440, step_s=1.0, length=10.0, speed=2.0), tmp / "tiny.json")
        out["tiny"] = tmp / "tiny.json"
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "fused.json")
    ap.add_argument("--epochs", type=int, default=2)
    ap.add_argument("--scenarios", default="tiny,synthtown,berlin")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--impl", help=argparse.SUPPRESS)
    ap.add_argument("--kernels", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        print(json.dumps(child(a.child, a.impl, a.kernels, a.epochs)))
        return 0
    import torch

    names = a.scenarios.split(",")
    doc = {"figure": "fused_engine_epoch", "commit": commit(),
           "machine": {"cpu": cpu_name(), "cpu_count": os.cpu_count(), "torch": torch.__version__, "threads": 1,
                       "shared": "other processes share this machine; see loadavg per record"},
           "config": "ep_value (mean field, table policy, OptimizeConfig(reward='linear'), float32 model) + backward; "
                     "torch: EngineOptions(engine='torch') (compiled step core where the work is large); fused: EngineOptions(engine='fused', kernels='numba' or 'native'; the default 'auto' is native where built)",
           "targets": TARGETS, "records": []}
    with tempfile.TemporaryDirectory(prefix="bench-fused-") as tmp:
        models = _models(Path(tmp), names)
        for name in names:
            for impl, kernels in VARIANTS:
                with tempfile.TemporaryDirectory() as cache:
                    env = {"TORCHINDUCTOR_CACHE_DIR": cache, "NUMBA_CACHE_DIR": cache}
                    args = ["--child", str(models[name]), "--impl", impl] + (["--kernels", kernels] if kernels else [])
                    r = _run(args + ["--epochs", str(a.epochs)], env)
                    if impl == "fused" and "error" not in r:
                        r2 = _run(args + ["--epochs", "1"], env)
                        r["first_epoch_cached_s"] = r2.get("first_epoch_s")
                r["scenario"] = name
                doc["records"].append(r)
                print(json.dumps(r), flush=True)
    by = {(r["scenario"], r.get("kernels") or r.get("impl")): r for r in doc["records"] if "epoch_s" in r}
    summary = {}
    for name in names:
        t, f, nb = by.get((name, "torch")), by.get((name, "native")), by.get((name, "numba"))
        f = f or nb  # the fused figure is the default kernels' (native where built)
        if t and f:
            summary[name] = {"torch_epoch_s": t["epoch_s"], "fused_epoch_s": f["epoch_s"], "fused_kernels": f["kernels"],
                             "numba_epoch_s": nb["epoch_s"] if nb else None,
                             "numba_over_native": round(nb["epoch_s"] / f["epoch_s"], 2) if nb and f is not nb else None,
                             "speedup": round(t["epoch_s"] / f["epoch_s"], 2),
                             "torch_epoch_cpu_s": t.get("epoch_cpu_s"), "fused_epoch_cpu_s": f.get("epoch_cpu_s"),
                             "cpu_speedup": round(t["epoch_cpu_s"] / f["epoch_cpu_s"], 2) if f.get("epoch_cpu_s") else None,
                             "value_rel_diff": abs(t["value"] - f["value"]) / max(abs(t["value"]), 1e-300),
                             "per_step_us": {"torch": round(t["epoch_s"] / t["steps"] * 1e6, 1),
                                             "fused": round(f["epoch_s"] / f["steps"] * 1e6, 1)}}
    doc["summary"] = summary
    if "berlin" in summary:
        b = summary["berlin"]
        doc["met"] = {"berlin_fused_epoch_s": b["fused_epoch_s"] <= TARGETS["berlin_fused_epoch_s"],
                      "berlin_speedup": b["speedup"] >= TARGETS["berlin_speedup"]}
    if "tiny" in summary:
        doc.setdefault("met", {})["fixed_cost_per_step_us"] = summary["tiny"]["per_step_us"]["fused"] <= TARGETS["fixed_cost_per_step_us"]
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(doc, indent=1) + "\n")
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())

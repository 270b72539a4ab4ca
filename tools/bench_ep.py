#!/usr/bin/env python3
"""Time one optimizer epoch over a size sweep ending at the Berlin-size scenario, on
each engine side by side.

    python tools/bench_ep.py --out benchmarks/ep.json [--threads 1] [--quick] [--engines torch,fused]

Every size point runs on each engine (``impl``: ``torch``, the reference, and
``fused``, the default, with ``kernels`` the ones it ran), each in a fresh subprocess,
so ``ru_maxrss`` is that run's own peak and torch.compile and numba start cold from
empty caches (``first_epoch_s``: the warm-up epoch below).  ``by_engine`` holds each
engine's fitted exponents (epoch time against locations, steps, and kernel entries x
steps), per-step model and peak memory, with a line through the steps sweep's peaks
that says what a day at 5 s steps (17,280) needs.  Size points:

* locations: ``tools/make_berlin_size.py --fraction f`` for ``--fractions``
  (default 1/8, 1/4, 1/2, 1) at 1,440 steps (the full one imports
  ``networks/berlin_size/``);
* steps: the full scenario with its day cut into ``--steps`` steps (default 180,
  360, 720; 1,440 is the full point), i.e. ``TimeGrid(begin, horizon / H, H)``.

Per point: ``EPOptimizer(model, OptimizeConfig(reward="linear"))``; the **warm-up** epoch
(``opt.epoch()`` number 0: torch.compile of the step core, the message refresh of
``ep_sweeps`` forward-backward sweeps, the differentiable objective and its
backward); then ``--epochs`` **timed** epochs (numbers 1.., which do not refresh the
messages).  Before every timed epoch the policy and Adam state are restored to their
values before the warm-up, so each timed epoch computes on the scenario's own
(finite) controls even if an update went wrong (``grad_finite`` records whether the
warm-up gradient was finite).  ``refresh_s`` is the message refresh measured inside
the warm-up epoch (it includes compiling the step core and the backward step),
``refresh_warm_s`` one more refresh after the timed epochs, ``compile_s`` = warm-up -
refresh_warm - epoch (an estimate), and ``amortized_epoch_s`` = epoch + refresh_warm /
ep_refresh (one refresh every ``ep_refresh`` epochs).

``flops_per_epoch`` estimates the kernel arithmetic of one timed epoch.  Per step,
a bucket of ``n`` locations with ``S`` states costs: for the full kernel two
``[n, S, S]`` matrices (thinning B, arrivals A), each built elementwise (log-binomial
+ two products of count and log-probability + their sum + exp: ~6 flops per entry,
exp counted as one) and applied as a batched mat-vec (2 flops): 8 flops per entry and
matrix; for a binomial (facility) bucket ``n * S`` pmf entries at ~12 flops; and for
every event into a link its acceptance lookups (one per own count, or per grid point
of a binomial bucket, in the links' prefix sums; see ``step_flops``) at ~5 flops per
entry.  Times 3 for the forward pass, the backward's in-graph recompute and the
backward pass::

    flops_per_epoch = 3 * H * (sum_exact 2 * 8 * n S^2 + sum_binomial 12 * n S + 5 * acceptance entries)

The event-flow tables (``[events, S]`` and the acceptance tables against the link
supports), the policy and the optimizer step are left out, so this is a lower bound
of the work, good for comparing with the machine's ``torch.matmul`` rate.

SynthTown (``networks/synthtown`` imported with ``--sample-factor 0.2``) is run to
convergence with ``EPOptimizer(model, OptimizeConfig()).run()``, ``optimize``'s
defaults (the duration reward since it exists; stopped after
``--synthtown-max-s`` seconds if it has not converged by then).

``--parts`` picks what runs: ``sweep`` (the seven size points), ``synthtown`` (to
convergence, cold), ``malloc`` (the full point again with
``MALLOC_MMAP_THRESHOLD_=65536``, separating glibc's retention of freed heap from live
memory); ``--merge`` adds to an existing ``--out``.  The recorded ``benchmarks/ep.json``
came from ``--parts sweep`` then ``--merge --parts malloc,synthtown --synthtown-max-s 1200``.

Results go to ``--out`` atomically after every point, so an interrupted run keeps
what it measured.  The machine is shared with other processes; ``loadavg`` is
recorded before and after every point.
"""
from __future__ import annotations

import argparse
import copy
import json
import math
import os
import platform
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

#: the horizon engine issue's targets, for the default engine (fused)
TARGETS = {"berlin_epoch_s": 1.0, "berlin_speedup": 10.0, "peak_rss_gb": 4.0, "exponent": 1.1}
#: the engines of every size point, side by side (EngineOptions.engine)
ENGINES = ("torch", "fused")
FLOPS_PER_ENTRY = 8  # per matrix entry: ~6 elementwise (incl. exp) + 2 for the mat-vec
FLOPS_PER_PMF_ENTRY = 12
FLOPS_PER_ACCEPT_ENTRY = 5
PASSES = 3  # forward + in-graph recompute + backward


def step_flops(cm, index) -> tuple[float, int]:
    """(kernel flops of one step, acceptance-table entries of one step).

    Acceptance entries: with the prefix-sum acceptance (``index.accept_impl ==
    "prefix"``) one lookup per (event into a link, own count or grid point) plus the
    two prefix tables of every link (``2 * links * S_link``); with the dense sum, every
    such pair times the link support ``S_link``."""
    f = 0.0
    accept = 0
    prefix = getattr(index, "accept_impl", "dense") == "prefix"
    for b, tl in zip(cm.buckets, index.to_link):
        n = b.stop - b.start
        f += 2 * FLOPS_PER_ENTRY * n * b.size ** 2 if b.family == "exact" else FLOPS_PER_PMF_ENTRY * n * b.size
        g = len(index.accept_grid[b.size][0]) if b.family == "binomial" and b.size in index.accept_grid else b.size
        accept += int(tl.numel()) * g * (1 if prefix else index.link_size)
    if prefix:
        accept += 2 * int(index.link_rows.numel()) * index.link_size
    return f + FLOPS_PER_ACCEPT_ENTRY * accept, accept


# --------------------------------------------------------------------------- child


def _loadavg() -> list[float]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return []


def _with_steps(model, steps: int | None):
    import dataclasses

    from dedp_sumo.model.core import TimeGrid

    if not steps or steps == model.time.steps:
        return model
    horizon = model.time.end_s - model.time.begin_s
    return dataclasses.replace(model, time=TimeGrid(model.time.begin_s, horizon / steps, steps))


def child(model_path: str, steps: int | None, epochs: int, threads: int, profile: str | None, engine: str) -> dict:
    import torch

    torch.set_num_threads(threads)
    from dedp_sumo.inference.options import EngineOptions
    from dedp_sumo.model.io import load_model
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig

    load0 = _loadavg()
    t = time.perf_counter()
    model = _with_steps(load_model(model_path), steps)
    load_s = time.perf_counter() - t
    rss_loaded = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    # the linear reward, as when the recorded sweep ran (the duration score adds three
    # [facilities] vector ops per step)
    cfg = OptimizeConfig(reward="linear")
    t = time.perf_counter()
    opt = EPOptimizer(model, cfg, engine_options=EngineOptions(engine=engine))
    init_s = time.perf_counter() - t
    cm = opt.cm
    refresh = {"s": 0.0, "n": 0}
    orig_refresh = opt.refresh_messages

    def timed_refresh():
        t0 = time.perf_counter()
        orig_refresh()
        refresh["s"] += time.perf_counter() - t0
        refresh["n"] += 1

    opt.refresh_messages = timed_refresh  # epoch() calls self.refresh_messages()
    policy0 = copy.deepcopy(opt.policy.state_dict())
    adam0 = copy.deepcopy(opt.opt.state_dict()) if opt.opt else None

    t = time.perf_counter()
    v0 = opt.epoch()
    warmup_s = time.perf_counter() - t
    grad_finite = all(bool(torch.isfinite(p.grad).all()) for p in opt.params if p.grad is not None)
    refresh_s = refresh["s"]
    times, values = [], []
    prof_table = None
    for i in range(epochs):
        opt.policy.load_state_dict(policy0)
        if adam0 is not None:
            opt.opt.load_state_dict(copy.deepcopy(adam0))
        assert opt.epoch_index % max(1, cfg.ep_refresh) != 0, "a timed epoch would refresh the messages"
        if profile and i == epochs - 1:
            from torch.profiler import ProfilerActivity, profile as tprofile

            with tprofile(activities=[ProfilerActivity.CPU]) as prof:
                t = time.perf_counter()
                values.append(opt.epoch())
                times.append(time.perf_counter() - t)
            prof_table = prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=30)
        else:
            t = time.perf_counter()
            values.append(opt.epoch())
            times.append(time.perf_counter() - t)
    # a refresh on warm graphs: the warm-up's refresh also compiles the step core and
    # the backward step, which is no part of the refresh that comes every ep_refresh epochs
    t = time.perf_counter()
    orig_refresh()
    refresh_warm_s = time.perf_counter() - t
    refresh_table = None
    if profile:
        from torch.profiler import ProfilerActivity, profile as tprofile

        with tprofile(activities=[ProfilerActivity.CPU]) as prof:
            t = time.perf_counter()
            orig_refresh()
            refresh_prof_s = time.perf_counter() - t
        refresh_table = prof.key_averages().table(sort_by="self_cpu_time_total", row_limit=20)
        Path(profile).write_text(
            f"# one timed epoch ({times[-1]:.2f} s, under the profiler)\n{prof_table}\n\n"
            f"# one message refresh ({refresh_prof_s:.2f} s, under the profiler)\n{refresh_table}\n"
        )
    epoch_s = min(times) if times else float("nan")
    nS2 = sum((b.stop - b.start) * b.size ** 2 for b in cm.buckets)
    f_step, accept = step_flops(cm, opt.engine.index)
    flops = PASSES * cm.H * f_step
    s = model.summary()
    fe = getattr(opt.engine, "_fused", None)
    return {
        "impl": engine, "kernels": fe.kind if fe is not None else None,
        "passes": dict(opt.engine.passes), "first_epoch_s": round(warmup_s, 3),
        # the flat marginals of one time point (the fused pass keeps H + 1 of them in float64)
        "state_entries": fe.NS if fe is not None else None,
        "locations": s["locations"], "road_links": s["road_links"], "facilities": s["facilities"], "agents": s["agents"],
        "events": s["events"], "diverges": s["diverges"], "steps": cm.H, "time_points": cm.H + 1, "step_s": cm.dt,
        "buckets": [[b.size, b.stop - b.start] for b in cm.buckets], "sum_n_S2": nS2,
        "kernel_entries": cm.kernel_entries, "acceptance_entries": accept,
        "families": [b.family for b in cm.buckets], "acceptance": opt.engine.index.accept_impl,
        "epoch_s": round(epoch_s, 3), "epoch_s_all": [round(x, 3) for x in times],
        "warmup_s": round(warmup_s, 3), "refresh_s": round(refresh_s, 3), "refresh_warm_s": round(refresh_warm_s, 3),
        "compile_s_est": round(max(0.0, warmup_s - refresh_warm_s - epoch_s), 3),
        "amortized_epoch_s": round(epoch_s + refresh_warm_s / max(1, cfg.ep_refresh), 3),
        "init_s": round(init_s, 3), "load_s": round(load_s, 3), "compiled": bool(opt.engine.compiled),
        "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1),
        "rss_after_load_mb": round(rss_loaded, 1),
        "flops_per_epoch": float(flops), "achieved_gflops": round(flops / epoch_s / 1e9, 3) if times else None,
        "warmup_value": v0, "timed_values": values, "grad_finite": grad_finite,
        "value_finite": all(math.isfinite(v) for v in [v0, *values]),
        "threads": torch.get_num_threads(), "loadavg_before": load0, "loadavg_after": _loadavg(),
    }


def child_synthtown(max_s: float, threads: int) -> dict:
    import torch

    torch.set_num_threads(threads)
    from dedp_sumo.commands.import_network import import_network
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig

    load0 = _loadavg()
    st = ROOT / "networks" / "synthtown"
    with tempfile.TemporaryDirectory() as tmp:
        model = import_network(st / "network.xml", Path(tmp) / "st.json", plans=st / "plans.xml", sample_factor=0.2)
    cfg = OptimizeConfig()
    opt = EPOptimizer(model, cfg)

    class _Stop(Exception):
        pass

    t0 = time.perf_counter()

    def on_epoch(o):
        if time.perf_counter() - t0 > max_s:
            raise _Stop

    stopped = False
    try:
        opt.run(on_epoch=on_epoch)
    except _Stop:
        stopped = True
    wall = time.perf_counter() - t0
    h = opt.history
    return {
        "scenario": "synthtown", "sample_factor": 0.2, "locations": len(model.locations), "agents": len(model.agents),
        "steps": model.time.steps, "reward": opt.reward, "epochs": len(h), "wall_s": round(wall, 2), "converged": opt.converged(),
        "stopped_at_wall_limit": stopped, "max_epochs": cfg.max_epochs,
        "first_epoch_s": round(h[0]["wall_s"], 3) if h else None,
        "median_epoch_s": round(sorted(x["wall_s"] for x in h[1:])[len(h[1:]) // 2], 3) if len(h) > 1 else None,
        "value_first": h[0]["value"] if h else None, "value_last": h[-1]["value"] if h else None,
        "value_best": max(x["value"] for x in h) if h else None,
        "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1),
        "threads": torch.get_num_threads(), "loadavg_before": load0, "loadavg_after": _loadavg(),
    }


# --------------------------------------------------------------------------- parent


def _code_hash() -> str:
    """sha256 of the package sources: detects edits made while the benchmark runs."""
    import hashlib

    h = hashlib.sha256()
    for f in sorted((ROOT / "dedp_sumo").rglob("*.py")):
        h.update(f.relative_to(ROOT).as_posix().encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _machine(threads: int) -> dict:
    import torch

    cpu = cpu_name()
    mem = None
    try:
        mem = round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)
    except (ValueError, OSError):
        pass
    return {
        "platform": platform.platform(), "cpu": cpu, "cpu_count": os.cpu_count(), "memory_gb": mem,
        "python": platform.python_version(), "torch": torch.__version__,
        "cpu_capability": torch.backends.cpu.get_cpu_capability(), "threads": threads,
        "shared": "other processes share this machine; see loadavg per record",
    }


def matmul_gflops(threads: int, n: int = 2048, repeats: int = 5) -> float:
    import torch

    old = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        a, b = torch.randn(n, n), torch.randn(n, n)
        a @ b
        best = math.inf
        for _ in range(repeats):
            t = time.perf_counter()
            a @ b
            best = min(best, time.perf_counter() - t)
        return round(2 * n ** 3 / best / 1e9, 1)
    finally:
        torch.set_num_threads(old)


def _fit(xs, ys) -> float | None:
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y and y > 0 and math.isfinite(y)]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return round(sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx, 3) if sxx > 0 else None


def _run_child(args: list[str], threads: int, timeout: float, extra_env: dict | None = None) -> dict:
    with tempfile.TemporaryDirectory(prefix="inductor-") as cache:
        env = dict(os.environ, TORCHINDUCTOR_CACHE_DIR=cache, NUMBA_CACHE_DIR=cache, OMP_NUM_THREADS=str(threads), MKL_NUM_THREADS=str(threads),
                   **(extra_env or {}))
        try:
            res = subprocess.run([sys.executable, str(Path(__file__).resolve()), *args], capture_output=True, text=True,
                                 env=env, timeout=timeout)
        except subprocess.TimeoutExpired:
            return {"error": f"timed out after {timeout:.0f} s"}
    lines = [l for l in res.stdout.strip().splitlines() if l.startswith("{")]
    if res.returncode != 0 or not lines:
        return {"error": f"exit {res.returncode}: {res.stderr.strip().splitlines()[-1:] if res.stderr.strip() else ''}"}
    return json.loads(lines[-1])


#: the sweep's models keep the paper's aggregate splits (805 diverges at full size, the
#: records' model since session 1); the default route choice leaves 6, and the policy's
#: share of an epoch is small either way
ROUTE_CHOICE = "any"


def _make_models(tmp: Path, fractions: list[float]) -> dict[float, Path]:
    gen = ROOT / "tools" / "make_berlin_size.py"
    out = {}
    for f in fractions:
        d = ROOT / "networks" / "berlin_size"
        if f == 1.0 and (d / "network.xml.gz").is_file() and (d / "plans.xml.gz").is_file():
            from dedp_sumo.commands.import_network import import_network

            import_network(d / "network.xml.gz", tmp / "berlin_1.json.gz", plans=d / "plans.xml.gz", route_choice=ROUTE_CHOICE)
            out[f] = tmp / "berlin_1.json.gz"
            continue
        sub = tmp / f"berlin_{f:g}"
        subprocess.run([sys.executable, str(gen), "--out", str(sub), "--fraction", repr(f), "--import", "--route-choice", ROUTE_CHOICE], check=True,
                       capture_output=True)
        out[f] = sub / "berlin_size.json.gz"
    return out


def _write(path: Path, doc: dict) -> None:
    from dedp_sumo.atomic import atomic_write

    with atomic_write(path) as fh:
        fh.write(json.dumps(doc, indent=1) + "\n")


def _engine_summary(recs: list[dict]) -> dict:
    """One engine's fitted exponents, per-step model, Berlin-size point and peak memory."""
    loc = sorted((r for r in recs if r.get("sweep") in ("locations", "both")), key=lambda r: r["locations"])
    stp = sorted((r for r in recs if r.get("sweep") in ("steps", "both")), key=lambda r: r["steps"])
    sweep = [r for r in recs if r.get("sweep") in ("locations", "steps", "both")]
    work = lambda r: r["kernel_entries"] * r["steps"]
    out = {"fitted_exponent": {
        "locations": _fit([r["locations"] for r in loc], [r["epoch_s"] for r in loc]),
        "steps": _fit([r["steps"] for r in stp], [r["epoch_s"] for r in stp]),
        # the measure: epoch time against kernel entries x steps, over every sweep point
        "kernel_entries_x_steps": _fit([work(r) for r in sweep], [r["epoch_s"] for r in sweep]),
    }}
    # the fused kernels' work is per state with mass, not per kernel entry (S^2 per location)
    if all(r.get("state_entries") for r in sweep):
        out["fitted_exponent"]["state_entries_x_steps"] = _fit([r["state_entries"] * r["steps"] for r in sweep],
                                                               [r["epoch_s"] for r in sweep])
    # per-step time = overhead + cost per kernel-matrix entry (location sweep)
    xs = [r.get("kernel_entries", r["sum_n_S2"]) + r.get("acceptance_entries", 0) for r in loc]
    ys = [r["epoch_s"] / r["steps"] for r in loc]
    if len(xs) >= 2:
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        sxx = sum((x - mx) ** 2 for x in xs)
        b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0
        out["per_step_model"] = {
            "formula": "epoch_s / steps = overhead + per_entry * (kernel entries + acceptance entries), least squares over the location sweep",
            "overhead_us": round((my - b * mx) * 1e6, 2), "per_entry_ns": round(b * 1e9, 3),
        }
    # peak memory against steps (the steps sweep): what a 5 s day (17,280 steps) needs
    if len(stp) >= 2:
        hs, ms = [r["steps"] for r in stp], [r["peak_rss_mb"] for r in stp]
        mh, mm = sum(hs) / len(hs), sum(ms) / len(ms)
        shh = sum((h - mh) ** 2 for h in hs)
        slope = sum((h - mh) * (m - mm) for h, m in zip(hs, ms)) / shh if shh else 0.0
        out["peak_rss_by_steps"] = {"formula": "peak_rss_mb = base + per_step * steps, least squares over the steps sweep",
                                    "base_mb": round(mm - slope * mh, 1), "per_step_mb": round(slope, 4),
                                    "day_17280_steps_gb": round((mm + slope * (17280 - mh)) / 1024, 2)}
    berlin = [r for r in recs if r.get("sweep") == "both"]
    if berlin:
        b = berlin[0]
        out["berlin"] = {k: b.get(k) for k in ("locations", "agents", "steps", "kernels", "epoch_s", "first_epoch_s",
                                               "peak_rss_mb", "state_entries", "grad_finite")}
    out["peak_rss_mb"] = max((r["peak_rss_mb"] for r in recs if r.get("sweep") != "variant"), default=None)
    return out


def _summarise(doc: dict) -> None:
    recs = [r for r in doc["records"] if "epoch_s" in r]
    doc["full_steps"] = max((r["steps"] for r in recs), default=0)
    by = {e: _engine_summary([r for r in recs if r.get("impl", "torch") == e]) for e in ENGINES}
    doc["by_engine"] = by
    codes = {r.get("code") for r in doc["records"] if r.get("code")}
    doc["code_changed_during_run"] = len(codes) > 1
    f, t = by["fused"], by["torch"]
    fb, tb = f.get("berlin"), t.get("berlin")
    ex = f["fitted_exponent"]["kernel_entries_x_steps"]
    doc["berlin_speedup"] = round(tb["epoch_s"] / fb["epoch_s"], 2) if fb and tb else None
    doc["met"] = {
        "berlin_epoch_s": (fb["epoch_s"] <= TARGETS["berlin_epoch_s"]) if fb else None,
        "berlin_speedup": (doc["berlin_speedup"] >= TARGETS["berlin_speedup"]) if doc["berlin_speedup"] else None,
        # at Berlin size and 1,440 steps (the finer steps' points need more: by_engine's peak_rss_by_steps)
        "peak_rss_gb": (fb["peak_rss_mb"] / 1024 <= TARGETS["peak_rss_gb"]) if fb else None,
        "exponent_kernel_entries_x_steps": (ex <= TARGETS["exponent"]) if ex is not None else None,
    }
    var = [r for r in recs if r.get("sweep") == "variant"]
    if var:
        doc["berlin_malloc_variant"] = {k: var[-1].get(k) for k in ("impl", "malloc", "epoch_s", "warmup_s", "peak_rss_mb")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "ep.json")
    ap.add_argument("--threads", type=int, default=1, help="torch intra-op threads in every point (default 1)")
    ap.add_argument("--fractions", default="0.125,0.25,0.5,1")
    ap.add_argument("--steps", default="180,360,720", help="step counts for the full scenario besides its own 1,440")
    ap.add_argument("--epochs", type=int, default=1, help="timed epochs per point (the minimum is reported)")
    ap.add_argument("--engines", default=",".join(ENGINES), help="comma list of the engines every point runs on")
    ap.add_argument("--child-engine", default="fused", help=argparse.SUPPRESS)
    ap.add_argument("--child-timeout", type=float, default=1200.0)
    ap.add_argument("--synthtown-max-s", type=float, default=300.0)
    ap.add_argument("--parts", default="sweep,synthtown",
                    help="comma list of: sweep (the size points), synthtown (to convergence), malloc (the full point "
                         "again with MALLOC_MMAP_THRESHOLD_=65536, to separate allocator retention from live memory)")
    ap.add_argument("--merge", action="store_true", help="add to the records already in --out instead of starting afresh")
    ap.add_argument("--quick", action="store_true", help="smoke test: 1/8 network, 60 and 120 steps, no SynthTown")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--child-steps", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--child-synthtown", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--profile", help="with --child: write torch.profiler tables of one timed epoch and one refresh here")
    a = ap.parse_args(argv)
    if a.child_synthtown:
        print(json.dumps(child_synthtown(a.synthtown_max_s, a.threads)))
        return 0
    if a.child:
        print(json.dumps(child(a.child, a.child_steps, a.epochs, a.threads, a.profile, a.child_engine)))
        return 0

    fractions = [float(x) for x in a.fractions.split(",")]
    steps = [int(x) for x in a.steps.split(",") if x]
    full_H = 1440
    parts = set(a.parts.split(","))
    if a.quick:
        fractions, steps, full_H = [0.125], [60], 120
        parts.discard("synthtown")
    t_start = time.perf_counter()
    old = json.loads(a.out.read_text()) if a.merge and a.out.is_file() else None
    doc = {
        "figure": "ep_epoch", "machine": _machine(a.threads), "commit": commit(),
        "config": "sweep: OptimizeConfig(reward='linear'), else the defaults: table policy, adam, mean field, float32, cpu; "
                  "each point on each engine: torch (compiled step core where the work is large, prefix-sum acceptance) "
                  "and fused (EngineOptions(engine='fused'), its default kernels: C++ where built)",
        "flops_formula": f"{PASSES} * H * (sum_exact 2 * {FLOPS_PER_ENTRY} * n S^2 + sum_binomial {FLOPS_PER_PMF_ENTRY} * n S + {FLOPS_PER_ACCEPT_ENTRY} * acceptance entries)",
        "matmul_gflops": matmul_gflops(a.threads),
        "matmul_gflops_by_threads": {str(t): matmul_gflops(t) for t in sorted({1, os.cpu_count() or 1})},
        "targets": TARGETS, "records": [], "synthtown": None,
    }
    run_info = {"parts": sorted(parts), "commit": doc["commit"], "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
                "matmul_gflops": doc["matmul_gflops"], "matmul_gflops_by_threads": doc["matmul_gflops_by_threads"]}
    if old:
        # machine, commit and matmul rate stay those of the first run; each run keeps its own in "runs"
        doc.update({k: old[k] for k in ("machine", "commit", "matmul_gflops", "matmul_gflops_by_threads") if k in old})
        doc["records"], doc["synthtown"] = old.get("records", []), old.get("synthtown")
        doc["runs"] = old.get("runs", [])
    doc.setdefault("runs", []).append(run_info)
    with tempfile.TemporaryDirectory(prefix="bench-ep-") as tmp:
        top = max(fractions)
        want = set(fractions) if "sweep" in parts else ({top} if "malloc" in parts else set())
        models = _make_models(Path(tmp), sorted(want))
        # the full point first, so that it is measured even if the run is cut short
        points = []
        if "sweep" in parts:
            points += [(top, full_H, "both", None)] + [(f, full_H, "locations", None) for f in sorted(fractions) if f != top]
            points += [(top, h, "steps", None) for h in sorted(steps) if h != full_H]
        if "malloc" in parts:
            points.append((top, full_H, "variant", {"MALLOC_MMAP_THRESHOLD_": "65536"}))
        for f, h, sweep, env in points:
            for engine in a.engines.split(","):
                t = time.perf_counter()
                code = _code_hash()
                r = _run_child(["--child", str(models[f]), "--child-steps", str(h), "--epochs", str(a.epochs),
                                "--threads", str(a.threads), "--child-engine", engine], a.threads, a.child_timeout, env)
                r.update({"impl": engine, "fraction": f, "sweep": sweep, "point_wall_s": round(time.perf_counter() - t, 1),
                          "malloc": " ".join(f"{k}={v}" for k, v in env.items()) if env else "glibc default",
                          "commit": commit(), "code": code if code == _code_hash() else "changed during the point"})
                doc["records"].append(r)
                _summarise(doc)
                _write(a.out, doc)
                print(json.dumps({k: r.get(k) for k in ("impl", "fraction", "locations", "agents", "steps", "epoch_s",
                                                        "first_epoch_s", "peak_rss_mb", "grad_finite", "point_wall_s",
                                                        "error")}), flush=True)
    if "synthtown" in parts:
        code = _code_hash()
        r = _run_child(["--child-synthtown", "--threads", str(a.threads), "--synthtown-max-s", str(a.synthtown_max_s)],
                       a.threads, a.synthtown_max_s + 600)
        r.update({"commit": commit(), "code": code if code == _code_hash() else "changed during the run"})
        doc["synthtown"] = r
        _write(a.out, doc)
        print(json.dumps(r), flush=True)
    run_info["wall_s"] = round(time.perf_counter() - t_start, 1)
    _summarise(doc)
    _write(a.out, doc)
    print(json.dumps({"by_engine": doc["by_engine"], "met": doc["met"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The robustness figures of issue 6: inputs tried, faults injected, runs lost.

    python tools/fault_report.py [--out benchmarks/faults.json] [--fuzz-json FILE] [--runs 12] [--trials 2]

Three campaigns, all on the bundled SynthTown (``networks/synthtown``):

* **Bad input**: the importer fuzzer's summary (tests/test_fuzz_importers.py):
  read from ``--fuzz-json`` (default ``benchmarks/fuzz.json`` when it exists), else
  the CI-sized fuzz is run with ``DEDP_FUZZ_REPORT`` set (``--no-fuzz`` skips it).
* **Faults during validate**: ``--runs`` SUMO runs per backend (local pool, and Ray
  when installed), a ``--fault-share`` of them sabotaged at a random simulated time:
  the worker killed (SIGKILL or SIGTERM), hung (it must hit ``--timeout``), or, on Ray,
  its Ray worker killed (a lost worker or node: once, which the retry must absorb,
  or on every attempt).  Every run must come back either complete, with the
  metrics of the fault-free run of the same seed, or failed with the reason that
  matches its fault; the report must be written, and no worker may be left running.
* **Interruption of optimize**: an uninterrupted ``optimize --epochs E`` is the
  reference; in ``--trials`` runs SIGINT or SIGTERM (alternating; ``--signals``) arrives
  mid-epoch after a random number of epochs, then ``--resume`` runs to E epochs.  The
  final ``training.csv`` row (epoch, value) must equal the reference's, bit for bit
  (the whole value column is compared too).

**Runs lost** counts runs that neither completed nor were reported with a reason
(validate), and interrupted runs that left no checkpoint or could not be resumed to
the end (optimize).  It must be 0; the exit status is 1 otherwise, or when a fault
was misreported or a resumed run differs.

Writes ``{"figure": "faults", "machine", "commit", "fuzz", "validate": {BACKEND: ...},
"optimize", "runs_lost", ...}`` to ``--out`` (atomically).
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))
from benchinfo import commit, cpu_name  # noqa: E402

ST = ROOT / "networks" / "synthtown"
FUZZ_TEST = ROOT / "tests" / "test_fuzz_importers.py"
#: simulate SynthTown until 07:00: people are on their way to work (departures from about 06:00)
END_S = 7 * 3600.0
#: faults strike in [FAULT_FROM_S, END_S - 60): while there is traffic, before the end
FAULT_FROM_S = 5.5 * 3600.0


def _machine() -> str:
    return f"{platform.system()} {platform.machine()}, {cpu_name()}, {os.cpu_count()} CPUs, Python {platform.python_version()}"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    # one thread everywhere: the same reduction order in every optimize process, and a shared machine
    env.update(OMP_NUM_THREADS="1", MKL_NUM_THREADS="1", PYTHONUNBUFFERED="1")
    return env


def _cli(*args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "dedp_sumo", *map(str, args)], env=_env(), capture_output=True, text=True, **kw)


def _log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------- bad input


def fuzz_figures(fuzz_json: Path | None, run: bool, work: Path) -> dict:
    src = fuzz_json if fuzz_json is not None else ROOT / "benchmarks" / "fuzz.json"
    if src.is_file():
        doc = json.loads(src.read_text())
        how = f"read {src}"
    elif fuzz_json is not None:
        raise SystemExit(f"{fuzz_json}: not found")
    elif not run:
        return {"source": "skipped (--no-fuzz)"}
    elif not FUZZ_TEST.is_file():
        return {"source": f"{FUZZ_TEST.relative_to(ROOT)} missing"}
    else:
        out = work / "fuzz.json"
        _log("fuzz: running the CI-sized importer fuzz ...")
        t0 = time.perf_counter()
        env = {**_env(), "DEDP_FUZZ_REPORT": str(out)}
        res = subprocess.run([sys.executable, "-m", "pytest", str(FUZZ_TEST), "-q", "-p", "no:cacheprovider"], env=env,
                             capture_output=True, text=True, cwd=ROOT)
        if not out.is_file():
            return {"source": "ran the CI-sized fuzz", "error": f"no summary written (pytest exit {res.returncode})",
                    "tail": res.stdout[-2000:]}
        doc = json.loads(out.read_text())
        how = f"ran the CI-sized fuzz ({time.perf_counter() - t0:.0f} s, pytest exit {res.returncode})"
    keys = ("inputs", "crashes", "hangs", "memory_failures", "message_failures", "examples_per_target", "seed",
            "deadline_s", "memory_mb", "memory", "wall_s")
    fig = {"source": how, **{k: doc.get(k) for k in keys if k in doc}}
    fig["targets"] = {name: {k: t.get(k) for k in ("inputs", "imported", "errors", "crashes", "hangs", "memory_failures",
                                                  "message_failures", "max_s", "max_peak_mb")}
                      for name, t in (doc.get("targets") or {}).items()}
    return fig


# --------------------------------------------------------------------------- validate faults


def synthtown_run_dir(work: Path) -> Path:
    """SynthTown imported at sample factor 0.2 and a RUN_DIR with no learned outputs:
    ``dedp`` then replays the scenario itself, the fault-free reference of every run."""
    model = work / "st.json.gz"
    if not model.is_file():
        res = _cli("import-network", ST / "network.xml", "--plans", ST / "plans.xml", "--sample-factor", "0.2", "-o", model)
        if res.returncode != 0:
            raise SystemExit(f"import-network failed: {res.stderr.strip()}")
    run = work / "st_run"
    run.mkdir(exist_ok=True)
    (run / "run.json").write_text(json.dumps({"model_file": str(model), "config": {"controls": []}, "outputs": []}))
    return run


def fault_plan(n_runs: int, share: float, seed: int, ray: bool) -> list[tuple[str, str, dict]]:
    """[(policy, kind, parameters)] for n_runs - 1 sabotaged-or-not runs (dedp is the n-th)."""
    rng = random.Random(seed)
    n = n_runs - 1
    n_faults = min(n, max(1, round(share * n_runs)))
    kinds = ["kill", "hang", "kill", "hang"] + (["ray_lost_once", "ray_lost_always"] if ray else [])
    faults = [kinds[i % len(kinds)] for i in range(n_faults)] + ["none"] * (n - n_faults)
    rng.shuffle(faults)
    out = []
    for i, kind in enumerate(faults):
        t = float(round(rng.uniform(FAULT_FROM_S, END_S - 60.0) / 60.0) * 60.0)
        p = {"time_s": t} if kind != "none" else {}
        if kind == "kill":
            p["signal"] = rng.choice(["SIGKILL", "SIGTERM"])
        out.append((f"run{i:02d}_{kind}", kind, p))
    return out


def _plans(faults, marks: Path):
    from dedp_sumo.replay.plan import ReplayPlan
    from dedp_sumo.replay.faults import KillRayWorkerAt
    from dedp_sumo.replay.faults import HangAt, KillAt

    plans = []
    for name, kind, p in faults:
        ctl = None
        if kind == "kill":
            ctl = KillAt(p["time_s"], int(getattr(signal, p["signal"])))
        elif kind == "hang":
            ctl = HangAt(p["time_s"])
        elif kind == "ray_lost_once":
            ctl = KillRayWorkerAt(p["time_s"], str(marks / name), attempts=1)
        elif kind == "ray_lost_always":
            ctl = KillRayWorkerAt(p["time_s"])
        plans.append(ReplayPlan(name, controller=ctl, notes=f"fault injection: {kind} {p}"))
    return plans


def _expected(kind: str, p: dict, backend: str, timeout_s: float) -> str | None:
    """The reason the report must give (None: the run must complete)."""
    if kind == "kill":
        return f"killed by {p['signal']}"
    if kind == "hang":
        return f"timeout after {timeout_s:g} s"
    if kind == "ray_lost_always" and backend == "ray":
        from dedp_sumo.replay.ray_backend import RETRIES

        return f"lost on Ray after {RETRIES + 1} attempts: "  # + Ray's error
    return None


def _left_running(needle: str) -> int:
    n = 0
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                n += needle in (proc / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                pass
    return n


def validate_campaign(backend: str, run_dir: Path, work: Path, n_runs: int, share: float, seed: int, timeout_s: float,
                      workers: int) -> dict:
    from dedp_sumo.commands.validate import validate

    faults = fault_plan(n_runs, share, seed, ray=True)  # the same plan on every backend
    rep = work / f"validate_{backend}"
    shutil.rmtree(rep, ignore_errors=True)
    _log(f"validate ({backend}): {n_runs} runs, {sum(k != 'none' for _, k, _ in faults)} sabotaged ...")
    t0 = time.perf_counter()
    validate(run_dir, rep, runs=1, seed=seed, baselines=(), workers=workers, timeout_s=timeout_s, end_s=END_S,
             backend=backend, progress=False, extra_plans=_plans(faults, work / f"marks_{backend}"))
    wall = time.perf_counter() - t0
    doc = json.loads((rep / "report.json").read_text())
    md_ok = (rep / "report.md").is_file() and "| dedp |" in (rep / "report.md").read_text()
    per_run = {r["policy"]: r for r in doc["per_run"]}
    ref = per_run.get("dedp")
    strip = lambda m: {k: v for k, v in (m or {}).items() if k != "wall_s"}
    rows, lost, misreported, differ = [], 0, 0, 0
    by_kind: dict[str, dict[str, int]] = {}
    for name, kind, p in [("dedp", "none", {})] + faults:
        r = per_run.get(name)
        want = _expected(kind, p, backend, timeout_s)
        if r is None or (r["ok"] and not r["metrics"]) or (not r["ok"] and not r["reason"]):
            outcome = "lost"
            lost += 1
        elif want is None:
            outcome = "completed" if r["ok"] else "misreported"
            # a run that was not sabotaged, or whose Ray worker was replaced, has the fault-free metrics
            if r["ok"] and ref is not None and ref["ok"] and strip(r["metrics"]) != strip(ref["metrics"]):
                outcome = "differs"
        else:
            outcome = "reported" if (not r["ok"] and r["reason"].startswith(want)) else "misreported"
        misreported += outcome == "misreported"
        differ += outcome == "differs"
        k = by_kind.setdefault(kind, {})
        k[outcome] = k.get(outcome, 0) + 1
        rows.append({"policy": name, "fault": kind, **p, "outcome": outcome,
                     "reason": r["reason"] if r else None, "wall_s": round(r["wall_s"], 2) if r else None})
    injected = sum(1 for _, k, _ in faults if _counts(k, backend))
    return {
        "backend": backend, "runs": len(rows), "faults_injected": injected, "by_fault": by_kind,
        "completed": sum(r["outcome"] == "completed" for r in rows), "reported_with_reason": sum(r["outcome"] == "reported" for r in rows),
        "misreported": misreported, "differs_from_fault_free": differ, "runs_lost": lost,
        "report_written": (rep / "report.json").is_file() and md_ok, "workers_left_running": _left_running(str(rep)),
        "timeout_s": timeout_s, "wall_s": round(wall, 1), "per_run": rows,
        "reference_delay_s": ref["metrics"].get("delay_s") if ref and ref["ok"] else None,
        "_metrics": {n: strip(r["metrics"]) for n, r in per_run.items() if r["ok"]},
    }


# --------------------------------------------------------------------------- optimize interruption


def _rows(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _wait_for_checkpoints(proc: subprocess.Popen, ckpt: Path, k: int, limit_s: float) -> int:
    """Block until ``ckpt`` has been (re)written ``k`` times; returns the count seen."""
    seen, last = 0, None
    deadline = time.monotonic() + limit_s
    while seen < k and proc.poll() is None and time.monotonic() < deadline:
        try:
            st = ckpt.stat()
            ident = (st.st_ino, st.st_mtime_ns)
        except FileNotFoundError:
            ident = None
        if ident is not None and ident != last:
            seen += 1
            last = ident
        time.sleep(0.02)
    return seen


def optimize_campaign(work: Path, epochs: int, trials: int, signals: list[str], seed: int) -> dict:
    model = work / "st600.json.gz"
    # SynthTown on 10-minute steps: the same scenario, epochs of a few seconds
    res = _cli("import-network", ST / "network.xml", "--plans", ST / "plans.xml", "--sample-factor", "0.2", "--step", "600",
               "-o", model)
    if res.returncode != 0:
        raise SystemExit(f"import-network failed: {res.stderr.strip()}")
    common = ["--epochs", str(epochs), "--seed", str(seed), "--no-progress", "--no-fallback"]
    _log(f"optimize: reference run of {epochs} epochs ...")
    t0 = time.perf_counter()
    ref_dir = work / "opt_ref"
    shutil.rmtree(ref_dir, ignore_errors=True)
    res = _cli("optimize", model, *common, "-o", ref_dir)
    if res.returncode != 0:
        raise SystemExit(f"optimize failed: {res.stderr.strip()[-2000:]}")
    ref_s = time.perf_counter() - t0
    ref = _rows(ref_dir / "training.csv")
    rng = random.Random(seed)
    out, lost, differ = [], 0, 0
    for t in range(trials):
        sig_name = signals[t % len(signals)]
        k = rng.randint(1, max(1, epochs - 2))  # complete epochs before the signal
        delay = rng.uniform(0.0, 1.5)  # into the next epoch
        d = work / f"opt_trial{t}"
        shutil.rmtree(d, ignore_errors=True)
        _log(f"optimize: trial {t}: {sig_name} after {k} epochs + {delay:.2f} s, then --resume ...")
        proc = subprocess.Popen([sys.executable, "-m", "dedp_sumo", "optimize", str(model), *common, "-o", str(d)], env=_env(),
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        seen = _wait_for_checkpoints(proc, d / "checkpoint.pt", k, 600)
        time.sleep(delay)
        delivered = proc.poll() is None
        if delivered:
            proc.send_signal(getattr(signal, sig_name))
        stdout, stderr = proc.communicate(timeout=600)
        rows = _rows(d / "training.csv")
        trial = {"signal": sig_name, "after_epochs": k, "delay_s": round(delay, 2), "delivered": delivered,
                 "checkpoints_seen": seen, "exit": proc.returncode, "interrupted": "interrupted" in stdout,
                 "epochs_kept": len(rows), "checkpoint": (d / "checkpoint.pt").is_file()}
        if not trial["checkpoint"]:
            trial["outcome"] = "lost (no checkpoint)"
            lost += 1
            out.append(trial)
            continue
        res = _cli("optimize", model, *common, "-o", d, "--resume")
        final = _rows(d / "training.csv")
        trial["resume_exit"] = res.returncode
        trial["final_row"] = {k_: final[-1][k_] for k_ in ("epoch", "value")} if final else None
        trial["reference_row"] = {k_: ref[-1][k_] for k_ in ("epoch", "value")}
        same_final = bool(final) and (final[-1]["epoch"], final[-1]["value"]) == (ref[-1]["epoch"], ref[-1]["value"])
        same_all = [r["value"] for r in final] == [r["value"] for r in ref]
        trial.update(final_row_identical=same_final, all_values_identical=same_all)
        if res.returncode != 0 or not final or int(final[-1]["epoch"]) != epochs - 1:
            trial["outcome"] = f"lost (resume exit {res.returncode}: {res.stderr.strip()[-300:]})"
            lost += 1
        elif not (same_final and same_all):
            trial["outcome"] = "differs"
            differ += 1
        else:
            trial["outcome"] = "identical"
        # an interrupt must have hit an unfinished run: else the trial tested nothing
        if not (delivered and proc.returncode == 130 and trial["interrupted"]) and trial["outcome"] == "identical":
            trial["outcome"] = "not interrupted"
        out.append(trial)
    return {"model": "networks/synthtown, sample factor 0.2, 600 s steps", "epochs": epochs, "reference_s": round(ref_s, 1),
            "reference_final_row": {k_: ref[-1][k_] for k_ in ("epoch", "value")}, "signals_injected": sum(t["delivered"] for t in out),
            "identical": sum(t["outcome"] == "identical" for t in out), "differs": differ, "runs_lost": lost,
            "not_interrupted": sum(t["outcome"] == "not interrupted" for t in out), "trials": out}


# --------------------------------------------------------------------------- main


def _counts(kind: str, backend: str) -> bool:
    """Whether ``kind`` is a fault on ``backend`` (a lost Ray worker is a no-op outside Ray)."""
    return kind != "none" and (backend == "ray" or not kind.startswith("ray_"))


def _print(doc: dict) -> None:
    f = doc["fuzz"]
    print("Robustness figures (tools/fault_report.py)")
    if "inputs" in f:
        print(f"  bad input: {f['inputs']} mutated inputs tried on {len(f.get('targets', {}))} importer targets ({f['source']}); "
              f"crashes {f.get('crashes')}, hangs {f.get('hangs')}, memory failures {f.get('memory_failures')}, "
              f"bad messages {f.get('message_failures')}")
    else:
        print(f"  bad input: {f.get('source')} {f.get('error', '')}")
    for b, v in doc["validate"].items():
        if "skipped" in v:
            print(f"  validate ({b}): skipped: {v['skipped']}")
            continue
        print(f"  validate ({b}): {v['runs']} runs, {v['faults_injected']} faults injected "
              f"({', '.join(f'{k}: {sum(c.values())}' for k, c in v['by_fault'].items() if _counts(k, b))}); "
              f"{v['reported_with_reason']} reported with their reason, {v['completed']} completed, "
              f"{v['misreported']} misreported, {v['differs_from_fault_free']} differ from the fault-free run, "
              f"lost {v['runs_lost']}; report written: {v['report_written']}; workers left: {v['workers_left_running']}; "
              f"{v['wall_s']} s")
    if doc["validate"].get("local", {}).get("per_run") and doc["validate"].get("ray", {}).get("per_run"):
        print(f"  local vs ray: the {doc['backends_compared_runs']} runs completed on both have identical metrics: "
              f"{doc['backends_agree']}")
    o = doc["optimize"]
    if "trials" in o:
        print(f"  optimize: {o['signals_injected']} signals injected ({', '.join(sorted({t['signal'] for t in o['trials']}))}) "
              f"at random epochs of {o['epochs']}; resumed runs with the reference's final training.csv row "
              f"(bit-identical): {o['identical']}/{len(o['trials'])}; differ {o['differs']}; lost {o['runs_lost']}; "
              f"not interrupted {o['not_interrupted']}")
    print(f"  runs lost: {doc['runs_lost']}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "faults.json")
    ap.add_argument("--fuzz-json", type=Path, default=None, help="fuzz summary (DEDP_FUZZ_REPORT) to read")
    ap.add_argument("--no-fuzz", action="store_true", help="do not run the fuzz when there is no summary")
    ap.add_argument("--runs", type=int, default=12, help="SUMO runs per backend (default 12)")
    ap.add_argument("--fault-share", type=float, default=0.5, help="share of the runs sabotaged (default 0.5)")
    ap.add_argument("--timeout", type=float, default=12.0, help="validate's hang timeout in s (default 12)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--backends", default="local,ray")
    ap.add_argument("--epochs", type=int, default=5, help="optimize epochs per run (default 5)")
    ap.add_argument("--trials", type=int, default=2, help="interrupted optimize runs (default 2)")
    ap.add_argument("--signals", default="SIGINT,SIGTERM")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--work", type=Path, default=None, help="keep the campaigns' files here (default: a temporary folder)")
    a = ap.parse_args(argv)
    if a.runs < 2:
        ap.error("--runs: at least 2")
    t_start = time.perf_counter()
    work = a.work or Path(tempfile.mkdtemp(prefix="fault-report-"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        doc: dict = {"figure": "faults", "machine": _machine(), "commit": commit(), "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
                     "loadavg": list(os.getloadavg()), "seed": a.seed}
        doc["fuzz"] = fuzz_figures(a.fuzz_json, not a.no_fuzz, work)
        run_dir = synthtown_run_dir(work)
        doc["validate"] = {}
        for b in [x.strip() for x in a.backends.split(",") if x.strip()]:
            if b == "ray":
                try:
                    import ray  # noqa: F401
                except ImportError:
                    doc["validate"][b] = {"skipped": "ray is not installed (pip install 'dedp-sumo[ray]')"}
                    continue
            doc["validate"][b] = validate_campaign(b, run_dir, work, a.runs, a.fault_share, a.seed, a.timeout, a.workers)
        v = doc["validate"]
        if "per_run" in v.get("local", {}) and "per_run" in v.get("ray", {}):
            # the same plans and seed on both: every run that completed on both has the same metrics
            loc, rem = v["local"]["_metrics"], v["ray"]["_metrics"]
            both = sorted(set(loc) & set(rem))
            doc["backends_agree"] = bool(both) and all(loc[n] == rem[n] for n in both)
            doc["backends_compared_runs"] = len(both)
        for x in v.values():
            x.pop("_metrics", None)
        doc["optimize"] = optimize_campaign(work, a.epochs, a.trials, [s.strip() for s in a.signals.split(",")], a.seed) \
            if a.trials > 0 else {"skipped": "--trials 0"}
        doc["runs_lost"] = sum(x.get("runs_lost", 0) for x in doc["validate"].values()) + doc["optimize"].get("runs_lost", 0)
        doc["wall_s"] = round(time.perf_counter() - t_start, 1)
        from dedp_sumo.atomic import atomic_write

        with atomic_write(a.out) as fh:
            fh.write(json.dumps(doc, indent=1) + "\n")
        _print(doc)
        print(f"wrote {a.out}")
        bad = doc["runs_lost"] or any(x.get("misreported") or x.get("differs_from_fault_free") or x.get("workers_left_running")
                                      for x in doc["validate"].values()) \
            or doc["optimize"].get("differs") or doc.get("backends_agree") is False
        return 1 if bad else 0
    finally:
        if a.work is None:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())

"""``--backend ray``: the same runs as Ray tasks give the local pool's results, and its faults.

One local Ray session (started and shut down by the backend, as ``validate`` does)
runs a small batch on a three-edge network (:func:`test_faults.build_chain`): three
seeds of the scenario, a run whose worker is SIGKILLed, one whose SUMO input is
missing, and two whose *Ray worker* is killed (a lost worker or node): once (the
retry completes it) and on every attempt (a failed run after the bounded retry).
The same batch on the local pool is the reference.  Hung runs on Ray: see
tests/test_faults.py.
"""
from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

import pytest

from conftest import run_cli
from dedp_sumo.replay.plan import ReplayPlan, RunSpec, Scenario
from test_faults import build_chain

ray = pytest.importorskip("ray")


@pytest.fixture(scope="module")
def chain(tmp_path_factory, sumo_home) -> Scenario:
    cfg = build_chain(tmp_path_factory.mktemp("chain"))
    d = cfg.parent
    return Scenario("chain", cfg, d / "n.net.xml", (d / "n.rou.xml",), (), 0.0, 400.0)


def _batch(sc: Scenario, root: Path) -> list[RunSpec]:
    from dedp_sumo.replay.faults import KillRayWorkerAt
    from dedp_sumo.replay.faults import KillAt

    plans = [(ReplayPlan("original"), s) for s in (1, 2, 3)] + [
        (ReplayPlan("killed", controller=KillAt(100.0, interval_s=20.0)), 1),
        (ReplayPlan("broken", additional_files=(root.parent / "missing.add.xml",)), 1),
        (ReplayPlan("lost_once", controller=KillRayWorkerAt(100.0, str(root / "marks"), attempts=1, interval_s=20.0)), 2),
        (ReplayPlan("lost", controller=KillRayWorkerAt(100.0, interval_s=20.0)), 3),
    ]
    return [RunSpec(sc, p, s, root / p.policy / f"seed{s}", 120.0) for p, s in plans]


def _ray_pids() -> set[int]:
    """Processes of a Ray instance (gcs_server, raylet, workers, ...)."""
    out = set()
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                cmd = (p / "cmdline").read_bytes().decode(errors="replace")
            except OSError:
                continue
            if "/ray/" in cmd or "raylet" in cmd or "gcs_server" in cmd or cmd.startswith("ray::"):
                out.add(int(p.name))
    return out


def _alive(needle: str, env: str | None = None) -> list[int]:
    """Processes whose command line holds ``needle`` (and whose environment ``env``)."""
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if needle in (p / "cmdline").read_bytes().decode(errors="replace") and (
                        env is None or env.encode() in (p / "environ").read_bytes().split(b"\0")):
                    out.append(int(p.name))
            except OSError:
                pass
    return out


def _strip(m: dict) -> dict:
    from dedp_sumo.replay.worker import WALL_CLOCK_KEYS

    return {k: v for k, v in m.items() if k not in WALL_CLOCK_KEYS}


@pytest.mark.slow
def test_ray_results_equal_the_local_pool_and_faults_are_reported_alike(chain, tmp_path, ray_exclusive):
    from dedp_sumo.replay.backends import run_all

    assert not ray.is_initialized()
    before = _ray_pids()
    local = run_all(_batch(chain, tmp_path / "local"), workers=2, backend="local", progress=False)
    t0 = time.monotonic()
    remote = run_all(_batch(chain, tmp_path / "ray"), workers=2, backend="ray", progress=False)
    ray_s = time.monotonic() - t0
    by = lambda rs: {(r.policy, r.seed): r for r in rs}
    L, R = by(local), by(remote)
    assert list(L) == list(R) == [(s.plan.policy, s.seed) for s in _batch(chain, tmp_path / "x")]

    # the scenario's runs: every metric identical, and the seed matters
    for s in (1, 2, 3):
        assert L["original", s].ok and R["original", s].ok, (L["original", s].reason, R["original", s].reason)
        assert _strip(R["original", s].metrics) == _strip(L["original", s].metrics)
        assert R["original", s].metrics["arrived"] == 24
    assert len({L["original", s].metrics["delay_s"] for s in (1, 2, 3)}) == 3

    # SUMO faults: the same reasons on both backends
    assert (L["killed", 1].ok, L["killed", 1].reason) == (R["killed", 1].ok, R["killed", 1].reason) == (False, "killed by SIGKILL")
    assert not R["broken", 1].ok and R["broken", 1].reason == L["broken", 1].reason
    assert R["broken", 1].reason.startswith("Error") and "missing.add.xml" in R["broken", 1].reason

    # a lost Ray worker: retried (the retry gives the run's own result), or failed after the retries
    assert L["lost_once", 2].ok and L["lost", 3].ok  # outside Ray the injection does nothing
    assert R["lost_once", 2].ok, R["lost_once", 2].reason
    assert _strip(R["lost_once", 2].metrics) == _strip(L["lost_once", 2].metrics)
    assert R["lost_once", 2].metrics["delay_s"] == L["original", 2].metrics["delay_s"]
    assert len(list((tmp_path / "ray" / "marks").glob("attempt*"))) >= 2  # it did die once
    from dedp_sumo.replay.ray_backend import RETRIES

    lost = R["lost", 3]
    assert not lost.ok and lost.reason.startswith(f"lost on Ray after {RETRIES + 1} attempts: ")
    assert "WorkerCrashedError" in lost.reason and "\n" not in lost.reason

    # nothing left running: no SUMO worker, no Ray process of this session
    from dedp_sumo.replay.pool import SPEC_DIR_PREFIX
    from dedp_sumo.replay.worker import BACKEND_ENV

    assert not _alive(SPEC_DIR_PREFIX, env=f"{BACKEND_ENV}=ray")
    deadline = time.monotonic() + 20
    while (_ray_pids() - before) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not (_ray_pids() - before), "Ray processes left after the backend returned"
    assert not ray.is_initialized()
    print(f"ray batch: {ray_s:.1f} s")


def test_ray_missing_is_a_config_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    rc, out, err = run_cli(["validate", tmp_path / "run", "--backend", "ray", "-o", tmp_path / "rep"], capsys)
    assert rc == 2
    assert err.strip() == "ConfigError: --backend ray: Ray is not installed; pip install 'dedp-sumo[ray]'"
    assert not (tmp_path / "rep").exists()


def test_ray_address_needs_the_ray_backend(tmp_path, capsys):
    rc, out, err = run_cli(["validate", tmp_path / "run", "--ray-address", "auto", "-o", tmp_path / "rep"], capsys)
    assert rc == 2 and err.strip() == "ConfigError: --ray-address auto: needs --backend ray"


def test_importing_the_backend_does_not_import_ray(tmp_path):
    import subprocess

    code = ("import sys; import dedp_sumo.replay.pool, dedp_sumo.replay.ray_backend, dedp_sumo.commands.validate; "
            "print('ray' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         env={**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])})
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "False"


def test_a_node_without_the_drivers_filesystem_sends_the_files_back(chain, tmp_path):
    """The task body, called as Ray would call it on a node that does not see the
    driver's REPORT_DIR (no driver token there): the run happens in a folder of the
    node and its files arrive in REPORT_DIR; missing scenario files are named."""
    from dataclasses import replace

    from dedp_sumo.replay.ray_backend import _receive, run_on_node

    spec = RunSpec(chain, ReplayPlan("original"), 1, tmp_path / "rep" / "seed1", 120.0)
    res, files = run_on_node(spec, None, "the driver's token")
    assert res.ok, res.reason
    assert {"metrics.json", "tripinfo.xml", "worker.log"} <= set(files) and "spec.pkl" not in files
    assert not (tmp_path / "rep").exists()  # nothing written at the driver's path on the node
    _receive(spec, files)
    doc = json.loads((tmp_path / "rep" / "seed1" / "metrics.json").read_text())
    assert doc["metrics"]["arrived"] == 24 and doc["metrics"]["delay_s"] == res.metrics["delay_s"]

    gone = replace(chain, sumocfg=tmp_path / "elsewhere" / "n.sumocfg")
    res, files = run_on_node(replace(spec, scenario=gone), None, "the driver's token")
    assert not res.ok and files == {}
    assert res.reason.startswith(f"{tmp_path / 'elsewhere' / 'n.sumocfg'}: not found on Ray node ")

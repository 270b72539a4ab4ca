"""Faults during ``validate`` (issue 6): killed and hung SUMO workers are reported with
their reasons, the other runs complete, on the local pool and on Ray, and the report
is written atomically: a writer interrupted half-way leaves the previous report
(or none) under the final name, never a partial file.

The scenario is a three-edge network imported as a model; its RUN_DIR is written by
hand (``run.json`` only: ``dedp`` then replays the scenario as it is), so no
optimizer runs here.  The Ray case joins an existing cluster by address (a head
started here with ``ray start --head``), as a user's cluster would be joined;
tests/test_ray_backend.py covers the local Ray that the backend starts itself.
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import netconvert_plain, ray_lock

pytestmark = pytest.mark.sumo

HANG_TIMEOUT_S = 6.0


def build_chain(d: Path) -> Path:
    """Three 300 m edges and 24 vehicles over 240 s; returns the .sumocfg.  SUMO draws
    the vehicles' speed factors from the seed, so every seed gives other delays."""
    d.mkdir(parents=True, exist_ok=True)
    netconvert_plain(d / "n.net.xml", """
        <node id="a" x="0" y="0"/><node id="b" x="300" y="0"/><node id="c" x="600" y="0"/><node id="e" x="900" y="0"/>""", """
        <edge id="ab" from="a" to="b" numLanes="1" speed="14"/><edge id="bc" from="b" to="c" numLanes="1" speed="8"/>
        <edge id="ce" from="c" to="e" numLanes="1" speed="14"/>""")
    (d / "n.rou.xml").write_text('<routes><flow id="f" begin="0" end="240" number="24" departSpeed="max">'
                                 '<route edges="ab bc ce"/></flow></routes>\n')
    cfg = d / "n.sumocfg"
    cfg.write_text('<configuration><input><net-file value="n.net.xml"/><route-files value="n.rou.xml"/></input>'
                   '<time><begin value="0"/><end value="400"/></time></configuration>')
    return cfg


@pytest.fixture(scope="module")
def chain_run(tmp_path_factory, sumo_home) -> Path:
    """A RUN_DIR whose model is the chain scenario, with no learned outputs."""
    from dedp_sumo.commands.import_network import import_network

    d = tmp_path_factory.mktemp("chain_run")
    cfg = build_chain(d / "scenario")
    import_network(cfg, d / "model.json.gz")
    run = d / "run"
    run.mkdir()
    (run / "run.json").write_text(json.dumps({"model_file": str(d / "model.json.gz"), "config": {"controls": []}, "outputs": []}))
    return run


def _session_pids(sid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if int((p / "stat").read_text().rsplit(")", 1)[1].split()[3]) == sid:
                    out.append(int(p.name))
            except (OSError, IndexError, ValueError):
                pass
    return out


@pytest.fixture(scope="module")
def ray_head(tmp_path_factory):
    """A one-node Ray cluster (``ray start --head --block``, 2 CPUs) in its own session;
    yields its address and kills every process of that session afterwards.  Under
    conftest.ray_lock: no other test of a parallel run runs Ray meanwhile (a local
    ``ray.init()`` would join this cluster)."""
    pytest.importorskip("ray")
    with ray_lock(tmp_path_factory):
        yield from _ray_head(tmp_path_factory)


def _ray_head(tmp_path_factory):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    log = tmp_path_factory.mktemp("ray_head") / "head.log"
    exe = str(Path(sys.executable).with_name("ray"))
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1]), "RAY_USAGE_STATS_ENABLED": "0"}
    with open(log, "wb") as fh:
        head = subprocess.Popen([exe, "start", "--head", "--block", "--port", str(port), "--num-cpus", "2",
                                 "--include-dashboard", "false", "--disable-usage-stats"], stdout=fh, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True, env=env)
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                socket.create_connection(("127.0.0.1", port), timeout=1).close()
                break
            except OSError:
                if head.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"ray start --head did not come up: {log.read_text()[-2000:]}")
                time.sleep(0.3)
        yield f"127.0.0.1:{port}"
        assert head.poll() is None, "the backend must leave an existing cluster running"
    finally:
        for pid in [head.pid] + _session_pids(head.pid):  # all of them started here
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        head.wait()
        current = Path("/tmp/ray/ray_current_cluster")  # 'ray start' recorded this head for 'auto'
        try:
            if current.read_text().strip().endswith(f":{port}"):
                current.unlink()
        except OSError:
            pass


def _faulty_plans():
    from dedp_sumo.replay.plan import ReplayPlan
    from dedp_sumo.replay.faults import HangAt, KillAt

    return (ReplayPlan("killed", controller=KillAt(100.0, interval_s=20.0)),
            ReplayPlan("hung", controller=HangAt(100.0, interval_s=20.0)))


@pytest.mark.slow
@pytest.mark.parametrize("backend", ["local", "ray"])
def test_killed_and_hung_runs_are_reported_and_the_rest_completes(chain_run, tmp_path, backend, request):
    from dedp_sumo.commands.validate import validate

    address = request.getfixturevalue("ray_head") if backend == "ray" else None
    rep = tmp_path / "rep"
    res = validate(chain_run, rep, runs=2, seed=5, baselines=("original",), workers=None, timeout_s=HANG_TIMEOUT_S,
                   backend=backend, ray_address=address, progress=False, extra_plans=_faulty_plans())
    doc = json.loads((rep / "report.json").read_text())
    reasons = {(f["policy"], f["seed"]): f["reason"] for f in doc["failed"]}
    assert reasons == {("killed", 5): "killed by SIGKILL", ("killed", 6): "killed by SIGKILL",
                       ("hung", 5): f"timeout after {HANG_TIMEOUT_S:g} s", ("hung", 6): f"timeout after {HANG_TIMEOUT_S:g} s"}
    assert res.failed == 4
    for ok in ("original", "dedp"):
        p = doc["policies"][ok]
        assert (p["runs_ok"], p["runs_failed"], p["seeds"]) == (2, 0, [5, 6])
        assert p["arrived"] == 24 and p["delay_s"] > 0
    # dedp replays the scenario unchanged here: the same seeds give the same runs
    assert doc["policies"]["dedp"]["delay_s"] == doc["policies"]["original"]["delay_s"]
    # runs lost: every run either completed with metrics or failed with a reason
    assert len(doc["per_run"]) == 8
    assert all((r["ok"] and r["metrics"].get("vehicles") == 24) or (not r["ok"] and r["reason"]) for r in doc["per_run"])
    md = (rep / "report.md").read_text()
    assert md.count("killed by SIGKILL") == 2 and md.count(f"timeout after {HANG_TIMEOUT_S:g} s") == 2
    assert not list(rep.rglob("*.tmp")) and not list(rep.rglob(".driver-token"))


class _Interrupted(KeyboardInterrupt):
    pass


def test_an_interrupted_report_writer_leaves_no_partial_report(chain_run, tmp_path, monkeypatch):
    """Ctrl-C while report.json, then report.md, is being written: the previous report
    stays whole under its name and no temporary file is left."""
    import json as real_json

    from dedp_sumo.commands.validate import validate
    from dedp_sumo.replay import report as rep_mod

    rep = tmp_path / "rep"
    validate(chain_run, rep, runs=1, baselines=(), workers=1, progress=False)
    old_json, old_md = (rep / "report.json").read_bytes(), (rep / "report.md").read_bytes()
    assert json.loads(old_json)["policies"]["dedp"]["runs_ok"] == 1

    class HalfJson:
        """json whose dump writes half of the document, then is interrupted."""

        def __getattr__(self, name):
            return getattr(real_json, name)

        @staticmethod
        def dump(obj, fh, **kw):
            text = real_json.dumps(obj, **kw)
            fh.write(text[: len(text) // 2])
            fh.flush()
            raise _Interrupted

    with monkeypatch.context() as m:
        m.setattr(rep_mod, "json", HalfJson())
        with pytest.raises(_Interrupted):
            validate(chain_run, rep, runs=1, seed=1, baselines=(), workers=1, progress=False)
    assert (rep / "report.json").read_bytes() == old_json and (rep / "report.md").read_bytes() == old_md
    assert not list(rep.glob("*.tmp"))

    def half_markdown(doc):
        raise _Interrupted

    with monkeypatch.context() as m:
        m.setattr(rep_mod, "markdown", half_markdown)
        with pytest.raises(_Interrupted):
            validate(chain_run, rep, runs=1, seed=2, baselines=(), workers=1, progress=False)
    # report.json of the interrupted call is whole (seed 2), report.md is still the old one, whole
    assert json.loads((rep / "report.json").read_text())["seeds"] == [2]
    assert (rep / "report.md").read_bytes() == old_md
    assert not list(rep.glob("*.tmp"))

"""Shared test fixtures and helpers.

* :func:`find_sumo_home` / :func:`sumo_binary`: locate SUMO (``$SUMO_HOME`` or the
  eclipse-sumo wheel); the ``sumo_home`` fixture skips a test when SUMO is missing.
* :func:`netgenerate`, :func:`netconvert_plain`: small networks for tests.
* :func:`run_cli`: call ``dedp_sumo.cli.main`` and return (exit code, stdout, stderr).
* ``st_run``: one SynthTown RUN_DIR (0 epochs) for the whole session.
* :func:`libsumo_tls`: load a scenario with libsumo in a subprocess (libsumo runs one
  simulation per process) and report the traffic lights SUMO runs.
* :func:`build_once`, :func:`process_lock`, :func:`ray_lock`: what the test processes
  of a parallel run share.

Parallel runs (``python -m pytest -n 2``: pytest-xdist, ``--dist worksteal`` from
pyproject.toml's addopts) are correct whatever runs where, without relying on the
scheduler: the expensive session data (``st_run``, ``st_report`` in
tests/test_validate.py) is built once, by the first worker that asks, under a lock in
the folder the workers share, and the others reuse it; and one test at a time runs
Ray (:func:`ray_lock`: a second Ray's processes would be seen by the process checks
of tests/test_ray_backend.py, and a local ``ray.init()`` joins the ``ray start``
cluster of tests/test_faults.py when one is running).
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Sequence

import pytest

try:
    import fcntl
except ImportError:  # not POSIX: no lock (run the suite in one process there)
    fcntl = None

REPO = Path(__file__).resolve().parents[1]


def shared_tmp(tmp_path_factory) -> Path:
    """The folder the test processes of this session share: the base temporary folder,
    or under pytest-xdist its parent (each worker's base folder is inside it)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


_LOCKS: dict[str, list] = {}  # lock file -> [open file, depth] of the locks this process holds


@contextlib.contextmanager
def process_lock(path: Path):
    """An exclusive lock on ``path`` across processes (flock; re-entrant within one)."""
    key = str(path)
    if key in _LOCKS:
        _LOCKS[key][1] += 1
        try:
            yield
        finally:
            _LOCKS[key][1] -= 1
        return
    with open(path, "a+") as fh:  # closing it releases the flock
        if fcntl is not None:
            fcntl.flock(fh, fcntl.LOCK_EX)
        _LOCKS[key] = [fh, 1]
        try:
            yield
        finally:
            del _LOCKS[key]


def ray_lock(tmp_path_factory):
    """Held while Ray runs: one Ray at a time across a parallel run's workers."""
    return process_lock(shared_tmp(tmp_path_factory) / "ray.lock")


@pytest.fixture
def ray_exclusive(tmp_path_factory):
    """For a test that runs Ray: :func:`ray_lock` while it runs."""
    with ray_lock(tmp_path_factory):
        yield


def build_once(tmp_path_factory, name: str, build) -> Path:
    """The folder ``<shared>/name`` after ``build(folder)``, built once per session: the
    first process to ask builds it under a lock, the others wait for it and reuse it."""
    root = shared_tmp(tmp_path_factory)
    d, done = root / name, root / f"{name}.done"
    with process_lock(root / f"{name}.lock"):
        if not done.is_file():
            shutil.rmtree(d, ignore_errors=True)  # a build that failed half-way
            d.mkdir()
            build(d)
            done.touch()
    return d


@pytest.fixture(autouse=True, scope="session")
def one_thread():
    """The test models are tiny: intra-op threads only spin (5-15x slower on a loaded
    2-core machine), so every test runs torch on one thread."""
    import torch

    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


def find_sumo_home() -> Path | None:
    """``$SUMO_HOME`` if it has a bin/ folder, else the eclipse-sumo wheel's, else None."""
    env = os.environ.get("SUMO_HOME")
    if env and (Path(env) / "bin").is_dir():
        return Path(env)
    try:
        import sumo  # eclipse-sumo wheel
    except ImportError:
        return None
    home = Path(sumo.SUMO_HOME)
    return home if (home / "bin").is_dir() else None


def sumo_binary(name: str) -> str | None:
    """Path of a SUMO executable (sumo, netconvert, netgenerate, duarouter, ...) or None."""
    home = find_sumo_home()
    if home is not None and (home / "bin" / name).is_file():
        return str(home / "bin" / name)
    return shutil.which(name)


def sumo_env() -> dict:
    home = find_sumo_home()
    return {**os.environ, "SUMO_HOME": str(home)} if home else dict(os.environ)


@pytest.fixture(scope="session")
def sumo_home() -> Path:
    """SUMO_HOME; skips the test when SUMO is not installed."""
    home = find_sumo_home()
    if home is None or sumo_binary("sumo") is None:
        pytest.skip("SUMO is not installed (no SUMO_HOME, no eclipse-sumo wheel)")
    return home


def _require(name: str) -> str:
    exe = sumo_binary(name)
    if exe is None:
        pytest.skip(f"SUMO binary {name} not found")
    return exe


def netgenerate(out: Path, *args: str) -> Path:
    """Run ``netgenerate args -o out`` (quiet; seeded by the caller's args)."""
    subprocess.run([_require("netgenerate"), *args, "-o", str(out), "--no-warnings", "true"], check=True,
                   env=sumo_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return out


def netconvert_plain(out: Path, nodes: str, edges: str, *args: str) -> Path:
    """Build a net from plain-XML node and edge definitions (the element lines only)."""
    nod = out.with_suffix(".nod.xml")
    edg = out.with_suffix(".edg.xml")
    nod.write_text(f"<nodes>\n{textwrap.dedent(nodes)}\n</nodes>\n")
    edg.write_text(f"<edges>\n{textwrap.dedent(edges)}\n</edges>\n")
    subprocess.run([_require("netconvert"), "--node-files", str(nod), "--edge-files", str(edg), "-o", str(out),
                    "--no-warnings", "true", *args], check=True, env=sumo_env(), stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    return out


@pytest.fixture(scope="session")
def st_run(tmp_path_factory, sumo_home) -> Path:
    """SynthTown imported at sample factor 0.2 and 'optimized' for 0 epochs (the
    model's own policy), eagerly: a single pass, where compiling would cost more than
    it saves.  Shared by the test modules that replay it, and by the workers of a
    parallel run (:func:`build_once`); none may change it."""
    from dedp_sumo.cli import main

    def build(d: Path) -> None:
        st = REPO / "networks" / "synthtown"
        mp = pytest.MonkeyPatch()
        mp.setenv("DEDP_COMPILE", "0")
        try:
            assert main(["import-network", str(st / "network.xml"), "--plans", str(st / "plans.xml"), "--sample-factor",
                         "0.2", "-o", str(d / "st.json.gz")]) == 0
            assert main(["optimize", str(d / "st.json.gz"), "--epochs", "0", "--no-progress", "-o", str(d / "run")]) == 0
        finally:
            mp.undo()

    return build_once(tmp_path_factory, "st", build) / "run"


def run_cli(argv: Sequence[str], capsys) -> tuple[int, str, str]:
    """``dedp_sumo.cli.main(argv)`` -> (exit code, stdout, stderr)."""
    from dedp_sumo.cli import main

    capsys.readouterr()
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


_TLS_SCRIPT = r"""
import json, sys
import libsumo as traci
traci.start(["sumo", *sys.argv[1:], "--no-step-log", "true", "--no-warnings", "true", "--duration-log.disable", "true"])
out = {}
for t in traci.trafficlight.getIDList():
    prog = traci.trafficlight.getProgram(t)
    lg = [l for l in traci.trafficlight.getAllProgramLogics(t) if l.programID == prog]
    out[t] = {"program": prog, "phases": len(lg[0].phases) if lg else 0, "type": lg[0].type if lg else -1,
              "states": [p.state for p in lg[0].phases] if lg else []}
traci.close()
print("TLS-JSON " + json.dumps(out))
"""

#: libsumo.TrafficLightType values of the signals SUMO builds itself (no tlLogic)
RAIL_TLS_TYPES = (1, 2)  # RAIL_SIGNAL, RAIL_CROSSING


def libsumo_tls(args: Sequence[str], cwd: Path | None = None, timeout: float = 120) -> dict[str, dict]:
    """Load a scenario with libsumo (``args`` as for sumo, e.g. ``["-c", cfg]``) in a
    subprocess; returns {tls id: {"program", "phases", "type", "states"}} of the
    programs SUMO runs at the start."""
    pytest.importorskip("libsumo")
    res = subprocess.run([sys.executable, "-c", _TLS_SCRIPT, *map(str, args)], cwd=cwd, env=sumo_env(),
                         capture_output=True, text=True, timeout=timeout)
    for line in res.stdout.splitlines():
        if line.startswith("TLS-JSON "):
            return json.loads(line[len("TLS-JSON "):])
    raise AssertionError(f"libsumo could not load {list(args)}: rc={res.returncode}\n{res.stdout[-2000:]}\n{res.stderr[-2000:]}")

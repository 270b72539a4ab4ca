"""Run files someone sends you cannot run code: every command that reads a RUN_DIR's
or a benchmark DIR's torch or numpy files refuses a crafted pickle with one line, and
the pickle's code never runs."""
from __future__ import annotations

import json
import os
import shutil

import numpy as np
import pytest
import torch

from conftest import run_cli
from dedp_sumo.errors import ModelFormatError

class _Payload:
    """Unpickling it would run a shell command that leaves ``marker`` behind."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return os.system, (f"touch '{self.marker}'",)


def plant(path, marker, doc=None, protocol=2):
    """Overwrite ``path`` with a torch file whose pickle runs code when fully unpickled."""
    torch.save({**(doc or {}), "format": "dedp-sumo-policy", "version": 1, "payload": _Payload(marker)}, path,
               pickle_protocol=protocol)


def assert_refused(rc, err, marker, name):
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1, err
    assert lines[0].startswith("ModelFormatError: ") and name in lines[0] and "refused" in lines[0], lines[0]
    assert not marker.exists(), "the pickle's code ran"


def test_the_payload_runs_code_when_unpickled_unsafely(tmp_path):
    # the probe itself must be dangerous, or the tests below could not fail
    plant(tmp_path / "p.pt", tmp_path / "ran")
    torch.load(tmp_path / "p.pt", weights_only=False)
    assert (tmp_path / "ran").exists()


def test_the_refusal_is_the_only_line_on_stderr(tmp_path, capfd):
    """Run as a user runs it (a subprocess, warnings not captured by pytest), on a
    pickle of protocol 4, which torch warns about before refusing."""
    import subprocess
    import sys

    plant(tmp_path / "bad.pt", tmp_path / "ran", protocol=4)
    code = "from dedp_sumo import tensorfile; tensorfile.load(%r, what='policy file', fix='rerun optimize')" % str(tmp_path / "bad.pt")
    res = subprocess.run([sys.executable, "-c", f"import sys\ntry:\n    {code}\nexcept Exception as e:\n    print(type(e).__name__, e, file=sys.stderr)"],
                         capture_output=True, text=True, timeout=60)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ModelFormatError") and "refused" in lines[0], res.stderr
    assert not (tmp_path / "ran").exists()


def test_tensor_files_round_trip_plain_data_and_refuse_objects(tmp_path):
    from dedp_sumo import tensorfile

    doc = {"a": np.arange(3.0), "n": np.float64(2.5), "t": (1, "x", None), "rng": np.random.get_state()[:1]}
    tensorfile.save(tmp_path / "d.pt", doc)
    back = tensorfile.load(tmp_path / "d.pt", what="test file", fix="rewrite it")
    assert torch.equal(back["a"], torch.arange(3.0, dtype=torch.float64)) and back["n"] == 2.5 and back["t"] == (1, "x", None)
    plant(tmp_path / "bad.pt", tmp_path / "ran")
    with pytest.raises(ModelFormatError, match="refused"):
        tensorfile.load(tmp_path / "bad.pt", what="test file", fix="rewrite it")
    assert not (tmp_path / "ran").exists()


def test_a_marginal_cost_file_with_objects_is_refused(tmp_path):
    from dedp_sumo.replay.value_control import MarginalCosts

    edges = np.array([_Payload(tmp_path / "ran")], dtype=object)
    np.savez(tmp_path / "c.npz", cost=np.zeros((1, 1, 1), np.float32), edges=edges, begin_s=0.0, step_s=1.0, sample_factor=1.0)
    with pytest.raises(ModelFormatError, match="marginal-cost file"):
        MarginalCosts.load(tmp_path / "c.npz")
    assert not (tmp_path / "ran").exists()


def test_optimize_resume_refuses_a_planted_checkpoint(tmp_path, capsys):
    from dedp_sumo.model.io import save_model
    from models import signal_model

    save_model(signal_model(n_a=4, n_b=2, steps=6), tmp_path / "m.json")
    run = tmp_path / "run"
    assert run_cli(["optimize", tmp_path / "m.json", "--controls", "signals", "--epochs", "1", "--no-progress", "-o", run], capsys)[0] == 0
    state = torch.load(run / "checkpoint.pt", weights_only=True)  # what the tool writes loads safely
    plant(run / "checkpoint.pt", tmp_path / "ran", {"epoch": state["epoch"]})
    rc, _, err = run_cli(["optimize", tmp_path / "m.json", "--controls", "signals", "--epochs", "2", "--resume", "--no-progress",
                          "-o", run], capsys)
    assert_refused(rc, err, tmp_path / "ran", "checkpoint.pt")


@pytest.mark.sumo
def test_validate_closed_loop_refuses_a_planted_policy(st_run, tmp_path, capsys):
    shutil.copytree(st_run.parent, tmp_path / "st")  # the run with its model: run.json names it relative to RUN_DIR
    run = tmp_path / "st" / "run"
    torch.load(run / "policy.pt", weights_only=True)
    plant(run / "policy.pt", tmp_path / "ran")
    rc, _, err = run_cli(["validate", run, "--closed-loop", "--runs", "1", "--no-progress", "-o", tmp_path / "rep"], capsys)
    assert_refused(rc, err, tmp_path / "ran", "policy.pt")


@pytest.mark.sumo
def test_benchmark_rescore_refuses_a_planted_policy(st_run, tmp_path, capsys):
    out = tmp_path / "bench"
    (out / "replay" / "ep").mkdir(parents=True)
    model_file = str((st_run / json.loads((st_run / "run.json").read_text())["model_file"]).resolve())
    (out / "table.json").write_text(json.dumps({"model_file": model_file, "controls": ["departures", "routes"],
                                                "methods": {"ep": {}}}))
    plant(out / "replay" / "ep" / "policy.pt", tmp_path / "ran")
    rc, _, err = run_cli(["benchmark", "--rescore", "--sumo-runs", "1", "--no-progress", "-o", out], capsys)
    assert_refused(rc, err, tmp_path / "ran", "policy.pt")


@pytest.mark.sumo
def test_control_refuses_a_planted_policy(st_run, tmp_path, capsys):
    shutil.copytree(st_run.parent, tmp_path / "st")
    run = tmp_path / "st" / "run"
    plant(run / "policy.pt", tmp_path / "ran")
    rc, _, err = run_cli(["control", run, "--", "--end", "60"], capsys)
    assert_refused(rc, err, tmp_path / "ran", "policy.pt")

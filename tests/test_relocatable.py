"""A RUN_DIR names its model file relative to itself and by sha256: validate and
--resume work from any working directory and on a RUN_DIR moved together with its
model file (or bundling it, ``optimize --bundle-model``); a missing or different model
file is one error line that names the expected hash."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from conftest import run_cli
from dedp_sumo.errors import ConfigError, InputError
from dedp_sumo.filenames import sha256_file
from dedp_sumo.model.io import save_model
from dedp_sumo.replay.scenario import scenario_for_run
from dedp_sumo.rundir import RunDir
from models import signal_model


def _project(root: Path, monkeypatch, capsys, *extra: str) -> Path:
    """project/models/m.json optimized into project/out/exp1/run, run from project/
    with relative paths as a user types them; returns the RUN_DIR."""
    (root / "models").mkdir(parents=True)
    save_model(signal_model(n_a=20, n_b=10, steps=20), root / "models" / "m.json")
    monkeypatch.chdir(root)
    rc, _, err = run_cli(["optimize", "models/m.json", "--epochs", "1", "--no-progress", "--no-fallback",
                          "-o", "out/exp1/run", *extra], capsys)
    assert rc == 0, err
    return root / "out" / "exp1" / "run"


def test_run_dir_moved_with_its_model_loads_from_anywhere(tmp_path, monkeypatch, capsys):
    run = _project(tmp_path / "project", monkeypatch, capsys)
    meta = json.loads((run / "run.json").read_text())
    assert meta["model_file"] == "../../../models/m.json" and meta["model_bundled"] is False
    assert meta["model_sha256"] == sha256_file(tmp_path / "project" / "models" / "m.json")
    shutil.move(tmp_path / "project", tmp_path / "moved")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    info = RunDir(tmp_path / "moved" / "out" / "exp1" / "run").load()
    assert info.model_file == (tmp_path / "moved" / "models" / "m.json").resolve()
    # --resume of the moved run, from elsewhere, with the paths as they are now
    moved = tmp_path / "moved"
    rc, _, err = run_cli(["optimize", moved / "models" / "m.json", "--epochs", "2", "--no-progress", "--no-fallback",
                          "-o", moved / "out" / "exp1" / "run", "--resume"], capsys)
    assert rc == 0, err
    assert json.loads((moved / "out" / "exp1" / "run" / "run.json").read_text())["model_file"] == "../../../models/m.json"


def test_missing_or_different_model_names_the_expected_hash(tmp_path, monkeypatch, capsys):
    run = _project(tmp_path / "project", monkeypatch, capsys)
    model = tmp_path / "project" / "models" / "m.json"
    digest = sha256_file(model)
    # a different model under the same name
    save_model(signal_model(n_a=21, n_b=10, steps=20), model)
    rc, _, err = run_cli(["validate", run, "--runs", "1", "-o", tmp_path / "rep"], capsys)
    assert rc == 2 and err.count("\n") == 1 and err.startswith("InputError: ") and digest in err, err
    assert sha256_file(model) in err and "<model_file>" in err
    # and --resume refuses it too
    rc, _, err = run_cli(["optimize", model, "--epochs", "2", "--no-progress", "-o", run, "--resume"], capsys)
    assert rc == 2 and err.startswith("InputError: ") and digest in err, err
    model.unlink()
    with pytest.raises(InputError, match=f"not found; put the model file with sha256 {digest} there"):
        RunDir(run).load()


def test_bundled_model_moves_with_the_run_dir_alone(tmp_path, monkeypatch, capsys):
    run = _project(tmp_path / "project", monkeypatch, capsys, "--bundle-model")
    meta = json.loads((run / "run.json").read_text())
    assert (meta["model_file"], meta["model_bundled"], meta["model_origin"]) == ("model.json", True, "../../../models/m.json")
    assert sha256_file(run / "model.json") == meta["model_sha256"]
    shutil.move(run, tmp_path / "sent")
    shutil.rmtree(tmp_path / "project")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    info = RunDir(tmp_path / "sent").load()
    assert info.model_file == (tmp_path / "sent" / "model.json").resolve()
    # --resume from the bundled copy keeps bundling and keeps where it came from
    rc, _, err = run_cli(["optimize", tmp_path / "sent" / "model.json", "--epochs", "2", "--no-progress", "--no-fallback",
                          "-o", tmp_path / "sent", "--resume"], capsys)
    assert rc == 0, err
    meta2 = json.loads((tmp_path / "sent" / "run.json").read_text())
    assert (meta2["model_file"], meta2["model_bundled"], meta2["model_origin"]) == ("model.json", True, "../../../models/m.json")


def test_old_run_json_with_a_plain_path_still_loads(tmp_path, monkeypatch, capsys):
    run = _project(tmp_path / "project", monkeypatch, capsys)
    meta = json.loads((run / "run.json").read_text())
    for k in ("format", "version", "model_sha256", "model_bundled"):  # version 1 had none of them
        meta.pop(k)
    meta["model_file"] = "models/m.json"  # as typed where optimize ran
    (run / "run.json").write_text(json.dumps(meta))
    assert RunDir(run).load().model_file == (tmp_path / "project" / "models" / "m.json").resolve()
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match="run validate from where optimize ran, or rerun optimize"):
        RunDir(run).load()


@pytest.mark.sumo
def test_matsim_model_finds_its_sources_after_moving(tmp_path, monkeypatch, capsys, sumo_home):
    """import-network records the MATSim files relative to the model file (they were
    as typed, relative to where it ran), so the conversion finds them from anywhere."""
    from test_synthtown import _tiny_matsim

    _tiny_matsim(tmp_path / "project" / "data")
    monkeypatch.chdir(tmp_path / "project")
    rc, _, err = run_cli(["import-network", "data/network.xml", "--plans", "data/plans.xml", "--step", "60",
                          "-o", "models/tiny.json"], capsys)
    assert rc == 0, err
    from dedp_sumo.model.io import load_model

    assert load_model(tmp_path / "project" / "models" / "tiny.json").source_files[:2] == ("../data/network.xml", "../data/plans.xml")
    rc, _, err = run_cli(["optimize", "models/tiny.json", "--epochs", "0", "--no-progress", "-o", "out/exp/run"], capsys)
    assert rc == 0, err
    shutil.move(tmp_path / "project", tmp_path / "moved")
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    sc = scenario_for_run(tmp_path / "moved" / "out" / "exp" / "run", tmp_path / "work")
    assert sc.route_files and all(p.is_file() for p in sc.route_files)


EQUIL = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "matsim" / "equil"


@pytest.mark.slow
@pytest.mark.sumo
@pytest.mark.skipif(not (EQUIL / "plans100.xml").is_file(), reason=f"reference data not found at {EQUIL}")
def test_matsim_equil_import_optimize_validate_from_elsewhere(tmp_path, monkeypatch, capsys, sumo_home):
    """MATSim's own example as a new user runs it: import-network with paths relative to
    where it runs, optimize, then validate from another working directory.  validate
    failed on the network's name ('equil test network': SUMO split the .sumocfg's file
    names at its spaces) and on the model path run.json held as typed."""
    import os

    proj, elsewhere = tmp_path / "proj", tmp_path / "elsewhere"
    proj.mkdir()
    elsewhere.mkdir()
    monkeypatch.chdir(proj)
    data = os.path.relpath(EQUIL, proj)
    rc, _, err = run_cli(["import-network", f"{data}/network.xml", "--plans", f"{data}/plans100.xml", "-o", "models/equil.json.gz"], capsys)
    assert rc == 0, err
    rc, out, err = run_cli(["optimize", "models/equil.json.gz", "--epochs", "1", "--no-progress", "-o", "runs/equil"], capsys)
    assert rc == 0, err
    assert "nan" not in out
    fb = json.loads((proj / "runs" / "equil" / "run.json").read_text())["fallback"]
    for kind in fb["considered"]:  # the message says per kind what was kept, with its own gain
        state = "the scenario's own" if kind in fb["fallen_back"] else "learned"
        assert f"{kind} {state} (gain {fb['per_kind'][kind]['gain']:.6g}" in out or not fb["fallen_back"], out
    monkeypatch.chdir(elsewhere)
    rc, out, err = run_cli(["validate", "../proj/runs/equil", "--runs", "1", "--baselines", "original", "--no-progress",
                            "-o", "report"], capsys)
    assert rc == 0, err
    report = json.loads((elsewhere / "report" / "report.json").read_text())
    # the summary line leads with the road links' fidelity; the model's delay beside SUMO's
    assert "\nfidelity: road links R^2 " in out and "; all locations R^2 " in out, out
    assert f"delay per vehicle: model {report['fidelity']['delay_s']['model']:.1f} s" in out, out
    assert report["scenario"]["name"] == "equil test network"
    assert Path(report["scenario"]["sumocfg"]).name == "equil_test_network.sumocfg"
    for policy in ("original", "dedp"):
        p = report["policies"][policy]
        assert p["runs_ok"] == 1 and p["score"] is not None, (policy, p)


def test_a_run_of_another_format_version_is_refused_naming_it(tmp_path, monkeypatch, capsys):
    from dedp_sumo.errors import ModelFormatError
    from dedp_sumo.rundir import RUN_FORMAT, RUN_VERSION

    run = _project(tmp_path / "project", monkeypatch, capsys)
    meta = json.loads((run / "run.json").read_text())
    assert (meta["format"], meta["version"]) == (RUN_FORMAT, RUN_VERSION)
    (run / "run.json").write_text(json.dumps({**meta, "version": RUN_VERSION + 1}))
    with pytest.raises(ModelFormatError, match=f"run format '{RUN_FORMAT}' version {RUN_VERSION + 1} is not supported"):
        RunDir(run).load()
    rc, _, err = run_cli(["validate", run, "--runs", "1", "-o", tmp_path / "rep"], capsys)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and f"version {RUN_VERSION + 1}" in err

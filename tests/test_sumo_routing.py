"""Trips take the routes SUMO drives (``import-network --trip-routing sumo``, the
default): the importer's SUMO run, its options, and what it refuses."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import REPO, run_cli, sumo_binary, sumo_env
from dedp_sumo.importers.sumo import import_sumo, resolve_scenario
from dedp_sumo.importers.sumo_routing import config_options, read_vehroutes, routing_command

pytestmark = pytest.mark.sumo

GRID = REPO / "networks" / "grid"


def _grid_copy(tmp: Path, extra: str = "", end: int = 240) -> Path:
    """The bundled grid under a name with a space, with ``extra`` sections in its cfg."""
    d = tmp / "my grid"
    d.mkdir()
    for f in ("grid.net.xml", "grid.rou.xml"):
        shutil.copy(GRID / f, d / f)
    cfg = d / "grid.sumocfg"
    cfg.write_text(f'<configuration><input><net-file value="grid.net.xml"/><route-files value="grid.rou.xml"/></input>'
                   f'<time><begin value="0"/><end value="{end}"/></time>{extra}</configuration>')
    return cfg


def test_config_options_keep_processing_and_seed_but_no_inputs_outputs_or_times(tmp_path):
    cfg = tmp_path / "a.sumocfg"
    cfg.write_text('<configuration><input><net-file value="n.net.xml"/></input><time><begin value="0"/><end value="9"/>'
                   '<step-length value="0.5"/></time><output><tripinfo-output value="ti.xml"/></output>'
                   '<processing><time-to-teleport value="300"/></processing><random_number><seed value="7"/></random_number>'
                   '<report><log value="x.log"/></report></configuration>')
    assert config_options(cfg) == ["--step-length", "0.5", "--time-to-teleport", "300", "--seed", "7"]


def test_read_vehroutes_takes_each_vehicles_final_route(tmp_path):
    f = tmp_path / "vr.xml"
    f.write_text('<routes><vehicle id="a" depart="0"><route edges="x y"/></vehicle>'
                 '<vehicle id="b" depart="1"><routeDistribution><route replacedOnEdge="x" edges="x y"/>'
                 '<route edges="x z w"/></routeDistribution></vehicle>'
                 '<person id="p" depart="2"><walk edges="x"/></person></routes>')
    assert read_vehroutes(f) == {"a": ("x", "y"), "b": ("x", "z", "w")}


def test_trips_take_the_routes_sumo_drives_on_the_scenarios_own_run(tmp_path, sumo_home):
    """Every trip of the first 240 s gets the route a plain ``sumo`` run of the scenario
    (its own seed) gives it, which on the grid often differs from the free-flow path."""
    cfg = _grid_copy(tmp_path)
    model = import_sumo(cfg, [], step_s=10)
    free = import_sumo(cfg, [], step_s=10, trip_routing="free-flow")
    sc = resolve_scenario(cfg)
    vr = tmp_path / "vr.xml"
    cmd = routing_command(sc, 0.0, 240.0, vr, tmp_path / "log.txt")
    subprocess.run(cmd, cwd=cfg.parent, env=sumo_env(), check=True, capture_output=True)
    driven = read_vehroutes(vr)
    ids = [l.source_id for l in model.locations]
    paths = {ag.id: tuple(ids[i] for i in ag.legs[0].route) for ag in model.agents}
    free_paths = {ag.id: tuple(ids[i] for i in ag.legs[0].route) for ag in free.agents}
    assert len(paths) == 480 and model.driven_routes == len(driven) >= 470
    assert all(paths[v] == r for v, r in driven.items())
    assert sum(paths[v] != free_paths[v] for v in driven) > 20
    assert free.driven_routes == 0


def test_plain_sumo_writes_the_same_routes(tmp_path, sumo_home):
    """The routing run adds only its own outputs: ``sumo -c`` as a user runs it drives
    the same routes (the cfg's processing options taken over, none of its outputs)."""
    extra = '<processing><time-to-teleport value="120"/></processing><output><tripinfo-output value="ti.xml"/></output>'
    cfg = _grid_copy(tmp_path, extra)
    model = import_sumo(cfg, [], step_s=10)
    assert not (cfg.parent / "ti.xml").exists()  # the user's folder gets nothing
    vr = tmp_path / "user.xml"
    subprocess.run([sumo_binary("sumo"), "-c", cfg.name, "--vehroute-output", str(vr), "--vehroute-output.write-unfinished",
                    "true", "--tripinfo-output", str(tmp_path / "ti.xml"), "--no-step-log", "true"],
                   cwd=cfg.parent, env=sumo_env(), check=True, capture_output=True)
    ids = [l.source_id for l in model.locations]
    paths = {ag.id: tuple(ids[i] for i in ag.legs[0].route) for ag in model.agents}
    driven = read_vehroutes(vr)
    assert driven and all(paths[v] == r for v, r in driven.items())


def test_a_scenario_sumo_refuses_is_one_error_line_naming_free_flow(tmp_path, capsys, sumo_home):
    cfg = _grid_copy(tmp_path, '<processing><time-to-teleport value="soon"/></processing>')
    out = tmp_path / "m.json.gz"
    rc, _, err = run_cli(["import-network", cfg, "--step", "10", "-o", out], capsys)
    assert rc != 0 and not out.exists()
    line, = err.strip().splitlines()
    assert line.startswith("SimulationError: sumo ") and str(cfg) in line and "--trip-routing free-flow" in line
    rc, stdout, err = run_cli(["import-network", cfg, "--step", "10", "--trip-routing", "free-flow", "-o", out], capsys)
    assert rc == 0 and out.exists() and "routes SUMO drove" not in stdout


def test_the_cli_says_how_many_trips_take_sumos_routes(tmp_path, capsys, monkeypatch, sumo_home):
    """From another working directory, the scenario named by a relative path."""
    import dedp_sumo.importers.sumo_routing as routing

    runs = []
    real = routing.driven_routes
    monkeypatch.setattr(routing, "driven_routes", lambda *a, **k: runs.append(a) or real(*a, **k))
    _grid_copy(tmp_path, end=60)
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.chdir(tmp_path / "elsewhere")
    rc, stdout, err = run_cli(["import-network", "../my grid/grid.sumocfg", "--step", "auto", "-o", "m.json.gz"], capsys)
    assert rc == 0, err
    assert re.search(r"; 1\d\d trips on the routes SUMO drove$", stdout.strip())
    assert len(runs) == 1  # --step auto builds the model twice, SUMO runs once


def test_flow_vehicles_take_the_route_of_their_rank_when_the_window_cuts_the_flow(tmp_path, sumo_home):
    """SUMO numbers a flow's vehicles from the first inside the simulated window, the
    importer from the flow's begin: the k-th of each in the window pair up, so every
    vehicle of a deterministic flow gets a driven route of its own flow."""
    shutil.copy(GRID / "grid.net.xml", tmp_path / "grid.net.xml")
    flows = tmp_path / "flows.rou.xml"
    flows.write_text('<routes><flow id="f.a" begin="0" end="600" period="4" from="left1A1" to="D1right1"/>'
                     '<flow id="g" begin="0" end="600" vehsPerHour="900" from="bottom2C0" to="C3top2"/></routes>')
    model = import_sumo(tmp_path / "grid.net.xml", [flows], begin_s=100, end_s=600, step_s=10)
    sc = resolve_scenario(tmp_path / "grid.net.xml", [flows])
    vr = tmp_path / "vr.xml"
    subprocess.run(routing_command(sc, 100.0, 600.0, vr, tmp_path / "log.txt"), env=sumo_env(), check=True, capture_output=True)
    driven = read_vehroutes(vr)
    ids = [l.source_id for l in model.locations]
    for fid in ("f.a", "g"):
        ours = sorted((ag for ag in model.agents if ag.id.rpartition(".")[0] == fid), key=lambda ag: int(ag.id.rpartition(".")[2]))
        theirs = sorted((v for v in driven if v.rpartition(".")[0] == fid), key=lambda v: int(v.rpartition(".")[2]))
        assert len(ours) == 125 and ours[0].id == f"{fid}.25" and theirs[0] == f"{fid}.0"
        assert [tuple(ids[i] for i in ag.legs[0].route) for ag in ours] == [driven[v] for v in theirs[:len(ours)]]
    assert model.driven_routes == 250

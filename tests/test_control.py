"""``dedp-sumo control``: SUMO driven live by the run's controller, with the user's
SUMO options passed through and bad input refused in one line."""
from __future__ import annotations

import tempfile
from pathlib import Path

import pytest

from conftest import REPO, run_cli
from dedp_sumo.commands.control import sumo_command
from dedp_sumo.errors import ConfigError
from dedp_sumo.replay.plan import ReplayPlan, Scenario


def _scenario(**kw) -> Scenario:
    base = dict(name="s", sumocfg=Path("/s/s.sumocfg"), net_file=Path("/s/s.net.xml"), route_files=(Path("/s/s.rou.xml"),),
                additional_files=(Path("/s/own.add.xml"),), begin_s=0.0, end_s=3600.0)
    return Scenario(**{**base, **kw})


def test_an_option_the_user_gives_is_not_given_twice():
    cmd = sumo_command("sumo", _scenario(scale=5.0), ReplayPlan("p"), ["-e", "600", "--scale=2", "--seed", "4"])
    assert cmd[:3] == ["sumo", "-c", "/s/s.sumocfg"]
    assert "--end" not in cmd and "--scale" not in cmd and cmd.count("-e") == 1
    assert cmd[-3:] == ["--scale=2", "--seed", "4"] and "--begin" in cmd
    cmd = sumo_command("sumo", _scenario(scale=5.0), ReplayPlan("p"), [])
    assert cmd[cmd.index("--end") + 1] == "3600" and cmd[cmd.index("--scale") + 1] == "5.0"


def test_the_users_additional_files_load_after_the_controllers():
    plan = ReplayPlan("p", additional_files=(Path("/w/signals.add.xml"),))
    cmd = sumo_command("sumo", _scenario(), plan, ["-a", "mine.add.xml,detectors.add.xml", "--seed", "1"])
    assert cmd.count("--additional-files") == 1 and "-a" not in cmd
    assert cmd[cmd.index("--additional-files") + 1] == "/s/own.add.xml,/w/signals.add.xml,mine.add.xml,detectors.add.xml"
    assert cmd[-2:] == ["--seed", "1"]


def test_options_the_tool_owns_are_refused():
    with pytest.raises(ConfigError, match="-c SCENARIO.sumocfg"):
        sumo_command("sumo", _scenario(), ReplayPlan("p"), ["-c", "other.sumocfg"])
    with pytest.raises(ConfigError, match="adds the scenario's vehicles"):
        sumo_command("sumo", _scenario(), ReplayPlan("p", route_files=(Path("/w/vtypes.xml"),)), ["-r", "x.rou.xml"])


@pytest.mark.sumo
def test_control_drives_synthtown_and_sumo_writes_the_users_files(st_run, tmp_path, capsys, monkeypatch):
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    trips = tmp_path / "my trips.xml"
    rc, out, err = run_cli(["control", st_run, "--", "--end", "20:00:00", "--seed", "3", "--tripinfo-output", trips,
                            "--statistic-output", tmp_path / "stats.xml"], capsys)
    assert rc == 0, err
    assert out.startswith("dedp_closed_loop: simulated to ") and "decisions" in out
    assert trips.is_file() and "<tripinfo " in trips.read_text()
    assert (tmp_path / "stats.xml").is_file()
    assert not list(scratch.iterdir()), "the controller's work folder was left behind"


@pytest.mark.sumo
def test_bad_sumo_options_and_another_scenario_get_one_line(st_run, tmp_path, capsys):
    rc, _, err = run_cli(["control", st_run, "--", "--no-such-option", "3"], capsys)
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and lines[0].startswith("SimulationError: ") and "no-such-option" in lines[0], err
    rc, _, err = run_cli(["control", st_run, "-c", REPO / "networks" / "grid" / "grid.sumocfg", "--", "--end", "10"], capsys)
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "of the run's model is not in the network" in lines[0], err
    rc, _, err = run_cli(["control", st_run, "--controller", "value"], capsys)
    assert rc == 2 and "optimized signals" in err


@pytest.mark.sumo
def test_control_drives_the_lights_by_the_rolling_horizon_controller(tmp_path, capsys):
    """A run on a model with traffic lights is controlled by dedp_mpc by default, which
    switches them on the queues it sees, and SUMO writes the user's files."""
    import xml.etree.ElementTree as ET

    from test_signals_validate import _crossing

    cfg = _crossing(tmp_path, we_vph=900, ns_vph=200, demand_s=300, end_s=400, cycle_s=150)
    model, run = tmp_path / "cross.json.gz", tmp_path / "run"
    assert run_cli(["import-network", cfg, "--step", "5", "-o", model], capsys)[0] == 0
    assert run_cli(["optimize", model, "--epochs", "0", "--confirm-runs", "0", "--no-progress", "-o", run], capsys)[0] == 0
    trips, states = tmp_path / "trips.xml", tmp_path / "tls states.xml"
    (tmp_path / "watch.add.xml").write_text(f'<additional><timedEvent type="SaveTLSStates" source="C" dest="{states}"/>'
                                            '</additional>')
    rc, out, err = run_cli(["control", run, "--", "--tripinfo-output", trips, "-a", tmp_path / "watch.add.xml"], capsys)
    assert rc == 0, err
    assert out.startswith("dedp_mpc: simulated to ") and "decisions" in out
    assert len(ET.parse(trips).getroot().findall("tripinfo")) > 50
    # the 150 s program switches 5 times in 400 s; the controller switched on the queues
    # (measured: 25 times)
    shown = [e.get("state") for e in ET.parse(states).getroot().iter("tlsState")]
    switches = sum("y" in b and "y" not in a for a, b in zip(shown, shown[1:]))
    assert switches > 12, switches

"""Route baselines: free-flow shortest paths and a dynamic user equilibrium.

* ``shortest_path``: every vehicle's fastest route at free flow, from ``duarouter``
  without edge weights.  Vehicles that come with routes (MATSim-derived plans) are
  first turned into trips from their first to their last edge that keep their
  ``<stop>``s, so the new route still visits the activity (stop) edges in order;
  departures, stop durations and all other attributes stay the scenario's.
* ``due``: SUMO's ``tools/assign/duaIterate.py`` (Gawron's route choice, alternating
  duarouter and sumo) on the same trips for a configurable number of iterations; the
  routes of the last iteration replace the scenario's, departures stay the original
  ones.  Mean travel time per iteration goes to ``due/iterations.json``.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

from dedp_sumo.atomic import atomic_write
from dedp_sumo.errors import DemandError, SimulationError
from dedp_sumo.importers import safexml
from dedp_sumo.replay.plan import ReplayPlan, Scenario
from dedp_sumo.baselines import sumo_tools

#: duaIterate iterations: few enough that a network of the bundled grid's size
#: prepares in a few minutes on one core; Gawron's assignment has mostly settled by
#: then on networks of that size (raise it for large cities)
DUE_ITERATIONS = 10
TOOL_TIMEOUT_S = 1800.0
DUE_TIMEOUT_S = 4 * 3600.0


def _demand_inputs(scenario: Scenario) -> list[Path]:
    return [scenario.net_file, *scenario.route_files, *scenario.additional_files]


def _check_demand(scenario: Scenario) -> None:
    if not scenario.route_files:
        raise DemandError(f"{scenario.sumocfg} <route-files>: the scenario has no route files; "
                          f"route baselines need demand (add route files or drop them from --baselines)")


def scenario_trips(scenario: Scenario, folder: Path) -> tuple[Path, sumo_tools.DemandSummary]:
    """The scenario's demand as trips (stops kept), cached in ``folder``."""
    _check_demand(scenario)
    out = folder / "demand.trips.xml"
    cache = sumo_tools.Cache.for_inputs(folder, scenario.route_files, {"step": "trips"}, name="demand.trips")
    if cache.valid([out]):
        return out, sumo_tools.DemandSummary(**cache.stored())
    summary = sumo_tools.demand_as_trips(scenario.route_files, out)
    if summary.vehicles == 0:
        raise DemandError(f"{', '.join(map(str, scenario.route_files))}: no vehicles, trips or flows; "
                          f"route baselines need vehicle demand")
    cache.commit(summary.__dict__)
    return out, summary


def free_flow_routes(scenario: Scenario, work_dir: Path, *, timeout_s: float = TOOL_TIMEOUT_S) -> Path:
    """Every vehicle's free-flow fastest route (duarouter, no weights), cached in
    ``work_dir/free_flow``."""
    scenario = sumo_tools.resolved(scenario)
    folder = Path(work_dir).resolve() / "free_flow"
    out = folder / "free_flow.rou.xml"
    cache = sumo_tools.Cache.for_inputs(folder, _demand_inputs(scenario), {"router": "duarouter free flow"})
    if cache.valid([out]):
        return out
    trips, summary = scenario_trips(scenario, folder)
    sumo_tools.route_demand(scenario.net_file, trips, scenario.additional_files, out, log_dir=folder,
                            timeout_s=timeout_s)
    cache.commit({**summary.__dict__, "routed": len(sumo_tools.read_routed(out))})
    return out


def prepare_shortest_path(scenario: Scenario, work_dir: Path) -> ReplayPlan:
    out = free_flow_routes(scenario, work_dir)
    info = sumo_tools.Cache(out.parent, "").stored()
    notes = f"duarouter free-flow fastest routes for {info['routed']} vehicles"
    if info["converted"]:
        notes += (f" ({info['converted']} given routes rerouted from their first to their last edge, "
                  f"{info['with_stops']} of them through their stops in order)")
    notes += "; departures as in the scenario"
    return ReplayPlan("shortest_path", route_files=(out,), notes=notes)


def prepare_due(scenario: Scenario, work_dir: Path, *, iterations: int = DUE_ITERATIONS,
                timeout_s: float = DUE_TIMEOUT_S) -> ReplayPlan:
    if iterations < 1:
        raise SimulationError(f"duaIterate.py {scenario.sumocfg}: iterations must be at least 1; raise it")
    _check_demand(scenario)
    scenario = sumo_tools.resolved(scenario)
    folder = Path(work_dir).resolve() / "due"
    out = folder / "due.rou.xml"
    stats = folder / "iterations.json"
    options = {"iterations": iterations, "begin": scenario.begin_s, "end": scenario.end_s, "scale": scenario.scale}
    cache = sumo_tools.Cache.for_inputs(folder, _demand_inputs(scenario), options)
    if not cache.valid([out, stats]):
        trips, _ = scenario_trips(scenario, folder)
        tmp = sumo_tools.scratch_dir(folder, "duaIterate")
        try:
            demand = tmp / "demand.trips.xml"  # duaIterate names its outputs after the input's basename
            shutil.copyfile(trips, demand)
            cmd = [sumo_tools.python(), sumo_tools.tool_script("assign/duaIterate.py"),
                   "--net-file", scenario.net_file, "--trips", demand, "--last-step", str(iterations),
                   "--begin", f"{scenario.begin_s:g}", "--end", f"{scenario.end_s:g}", "--no-gzip",
                   "--disable-summary"]
            if scenario.additional_files:
                cmd += ["--additional", ",".join(str(a) for a in scenario.additional_files)]
            router_adds = [str(a) for a in scenario.additional_files if sumo_tools.has_demand_or_stops(a)]
            if scenario.scale != 1.0:
                cmd += ["sumo--scale", f"{scenario.scale:g}"]
            if router_adds:  # vTypes and stopping places the router needs too
                cmd += ["duarouter--additional-files", ",".join(router_adds)]
            sumo_tools.run_tool("duaIterate.py", cmd, cwd=tmp, input_file=scenario.route_files[0],
                                timeout_s=timeout_s, log_path=folder / "duaIterate.log", side_logs=("dua.log",),
                                fix="check the demand routes at free flow (see the shortest_path baseline) and the "
                                    "iteration logs")
            last = iterations - 1
            final = tmp / f"{last:03d}" / f"demand_{last:03d}.rou.xml"
            if not final.is_file():
                raise SimulationError(f"duaIterate.py {scenario.route_files[0]}: iteration {last} wrote no routes "
                                      f"({final.name}); see {folder / 'duaIterate.log'} and rerun")
            per_iter = [_trip_stats(tmp / f"{k:03d}" / f"tripinfo_{k:03d}.xml") | {"iteration": k}
                        for k in range(iterations)]
            sumo_tools.drop_vtypes(final, sumo_tools.additional_vtypes(scenario.additional_files))
            sumo_tools.move_into_place(final, out)
            with atomic_write(stats) as fh:
                json.dump({"iterations": per_iter}, fh, indent=1)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        cache.commit({"iterations": iterations, "routed": len(sumo_tools.read_routed(out))})
    per_iter = json.loads(stats.read_text())["iterations"]
    tt = ", ".join("-" if r["mean_travel_time_s"] is None else f"{r['mean_travel_time_s']:.1f}" for r in per_iter)
    notes = (f"duaIterate.py, {iterations} iterations (Gawron, the tool's defaults), routes of the last iteration, "
             f"departures as in the scenario; mean travel time of arrived vehicles per iteration: {tt} s")
    return ReplayPlan("due", route_files=(out,), notes=notes)


def _trip_stats(tripinfo: Path) -> dict:
    n, dur, loss = 0, 0.0, 0.0
    if tripinfo.is_file():
        for ev, el in safexml.iter_elements(tripinfo, {"tripinfo"}):
            if ev == "end":
                n += 1
                dur += float(el.get("duration", "0"))
                loss += float(el.get("timeLoss", "0"))
                el.clear()
    return {"arrived": n, "mean_travel_time_s": dur / n if n else None,
            "mean_time_loss_s": loss / n if n else None}

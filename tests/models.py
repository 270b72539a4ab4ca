"""Small hand-built models with known answers (shared by the inference tests)."""
from __future__ import annotations

from dedp_sumo.model.build import RawActivity, RawLeg, RawMovement, RawPlan, build_model
from dedp_sumo.model.core import ActivityParams, Location, Scoring, SignalPhase, SignalPlan, TimeGrid


def link(lid, length=600.0, speed=10.0, cap=0.5, lanes=1.0, storage=None):
    st = storage if storage is not None else length * lanes / 7.5
    return Location(id=f"link:{lid}", kind="link", source_id=lid, length_m=length, lanes=lanes,
                    freespeed_mps=speed, flow_capacity_vps=cap, storage_veh=st)


def trips(n, route, depart=0.0, start="o", end="d", spacing=0.0):
    return [RawPlan(f"v{i}", (RawActivity("origin", route[0], end_s=depart + i * spacing), RawActivity("destination", route[-1])),
                    (RawLeg("car", depart + i * spacing, tuple(route)),)) for i in range(n)]


def chain_model(n_agents=3, steps=40, step_s=1.0, length=10.0, speed=1.0, cap=100.0, storage=100.0):
    """origin facility -> link a -> link b -> destination facility."""
    links = [link("a", length, speed, cap, storage=storage), link("b", length, speed, cap, storage=storage)]
    return build_model(name="chain", source_format="test", source_files=["chain"], links=links,
                       movements=[RawMovement("a", "b")], plans=trips(n_agents, ["a", "b"]), signals=[],
                       time=TimeGrid(0.0, step_s, steps), scoring=Scoring())


def parallel_routes_model(n_agents=60, cap_fast=0.2, cap_slow=0.1, steps=60, step_s=10.0):
    """o -> in -> {r1, r2} -> out -> d; r1 and r2 equal length, different capacity."""
    links = [link("in", 100, 20, 10.0, storage=1000), link("r1", 400, 10, cap_fast, storage=1000),
             link("r2", 400, 10, cap_slow, storage=1000), link("out", 100, 20, 10.0, storage=1000)]
    mv = [RawMovement("in", "r1"), RawMovement("in", "r2"), RawMovement("r1", "out"), RawMovement("r2", "out")]
    plans = trips(n_agents, ["in", "r1", "out"])
    return build_model(name="parallel", source_format="test", source_files=["parallel"], links=links, movements=mv,
                       plans=plans, signals=[], time=TimeGrid(0.0, step_s, steps), scoring=Scoring())


def signal_model(n_a=40, n_b=20, steps=60, step_s=10.0, cap=0.5):
    """Two approaches a, b crossing at one signal with two green phases into link c."""
    links = [link("a", 100, 10, cap, storage=1000), link("b", 100, 10, cap, storage=1000), link("c", 100, 10, 10.0, storage=1000)]
    phases = (SignalPhase("Gr", 30, 5, 55), SignalPhase("yr", 3, 3, 3), SignalPhase("rG", 30, 5, 55), SignalPhase("ry", 3, 3, 3))
    sp = SignalPlan("J", "0", 0.0, phases, links=(("a", "c", 0, 0), ("b", "c", 0, 0)))
    mv = [RawMovement("a", "c", signal=0, phases=(0,)), RawMovement("b", "c", signal=0, phases=(2,))]
    plans = trips(n_a, ["a", "c"]) + [RawPlan(f"w{i}", (RawActivity("origin", "b", end_s=0.0), RawActivity("destination", "c")),
                                                (RawLeg("car", 0.0, ("b", "c")),)) for i in range(n_b)]
    return build_model(name="signal", source_format="test", source_files=["signal"], links=links, movements=mv, plans=plans,
                       signals=[sp], time=TimeGrid(0.0, step_s, steps), scoring=Scoring())


#: MATSim's default home and work parameters, as the importer assumes them without a config
HOME = ActivityParams("home", typical_duration_s=12 * 3600.0, minimal_duration_s=8 * 3600.0)
WORK = ActivityParams("work", typical_duration_s=8 * 3600.0, opening_s=7 * 3600.0, closing_s=18 * 3600.0,
                      latest_start_s=9 * 3600.0, minimal_duration_s=6 * 3600.0)


def commute_model(n_agents=3, steps=144, step_s=600.0, home_end_s=7.5 * 3600, work_end_s=16 * 3600, cap=1.0,
                  scoring=None):
    """home@h -> a -> work@w -> b -> home@h, a whole day: home-work-home plans."""
    links = [link(i, 1200.0, 10.0, cap, storage=50) for i in ("h", "a", "w", "b")]
    mv = [RawMovement("h", "a"), RawMovement("a", "w"), RawMovement("w", "b"), RawMovement("b", "h")]
    plans = [RawPlan(f"p{i}", (RawActivity("home", "h", end_s=home_end_s), RawActivity("work", "w", end_s=work_end_s),
                               RawActivity("home", "h")),
                     (RawLeg("car", home_end_s, ("a", "w")), RawLeg("car", work_end_s, ("b", "h"))))
             for i in range(n_agents)]
    sc = scoring or Scoring(activities=(HOME, WORK))
    return build_model(name="commute", source_format="test", source_files=["commute"], links=links, movements=mv,
                       plans=plans, signals=[], time=TimeGrid(0.0, step_s, steps), scoring=sc)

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


# --------------------------------------------------------------------------- strongly coupled (ep_accuracy)
def _pair_plans(na, nb, a="a", b="b", to="c"):
    return trips(na, [a, to]) + [RawPlan(f"w{i}", (RawActivity("origin", b, end_s=0.0), RawActivity("destination", to)),
                                           (RawLeg("car", 0.0, (b, to)),)) for i in range(nb)]


def bottleneck_model(n_agents=3, steps=30):
    """o -> a -> b -> d: b drains 0.3 veh/s and stores 1, so a backs up behind it (spillback)."""
    links = [link("a", 10.0, 5.0, 1.0, storage=2), link("b", 10.0, 2.0, 0.3, storage=1)]
    return build_model(name="bottleneck", source_format="test", source_files=["bottleneck"], links=links,
                       movements=[RawMovement("a", "b")], plans=trips(n_agents, ["a", "b"]), signals=[],
                       time=TimeGrid(0.0, 1.0, steps), scoring=Scoring())


def merge_model(n_a=2, n_b=2, steps=30):
    """a, b -> c: two full approaches share c's receiving capacity (0.4 veh/s, storage 1)."""
    links = [link("a", 10.0, 5.0, 1.0, storage=3), link("b", 10.0, 5.0, 1.0, storage=3), link("c", 10.0, 2.0, 0.4, storage=1)]
    return build_model(name="merge", source_format="test", source_files=["merge"], links=links,
                       movements=[RawMovement("a", "c"), RawMovement("b", "c")], plans=_pair_plans(n_a, n_b), signals=[],
                       time=TimeGrid(0.0, 1.0, steps), scoring=Scoring())


def competing_signal_model(n_a=2, n_b=2, steps=30):
    """a, b -> c through one signal: each approach has its own green phase, and both
    feed c, which stores 1 vehicle, so the two compete for the discharge of each green."""
    links = [link("a", 10, 5, 1.0, storage=3), link("b", 10, 5, 1.0, storage=3), link("c", 10, 2, 0.5, storage=1)]
    phases = (SignalPhase("Gr", 30, 5, 55), SignalPhase("yr", 3, 3, 3), SignalPhase("rG", 30, 5, 55), SignalPhase("ry", 3, 3, 3))
    sp = SignalPlan("J", "0", 0.0, phases, links=(("a", "c", 0, 0), ("b", "c", 0, 0)))
    mv = [RawMovement("a", "c", signal=0, phases=(0,)), RawMovement("b", "c", signal=0, phases=(2,))]
    return build_model(name="competing_signal", source_format="test", source_files=["competing_signal"], links=links,
                       movements=mv, plans=_pair_plans(n_a, n_b), signals=[sp], time=TimeGrid(0.0, 1.0, steps),
                       scoring=Scoring())


def shared_lane_model(n_s=20, n_r=10, n_b=15, steps=40, step_s=5.0, cap=0.6):
    """a (two lanes) -> {c straight on both lanes, r right from lane 0} and b -> c through
    one signal: a's moves share its lanes (lane 0 by their turning shares), b has its own."""
    links = [link("a", 100, 10, cap, lanes=2.0, storage=1000), link("b", 100, 10, cap / 2, storage=1000),
             link("c", 100, 10, 10.0, storage=1000), link("r", 100, 10, 10.0, storage=1000)]
    phases = (SignalPhase("GGr", 30, 5, 55), SignalPhase("yyr", 3, 3, 3), SignalPhase("rrG", 30, 5, 55), SignalPhase("rry", 3, 3, 3))
    sp = SignalPlan("J", "0", 0.0, phases, links=(("a", "c", 0, 0), ("a", "r", 0, 0), ("b", "c", 0, 0)))
    mv = [RawMovement("a", "c", signal=0, phases=(0,), lanes=(0, 1)), RawMovement("a", "r", signal=0, phases=(0,), lanes=(0,)),
          RawMovement("b", "c", signal=0, phases=(2,), lanes=(0,))]
    plans = trips(n_s, ["a", "c"]) + [RawPlan(f"r{i}", (RawActivity("origin", "a", end_s=0.0), RawActivity("destination", "r")),
                                                (RawLeg("car", 0.0, ("a", "r")),)) for i in range(n_r)]
    plans += [RawPlan(f"w{i}", (RawActivity("origin", "b", end_s=0.0), RawActivity("destination", "c")),
                      (RawLeg("car", 0.0, ("b", "c")),)) for i in range(n_b)]
    return build_model(name="shared_lane", source_format="test", source_files=["shared_lane"], links=links, movements=mv,
                       plans=plans, signals=[sp], time=TimeGrid(0.0, step_s, steps), scoring=Scoring())


def congested_exit_model(n_agents=3, steps=30):
    """o -> a -> b -> d: the origin's departures are held back by a, which stores 1
    vehicle and drains 0.3 veh/s."""
    links = [link("a", 10.0, 1.0, 0.3, storage=1), link("b", 10.0, 5.0, 1.0, storage=3)]
    return build_model(name="congested_exit", source_format="test", source_files=["congested_exit"], links=links,
                       movements=[RawMovement("a", "b")], plans=trips(n_agents, ["a", "b"]), signals=[],
                       time=TimeGrid(0.0, 1.0, steps), scoring=Scoring())


def diverge_model(n1=2, n2=1, steps=30, step_s=1.0, cap=(1000.0,) * 4, storage=1000.0,
                  length=(10.0, 20.0, 20.0, 10.0), speed=(2.0, 4.0, 2.0, 2.0)):
    """o -> in -> {r1, r2} -> out -> d (M = 6): n1 agents planned via r1, n2 via r2."""
    ids = ("in", "r1", "r2", "out")
    links = [link(i, length[j], speed[j], cap[j], storage=storage) for j, i in enumerate(ids)]
    mv = [RawMovement("in", "r1"), RawMovement("in", "r2"), RawMovement("r1", "out"), RawMovement("r2", "out")]
    plans = trips(n1, ["in", "r1", "out"]) + [RawPlan(f"u{i}", p.activities, p.legs)
                                              for i, p in enumerate(trips(n2, ["in", "r2", "out"]))]
    return build_model(name="diverge", source_format="test", source_files=["diverge"], links=links, movements=mv,
                       plans=plans, signals=[], time=TimeGrid(0.0, step_s, steps), scoring=Scoring())


#: tools/ep_accuracy.py's models: name -> (builder, open-loop departure probability,
#: strongly coupled); the strongly coupled ones are the issue's four kinds
ACCURACY_MODELS = {
    "bottleneck": (bottleneck_model, 0.5, True),
    "merge": (merge_model, 0.5, True),
    "competing_signal": (competing_signal_model, 0.5, True),
    "congested_exit": (congested_exit_model, 0.6, True),
    # the test models (tests/test_exact_oracle.py)
    "chain_linear": (lambda: chain_model(n_agents=3, steps=30, step_s=1.0, length=10.0, speed=2.0, cap=1000.0, storage=1000.0),
                     0.3, False),
    "chain_saturated": (lambda: chain_model(n_agents=3, steps=40, speed=5.0, cap=0.4, storage=1000.0), 0.5, False),
    "diverge": (diverge_model, 0.3, False),
    "diverge_capped": (lambda: diverge_model(cap=(1000.0, 0.3, 0.6, 1000.0)), 0.3, False),
    "signal": (lambda: signal_model(n_a=2, n_b=1, steps=30, step_s=2.0, cap=0.3), 0.3, False),
}

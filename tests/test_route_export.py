"""Route choice: which splits the model controls (build_model's route_choice), and how
learned splits become per-vehicle routes (replay.sumo_outputs.assign_routes)."""
from __future__ import annotations

from dataclasses import replace

import pytest

from dedp_sumo.errors import ConfigError
from dedp_sumo.model.build import RawMovement, build_model
from dedp_sumo.model.core import Scoring, TimeGrid
from dedp_sumo.replay.sumo_outputs import assign_routes

from models import link, parallel_routes_model, trips


def _split(model, shares_by_dst):
    def split_at(di, t):
        return {e: shares_by_dst[model.locations[model.events[e].dst].source_id] for e in model.diverges[di].events}

    return split_at


def _names(model, route):
    return [model.locations[i].source_id for i in route]


def test_routes_follow_the_split_over_efficient_branches():
    m = parallel_routes_model(n_agents=60)
    routes = assign_routes(m, _split(m, {"r1": 0.3, "r2": 0.7}), {})
    taken = [_names(m, r) for r in routes.values()]
    assert sum(r == ["in", "r1", "out"] for r in taken) == 18
    assert sum(r == ["in", "r2", "out"] for r in taken) == 42


def test_a_split_into_a_loop_does_not_send_vehicles_round_it():
    """A diverge whose other branch leads back to it: the model's split puts half of the
    traffic there, but for a vehicle bound for d that branch is no way closer, so every
    route stays the planned one (before: half went round, some of them many times)."""
    links = [link("in", 100, 20, 10.0, storage=1000), link("r1", 400, 10, 1.0, storage=1000),
             link("loop", 400, 10, 1.0, storage=1000), link("out", 100, 20, 10.0, storage=1000)]
    mv = [RawMovement("in", "r1"), RawMovement("in", "loop"), RawMovement("loop", "in"), RawMovement("r1", "out")]
    m = build_model(name="loop", source_format="test", source_files=["loop"], links=links, movements=mv,
                    plans=trips(20, ["in", "r1", "out"]), signals=[], time=TimeGrid(0.0, 10.0, 60), scoring=Scoring())
    routes = assign_routes(m, _split(m, {"r1": 0.5, "loop": 0.5}), {})
    assert [_names(m, r) for r in routes.values()] == [["in", "r1", "out"]] * 20


def _two_destination_model(route_choice):
    """o -> in -> {r1, r2} -> out -> x; half the trips end on out, half go on to x."""
    links = [link("in", 100, 20, 10.0, storage=1000), link("r1", 400, 10, 1.0, storage=1000),
             link("r2", 400, 10, 1.0, storage=1000), link("out", 100, 20, 10.0, storage=1000), link("x", 100, 20, 10.0, storage=1000)]
    mv = [RawMovement("in", "r1"), RawMovement("in", "r2"), RawMovement("r1", "out"), RawMovement("r2", "out"), RawMovement("out", "x")]
    plans = trips(10, ["in", "r1", "out"]) + [replace(p, id="x" + p.id) for p in trips(10, ["in", "r1", "out", "x"])]
    return build_model(name="two", source_format="test", source_files=["two"], links=links, movements=mv, plans=plans,
                       signals=[], time=TimeGrid(0.0, 10.0, 60), scoring=Scoring(), route_choice=route_choice)


def test_splits_of_traffic_bound_for_several_facilities_are_not_controlled_by_default():
    """At 'in' the traffic is bound for two facilities (on out and on x): the model could
    not tell which of it arrives where, so by default 'in' is no diverge; the paper's
    aggregate splits ('any') make it one.  One destination keeps its diverge either way."""
    assert _two_destination_model("destination").diverges == ()
    m = _two_destination_model("any")
    (d,) = m.diverges
    assert m.locations[d.location].source_id == "in"
    assert len(parallel_routes_model().diverges) == 1
    with pytest.raises(ConfigError, match="route-choice"):
        _two_destination_model("shortest")

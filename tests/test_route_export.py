"""Learned splits become per-vehicle routes (replay.sumo_outputs.assign_routes)."""
from __future__ import annotations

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

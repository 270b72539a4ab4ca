"""Progression offsets (optim/coordination.py): the signal graph's travel times and
the three green-wave patterns the cycle search values."""
from __future__ import annotations

import numpy as np
import pytest

from dedp_sumo.model.build import RawActivity, RawLeg, RawMovement, RawPlan, build_model
from dedp_sumo.model.core import Scoring, SignalPhase, SignalPlan, TimeGrid
from dedp_sumo.optim.coordination import Progression, signal_travel_times
from models import link, trips

PHASES = (SignalPhase("Gr", 27, 5, 60), SignalPhase("yr", 3, 3, 3), SignalPhase("rG", 27, 5, 60), SignalPhase("ry", 3, 3, 3))


def corridor(kinds=("static",) * 4, offsets=(0.0, 0.0, 0.0, 7.0), through=5, spacing=0.0, side_every=None,
             steps=20, phases=(PHASES,) * 4):
    """w -J0-> x (150 m) -J1-> y (200 m) -J2-> z (100 m) -J3-> e at 10 m/s, with
    ``through`` vehicles along it every ``spacing`` s and side streets s0..s3 joining
    in each signal's second phase (a vehicle every ``side_every`` s while the through
    traffic runs); and an isolated signal K on its own road."""
    main = [("w", "x"), ("x", "y"), ("y", "z"), ("z", "e")]
    lengths = {"w": 100, "x": 150, "y": 200, "z": 100, "e": 100, "k": 100, "k2": 100}
    links = [link(i, n, 10.0, 1.0, storage=100) for i, n in lengths.items()]
    links += [link(f"s{j}", 100, 10.0, 1.0, storage=100) for j in range(4)]
    signals, mv = [], []
    for j, (a, b) in enumerate(main):
        signals.append(SignalPlan(f"J{j}", "0", offsets[j], phases[j], kind=kinds[j],
                                  links=((a, b, 0, 0), (f"s{j}", b, 0, 0))))
        mv += [RawMovement(a, b, signal=j, phases=(0,)), RawMovement(f"s{j}", b, signal=j, phases=(2,))]
    signals.append(SignalPlan("K", "0", 3.0, PHASES, links=(("k", "k2", 0, 0),)))
    mv.append(RawMovement("k", "k2", signal=4, phases=(0,)))

    def plan(pid, route, dep):
        return RawPlan(pid, (RawActivity("origin", route[0], end_s=dep), RawActivity("destination", route[-1])),
                       (RawLeg("car", dep, tuple(route)),))

    plans = trips(through, ["w", "x", "y", "z", "e"], spacing=spacing) + [plan(f"k{i}", ("k", "k2"), 0.0) for i in range(2)]
    if side_every:
        plans += [plan(f"s{j}_{i}", (f"s{j}",) + tuple(b for _, b in main[j:]), i * side_every)
                  for j in range(4) for i in range(int(through * spacing // side_every))]
    return build_model(name="corridor", source_format="test", source_files=["corridor"], links=links, movements=mv,
                       plans=plans, signals=signals, time=TimeGrid(0.0, 5.0, steps), scoring=Scoring())


def test_travel_times_follow_the_links_between_signals():
    m = corridor()
    assert signal_travel_times(m) == pytest.approx({(0, 1): 15.0, (1, 2): 20.0, (2, 3): 10.0})


def test_waves_from_the_corridor_end_and_the_two_way_pattern():
    m = corridor()
    cycles = np.full(5, 30.0)
    p = Progression.of(m).offsets(cycles)
    # J0 and J3 are both 45 s from the far end: J0, the lower index, is the root
    assert p["forward"] == pytest.approx([0.0, 15.0, 5.0, 15.0, 3.0])
    assert p["backward"] == pytest.approx([0.0, 15.0, 25.0, 15.0, 3.0])
    # 0, 15, 35, 45 s rounded to 15 s half cycles: 0, 1, 2, 3 halves
    assert p["two_way"] == pytest.approx([0.0, 15.0, 0.0, 15.0, 3.0])
    # the isolated signal K keeps its own offset in every pattern
    assert {float(v[4]) for v in p.values()} == {3.0}


def test_only_fixed_time_programs_move():
    m = corridor(kinds=("static", "static", "actuated", "static"))
    p = Progression.of(m).offsets(np.full(5, 40.0))
    # J2 is adaptive: J0-J1 is one group, J3 is left alone (no fixed-time neighbour)
    assert p["forward"] == pytest.approx([0.0, 15.0, 0.0, 7.0, 3.0])
    assert p["two_way"] == pytest.approx([0.0, 20.0, 0.0, 7.0, 3.0])


def test_the_search_keeps_the_wave_along_a_one_way_corridor():
    """Heavy through traffic one way: the forward wave (every signal's offset the
    root's plus the travel time to it) is worth most, the search keeps it at the
    chosen cycle, and the gradient leaves those offsets alone, after a resume too."""
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig
    from dedp_sumo.optim.policies import OFFSET_PARAM_S

    m = corridor(offsets=(0.0,) * 4, through=200, spacing=3.0, side_every=20.0, steps=200)
    # mean-field messages: the search is the same, and fewer graphs compile (21 s, not 50)
    cfg = OptimizeConfig(controls=("cycles",), signal_timing="cycle", epochs=2, inference="meanfield")
    opt = EPOptimizer(m, cfg)
    opt.run()
    search = opt.cycle_search
    assert search["offsets"] == "forward"
    at = search["offset_values"][search["factors"].index(search["chosen"])]
    assert at["forward"] - at["own"] > 5 * search["margin"] and at["forward"] > at["backward"]
    cycle = search["chosen_factors"][0] * 54.0 + 6.0
    offsets = OFFSET_PARAM_S * opt.policy.off.detach().numpy()
    assert offsets[:4] == pytest.approx(np.mod([0.0, 15.0, 35.0, 45.0], cycle), abs=1e-4)
    assert offsets[4] == 0.0  # K: no neighbour, no move
    assert opt.history[0]["value"] == opt.history[1]["value"]  # nothing else to learn here
    resumed = EPOptimizer(m, cfg)
    resumed.load_state_dict(opt.state_dict())
    assert not resumed.policy.off.requires_grad


def test_programs_of_different_cycles_get_one_common_cycle_length():
    """The corridor's wave under programs of 60 and 114 s cycles: no common factor
    gives them one cycle, so no offsets make a wave; a common cycle length does, and the
    search takes one, each program's greens scaled to fill it."""
    from dedp_sumo.optim.driver import CYCLE_LENGTHS_S, EPOptimizer, OptimizeConfig

    long = tuple(SignalPhase(p.state, 2 * p.duration_s if "G" in p.state else p.duration_s, p.min_dur_s, 120)
                 for p in PHASES)
    m = corridor(offsets=(0.0,) * 4, through=200, spacing=3.0, side_every=20.0, steps=200,
                 phases=(PHASES, long, PHASES, long))
    assert [sp.cycle_s for sp in m.signals[:4]] == [60.0, 114.0, 60.0, 114.0]
    opt = EPOptimizer(m, OptimizeConfig(controls=("cycles",), signal_timing="cycle", epochs=0, inference="meanfield"))
    opt.search_cycles()
    search = opt.cycle_search
    assert {f"{c:g} s" for c in CYCLE_LENGTHS_S} <= set(search["factors"])
    assert isinstance(search["chosen"], str) and search["offsets"] != "own", search
    length = float(search["chosen"].split()[0])
    cycles = [f * (sp.cycle_s - 6.0) + 6.0 for f, sp in zip(search["chosen_factors"], m.signals[:4])]
    assert cycles == pytest.approx([length] * 4)
    values = dict(zip(search["factors"], search["values"]))
    assert values[search["chosen"]] > max(v for k, v in values.items() if not isinstance(k, str)) + search["margin"]


def test_the_two_way_pattern_wins_among_patterns_the_model_cannot_tell_apart():
    from dedp_sumo.optim.driver import choose_offsets

    # the grid's search at 28.7 s cycles (utils, margin 12)
    grid = {"own": -8726.9, "forward": -8708.2, "backward": -8706.0, "two_way": -8705.3}
    assert choose_offsets(grid, 12.0) == "two_way"
    assert choose_offsets({"own": -10.0, "forward": -1.0, "backward": -5.0, "two_way": -8.0}, 3.0) == "forward"
    # of the close ones without the two-way pattern, the best
    assert choose_offsets({"own": -10.0, "forward": -2.0, "backward": -1.0, "two_way": -8.0}, 3.0) == "backward"


def test_the_grid_gets_the_checkerboard():
    """The bundled grid's 12.9 s links at a 28.7 s cycle: rounded link by link, every
    block is half a cycle, so neighbours alternate (a checkerboard); summing the
    travel times first would put C3, five blocks from A0, back in phase with it."""
    from conftest import REPO
    from dedp_sumo.importers.sumo import import_sumo

    m = import_sumo(REPO / "networks" / "grid" / "grid.sumocfg", [])
    ids = [s.id for s in m.signals]
    cycle = 84 * 0.27 + 6
    p = Progression.of(m).offsets(np.full(len(ids), cycle))
    blocks = np.array(["ABCD".index(i[0]) + int(i[1]) for i in ids])  # from A0, the root
    assert p["two_way"] == pytest.approx(np.where(blocks % 2 == 1, cycle / 2, 0.0))
    tau = signal_travel_times(m)[(ids.index("A0"), ids.index("A1"))]
    assert tau == pytest.approx(179.2 / 13.89)
    assert p["forward"] == pytest.approx(np.mod(blocks * tau, cycle))

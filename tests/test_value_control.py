"""EP's value function (inference.ep.value_to_go) and the ``dedp_value`` signal
controller that switches greedily on it (replay/value_control.py)."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import torch

from models import parallel_routes_model, signal_model


def _engine(model):
    from dedp_sumo.optim.driver import EPOptimizer, OptimizeConfig

    opt = EPOptimizer(model, OptimizeConfig(controls=("routes", "signals"), reward="linear"))
    return opt


@pytest.mark.parametrize("make", [parallel_routes_model, signal_model])
def test_the_value_to_go_at_the_start_is_what_each_location_collects(make):
    """Under mean field the backward recursion runs the forward pass's own kernels
    backwards, so at every location the expected value to go at t = 0 is the reward
    the forward pass collects there, sum_t r_t E[n_t]: exactly where the marginal is
    the full projected kernel's; within 3% where the binomial family projects the
    marginal after every step (a facility; the projection is not linear)."""
    from dedp_sumo.inference.ep import forward_messages, value_to_go

    opt = _engine(make())
    cm = opt.cm
    traj = forward_messages(opt.engine, opt.policy, None, opt.objective)
    values = value_to_go(opt.engine, opt.policy, traj, opt.objective)
    checked = 0
    for bi, b in enumerate(cm.buckets):
        for r in range(b.stop - b.start):
            pos = b.start + r
            expected = float((cm.reward[pos].double() * traj.mean[:, pos].double()).sum())
            got = float((traj.alphas[0][bi][r].double() * values[0][bi][r].double()).sum())
            tol = 1e-5 if b.family == "exact" else 3e-2
            assert got == pytest.approx(expected, rel=tol, abs=1e-6), (b.family, pos)
            checked += b.family == "exact" and expected < -0.5  # links that cost something
    assert checked >= 2


def test_a_queue_makes_the_last_vehicle_cost_more():
    """Approach a (one 10 s step of travel) feeds a signal that serves it 30 s in 66 at
    0.5 veh/s, 2.3 vehicles a step: the k-th vehicle there waits behind k - 1 others, so
    its cost from now on rises with k (40 vehicles take 17.6 steps to clear), while the
    first costs its travel and at most a red (about 5 steps)."""
    from dedp_sumo.inference.ep import forward_messages, value_to_go

    model = signal_model(n_a=40, n_b=20)
    opt = _engine(model)
    traj = forward_messages(opt.engine, opt.policy, None, opt.objective)
    values = value_to_go(opt.engine, opt.policy, traj, opt.objective)
    cm = opt.cm
    a = next(i for i, l in enumerate(model.locations) if l.source_id == "a")
    pos = int(cm.position[a])
    bi, b = next((bi, b) for bi, b in enumerate(cm.buckets) if b.start <= pos < b.stop)
    v = values[0][bi][pos - b.start].double().numpy()
    cost = v[:-1] - v[1:]  # cost[k - 1]: the k-th vehicle
    per_step = abs(float(cm.reward[pos, 1]))
    assert per_step < cost[0] < 5 * per_step
    assert cost[39] > 10 * per_step and cost[39] > 3 * cost[0]
    assert np.all(np.diff(cost[:40]) > -1e-6)


class _FakeTraci:
    def __init__(self, edge_counts, lane_edge):
        self.edge = SimpleNamespace(getLastStepVehicleNumber=lambda e: edge_counts.get(e, 0))
        self.lane = SimpleNamespace(getEdgeID=lambda l: lane_edge[l])


def test_the_controller_serves_what_the_value_says_is_worth_most():
    from dedp_sumo.replay.max_pressure import Movement, _Signal
    from dedp_sumo.replay.plan import Scenario
    from dedp_sumo.replay.value_control import MarginalCosts, ValueControlSpec, ValueController

    # links n, s, out; the k-th vehicle on n or s costs 0.1 k, on out 0.05 k
    K = 30
    cost = np.zeros((3, 3, K), dtype=np.float32)
    cost[:, 0] = cost[:, 1] = 0.1 * np.arange(1, K + 1)
    cost[:, 2] = 0.05 * np.arange(1, K + 1)
    costs = MarginalCosts(0.0, 10.0, ("n", "s", "out"), cost, 1.0)
    scen = Scenario.__new__(Scenario)
    object.__setattr__(scen, "id_map", ())
    ctl = ValueController(ValueControlSpec(costs_file=None), costs, scen)
    ns = [Movement("n_0", "out_0", "out", 0.5, 1.0)]
    sn = [Movement("s_0", "out_0", "out", 0.5, 1.0)]
    sig = _Signal("J", ["Gr", "rG"], [ns, sn], [3.0, 3.0], [0.0, 0.0])
    traci = _FakeTraci({"n": 20, "s": 4, "out": 2}, {"n_0": "n", "s_0": "s"})
    queue = {("n_0", "out"): 20.0, ("s_0", "out"): 4.0}
    p = ctl.pressures(traci, sig, queue, {}, {}, now=0.0)
    # 2.5 vehicles served in 5 s on each: 2.5 * (0.1 * 20 - 0.05 * 3) against 2.5 * (0.1 * 4 - 0.05 * 3)
    assert p == pytest.approx([2.5 * (2.0 - 0.15), 2.5 * (0.4 - 0.15)], rel=1e-5)
    # a jammed exit serves nothing, and a phase without vehicles is not worth a green
    assert ctl.pressures(traci, sig, queue, {}, {"out_0": True}, now=0.0) == [None, None]
    assert ctl.pressures(traci, sig, {("n_0", "out"): 20.0}, {}, {}, now=0.0)[1] is None
    # beyond the table the last cost carries on; an unknown edge costs nothing
    assert costs.at(0, 0, 99) == pytest.approx(0.1 * K) and costs.at(0, 0, 0) == 0.0
    assert ctl._cost(0, "elsewhere", 5) == 0.0


def test_the_costs_file_round_trips(tmp_path):
    from dedp_sumo.replay.value_control import MarginalCosts

    c = MarginalCosts(3600.0, 5.0, ("a", "b"), np.arange(24, dtype=np.float32).reshape(2, 2, 6), 0.2)
    c.save(tmp_path / "c.npz")
    d = MarginalCosts.load(tmp_path / "c.npz")
    assert (d.begin_s, d.step_s, d.edges, d.sample_factor) == (3600.0, 5.0, ("a", "b"), 0.2)
    assert np.array_equal(d.cost, c.cost)
    assert [p.name for p in tmp_path.iterdir()] == ["c.npz"]  # written atomically, no temporary left

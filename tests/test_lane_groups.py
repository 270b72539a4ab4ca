"""Lane groups at signals: moves that share an approach's lanes share its saturation flow."""
from __future__ import annotations

import numpy as np
import pytest
import torch

from dedp_sumo.inference.compiled import compile_model, lane_shares
from dedp_sumo.inference.ep import Engine, forward_messages
from dedp_sumo.optim.policies import ControlMap, TablePolicy

from models import shared_lane_model, signal_model

F64 = torch.float64


def test_shared_lanes_split_by_turning_shares():
    m = shared_lane_model()  # a: straight on lanes 0 and 1 (2/3 of a's traffic), right on lane 0
    ev = {(m.locations[e.src].id, m.locations[e.dst].id): i for i, e in enumerate(m.events)}
    share = lane_shares(m)
    # lane 0 splits 2:1, lane 1 is the straight move's: (2/3 + 1) / 2 and (1/3) / 2
    assert share[ev["link:a", "link:c"]] == pytest.approx(5 / 6)
    assert share[ev["link:a", "link:r"]] == pytest.approx(1 / 6)
    assert share[ev["link:b", "link:c"]] == pytest.approx(1.0)
    assert np.all(lane_shares(signal_model()) == 1.0)  # lanes unknown: the link's whole flow


def test_an_approach_discharges_no_more_than_its_green_allows():
    """A queue on a: its two moves together leave at a's capacity times the green share,
    where each move capped by the whole capacity let through more."""
    m = shared_lane_model(n_s=200, n_r=100, n_b=10, steps=30)
    cm = compile_model(m, dtype=F64)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in m.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False)
    tr = forward_messages(eng, TablePolicy(ControlMap(m, cm, ("signals",), 1e9, 1e9, 1e9)))
    g = 30 / 66  # phase 0's share of the cycle
    per_step = g * m.locations[0].flow_capacity_vps * m.time.step_s
    straight, right = (int(cm.position[0]) == cm.src).nonzero().flatten().tolist()[:2]
    total = tr.flows[:, straight] + tr.flows[:, right]
    assert float(total.max()) == pytest.approx(per_step, rel=1e-6)  # saturated: exactly the green's flow
    # while the queue lasts, the two moves leave in their lanes' ratio, 5:1
    ratio = tr.flows[15:, straight] / tr.flows[15:, right]
    assert torch.allclose(ratio, torch.full_like(ratio, 5.0), rtol=1e-3)


def test_sumo_import_reads_the_lanes_of_each_move(tmp_path):
    from conftest import REPO

    from dedp_sumo.commands.import_network import import_network

    m = import_network(REPO / "networks" / "grid" / "grid.sumocfg", tmp_path / "grid.json.gz", step_s=60.0)
    a0b0 = next(i for i, l in enumerate(m.locations) if l.source_id == "A0B0")
    lanes = {m.locations[e.dst].source_id: e.lanes for e in m.events if e.src == a0b0 and e.kind == "move"}
    # netgenerate's 2-lane approaches: right from lane 0, straight from both, left from lane 1
    assert lanes == {"B0bottom1": (0,), "B0C0": (0, 1), "B0B1": (1,)}


@pytest.mark.parametrize("engine", ["torch", "fused"])
def test_free_flowing_vehicles_cross_only_while_it_is_green(engine):
    """Far below capacity, a signalised move sends its green share of what would leave
    at free flow: the vehicles that reach the stop line while it is red wait.  (When the
    green only capped the flow, a step 45% green let every free-flowing vehicle through,
    and the model saw almost no signal delay at the grid's 10 s steps.)"""
    from dedp_sumo.inference.options import EngineOptions

    m = signal_model(n_a=2, n_b=0, steps=12)  # 2 vehicles against 2.3 a step of green capacity
    cm = compile_model(m, dtype=F64)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in m.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False, options=EngineOptions(engine=engine))
    tr = forward_messages(eng, TablePolicy(ControlMap(m, cm, ("signals",), 1e9, 1e9, 1e9)))
    a = int(cm.position[m.location_index()["link:a"]])
    ac, = (cm.src == a).nonzero().flatten().tolist()
    g = 30 / 66  # phase 0's share of the cycle
    want = g * cm.p_ff[a] * tr.mean[:-1, a]
    assert float(tr.flows[:, ac].sum()) > 0.5
    assert torch.allclose(tr.flows[:, ac], want, rtol=1e-9, atol=1e-12)

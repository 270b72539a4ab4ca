"""Road links as chains of cells (model/cells.py): structure, free-flow travel, the oracles."""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch

from dedp_sumo.inference.compiled import compile_model
from dedp_sumo.inference.ep import Engine, forward_messages
from dedp_sumo.model.cells import cell_count, chains, with_cells
from dedp_sumo.model.core import Event
from dedp_sumo.optim.policies import ControlMap, TablePolicy
from dedp_sumo.simulate.dynamics import OpenLoopTable, as_policy
from dedp_sumo.simulate.exact import exact_chain

from models import bottleneck_model, chain_model, link, signal_model

F64 = torch.float64


def pass_of(model, policy="table"):
    cm = compile_model(model, dtype=F64)
    pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long)
    eng = Engine(cm, pos, compile=False)
    cmap = ControlMap(model, cm, ("departures", "routes", "signals"), 1e9, 1e9, 5 * model.time.step_s)
    pol = TablePolicy(cmap) if policy == "table" else OpenLoopTable(cmap, 0.3)
    return cm, eng, pol


def facility_counts(model, cm, tr):
    fac = [i for i, l in enumerate(model.locations) if not l.is_link]
    return {model.locations[i].id: tr.mean[:, int(cm.position[i])].numpy() for i in fac}


def test_cell_count_rounds_whole_steps_and_respects_storage():
    assert cell_count(link("x", length=100, speed=10), 2.0) == 5
    assert cell_count(link("x", length=99.5, speed=10), 2.0) == 5  # 4.975 steps: a whole 5
    assert cell_count(link("x", length=96, speed=10), 2.0) == 4  # 4.8 steps: 4 cells, p = 0.83
    assert cell_count(link("x", length=5, speed=10), 2.0) == 1  # under a step: one cell
    assert cell_count(link("x", length=100, speed=10, storage=3.5), 2.0) == 3  # a cell holds one vehicle at least


def two_links(length_a=10.0, length_b=10.0, steps=40, **kw):
    """origin -> a -> b -> destination with b's only entry from a: one chain of two links."""
    m = chain_model(n_agents=3, steps=steps, step_s=2.0, length=10.0, speed=1.0, **kw)
    lengths = {"link:a": length_a, "link:b": length_b}
    return replace(m, road_cells=True, speed_dev=0.0,
                   locations=tuple(replace(l, length_m=lengths.get(l.id, l.length_m)) for l in m.locations))


def test_speed_deviation_spreads_travel_times_with_fewer_cells():
    long = link("x", length=1260, speed=1, storage=1000)  # 21 steps of 60 s
    assert cell_count(long, 60.0) == 21
    assert cell_count(long, 60.0, speed_dev=0.1) == 17  # 21 / (1 + 21 * 0.01)
    assert cell_count(link("x", length=180, speed=1, storage=1000), 60.0, speed_dev=0.1) == 3


def test_dispersed_cells_keep_the_mean_travel_time():
    """Cells that hold vehicles back spread the arrivals, and keep their mean (linear
    rates: mean field is exact): 10 steps of free flow after the departure step."""
    m = replace(two_links(cap=1000.0, storage=1000.0, steps=120), speed_dev=0.3)
    c = with_cells(m)
    assert c.n_cells < 10
    cm, eng, pol = pass_of(c.model)
    counts = facility_counts(c.model, cm, forward_messages(eng, pol))
    left, arrived = 3.0 - counts["fac:origin@a"], counts["fac:destination@b"]
    t = np.arange(len(arrived))
    mean_trip = (np.diff(arrived) * t[1:]).sum() / arrived[-1] - (np.diff(left) * t[1:]).sum() / left[-1]
    assert arrived[-1] == pytest.approx(left[-1], abs=1e-5) and mean_trip == pytest.approx(10.0, abs=1e-3)
    assert np.count_nonzero(np.diff(arrived) > 1e-3) > 3  # spread over several steps


def test_serial_links_form_one_chain():
    m = two_links()
    assert chains(m) == [[0, 1]]
    sig = signal_model()
    assert sorted(map(len, chains(sig))) == [1, 1, 1]  # a signal between links ends a chain


def test_cells_keep_the_users_indices_and_conserve_storage():
    m = two_links(length_a=10.0, length_b=6.0, cap=7.0, storage=20.0)  # 5 + 3 steps of free flow
    c = with_cells(m)
    cm = c.model
    assert c.n_user == len(m.locations) and len(cm.locations) == len(m.locations) + 6
    assert [l.id for l in cm.locations[:len(m.locations)]] == [l.id for l in m.locations]
    links = [i for i, l in enumerate(cm.locations) if l.is_link]
    assert sum(cm.locations[j].storage_veh for j in links) == pytest.approx(40.0)
    assert all(cm.locations[j].free_flow_time_s == pytest.approx(2.0) for j in links)
    assert all(cm.locations[j].flow_capacity_vps == 7.0 for j in links)
    # the user's events keep their index; the departure enters the first cell, the
    # arrival leaves the last, which is link b's own index
    dep = next(e for e in cm.events if e.kind == "depart")
    arr = next(e for e in cm.events if e.kind == "arrive")
    assert cm.locations[dep.dst].id == "link:a#0" and arr.src == 1
    moves = [e for e in cm.events if e.kind == "move"]
    assert len(moves) == 7 and all(e.diverge == -1 and e.signal == -1 and e.split == 1.0 for e in moves)
    x = np.arange(len(cm.locations), dtype=float)[None]
    summed = c.to_links(x)
    assert summed.shape == (1, len(m.locations)) and summed.sum() == pytest.approx(x.sum())
    assert torch.allclose(c.to_links(torch.as_tensor(x)), torch.as_tensor(summed))


def test_short_serial_links_share_cells():
    """Two links of 1.5 and 2.5 s at 2 s steps: two cells of 2 s, not a step per link;
    the first cell covers a and half of b, so its vehicles count 3/4 to a."""
    m = two_links(length_a=1.5, length_b=2.5)
    c = with_cells(m)
    links = [i for i, l in enumerate(c.model.locations) if l.is_link]
    assert len(links) == 2 and c.model.locations[0].id == "link:a"
    one = np.zeros(len(c.model.locations))
    one[0] = 1.0  # a vehicle in the first cell
    assert np.allclose(c.to_links(one)[:2], [0.75, 0.25])
    # one vehicle on a, two on b, spread by travel time: b's 2.5 s lie 0.5 s in the first cell
    assert np.allclose(c.spread(np.array([1.0, 2.0, 0.0, 0.0])), [1.4, 1.6, 0.0, 0.0])


def test_arrivals_and_departures_end_a_chain():
    """Half the traffic on a arrives at a's end, half goes on to b: a cell's shares are
    fixed, so a and b stay two chains (one cell would send departures onto b straight
    back to the arrival)."""
    base = chain_model(n_agents=4, steps=40, step_s=2.0, length=10.0, speed=1.0)
    fac = [i for i, l in enumerate(base.locations) if not l.is_link]
    m = replace(base, road_cells=True, locations=base.locations + (replace(base.locations[fac[1]], id="fac:mid@a", source_id="a"),),
                events=tuple(replace(e, split=0.5) if e.kind == "move" else e for e in base.events)
                + (Event(0, len(base.locations), "arrive", split=0.5),))
    assert chains(m) == [[0], [1]]
    c = with_cells(m)
    mid = next(e for e in c.model.events if e.dst == len(base.locations))
    assert mid.src == 0 and mid.split == 0.5  # a's own index: the last cell of a
    dep = replace(base, road_cells=True, events=base.events + (Event(fac[0], 1, "depart", split=1.0),))
    assert chains(dep) == [[0], [1]]


def test_a_platoon_crosses_in_its_free_flow_time():
    """Two links of 5 steps each: with cells every vehicle arrives exactly 10 steps after
    it left; a memoryless link spreads the same platoon over tens of steps."""
    m = chain_model(n_agents=3, steps=40, step_s=2.0, length=10.0, speed=1.0, cap=1000.0, storage=1000.0)
    c = with_cells(replace(m, road_cells=True, speed_dev=0.0))
    assert len(c.model.locations) == len(m.locations) + 8
    cm, eng, pol = pass_of(c.model)
    counts = facility_counts(c.model, cm, forward_messages(eng, pol))
    left = 3.0 - counts["fac:origin@a"]
    arrived = counts["fac:destination@b"]
    assert left[1] > 2.99  # the departures at 0 s leave in the first step
    assert np.allclose(arrived[:11], 0.0, atol=1e-12) and np.allclose(arrived[10:], left[:-10], atol=1e-12)
    cm0, eng0, pol0 = pass_of(m)
    spread = facility_counts(m, cm0, forward_messages(eng0, pol0))["fac:destination@b"]
    assert spread[5] > 0.1 and spread[20] < 2.9


@pytest.mark.parametrize("name", ["chain", "bottleneck", "signal"])
def test_cell_model_mean_field_against_exact(name):
    """The oracles run on the same compiled cell model: with linear rates mean field is
    exact.  With spillback and signals, cells that hold one or two vehicles make
    neighbours' counts strongly dependent (a queue moves as a block), which a product of
    marginals misses: measured 0.24 (bottleneck) and 0.31 (signal) of 3 vehicles, against
    0.15 and 0.05 for the same models' memoryless links."""
    if name == "chain":
        m, bound = chain_model(n_agents=3, steps=20, step_s=2.0, length=6.0, speed=1.0, cap=1000.0, storage=1000.0), 1e-10
    elif name == "bottleneck":
        m, bound = bottleneck_model(n_agents=3, steps=20), 0.3
        m = replace(m, locations=tuple(replace(l, length_m=30.0) if l.id == "link:a" else l for l in m.locations))
    else:
        m, bound = signal_model(n_a=2, n_b=1, steps=20, step_s=5.0, cap=0.3), 0.35
        m = replace(m, locations=tuple(replace(l, length_m=100.0, storage_veh=3.0) for l in m.locations))
    c = with_cells(replace(m, road_cells=True, speed_dev=0.0))
    assert len(c.model.locations) > len(m.locations)
    cm, eng, pol = pass_of(c.model, policy="open")
    ex = exact_chain(cm, eng, pol)
    tr = forward_messages(eng, as_policy(pol))
    gap = (tr.mean - ex.mean.detach()).abs().max().item()
    assert gap < bound, gap


def test_spread_shares_a_links_count_over_its_cells():
    m = two_links()
    c = with_cells(m)
    counts = np.arange(len(m.locations), dtype=float) + 1
    per_cell = c.spread(counts)
    assert per_cell.shape == (len(c.model.locations),)
    assert np.allclose(c.to_links(per_cell), counts)
    assert with_cells(replace(m, road_cells=False)).spread(counts) is counts


def test_import_network_marks_the_road_model(tmp_path, capsys):
    from conftest import REPO, run_cli

    from dedp_sumo.model.io import load_model

    st = REPO / "networks" / "synthtown"
    args = ["import-network", st / "network.xml", "--plans", st / "plans.xml", "--sample-factor", "0.2"]
    rc, out, _ = run_cli(args + ["-o", tmp_path / "cells.json.gz"], capsys)
    assert rc == 0 and out.rstrip().endswith("; links as 106 cells")
    m = load_model(tmp_path / "cells.json.gz")
    assert m.road_cells and not m.cell_model and m.summary()["cells"] == 106
    rc, out, _ = run_cli(args + ["--road-model", "memoryless", "-o", tmp_path / "links.json.gz"], capsys)
    assert rc == 0 and "cells" not in out and not load_model(tmp_path / "links.json.gz").road_cells
    with pytest.raises(ValueError, match="with_cells"):
        compile_model(m)
    assert len(with_cells(m).model.locations) == 108


def test_sumo_import_reads_the_vehicles_speed_deviation(tmp_path):
    from conftest import REPO

    from dedp_sumo.commands.import_network import import_network

    grid = REPO / "networks" / "grid"
    trips = [l for l in (grid / "grid.rou.xml").read_text().splitlines() if "<trip " in l][:40]
    half = len(trips) // 2
    body = [t.replace("<trip ", '<trip type="calm" ') for t in trips[:half]] + trips[half:]
    rou = tmp_path / "demand with spaces.rou.xml"
    rou.write_text('<routes>\n  <vType id="calm" speedFactor="normc(1,0.02,0.2,2)"/>\n' + "\n".join(body) + "\n</routes>\n")
    m = import_network(grid / "grid.net.xml", tmp_path / "m.json.gz", routes=[rou], step_s=10.0)
    assert m.speed_dev == pytest.approx((0.02 + 0.1) / 2)  # undeclared: SUMO's passenger default


def test_a_fragment_shorter_than_a_step_passes_its_capacity():
    """An OSM fragment of 0.3 m between two links that trips end on stays its own location and stores
    0.04 vehicles.  It holds what its capacity passes in a step, so 30 vehicles cross it
    within a few steps, as in SUMO, where they overlap it.  (Holding 0.04, it let 0.04
    through a step: an OSM city's model jammed behind every such fragment.)"""
    from dedp_sumo.inference.compiled import link_storage
    from dedp_sumo.model.build import RawMovement, build_model
    from dedp_sumo.model.core import Scoring, TimeGrid
    from models import trips

    links = [link("a", 100, 10, 1.0), link("b", 0.3, 10, 1.0), link("c", 100, 10, 1.0)]
    plans = trips(30, ["a", "b", "c"]) + [replace(p, id=f"ends_on_{r[-1]}") for r in (["a"], ["a", "b"]) for p in trips(1, r)]
    m = build_model(name="fragment", source_format="test", source_files=["f"], links=links,
                    movements=[RawMovement("a", "b"), RawMovement("b", "c")], plans=plans, signals=[],
                    time=TimeGrid(0.0, 5.0, 40), scoring=Scoring())
    m = replace(m, road_cells=True)
    assert [m.locations[i].source_id for ch in chains(m) for i in ch if len(ch) == 1].count("b") == 1
    c = with_cells(m)
    b = next(l for l in c.model.locations if l.id == "link:b")
    assert b.storage_veh < 0.05 and link_storage(b, 5.0) == 5.0
    cm, eng, pol = pass_of(c.model)
    arrived = facility_counts(c.model, cm, forward_messages(eng, pol))["fac:destination@c"]
    assert arrived[20] > 29.0  # through 0.04 a step, 1.6 would have arrived by the end

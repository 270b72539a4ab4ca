"""``dedp_value``: traffic lights switched greedily on the EP value function
(``validate --closed-loop``, for runs that optimized signals).

EP's backward messages are the value function of the policy they evaluate.  Per
road link and time, :func:`dedp_sumo.inference.ep.value_to_go` gives ``V_t(k)``,
what the link's k occupants are expected to collect there from t on under the
optimized (deployed) policy, so ``c_t(k) = V_t(k - 1) - V_t(k)`` is what the k-th
vehicle on the link costs from now on: its own remaining time there and the delay
it adds to the others.

The controller decides as ``max_pressure`` does (:mod:`dedp_sumo.baselines.max_pressure`:
every ``decision_s`` after the minimum green, the scenario's yellow and all-red on a
switch, the spillback and starvation guards), but a movement's pressure is what
serving it is worth in the model: the vehicles it can serve before the next
decision, ``min(queue, saturation flow x decision_s)``, times the value of moving one
of them from its incoming link to its outgoing one, ``c_in(n_in) - c_out(n_out + 1)``
at SUMO's counts.  That is one step of policy iteration on the value of the
optimized plan: greedy in the counts SUMO has, where the plan only knows their
expectation.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dedp_sumo.atomic import atomic_write
from dedp_sumo.replay.max_pressure import MaxPressureController, MaxPressureSpec
from dedp_sumo.errors import ConfigError, ModelFormatError
from dedp_sumo.replay.plan import ReplayPlan, Scenario

POLICY_NAME = "dedp_value"
COSTS_FILE = "marginal_costs.npz"


@dataclass(frozen=True)
class MarginalCosts:
    """``cost[t, i, k - 1]``: what the k-th individual on road link i costs from step t
    on (utils), for k = 1 .. K; beyond K the last difference continues."""

    begin_s: float
    step_s: float
    edges: tuple[str, ...]  # every road link's id in the model
    cost: np.ndarray  # [H + 1, links, K], float32
    sample_factor: float  # model individuals per SUMO vehicle

    def save(self, path: Path) -> None:
        with atomic_write(path, "wb") as fh:
            np.savez_compressed(fh, cost=self.cost, edges=np.array(self.edges, dtype=str), begin_s=self.begin_s,
                                step_s=self.step_s, sample_factor=self.sample_factor)

    @classmethod
    def load(cls, path: Path) -> "MarginalCosts":
        # no pickles: the ids are a unicode array, so a crafted object array is refused
        try:
            with np.load(path, allow_pickle=False) as z:
                return cls(float(z["begin_s"]), float(z["step_s"]), tuple(str(e) for e in z["edges"]), z["cost"],
                           float(z["sample_factor"]))
        except FileNotFoundError:
            raise ModelFormatError(f"{path}: file not found; rerun validate --closed-loop to recompute it") from None
        except Exception as e:  # a refused object array raises ValueError; damage, others
            raise ModelFormatError(f"{path}: not a readable marginal-cost file ({type(e).__name__}); "
                                   "use only files dedp-sumo wrote, or delete it and rerun validate --closed-loop") from None

    def at(self, step: int, link: int, k: float) -> float:
        row = self.cost[min(max(step, 0), len(self.cost) - 1), link]
        k = int(round(k))
        if k <= 0:
            return 0.0
        if k <= len(row):
            return float(row[k - 1])
        return float(row[-1])


def marginal_costs(info) -> MarginalCosts:
    """EP's value function of the run's deployed policy (what ``optimize`` wrote,
    fallbacks included), as marginal costs per road link, step and count."""
    import torch

    from dedp_sumo.inference.ep import ep_messages, forward_messages, value_to_go
    from dedp_sumo.optim.driver import EPOptimizer, saved_config
    from dedp_sumo.rundir import read_policy
    from dedp_sumo.optim.fallback import WithOwnControls, adaptive_signals

    model = info.model
    path = info.output("policy.pt")
    if path is None:
        raise ConfigError(f"{info.run_dir}: no policy.pt; the {POLICY_NAME} controller needs the policy of an optimize run")
    doc = read_policy(path)
    cfg = saved_config(doc["config"])
    opt = EPOptimizer(model, cfg)
    opt.policy.load_state_dict(doc["state_dict"])
    fallen = tuple((info.meta.get("fallback") or {}).get("fallen_back") or ())
    policy = WithOwnControls(opt, fallen) if fallen or adaptive_signals(model) else opt.policy
    eng, obj, cm = opt.engine, opt.objective, opt.cm
    with torch.no_grad():
        betas = ep_messages(eng, policy, obj, cfg.ep_sweeps, tol=cfg.ep_tol) if cfg.inference == "ep" else None
        traj = forward_messages(eng, policy, betas, obj)
        values = value_to_go(eng, policy, traj, obj)
    links = list(model.road_links)
    pos = cm.position[np.asarray(links)]
    width = max((b.size for b in cm.buckets if ((pos >= b.start) & (pos < b.stop)).any()), default=2) - 1
    cost = np.zeros((cm.H + 1, len(links), max(width, 1)), dtype=np.float32)
    for bi, b in enumerate(cm.buckets):
        rows = np.nonzero((pos >= b.start) & (pos < b.stop))[0]
        if not len(rows) or b.size < 2:
            continue
        v = torch.stack([values[t][bi][torch.as_tensor(pos[rows] - b.start)] for t in range(cm.H + 1)]).double()
        c = (v[..., :-1] - v[..., 1:]).cpu().numpy()  # [H+1, rows, S-1]
        # above a link's own support (the bucket pads it) its last difference carries on
        top = b.K[torch.as_tensor(pos[rows] - b.start)].cpu().numpy().astype(int)
        for j, (r, k) in enumerate(zip(rows, top)):
            k = max(int(k), 1)
            cost[:, r, :k] = c[:, j, :k]
            cost[:, r, k:] = c[:, j, k - 1:k]
    # the model's ids; the controller maps them to the scenario's edges (Scenario.id_map)
    edges = tuple(model.locations[i].source_id for i in links)
    return MarginalCosts(model.time.begin_s, model.time.step_s, edges, cost, model.sample_factor)


@dataclass(frozen=True)
class ValueControlSpec:
    """Picklable: the worker builds the controller from the saved costs."""

    costs_file: Path
    decisions: MaxPressureSpec = field(default_factory=MaxPressureSpec)

    def make(self, scenario: Scenario) -> "ValueController":
        return ValueController(self, MarginalCosts.load(self.costs_file), scenario)

    def describe(self) -> str:
        d = self.decisions
        return (f"EP value function of the deployed policy, greedy per traffic light (libsumo): decision every "
                f"{d.decision_s:g} s after {d.min_green_s:g} s of green, the scenario's yellow/all-red, max_pressure's "
                f"spillback and starvation guards")


class ValueController(MaxPressureController):
    def __init__(self, spec: ValueControlSpec, costs: MarginalCosts, scenario: Scenario):
        super().__init__(spec.decisions)
        self.costs = costs
        edge_of = dict(scenario.id_map)
        self.link_of = {edge_of.get(e, e): i for i, e in enumerate(costs.edges)}
        self._edge_of_lane: dict[str, str] = {}
        self._count_at: tuple[float, dict[str, float]] = (-1.0, {})

    def _n(self, traci: Any, edge: str, now: float) -> float:
        """Model individuals on an edge this step."""
        if self._count_at[0] != now:
            self._count_at = (now, {})
        cache = self._count_at[1]
        if edge not in cache:
            cache[edge] = traci.edge.getLastStepVehicleNumber(edge) * self.costs.sample_factor
        return cache[edge]

    def _cost(self, step: int, edge: str, k: float) -> float:
        i = self.link_of.get(edge)
        return 0.0 if i is None else self.costs.at(step, i, k)

    def pressures(self, traci: Any, sig, queue, counts, jammed, now: float) -> list[float | None]:
        c = self.costs
        step = int((now - c.begin_s) // c.step_s)
        f = c.sample_factor
        out: list[float | None] = []
        for ms in sig.movements:
            total, demand = 0.0, False
            for m in ms:
                if jammed.get(m.out_lane, False):
                    continue
                q = queue.get((m.in_lane, m.out_edge), 0.0) * m.share
                if q <= 0:
                    continue
                demand = True
                if m.in_lane not in self._edge_of_lane:
                    self._edge_of_lane[m.in_lane] = traci.lane.getEdgeID(m.in_lane)
                e_in = self._edge_of_lane[m.in_lane]
                gain = self._cost(step, e_in, self._n(traci, e_in, now)) - \
                    self._cost(step, m.out_edge, self._n(traci, m.out_edge, now) + f)
                total += min(q, m.weight * self.spec.decision_s) * gain
            out.append(total if demand else None)
        return out


def applies(info) -> bool:
    """Runs that optimized the timing (green shares or cycles) of signals."""
    return bool({"signals", "cycles"} & set(info.controls)) and bool(info.model.signals)


def prepare(info, scenario: Scenario, work_dir: Path) -> ReplayPlan:
    """The ``dedp_value`` plan: EP's value function of the run's policy, computed once
    here and read by every worker."""
    costs = marginal_costs(info)
    work_dir.mkdir(parents=True, exist_ok=True)
    path = (work_dir / COSTS_FILE).resolve()
    costs.save(path)
    spec = ValueControlSpec(path)
    return ReplayPlan(POLICY_NAME, controller=spec, notes=spec.describe())

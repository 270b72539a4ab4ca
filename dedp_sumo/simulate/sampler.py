"""Monte Carlo: a vectorised discrete-time sampler of the exact DEDP dynamics.

:class:`Sampler` draws one step of the dynamics of :mod:`dedp_sumo.simulate.dynamics`
for a batch of runs at once (torch, seeded with a ``torch.Generator``):

* the leavers per event are multinomial per location, drawn as a chain of
  conditional binomials over the location's events (``torch.binomial``), batched over
  runs and over locations;
* the bound-``K`` resolution (step 5) is done per run where it is needed (rare: only
  a link whose storage is below the population, or a facility that receives more
  individuals than use it, can overflow), choosing the returned arrivals uniformly at
  random (``torch.randperm`` with the same generator).

:meth:`Sampler.step` is the reusable one-step simulator (e.g. for a policy-gradient
baseline; :func:`dedp_sumo.simulate.dynamics.transition_log_prob` gives the
log-likelihood of its ``proposed`` draws).  :func:`sample_trajectories` runs a policy
over the horizon: an open-loop policy (``t -> StepControls``) is called once per step,
a closed-loop one per run with the run's own counts and cumulative departures (or once
with the whole batch, ``batched_policy=True``, when it accepts ``[R, M]`` /
``[R, n_dep]`` and returns batched controls, e.g. :class:`BatchedTablePolicy`).
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, replace

import numpy as np
import torch

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.inference.ep import Engine, Objective, begin_pass
from dedp_sumo.inference.kernel import StepControls, backlog_fraction
from dedp_sumo.simulate.dynamics import event_rates, move_counts, open_loop_of, stack_controls


@dataclass
class StepOutcome:
    x: torch.Tensor  # [R, M] counts after the step
    departed: torch.Tensor  # [R, n_dep] cumulative departures after the step
    events: torch.Tensor  # [R, E] realised events (after the bound-K resolution)
    proposed: torch.Tensor  # [R, E] multinomial draws before the resolution


@dataclass
class SampleResult:
    mean: torch.Tensor  # [H+1, M] Monte Carlo mean counts (flat order)
    std: torch.Tensor  # [H+1, M] per-run standard deviation (not the standard error)
    reward: torch.Tensor  # [R] per-run total (weighted) reward
    departed: torch.Tensor  # [R, n_dep] per-run cumulative departures at the end
    runs: int
    counts: torch.Tensor | None = None  # [R, H+1, M] when kept
    events: torch.Tensor | None = None  # [H, E] mean realised events per step
    resolved: int = 0  # run-steps in which arrivals were sent back (bound K)

    @property
    def se(self) -> torch.Tensor:
        """Standard error of :attr:`mean`."""
        return self.std / math.sqrt(max(self.runs, 1))

    @property
    def value(self) -> float:
        return float(self.reward.mean())

    @property
    def value_se(self) -> float:
        return float(self.reward.std(unbiased=True) / math.sqrt(max(self.runs, 1))) if self.runs > 1 else math.nan


class Sampler:
    """One batched step of the exact dynamics (see the module doc)."""

    def __init__(self, cm: CompiledModel, engine: Engine, generator: torch.Generator | None = None):
        self.cm, self.engine = cm, engine
        self.gen = generator
        self.K = cm.K.to(cm.dtype)
        # events grouped by their rank among their source's events: within one group
        # every source appears once, so a group is one batched binomial draw
        src = cm.src.tolist()
        rank, seen = [], {}
        for v, s in enumerate(src):
            rank.append(seen.get(s, 0))
            seen[s] = rank[-1] + 1
        self.groups = [torch.as_tensor([v for v in range(cm.E) if rank[v] == r], dtype=torch.long, device=cm.device)
                       for r in range(max(rank, default=-1) + 1)]
        self.in_ev = [[v for v in range(cm.E) if int(cm.dst[v]) == j] for j in range(cm.M)]
        self.src_l, self.dst_l, self.K_l = src, cm.dst.tolist(), cm.K.tolist()
        self._src_np, self._dst_np = np.asarray(self.src_l, dtype=np.int64), np.asarray(self.dst_l, dtype=np.int64)
        self._K_np = np.asarray(self.K_l, dtype=np.int64)
        self._in_ev_np = [np.asarray(ev, dtype=np.int64) for ev in self.in_ev]
        #: run-steps that needed the bound-K resolution so far
        self.resolved = 0

    def initial(self, runs: int):
        x = self.cm.x0.round().to(self.cm.dtype)[None, :].repeat(runs, 1)
        d = torch.zeros(runs, self.engine.n_dep, dtype=self.cm.dtype, device=self.cm.device)
        return x, d

    @torch.no_grad()
    def step(self, x: torch.Tensor, departed: torch.Tensor, t: int, controls: StepControls) -> StepOutcome:
        """Draw one step for every run: ``x`` [R, M], ``departed`` [R, n_dep]; ``controls``
        shared ([n]) or per run ([R, n]).  ``t`` is the step index (for the record)."""
        cm = self.cm
        r = event_rates(cm, self.engine.dep_of_loc, x, self.engine.timed(controls, t))
        q = r.q.to(x.dtype)
        R = x.shape[0]
        n = torch.zeros(R, cm.E, dtype=x.dtype, device=x.device)
        remaining = x.clone()
        mass = torch.ones_like(x)
        for v in self.groups:
            s = cm.src[v]
            qv = q[:, v]
            prob = torch.where(mass[:, s] > 0, qv / mass[:, s].clamp(min=1e-30), torch.zeros_like(qv)).clamp(0.0, 1.0)
            draw = torch.binomial(remaining[:, s].contiguous(), prob.contiguous(), generator=self.gen)
            n[:, v] = draw
            remaining[:, s] = remaining[:, s] - draw
            mass[:, s] = (mass[:, s] - qv).clamp(min=0.0)
        proposed = n
        leave, arrive = move_counts(cm, n)
        new = x - leave + arrive
        over = (new > self.K[None, :]).any(1)
        if bool(over.any()):
            n = n.clone()
            for i in torch.nonzero(over).flatten().tolist():
                n[i] = self._resolve(x[i], n[i])
                self.resolved += 1
            leave, arrive = move_counts(cm, n)
            new = x - leave + arrive
        dep = torch.zeros_like(departed).index_add(1, self.engine.dep_events_ctrl, n[:, self.engine.dep_events])
        return StepOutcome(x=new, departed=departed + dep, events=n, proposed=proposed)

    def _resolve(self, x: torch.Tensor, n: torch.Tensor) -> torch.Tensor:
        """Step 5 for one run: send back arrivals uniformly at random until no location
        exceeds its bound (lowest flat index first, as the exact oracle enumerates).

        A heap of the overflowing locations gives the lowest one each round without a
        scan of all M (a city has thousands, a step overflows a few); a returned
        arrival can make its source overflow, which then joins the heap."""
        nl = n.detach().cpu().numpy().astype(np.int64)
        new = x.detach().cpu().numpy().astype(np.int64)
        np.subtract.at(new, self._src_np, nl)
        np.add.at(new, self._dst_np, nl)
        K, src = self._K_np, self._src_np
        heap = np.nonzero(new > K)[0].tolist()  # ascending: already a heap
        while heap:
            j = heapq.heappop(heap)
            e = int(new[j] - K[j])
            if e <= 0:  # a stale entry: resolved since it was pushed
                continue
            evs = self._in_ev_np[j]
            labels = np.repeat(evs, nl[evs])  # one label per arrival, in event order
            pick = torch.randperm(len(labels), generator=self.gen, device=self.gen.device if self.gen is not None else "cpu")[:e].tolist()
            for k in pick:
                v = labels[k]
                nl[v] -= 1
                new[j] -= 1
                s = src[v]
                new[s] += 1
                if new[s] > K[s]:
                    heapq.heappush(heap, int(s))
        return torch.from_numpy(nl).to(dtype=n.dtype, device=n.device)


class BatchedTablePolicy:
    """A :class:`dedp_sumo.optim.policies.TablePolicy` evaluated for a whole batch of
    runs in one call: its splits and green shares do not depend on the state, and its
    departure probability is the backlog fraction ``min(1, (P(t+1) - departed) /
    present)`` per run (the same formula as ``ControlMap.backlog_fraction``, vectorised;
    ``tests/test_monte_carlo.py`` checks it against per-run calls)."""

    batched = True

    def __init__(self, policy):
        self.policy = policy

    def begin_pass(self) -> None:
        begin_pass(self.policy)

    def __call__(self, t: int, x: torch.Tensor, departed: torch.Tensor) -> StepControls:
        c = self.policy.cmap
        shared = self.policy(t, x[0], departed[0])
        return replace(shared, dep_prob=backlog_fraction(c._curve[:, t][None, :], x[:, c.dep_pos], departed))


def _controls_for(policy, ol, t, x, departed, batched: bool) -> StepControls:
    if ol is not None:
        return ol(t)
    if batched:
        return policy(t, x, departed)
    return stack_controls([policy(t, x[i], departed[i]) for i in range(x.shape[0])])


@torch.no_grad()
def sample_trajectories(cm: CompiledModel, engine: Engine, policy, runs: int, seed: int = 0, device=None,
                        objective: Objective | None = None, *, keep: bool = False, open_loop: bool | None = None,
                        batched_policy: bool = False) -> SampleResult:
    """Sample ``runs`` trajectories of the exact dynamics under ``policy``.

    ``policy``: a policy ``(t, x_flat, departed) -> StepControls`` (closed loop, called
    per run with its own state, or once per step with the batch when
    ``batched_policy`` or the policy has a true ``batched`` attribute, as
    :class:`BatchedTablePolicy`) or an open-loop callable ``t -> StepControls``.  ``device``
    defaults to the compiled model's.  ``keep`` stores every run's counts
    ([runs, H+1, M]); otherwise only the mean and standard deviation are accumulated.
    The per-run reward is ``sum_t w_t sum_m reward[m, t] x_m,t`` with the objective's
    weights (the same quantity as ``ep_value``).
    """
    dev = torch.device(device) if device is not None else cm.device
    if dev != cm.device:
        raise ValueError(f"sample_trajectories: the compiled model lives on {cm.device}, not {dev}; compile it there")
    gen = torch.Generator(device=dev)
    gen.manual_seed(seed)
    obj = objective or Objective()
    wt = obj.weights(cm.H, dev, torch.float64)
    reward_w = cm.reward.to(torch.float64)
    ol = open_loop_of(policy, open_loop)
    batched_policy = batched_policy or bool(getattr(policy, "batched", False))
    begin_pass(policy)
    sampler = Sampler(cm, engine, gen)
    x, departed = sampler.initial(runs)
    xs = x.to(torch.float64)
    s1 = [xs.sum(0)]
    s2 = [(xs * xs).sum(0)]
    total = wt[0] * (xs @ reward_w[:, 0])
    kept = [x.clone()] if keep else None
    ev_sum = []
    for t in range(cm.H):
        ctrl = _controls_for(policy, ol, t, x, departed, batched_policy)
        out = sampler.step(x, departed, t, ctrl)
        x, departed = out.x, out.departed
        xs = x.to(torch.float64)
        s1.append(xs.sum(0))
        s2.append((xs * xs).sum(0))
        ev_sum.append(out.events.to(torch.float64).sum(0))
        total = total + wt[t + 1] * (xs @ reward_w[:, t + 1])
        if keep:
            kept.append(x.clone())
    S1, S2 = torch.stack(s1), torch.stack(s2)
    mean = S1 / runs
    var = ((S2 - runs * mean * mean) / max(runs - 1, 1)).clamp(min=0.0)
    return SampleResult(mean=mean, std=var.sqrt(), reward=total, departed=departed, runs=runs,
                        counts=torch.stack(kept, 1) if keep else None,
                        events=torch.stack(ev_sum) / runs if ev_sum else None, resolved=sampler.resolved)

"""Policy evaluation by expectation propagation (paper eqs. 2-3, Algorithm 1).

* :func:`forward_messages` runs the projected kernel forward: alpha_t per location.
  With backward messages (EP) the step t -> t+1 weighs each side of an event by
  beta_{t+1} one count away (:func:`dedp_sumo.inference.kernel.event_tilts`); without
  them (mean field) the neighbours are seen through alpha alone.
* :func:`backward_messages` runs eq. 3 backwards with each location's own projected
  kernel (the one the forward pass used, same views): beta_t = q(t) r~_t + T_t beta_{t+1}, where the reward is rescaled into
  [0, 1] (the duality needs a non-negative reward) and the other components' terms,
  constant in this location's count, are added as in the paper's mixture over (T, m).
* :func:`ep_value` is the objective (finite horizon, or discounted with the length
  prior q(T) = (1 - gamma) gamma^T; with :class:`ActivityScore`, the duration-based
  Charypar-Nagel score of the whole day) as a differentiable torch scalar; its autograd
  gradient is the exact gradient of the EP objective.  Steps are checkpointed in
  chunks so memory stays O(M S H) for the marginals alone.

The per-step core (a schedule's release rule, kernel, flows, the departures and the
objective's running sums) is one function that ``torch.compile`` fuses into a few
kernels for long horizons; tiny models run it eagerly.  Both give the same numbers.
What stays outside is a few list lookups per step: small operations run around the
compiled step (the release rule, the value and duration sums, each with its autograd
node) cost far more in overhead than in arithmetic, so they are inside it.
"""
from __future__ import annotations

import contextlib
import logging
import os
from dataclasses import dataclass, replace
from typing import Callable

import numpy as np
import torch
from torch.utils.checkpoint import checkpoint

from dedp_sumo.inference.compiled import CompiledModel
from dedp_sumo.inference.options import EngineOptions
from dedp_sumo.inference.kernel import (
    StepControls,
    backlog_fraction,
    event_flows,
    event_tilts,
    initial_marginals,
    means,
    propagate,
    propagate_transposed,
    event_index,
)
from dedp_sumo.inference.signal_timing import SignalTiming
from dedp_sumo.model.reward import ActivityTerms

log = logging.getLogger(__name__)

# denormal floats (tails of binomials) make CPU arithmetic much slower; they carry no
# probability worth keeping
torch.set_flush_denormal(True)

#: a policy maps (step index, expected counts [M] in flat order, expected departures so
#: far per departure control) to controls
Policy = Callable[[int, torch.Tensor, torch.Tensor], StepControls]


def performing_score(terms: ActivityTerms, hours: torch.Tensor) -> torch.Tensor:
    """``g(d)`` per facility for mean durations ``d`` in hours: the log utility of
    :func:`dedp_sumo.model.scoring.performing_utility` (linear below t0) plus the
    early-departure penalty below the minimal duration."""
    typ, t0, mind = (torch.as_tensor(a, dtype=hours.dtype, device=hours.device)
                     for a in (terms.typical_h, terms.zero_h, terms.minimal_h))
    d = hours.clamp(min=0.0)
    log_part = terms.performing * typ * torch.log(torch.maximum(d, t0) / t0)
    below = -terms.performing * typ / t0 * (t0 - d).clamp(min=0.0)
    return log_part + below + terms.early_departure * (mind - d).clamp(min=0.0)


class ActivityScore:
    """The duration-based reward (:class:`dedp_sumo.model.reward.ActivityTerms`) on a
    compiled model: per-step travel weights for the step core, and the facilities'
    person-time and lateness accumulated along a pass, scored at the end."""

    def __init__(self, terms: ActivityTerms, cm: CompiledModel):
        f = lambda a: torch.as_tensor(np.asarray(a), dtype=cm.dtype, device=cm.device)
        self.terms = terms
        self.pos = torch.as_tensor(cm.position[terms.facility], dtype=torch.long, device=cm.device)
        self.users, self.open_h, self.late_h, self.window_h = f(terms.users), f(terms.open_h), f(terms.late_h), f(terms.late_window_h)
        has_dep = torch.as_tensor(terms.departure >= 0, device=cm.device)
        self.dep = torch.as_tensor(np.maximum(terms.departure, 0), dtype=torch.long, device=cm.device)
        self.dep_mask = has_dep.to(cm.dtype)
        self.travel = f(terms.travel[cm.order])
        # per time point, one column each through a single unbind (a step's inputs)
        self._columns = list(zip(self.open_h.unbind(1), self.late_h.unbind(1)))

    def start(self) -> tuple[torch.Tensor, torch.Tensor]:
        z = torch.zeros(len(self.pos), dtype=self.users.dtype, device=self.users.device)
        return z, z.clone()

    def columns(self, t: int) -> tuple[torch.Tensor, torch.Tensor]:
        """Time point t's weights of :meth:`accumulate`: hours open, hours late."""
        return self._columns[t]

    def accumulate(self, columns, m: torch.Tensor, departed: torch.Tensor, acc):
        """The running sums after a time point with ``columns`` and counts ``m``."""
        open_h, late_h = columns
        here = m[self.pos]
        pending = self.users - here - departed[self.dep] * self.dep_mask if departed.numel() else self.users - here
        return acc[0] + open_h * here, acc[1] + late_h * pending

    def add(self, t: int, m: torch.Tensor, departed: torch.Tensor, acc):
        """Person-hours performed and person-hours late up to the end of step t."""
        return self.accumulate(self.columns(t), m, departed, acc)

    def total(self, acc) -> torch.Tensor:
        occupied, late = acc
        return (self.users * performing_score(self.terms, occupied / self.users)).sum() + self.terms.late_arrival * late.sum()

    def message_reward(self, mean: torch.Tensor) -> torch.Tensor:
        """[M, H+1] per-individual weights linearised at a trajectory's counts: the
        travel weights, plus at each facility the slope of its score in person-time
        inside the opening hours, and the late-arrival bonus inside its window."""
        occupied = (self.open_h * mean[:, self.pos].T).sum(1)
        d = (occupied / self.users).detach().requires_grad_()
        with torch.enable_grad():
            slope, = torch.autograd.grad(performing_score(self.terms, d).sum(), d)
        w = self.travel.clone()
        w[self.pos] += slope[:, None] * self.open_h - self.terms.late_arrival * self.window_h
        return w


@dataclass
class Objective:
    """``finite``: sum of rewards over the horizon; ``discounted``: sum gamma^t r_t
    (the length prior q(T) proportional to gamma^T).  ``activity``, when given,
    replaces the linear activity rewards by the duration-based score."""

    kind: str = "finite"
    gamma: float = 1.0
    activity: ActivityScore | None = None

    def weights(self, H: int, device, dtype) -> torch.Tensor:
        t = torch.arange(H + 1, device=device, dtype=dtype)
        if self.kind == "discounted":
            return self.gamma ** t
        return torch.ones_like(t)

    def step_reward(self, cm: CompiledModel) -> torch.Tensor:
        """[M, H+1] the per-individual weights the step core sums each step."""
        return cm.reward if self.activity is None else self.activity.travel

    def step_weights(self, cm: CompiledModel) -> list[torch.Tensor]:
        """Per time point, the [M] weights whose sum with the counts is that time
        point's term of the objective (``step_reward`` weighted in time)."""
        return list((self.step_reward(cm) * self.weights(cm.H, cm.device, cm.dtype)[None, :]).unbind(1))

    def message_reward(self, cm: CompiledModel, mean: torch.Tensor) -> torch.Tensor:
        return cm.reward if self.activity is None else self.activity.message_reward(mean)


def _want_compile(cm: CompiledModel, options: EngineOptions) -> bool:
    if options.compile is not None:
        return options.compile
    # a compiled step is far cheaper per kernel entry than an eager one, but inductor
    # compiles every support bucket's kernels once; so compiling pays once the eager
    # work outweighs that compile time: above COMPILE_WORK_PER_BUCKET entry-steps per
    # bucket, and EngineOptions.compile_work in all.  The unit-test models stay below
    # and run eagerly
    work = cm.kernel_entries * cm.H
    return work > max(options.compile_work, COMPILE_WORK_PER_BUCKET * len(cm.buckets))


#: kernel entries x steps per support bucket above which the step core is compiled
#: (see _want_compile; in all: EngineOptions.compile_work)
COMPILE_WORK_PER_BUCKET = 1e6


class Engine:
    """Shared machinery for one compiled model: index tables and the step core."""

    def __init__(self, cm: CompiledModel, dep_facility_positions: torch.Tensor, compile: bool | None = None,
                 timing: SignalTiming | None = None, options: EngineOptions | None = None):
        """``compile`` overrides ``options.compile`` (default: the environment's, see
        :class:`~dedp_sumo.inference.options.EngineOptions`)."""
        self.cm = cm
        options = options or EngineOptions.from_env()
        self.options = options if compile is None else replace(options, compile=compile)
        #: with a SignalTiming, green shares of the cycle become each step's own green
        self.timing = timing
        self.n_dep = len(dep_facility_positions)
        self.dep_pos = dep_facility_positions
        dep_ev = torch.nonzero(cm.departure >= 0).flatten()
        self.dep_events, self.dep_events_ctrl = dep_ev, cm.departure[dep_ev]
        dep_of_loc = torch.full((cm.M,), -1, dtype=torch.long, device=cm.device)
        dep_of_loc[dep_facility_positions] = torch.arange(len(dep_facility_positions), device=cm.device)
        self.dep_of_loc = torch.where(dep_of_loc < 0, torch.full_like(dep_of_loc, len(dep_facility_positions)), dep_of_loc)
        self.index = event_index(cm)
        #: the forward passes run so far, per implementation, and per reason the passes
        #: that ran on torch although the option is "fused" (run.json's engine record)
        self.passes = {"fused": 0, "torch": 0}
        self.torch_because: dict[str, int] = {}
        if self.options.engine == "fused" and cm.device.type == "cpu":
            from dedp_sumo.inference.fused import kernels

            kernels(self.options.kernels)  # chosen now: a fallback's notice comes before any progress bar
        per_step = cm.kernel_entries
        if cm.device.type == "cpu" and per_step < 2e6 and "OMP_NUM_THREADS" not in os.environ:
            # small tensors: intra-op threads cost more in synchronisation than they
            # gain, and oversubscribe a shared machine badly
            torch.set_num_threads(1)
        # two compiled graphs: the step core (every forward pass, see core()) and the
        # backward step of eq. 3
        self._compiled = _want_compile(cm, self.options)
        self._in_settings = False
        self._unit_betas = None
        # wrapped with torch.compile at the first torch pass: importing dynamo costs
        # seconds, which a run whose passes are all fused need not pay
        self._fns = {"core": self._core_eager, "back": self._back_eager}
        self._wrapped: set[str] = set()

    @property
    def compiled(self) -> bool:
        return self._compiled

    def ran(self) -> dict:
        """What ran: the forward passes per implementation, and why those that the
        option "fused" would take ran on torch (reason: passes); the fused passes'
        kernels ("native" or "numba") where any ran."""
        out = {"passes": dict(self.passes), "torch_because": dict(sorted(self.torch_because.items()))}
        fe = getattr(self, "_fused", None)
        if fe is not None:
            out["kernels"] = fe.kind
        return out

    def departed(self, flows: torch.Tensor) -> torch.Tensor:
        """Expected departures per departure control in one step."""
        z = torch.zeros(self.n_dep, dtype=flows.dtype, device=flows.device)
        return z.index_add(0, self.dep_events_ctrl, flows[self.dep_events])

    def step(self, alphas, tilts, ctrl: StepControls):
        flows, leave = event_flows(self.cm, alphas, ctrl, self.dep_of_loc, self.index, tilts)
        return propagate(self.cm, alphas, flows, leave), flows

    def _released(self, alphas: tuple, dep_prob, planned, departed) -> torch.Tensor:
        """The step's departure probabilities: given, or by the release rule from the
        planned curve (inside the compiled step, so a schedule costs no per-step ops)."""
        return dep_prob if dep_prob is not None else backlog_fraction(planned, means(self.cm, list(alphas))[self.dep_pos], departed)

    def _core_eager(self, alphas: tuple, betas: tuple | None, dep_prob, planned, split, green, departed, value, w,
                    act, act_columns, acc: tuple):
        tilts = None if betas is None else event_tilts(self.cm, list(alphas), list(betas))
        dep_prob = self._released(alphas, dep_prob, planned, departed)
        new, flows = self.step(list(alphas), tilts, StepControls(dep_prob, split, green))
        m = means(self.cm, new)
        departed = departed + self.departed(flows)
        if act is not None:
            acc = act.accumulate(act_columns, m, departed, acc)
        return tuple(new), flows, departed, m, value + (w * m).sum(), tuple(acc)

    def _back_eager(self, alphas: tuple, views: tuple | None, dep_prob, planned, split, green, departed, beta_next: tuple):
        dep_prob = self._released(alphas, dep_prob, planned, departed)
        tilts = None if views is None else event_tilts(self.cm, list(alphas), list(views))
        flows, leave = event_flows(self.cm, list(alphas), StepControls(dep_prob, split, green), self.dep_of_loc, self.index, tilts)
        return tuple(propagate_transposed(self.cm, list(alphas), flows, leave, list(beta_next)))

    @contextlib.contextmanager
    def settings(self):
        """The compiler settings of this engine's graphs (:func:`_recompute_in_graph`),
        entered once around a whole pass: patching them per step would cost a visible
        share of a small model's step, and they only matter when a graph compiles
        (the forward at its first call, the backward at its first ``backward()``)."""
        if not self._compiled or self._in_settings:
            yield
            return
        self._in_settings = True
        try:
            with _recompute_in_graph(self.options.activation_budget):
                yield
        finally:
            self._in_settings = False

    def _call(self, name: str, *args):
        if self._compiled:
            if name not in self._wrapped:
                self._fns[name] = torch.compile(self._fns[name], dynamic=False)
                self._wrapped.add(name)
            try:
                with self.settings():
                    return self._fns[name](*args)
            except Exception as e:  # no C compiler / unsupported backend: same maths, eagerly
                log.warning("torch.compile failed (%s); running eagerly", type(e).__name__)
                self._compiled = False
                self._fns = {"core": self._core_eager, "back": self._back_eager}
        return self._fns[name](*args)

    def timed(self, ctrl: StepControls, t: int | None) -> StepControls:
        """``ctrl`` with each phase's green as step t sees it (see SignalTiming)."""
        if self.timing is None or t is None:
            return ctrl
        return StepControls(ctrl.dep_prob, ctrl.split, self.timing.green_at(ctrl.green, t, ctrl.cycle_scale, ctrl.offset_shift),
                            planned=ctrl.planned)

    def core(self, alphas, betas, ctrl: StepControls, departed, value, w, t: int | None = None,
             act: "ActivityScore | None" = None, acc: tuple = ()):
        """One step forward from the marginals ``alphas`` with ``departed`` departures
        so far and the objective's running ``value`` (and the activity score's running
        sums ``acc``): (new alphas, flows, departures so far, means, value, acc) after
        it; ``w`` weighs the new counts into the value."""
        ctrl = self.timed(ctrl, t)
        act_columns = act.columns(t + 1) if act is not None else ()
        scheduled = ctrl.dep_prob is None
        floats = [*alphas, ctrl.planned if scheduled else ctrl.dep_prob, ctrl.split, ctrl.green, departed, value, *acc]
        args = lambda floats, betas: self._core_args(floats, len(alphas), betas, scheduled, w, act, act_columns)
        if not self._compiled:
            return self._call("core", *args(floats, betas))
        if betas is None:
            # mean field is EP with beta = 1 (every event weight 1 / sum alpha: 1 to
            # rounding); sharing the EP graph saves compiling a mean-field one for an EP
            # run, whose first sweep is mean field
            betas = self.unit_betas()
        # one compiled graph serves the no-grad sweeps of a message refresh and the
        # differentiable objective: dynamo keys graphs on grad mode and on every input's
        # requires_grad, and a second (inference) graph would add its own compile time
        # to the cold first epoch.  So every float input the objective may differentiate
        # enters with requires_grad, and no-grad callers drop the graph
        # contiguous, because dynamo specialises a graph on its inputs' strides: a table's
        # column views and a fallback's own controls (one vector) would compile twice
        floats = [x.contiguous() for x in floats]
        if not torch.is_grad_enabled():
            with torch.enable_grad():
                out = self._call("core", *args([x.detach().requires_grad_() for x in floats], betas))
            return tuple(x.detach() for x in out[0]), *(x.detach() for x in out[1:5]), tuple(x.detach() for x in out[5])
        return self._call("core", *args([x if x.requires_grad else x.detach().requires_grad_() for x in floats], betas))

    def unit_betas(self) -> tuple:
        if self._unit_betas is None:
            self._unit_betas = tuple(torch.ones(b.stop - b.start, b.size, dtype=self.cm.dtype, device=self.cm.device)
                                     for b in self.cm.buckets)
        return self._unit_betas

    @staticmethod
    def _core_args(floats, n: int, betas, scheduled: bool, w, act, act_columns):
        """``_core_eager``'s arguments from the float inputs (alphas, departures as a
        rate or a schedule, split, green, departures so far, value, the activity sums)."""
        alphas, (dep, split, green, departed, value), acc = floats[:n], floats[n:n + 5], floats[n + 5:]
        return (tuple(alphas), None if betas is None else tuple(betas), None if scheduled else dep, dep if scheduled else None,
                split, green, departed, value, w, act, act_columns, tuple(acc))

    def back(self, alphas, ctrl: StepControls, beta_next, t: int | None = None, departed: torch.Tensor | None = None,
             views=None):
        """One step of eq. 3 without the reward term: each location's kernel applied to
        beta_{t+1} (``departed``: the departures so far, which a schedule's release rule
        reads; ``views``: the backward messages the forward step weighed its events
        with, None in mean field)."""
        ctrl = self.timed(ctrl, t)
        planned = None if ctrl.dep_prob is not None else ctrl.planned.contiguous()
        dep_prob = None if planned is not None else ctrl.dep_prob.contiguous()
        if views is None and self._compiled:
            views = self.unit_betas()  # one graph for both (see core)
        return self._call("back", tuple(alphas), None if views is None else tuple(views), dep_prob, planned,
                          ctrl.split.contiguous(), ctrl.green.contiguous(),
                          departed.contiguous() if planned is not None else None, tuple(beta_next))


def _memory_budget_available() -> bool:
    cfg = getattr(getattr(torch, "_functorch", None), "config", None)
    return cfg is not None and hasattr(cfg, "activation_memory_budget")


def _recompute_in_graph(activation_budget: float):
    """Let the compiled graph's backward recompute the [n, S, S] kernel matrices from
    the step's inputs instead of saving them: fused recomputation is cheap, and it
    keeps the saved state of a whole horizon at O(M S) per step, which replaces the
    (much slower) Python-level checkpointing."""
    stack = contextlib.ExitStack()
    if _memory_budget_available():
        stack.enter_context(torch._functorch.config.patch(activation_memory_budget=activation_budget))
    stack.enter_context(_no_wrapper_asserts())
    return stack


def _no_wrapper_asserts():
    """Compile without inductor's per-call size/stride/alignment asserts on every
    buffer: dynamo's guards already pin the (static) shapes, and this step's graphs
    have hundreds of buffers, whose asserts every call pays for."""
    cfg = getattr(getattr(torch, "_inductor", None), "config", None)
    keys = {k: False for k in ("size_asserts", "alignment_asserts") if cfg is not None and hasattr(cfg, k)}
    return cfg.patch(**keys) if keys else contextlib.nullcontext()


def begin_pass(policy) -> None:
    """Let a policy precompute what it shares across steps (e.g. departure curves)."""
    fn = getattr(policy, "begin_pass", None)
    if fn is not None:
        fn()


def _fused(engine: Engine, policy: Policy, betas):
    """The fused engine and the policy's schedule when this forward pass runs fused
    (see :func:`dedp_sumo.inference.fused.plan`), else None: the torch path.  The
    pass is counted in ``engine.passes``, and why a pass the option "fused" would take
    ran on torch in ``engine.torch_because``."""
    p = None
    if engine.options.engine == "fused":
        from dedp_sumo.inference.fused import plan

        p = plan(engine, policy, betas)
    if isinstance(p, tuple):
        engine.passes["fused"] += 1
        return p
    engine.passes["torch"] += 1
    if p is not None:
        engine.torch_because[p] = engine.torch_because.get(p, 0) + 1
    return None


def _fused_value(cm: CompiledModel, objective: "Objective", mean: torch.Tensor, departed: torch.Tensor) -> torch.Tensor:
    """The objective from a whole pass's means [H+1, M] and departures [H+1, D]: what
    the step core sums step by step (and the activity score's sums, linear in them)."""
    w = objective.step_reward(cm) * objective.weights(cm.H, cm.device, cm.dtype)[None, :]  # [M, H+1]
    value = (w.T * mean).sum()
    act = objective.activity
    if act is not None:
        here = mean[1:, act.pos]  # time points 1..H, as the step core adds them
        pending = act.users - here
        if departed.numel():
            pending = pending - departed[1:, act.dep] * act.dep_mask
        value = value + act.total(((act.open_h[:, 1:].T * here).sum(0), (act.late_h[:, 1:].T * pending).sum(0)))
    return value


@dataclass
class Trajectory:
    alphas: list[list[torch.Tensor]]  # [H+1] x buckets x [n, S]
    mean: torch.Tensor  # [H+1, M] expected counts (flat order)
    flows: torch.Tensor  # [H, E] expected events per step
    departed: torch.Tensor  # [H+1, n_departures] cumulative expected departures
    value: float
    #: the backward messages the pass weighed its events with (None: mean field)
    betas: list | None = None


def step_controls(policy: Policy, t: int, mean: torch.Tensor, departed: torch.Tensor) -> StepControls:
    """The policy's controls at step t: as a schedule where the policy can give them
    without the state (``step_controls(t)``: the engine's step applies the release
    rule), else from the expected counts and departures so far."""
    fn = getattr(policy, "step_controls", None)
    ctrl = fn(t) if fn is not None else None
    return ctrl if ctrl is not None else policy(t, mean, departed)


def _advance(engine: Engine, policy: Policy, betas, weights, act, t: int, alphas, m, departed, value, acc):
    """Step t of a forward pass: (alphas, flows, means, departures so far, the
    objective's running value, the activity score's running sums) after it."""
    ctrl = step_controls(policy, t, m, departed)
    # step t -> t+1 weighs its events by beta_{t+1} (ep-notes section 2)
    alphas, flows, departed, m, value, acc = engine.core(alphas, betas[t + 1] if betas is not None else None, ctrl, departed,
                                                         value, weights[t + 1], t, act, acc)
    return alphas, flows, m, departed, value, acc


@torch.no_grad()
def forward_messages(engine: Engine, policy: Policy, betas=None, objective: Objective | None = None) -> Trajectory:
    """Forward pass (eq. 2), recording every alpha_t; ``betas`` switches on EP."""
    cm = engine.cm
    objective = objective or Objective()
    weights, act = objective.step_weights(cm), objective.activity
    begin_pass(policy)
    fused = _fused(engine, policy, betas)
    if fused is not None:
        fe, sched = fused
        mean, departed, flows, alphas = fe.run(*sched)
        value = _fused_value(cm, objective, mean, departed)
        return Trajectory(fe.alphas_per_bucket(alphas.numpy()), mean, flows, departed, float(value), None)
    alphas = initial_marginals(cm)
    m = means(cm, alphas)
    departed = torch.zeros(engine.n_dep, dtype=cm.dtype, device=cm.device)
    hist, mean_hist, flow_hist, dep_hist = [alphas], [m], [], [departed]
    value = (weights[0] * m).sum()
    acc = act.start() if act else ()
    with engine.settings():
        for t in range(cm.H):
            alphas, flows, m, departed, value, acc = _advance(engine, policy, betas, weights, act, t, alphas, m, departed, value, acc)
            hist.append(list(alphas))
            mean_hist.append(m)
            flow_hist.append(flows)
            dep_hist.append(departed)
    if act:
        value = value + act.total(acc)
    flows = torch.stack(flow_hist) if flow_hist else torch.zeros(0, cm.E, dtype=cm.dtype, device=cm.device)
    return Trajectory(hist, torch.stack(mean_hist), flows, torch.stack(dep_hist), float(value), betas)


@torch.no_grad()
def backward_messages(engine: Engine, policy: Policy, traj: Trajectory, objective: Objective | None = None) -> list[list[torch.Tensor]]:
    """Backward messages (eq. 3) per location, with the trajectory's own kernels."""
    cm = engine.cm
    objective = objective or Objective()
    wt = objective.weights(cm.H, cm.device, cm.dtype)
    reward = objective.message_reward(cm, traj.mean)
    # rescale rewards into [0, 1] per individual (policy-invariant: population is conserved)
    lo, hi = float(reward.min()), float(reward.max())
    span = hi - lo if hi > lo else 1.0
    q_t = wt / wt.sum()

    def rtilde(t, b):
        k = torch.arange(b.size, device=cm.device, dtype=cm.dtype)
        return q_t[t] * (reward[b.start:b.stop, t][:, None] - lo) / span * k[None, :]

    betas = _own_recursion(engine, policy, traj, rtilde)
    # add the other components' (count-independent) share of the mixture
    out = []
    for t in range(cm.H + 1):
        exp_own = torch.cat([(a * bt).sum(-1) for a, bt in zip(traj.alphas[t], betas[t])])
        total = exp_own.sum()
        out.append([bt + (total - exp_own[b.start:b.stop])[:, None] + 1e-12 for b, bt in zip(cm.buckets, betas[t])])
    return out


#: EP sweeps stop when no normalised backward message moves more than this
EP_TOL = 1e-6
#: and after this many sweeps whatever the change (a cycle never settles)
EP_MAX_SWEEPS = 50


def message_change(old, new) -> float:
    """Largest change between two sets of backward messages, each normalised by its
    largest entry per location and time (the scale the event weights see)."""
    if old is None:
        return float("inf")
    worst = 0.0
    for bo, bn in zip(old, new):
        for x, y in zip(bo, bn):
            nx = x / x.amax(-1, keepdim=True).clamp(min=1e-30)
            ny = y / y.amax(-1, keepdim=True).clamp(min=1e-30)
            worst = max(worst, float((nx - ny).abs().max()))
    return worst


@dataclass
class EPMessages:
    betas: list
    sweeps: int  # forward-backward sweeps run
    change: float  # the last sweep's message_change
    converged: bool


def ep_messages(engine: Engine, policy: Policy, objective: Objective | None = None, sweeps: int | None = None,
                tol: float = EP_TOL, max_sweeps: int = EP_MAX_SWEEPS, info: bool = False):
    """Algorithm 1's inner loop: forward-backward sweeps from mean field until the
    backward messages change less than ``tol`` (``sweeps``: exactly that many
    instead); the backward messages of the last (with ``info``: an EPMessages)."""
    betas, change, n = None, float("inf"), 0
    limit = sweeps if sweeps is not None else max_sweeps
    while n < max(1, limit):
        traj = forward_messages(engine, policy, betas, objective)
        new = backward_messages(engine, policy, traj, objective)
        change = message_change(betas, new)
        betas, n = new, n + 1
        if sweeps is None and change < tol:
            break
    res = EPMessages(betas, n, change, change < tol)
    return res if info else betas


def _own_recursion(engine: Engine, policy: Policy, traj: Trajectory, own) -> list[list[torch.Tensor]]:
    """Eq. 3's recursion per location, ``beta_t = own(t) + T_t beta_{t+1}``, with each
    location's own projected kernel of the trajectory (``own(t, bucket)``: [n, S])."""
    cm = engine.cm
    begin_pass(policy)
    betas: list = [None] * (cm.H + 1)
    betas[cm.H] = [own(cm.H, b) for b in cm.buckets]
    with engine.settings():
        for t in range(cm.H - 1, -1, -1):
            ctrl = step_controls(policy, t, traj.mean[t], traj.departed[t])
            views = traj.betas[t + 1] if traj.betas is not None else None
            nxt = engine.back(traj.alphas[t], ctrl, betas[t + 1], t, traj.departed[t], views)
            betas[t] = [own(t, b) + n for b, n in zip(cm.buckets, nxt)]
    return betas


@torch.no_grad()
def value_to_go(engine: Engine, policy: Policy, traj: Trajectory, objective: Objective | None = None) -> list[list[torch.Tensor]]:
    """Per time, location and own count k: the reward (utils, weighted as the
    objective weights it) that the k individuals there are expected to collect at
    that location from t on, under the trajectory's projected kernels.  That is the
    backward messages' own part, before their rescaling into [0, 1] and the
    mixture's constant terms, which would round the differences between counts
    away in float32; ``V_t(k - 1) - V_t(k)`` is what the k-th individual there costs
    (:mod:`dedp_sumo.replay.value_control`)."""
    cm = engine.cm
    objective = objective or Objective()
    wt = objective.weights(cm.H, cm.device, cm.dtype)
    reward = objective.message_reward(cm, traj.mean)

    def own(t, b):
        k = torch.arange(b.size, device=cm.device, dtype=cm.dtype)
        return wt[t] * reward[b.start:b.stop, t][:, None] * k[None, :]

    return _own_recursion(engine, policy, traj, own)


def ep_value(engine: Engine, policy: Policy, betas=None, objective: Objective | None = None, chunk: int = 60) -> torch.Tensor:
    """The objective as a differentiable scalar (checkpointed every ``chunk`` steps)."""
    cm = engine.cm
    objective = objective or Objective()
    weights, act = objective.step_weights(cm), objective.activity
    begin_pass(policy)
    fused = _fused(engine, policy, betas)
    if fused is not None:
        fe, sched = fused
        mean, departed, _, _ = fe.run(*sched)
        return _fused_value(cm, objective, mean, departed)
    # leaves that require grad keep every chunk on the same compiled graph
    alphas = [a.requires_grad_(torch.is_grad_enabled()) for a in initial_marginals(cm)]
    value = (weights[0] * means(cm, alphas)).sum()
    # the activity score's running sums travel with the chunks (empty without one)
    acc = act.start() if act else ()

    def run(t0: int, t1: int, departed, n_acc: int, *flat):
        acc, al = tuple(flat[:n_acc]), tuple(flat[n_acc:])
        m = means(cm, list(al))
        v = torch.zeros((), dtype=cm.dtype, device=cm.device)
        with engine.settings():
            for t in range(t0, t1):
                al, _, m, departed, v, acc = _advance(engine, policy, betas, weights, act, t, al, m, departed, v, acc)
        return (v, departed, *acc, *al)

    departed = torch.zeros(engine.n_dep, dtype=cm.dtype, device=cm.device)
    # small problems keep the whole graph: recomputing costs more than the memory saved
    keep = cm.kernel_entries * cm.H < engine.options.keep_graph_work
    keep = keep or (engine.compiled and _memory_budget_available())
    n_acc = len(acc)
    for t0 in range(0, cm.H, chunk):
        t1 = min(cm.H, t0 + chunk)
        if torch.is_grad_enabled() and not keep:
            res = checkpoint(run, t0, t1, departed, n_acc, *acc, *alphas, use_reentrant=False)
        else:
            res = run(t0, t1, departed, n_acc, *acc, *alphas)
        value = value + res[0]
        departed = res[1]
        acc = tuple(res[2:2 + n_acc])
        alphas = list(res[2 + n_acc:])
    if act:
        value = value + act.total(acc)
    return value

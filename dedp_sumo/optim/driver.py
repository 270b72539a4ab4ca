"""The EP optimizer (Algorithm 1): evaluate the policy, improve it, repeat.

The pieces are separate objects that this small driver composes, as in Pyro's
``infer``: the compiled model (:mod:`dedp_sumo.inference.compiled`), the policy
(:mod:`dedp_sumo.optim.policies`), the objective and messages
(:mod:`dedp_sumo.inference.ep`), and a torch optimizer.

Policy improvement:

* ``adam`` (default): gradient ascent on the EP objective; the gradient is the exact
  derivative of the EP value (autograd through the checkpointed forward pass).
* ``em``: the EM re-estimate ``c_EM = E_q[N] / E_q[G]`` of each controlled rate, in its
  preconditioned-gradient form ``theta += lambda * grad log U / E_q[G]`` over-relaxed
  by ``lambda`` (ep-notes section 3), applied to every parameter.

The reward (:func:`resolve_reward`): the duration-based Charypar-Nagel score where the
model has activity plans, else the paper's linear reward.
"""
from __future__ import annotations

import math
import random
import time
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np
import torch

from dedp_sumo.errors import ConfigError
from dedp_sumo.inference.compiled import CompiledModel, compile_model
from dedp_sumo.inference.ep import ActivityScore, Engine, Objective, Trajectory, ep_messages, ep_value, forward_messages
from dedp_sumo.inference.options import EngineOptions
from dedp_sumo.inference.signal_timing import STARTUP_LOST_S, SignalTiming
from dedp_sumo.model.cells import with_cells
from dedp_sumo.model.core import Model
from dedp_sumo.model.reward import activity_terms
from dedp_sumo.optim.coordination import Progression
from dedp_sumo.optim.policies import CONTROLS, CYCLES, OFFSET_PARAM_S, ControlMap, NNPolicy, TablePolicy


#: what the optimizer maximises (``--reward``)
REWARDS = ("linear", "durations")
#: how a step sees a signal (``--signal-timing``; "auto": :func:`resolve_signal_timing`)
SIGNAL_TIMINGS = ("auto", "share", "cycle")


@dataclass(frozen=True)
class OptimizeConfig:
    controls: tuple[str, ...] = CONTROLS
    policy: str = "table"  # "table" | "nn"
    epochs: int | None = None  # None: until converged, at most max_epochs
    max_epochs: int = 200
    seed: int = 0
    device: str = "cpu"
    method: str = "adam"  # "adam" | "em"
    #: Adam step on the table logits: of the steps tried, the largest converged in the
    #: fewest epochs to the best value (docs/figures.md)
    lr: float = 1.0
    em_relaxation: float = 2.0  # the paper used 5 (SynthTown) and 2 (Berlin)
    #: "meanfield" | "ep" (views reweighted by the backward messages); mean field is the
    #: default since EP's value and marginals measured less accurate (docs/ep.md)
    inference: str = "meanfield"
    ep_refresh: int = 10  # epochs between backward-message refreshes
    #: forward-backward sweeps per refresh (Algorithm 1's inner loop): None runs them
    #: until no backward message moves more than ep_tol (inference.ep.ep_messages)
    ep_sweeps: int | None = None
    ep_tol: float = 1e-6
    objective: str = "finite"
    gamma: float = 1.0
    #: "linear" (presence in activity windows, the paper's reward) or "durations"
    #: (Charypar-Nagel's score of mean activity durations, model.reward.ActivityTerms);
    #: None: durations where the model has activity plans and the method is Adam on
    #: the finite objective, else linear (:func:`resolve_reward`)
    reward: str | None = None
    route_interval_s: float = 900.0
    signal_interval_s: float = 900.0
    #: "share": a movement gets its phase's green share of every step (fluid average);
    #: "cycle": the share of each step its phase is green as the program runs
    #: (inference/signal_timing.py); "auto": :func:`resolve_signal_timing`
    signal_timing: str = "auto"
    #: seconds at the start of every green that discharge no queue, under cycle timing
    #: (inference/signal_timing.py: measured in SUMO)
    lost_time_s: float = STARTUP_LOST_S
    departure_interval_s: float | None = None
    #: converged: the value gained less than ``converge_tol`` (relative) over the last
    #: ``converge_window`` epochs, each epoch's gain valued under one set of messages
    #: (EPOptimizer.gains).  Five epochs at 5e-4 is the same gain per epoch as ten at
    #: 1e-3
    converge_window: int = 5
    converge_tol: float = 5e-4
    #: ... and the window's gain is at most this share of the gain since epoch 0: slow,
    #: steady progress (as the EM step makes from the start) is no convergence
    converge_share: float = 0.05

    def validate(self) -> None:
        bad = [c for c in self.controls if c not in CONTROLS + (CYCLES,)]
        if bad:
            raise ConfigError(f"--controls: unknown control(s) {', '.join(bad)}; choose from {', '.join(CONTROLS + (CYCLES,))}")
        if CYCLES in self.controls and self.signal_timing == "share":
            raise ConfigError("--controls cycles: the fluid green share sees no cycle or offset; add --signal-timing cycle")
        if CYCLES in self.controls and self.policy != "table":
            raise ConfigError("--controls cycles: a cycle plan is one table for the whole horizon; use --policy table")
        if self.policy not in ("table", "nn"):
            raise ConfigError(f"--policy {self.policy}: choose table or nn")
        if self.method not in ("adam", "em"):
            raise ConfigError(f"--method {self.method}: choose adam or em")
        if self.inference not in ("ep", "meanfield"):
            raise ConfigError(f"--inference {self.inference}: choose ep or meanfield")
        if self.signal_timing not in SIGNAL_TIMINGS:
            raise ConfigError(f"--signal-timing {self.signal_timing}: choose {' or '.join(SIGNAL_TIMINGS)}")
        if not (math.isfinite(self.lost_time_s) and self.lost_time_s >= 0):
            raise ConfigError(f"--lost-time {self.lost_time_s:g}: give a non-negative number of seconds")
        if self.reward is not None and self.reward not in REWARDS:
            raise ConfigError(f"--reward {self.reward}: choose {' or '.join(REWARDS)}")
        if self.reward == "durations" and self.objective != "finite":
            raise ConfigError("--reward durations scores a whole day's activity durations; use --objective finite")
        if self.reward == "durations" and self.method == "em":
            raise ConfigError("--method em re-estimates rates under a reward linear in the counts; use --method adam with --reward durations")
        if self.epochs is not None and self.epochs < 0:
            raise ConfigError("--epochs must be >= 0")
        if self.device.startswith("cuda") and not torch.cuda.is_available():
            raise ConfigError(f"--device {self.device}: CUDA is not available on this machine; use --device cpu")


def resolve_signal_timing(model: Model, config: OptimizeConfig) -> str:
    """``config.signal_timing``, with "auto" as "cycle" where the model's step is at most
    half its shortest signal cycle or the cycles are controlled (a step can then be red,
    and vehicles wait for green as in SUMO), else "share" (the cycle's average)."""
    if config.signal_timing != "auto":
        return config.signal_timing
    if CYCLES in config.controls:
        return "cycle"
    cycles = [sp.cycle_s for sp in model.signals if sp.cycle_s > 0]
    return "cycle" if cycles and model.time.step_s <= min(cycles) / 2 else "share"


def saved_config(saved: dict) -> OptimizeConfig:
    """The config a checkpoint or policy file recorded (``asdict``), with the values
    that files from before an option existed ran with: the linear reward before
    ``--reward``, a 2 s lost time before ``--lost-time``."""
    return OptimizeConfig(**{"reward": "linear", "lost_time_s": 2.0,
                             **{k: tuple(v) if k == "controls" else v for k, v in saved.items()}})


def resolve_reward(model: Model, config: OptimizeConfig) -> str:
    """The reward a run maximises.  Durations is what MATSim and ``validate`` score,
    so it is the reward to maximise wherever it applies (docs/figures.md); the EM step
    and the discounted objective need a reward linear in the counts, a horizon shorter
    than a day cuts every duration, and trip-only demand has only the delay, the same
    in both."""
    if config.reward is not None:
        if config.reward == "durations" and not whole_day(model):
            raise ConfigError(f"--reward durations scores each activity's duration over the whole day, and the model covers "
                              f"{model.time.steps * model.time.step_s / 3600:g} h; import the whole day or use --reward linear")
        return config.reward
    linear_only = config.method == "em" or config.objective != "finite" or not whole_day(model)
    return "linear" if linear_only or activity_terms(model) is None else "durations"


def whole_day(model: Model) -> bool:
    """Durations outside the horizon are unknown, so the duration score needs a day."""
    return model.time.steps * model.time.step_s >= 24 * 3600.0


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


#: common factors on every program's green time that search_cycles values (1: the
#: programs' own); the grid's 84 s of green in a 90 s cycle become 14-174 s cycles
CYCLE_FACTORS = (0.1, 0.15, 0.2, 0.27, 0.35, 0.45, 0.6, 0.8, 1.0, 1.25, 1.6, 2.0)
#: common cycle lengths it values too, each program's greens scaled to fill the cycle
#: it sets: where the programs' cycles differ, no common factor gives them one cycle
CYCLE_LENGTHS_S = (30.0, 45.0, 60.0, 75.0, 90.0, 120.0, 150.0)


def choose_cycle_factor(values: dict, tie: float, change: dict | None = None):
    """The candidate nearest the programs' own cycles among those valued within ``tie``
    of the best; ``change[k]`` is candidate k's distance from them (default: a common
    factor k's ``|log k|``).  Gains under the fallback's margin are what SUMO's seeds
    cannot tell apart either (optim/fallback.py), so among them the least change from
    the engineered program is kept: the shortest of cycles the model values alike can
    cost SUMO more stops and starts than the model sees (inference/signal_timing.py)."""
    change = change or {f: abs(math.log(f)) for f in values}
    top = max(values.values())
    close = [f for f, v in values.items() if v >= top - tie]
    return min(close, key=lambda f: (change[f], -values[f], isinstance(f, str)))


def choose_offsets(values: dict[str, float], tie: float) -> str:
    """Of the progression patterns valued within ``tie`` of the best, the two-way one
    if it is among them, else the best.  The model's memoryless links see a fraction
    of what coordination is worth and barely tell the patterns apart, while in SUMO
    the two-way pattern beats the one-way waves: it serves both directions where a
    one-way wave serves one."""
    top = max(values.values())
    close = [k for k, v in values.items() if v >= top - tie]
    return "two_way" if "two_way" in close else max(close, key=values.get)


class EPOptimizer:
    """State of one optimisation run; ``epoch()`` does one evaluate+improve step."""

    def __init__(self, model: Model, config: OptimizeConfig, engine_options: EngineOptions | None = None):
        """``engine_options``: default the environment's (:meth:`EngineOptions.from_env`)."""
        config.validate()
        self.model, self.config = model, config
        self.engine_options = engine_options or EngineOptions.from_env()
        seed_everything(config.seed)
        #: the model the inference runs on: the user's, its links cut into cells where
        #: the model file says so (same indices; model/cells.py)
        self.cells = with_cells(model)
        dyn = self.cells.model
        self.cm: CompiledModel = compile_model(dyn, device=config.device, fit_buckets=self.engine_options.fit_buckets)
        pos = torch.as_tensor([int(self.cm.position[d.facility]) for d in model.departures], dtype=torch.long, device=self.cm.device)
        cycle = resolve_signal_timing(model, config) == "cycle"
        timing = SignalTiming(dyn, self.cm, config.lost_time_s) if cycle and model.signals else None
        self.engine = Engine(self.cm, pos, timing=timing, options=self.engine_options)
        self.cmap = ControlMap(dyn, self.cm, config.controls, config.route_interval_s, config.signal_interval_s, config.departure_interval_s,
                               cycle_control=timing is not None)
        self.policy = TablePolicy(self.cmap) if config.policy == "table" else NNPolicy(self.cmap)
        self.params = [p for p in self.policy.parameters() if p.requires_grad]
        self.reward = resolve_reward(dyn, config)
        terms = activity_terms(dyn) if self.reward == "durations" else None
        self.objective = Objective(config.objective, config.gamma, ActivityScore(terms, self.cm) if terms else None)
        lr = config.lr * (0.01 if config.policy == "nn" else 1.0)  # see epoch(): NN steps are global
        self.opt = torch.optim.Adam(self.params, lr=lr) if self.params else None
        if config.method == "em":
            if config.policy != "table":
                raise ConfigError("--method em re-estimates table rates; use --policy table (or --method adam for nn)")
            self._sig_opt = torch.optim.Adam([self.policy.sig, self.policy.off], lr=lr)
        self.betas = None
        #: per message refresh: its epoch, the EP sweeps it ran, their last change
        self.ep_refreshes: list[dict] = []
        self.refresh_snapshot = None
        #: what search_cycles valued (cycle control only): factors, values, the chosen one
        self.cycle_search: dict | None = None
        self.epoch_index = 0
        self.history: list[dict] = []
        self.population = max(1.0, float(self.cm.x0.sum()))
        # a constant per individual and step that makes every reward non-negative;
        # it leaves the argmax unchanged because the population is conserved
        self.shift = max(0.0, -float(self.cm.reward.min())) * self.population * (self.cm.H + 1)

    # -- evaluation --------------------------------------------------------------
    def link_counts(self, mean: torch.Tensor) -> np.ndarray:
        """``[T, M]`` expected counts per location of the user's model (cells summed
        into their links) from a trajectory's flat-order ``mean``."""
        return self.cells.to_links(self.cm.to_model_order(mean.T).T.cpu().numpy())

    def evaluate(self) -> Trajectory:
        with torch.no_grad():
            return forward_messages(self.engine, self.policy, self.betas, self.objective)

    def refresh_messages(self) -> None:
        """Algorithm 1's inner loop: forward and backward sweeps from mean field.

        Starting each refresh from scratch makes the messages a function of the
        current policy alone, so a resumed run recomputes them bit for bit."""
        if self.config.inference != "ep":
            return
        res = ep_messages(self.engine, self.policy, self.objective, self.config.ep_sweeps, tol=self.config.ep_tol, info=True)
        self.betas = res.betas
        self.ep_refreshes.append({"epoch": self.epoch_index, "sweeps": res.sweeps, "change": res.change,
                                  "converged": res.converged})
        self.refresh_snapshot = {"epoch": self.epoch_index, "policy": {k: v.detach().clone() for k, v in self.policy.state_dict().items()}}

    # -- improvement -------------------------------------------------------------
    @torch.no_grad()
    def search_cycles(self) -> None:
        """Cut or stretch every program's green time by one common factor, or to one
        common cycle length, and try the progression offsets at each
        (optim/coordination.py): the CYCLE_FACTORS and CYCLE_LENGTHS_S (within each
        signal's bounds) are valued in the model, and of those within the fallback
        margin of the best the one nearest the programs' own cycles is kept, with the
        programs' own offsets unless a pattern gains more than the margin there.  Under
        cycle timing the model sees the red time a long cycle costs and the lost time a
        short one costs, but not through a gradient (see TablePolicy)."""
        from dedp_sumo.optim.fallback import margin

        pol, c = self.policy, self.cmap
        greens = np.array([sum(sp.phases[j].duration_s for j in sp.green_phases) for sp in self.model.signals])
        fixed = np.array([sp.cycle_s for sp in self.model.signals]) - greens
        own = np.array([sp.offset_s for sp in self.model.signals])
        progression = Progression.of(self.model)
        # per signal: the factor of each candidate, common factors and common cycle lengths
        scales = {f: torch.full_like(pol.cyc, f) for f in CYCLE_FACTORS}
        g = torch.as_tensor(greens, dtype=pol.cyc.dtype, device=pol.cyc.device)
        fx = torch.as_tensor(fixed, dtype=pol.cyc.dtype, device=pol.cyc.device)
        for length in CYCLE_LENGTHS_S:
            scales[f"{length:g} s"] = torch.where(g > 0, (length - fx) / g.clamp(min=1e-9), torch.ones_like(g))
        scales = {k: v.clamp(min=c.cycle_lo, max=c.cycle_hi) for k, v in scales.items()}
        free = (c.cycle_hi > c.cycle_lo).cpu().numpy()
        change = {k: float(np.abs(np.log(v.cpu().numpy()[free])).mean()) if free.any() else 0.0 for k, v in scales.items()}
        plans: dict[object, dict[str, float]] = {}
        shifts: dict[object, dict[str, torch.Tensor]] = {}
        for f, scale in scales.items():
            pol.cyc.copy_(scale)
            patterns = progression.offsets(scale.cpu().numpy() * greens + fixed)
            # a pattern that moves no signal (a lone signal, adaptive ones) is the own plan
            shifts[f] = {"own": torch.zeros_like(pol.off)} | {
                k: torch.as_tensor((v - own) / OFFSET_PARAM_S, dtype=pol.off.dtype, device=pol.off.device)
                for k, v in patterns.items() if not np.allclose(v, own)}
            plans[f] = {}
            for name, off in shifts[f].items():
                pol.off.copy_(off)
                plans[f][name] = float(forward_messages(self.engine, pol, self.betas, self.objective).value)
        values = {f: max(v.values()) for f, v in plans.items()}
        best = max(values, key=lambda f: (values[f], f == 1.0))
        tie = margin(self, reference=values[best])
        chosen = choose_cycle_factor(values, tie, change)
        at = plans[chosen]
        pattern = "own" if at["own"] >= values[best] - tie else choose_offsets(at, tie)
        pol.cyc.copy_(scales[chosen])
        pol.off.copy_(shifts[chosen][pattern])
        # candidates: common factors (numbers) and common cycle lengths ("60 s")
        self.cycle_search = {"factors": list(values), "values": list(values.values()), "best": best, "margin": tie,
                             "chosen": chosen, "chosen_factors": [float(x) for x in scales[chosen].cpu().numpy()],
                             "offset_values": [plans[f] for f in values], "offsets": pattern}
        self._keep_pattern()

    def _keep_pattern(self) -> None:
        """A progression pattern's offsets stay as they are: the model's gradient, which
        does not see platoons (optim/coordination.py), moves a pattern's offsets to where
        SUMO's delay is higher; from the programs' own offsets it lowers SUMO's delay, so
        there it still runs."""
        if (self.cycle_search or {}).get("offsets", "own") != "own":
            self.policy.off.requires_grad_(False)

    def epoch(self) -> float:
        t0 = time.perf_counter()
        with self.engine.settings():
            return self._epoch(t0)

    def _epoch(self, t0: float) -> float:
        before_refresh = None
        if self.config.inference == "ep" and self.epoch_index % max(1, self.config.ep_refresh) == 0:
            if self.betas is not None:
                # the policy's value under the messages it was improved with: new messages
                # change the objective, and a stop rule comparing values across them
                # would see that as convergence
                before_refresh = self.evaluate().value
            self.refresh_messages()
        if self.epoch_index == 0 and self.cmap.cycle_control and isinstance(self.policy, TablePolicy):
            self.search_cycles()
            if self.config.inference == "ep":
                self.refresh_messages()  # the messages of the chosen cycles
        value = ep_value(self.engine, self.policy, self.betas, self.objective)
        trainable = [p for p in self.params if p.requires_grad]
        if trainable:
            for p in self.params:
                p.grad = None
            (-value / self.population).backward()
            if self.config.method == "adam":
                if self.config.policy == "nn":
                    # one network serves every step: its gradient sums over the whole
                    # horizon, so bound the step as a trust region
                    torch.nn.utils.clip_grad_norm_(trainable, 1.0)
                self.opt.step()
            else:
                self._em_step(float(value.detach()))
        v = float(value.detach())
        entry = {"epoch": self.epoch_index, "value": v, "wall_s": time.perf_counter() - t0}
        if before_refresh is not None:
            entry["value_before_refresh"] = before_refresh
        self.history.append(entry)
        self.epoch_index += 1
        return v

    @torch.no_grad()
    def _em_step(self, value: float) -> None:
        """Over-relaxed EM re-estimate of the categorical controls.

        For a control that spreads ``N`` events over categories with weights ``w``
        (departure intervals of a facility; the branches of a diverge in one
        interval), the E-step counts are ``E_q[N_k] = w_k (d log U / d w_k + lambda)``
        with lambda fixing the total; in terms of the softmax logits theta this is
        ``E_q[N_k] = d log U / d theta_k + w_k N``, so the M-step is
        ``w_new = w + (d log U / d theta) / N`` and the over-relaxed step moves
        ``lambda_relax`` times as far (ep-notes section 3: the EM step is a
        preconditioned gradient step).  U is the objective shifted to be positive.
        Green shares are not rates of a linear event law (they cap a min()), so they
        keep the gradient (Adam) step.
        """
        from dedp_sumo.optim.policies import segment_softmax

        pol, cmap, cm = self.policy, self.cmap, self.cm
        u = value + self.shift
        lam = self.config.em_relaxation
        scale = self.population / max(u, 1e-9)  # grads hold d(-U/pop)/d theta

        def relax(w, g, n, seg=None, groups=None):
            w_new = (w + lam * (-g * scale) / n.clamp(min=1e-9)).clamp(min=1e-9)
            if seg is None:
                return w_new / w_new.sum(1, keepdim=True)
            z = torch.zeros(groups, w.shape[1], dtype=w.dtype, device=w.device).index_add(0, seg, w_new)
            return w_new / z[seg]

        if pol.dep.grad is not None and pol.dep.numel():
            w = torch.softmax(cmap.base_dep_logit + pol.dep, dim=1)
            w_new = relax(w, pol.dep.grad, cmap.dep_total[:, None])
            pol.dep.copy_(torch.log(w_new) - cmap.base_dep_logit)
        if pol.div.grad is not None and pol.div.numel():
            traj = self.evaluate()
            k = torch.arange(cm.H, device=cm.device) // cmap.route_interval
            ev_flow = traj.flows[:, cmap.div_events]  # [H, E_div]
            per_iv = torch.zeros(pol.div.shape[1], ev_flow.shape[1], dtype=cm.dtype, device=cm.device).index_add(0, k, ev_flow).T
            n = torch.zeros(cm.n_diverges, per_iv.shape[1], dtype=cm.dtype, device=cm.device).index_add(0, cmap.div_seg, per_iv)[cmap.div_seg]
            w = segment_softmax(cmap.base_div_logit[:, None] + pol.div, cmap.div_seg, cm.n_diverges)
            w_new = relax(w, pol.div.grad, n, cmap.div_seg, cm.n_diverges)
            pol.div.copy_(torch.log(w_new) - cmap.base_div_logit[:, None])
        if any(q.grad is not None and q.numel() for q in (pol.sig, pol.off)):
            with torch.enable_grad():
                self._sig_opt.step()

    def gains(self) -> list[float]:
        """The value gained by each epoch after the first, under one set of messages:
        across a refresh, from the previous epoch's value to the same policy's value
        under the messages before the refresh."""
        h = self.history
        return [h[i].get("value_before_refresh", h[i]["value"]) - h[i - 1]["value"] for i in range(1, len(h))]

    def converged(self) -> bool:
        w = self.config.converge_window
        if len(self.history) <= w:
            return False
        gains = self.gains()
        scale = max(abs(self.history[-1 - w]["value"]), self.population)
        gain = sum(gains[-w:])
        return gain / scale < self.config.converge_tol and gain <= self.config.converge_share * max(sum(gains), 0.0)

    # -- checkpoints -------------------------------------------------------------
    def state_dict(self) -> dict:
        return {
            "epoch": self.epoch_index,
            "history": self.history,
            "policy": self.policy.state_dict(),
            "opt": self.opt.state_dict() if self.opt else None,
            "refresh_snapshot": self.refresh_snapshot,
            "cycle_search": self.cycle_search,
            "rng": {"torch": torch.get_rng_state(), "numpy": _numpy_rng_state(), "python": random.getstate()},
            "config": asdict(self.config),
            # the implementations differ in rounding: --resume continues on this one
            "engine": self.engine_options.engine,
        }

    def load_state_dict(self, state: dict) -> None:
        self.epoch_index = state["epoch"]
        self.history = list(state["history"])
        self.policy.load_state_dict(state["policy"])
        if self.opt and state["opt"]:
            self.opt.load_state_dict(state["opt"])
        self.refresh_snapshot = state.get("refresh_snapshot")
        self.cycle_search = state.get("cycle_search")
        self._keep_pattern()
        self.betas = None
        if self.refresh_snapshot is not None and self.config.inference == "ep":
            current = {k: v.clone() for k, v in self.policy.state_dict().items()}
            self.policy.load_state_dict(self.refresh_snapshot["policy"])
            self.refresh_messages()
            self.policy.load_state_dict(current)
        torch.set_rng_state(state["rng"]["torch"])
        name, keys, *rest = state["rng"]["numpy"]
        np.random.set_state((name, np.asarray(keys, dtype=np.uint32), *rest))
        random.setstate(state["rng"]["python"])

    def run(self, on_epoch: Callable[["EPOptimizer"], None] | None = None) -> None:
        cfg = self.config
        target = cfg.epochs if cfg.epochs is not None else cfg.max_epochs
        while self.epoch_index < target:
            self.epoch()
            if on_epoch:
                on_epoch(self)
            if cfg.epochs is None and self.converged():
                break


def _numpy_rng_state() -> tuple:
    """numpy's global generator state with its key as int64 (a tensor type every
    torch 2.x stores), so that a checkpoint holds tensors and plain data only."""
    name, keys, *rest = np.random.get_state()
    return (name, np.asarray(keys, dtype=np.int64), *rest)

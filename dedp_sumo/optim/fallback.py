"""Fall back to the scenario's own controls where the model predicts no gain.

After ``optimize`` the learned policy is compared, in the model, with the scenario's
own controls, one optimized control kind at a time:

* **signals**: the programs' own green shares (``CompiledModel.phase_default``);
* **cycles**: the programs' own cycle lengths and offsets;
* **routes**: the demand's own splits at every diverge (``CompiledModel.split0``);
* **departures**: the planned schedule (each facility's planned cumulative departures,
  released as SUMO releases them: the backlog leaves as far as people are there).

The value of a policy is its EP value (the optimizer's objective: total reward per
episode), evaluated the way the optimizer evaluates in an epoch (with its current
backward messages for ``--inference ep``).  For every
kind ``k`` the *gain* is ``V(learned) - V(learned, with k the scenario's own)``; a
kind whose gain does not exceed the margin falls back.  If what is left learned does
not beat the scenario's own controls of all the considered kinds by the margin
either, everything falls back.

Signals whose own program is adaptive (actuated, delay_based, ...) keep it: the
model sees every program as fixed green shares, so it cannot value the adaptive
controller SUMO runs (:func:`adaptive_signals`); the learned policy is valued as it
can be deployed, with those signals on their own programs.

The margin is the value of one second of travel per agent (``|traveling|`` utils per
hour x 1 s x the population), at least ``1e-5`` of the value's magnitude:

* the value of trip-only demand is minus the total delay (travel and departure
  delay) priced at ``traveling``, so the margin says "the model predicts that the
  average vehicle saves at least one second";
* one second per vehicle is below what SUMO resolves between seeds on a scenario
  (the bundled grid's mean delay varies by several seconds from seed to seed), so a
  smaller predicted gain could not be told from noise when it is validated, and
  acting on it would only risk the scenario's own, engineered programs;
* ``1e-5`` relative is the float32 accumulation error of a value summed over the
  horizon's steps and locations (a policy equal to the scenario's own differs by
  that much at most).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import torch

from dedp_sumo.inference.ep import Trajectory, forward_messages
from dedp_sumo.inference.kernel import StepControls
from dedp_sumo.model.schedule import planned_departures
from dedp_sumo.optim.policies import contiguous_columns

#: control kinds in the order they are considered
KINDS = ("departures", "routes", "signals", "cycles")
#: seconds of travel per agent a learned control must be predicted to save
MIN_GAIN_S_PER_AGENT = 1.0
#: float32 resolution of a value summed over a horizon
VALUE_REL_TOL = 1e-5


def adaptive_signals(model) -> tuple[int, ...]:
    """Signals whose own program is not fixed-time (actuated, delay_based, NEMA, ...).

    The model sees a program as green shares of a fixed cycle; an adaptive
    controller's phase durations are only where it starts, so the model's value of
    "the scenario's own" is not the value of what SUMO runs, and a fixed-time plan
    cannot be shown to gain on it.  These signals keep their own programs."""
    return tuple(i for i, s in enumerate(model.signals) if s.kind != "static")


def _adaptive_phase_mask(opt) -> torch.Tensor | None:
    adaptive = set(adaptive_signals(opt.model))
    if not adaptive or not len(opt.cm.phase_signal):
        return None
    sig = opt.cm.phase_signal.cpu().tolist()
    return torch.as_tensor([s in adaptive for s in sig], dtype=torch.bool, device=opt.cm.device)


def optimized_kinds(opt) -> tuple[str, ...]:
    """The control kinds the run optimized that the model actually has.  (Signals
    whose programs are all adaptive are considered too: as deployed, their learned
    greens are the programs' own, so they gain nothing and fall back.)"""
    model, cm = opt.model, opt.cm
    has = {"departures": bool(model.departures) and bool(model.agents),
           "routes": bool(cm.n_diverges),
           "signals": bool(len(cm.phase_signal)),
           "cycles": opt.cmap.cycle_control}
    return tuple(k for k in KINDS if k in opt.config.controls and has[k])


def margin(opt, min_gain_s: float = MIN_GAIN_S_PER_AGENT, reference: float = 0.0) -> float:
    """The smallest predicted gain (utils per episode) that counts as a gain."""
    per_s = abs(opt.model.scoring.traveling) / 3600.0
    return max(min_gain_s * per_s * opt.population, VALUE_REL_TOL * abs(reference))


def planned_curve(opt) -> torch.Tensor:
    """Planned cumulative departures at the end of every step, [n_dep, H] (the
    scenario's own schedule, exactly: no smoothing floor, step resolution)."""
    model, cm = opt.model, opt.cm
    H = cm.H
    tg = model.time
    counts = np.zeros((len(model.departures), max(H, 1)))
    for c, spells in enumerate(planned_departures(model)):
        for _, dep in spells:
            if dep >= tg.end_s:
                continue  # after the horizon: not part of the episode (as ControlMap counts)
            counts[c, int(np.clip((dep - tg.begin_s) // tg.step_s, 0, H - 1))] += 1
    return torch.as_tensor(np.cumsum(counts, axis=1)[:, :H], dtype=cm.dtype, device=cm.device)


class WithOwnControls:
    """A policy whose controls of the kinds in ``own`` are the scenario's own; the
    other kinds come from ``policy`` (table or neural network) unchanged, except the
    greens of adaptive signals, which always stay their programs' own (they are never
    written: :func:`adaptive_signals`)."""

    def __init__(self, opt, own, policy=None):
        self.policy = policy if policy is not None else opt.policy
        self.cm, self.cmap = opt.cm, opt.cmap
        self.own = frozenset(own)
        self._curve = planned_curve(opt) if "departures" in self.own and opt.model.departures else None
        self._curve_cols = contiguous_columns(self._curve) if self._curve is not None else None
        self._adaptive = _adaptive_phase_mask(opt)
        adaptive = set(adaptive_signals(opt.model))
        self._adaptive_sig = torch.as_tensor([i in adaptive for i in range(len(opt.model.signals))], dtype=torch.bool,
                                             device=opt.cm.device)

    def begin_pass(self) -> None:
        fn = getattr(self.policy, "begin_pass", None)
        if fn is not None:
            fn()

    def step_controls(self, t: int) -> StepControls | None:
        """As ``TablePolicy.step_controls`` (None when the wrapped policy's controls depend on the state)."""
        inner = getattr(self.policy, "step_controls", None)
        return None if inner is None else self._own(inner(t), t)

    def __call__(self, t: int, mean: torch.Tensor, departed: torch.Tensor) -> StepControls:
        return self._own(self.policy(t, mean, departed), t).released(mean[self.cmap.dep_pos], departed)

    def _own(self, ctrl: StepControls, t: int) -> StepControls:
        dep, split, green, planned = ctrl.dep_prob, ctrl.split, ctrl.green, ctrl.planned
        if self._curve is not None:
            dep, planned = None, self._curve_cols[t]
        if "routes" in self.own:
            split = self.cm.split0
        scale, shift = ctrl.cycle_scale, ctrl.offset_shift
        if "signals" in self.own:
            green = self.cm.phase_default
        elif self._adaptive is not None:
            green = torch.where(self._adaptive, self.cm.phase_default, green)
        if "cycles" in self.own:
            scale, shift = None, None
        elif scale is not None:
            # adaptive programs keep their own cycles (cmap bounds them to 1) and offsets
            shift = torch.where(self._adaptive_sig, torch.zeros_like(shift), shift)
        return StepControls(dep, split, green, scale, shift, planned)


@torch.no_grad()
def evaluate(opt, policy) -> Trajectory:
    """``policy`` evaluated as the optimizer evaluates its own in an epoch: one forward
    pass with the optimizer's current backward messages (EP; none, i.e. mean field,
    before the first refresh or with ``--inference meanfield``).  Every compared policy
    sees the same messages, and a pass costs what an epoch's evaluation costs
    (recomputing messages per policy would cost ``2 x ep_sweeps`` passes more each)."""
    return forward_messages(opt.engine, policy, opt.betas, opt.objective)


def policy_value(opt, policy) -> float:
    return float(evaluate(opt, policy).value)


@dataclass(frozen=True)
class FallbackDecision:
    kinds: tuple[str, ...]  # the optimized kinds that were considered
    fallen_back: tuple[str, ...]  # kinds whose controls are the scenario's own in the outputs
    value_learned: float  # V(learned policy)
    value_own: float  # V(scenario's own controls of every considered kind)
    value_final: float  # V(what the outputs hold)
    margin: float
    population: float  # individuals (the value per agent is value / population)
    per_kind: dict = field(default_factory=dict)  # kind -> {value_learned, value_own, gain, fallback}
    #: ids of the signals that keep their own adaptive programs whatever was learned
    adaptive_signals: tuple[str, ...] = ()
    #: the model's trajectory under what the outputs hold (for prediction.csv)
    trajectory: Trajectory | None = field(default=None, compare=False, repr=False)
    #: V(kinds whose own gain passed the margin learned, the rest own) - V(own), where
    #: that was not above the margin and so every kind fell back; else None
    gain_together: float | None = None
    #: signal kinds the model kept but SUMO did not confirm (:mod:`dedp_sumo.optim.confirm`): they fell back
    refuted_by_sumo: tuple[str, ...] = ()

    @property
    def kept(self) -> tuple[str, ...]:
        return tuple(k for k in self.kinds if k not in self.fallen_back)

    def policy(self, opt):
        """The policy the outputs hold (the learned one where nothing fell back and no
        signal is adaptive)."""
        if self.fallen_back or self.adaptive_signals:
            return WithOwnControls(opt, self.fallen_back)
        return opt.policy

    def to_json(self) -> dict:
        per_agent = lambda v: v / self.population if self.population else None
        return {
            "rule": (f"a control kind falls back to the scenario's own when the model's value with the learned controls "
                     f"is not higher than with the scenario's own by more than the margin ({MIN_GAIN_S_PER_AGENT:g} s "
                     f"of travel per agent, at least {VALUE_REL_TOL:g} of |value|)"),
            "considered": list(self.kinds),
            "fallen_back": list(self.fallen_back),
            "kept": list(self.kept),
            "margin": self.margin,
            "value_learned": self.value_learned,
            "value_own": self.value_own,
            "value_final": self.value_final,
            "predicted_gain": self.value_learned - self.value_own,
            "value_learned_per_agent": per_agent(self.value_learned),
            "value_own_per_agent": per_agent(self.value_own),
            "per_kind": self.per_kind,
            "gain_together": self.gain_together,
            "adaptive_signals_kept": list(self.adaptive_signals),
            "refuted_by_sumo": list(self.refuted_by_sumo),
        }


def describe(fb: dict) -> str:
    """``run.json``'s fallback decision in one line, kind by kind: whether the outputs
    hold the learned controls or the scenario's own, and that kind's own predicted gain
    (the whole policy's values would not say why one kind fell back and another not)."""
    per_kind, fallen, mg = fb.get("per_kind") or {}, set(fb.get("fallen_back") or ()), fb.get("margin", 0.0)
    together = fb.get("gain_together")
    parts = []
    for k in fb.get("considered") or ():
        gain = (per_kind.get(k) or {}).get("gain")
        text = f"{k} the scenario's own" if k in fallen else f"{k} learned"
        if k in (fb.get("refuted_by_sumo") or ()):
            text += " (SUMO did not confirm the model's gain; run.json confirm)"
        elif gain is not None:
            text += f" (gain {gain:.6g}"
            if k in fallen and gain > mg and together is not None:
                text += f", but the kinds that passed gain {together:.6g} together over the scenario's own"
            text += ")"
        parts.append(text)
    line = ", ".join(parts) or "no control kind to compare"
    return (f"{line}; a kind's gain is the model's value with its learned controls less with the scenario's own "
            f"(utils per episode), learned kept where above the margin {mg:.3g}")


def decide(opt, min_gain_s: float = MIN_GAIN_S_PER_AGENT) -> FallbackDecision:
    """Compare the learned controls with the scenario's own in the model (see the
    module docstring) and say which kinds fall back."""
    kinds = optimized_kinds(opt)
    signal_kinds = {"signals", "cycles"} & set(opt.config.controls)
    adaptive = tuple(opt.model.signals[i].id for i in adaptive_signals(opt.model)) if signal_kinds else ()
    trajs: dict[tuple[str, ...], Trajectory] = {}

    def value(own: tuple[str, ...]) -> float:
        # own == (): the learned policy as it can be deployed (adaptive signals keep their programs)
        pol = WithOwnControls(opt, own) if own or adaptive else opt.policy
        trajs[own] = evaluate(opt, pol)
        return float(trajs[own].value)

    v_learned = value(())
    if not kinds:
        return FallbackDecision((), (), v_learned, v_learned, v_learned, margin(opt, min_gain_s, v_learned), opt.population,
                                adaptive_signals=adaptive, trajectory=trajs[()])
    v_own = value(kinds)
    mg = margin(opt, min_gain_s, max(abs(v_learned), abs(v_own)))
    per_kind: dict[str, dict] = {}
    # without an epoch nothing was learned (the initial table is not the scenario's own
    # exactly): --epochs 0 evaluates and writes the scenario as given
    untrained = opt.epoch_index == 0
    for k in kinds:
        v_k = v_own if len(kinds) == 1 else value((k,))
        gain = v_learned - v_k
        per_kind[k] = {"value_learned": v_learned, "value_own": v_k, "gain": gain, "fallback": untrained or not gain > mg}
    fallen = tuple(k for k in kinds if per_kind[k]["fallback"])
    if len(fallen) == len(kinds):
        fallen, v_final = kinds, v_own
    elif fallen:
        v_final = trajs[fallen].value if fallen in trajs else value(fallen)
    else:
        v_final = v_learned
    together = None
    if not v_final - v_own > mg:
        # what is left learned does not beat the scenario's own controls either
        together = None if fallen == kinds else float(v_final - v_own)
        fallen, v_final = kinds, v_own
    return FallbackDecision(kinds, fallen, v_learned, v_own, float(v_final), mg, opt.population, per_kind, adaptive,
                            trajectory=trajs[fallen], gain_together=together)


@torch.no_grad()
def own_tables(opt, tables: dict, fallen_back) -> dict:
    """``policy_tables``' output with the fallen-back kinds replaced by the scenario's own."""
    cm = opt.cm
    out = dict(tables)
    mask = _adaptive_phase_mask(opt)
    if tables.get("green") is not None and ("signals" in fallen_back or mask is not None):
        g = np.array(tables["green"], dtype=float)
        own = np.repeat(cm.phase_default.cpu().numpy()[:, None], g.shape[1], axis=1)
        rows = np.ones(len(g), dtype=bool) if "signals" in fallen_back else mask.cpu().numpy()
        g[rows] = own[rows]
        out["green"] = g
    adaptive = list(adaptive_signals(opt.model))
    for key, own_value in (("cycle_scale", 1.0), ("offset_shift", 0.0)):
        if tables.get(key) is not None and ("cycles" in fallen_back or adaptive):
            v = np.array(tables[key], dtype=float)
            v[slice(None) if "cycles" in fallen_back else adaptive] = own_value
            out[key] = v
    if "routes" in fallen_back and tables.get("split") is not None:
        s = np.asarray(tables["split"])
        out["split"] = np.repeat(cm.split0.cpu().numpy()[:, None], s.shape[1], axis=1)
    if "departures" in fallen_back and opt.model.departures:
        out["planned_curve"] = planned_curve(opt).cpu().numpy()
    return out


def overrule(opt, decision: FallbackDecision, refuted) -> FallbackDecision:
    """``decision`` with the kinds in ``refuted`` fallen back because SUMO did not
    confirm their gain; the rule of :func:`decide` then applies to what is left: unless
    it still beats the scenario's own controls by the margin, everything falls back."""
    refuted = tuple(k for k in decision.kinds if k in refuted and k not in decision.fallen_back)
    if not refuted:
        return decision
    fallen = tuple(k for k in decision.kinds if k in decision.fallen_back or k in refuted)
    traj = evaluate(opt, WithOwnControls(opt, fallen))
    v_final = float(traj.value)
    if fallen != decision.kinds and not v_final - decision.value_own > decision.margin:
        fallen = decision.kinds
        traj = evaluate(opt, WithOwnControls(opt, fallen))
        v_final = float(traj.value)
    return replace(decision, fallen_back=fallen, value_final=v_final, trajectory=traj, refuted_by_sumo=refuted)

"""One model as a control problem for batches of runs: the observation, the action ->
:class:`~dedp_sumo.inference.kernel.StepControls` mapping and the reward that the
gymnasium environment (:mod:`dedp_sumo.env`, where the layouts are documented) and the
batched learners share.  No gymnasium here: PG, GPS and EP's benchmark need none."""
from __future__ import annotations

import math
import os
from typing import Sequence

import numpy as np
import torch

from dedp_sumo.errors import ConfigError
from dedp_sumo.inference.compiled import CompiledModel, compile_model
from dedp_sumo.inference.ep import Engine
from dedp_sumo.inference.kernel import StepControls, backlog_fraction
from dedp_sumo.model.cells import with_cells
from dedp_sumo.model.core import Model
from dedp_sumo.optim.policies import CONTROLS, ControlMap

ENV_ID = "DedpSumo-v0"
ACTION_MODES = ("absolute", "residual")
#: per unit of residual action: the departure-curve shift in seconds, and the logit
#: offsets of splits and green shares
RESIDUAL_SCALE = {"departures": 7200.0, "routes": 6.0, "signals": 4.0}
_WEIGHT_FLOOR = 1e-6  # absolute weights -> logits: log(w + floor), so an all-zero weight stays finite


def _load(model: Model | str | os.PathLike) -> Model:
    if isinstance(model, Model):
        return model
    from dedp_sumo.model.io import load_model

    return load_model(model)


def available_controls(model: Model) -> tuple[str, ...]:
    """The control kinds the model offers (departures, routes, signals)."""
    has = {"departures": bool(model.departures), "routes": bool(model.diverges),
           "signals": any(sp.green_phases for sp in model.signals)}
    return tuple(c for c in CONTROLS if has[c])


class DedpTask:
    """One model as a control problem for batches of runs (flat location order).

    ``x`` is ``[B, M]`` counts in the compiled model's flat order, ``departed``
    ``[B, n_dep]`` cumulative departures, ``t`` the step index (an int, or a ``[B]``
    long tensor for rows at different times), ``a`` ``[B, act_dim]`` actions.
    """

    def __init__(self, model: Model | str | os.PathLike, controls: Sequence[str] | None = None,
                 action_mode: str = "absolute", residual_scale: dict | None = None,
                 device: str | torch.device = "cpu", dtype=torch.float32):
        model = _load(model)
        self.model = model
        offered = available_controls(model)
        if controls is None:
            controls = offered
        controls = tuple(controls)
        bad = [c for c in controls if c not in CONTROLS]
        if bad:
            raise ConfigError(f"controls {', '.join(bad)}: unknown; choose from {', '.join(CONTROLS)}")
        controls = tuple(c for c in controls if c in offered)
        if not controls:
            raise ConfigError(f"model {model.name}: none of the requested controls exists (it offers {', '.join(offered) or 'none'}); nothing to learn")
        if action_mode not in ACTION_MODES:
            raise ConfigError(f"action_mode {action_mode!r}: choose {' or '.join(ACTION_MODES)}")
        self.control_kinds, self.action_mode = controls, action_mode
        self.scale = {**RESIDUAL_SCALE, **(residual_scale or {})}
        #: the model the dynamics run on (its links as cells; model/cells.py)
        self.cells = with_cells(model)
        cm = compile_model(self.cells.model, device=device, dtype=dtype)
        self.cm: CompiledModel = cm
        pos = torch.as_tensor([int(cm.position[d.facility]) for d in model.departures], dtype=torch.long, device=cm.device)
        self.engine = Engine(cm, pos, compile=False)
        # one interval over the whole horizon: the actions are per step, the map is
        # only used for its base logits, softmaxes and the planned departure curve
        self.cmap = ControlMap(self.cells.model, cm, controls, route_interval_s=1e12, signal_interval_s=1e12)
        self.cmap.set_curve(self.cmap.base_dep_logit)
        self.curve = self.cmap._curve  # [n_dep, H] planned cumulative departures (the schedule)
        self.M, self.H, self.n_dep = cm.M, cm.H, len(model.departures)
        self.n_div = int(self.cmap.div_events.numel())
        self.n_sig = int(cm.phase_signal.numel())
        self.position = torch.as_tensor(cm.position, dtype=torch.long, device=cm.device)
        self.population = float(cm.x0.sum())
        self.dep_total = self.cmap.dep_total
        sizes = {"departures": self.n_dep, "routes": self.n_div, "signals": self.n_sig}
        self.segments: dict[str, slice] = {}
        i = 0
        for c in controls:
            self.segments[c] = slice(i, i + sizes[c])
            i += sizes[c]
        self.act_dim = i
        self.obs_dim = self.M + self.n_dep + 3
        names = []
        for c in controls:
            if c == "departures":
                names += [f"departure:{model.locations[d.facility].id}" for d in model.departures]
            elif c == "routes":
                names += [f"split:{model.locations[model.events[int(e)].src].id}->{model.locations[model.events[int(e)].dst].id}"
                          for e in self.cmap.div_events.tolist()]
            else:
                for si, sp in enumerate(model.signals):
                    names += [f"green:{sp.id}:{p}" for p in sp.green_phases]
        self.action_names = tuple(names)
        lo = -1.0 if action_mode == "residual" else 0.0
        self.action_low = np.full(self.act_dim, lo, dtype=np.float32)
        self.action_high = np.ones(self.act_dim, dtype=np.float32)
        K_model = cm.K[self.position].cpu().numpy().astype(np.float32)
        self.obs_low = np.concatenate([np.zeros(self.M + self.n_dep, np.float32), np.array([-1, -1, 0], np.float32)])
        self.obs_high = np.concatenate([K_model, np.ones(self.n_dep + 3, np.float32)])

    # -- state -> observation ----------------------------------------------------
    def _t(self, t, B: int) -> torch.Tensor:
        cm = self.cm
        if isinstance(t, torch.Tensor):
            return t.to(cm.device).long().expand(B) if t.dim() == 0 else t.to(cm.device).long()
        return torch.full((B,), int(t), dtype=torch.long, device=cm.device)

    def _time_features(self, t: torch.Tensor, dtype) -> torch.Tensor:
        cm, tg = self.cm, self.model.time
        secs = tg.begin_s + tg.step_s * t.to(dtype)
        tod = 2 * math.pi * secs / 86400.0
        return torch.stack([torch.sin(tod), torch.cos(tod), t.to(dtype) / max(cm.H, 1)], dim=1)

    def departed_share(self, departed: torch.Tensor) -> torch.Tensor:
        return (departed / self.dep_total.clamp(min=1.0)).clamp(0.0, 1.0)

    def observe(self, t, x: torch.Tensor, departed: torch.Tensor) -> torch.Tensor:
        """The environment's observation (counts in model order) for a batch: [B, obs_dim]."""
        tt = self._t(t, x.shape[0])
        return torch.cat([x[:, self.position], self.departed_share(departed).to(x.dtype), self._time_features(tt, x.dtype)], dim=1)

    def features(self, t, x: torch.Tensor, departed: torch.Tensor) -> torch.Tensor:
        """The observation scaled for neural networks: counts over the population."""
        o = self.observe(t, x, departed)
        return torch.cat([o[:, : self.M] / max(self.population, 1.0), o[:, self.M:]], dim=1)

    def features_of_observation(self, obs: torch.Tensor) -> torch.Tensor:
        return torch.cat([obs[:, : self.M] / max(self.population, 1.0), obs[:, self.M:]], dim=1)

    def reward(self, t, x: torch.Tensor) -> torch.Tensor:
        """Reward of the state ``x`` at step ``t`` (the state after ``t`` steps): [B]."""
        w = self.cm.reward.to(x.dtype)
        if isinstance(t, torch.Tensor) and t.dim() > 0:
            return (x * w[:, t].T).sum(1)
        return x @ w[:, int(t)]

    # -- action -> controls --------------------------------------------------------
    def backlog_fraction(self, t, x: torch.Tensor, departed: torch.Tensor, shift: torch.Tensor | None = None) -> torch.Tensor:
        """The schedule's release rule (as ``optimize``'s policies): the planned
        departures due by the end of step ``t`` (the curve read ``shift`` steps later,
        linearly interpolated), not yet made, over the people present: [B, n_dep]."""
        B = x.shape[0]
        tt = self._t(t, B).clamp(max=self.H - 1)
        curve = self.curve.T.to(x.dtype)  # [H, n_dep]
        if shift is None:
            planned = curve[tt]
        else:
            pos = (tt.to(x.dtype)[:, None] + shift).clamp(0.0, self.H - 1.0)
            i0 = pos.detach().floor().long().clamp(max=self.H - 1)
            i1 = (i0 + 1).clamp(max=self.H - 1)
            w = pos - i0.to(x.dtype)
            planned = curve.gather(0, i0) * (1 - w) + curve.gather(0, i1) * w
        return backlog_fraction(planned, x[:, self.cmap.dep_pos], departed)

    def controls(self, t, x: torch.Tensor, departed: torch.Tensor, a: torch.Tensor | None) -> StepControls:
        """Batched controls ``[B, n]`` for actions ``a`` (None: the scenario's own)."""
        B, cm, cmap = x.shape[0], self.cm, self.cmap
        dt = x.dtype
        seg = lambda kind: None if a is None or kind not in self.segments else a[:, self.segments[kind]].to(dt)
        ad, av, asg = seg("departures"), seg("routes"), seg("signals")
        if ad is None:
            dep = self.backlog_fraction(t, x, departed)
        elif self.action_mode == "absolute":
            dep = ad.clamp(0.0, 1.0)
        else:
            dep = self.backlog_fraction(t, x, departed, self.scale["departures"] / cm.dt * ad)
        div = cmap.base_div_logit.to(dt)[None, :].expand(B, -1)
        if av is not None:
            div = torch.log(av.clamp(min=0.0) + _WEIGHT_FLOOR) if self.action_mode == "absolute" else div + self.scale["routes"] * av
        sig = cmap.base_sig_logit.to(dt)[None, :].expand(B, -1)
        if asg is not None:
            sig = torch.log(asg.clamp(min=0.0) + _WEIGHT_FLOOR) if self.action_mode == "absolute" else sig + self.scale["signals"] * asg
        c = cmap.to_controls(dep, div.T, sig.T)
        split = c.split.T if c.split.dim() == 2 else c.split[None, :].expand(B, -1)
        green = c.green.T if c.green.dim() == 2 else c.green[None, :].expand(B, -1)
        return StepControls(dep_prob=c.dep_prob, split=split, green=green)

    def log_prob(self, t, x: torch.Tensor, departed: torch.Tensor, a: torch.Tensor, proposed: torch.Tensor,
                 impl: str | None = None) -> torch.Tensor:
        """The transition log-likelihood of the sampler's ``proposed`` draws under the
        controls of actions ``a``: [B], differentiable in ``a``.  On the fused sampler a
        residual task computes controls, likelihood and gradient in one numba call."""
        from dedp_sumo.simulate.dynamics import transition_log_prob
        from dedp_sumo.simulate.fast_model import resolve_impl

        if self.action_mode == "residual" and resolve_impl(impl, x.device, "DedpTask.log_prob") == "fused":
            from dedp_sumo.simulate.fast_log_prob import action_log_prob_fused

            return action_log_prob_fused(self, t, x, departed, a, proposed)
        return transition_log_prob(self.cm, self.engine.dep_of_loc, x, self.controls(t, x, departed, a), proposed, impl=impl)

    def initial(self, runs: int):
        x = self.cm.x0.round()[None, :].repeat(runs, 1)
        return x, torch.zeros(runs, self.n_dep, dtype=self.cm.dtype, device=self.cm.device)

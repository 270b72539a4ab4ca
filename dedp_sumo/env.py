"""The DEDP simulator as a gymnasium environment (public API).

``DedpEnv`` runs the stochastic sampler of the DEDP (:mod:`dedp_sumo.simulate.sampler`,
the exact dynamics that EP approximates) one step at a time, with the same reward
weights as EP's objective (:mod:`dedp_sumo.model.reward`), so an episode's total
reward is directly comparable with ``dedp-sumo optimize``'s value::

    import gymnasium as gym
    import dedp_sumo.env                       # registers "DedpSumo-v0"
    env = gym.make("DedpSumo-v0", model="runs/synthtown.json.gz")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Construction: ``DedpEnv(model, controls=None, action_mode="absolute",
residual_scale=None, dtype=torch.float32)``.  ``model`` is a :class:`Model` or the
path of a model file from ``import-network``.  ``controls`` is a subset of
``("departures", "routes", "signals")``; the default is every control the model has.

Observation, ``Box`` float32 of length ``M + n_dep + 3``:

* ``obs[:M]``: the number of individuals at every location, in ``model.locations``
  order (facilities and road links), in ``[0, K_m]`` (K_m the location's bound);
* ``obs[M:M + n_dep]``: the share of each departure control's planned departures that
  have left so far (``model.departures`` order), in ``[0, 1]``;
* ``obs[-3:]``: sin and cos of the time of day, and the elapsed share of the horizon.

Action, ``Box`` float32; its layout is in :attr:`DedpTask.action_names` (one name
per entry).  The segments, in this order, for the controls that are on:

* ``action_mode="absolute"`` (the controls themselves, all in ``[0, 1]``):

  - departures: the probability that one individual at the facility leaves within
    the step, per departure control;
  - routes: a weight per event of every diverge, normalised within the diverge into
    the split;
  - signals: a weight per green phase, normalised within the signal into the shares
    of its green time (yellow and all-red are kept, and min/max green are respected).

* ``action_mode="residual"`` (all in ``[-1, 1]``; 0 is the scenario's own policy):

  - departures: a shift of the facility's planned cumulative departure curve by
    ``residual_scale["departures"] * a`` seconds (default 2 h; positive brings
    departures forward).  People leave as ``optimize`` releases them: the backlog of
    the shifted curve over the people present, so a facility never releases more than
    its plans and stops once they have left;
  - routes and signals: logit offsets of ``residual_scale[kind] * a`` on the
    scenario's own splits and green shares.

Reward: ``sum_m w[m, t] x_m(t)`` for the state ``x(t)`` reached by the step, with the
Charypar-Nagel weights ``w`` of :func:`dedp_sumo.model.reward.reward_weights`.  An
episode is the model's horizon (``model.time.steps`` steps); it ends with
``terminated=True`` (time is part of the observation).  ``reset(seed=)`` seeds the
sampler (a ``torch.Generator``), so a seed fixes the whole episode.

:class:`DedpTask` holds what the environment and the batched baselines share: the
compiled model, the observation and the action -> :class:`StepControls` mapping for a
batch of runs at once (``observe``, ``features``, ``controls``, ``reward``).
"""
from __future__ import annotations

import os
from typing import Sequence

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as e:  # an optional extra: the rest of the tool runs without it
    raise ImportError("dedp_sumo.env needs gymnasium; install the extra: pip install 'dedp-sumo[rl]'") from e
import numpy as np
import torch

from dedp_sumo.learners.task import ACTION_MODES, ENV_ID, RESIDUAL_SCALE, DedpTask, available_controls
from dedp_sumo.model.core import Model
from dedp_sumo.simulate.sampler import Sampler

__all__ = ["ACTION_MODES", "ENV_ID", "RESIDUAL_SCALE", "DedpEnv", "DedpTask", "available_controls"]


class DedpEnv(gym.Env):
    """One run of the DEDP as a gymnasium environment (see the module docstring)."""

    metadata = {"render_modes": []}

    def __init__(self, model: Model | str | os.PathLike, controls: Sequence[str] | None = None,
                 action_mode: str = "absolute", residual_scale: dict | None = None, dtype=torch.float32,
                 render_mode: str | None = None):
        self.task = DedpTask(model, controls, action_mode, residual_scale, dtype=dtype)
        self.render_mode = render_mode
        task = self.task
        self.observation_space = spaces.Box(task.obs_low, task.obs_high, dtype=np.float32)
        self.action_space = spaces.Box(task.action_low, task.action_high, dtype=np.float32)
        self._gen = torch.Generator(device=task.cm.device)
        self._sampler = Sampler(task.cm, task.engine, self._gen)
        self._t = 0
        self._x = self._departed = None

    def _obs(self) -> np.ndarray:
        o = self.task.observe(self._t, self._x, self._departed)[0]
        return o.detach().cpu().numpy().astype(np.float32)

    def _info(self) -> dict:
        tg = self.task.model.time
        return {"step": self._t, "time_s": tg.begin_s + tg.step_s * self._t}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._gen.manual_seed(int(self.np_random.integers(0, 2**62)))
        self._t = 0
        self._x, self._departed = self.task.initial(1)
        return self._obs(), self._info()

    def step(self, action):
        if self._x is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        if self._t >= self.task.H:
            raise gym.error.ResetNeeded("the episode has ended; call reset()")
        a = torch.as_tensor(np.asarray(action, dtype=np.float32), dtype=self.task.cm.dtype, device=self.task.cm.device).reshape(1, -1)
        if a.shape[1] != self.task.act_dim:
            raise ValueError(f"action has {a.shape[1]} entries, the action space {self.task.act_dim}")
        a = torch.minimum(torch.maximum(a, torch.as_tensor(self.task.action_low, dtype=a.dtype)), torch.as_tensor(self.task.action_high, dtype=a.dtype))
        with torch.no_grad():
            ctrl = self.task.controls(self._t, self._x, self._departed, a)
            out = self._sampler.step(self._x, self._departed, self._t, ctrl)
        self._x, self._departed = out.x, out.departed
        self._t += 1
        reward = float(self.task.reward(self._t, self._x)[0])
        terminated = self._t >= self.task.H
        return self._obs(), reward, terminated, False, self._info()


if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="dedp_sumo.env:DedpEnv")

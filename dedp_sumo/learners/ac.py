"""AC: DDPG (Lillicrap et al. 2016, the paper's actor-critic) from stable-baselines3.

stable-baselines3's ``DDPG`` learns on :class:`~dedp_sumo.learners.common.DedpVecEnv`
(the sampler stepping ``n_envs`` runs as one batch; the same dynamics and reward as
:class:`dedp_sumo.env.DedpEnv` in residual action mode, observations scaled, rewards
per individual).  Networks as in the paper: an actor of four layers and a critic of
five (``net_arch`` ``pi=[64]*3``, ``qf=[64]*4``).  The actor's last layer starts at
zero so that the initial policy is the scenario's own, as for the other methods.

One epoch is one batch of ``n_envs`` episodes, with ``gradient_steps`` updates every
``train_freq`` environment steps; exploration is Gaussian action noise.  The learned
policy is the deterministic actor.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from dedp_sumo.learners.common import ActionPolicy, DedpVecEnv, EPViewPolicy
from dedp_sumo.learners.task import DedpTask


@dataclass(frozen=True)
class ACConfig:
    n_envs: int = 8
    lr: float = 1e-3
    buffer_size: int = 200_000
    batch_size: int = 256
    gamma: float = 0.99
    tau: float = 0.005
    noise_sigma: float = 0.1
    train_freq: int = 8  # environment (batch) steps between updates
    gradient_steps: int = 4
    hidden: int = 64
    actor_layers: int = 4  # the paper: actor of four layers
    critic_layers: int = 5  # critic of five
    learning_starts_episodes: int = 1
    max_buffer_bytes: float = 1e9  # caps buffer_size on large models (float32 obs, next obs, action)


class AC:
    name = "ac"

    def __init__(self, task: DedpTask, config: ACConfig = ACConfig(), seed: int = 0):
        from stable_baselines3 import DDPG
        from stable_baselines3.common.noise import NormalActionNoise, VectorizedActionNoise

        self.task, self.config = task, config
        cfg = config
        self.venv = DedpVecEnv(task, cfg.n_envs, seed=seed)
        A = task.act_dim
        buffer = min(cfg.buffer_size, int(cfg.max_buffer_bytes / (4 * (2 * task.obs_dim + A + 2))))
        noise = VectorizedActionNoise(NormalActionNoise(np.zeros(A), cfg.noise_sigma * np.ones(A)), cfg.n_envs)
        arch = {"pi": [cfg.hidden] * (cfg.actor_layers - 1), "qf": [cfg.hidden] * (cfg.critic_layers - 1)}
        self.model = DDPG(
            "MlpPolicy", self.venv, learning_rate=cfg.lr, buffer_size=buffer, batch_size=cfg.batch_size,
            learning_starts=cfg.learning_starts_episodes * task.H * cfg.n_envs, tau=cfg.tau, gamma=cfg.gamma,
            train_freq=(cfg.train_freq, "step"), gradient_steps=cfg.gradient_steps, action_noise=noise,
            policy_kwargs={"net_arch": arch}, seed=seed, device="cpu", verbose=0,
        )
        with torch.no_grad():
            for actor in (self.model.actor, self.model.actor_target):
                last = [m for m in actor.mu if isinstance(m, torch.nn.Linear)][-1]
                last.weight.zero_()
                last.bias.zero_()

    def act(self, feats: torch.Tensor) -> torch.Tensor:
        return self.model.actor(feats.to(torch.float32)).to(feats.dtype)

    def epoch(self) -> dict:
        n = len(self.venv.episode_returns)
        self.model.learn(total_timesteps=self.task.H * self.config.n_envs, reset_num_timesteps=False, progress_bar=False)
        done = self.venv.episode_returns[n:]
        return {"train_value": float(np.mean(done)) if done else None}

    def sampler_policy(self):
        return ActionPolicy(self.task, self.act)

    def ep_policy(self):
        return EPViewPolicy(self.task, self.act)

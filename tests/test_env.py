"""The gymnasium environment (dedp_sumo.env): API conformance, and that its rewards
are the DEDP's (the same totals as the sampler and as EP for the same policy).

Tolerances: a Monte Carlo mean over R episodes has standard error sd / sqrt(R); two
independent estimates are compared within 4 combined standard errors (two-sided
p = 6e-5; the seeds are fixed, so the tests are deterministic).  EP's value is exact
for linear rates (tests/test_exact_oracle.py), so on the linear chain it is compared
with the environment's mean within 4 SE of that mean alone.
"""
from __future__ import annotations

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env

from dedp_sumo.env import ENV_ID, DedpEnv, DedpTask
from dedp_sumo.inference.ep import forward_messages
from dedp_sumo.inference.kernel import StepControls
from dedp_sumo.optim.policies import TablePolicy
from dedp_sumo.simulate.dynamics import as_policy
from dedp_sumo.simulate.sampler import BatchedTablePolicy, sample_trajectories

from models import chain_model, parallel_routes_model, signal_model


def episode_returns(env: DedpEnv, action: np.ndarray, episodes: int, seed: int) -> np.ndarray:
    out = []
    for i in range(episodes):
        env.reset(seed=seed + i)
        total, done = 0.0, False
        while not done:
            _, r, done, trunc, _ = env.step(action)
            assert not trunc
            total += r
        out.append(total)
    return np.array(out)


def open_loop(task: DedpTask, action: np.ndarray):
    """The fixed absolute action as an open-loop control function for the sampler / EP
    (absolute controls do not depend on the state)."""
    x, d = task.initial(1)
    a = torch.as_tensor(action, dtype=task.cm.dtype)[None, :]

    def ctrl(t: int) -> StepControls:
        c = task.controls(t, x, d, a)
        return StepControls(c.dep_prob[0], c.split[0], c.green[0])

    return ctrl


@pytest.mark.parametrize("make, mode", [(parallel_routes_model, "absolute"), (signal_model, "residual"),
                                        (signal_model, "absolute"), (parallel_routes_model, "residual")])
def test_gymnasium_env_checker_passes(make, mode):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env = gym.make(ENV_ID, model=make(steps=20), action_mode=mode)
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []
    task = env.unwrapped.task
    assert env.observation_space.shape == (task.M + task.n_dep + 3,)
    assert env.action_space.shape == (len(task.action_names),)
    lo = -1.0 if mode == "residual" else 0.0
    assert np.all(env.action_space.low == lo) and np.all(env.action_space.high == 1.0)


def test_observation_is_counts_in_model_order_and_conserves_population():
    m = signal_model(n_a=12, n_b=7, steps=15)
    env = DedpEnv(m, action_mode="absolute")
    obs, info = env.reset(seed=3)
    M = len(m.locations)
    expected = np.zeros(M)
    for ag in m.agents:
        expected[ag.activities[0].facility] += 1
    assert np.array_equal(obs[:M], expected)
    assert info["step"] == 0 and obs[-1] == 0.0
    for t in range(15):
        obs, r, done, _, info = env.step(env.action_space.sample())
        assert obs.sum() - obs[M:].sum() == pytest.approx(19.0)
        assert obs in env.observation_space
        assert done == (t == 14)
    with pytest.raises(gym.error.ResetNeeded):
        env.step(env.action_space.sample())


def test_seed_fixes_the_episode():
    env = DedpEnv(parallel_routes_model(n_agents=30, steps=25), action_mode="residual")
    a = np.array([0.1, -0.3, 0.4], dtype=np.float32)
    r1 = episode_returns(env, a, 3, seed=11)
    r2 = episode_returns(env, a, 3, seed=11)
    r3 = episode_returns(env, a, 3, seed=12)
    assert np.array_equal(r1, r2)
    assert not np.array_equal(r1, r3)


def test_env_rewards_match_the_sampler_for_a_fixed_policy():
    """Nonlinear model (signal, receiving limits bind): the environment loop and
    ``sample_trajectories`` draw from the same dynamics, so their mean totals agree."""
    m = signal_model(n_a=20, n_b=10, steps=20)
    env = DedpEnv(m, action_mode="absolute")
    task = env.task
    # departure probabilities at the two origins; green weights of the two phases
    action = np.array([0.15, 0.25, 0.7, 0.3], dtype=np.float32)
    assert [n.split(":")[0] for n in task.action_names] == ["departure", "departure", "green", "green"]
    ret = episode_returns(env, action, 80, seed=0)
    mc = sample_trajectories(task.cm, task.engine, open_loop(task, action), runs=400, seed=5)
    se = math.sqrt(ret.var(ddof=1) / len(ret) + mc.value_se ** 2)
    print(f"\nenv {ret.mean():.3f} +- {ret.std(ddof=1) / math.sqrt(len(ret)):.3f}, sampler {mc.value:.3f} +- {mc.value_se:.3f}")
    assert abs(ret.mean() - mc.value) < 4 * se
    # and the shares reach the sampler as the action says: phase 0 gets the larger green share
    c = open_loop(task, action)(0)
    assert float(c.green[0]) > float(c.green[1])


def test_env_rewards_match_ep_on_a_linear_model():
    """Linear rates (no capacity binds): EP's value is exact, so the environment's mean
    total reward must match it."""
    m = chain_model(n_agents=3, steps=20, step_s=1.0, length=10.0, speed=2.0, cap=1000.0, storage=1000.0)
    env = DedpEnv(m, action_mode="absolute")
    action = np.array([0.3], dtype=np.float32)
    ret = episode_returns(env, action, 150, seed=100)
    ep = forward_messages(env.task.engine, as_policy(open_loop(env.task, action))).value
    se = ret.std(ddof=1) / math.sqrt(len(ret))
    print(f"\nenv {ret.mean():.4f} +- {se:.4f}, EP {ep:.4f}")
    assert abs(ret.mean() - ep) < 4 * se


def test_zero_residual_action_is_the_scenarios_own_policy():
    """Residual action 0 reproduces optimize's initial (schedule) policy, whose value
    the sampler gives."""
    m = parallel_routes_model(n_agents=40, steps=20)
    env = DedpEnv(m, action_mode="residual")
    task = env.task
    ret = episode_returns(env, np.zeros(task.act_dim, dtype=np.float32), 80, seed=0)
    mc = sample_trajectories(task.cm, task.engine, BatchedTablePolicy(TablePolicy(task.cmap)), runs=400, seed=9)
    se = math.sqrt(ret.var(ddof=1) / len(ret) + mc.value_se ** 2)
    print(f"\nenv residual 0: {ret.mean():.3f}, TablePolicy via sampler {mc.value:.3f} (combined se {se:.3f})")
    assert abs(ret.mean() - mc.value) < 4 * se

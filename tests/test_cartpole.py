"""The batched CartPole is gymnasium's CartPole-v1, step for step."""

import gymnasium as gym
import numpy as np

from replication.tasks.base import LinearController
from replication.tasks.classic_control import cartpole


def test_step_for_step_against_gymnasium():
    rng = np.random.default_rng(3)
    n = 40
    envs = [gym.make("CartPole-v1") for _ in range(n)]
    first = np.array([env.reset(seed=100 + i)[0] for i, env in enumerate(envs)])
    state = np.array([env.unwrapped.state for env in envs], dtype=np.float64)
    np.testing.assert_array_equal(state.astype(np.float32), first)
    actions = rng.integers(0, 2, size=(60, n))
    # mostly balancing: a noisy linear policy keeps many episodes going for all 60 steps
    done = np.zeros(n, dtype=bool)
    for t in range(60):
        new, terminated = cartpole.step(state, actions[t])
        for i, env in enumerate(envs):
            if done[i]:
                continue
            obs, reward, term, trunc, _ = env.step(int(actions[t, i]))
            np.testing.assert_array_equal(new[i].astype(np.float32), obs)
            assert term == bool(terminated[i]) and reward == 1.0
            done[i] = term
        state = new
    assert done.any()


def test_rollout_matches_gymnasium_episode_returns():
    """Whole episodes of a fixed linear controller: returns equal gymnasium's TimeLimit loop."""
    rng = np.random.default_rng(5)
    w = rng.normal(size=(30, 1, 4)) * np.array([0.1, 0.5, 5.0, 2.0])
    ctrl = LinearController(w)
    envs = [gym.make("CartPole-v1") for _ in range(30)]
    starts = np.array([[env.reset(seed=i)[0] for i, env in enumerate(envs)]])
    states = np.array([env.unwrapped.state for env in envs])[:, None, :]
    ev = cartpole.rollout(ctrl, states, rng, alpha=0.0)
    for i, env in enumerate(envs):
        obs, total, ended = starts[0, i], 0.0, False
        while not ended:
            a = int((obs.astype(np.float64) @ w[i, 0]) > 0.0)
            obs, r, term, trunc, _ = env.step(a)
            total += r
            ended = term or trunc
        assert ev.returns[i, 0] == total
    assert ev.returns.max() == 500.0 and ev.returns.min() < 500.0


def test_discount_term_is_visible_and_negative(rng):
    ctrl = LinearController(np.tile([[0.0, 0.5, 5.0, 1.0]], (4, 1, 1)))
    plain = cartpole.evaluate(ctrl, np.random.default_rng(1), alpha=0.0)
    disc = cartpole.evaluate(ctrl, np.random.default_rng(1), alpha=0.1)
    np.testing.assert_array_equal(plain.terms["balance"], disc.terms["balance"])
    assert np.all(disc.terms["position"] < 0)
    np.testing.assert_allclose(disc.fitness, disc.terms["balance"] + disc.terms["position"])

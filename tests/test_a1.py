"""Unitree A1 task (Ono 2023, Sec. 4.3, Eq. 3-5): the env, and the batched evaluator against it."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from replication.tasks.base import LinearController
from replication.tasks.locomotion import a1


@pytest.fixture(scope="module")
def env() -> a1.A1Env:
    return a1.A1Env()


def _controller(seed: int, n: int, scale: float, bias: float = 0.0) -> LinearController:
    rng = np.random.default_rng(seed)
    return LinearController(
        rng.normal(0.0, scale, (n, a1.N_ACT, a1.N_OBS)), rng.normal(0.0, bias, (n, a1.N_ACT))
    )


def _stand_action(env: a1.A1Env) -> np.ndarray:
    """The action whose position targets are the standing joint configuration."""
    lo, hi = env.ctrlrange.T
    return 2.0 * (env.init_qpos[7:] - lo) / (hi - lo) - 1.0


def _run_env(env: a1.A1Env, ctl: LinearController, p: int, seed: int | None, max_steps: int):
    """One env episode driven by individual ``p`` of ``ctl``: per-step obs and rewards."""
    obs, _ = env.reset(seed=seed)
    observations, rewards = [], []
    for _ in range(max_steps):
        observations.append(obs)
        out = ctl(np.broadcast_to(obs, (ctl.n_individuals, 1, a1.N_OBS)))[p, 0]
        obs, reward, terminated, truncated, _ = env.step(out)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards)


def test_model_sizes_and_ranges(env: a1.A1Env) -> None:
    m = env.model
    assert (m.nq, m.nv, m.nu) == (19, 18, 12)
    jnt_range = m.jnt_range[m.actuator_trnid[:, 0]]
    np.testing.assert_array_equal(m.actuator_ctrlrange, jnt_range)
    assert m.opt.timestep * a1.FRAME_SKIP == pytest.approx(0.01)
    np.testing.assert_array_equal(a1.action_to_ctrl(np.full(12, -1.0), jnt_range), jnt_range[:, 0])
    np.testing.assert_allclose(a1.action_to_ctrl(np.ones(12), jnt_range), jnt_range[:, 1])


def test_check_env_and_spaces() -> None:
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*infinity.*")
        warnings.filterwarnings("ignore", message=".*render.*")
        check_env(a1.A1Env())
    made = gymnasium.make(a1.ENV_ID, max_episode_steps=5)
    obs, _ = made.reset(seed=0)
    assert obs.shape == (37,) and obs.dtype == np.float64
    assert made.action_space.shape == (12,)
    for _ in range(5):
        *_, terminated, truncated, _ = made.step(np.zeros(12))
    assert truncated and not terminated


@pytest.mark.parametrize("stand", [False, True])
def test_stays_up_200_steps(env: a1.A1Env, stand: bool) -> None:
    """Mid-range targets (zero action) crouch at ~0.125 m; standing targets hold ~0.24 m."""
    action = _stand_action(env) if stand else np.zeros(12)
    env.reset(seed=3)
    for _ in range(200):
        obs, _, terminated, truncated, _ = env.step(action)
        assert not terminated and not truncated
    assert abs(obs[0]) < 0.25 and np.all(np.abs(obs[19:]) < 0.05)  # settled, near the start
    assert (0.22 < obs[2] < 0.26) if stand else (0.11 < obs[2] < 0.15)


def test_reward_terms_sum(env: a1.A1Env) -> None:
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    prev, cost = np.zeros(12), []
    for _ in range(20):
        action = rng.uniform(-0.3, 0.3, 12)
        x_before = env.data.qpos[0]
        _, reward, _, _, info = env.step(action)
        assert reward == pytest.approx(info["forward_reward"] - info["control_cost"], abs=1e-12)
        assert info["forward_reward"] == pytest.approx(env.alpha * info["x_velocity"])
        assert info["x_velocity"] == pytest.approx((info["x_position"] - x_before) / env.dt)
        assert info["control_cost"] == pytest.approx(env.omega * np.sum((prev - action) ** 2))
        prev = action
        cost.append(info["control_cost"])
    assert min(cost) > 0


def test_batched_matches_env_step_for_step(env: a1.A1Env) -> None:
    """Same starts, same controller outputs: identical observations, rewards and returns."""
    # individual 0 stands; individual 1 jitters and falls (termination masking)
    ctl = _controller(5, 2, 0.005)
    ctl.bias[0] = _stand_action(env)
    ctl.weights[1] = np.random.default_rng(6).normal(0.0, 0.1, (12, 37))
    ctl.bias[1] = np.random.default_rng(7).normal(0.0, 0.3, 12)
    n_ep, max_steps, seed = 2, 150, 11
    trace: list[dict[str, np.ndarray]] = []
    ev = a1.evaluate(ctl, np.random.default_rng(seed), n_ep, max_steps, trace=trace)
    lengths = []
    for i in range(2 * n_ep):
        p, e = divmod(i, n_ep)
        obs, rew = _run_env(env, ctl, p, seed if i == 0 else None, max_steps)
        lengths.append(len(rew))
        np.testing.assert_array_equal(np.array([t["obs"][p, e] for t in trace[: len(rew)]]), obs)
        np.testing.assert_array_equal(np.array([t["reward"][p, e] for t in trace[: len(rew)]]), rew)
        assert all(t["alive"][p, e] for t in trace[: len(rew)])
        assert all(not t["alive"][p, e] for t in trace[len(rew) :])
        assert ev.returns[p, e] == pytest.approx(rew.sum(), rel=1e-12, abs=1e-12)
    assert lengths[0] == lengths[1] == max_steps and max(lengths[2:]) < max_steps
    assert ev.steps == sum(lengths)
    np.testing.assert_allclose(ev.fitness, ev.returns.mean(axis=1))
    np.testing.assert_allclose(ev.terms["forward_reward"] - ev.terms["control_cost"], ev.fitness)


def test_deterministic_and_thread_independent() -> None:
    ctl = _controller(2, 4, 0.05, 0.2)
    runs = [
        a1.evaluate(ctl, np.random.default_rng(42), 2, 100, threads=t, omega=0.3) for t in (1, 2, 1)
    ]
    assert runs[0].fitness.tobytes() == runs[2].fitness.tobytes()
    np.testing.assert_array_equal(runs[0].returns, runs[1].returns)
    assert runs[0].steps == runs[1].steps
    other = a1.evaluate(ctl, np.random.default_rng(43), 2, 100)
    assert not np.array_equal(other.returns, runs[0].returns)


def test_unknown_reward_param() -> None:
    with pytest.raises(TypeError):
        a1.evaluate(_controller(0, 1, 0.0), np.random.default_rng(0), 1, 2, beta=1.0)

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("a1")]

"""BipedalWalker-v3 population evaluator: P individuals x E episodes stepped together.

Source: Villa, "Exploring NEAT: Convergence, Performance Analysis and Input Reduction with Echo
State Networks", section V (Bipedal Walker: 24 observations, 4 joint actions, threshold 300,
fitness = the episode return). The environment is gymnasium's ``BipedalWalker-v3`` (Box2D).

Box2D worlds cannot be vectorised, so the envs are stepped in a Python loop, but the controller
sees the whole batch (P, E, 24) in one call per step. Each env is reset with its own seed drawn
from the trial's generator; finished envs (terminated, or ``max_steps`` reached) are masked and
not stepped again. The envs are the unwrapped ``BipedalWalker`` objects (no TimeLimit or checker
wrappers): ``max_steps`` is the time limit here.

Envs are created fresh for every call, not pooled: a reused env keeps its ``Box2D.b2World``
across ``reset``, and the recycled broad-phase/contact state changes trajectories (measured: the
same seed and controller gave returns -124.78 on a reused env and -122.18 on a fresh one), so
results would depend on what ran earlier in the process. Creating an env costs about 0.2 ms,
against about 5 ms for the seeded ``reset`` (terrain generation) that a pool could not avoid.

Reward terms (gymnasium's ``step``): per step r = Delta shaping - 0.00035 * 80 * sum |a_i|, with
shaping = 130 x / SCALE - 5 |hull angle|, and r = -100 instead on a fall. ``terms`` reports the
mean per episode of ``progress`` (Delta shaping), ``torque`` and ``fall``; they sum to fitness.

Non-finite values: an env whose network output (before clipping) or observation is NaN or
infinite, or whose return is, is not stepped again and returns ``worst_fitness(max_steps)`` =
-100 - 130 x0 / SCALE - 5 pi - 0.00035 * 80 * 4 * max_steps (-315.1 at 1600 steps; terms:
fall that, progress and torque 0; counted in the term ``nonfinite``): a fall after walking
back to the start line x0 with the hull upside down at full torque for the whole budget,
below every finite episode (Box2D would assert on a NaN action). A finite output, however
large, is clipped to [-1, 1] as always.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import gymnasium as gym
import numpy as np
from gymnasium.envs.box2d import bipedal_walker as _bw

from replication.protocols import BatchController
from replication.tasks.base import NONFINITE, Evaluation, TaskSpec

ENV_ID = "BipedalWalker-v3"
N_OBS = 24
N_ACT = 4
MAX_STEPS = 1600
THRESHOLD = 300.0
FALL_REWARD = -100.0
_TORQUE_COST = 0.00035 * _bw.MOTORS_TORQUE  # Eq. torque cost per unit |a_i| per step
_START_SHAPING = 130.0 * (_bw.TERRAIN_STEP * _bw.TERRAIN_STARTPAD / 2) / _bw.SCALE  # at x0


def worst_fitness(max_steps: int = MAX_STEPS) -> float:
    """The return of an episode ended by a non-finite output or state (module docstring)."""
    return FALL_REWARD - _START_SHAPING - 5.0 * math.pi - _TORQUE_COST * N_ACT * max_steps


def _make_envs(n: int) -> list[gym.Env]:
    """``n`` fresh unwrapped BipedalWalker envs (fresh Box2D worlds: see the module docstring)."""
    return [gym.make(ENV_ID).unwrapped for _ in range(n)]


def _fell(env: gym.Env) -> bool:
    """Whether the step just taken ended in a fall (the env's own -100 condition)."""
    return bool(env.game_over or env.hull.position[0] < 0)


def evaluate(
    controller: BatchController,
    rng: np.random.Generator,
    n_episodes: int = 1,
    max_steps: int = MAX_STEPS,
) -> Evaluation:
    """Run every individual for ``n_episodes`` episodes; fitness = mean return over episodes.

    Seeds for the P x E env resets are drawn from ``rng`` first, then ``rng`` is handed to
    ``controller.reset`` (random input streams draw from it afterwards).
    """
    for name, value in (("n_episodes", n_episodes), ("max_steps", max_steps)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise ValueError(f"{name} must be a positive integer, got {value!r}")
    n_ind = int(controller.n_individuals)
    n = n_ind * n_episodes
    seeds = rng.integers(0, 2**31 - 1, size=n)
    controller.reset(n_episodes, rng)

    envs = _make_envs(n)
    try:
        returns, torque, fall, failed, steps = _run(controller, envs, seeds, n_ind, n_episodes,
                                                    max_steps)
    finally:
        for env in envs:
            env.close()
    failed |= ~np.isfinite(returns)
    worst = worst_fitness(max_steps)
    returns, fall = np.where(failed, worst, returns), np.where(failed, worst, fall)
    torque = np.where(failed, 0.0, torque)
    shape = (n_ind, n_episodes)
    ret = returns.reshape(shape)
    terms = {
        "progress": (returns - torque - fall).reshape(shape).mean(axis=1),
        "torque": torque.reshape(shape).mean(axis=1),
        "fall": fall.reshape(shape).mean(axis=1),
        NONFINITE: failed.reshape(shape).sum(axis=1).astype(float),
    }
    return Evaluation(fitness=ret.mean(axis=1), returns=ret, steps=steps, terms=terms)


def _run(
    controller: BatchController,
    envs: list[gym.Env],
    seeds: np.ndarray,
    n_ind: int,
    n_episodes: int,
    max_steps: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """Step all envs together; return per-env (return, torque term, fall term, ended by a
    non-finite output or observation) and total steps."""
    n = len(envs)
    obs = np.empty((n, N_OBS))
    for i, env in enumerate(envs):
        obs[i], _ = env.reset(seed=int(seeds[i]))
    returns = np.zeros(n)
    torque = np.zeros(n)
    fall = np.zeros(n)
    failed = np.zeros(n, dtype=bool)
    live = list(range(n))
    steps = 0
    for _ in range(max_steps):
        if not live:
            break
        out = np.asarray(controller(obs.reshape(n_ind, n_episodes, N_OBS).copy()), dtype=float)
        if out.shape != (n_ind, n_episodes, N_ACT):
            expected = (n_ind, n_episodes, N_ACT)
            raise ValueError(f"controller must return {expected}, got {out.shape}")
        actions = np.clip(out.reshape(n, N_ACT), -1.0, 1.0)
        finite = np.isfinite(out.reshape(n, N_ACT)).all(axis=1) & np.isfinite(obs).all(axis=1)
        if not finite[live].all():  # those envs end here, unstepped
            failed[[i for i in live if not finite[i]]] = True
            live = [i for i in live if finite[i]]
        still = []
        for i in live:
            o, r, terminated, _, _ = envs[i].step(actions[i])
            obs[i] = o
            returns[i] += r
            if _fell(envs[i]):
                fall[i] += FALL_REWARD
            else:
                torque[i] -= _TORQUE_COST * np.abs(actions[i]).sum()
            if not terminated:
                still.append(i)
        steps += len(live)
        live = still
    failed |= ~np.isfinite(obs).all(axis=1)  # a state gone non-finite on the last step
    return returns, torque, fall, failed, steps


def evaluate_env_reference(
    policy_fn: Callable[[np.ndarray], np.ndarray], seed: int, max_steps: int = MAX_STEPS
) -> tuple[float, int]:
    """Plain single-env loop through ``gym.make`` (with its TimeLimit): (return, steps).

    ``policy_fn`` maps one observation (24,) to 4 raw outputs, clipped to [-1, 1] as actions.
    """
    env = gym.make(ENV_ID, max_episode_steps=max_steps)
    try:
        obs, _ = env.reset(seed=int(seed))
        total, steps, done = 0.0, 0, False
        while not done:
            action = np.clip(np.asarray(policy_fn(obs), dtype=float), -1.0, 1.0)
            obs, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            steps += 1
            done = terminated or truncated
        return total, steps
    finally:
        env.close()


TASK = TaskSpec(
    name="bipedal", n_obs=N_OBS, n_out=N_ACT, evaluate=evaluate, env_id=ENV_ID,
    worst_fitness=worst_fitness, counters=(NONFINITE,),
    params_schema={"type": "object", "additionalProperties": False, "properties": {}},
    description="gymnasium BipedalWalker-v3 (Box2D), fitness = mean return",
)

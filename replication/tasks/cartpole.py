"""CartPole-v1 for a whole population at once, with gymnasium's exact semantics.

Physics, thresholds, reset distribution and reward follow gymnasium 1.x
``gymnasium/envs/classic_control/cartpole.py`` (Barto, Sutton & Anderson 1983; Euler
integration, tau = 0.02 s, 500-step limit of ``CartPole-v1``); ``tests/test_cartpole.py`` checks
it step for step against ``gymnasium.make("CartPole-v1")``. The network sees the float32
observation gymnasium returns; its single output is turned into an action by ``output > 0 -> 1``
(Ono 2023, Sec. 4.2).

Reward terms (both visible in ``Evaluation.terms``):
    balance  = 1 per step survived, the terminating step included (gymnasium's reward)
    position = -alpha * |x| per step, x the cart position after the step (Ono 2023, Eq. 2)
"""

from __future__ import annotations

import math

import numpy as np

from replication.tasks.base import BatchController, Evaluation, TaskSpec

GRAVITY = 9.8
MASSCART = 1.0
MASSPOLE = 0.1
TOTAL_MASS = MASSPOLE + MASSCART
LENGTH = 0.5  # half the pole's length
POLEMASS_LENGTH = MASSPOLE * LENGTH
FORCE_MAG = 10.0
TAU = 0.02
THETA_THRESHOLD = 12 * 2 * math.pi / 360
X_THRESHOLD = 2.4
MAX_STEPS = 500
N_OBS = 4


def reset_states(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Initial states ``(*shape, 4)`` uniform in [-0.05, 0.05], as gymnasium's ``reset``."""
    return rng.uniform(low=-0.05, high=0.05, size=(*shape, 4))


def _advance(s: np.ndarray, force: np.ndarray) -> None:
    """One Euler step of states ``s`` = (x, x_dot, theta, theta_dot) stacked first, in place.

    The same operations in the same order as gymnasium's ``CartPoleEnv.step``, so the results
    are bit-identical; in place on one (4, ...) array to keep the per-step overhead low.
    """
    x, x_dot, theta, theta_dot = s
    costheta = np.cos(theta)
    sintheta = np.sin(theta)
    temp = (force + POLEMASS_LENGTH * np.square(theta_dot) * sintheta) / TOTAL_MASS
    thetaacc = (GRAVITY * sintheta - costheta * temp) / (
        LENGTH * (4.0 / 3.0 - MASSPOLE * np.square(costheta) / TOTAL_MASS)
    )
    xacc = temp - POLEMASS_LENGTH * thetaacc * costheta / TOTAL_MASS
    x += TAU * x_dot
    x_dot += TAU * xacc
    theta += TAU * theta_dot
    theta_dot += TAU * thetaacc


def _terminated(s: np.ndarray) -> np.ndarray:
    return (np.abs(s[0]) > X_THRESHOLD) | (np.abs(s[2]) > THETA_THRESHOLD)


def step(state: np.ndarray, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One step of every cart, states ``(..., 4)``; returns the new states and ``terminated``."""
    s = np.moveaxis(np.array(state, dtype=np.float64), -1, 0).copy()
    _advance(s, np.where(action == 1, FORCE_MAG, -FORCE_MAG))
    return np.moveaxis(s, 0, -1), _terminated(s)


def rollout(
    controller: BatchController,
    initial_states: np.ndarray,
    rng: np.random.Generator,
    alpha: float = 0.0,
    max_steps: int = MAX_STEPS,
) -> Evaluation:
    """Run episodes from ``initial_states`` (P, E, 4) with ``controller``; masked when done.

    A finished episode keeps being integrated (cheaper than freezing it) but earns nothing.
    """
    n_pop, n_ep = initial_states.shape[:2]
    controller.reset(n_ep, rng)
    s = np.ascontiguousarray(np.moveaxis(initial_states.astype(np.float64), -1, 0))
    alive = np.ones((n_pop, n_ep), dtype=bool)
    balance = np.zeros((n_pop, n_ep))
    position = np.zeros((n_pop, n_ep))
    steps = 0
    for _ in range(max_steps):
        obs = np.moveaxis(s.astype(np.float32), 0, -1).astype(np.float64)
        force = np.where(controller(obs)[..., 0] > 0.0, FORCE_MAG, -FORCE_MAG)
        _advance(s, force)
        steps += int(np.count_nonzero(alive))
        balance += alive  # reward 1.0 on every step taken, the terminating one included
        if alpha:
            position -= alive * (alpha * np.abs(s[0].astype(np.float32).astype(np.float64)))  # Eq. (2)
        alive &= ~_terminated(s)
        if not alive.any():
            break
    returns = balance + position
    return Evaluation(
        fitness=returns.mean(axis=1),
        returns=returns,
        steps=steps,
        terms={"balance": balance.mean(axis=1), "position": position.mean(axis=1)},
    )


def evaluate(
    controller: BatchController,
    rng: np.random.Generator,
    n_episodes: int = 1,
    alpha: float = 0.0,
    max_steps: int = MAX_STEPS,
) -> Evaluation:
    """Evaluate a population on fresh episodes drawn from ``rng``; fitness = mean return."""
    states = reset_states(rng, (controller.n_individuals, n_episodes))
    return rollout(controller, states, rng, alpha=alpha, max_steps=max_steps)


TASK = TaskSpec(
    name="cartpole", n_obs=N_OBS, n_out=1, evaluate=evaluate, env_id="CartPole-v1",
    params_schema={"type": "object", "additionalProperties": False,
                   "properties": {"alpha": {"type": "number", "minimum": 0}}},
    description="CartPole-v1, batched; fitness = steps balanced - alpha * sum |x| (Ono 2023, Eq. 2)",
)

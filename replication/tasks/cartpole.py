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

from replication.tasks.base import BatchController, Evaluation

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


def step(state: np.ndarray, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One Euler step of every cart; returns the new states and the ``terminated`` flags."""
    x, x_dot, theta, theta_dot = np.moveaxis(state, -1, 0)
    force = np.where(action == 1, FORCE_MAG, -FORCE_MAG)
    costheta = np.cos(theta)
    sintheta = np.sin(theta)
    temp = (force + POLEMASS_LENGTH * np.square(theta_dot) * sintheta) / TOTAL_MASS
    thetaacc = (GRAVITY * sintheta - costheta * temp) / (
        LENGTH * (4.0 / 3.0 - MASSPOLE * np.square(costheta) / TOTAL_MASS)
    )
    xacc = temp - POLEMASS_LENGTH * thetaacc * costheta / TOTAL_MASS
    x = x + TAU * x_dot
    x_dot = x_dot + TAU * xacc
    theta = theta + TAU * theta_dot
    theta_dot = theta_dot + TAU * thetaacc
    new = np.stack((x, x_dot, theta, theta_dot), axis=-1)
    terminated = (x < -X_THRESHOLD) | (x > X_THRESHOLD) | (theta < -THETA_THRESHOLD) | (
        theta > THETA_THRESHOLD
    )
    return new, terminated


def rollout(
    controller: BatchController,
    initial_states: np.ndarray,
    rng: np.random.Generator,
    alpha: float = 0.0,
    max_steps: int = MAX_STEPS,
) -> Evaluation:
    """Run episodes from ``initial_states`` (P, E, 4) with ``controller``; masked when done."""
    n_pop, n_ep = initial_states.shape[:2]
    controller.reset(n_ep, rng)
    state = initial_states.astype(np.float64)
    alive = np.ones((n_pop, n_ep), dtype=bool)
    balance = np.zeros((n_pop, n_ep))
    position = np.zeros((n_pop, n_ep))
    steps = 0
    for _ in range(max_steps):
        obs = state.astype(np.float32).astype(np.float64)
        action = (controller(obs)[..., 0] > 0.0).astype(np.int64)
        new, terminated = step(state, action)
        state = np.where(alive[..., None], new, state)
        steps += int(alive.sum())
        balance += alive  # reward 1.0 on every step taken, the terminating one included
        position -= alive * alpha * np.abs(state[..., 0].astype(np.float32))  # Eq. (2)
        alive &= ~terminated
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

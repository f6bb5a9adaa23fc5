"""CartPole-v1 for a whole population at once, with gymnasium's exact semantics.

Physics, thresholds, reset distribution and reward follow gymnasium 1.x
``gymnasium/envs/classic_control/cartpole.py`` (Barto, Sutton & Anderson 1983; Euler
integration, tau = 0.02 s, 500-step limit of ``CartPole-v1``); ``tests/test_cartpole.py`` checks
it step for step against ``gymnasium.make("CartPole-v1")``. The network sees the float32
observation gymnasium returns; its single output is turned into an action by ``output > 0 -> 1``
(Ono 2023, Sec. 4.2).

Reward terms (visible in ``Evaluation.terms``):
    balance  = 1 per step survived, the terminating step included (gymnasium's reward)
    position = -alpha * |x| per step, x the cart position after the step (Ono 2023, Eq. 2)
    nonfinite = episodes ended by a non-finite network output (count, not mean)

Non-finite outputs: an episode whose network output is NaN or infinite ends at that step and
returns the worst fitness ``worst_fitness(alpha, max_steps)`` = min(0, max_steps * (1 - 2 alpha
X_THRESHOLD)) (its terms: balance 0, position that value): 0, no step balanced, for the studies'
alpha <= 0.1, and below every finite episode for any alpha (an episode earns 1 - alpha |x| on
each step it lasts, with |x| < 2 X_THRESHOLD). A finite output, however large, is an action
(output > 0 -> 1); the state cannot become non-finite (the force is +-FORCE_MAG).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from replication.protocols import BatchController, RowSelectable
from replication.tasks.base import NONFINITE, Evaluation, TaskSpec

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
COMPACT_EVERY = 10  # steps between checks for rows to drop (controllers with ``take``) ...
COMPACT_BELOW = 0.85  # ... dropped once at most this fraction of the rows has an episode left
# (0.5 until dropping rows became cheap, FlatPlan.take; 0.75-0.92 measured alike; rows are
# independent, so neither constant changes the result of a controller without random draws;
# an input scheme with random extras draws them for the rows kept, ``replication/inputs.py``)
N_OBS = 4


def worst_fitness(alpha: float = 0.0, max_steps: int = MAX_STEPS) -> float:
    """The return of an episode ended by a non-finite output (module docstring)."""
    return min(0.0, max_steps * (1.0 - 2.0 * alpha * X_THRESHOLD))


def reset_states(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    """Initial states ``(*shape, 4)`` uniform in [-0.05, 0.05], as gymnasium's ``reset``."""
    return rng.uniform(low=-0.05, high=0.05, size=(*shape, 4))


def advance(s: np.ndarray, force: np.ndarray, work: np.ndarray | None = None) -> None:
    """One Euler step of states ``s`` = (x, x_dot, theta, theta_dot) stacked first, in place.

    The same operations in the same order as gymnasium's ``CartPoleEnv.step`` (only ``+`` and
    ``*`` operands swapped, which IEEE arithmetic gives bit for bit), so the results are
    bit-identical; in place, in the scratch rows ``work`` (5, ...) if given, and the position
    and velocity updates of the two axes one call each, to keep the per-step overhead low.
    """
    w = np.empty((5, *s.shape[1:])) if work is None else work
    cos, sin, temp = w[0], w[1], w[2]
    acc = w[3:5]  # (xacc, thetaacc)
    theta, theta_dot = s[2], s[3]
    np.cos(theta, out=cos)
    np.sin(theta, out=sin)
    np.square(theta_dot, out=temp)  # temp = (force + PML * theta_dot**2 * sin) / M
    temp *= POLEMASS_LENGTH
    temp *= sin
    temp += force
    temp /= TOTAL_MASS
    thetaacc = acc[1]  # (G * sin - cos * temp) / (L * (4/3 - m * cos**2 / M))
    np.multiply(sin, GRAVITY, out=thetaacc)
    np.multiply(cos, temp, out=sin)
    thetaacc -= sin
    np.square(cos, out=sin)
    sin *= MASSPOLE
    sin /= TOTAL_MASS
    np.subtract(4.0 / 3.0, sin, out=sin)
    sin *= LENGTH
    thetaacc /= sin
    np.multiply(thetaacc, POLEMASS_LENGTH, out=sin)  # xacc = temp - PML * thetaacc * cos / M
    sin *= cos
    sin /= TOTAL_MASS
    np.subtract(temp, sin, out=acc[0])
    np.multiply(s[1::2], TAU, out=w[0:2])  # x += TAU * x_dot; theta += TAU * theta_dot
    s[0::2] += w[0:2]
    acc *= TAU  # x_dot += TAU * xacc; theta_dot += TAU * thetaacc
    s[1::2] += acc


_THRESHOLDS = np.array([X_THRESHOLD, THETA_THRESHOLD])[:, None, None]


def _terminated(s: np.ndarray) -> np.ndarray:
    return (np.abs(s[0]) > X_THRESHOLD) | (np.abs(s[2]) > THETA_THRESHOLD)


def step(state: np.ndarray, action: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One step of every cart, states ``(..., 4)``; returns the new states and ``terminated``."""
    s = np.moveaxis(np.array(state, dtype=np.float64), -1, 0).copy()
    advance(s, np.where(action == 1, FORCE_MAG, -FORCE_MAG))
    return np.moveaxis(s, 0, -1), _terminated(s)


class _Buffers:
    """Scratch arrays of one batch size: the observation (float32, and as float64, pins first)
    and the physics' scratch rows, so a step allocates little."""

    def __init__(self, shape: tuple[int, ...]) -> None:
        self.obs32 = np.empty((N_OBS, *shape), dtype=np.float32)
        self.obs64 = np.empty((N_OBS, *shape))
        self.obs = self.obs64.transpose(*range(1, len(shape) + 1), 0)  # (P, E, 4) view
        self.work = np.empty((5, *shape))
        self.out = np.empty((2, *shape), dtype=bool)


def _simulate(controller: BatchController, initial_states: np.ndarray,
              rng: np.random.Generator | None, alpha: float, max_steps: int
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reward terms ``(balance, position)``, each (P, E), of episodes from ``initial_states``,
    and which episodes a non-finite output ended (P, E) (their terms up to that step).

    A finished episode keeps being integrated (cheaper than freezing it) but earns nothing.
    Every operation is elementwise per (individual, episode), so a row's terms do not depend
    on the other rows of the batch (what :func:`evaluate_many` relies on). A controller with
    ``take(rows)`` (a stack of populations, ``replication.nets.concat``; a NEAT population
    behind an input scheme, ``replication/inputs.py``) is compacted: every ``COMPACT_EVERY`` steps,
    once at most ``COMPACT_BELOW`` of its rows have an episode left, only those go on (most
    rows die long before the last).
    The network sees the observation as a (P, E, 4) view of a pins-first array, which
    ``CompiledPopulation.forward`` reads without a copy.
    """
    n_pop, n_ep = initial_states.shape[:2]
    controller.reset(n_ep, rng)
    s = np.ascontiguousarray(np.moveaxis(initial_states.astype(np.float64), -1, 0))
    alive = np.ones((n_pop, n_ep), dtype=bool)
    balance = np.zeros((n_pop, n_ep))
    position = np.zeros((n_pop, n_ep))
    failed = np.zeros((n_pop, n_ep), dtype=bool)
    full_balance, full_position, full_failed = balance, position, failed
    rows = np.arange(n_pop)
    compact = isinstance(controller, RowSelectable)
    buf = _Buffers((n_pop, n_ep))
    for t in range(max_steps):
        np.copyto(buf.obs32, s, casting="same_kind")  # gymnasium's float32 observation
        np.copyto(buf.obs64, buf.obs32)
        out = controller(buf.obs)[..., 0]
        if not np.isfinite(out).all():  # one check per step; the episodes hit end here
            bad = ~np.isfinite(out) & alive
            failed |= bad
            alive &= ~bad
        force = np.where(out > 0.0, FORCE_MAG, -FORCE_MAG)
        advance(s, force, buf.work)
        balance += alive  # reward 1.0 on every step taken, the terminating one included
        if alpha:
            position -= alive * (alpha * np.abs(s[0].astype(np.float32).astype(np.float64)))  # Eq. (2)
        over = buf.out  # alive &= ~((|x| > X_THRESHOLD) | (|theta| > THETA_THRESHOLD))
        np.greater(np.abs(s[0::2], out=buf.work[:2]), _THRESHOLDS, out=over)
        np.logical_or(over[0], over[1], out=over[0])
        np.greater(alive, over[0], out=alive)
        if not alive.any():
            break
        if compact and t % COMPACT_EVERY == COMPACT_EVERY - 1:
            keep = np.flatnonzero(alive.any(axis=1))
            if len(keep) <= COMPACT_BELOW * len(rows):  # the dropped rows' terms are final
                full_balance[rows], full_position[rows] = balance, position
                full_failed[rows] = failed
                rows, s, alive = rows[keep], np.ascontiguousarray(s[:, keep]), alive[keep]
                balance, position, failed = balance[keep], position[keep], failed[keep]
                controller = controller.take(keep)
                buf = _Buffers((len(rows), n_ep))
    full_balance[rows], full_position[rows] = balance, position
    full_failed[rows] = failed
    return full_balance, full_position, full_failed


def _evaluation(balance: np.ndarray, position: np.ndarray, failed: np.ndarray,
                worst: float) -> Evaluation:
    """The Evaluation of reward terms (P, E), failed episodes scored ``worst``; steps simulated
    = steps balanced, summed (exact)."""
    steps = int(balance.sum())
    if failed.any():
        balance, position = np.where(failed, 0.0, balance), np.where(failed, worst, position)
    returns = balance + position
    return Evaluation(
        fitness=returns.mean(axis=1),
        returns=returns,
        steps=steps,
        terms={"balance": balance.mean(axis=1), "position": position.mean(axis=1),
               NONFINITE: failed.sum(axis=1).astype(float)},
    )


def rollout(
    controller: BatchController,
    initial_states: np.ndarray,
    rng: np.random.Generator,
    alpha: float = 0.0,
    max_steps: int = MAX_STEPS,
) -> Evaluation:
    """Run episodes from ``initial_states`` (P, E, 4) with ``controller``; masked when done."""
    return _evaluation(*_simulate(controller, initial_states, rng, alpha, max_steps),
                       worst_fitness(alpha, max_steps))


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


def evaluate_many(
    controller: BatchController,
    sizes: Sequence[int],
    rngs: Sequence[np.random.Generator],
    n_episodes: int = 1,
    alpha: float = 0.0,
    max_steps: int = MAX_STEPS,
) -> list[Evaluation]:
    """Several populations stacked in ``controller`` (``sizes[i]`` rows each, in order), each
    on episodes drawn from its own ``rngs[i]``, in one rollout: population i gets exactly what
    ``evaluate`` gives it alone (same draws; rows are independent). ``controller`` must be
    stateless (its ``reset`` draws nothing), as a concatenation of feed-forward nets is."""
    states = np.concatenate([reset_states(rng, (n, n_episodes)) for n, rng in zip(sizes, rngs)])
    balance, position, failed = _simulate(controller, states, None, alpha, max_steps)
    ends, worst = np.cumsum(sizes), worst_fitness(alpha, max_steps)
    return [_evaluation(balance[a:b], position[a:b], failed[a:b], worst)
            for a, b in zip(ends - sizes, ends)]


TASK = TaskSpec(
    name="cartpole", n_obs=N_OBS, n_out=1, evaluate=evaluate, env_id="CartPole-v1",
    evaluate_many=evaluate_many, worst_fitness=worst_fitness, counters=(NONFINITE,),
    params_schema={"type": "object", "additionalProperties": False,
                   "properties": {"alpha": {"type": "number", "minimum": 0}}},
    description="CartPole-v1, batched; fitness = steps balanced - alpha * sum |x| (Ono 2023, Eq. 2)",
)

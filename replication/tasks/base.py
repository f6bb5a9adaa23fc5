"""What every batched task evaluator shares: the result record and the task's declaration.

Tasks score populations given as controllers of ``replication.protocols``.

Non-finite values are never scored silently: every task ends an episode in which a network
output or the simulator state becomes NaN or infinite (or a score overflows), gives it the
task's worst return (``TaskSpec.worst_fitness``, documented in the task's module), and counts
it in the term ``NONFINITE`` (one of every task's ``counters``, so one log column of that name
in every trial), so a trial goes on with finite fitness values and the failures stay visible.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

#: the counter (``Evaluation.terms`` entry and log column) of episodes ended by a non-finite
#: network output or simulator state, in every task
NONFINITE = "nonfinite"


@dataclass(frozen=True)
class Evaluation:
    """Result of evaluating a population: higher fitness is better.

    ``fitness`` is the mean return over episodes per individual, ``returns`` the per-episode
    returns ``(P, E)``, ``steps`` the environment steps actually simulated (the budget counter),
    ``terms`` the summed reward terms per individual (every reward term stays visible).
    """

    fitness: np.ndarray
    returns: np.ndarray
    steps: int
    terms: dict[str, np.ndarray] = field(default_factory=dict)


class LinearController:
    """Fixed linear controller ``out = obs @ W.T + b`` per individual (tests and benchmarks)."""

    def __init__(self, weights: np.ndarray, bias: np.ndarray | None = None) -> None:
        self.weights = np.asarray(weights, dtype=float)  # (P, n_out, n_obs)
        self.bias = np.zeros(self.weights.shape[:2]) if bias is None else np.asarray(bias, float)
        self.n_individuals = self.weights.shape[0]

    def reset(self, n_episodes: int, rng: np.random.Generator) -> None:
        """Stateless: nothing to reset."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.einsum("pej,pkj->pek", obs, self.weights) + self.bias[:, None, :]


@dataclass(frozen=True)
class TaskSpec:
    """What a task module declares (as ``TASK``) so the runner can use it without knowing it.

    ``evaluate(controller, rng, n_episodes, **task_params[, max_steps=...])`` scores a whole
    population (``controller.n_individuals``) on ``n_episodes`` episodes drawn from ``rng`` and
    returns an :class:`Evaluation`; ``max_steps`` is passed only when the budget sets it.
    ``params_schema`` is the JSON schema of the condition's ``task_params`` (an object schema
    with ``additionalProperties: false``), ``env_id`` the gymnasium id of the one-episode env.
    ``counters`` names entries of ``Evaluation.terms`` that count failures per individual
    (summed over its episodes: non-finite outputs or states, objects through walls); the runner
    logs their totals per generation as extra log columns and in the trial summary. Every task
    declares ``NONFINITE`` among them (checked here).
    ``worst_fitness(**task_params[, max_steps=...])`` (keyword arguments as ``evaluate``'s,
    without the controller, rng and episodes) is the return an episode with a non-finite
    output or state gets, so an individual whose every episode failed has this fitness.
    ``evaluate_many(controller, sizes, rngs, n_episodes, **task_params[, max_steps=...])``
    (optional) evaluates several populations stacked in one controller whose ``reset`` draws
    nothing (``sizes[i]`` rows each), population i on episodes from its own ``rngs[i]``, in
    one batched run, and
    returns one :class:`Evaluation` per population, each exactly what ``evaluate`` gives it
    alone; ``replication.lockstep`` uses it to step a job's seeds together.
    ``data_files``: the files the task reads (its task sets); their bytes enter the
    fingerprint of every trial of the task. ``check_data(path)`` (optional) reads one of them
    as the task will and raises ``ValueError`` naming it if it is corrupt: the study config's
    validation runs it on each, so a bad data file fails ``snakemake -n``.
    """

    name: str
    n_obs: int
    n_out: int
    evaluate: Callable[..., Evaluation]
    params_schema: dict
    worst_fitness: Callable[..., float]
    env_id: str | None = None
    description: str = ""
    counters: tuple[str, ...] = (NONFINITE,)
    data_files: tuple[Path, ...] = ()
    check_data: Callable[[Path], None] | None = None
    evaluate_many: Callable[..., list[Evaluation]] | None = None

    def __post_init__(self) -> None:
        if NONFINITE not in self.counters:
            raise ValueError(f"task {self.name}: counters {self.counters} lack {NONFINITE!r}")

"""XOR, the thesis's check of both implementations (Sec. 6.3): a 2-3-1 net must reproduce XOR.

Inputs and targets in {-1, +1} (tanh units; assumption 14): XOR(a, b) = +1 iff a != b. One
episode presents the four patterns once (episodes are identical: the task is deterministic).
Fitness = 1 - MSE / 4 in [0, 1]; solved = every |error| < 0.5. Since MSE < 1/16 forces every
squared error below 1/4, fitness > 1 - 1/64 = 0.984375 (``SOLVED_FITNESS``) implies solved,
so a method's ``target_fitness`` at that value stops a run only when XOR is solved.

Reward terms: ``mse`` and ``solved`` (1.0 or 0.0) per individual, ``nonfinite`` its episodes
with a NaN or infinite output or squared error (an output beyond ~1e154 overflows): those score
the worst fitness ``WORST_FITNESS`` = 0 (mse 4, every output at the wrong extreme of tanh's
[-1, 1]: the lowest a tanh output unit can score; a finite output outside [-1, 1] is scored as
it is and can score lower).
"""

from __future__ import annotations

import numpy as np

from replication.protocols import BatchController
from replication.tasks.base import NONFINITE, Evaluation, TaskSpec

PATTERNS = np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]])
TARGETS = np.array([-1.0, 1.0, 1.0, -1.0])
SOLVED_FITNESS = 1.0 - 1.0 / 64.0
WORST_FITNESS = 0.0


def worst_fitness(max_steps: int | None = None) -> float:
    """The fitness of an individual with a non-finite output or error (module docstring)."""
    return WORST_FITNESS


def evaluate(controller: BatchController, rng: np.random.Generator, n_episodes: int = 1,
             max_steps: int | None = None) -> Evaluation:
    """Score every individual on the four XOR patterns (``max_steps`` is accepted and unused)."""
    n = controller.n_individuals
    controller.reset(4, rng)
    out = np.asarray(controller(np.broadcast_to(PATTERNS, (n, 4, 2)).copy()))[..., 0]
    with np.errstate(over="ignore", invalid="ignore"):
        err = out - TARGETS
        mse = np.mean(err**2, axis=1)
    bad = ~np.isfinite(mse)  # a NaN or infinite output, or an overflow
    mse = np.where(bad, 4.0 * (1.0 - WORST_FITNESS), mse)
    fitness = np.where(bad, WORST_FITNESS, 1.0 - mse / 4.0)
    solved = (np.all(np.abs(err) < 0.5, axis=1) & ~bad).astype(float)
    n_ep = max(n_episodes, 1)
    return Evaluation(fitness=fitness, returns=np.repeat(fitness[:, None], n_ep, 1),
                      steps=4 * n * n_ep, terms={"mse": mse, "solved": solved,
                                                 NONFINITE: n_ep * bad.astype(float)})


TASK = TaskSpec(
    name="xor",
    n_obs=2,
    n_out=1,
    evaluate=evaluate,
    worst_fitness=worst_fitness,
    counters=(NONFINITE,),
    params_schema={"type": "object", "additionalProperties": False, "properties": {}},
    env_id=None,
    description="XOR with a 2-3-1 network (thesis Sec. 6.3 implementation check)",
)

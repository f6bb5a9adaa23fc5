"""XOR, the thesis's check of both implementations (Sec. 6.3): a 2-3-1 net must reproduce XOR.

Inputs and targets in {-1, +1} (tanh units; assumption 14): XOR(a, b) = +1 iff a != b. One
episode presents the four patterns once (episodes are identical: the task is deterministic).
Fitness = 1 - MSE / 4 in [0, 1]; solved = every |error| < 0.5. Since MSE < 1/16 forces every
squared error below 1/4, fitness > 1 - 1/64 = 0.984375 (``SOLVED_FITNESS``) implies solved,
so a method's ``target_fitness`` at that value stops a run only when XOR is solved.

Reward terms: ``mse`` and ``solved`` (1.0 or 0.0) per individual.
"""

from __future__ import annotations

import numpy as np

from replication.protocols import BatchController
from replication.tasks.base import Evaluation, TaskSpec

PATTERNS = np.array([[-1.0, -1.0], [-1.0, 1.0], [1.0, -1.0], [1.0, 1.0]])
TARGETS = np.array([-1.0, 1.0, 1.0, -1.0])
SOLVED_FITNESS = 1.0 - 1.0 / 64.0


def evaluate(controller: BatchController, rng: np.random.Generator, n_episodes: int = 1,
             max_steps: int | None = None) -> Evaluation:
    """Score every individual on the four XOR patterns (``max_steps`` is accepted and unused)."""
    n = controller.n_individuals
    controller.reset(4, rng)
    out = np.asarray(controller(np.broadcast_to(PATTERNS, (n, 4, 2)).copy()))[..., 0]
    err = np.where(np.isfinite(out), out, 0.0) - TARGETS  # a NaN output counts as 0
    mse = np.mean(err**2, axis=1)
    fitness = 1.0 - mse / 4.0
    solved = np.all(np.abs(err) < 0.5, axis=1).astype(float)
    return Evaluation(fitness=fitness, returns=np.repeat(fitness[:, None], max(n_episodes, 1), 1),
                      steps=4 * n * max(n_episodes, 1), terms={"mse": mse, "solved": solved})


TASK = TaskSpec(
    name="xor",
    n_obs=2,
    n_out=1,
    evaluate=evaluate,
    params_schema={"type": "object", "additionalProperties": False, "properties": {}},
    env_id=None,
    description="XOR with a 2-3-1 network (thesis Sec. 6.3 implementation check)",
)

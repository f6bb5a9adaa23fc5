"""Collective gathering (Jang 2015, NEAT vs SANE): a batched population evaluator and ``TASK``.

The world is ``gathering.world`` (Chipmunk's step compiled, ``gathering.engine``), the sensors ``gathering.sensors``, the score and
the gymnasium env ``replication/Gathering-v0`` ``gathering_env``. One controller is copied to
every robot of a team (homogeneous teams, sec. 3.5): the controller sees the robots as the
episode axis, ``obs (P, E * R, 11) -> outputs (P, E * R, 2)`` (individual p, episode e, robot
r at column ``e * R + r``), and its sigmoid outputs o drive the wheels as u = 2 o - 1.

``evaluate`` draws ``n_episodes`` layouts from ``rng`` and plays every individual on the same
layouts (common random numbers within a generation; a fresh draw each call). Fitness = mean
team score over the episodes (``gathering_env``, Eq. (S)); ``terms`` holds the efficiency
("% of maximum efficiency"), the time bonus, boxes brought home, and the counts of episodes
ended by a body pushed through a wall (``escaped``) or by a NaN or infinite network output or
world state (``nonfinite``): those score the worst a layout allows, -100 |V_trash| / V_res
(``gathering_env``), so an individual whose every episode failed has the mean of that over
its layouts (``worst_fitness``: the lowest over the task's object mix, -100 * trash / resource
value, the same for every layout of it).
With ``REPLICATION_WORKERS`` = n > 1 (``replication.workers``) the individuals are split
into n contiguous blocks whose episodes run in n processes; the results are the same bytes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from replication.protocols import BatchController, GatheringWorlds
from replication.tasks.base import NONFINITE, Evaluation, TaskSpec
from replication.tasks.gathering.constants import ENVIRONMENTS
from replication.tasks.gathering.env import ENV_ID, rollout, worst_score
from replication.tasks.gathering.sensors import N_OBS
from replication.tasks.gathering.world import (
    Arena,
    Layout,
    Worlds,
    box_values,
    object_list,
    random_layout,
)
from replication.workers import blocks, map_blocks, take_individuals, workers_from_env

N_OUT = 2
COUNTERS = ("escaped", NONFINITE)  # episodes caught failing (worst score), summed per individual
DEFAULTS: dict[str, Any] = {"environment": 1, "n_robots": 4, "arena_size": 10.0, "wait_steps": 30,
                            "objects": None}
MAX_STEPS = 300

PARAMS_SCHEMA = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "environment": {"enum": [1, 2, 3], "description": "Table 1 object mix"},
        "n_robots": {"type": "integer", "minimum": 1, "description": "robots per team"},
        "arena_size": {"type": "number", "exclusiveMinimum": 0, "description": "side of the square arena (m)"},
        "wait_steps": {"type": "integer", "minimum": 0, "description": "steps a gripper waits for help"},
        "objects": {"type": "array", "minItems": 6, "maxItems": 6, "items": {"type": "integer", "minimum": 0},
                    "description": "resource/trash counts small, medium, large (overrides environment)"},
    },
}


def check_params(params: dict) -> dict:
    """Task parameters with defaults filled; ``ValueError`` naming the first bad key."""
    unknown = sorted(set(params) - set(DEFAULTS))
    if unknown:
        raise ValueError(f"unknown gathering task parameter {unknown[0]!r}; known: {', '.join(DEFAULTS)}")
    p = {**DEFAULTS, **params}
    if p["environment"] not in ENVIRONMENTS:
        raise ValueError(f"environment: must be 1, 2 or 3, got {p['environment']!r}")
    if not isinstance(p["n_robots"], (int, np.integer)) or p["n_robots"] < 1:
        raise ValueError(f"n_robots: a team needs at least 1 robot, got {p['n_robots']!r}")
    if not p["arena_size"] > 0:
        raise ValueError(f"arena_size: must be > 0, got {p['arena_size']!r}")
    if not isinstance(p["wait_steps"], (int, np.integer)) or p["wait_steps"] < 0:
        raise ValueError(f"wait_steps: must be an integer >= 0, got {p['wait_steps']!r}")
    if p["objects"] is not None:
        obj = list(p["objects"])
        if len(obj) != 6 or any((not isinstance(v, (int, np.integer))) or v < 0 for v in obj):
            raise ValueError(f"objects: need 6 non-negative integer counts, got {p['objects']!r}")
        if obj[0] + obj[2] + obj[4] == 0:
            raise ValueError("objects: at least one resource is needed (the score divides by its value)")
        p["objects"] = tuple(obj)
    return p


def counts_of(p: dict) -> tuple[tuple[int, int], ...]:
    """((res, trash) small, medium, large) of checked parameters."""
    if p["objects"] is None:
        return ENVIRONMENTS[p["environment"]]
    o = p["objects"]
    return ((o[0], o[1]), (o[2], o[3]), (o[4], o[5]))


def arena_of(p: dict) -> Arena:
    """Square arena with the home strip: half the side wide, a fifth of it deep."""
    s = float(p["arena_size"])
    return Arena(s, 0.5 * s, 0.2 * s)


def worst_fitness(max_steps: int = MAX_STEPS, **task_params: Any) -> float:
    """The score of an episode ended by a non-finite output or state (module docstring)."""
    return float(worst_score(box_values(*object_list(counts_of(check_params(task_params))))))


def evaluate(controller: BatchController, rng: np.random.Generator, n_episodes: int = 1,
             max_steps: int = MAX_STEPS, **task_params: Any) -> Evaluation:
    """Score every individual's team on ``n_episodes`` layouts drawn from ``rng`` (see module doc)."""
    if n_episodes < 1:
        raise ValueError(f"n_episodes: must be >= 1, got {n_episodes}")
    if max_steps < 1:
        raise ValueError(f"max_steps: must be >= 1, got {max_steps}")
    p = check_params(task_params)
    arena, counts, n_r = arena_of(p), counts_of(p), int(p["n_robots"])
    layouts = [random_layout(rng, arena, n_r, counts) for _ in range(n_episodes)]
    n_pop = controller.n_individuals
    controller.reset(n_episodes * n_r, rng)  # once, here: the workers get the reset copies
    jobs = [(take_individuals(controller, lo, hi), layouts, arena, int(p["wait_steps"]), int(max_steps))
            for lo, hi in blocks(n_pop, workers_from_env())]
    parts = map_blocks(play_block, jobs)
    shaped = {k: np.concatenate([np.asarray(part[k], dtype=float) for part in parts])
              .reshape(n_pop, n_episodes) for k in parts[0] if k != "steps"}
    returns = shaped.pop("score")
    terms = {k: v.sum(axis=1) if k in COUNTERS else v.mean(axis=1) for k, v in shaped.items()}
    return Evaluation(fitness=returns.mean(axis=1), returns=returns,
                      steps=sum(int(part["steps"]) for part in parts), terms=terms)


def play_block(controller: BatchController, layouts: list[Layout], arena: Arena, wait_steps: int,
               max_steps: int, worlds: Callable[[list[Layout], Arena, int], GatheringWorlds] = Worlds
               ) -> dict[str, np.ndarray | int]:
    """Episodes of every individual of ``controller`` on every layout, stepped together (one
    network batch per step); the rollout's per-world results, individual-major. ``worlds``:
    the world to play in (the bench passes the pymunk reference)."""
    n_pop, n_episodes, n_r = controller.n_individuals, len(layouts), len(layouts[0].robots)

    def policy(obs: np.ndarray) -> np.ndarray:
        out = controller(obs.reshape(n_pop, n_episodes * n_r, N_OBS))
        return np.asarray(out, dtype=np.float64).reshape(n_pop * n_episodes, n_r, N_OUT)

    return rollout(policy, [lay for _ in range(n_pop) for lay in layouts], arena, wait_steps, max_steps,
                   worlds)


TASK = TaskSpec(
    name="gathering",
    n_obs=N_OBS,
    n_out=N_OUT,
    evaluate=evaluate,
    params_schema=PARAMS_SCHEMA,
    env_id=ENV_ID,
    counters=COUNTERS,
    worst_fitness=worst_fitness,
    description="Collective gathering with 1/2/3-pusher boxes and trash (Jang 2015), Chipmunk's solver compiled",
)

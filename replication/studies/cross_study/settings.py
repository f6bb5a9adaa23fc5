"""cross_study: the normalisation anchors of every task, computed by the tasks' own code.

Per task, ``zero`` is the fitness of the zero-output controller (every output 0 at every step:
CartPole always pushes left, XOR answers 0, servoing does not move, the robot-ball robot stands
still, the gathering robots reverse at full speed) and ``best`` the best known fitness
(``experiments/cross_study/best_known.csv``; servoing's is computed here: the per-task best
translation of the servoing baselines). The analysis maps ``zero`` to 0 and ``best`` to 1.
The zero controller runs ``ANCHOR_EPISODES`` episodes with the task parameters of the study
config and the quick scale's ``max_steps`` (its fitness does not depend on the step cap: it
fails, stands or collects nothing before any cap of this study), seeded from the study name.

Written by ``python -m replication settings cross_study`` (Snakemake rule ``settings``).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from replication.config import conditions
from replication.nets.fixed import FixedNetworks, n_params
from replication.paths import EXPERIMENTS
from replication.trial import seed_sequence, stream

STUDY = "cross_study"
#: episodes of the zero-output controller per task (it is deterministic on CartPole, XOR and
#: servoing; on robot-ball and gathering its score depends on the drawn layouts)
ANCHOR_EPISODES = 20


def task_conditions(scale: str = "quick") -> dict:
    """One condition per task (the first in the config); every condition of a task has the
    same task parameters, episodes and steps (``ValueError`` otherwise: the cells would not
    be comparable)."""
    by_task: dict = {}
    for c in conditions(STUDY, scale):
        first = by_task.setdefault(c.task, c)
        same = (dict(first.task_params), first.episodes, first.max_steps, first.max_evaluations)
        if (dict(c.task_params), c.episodes, c.max_steps, c.max_evaluations) != same:
            raise ValueError(f"{STUDY}: condition {c.name!r} differs from {first.name!r} in task "
                             "parameters, episodes, steps or budget")
    return by_task


def zero_fitness(cond, episodes: int = ANCHOR_EPISODES) -> float:
    """Mean fitness of the zero-output controller on the condition's task."""
    spec = cond.task_spec
    zero = FixedNetworks(np.zeros((1, n_params(spec.n_obs, 0, spec.n_out))), spec.n_obs, 0, spec.n_out)
    rng = stream(seed_sequence(STUDY, f"anchor_{cond.task}", 0), 0)
    kwargs = dict(cond.task_params)
    if cond.max_steps is not None:
        kwargs["max_steps"] = cond.max_steps
    return float(spec.evaluate(zero, rng, n_episodes=episodes, **kwargs).fitness[0])


def servoing_best(task_params: dict) -> float:
    """F of the per-task best translation on the condition's task set (the servoing baselines)."""
    from replication.studies.eant2_servoing.baselines import best_translation, summarise
    from replication.tasks.servoing.data import load_tasks

    tasks = load_tasks(task_params.get("split", "train"))
    kwargs = {"penalty": task_params["penalty"]} if "penalty" in task_params else {}
    return summarise(tasks, best_translation(tasks), **kwargs)["F"]


def anchors(scale: str = "quick") -> pd.DataFrame:
    """task, zero, best and the basis of best, one row per task in config order."""
    known = pd.read_csv(EXPERIMENTS / STUDY / "best_known.csv").set_index("task")
    rows = []
    for task, cond in task_conditions(scale).items():
        if task not in known.index:
            raise ValueError(f"{EXPERIMENTS / STUDY / 'best_known.csv'}: no row for task {task!r}")
        best = servoing_best(dict(cond.task_params)) if task == "servoing" else float(known.loc[task, "best"])
        rows.append({"task": task, "zero": zero_fitness(cond), "best": best,
                     "zero_basis": f"zero-output controller, {ANCHOR_EPISODES} episodes",
                     "best_basis": known.loc[task, "basis"]})
    return pd.DataFrame(rows)


def tables(scale: str = "quick") -> dict[str, pd.DataFrame]:
    """The anchors table."""
    return {"anchors": anchors(scale)}

"""The task registry: name -> module declaring ``TASK`` (a :class:`~replication.tasks.base.TaskSpec`),
and the gymnasium envs of the tasks, registered by id with string entry points.

One package per task family (``classic_control``, ``locomotion``, ``servoing``, ``robot_ball``,
``gathering``, ``supervised``), as gymnasium's ``envs/<family>/``. Adding a task: write its
module ending with ``TASK = TaskSpec(...)``, add one line to ``TASKS`` and, if it has a
gymnasium env, one line to ``ENVS``; its ``TaskSpec`` names the worst fitness that
non-finite outputs or states get and counts them in ``tasks.base.NONFINITE``
(``tasks/base.py``). Modules are imported on first use only.

``import replication`` registers ``ENVS`` (gymnasium 1.x loads no plugin entry points), so
``gymnasium.make("replication/A1-v0")`` works after it, and
``gymnasium.make("replication:replication/A1-v0")`` in a fresh interpreter.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the registry itself imports no task
    from replication.tasks.base import TaskSpec

TASKS: dict[str, str] = {
    "cartpole": "replication.tasks.classic_control.cartpole",
    "a1": "replication.tasks.locomotion.a1",
    "bipedal": "replication.tasks.locomotion.bipedal",
    "servoing": "replication.tasks.servoing.task",
    "robot_ball": "replication.tasks.robot_ball.task",
    "xor": "replication.tasks.supervised.xor",
    "gathering": "replication.tasks.gathering.task",
}

#: gymnasium id -> string entry point (``module:Class``): registering imports no task code. The
#: one declaration of each id: the env's module reads its own (:func:`env_id`), and so does its
#: ``TaskSpec.env_id``.
ENVS: dict[str, str] = {
    "replication/A1-v0": "replication.tasks.locomotion.a1:A1Env",
    "replication/Servoing-v0": "replication.tasks.servoing.task:ServoingEnv",
    "replication/RobotBall-v0": "replication.tasks.robot_ball.env:RobotBallEnv",
    "replication/Gathering-v0": "replication.tasks.gathering.env:GatheringEnv",
}


def register_envs() -> None:
    """Register every env of ``ENVS`` with gymnasium (idempotent)."""
    import gymnasium

    for env_id, entry_point in ENVS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point=entry_point)


def env_id(entry_point: str) -> str:
    """The gymnasium id of the env class ``entry_point`` (``module:Class``), from :data:`ENVS`;
    ``ValueError`` for a class registered under no id."""
    ids = [i for i, e in ENVS.items() if e == entry_point]
    if len(ids) != 1:
        raise ValueError(f"{entry_point}: registered under {len(ids)} ids in replication.tasks.ENVS")
    return ids[0]


def get_task(name: str) -> TaskSpec:
    """The registered task ``name``; ``ValueError`` naming the known ones otherwise."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; known: {', '.join(sorted(TASKS))}")
    return importlib.import_module(TASKS[name]).TASK


def task_module(name: str) -> str:
    """The module that implements task ``name`` (for the code fingerprint)."""
    get_task(name)
    return TASKS[name]

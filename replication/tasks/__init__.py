"""The task registry: name -> module declaring ``TASK`` (a :class:`~replication.tasks.base.TaskSpec`).

Adding a task: write ``replication/tasks/<name>.py`` ending with ``TASK = TaskSpec(...)`` and
add one line here. Modules are imported on first use only.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the registry itself imports no task
    from replication.tasks.base import TaskSpec

TASKS: dict[str, str] = {
    "cartpole": "replication.tasks.cartpole",
    "a1": "replication.tasks.a1",
    "bipedal": "replication.tasks.bipedal",
    "servoing": "replication.tasks.servoing",
    "robot_ball": "replication.tasks.robot_ball",
    "xor": "replication.tasks.xor",
    "gathering": "replication.tasks.gathering",
}


def get_task(name: str) -> "TaskSpec":
    """The registered task ``name``; ``ValueError`` naming the known ones otherwise."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; known: {', '.join(sorted(TASKS))}")
    return importlib.import_module(TASKS[name]).TASK


def task_module(name: str) -> str:
    """The module that implements task ``name`` (for the code fingerprint)."""
    get_task(name)
    return TASKS[name]

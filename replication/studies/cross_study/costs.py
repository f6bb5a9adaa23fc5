"""cross_study: the unit each condition's work is counted in (``replication.costs``).

The units themselves are data: ``experiments/cross_study/units.csv``, beside the budgets."""

from __future__ import annotations

from replication.config import Condition

STUDY = "cross_study"
#: the tasks of the study, each with its own unit (their evaluations cost very differently)
TASKS = ("cartpole", "xor", "servoing", "robot_ball", "gathering")
KIND = {"cartpole": "evaluations", "xor": "evaluations", "servoing": "evaluations",
         "robot_ball": "steps", "gathering": "steps"}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return f"{cond.task}_{KIND[cond.task]}"


"""cross_study: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "cross_study"
#: the tasks of the study, each with its own unit (their evaluations cost very differently)
TASKS = ("cartpole", "xor", "servoing", "robot_ball", "gathering")
KIND = {"cartpole": "evaluations", "xor": "evaluations", "servoing": "evaluations",
         "robot_ball": "steps", "gathering": "steps"}
UNITS = {
    f"{task}_{KIND[task]}": Unit(
        f"{task}_{KIND[task]}", KIND[task], f"{task}_{KIND[task]}_per_s",
        f"{task}: runs x max_evaluations (the budget, equal for every method)"
        + (" x max_steps" if KIND[task] == "steps" else "")
        + f"; the rate is that of the first generations of the quick `ga_{task}` trial (the "
        "other methods' cost per evaluation differs; an estimate)")
    for task in TASKS
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return f"{cond.task}_{KIND[cond.task]}"


"""ga_pso_robot_ball: the unit each condition's work is counted in (``replication.costs``).

The units themselves are data: ``experiments/ga_pso_robot_ball/units.csv``, beside the budgets."""

from __future__ import annotations

from replication.config import Condition

STUDY = "ga_pso_robot_ball"


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return "xor_generations" if cond.task == "xor" else "robot_steps"


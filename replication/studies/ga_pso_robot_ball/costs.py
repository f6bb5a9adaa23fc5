"""ga_pso_robot_ball: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "ga_pso_robot_ball"
UNITS = {
    "robot_steps": Unit(
        "robot_steps", "steps", "robot_steps_per_s",
        "robot-steps, runs x generations x population x episodes x max_steps: an upper bound "
        "(an episode ends at a collision); the rate is that of the first generation of a "
        "paper-scale `ga_pc07_pm001_n9` job, its 10 seeds in lockstep as the study runs them."),
    "xor_generations": Unit(
        "xor_generations", "generations", "xor_generations_per_s",
        "XOR check generations, runs x max_generations; the rate is that of a quick-scale "
        "`xor_ga` trial."),
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return "xor_generations" if cond.task == "xor" else "robot_steps"


"""neat_a1: work units of each scale, counted from config.yaml (see ``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "neat_a1"
UNITS = {
    "cartpole_generations": Unit(
        "cartpole_generations", "generations", "cartpole_generations_per_s",
        "CartPole NEAT and CMA-ES generations, runs x max_generations: an upper bound (a run "
        "stops when solved, which most do long before the cap); the rate is that of a whole "
        "paper-scale `cartpole_plain` job (25 seeds in lockstep, as the study runs them)."),
    "a1_steps": Unit(
        "a1_steps", "steps", "a1_steps_per_s",
        "A1 robot-steps, runs x generations x population x max_steps: an upper bound (episodes "
        "end when the robot falls); the rate is that of the first generation of a paper-scale "
        "`a1_radical` trial."),
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return "a1_steps" if cond.task == "a1" else "cartpole_generations"


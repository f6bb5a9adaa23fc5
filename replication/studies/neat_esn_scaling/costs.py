"""neat_esn_scaling: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "neat_esn_scaling"
UNITS = {
    "cartpole_generations": Unit(
        "cartpole_generations", "generations", "cartpole_generations_per_s",
        "CartPole generations, runs x max_generations: an upper bound (a run stops when "
        "solved); the rate is that of the first generations of a quick-scale `random_500_full` "
        "trial, the costliest input scheme, so the cost of the others is overstated too."),
    "bipedal_steps": Unit(
        "bipedal_steps", "steps", "bipedal_steps_per_s",
        "BipedalWalker walker-steps, runs x generations x population x max_steps: an upper "
        "bound (walkers that fall end early); the rate is that of a quick-scale bipedal trial."),
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return "bipedal_steps" if cond.task == "bipedal" else "cartpole_generations"


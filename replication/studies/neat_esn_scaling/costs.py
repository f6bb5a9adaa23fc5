"""neat_esn_scaling: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "neat_esn_scaling"
HEAVY = "_heavy"  # config.yaml's budgets of the 500-input full / partial-start cells (README "Cost")
UNITS = {
    "cartpole_generations": Unit(
        "cartpole_generations", "generations", "cartpole_generations_per_s",
        "CartPole generations of every cell but the heavy ones, runs x max_generations: an "
        "upper bound (a run stops when solved); the rate is the lowest of the first generations "
        "of each such quick-scale trial (its costliest cell), so the others' cost is overstated."),
    "cartpole_generations_heavy": Unit(
        "cartpole_generations_heavy", "generations", "cartpole_generations_heavy_per_s",
        "CartPole generations of the `*_heavy` budgets (500 inputs, full or partial start, "
        "whose neat-python reproduction costs seconds per generation), runs x max_generations: "
        "an upper bound; the rate is the lowest of the first generations of each such "
        "quick-scale trial."),
    "bipedal_steps": Unit(
        "bipedal_steps", "steps", "bipedal_steps_per_s",
        "BipedalWalker walker-steps, runs x generations x population x max_steps: an upper "
        "bound (walkers that fall end early); the rate is the lowest of the first generation "
        "of each paper-scale bipedal trial (1600-step cap; first-generation walkers fall "
        "early, so resets weigh more than later)."),
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task, and for CartPole by its budget."""
    if cond.task == "bipedal":
        return "bipedal_steps"
    return "cartpole_generations_heavy" if cond.budget.endswith(HEAVY) else "cartpole_generations"

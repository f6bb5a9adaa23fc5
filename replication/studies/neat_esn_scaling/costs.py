"""neat_esn_scaling: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "neat_esn_scaling"
HEAVY_INPUTS = 500  # a genome this wide with a full or partial start: seconds per generation
UNITS = {
    "cartpole_generations": Unit(
        "cartpole_generations", "generations", "cartpole_generations_per_s",
        "CartPole generations of every cell but the heavy ones (below), runs x max_generations: an "
        "upper bound (a run stops when solved); the rate is the lowest of the first generations "
        "of each such quick-scale trial (its costliest cell), so the others' cost is overstated."),
    "cartpole_generations_heavy": Unit(
        "cartpole_generations_heavy", "generations", "cartpole_generations_heavy_per_s",
        "CartPole generations of the cells with 500 inputs and a full or partial start (the "
        "`*_heavy` budgets and the 500-input `reservoir_side` cells: 500 connections per genome "
        "from the start, a second or so per generation), runs x max_generations: "
        "an upper bound; the rate is the lowest of the first generations of each such "
        "quick-scale trial."),
    "bipedal_steps": Unit(
        "bipedal_steps", "steps", "bipedal_steps_per_s",
        "BipedalWalker walker-steps, runs x generations x population x max_steps: an upper "
        "bound (walkers that fall end early); the rate is the lowest of the first generation "
        "of each paper-scale bipedal trial (1600-step cap; first-generation walkers fall "
        "early, so resets weigh more than later)."),
}


def heavy(cond: Condition) -> bool:
    """A CartPole cell whose genomes start with ``HEAVY_INPUTS`` inputs, connected."""
    genome = cond.method_params.get("overrides", {}).get("DefaultGenome", {})
    return genome.get("num_inputs") == HEAVY_INPUTS and genome.get("initial_connection") != "unconnected"


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task, and for CartPole by its width."""
    if cond.task == "bipedal":
        return "bipedal_steps"
    return "cartpole_generations_heavy" if heavy(cond) else "cartpole_generations"

"""neat_esn_scaling: the unit each condition's work is counted in (``replication.costs``).

The units themselves are data: ``experiments/neat_esn_scaling/units.csv``, beside the budgets."""

from __future__ import annotations

from replication.config import Condition

STUDY = "neat_esn_scaling"
HEAVY_INPUTS = 500  # a genome this wide with a full or partial start: seconds per generation


def heavy(cond: Condition) -> bool:
    """A CartPole cell whose genomes start with ``HEAVY_INPUTS`` inputs, connected."""
    genome = cond.method_params.get("overrides", {}).get("DefaultGenome", {})
    return genome.get("num_inputs") == HEAVY_INPUTS and genome.get("initial_connection") != "unconnected"


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task, and for CartPole by its width."""
    if cond.task == "bipedal":
        return "bipedal_steps"
    return "cartpole_generations_heavy" if heavy(cond) else "cartpole_generations"

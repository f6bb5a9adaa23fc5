"""neat_a1: the unit each condition's work is counted in (``replication.costs``).

The units themselves are data: ``experiments/neat_a1/units.csv``, beside the budgets."""

from __future__ import annotations

from replication.config import Condition

STUDY = "neat_a1"


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its task."""
    return "a1_steps" if cond.task == "a1" else "cartpole_generations"


"""neat_sane_gathering: the unit each condition's work is counted in (``replication.costs``).

The units themselves are data: ``experiments/neat_sane_gathering/units.csv``, beside the budgets."""

from __future__ import annotations

from replication.config import Condition

STUDY = "neat_sane_gathering"


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: every condition steps the same world."""
    return "world_steps"


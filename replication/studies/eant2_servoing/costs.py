"""eant2_servoing: the unit each condition's work is counted in (``replication.costs``).

The units themselves are data: ``experiments/eant2_servoing/units.csv``, beside the budgets."""

from __future__ import annotations

from replication.config import Condition

STUDY = "eant2_servoing"


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its method (EANT2's CMA-ES runs and the
    pycma baseline ``cmaes_linear`` run at different rates)."""
    return {"neat": "neat_evaluations", "cmaes": "cmaes_evaluations"}.get(cond.method,
                                                                          "cma_evaluations")


"""eant2_servoing: work units of each scale, counted from config.yaml (``replication.costs``)."""

from __future__ import annotations

from replication.config import Condition
from replication.costs import Unit

STUDY = "eant2_servoing"
UNITS = {
    "cma_evaluations": Unit(
        "cma_evaluations", "evaluations", "cma_evaluations_per_s",
        "EANT2 and CMA-ES network evaluations on the 1023 training tasks, runs x "
        "max_evaluations (the budgets' cap); the rate is the benchmark's EANT2 loop on grown "
        "networks (about the long run's generation 9; generation 0 runs about 5x faster)."),
    "neat_evaluations": Unit(
        "neat_evaluations", "evaluations", "neat_evaluations_per_s",
        "NEAT network evaluations on the 1023 training tasks, runs x max_evaluations; the rate "
        "is that of the first generations of a quick-scale `neat_sparse_150` trial (networks "
        "grow later, so this may understate the cost)."),
}


def unit_of(cond: Condition) -> str:
    """The unit a condition's work is counted in: by its method."""
    return "neat_evaluations" if cond.method == "neat" else "cma_evaluations"


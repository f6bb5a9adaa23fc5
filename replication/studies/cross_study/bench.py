"""Speed of the cross-study cells: the rate of each task's work unit (``experiments/<study>/units.csv``).

``python -m replication bench cross_study``: the first generations of each task's quick GA
trial, in CPU time (``replication.costs.trial_rate``)."""

from __future__ import annotations

from replication.costs import trial_rate
from replication.studies.cross_study.costs import KIND, STUDY, TASKS


def rates(quick: bool = False) -> dict[str, float]:
    """Evaluations (CartPole, XOR, servoing) or world-steps (robot-ball, gathering) per
    core-second of the first generations of each task's quick ``ga_<task>`` trial."""
    out = {}
    for task in TASKS:
        kind = KIND[task]
        out[f"{task}_{kind}_per_s"] = trial_rate(STUDY, f"ga_{task}", 2 if quick else 4)[f"{kind}_per_s"]
    return out


def run(quick: bool = False) -> dict[str, float]:
    """The figures ``run_benchmark`` prints: the rates."""
    return rates(quick)

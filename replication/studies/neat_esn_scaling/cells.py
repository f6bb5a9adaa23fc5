"""The cells of ``neat_esn_scaling`` (scheme x inputs x start x reservoir) and the text's
timings: what both the analysis and the claims select their runs by (shared here so that
neither imports the other)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from replication.analysis.report import original_number

STUDY = "neat_esn_scaling"
N_OBS = {"cartpole": 4, "bipedal": 24}
#: outputs holding wall-clock seconds: shown beside a rerun, never compared (replication.analysis.compare)
IC_LABEL = {"unconnected": "unconnected", "full_direct": "full", "partial_direct 0.5": "partial 0.5"}
IC_ORDER = ["unconnected", "partial 0.5", "full"]
SCHEME_LABEL = {"plain": "plain", "random": "random", "esn_combined": "ESN-combined",
                "esn_only": "ESN-only", "esn_reduction": "ESN-reduction"}
INPUT_COUNTS = [4, 50, 100, 500]


def at_common_cap(*samples: pd.DataFrame) -> list[np.ndarray]:
    """Generations of several cells, each truncated at the lowest cap among them.

    A censored run counts as reaching its cap; truncating every sample of one test at the same
    (lowest) cap keeps rank tests valid when caps differ between cells, and is conservative:
    censored runs tie at the top, and ties only remove evidence (``replication.analysis.stats``).
    """
    caps = [float(s.cap.min()) for s in samples if len(s)]
    cap = min(caps) if caps else np.inf
    return [np.minimum(s.generations.to_numpy(float), cap) for s in samples]


def cell(runs: pd.DataFrame, scheme: str, n: int | None = None, ic: str | None = None,
         reservoir: float | None = None, task: str = "cartpole") -> pd.DataFrame:
    """The runs of one cell (or of several, where a key is None)."""
    sel = (runs.task == task) & (runs.scheme == scheme)
    if n is not None:
        sel &= runs.n_inputs == n
    if ic is not None:
        sel &= runs.initial_connection == ic
    if reservoir is not None:
        sel &= runs.reservoir == reservoir
    return runs[sel]


def reservoir_counts(runs: pd.DataFrame, ic: str) -> list[int]:
    """Input counts at which reservoirs 2, 10 and 20 ran the same number of runs (a budget
    property, fixed before the data: at quick scale 4 inputs, at paper scale all four)."""
    keep = []
    for n in INPUT_COUNTS:
        sizes = {len(cell(runs, "esn_only", n, ic, r)) for r in (2.0, 10.0, 20.0)}
        if len(sizes) == 1 and sizes != {0}:
            keep.append(n)
    return keep


TIMED_SCHEMES, TIMED_INPUTS = ("random", "esn_combined", "esn_only"), (4, 100, 500)


def text_seconds() -> dict[tuple[str, int], float]:
    """The text's seconds per generation by (scheme, inputs): ``generation_times`` of original.csv."""
    return {(scheme, n): original_number(STUDY, "generation_times", f"{scheme}_{n}")
            for scheme in TIMED_SCHEMES for n in TIMED_INPUTS}


def timing_cell(runs: pd.DataFrame, scheme: str, n: int, ic: str) -> pd.DataFrame:
    """Runs whose timing stands for (scheme, n): 4 random / combined inputs = plain CartPole."""
    if n == 4 and scheme in ("random", "esn_combined"):
        return cell(runs, "plain", 4, ic)
    return cell(runs, scheme, n, ic, reservoir=10.0 if scheme != "random" else None)

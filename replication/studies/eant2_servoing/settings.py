"""eant2_servoing: the learning-free baselines (Image Jacobian damped / undamped, the best
translation per task, no move) on both committed task sets, computed by the task's code.

Written by ``python -m replication settings eant2_servoing`` (Snakemake rule ``settings``) into
``results/eant2_servoing/<scale>/settings/baselines.csv``, which the analysis reads.
"""

from __future__ import annotations

import pandas as pd

from replication.studies.eant2_servoing.baselines import baselines_frame, eigenvalues_frame


def tables() -> dict[str, pd.DataFrame]:
    """The baselines table (one row per split and baseline) and the eigenvalues of the training
    inputs' covariance (the source's diagnostic of its data set)."""
    return {"baselines": baselines_frame(), "input_eigenvalues": eigenvalues_frame()}

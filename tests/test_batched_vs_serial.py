"""The batched pipeline does not change the evolution it speeds up (30 seeds each)."""

import numpy as np
import pytest
from scipy import stats

from replication.studies.neat_a1.bench import batched_vs_serial


@pytest.mark.exhaustive
def test_batched_and_serial_neat_cartpole_agree():
    df = batched_vs_serial(list(range(100, 130)))
    b = df[df.pipeline == "batched"].set_index("seed")
    s = df[df.pipeline == "serial"].set_index("seed")
    assert len(b) == len(s) == 30 and b.solved.all()
    # distributional: a two-sample test of the generations to solve
    assert stats.mannwhitneyu(b.generations, s.generations).pvalue > 0.05
    # paired (common random numbers): a shift of even one generation in most runs would show here;
    # equal per-seed outcomes except where floating-point ulps flip one action (rare)
    diff = (b.generations - s.generations).to_numpy()
    assert np.mean(diff == 0) >= 0.9, diff
    assert abs(np.median(diff)) == 0
    same_size = (b.nodes == s.nodes) & (b.connections == s.connections)
    assert same_size.mean() >= 0.9

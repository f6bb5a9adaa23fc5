"""ga_pso_robot_ball regression tests: one exact smoke trial per method, and the learning effect
every Fig. 7.3 claim rests on, on fixed seeds.

The learning test was measured once from the code (seeds 0-5, 10 generations, 2 rows of
200-step snapshots per generation): the champion re-scored on a fixed 8-row snapshot matrix
beat the first population's mean score on the same matrix in 9 of 12 runs (GA +0.09 +0.02
-0.05 +0.03 +0.07 +0.01, PSO +0.20 -0.00 +0.33 +0.09 +0.07 -0.02; one-sided Wilcoxon p = 0.01).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from replication.algorithms.base import Setup
from replication.algorithms.ga import Ga
from replication.algorithms.pso import Pso
from replication.tasks import robot_ball as rb

STUDY = "ga_pso_robot_ball"
# sha256 of seed_0.csv and of seed_0.json without its code fingerprint (sorted-key JSON) of
# `python -m replication trial ga_pso_robot_ball <condition> --seed 0 --scale smoke`
# (generated once from the code as it is)
DIGESTS = {
    "cmp_ga_h5": ("27597fad35943f52c67a0c4d267a303362400c87cca5632fa3885ac470f3a08b",
                  "70a9fc3564f478c4e0dd93594dbb509ebd7d1919e57a58a669fe9cd8b48c4332"),
    "cmp_pso_h5": ("5fb5cd6a74a8792d10b488c5fda65efebbd5009230772841876ad4cd004748e1",
                   "0c5eac387b3f6c2b0634ce9152df01f5c1e725490bbb5c4166d68eac4085b1bf"),
}


@pytest.mark.parametrize("name", sorted(DIGESTS))
def test_smoke_trial_bytes_are_pinned(name, tmp_path):
    from replication.config import condition
    from replication.trial import TrialPaths, run_trial

    run_trial(condition(STUDY, name, "smoke"), 0, tmp_path, log=lambda m: None)
    paths = TrialPaths(tmp_path, 0)
    summary = json.loads(paths.champion.read_text())
    summary.pop("fingerprint")
    got = (hashlib.sha256(paths.log.read_bytes()).hexdigest(),
           hashlib.sha256(json.dumps(summary, sort_keys=True).encode()).hexdigest())
    assert got == DIGESTS[name]


def _gain(cls, params, seed, gens=10):
    algo = cls.create(Setup(params, 2, 2, Path(".")), np.random.default_rng(seed))
    fixed = lambda: np.random.default_rng(12345)  # noqa: E731  (common random numbers)
    first = rb.evaluate(algo.ask(), fixed(), 8, snapshots=10, max_steps=200).fitness.mean()
    for g in range(gens):
        algo.tell(rb.evaluate(algo.ask(), np.random.default_rng([seed, g]), 2, snapshots=10,
                              max_steps=200).fitness)
    return rb.evaluate(algo.champion_controller(), fixed(), 8, snapshots=10, max_steps=200).fitness[0] - first


def test_champions_beat_the_first_population():
    ga = [_gain(Ga, {"hidden": 5, "pc": 0.2, "pm": 0.1}, s) for s in range(6)]
    pso = [_gain(Pso, {"hidden": 5, "inertia": "decay", "w_generations": 300}, s) for s in range(6)]
    p = stats.wilcoxon(ga + pso, alternative="greater").pvalue
    assert p < 0.05, (ga, pso)

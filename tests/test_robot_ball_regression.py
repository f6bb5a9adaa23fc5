"""ga_pso_robot_ball regression tests: one pinned smoke trial per method, and the learning effect
every Fig. 7.3 claim rests on, on fixed seeds.

The learning test was measured once from the code (seeds 0-5, 10 generations, 2 rows of
200-step snapshots per generation): the champion re-scored on a fixed 8-row snapshot matrix
beat the first population's mean score on the same matrix in 9 of 12 runs (GA +0.09 +0.02
-0.05 +0.03 +0.07 +0.01, PSO +0.20 -0.00 +0.33 +0.09 +0.07 -0.02; one-sided Wilcoxon p = 0.01).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from replication.algorithms.base import Setup
from replication.algorithms.ga import Ga
from replication.algorithms.pso import Pso
from replication.tasks.robot_ball import task as rb

STUDY = "ga_pso_robot_ball"
# `python -m replication trial ga_pso_robot_ball <condition> --seed 0 --scale smoke` (generated
# once from the code as it is): per generation (evaluations, steps) exactly and (best, mean,
# std) to a relative 1e-8; the champion's fitness, connections, genome length and sum of |genes|.
# Not byte digests: numpy picks SIMD kernels (exp, tanh) by CPU, and two CPUs were seen to end
# a few quick-scale GA/PSO trials differently; same-machine bytes are tests/test_conformance.py's.
REL = 1e-8
PINS = {
    "cmp_ga_h5": ([(20, 600), (40, 1200)],
                  [[0.4644875739512713, 0.4454225334345473, 0.006925989592812937],
                   [0.5007007153343154, 0.4861088170597004, 0.006452287265038093]],
                  (0.5007007153343154, 45, 54, 23.33518827376607)),
    "cmp_pso_h5": ([(20, 600), (40, 1200)],
                   [[0.5081218734449825, 0.5029018334162492, 0.0027301406037415848],
                    [0.44438485783862536, 0.43926541513561607, 0.003638238339260252]],
                   (0.5081218734449825, 45, 54, 25.72267030114146)),
}


@pytest.mark.parametrize("name", sorted(PINS))
def test_smoke_trial_is_pinned(name, tmp_path):
    import pandas as pd

    from replication.config import condition
    from replication.trial import TrialPaths, run_trial

    run_trial(condition(STUDY, name, "smoke"), 0, tmp_path, log=lambda m: None)
    paths = TrialPaths(tmp_path, 0)
    log = pd.read_csv(paths.log)
    champ = json.loads(paths.champion.read_text())["champion"]
    counts, floats, (fitness, connections, n_genes, abs_sum) = PINS[name]
    assert [tuple(r) for r in log[["evaluations", "steps"]].itertuples(index=False)] == counts
    assert np.asarray(log[["best", "mean", "std"]]) == pytest.approx(np.array(floats), rel=REL)
    assert champ["fitness"] == pytest.approx(fitness, rel=REL)
    assert (champ["connections"], len(champ["genome"])) == (connections, n_genes)
    assert sum(abs(x) for x in champ["genome"]) == pytest.approx(abs_sum, rel=REL)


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

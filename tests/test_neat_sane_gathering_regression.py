"""Statistical regression tests of neat_sane_gathering: fresh seeds against recorded samples.

Each test runs fresh seeds (1000+) of NEAT and SANE in environment 1 through the trial runner
at a short budget (``BUDGET``: 3 generations of 150-step episodes, the quick scale's episode)
and compares them, per claim and method, with reference samples of the same quantities from
seeds 0..19 of the same budget and code (``REFERENCE`` below). A two-sample test fails when the
behaviour drifts; the margin is the sampling spread of the data, not a tuned tolerance. At
this budget the methods cannot be told apart, so the tests check that each method's
distribution is stable, not the claims themselves. ``difficulty_order`` needs environments 2
and 3 and is not covered here.

The family is the ``2 methods x 5 tests`` (``TESTS``) = 10 two-sample tests below,
Bonferroni-corrected to a family-wise alpha of 0.05 (``ALPHA`` = 0.005 each). Power is
limited: five fresh runs detect a NEAT that never scores (p 0.0004 and 0.001), but SANE
scores in under half of the reference runs, so only a gross change of SANE shows. The
reference was generated with ``PYTHONPATH=. python tests/test_neat_sane_gathering_regression.py``
(it prints ``REFERENCE``; about 4 minutes);
regenerate it only after a deliberate change of the task or the methods, and say so in the
commit message.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import GATHERING_WORLD
from scipy import stats

from replication.config import condition
from replication.studies.neat_sane_gathering.analysis import convergence_fraction
from replication.trial import TrialPaths, run_trial

BUDGET = {"max_generations": 3, "max_steps": 150, "episodes": 1}
METHODS = ("neat", "sane")
QUANTITIES = ("best", "final_mean", "mean_all", "convergence")
#: (claim, quantity, what is compared): Mann-Whitney U for a location, Brown-Forsythe for a spread
TESTS = (("neat_beats_sane, Fig. 11 best", "best", "location"),
         ("neat_more_consistent", "best", "spread"),
         ("Fig. 11 final population mean", "final_mean", "location"),
         ("Fig. 10 mean per generation", "mean_all", "location"),
         ("neat_converges_faster", "convergence", "location"))
ALPHA = 0.05 / (len(METHODS) * len(TESTS))  # Bonferroni: family-wise 0.05 over the 10 tests
FRESH = range(1000, 1005)  # five: the file stays under 90 s on a loaded machine
NEVER = 2.0  # convergence of a run that never scored: ranked after every run that did (> 1)

# seeds 0..19 at BUDGET, printed by this file's __main__ (see the module docstring)
REFERENCE: dict[str, dict[str, list[float]]] = {
    'neat': {
        'best': [6.25, 6.25, 6.25, 6.25, 6.25, 6.25, 6.25, 6.25, 0.0, 0.0, 6.25, 0.0, 6.25, 6.25, 6.25, 6.25, 6.25, 6.25, 6.25, 0.0],
        'final_mean': [0.0625, 0.125, 0.1875, 0.0625, 0.5625, 0.125, -1.375, 0.1875, -0.0625, -1.75, -0.0625, 0.0, 0.25, 0.0625, 1.25, 0.125, 0.0625, 0.6875, 0.125, -0.125],
        'mean_all': [0.041667, 0.145833, 0.083333, 0.041667, 0.270833, 0.041667, -0.395833, 0.833333, 0.0, -0.604167, 0.0625, 0.020833, 0.291667, 0.229167, 0.4375, 0.5, -0.041667, 0.333333, 0.041667, 0.583333],
        'convergence': [0.0, 0.0, 0.5, 0.5, 0.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.0, 1.0, 0.0],
    },
    'sane': {
        'best': [0.0, 6.25, 6.25, 0.0, 6.25, 6.25, 12.5, 0.0, 0.0, 0.0, 6.25, 0.0, 0.0, 6.25, 6.25, 0.0, 0.0, 0.0, 6.25, 0.0],
        'final_mean': [0.0, 0.0, 0.0625, 0.0, 0.0, 0.0, 0.125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0625, 0.0, 0.0, 0.0, 0.0, 0.0, -0.0625],
        'mean_all': [0.0, 0.3125, 2.104167, 0.0, 0.1875, 0.041667, 0.0, 0.0, 0.0, 0.0, 0.020833, 0.0, 0.0, 0.020833, 0.020833, 0.0, 0.0, 0.0, 0.041667, -0.020833],
        'convergence': [math.nan, 0.5, 0.5, math.nan, 0.0, 0.0, 1.0, math.nan, math.nan, math.nan, 0.5, math.nan, math.nan, 1.0, 0.0, math.nan, math.nan, math.nan, 0.5, math.nan],
    },
}


def run_metrics(method: str, seeds: Iterable[int], out: Path) -> dict[str, list[float]]:
    """Per run: the champion's score (``best``, as in the study's runs table), the last
    generation's population mean (``final_mean``), the mean over generations of the population
    mean (``mean_all``) and the convergence fraction (``convergence``; NaN for a run that never
    scored)."""
    cond = dataclasses.replace(condition("neat_sane_gathering", f"{method}_env1", "quick"), **BUDGET)
    rows: dict[str, list[float]] = {q: [] for q in QUANTITIES}
    for seed in seeds:
        summary = run_trial(cond, seed, out, log=lambda m: None)
        log = pd.read_csv(TrialPaths(out, seed).log)
        rows["best"].append(float(summary["fitness"]))
        rows["final_mean"].append(float(log.sort_values("generation")["mean"].iloc[-1]))
        rows["mean_all"].append(float(log["mean"].mean()))
        rows["convergence"].append(convergence_fraction(log))
    return rows


def sample(values: Iterable[float]) -> np.ndarray:
    """A quantity's runs as an array, a never-scoring run's convergence NaN as ``NEVER``."""
    return np.nan_to_num(np.asarray(list(values), dtype=float), nan=NEVER)


def two_sample_p(new: np.ndarray, ref: np.ndarray, kind: str) -> float:
    """Two-sided p-value of ``new`` vs ``ref``: Mann-Whitney U (``location``) or Brown-Forsythe
    (Levene about the median, ``spread``); 1.0 when the pooled runs hold a single value."""
    if np.unique(np.concatenate([new, ref])).size == 1:
        return 1.0
    if kind == "location":
        return float(stats.mannwhitneyu(new, ref, alternative="two-sided").pvalue)
    p = float(stats.levene(new, ref, center="median").pvalue)
    return 1.0 if math.isnan(p) else p  # both samples constant (at different values): no spread to compare


@pytest.fixture(scope="module")
def fresh(tmp_path_factory) -> dict[str, dict[str, list[float]]]:
    return {m: run_metrics(m, FRESH, tmp_path_factory.mktemp(m)) for m in METHODS}


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("claim,quantity,kind", TESTS)
def test_claim_quantity_distribution_is_stable(fresh, method, claim, quantity, kind):
    """The runs' quantity behind ``claim``: fresh seeds distributed as the recorded ones."""
    new, ref = sample(fresh[method][quantity]), sample(REFERENCE[method][quantity])
    assert len(ref) == 20 and len(new) == len(FRESH)
    p = two_sample_p(new, ref, kind)
    assert p > ALPHA, (claim, method, new.tolist(), float(np.median(ref)), p)


def test_the_family_detects_a_world_that_never_scores():
    """Power: five NEAT runs in which no box is ever brought home (score 0, never converging)
    fail the family. SANE's networks start near u = 0 (no bias, outputs about 0.5) and score in
    under half of the recorded runs at this budget, so SANE's tests alone would miss this."""
    broken = {"best": sample([0.0] * len(FRESH)), "final_mean": sample([0.0] * len(FRESH)),
              "mean_all": sample([0.0] * len(FRESH)), "convergence": sample([math.nan] * len(FRESH))}
    p = {(q, k): two_sample_p(broken[q], sample(REFERENCE["neat"][q]), k) for _, q, k in TESTS}
    assert min(p.values()) <= ALPHA, p


if __name__ == "__main__":  # print REFERENCE (seeds 0..19 of the budget above)
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        ref = {m: run_metrics(m, range(20), Path(tmp) / m) for m in METHODS}
    print("REFERENCE = {")
    for m, q in ref.items():
        print(f"    {m!r}: {{")
        for k, v in q.items():
            cells = ", ".join("math.nan" if math.isnan(x) else repr(round(x, 6)) for x in v)
            print(f"        {k!r}: [{cells}],")
        print("    },")
    print("}")

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [GATHERING_WORLD]  # and the compiled world (conftest.GATHERING_WORLD)

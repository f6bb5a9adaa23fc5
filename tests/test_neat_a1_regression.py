"""Regression tests of neat_a1: exact digests of a smoke trial, and one statistical test per claim.

The statistical tests run fresh seeds (1000+) and compare them with the committed quick-scale
results (``paper/neat_a1/tables/cartpole_trials.csv``, seeds 0..n-1): a two-sample test fails
when the behaviour drifts. The margin is the sampling spread of the data themselves, not a tuned
tolerance. The seven two-sample tests are one family at alpha = 0.01, Bonferroni-corrected
(ALPHA each): at an uncorrected 0.01 one of them (discount num_c, p = 0.0045) already failed by
chance on unchanged code.
"""


import numpy as np
import pandas as pd
import pytest
from conftest import EXPERIMENTS, ROOT, trial_digest
from scipy import stats

from replication.algorithms.neat.algorithm import NeatPopulation, load_config
from replication.config import condition
from replication.lockstep import run_trials
from replication.trial import TrialPaths, run_trial

REFERENCE = ROOT / "paper" / "neat_a1" / "tables" / "cartpole_trials.csv"
ALPHA = 0.01 / 7  # family-wise 0.01 over the seven two-sample tests below
FRESH = {"cartpole_plain": range(1000, 1030), "cartpole_discount": range(1000, 1020)}

# sha256 of the smoke trial neat_a1/cartpole_discount seed 0 (regenerate only on a deliberate
# change). The genome pickle is unchanged since the runner became method-agnostic; the log and
# the summary changed only by the task's counter (a column ``nonfinite`` of zeros, a
# ``failures: {nonfinite: 0}`` entry) when every task came to count non-finite outputs; the
# summary is hashed without its fingerprint, which digests the code and so changes with it.
DIGESTS = {
    "log": "4ac5f550ca801ce8802c38d00672728d5fffb4eae365d2bd2fdf25f5f9e6da8e",
    "genome": "debedb94c607a34d3d1eba7a3ef3ca077dcd2cb4c18d1bb155188b6cdcdea7cf",
    "champion": "035dff646c7d41350f9975b29c139caa91374724679b343e55fd850c90701f8b",
}


def test_smoke_trial_reproduces_recorded_digests(tmp_path):
    run_trial(condition("neat_a1", "cartpole_discount", "smoke"), 0, tmp_path, log=lambda m: None)
    paths = TrialPaths(tmp_path, 0)
    assert {k: trial_digest(paths, k) for k in DIGESTS} == DIGESTS


@pytest.fixture(scope="module")
def reference() -> pd.DataFrame:
    if not REFERENCE.is_file():
        pytest.fail(f"{REFERENCE} missing: run `snakemake neat_a1` (quick scale) first")
    return pd.read_csv(REFERENCE)


@pytest.fixture(scope="module")
def fresh(tmp_path_factory) -> pd.DataFrame:
    rows = []
    for name, seeds in FRESH.items():
        cond = condition("neat_a1", name, "quick")
        out = tmp_path_factory.mktemp(name)
        # in lockstep, as a Snakemake job runs a chunk's seeds (byte-identical: test_lockstep.py)
        for seed, t in zip(seeds, run_trials(cond, list(seeds), out, log=lambda m: None)):
            uses_x = any(c["in"] == -1 and c["enabled"] for c in t["champion"]["genome"]["connections"])
            rows.append({"condition": name, "seed": seed, "generations": t["generations"],
                         "solved": t["solved"], "num_n": t["nodes"], "num_c": t["connections"],
                         "uses_cart_position": uses_x})
    return pd.DataFrame(rows)


def _pair(fresh, reference, name, col):
    return (fresh.loc[fresh.condition == name, col].to_numpy(float),
            reference.loc[reference.condition == name, col].to_numpy(float))


@pytest.mark.parametrize("name,col", [("cartpole_plain", "generations"), ("cartpole_plain", "num_c"),
                                      ("cartpole_discount", "generations"), ("cartpole_discount", "num_c")])
def test_claim_cartpole_tables_distribution_is_stable(fresh, reference, name, col):
    """cartpole_plain / cartpole_discount: generations and winner sizes as recorded."""
    new, ref = _pair(fresh, reference, name, col)
    assert len(ref) >= 20
    assert stats.mannwhitneyu(new, ref).pvalue > ALPHA, (np.median(new), np.median(ref))


@pytest.mark.parametrize("col,value", [("uses_cart_position", True), ("num_n", 1)])
def test_claim_weights_and_minimal_nets_shares_are_stable(fresh, reference, col, value):
    """cartpole_plain_weights (cart position use) and cartpole_minimal (no hidden node)."""
    new, ref = _pair(fresh, reference, "cartpole_plain", col)
    table = [[int((new == value).sum()), int((new != value).sum())],
             [int((ref == value).sum()), int((ref != value).sum())]]
    assert stats.fisher_exact(table).pvalue > ALPHA, table


def test_claim_discount_harder_direction_is_stable(fresh, reference):
    """discount_harder: the effect of the discount keeps the direction the recorded data show."""
    d_new, d_ref = _pair(fresh, reference, "cartpole_discount", "generations")
    p_new, p_ref = _pair(fresh, reference, "cartpole_plain", "generations")
    ref_test = stats.mannwhitneyu(d_ref, p_ref, alternative="greater")
    a12_new = stats.mannwhitneyu(d_new, p_new).statistic / (len(d_new) * len(p_new))
    if ref_test.pvalue < 0.05:
        assert a12_new > 0.5
    else:
        assert stats.mannwhitneyu(d_new, p_new, alternative="greater").pvalue > ALPHA


def test_claim_a1_radical_settings_grow_bigger_networks():
    """a1_outcome: under equal (random) selection the radical INI grows more hidden nodes."""
    sizes = {}
    for name in ("conservative", "radical"):
        algo = NeatPopulation(load_config(EXPERIMENTS / "neat_a1" / f"neat-a1-{name}.ini"), seed=7)
        rng = np.random.default_rng(0)
        algo.tell(rng.uniform(0, 1, len(algo.ask())))  # one reproduction under random selection
        sizes[name] = [len(g.nodes) - 12 for g in algo.ask()]
    res = stats.mannwhitneyu(sizes["radical"], sizes["conservative"], alternative="greater")
    assert res.pvalue < 0.01, {k: np.mean(v) for k, v in sizes.items()}

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("neat_a1_regression")]

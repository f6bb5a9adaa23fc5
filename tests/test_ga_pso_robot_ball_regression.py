"""ga_pso_robot_ball statistical regression tests: one test per claim the quick scale tests.

Each test runs fresh seeds (1000+) of the conditions its claim compares, through the real runner
at a short budget (``SHORT``), and compares every measured quantity with a reference sample
recorded from the same code (``REFERENCE``, seeds 0..19) by a two-sided Mann-Whitney U test: a
drift of the simulator, the networks, GA or PSO moves the distribution and fails it. The
quantities are those the verdicts use: the champion's fitness (``fitness``), the best-so-far at
a quarter of the run (``quarter``) and, for XOR, the generations to solve (``generations``,
censored at the budget). All two-sample tests form one family at alpha = 0.01,
Bonferroni-corrected (``ALPHA`` each). The table rows ``ga_tuning`` and ``pso_tuning`` (the order
of the grid's cells, an analysis of the same trials) have no test of their own: the grid cells
they rank are run by the same code as the grid cells recorded here for ``best_pso_setting`` and
``best_ga_mutation``, whose drift those tests catch.

``REFERENCE`` was generated from the code as it is (the commit that last changed it) by
``PYTHONPATH=. python tests/test_ga_pso_robot_ball_regression.py``, which prints it; regenerate
it only on a deliberate change of behaviour (and say so in the commit message). The tests can
fail: with the robot step limit cut from 100 to 60 (checked once, not kept), the GA at H = 2
(pso_small_nets, p = 9e-5) and the GA's quarter-run best at H = 10 (ga_medium_nets, p = 5e-4)
fall below ``ALPHA``; the recorded sample of the previous, bit-exact simulator (before the
angle-addition and fused-CTRNN rewrites) passed every test against the current code.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from replication.config import condition
from replication.trial import TrialPaths, run_trial

STUDY = "ga_pso_robot_ball"
# short budgets: robot 8 generations of 2 rows of 100-step snapshots; XOR up to 100 generations
SHORT = {"grid": {"max_generations": 8, "episodes": 2, "max_steps": 100},
         "compare": {"max_generations": 8, "episodes": 2, "max_steps": 100},
         "xor": {"max_generations": 100}}
CLAIMS = {  # claim -> (condition, quantity) pairs whose behaviour its verdict rests on
    "best_pso_setting": [("pso_c05_c05_wdecay", "fitness"), ("pso_c05_c05_w04", "fitness")],
    "best_ga_mutation": [("ga_pc05_pm005_n2", "fitness"), ("ga_pc05_pm010_n2", "fitness")],
    "pso_small_nets": [("cmp_pso_h2", "fitness"), ("cmp_ga_h2", "fitness")],
    "ga_medium_nets": [("cmp_ga_h10", "quarter"), ("cmp_pso_h10", "quarter"),
                       ("cmp_ga_h10", "fitness"), ("cmp_pso_h10", "fitness")],
    "large_nets": [("cmp_ga_h30", "fitness"), ("cmp_pso_h30", "fitness")],
    "xor_check": [("xor_ga", "generations"), ("xor_pso", "generations")],
}
N_TESTS = sum(len(v) for v in CLAIMS.values())
ALPHA = 0.01 / N_TESTS  # family-wise 0.01 over every two-sample test below
REFERENCE_SEEDS = range(20)
FRESH_SEEDS = range(1000, 1008)

REFERENCE: dict[tuple[str, str], list[float]] = {  # recorded: see the module docstring
    ('cmp_ga_h10', 'fitness'): [
        0.737123, 0.724301, 0.642211, 0.602159, 0.632644, 0.662381, 0.592457, 0.638637, 0.606173,
        0.643707, 0.654128, 0.642542, 0.981101, 1.00024, 0.715923, 0.666089, 0.637798, 0.612887,
        0.734299, 0.735445],
    ('cmp_ga_h10', 'quarter'): [
        0.634778, 0.607033, 0.642211, 0.596668, 0.613628, 0.630428, 0.592457, 0.565254, 0.55669,
        0.583774, 0.620586, 0.543377, 0.981101, 1.00024, 0.645263, 0.666089, 0.544133, 0.591801,
        0.627993, 0.735445],
    ('cmp_ga_h2', 'fitness'): [
        0.600557, 1.082101, 0.66843, 0.737478, 0.794286, 0.655964, 0.623908, 0.635048, 0.61968,
        0.633642, 0.658416, 0.623737, 0.726326, 0.726576, 1.039637, 0.691115, 0.940403, 0.635188,
        0.63565, 0.772227],
    ('cmp_ga_h30', 'fitness'): [
        0.620119, 0.672324, 0.588164, 0.664132, 0.629866, 0.662459, 0.645331, 0.649115, 0.684873,
        0.672036, 0.9054, 0.590148, 0.617179, 0.718743, 0.666231, 0.6624, 0.628529, 0.775933, 0.722189,
        0.620702],
    ('cmp_pso_h10', 'fitness'): [
        0.661939, 0.732371, 0.668915, 0.586952, 0.90499, 0.944866, 0.773903, 0.765054, 1.093724,
        0.649929, 1.028915, 0.638653, 0.658261, 0.742584, 0.611975, 0.659957, 1.162909, 0.666096,
        0.728978, 0.673696],
    ('cmp_pso_h10', 'quarter'): [
        0.620602, 0.58234, 0.668915, 0.51865, 0.613591, 0.760904, 0.729127, 0.60393, 0.64248, 0.619535,
        0.573763, 0.587363, 0.583458, 0.630045, 0.611975, 0.659957, 0.625214, 0.595169, 0.643155,
        0.673696],
    ('cmp_pso_h2', 'fitness'): [
        0.76811, 0.689432, 0.626563, 0.682607, 0.681233, 0.685203, 0.567667, 0.630704, 1.045214,
        0.656031, 0.610073, 0.665342, 0.645665, 0.811631, 0.62684, 0.551688, 0.647623, 0.620288,
        1.266467, 0.635473],
    ('cmp_pso_h30', 'fitness'): [
        0.704033, 0.648246, 0.750779, 0.620246, 0.906468, 0.602668, 0.979723, 0.611115, 1.028038,
        0.614129, 0.738592, 0.645046, 0.753298, 0.646765, 0.699839, 0.682547, 0.648336, 0.600901,
        0.701267, 0.635374],
    ('ga_pc05_pm005_n2', 'fitness'): [
        0.706781, 0.624837, 0.740957, 0.608181, 0.650256, 0.632164, 0.618978, 0.720656, 0.669796,
        0.634408, 1.009567, 0.738588, 0.607364, 0.679519, 0.649186, 0.627175, 0.638123, 0.757633,
        0.685328, 0.62173],
    ('ga_pc05_pm010_n2', 'fitness'): [
        0.68401, 0.609483, 0.584821, 0.610321, 0.646434, 0.725803, 0.604516, 0.69975, 1.054924,
        0.623426, 0.682605, 0.575721, 1.107403, 0.717809, 0.654871, 0.682549, 1.110977, 0.797255,
        0.64391, 0.711073],
    ('pso_c05_c05_w04', 'fitness'): [
        1.062153, 0.662793, 0.673937, 0.687342, 0.635183, 0.720574, 1.053101, 0.621563, 1.059876,
        0.633166, 0.697847, 1.033726, 0.578732, 0.6727, 0.629347, 0.71093, 0.685726, 0.734262, 0.750879,
        0.828362],
    ('pso_c05_c05_wdecay', 'fitness'): [
        1.105383, 0.680446, 0.749903, 0.63944, 0.653389, 1.063646, 1.248665, 0.67979, 0.905997,
        0.681885, 0.652655, 0.63962, 0.774618, 0.586622, 0.619535, 0.63211, 0.688583, 0.996019,
        1.209286, 0.647696],
    ('xor_ga', 'generations'): [
        41.0, 3.0, 40.0, 11.0, 18.0, 18.0, 9.0, 25.0, 10.0, 14.0, 36.0, 17.0, 2.0, 3.0, 12.0, 9.0, 16.0,
        3.0, 5.0, 6.0],
    ('xor_pso', 'generations'): [
        4.0, 4.0, 5.0, 3.0, 4.0, 4.0, 3.0, 5.0, 4.0, 3.0, 2.0, 3.0, 5.0, 1.0, 3.0, 3.0, 3.0, 3.0, 3.0,
        3.0],
}


def _budget_group(name: str) -> str:
    return "xor" if name.startswith("xor") else ("compare" if name.startswith("cmp") else "grid")


def measure(name: str, seeds: range, out: Path) -> dict[str, list[float]]:
    """Every quantity of condition ``name`` per seed, from real trials at the ``SHORT`` budget."""
    cond = dataclasses.replace(condition(STUDY, name, "quick"), **SHORT[_budget_group(name)])
    got: dict[str, list[float]] = {"fitness": [], "quarter": [], "generations": []}
    for seed in seeds:
        t = run_trial(cond, seed, out, log=lambda m: None)
        best = pd.read_csv(TrialPaths(out, seed).log)["best"].cummax().to_numpy(float)
        got["fitness"].append(round(float(t["fitness"]), 6))
        got["quarter"].append(round(float(best[int(0.25 * (len(best) - 1))]), 6))
        got["generations"].append(float(t["generations"]))
    return got


@pytest.fixture(scope="module")
def fresh(tmp_path_factory) -> dict[tuple[str, str], np.ndarray]:
    names = sorted({c for pairs in CLAIMS.values() for c, _ in pairs})
    res = {}
    for name in names:
        for q, v in measure(name, FRESH_SEEDS, tmp_path_factory.mktemp(name)).items():
            res[name, q] = np.array(v)
    return res


@pytest.mark.parametrize("claim", sorted(CLAIMS))
def test_claim_behaviour_matches_the_reference(fresh, claim):
    """Per claim: each compared condition's quantity is distributed as recorded."""
    for name, q in CLAIMS[claim]:
        new, ref = fresh[name, q], np.array(REFERENCE[name, q])
        assert len(ref) == len(REFERENCE_SEEDS) and len(new) == len(FRESH_SEEDS)
        if np.ptp(np.concatenate([new, ref])) == 0:  # e.g. every XOR run solved at once: equal
            continue
        p = stats.mannwhitneyu(new, ref, alternative="two-sided").pvalue
        assert p > ALPHA, (claim, name, q, np.median(new), np.median(ref), p)


def test_the_test_detects_a_drift():
    """The family's threshold is reachable: a fully shifted sample of FRESH_SEEDS size fails."""
    ref = np.arange(len(REFERENCE_SEEDS), dtype=float)
    assert stats.mannwhitneyu(ref[:len(FRESH_SEEDS)] + 100.0, ref).pvalue < ALPHA


def _record() -> None:
    """Print the reference sample (seeds ``REFERENCE_SEEDS``), one line per key of ``REFERENCE``."""
    import tempfile

    names = sorted({c for pairs in CLAIMS.values() for c, _ in pairs})
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            got = measure(name, REFERENCE_SEEDS, Path(tmp) / name)
            for q in sorted({q for pairs in CLAIMS.values() for c, q in pairs if c == name}):
                print(f"REFERENCE[{name!r}, {q!r}] = {got[q]}", flush=True)  # pasted into REFERENCE


if __name__ == "__main__":
    _record()
    sys.exit(0)

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("ga_pso_robot_ball_regression")]

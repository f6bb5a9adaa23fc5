"""Tests of replication.analysis.stats against known answers, scipy and brute-force permutations."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy import stats as st

from replication.analysis import stats as S


def rng(seed: int = 0) -> np.random.Generator:
    return np.random.default_rng(seed)


# --------------------------------------------------------------------------- A12 / MWU
def test_a12_known_values():
    x = [1.0, 2.0, 3.0, 4.0]
    assert S.a12(x, x) == 0.5
    assert S.a12([5, 6, 7], [1, 2, 3]) == 1.0
    assert S.a12([1, 2, 3], [5, 6, 7]) == 0.0
    assert S.a12([1, 2], [2, 3]) == pytest.approx((0 + 0.5 + 0 + 0) / 4)


def test_a12_equals_scipy_u_over_n1n2_with_ties():
    g = rng(1)
    a, b = g.integers(0, 6, 23), g.integers(1, 7, 17)
    u = st.mannwhitneyu(a, b).statistic
    assert S.a12(a, b) == pytest.approx(u / (23 * 17))
    r = S.mann_whitney(a, b, "less")
    assert r.u == pytest.approx(u) and r.n_a == 23 and r.n_b == 17
    assert r.p == pytest.approx(st.mannwhitneyu(a, b, alternative="less").pvalue)


def test_mann_whitney_degenerate():
    assert S.mann_whitney([3, 3, 3], [3, 3]).p == 1.0
    assert S.mann_whitney([1, np.nan, 2], [3, 4]).n_a == 2  # NaNs dropped
    with pytest.raises(ValueError, match="empty"):
        S.mann_whitney([], [1, 2])
    with pytest.raises(ValueError, match="empty"):
        S.a12([1.0], [np.nan])


# --------------------------------------------------------------------------- Holm
def test_holm_hand_computed():
    # sorted 0.005, 0.01, 0.03, 0.04 -> x4, x3, x2, x1 = 0.02, 0.03, 0.06, 0.04 -> max 0.06
    adj = S.holm([0.01, 0.04, 0.03, 0.005])
    np.testing.assert_allclose(adj, [0.03, 0.06, 0.06, 0.02])


def test_holm_clip_nan_and_empty():
    np.testing.assert_allclose(S.holm([0.5, 0.6]), [1.0, 1.0])
    adj = S.holm([0.01, np.nan, 0.02])
    np.testing.assert_allclose(adj[[0, 2]], [0.02, 0.02])
    assert np.isnan(adj[1])
    assert S.holm([]).size == 0


# --------------------------------------------------------------------------- bootstrap
def test_bootstrap_ci_contains_true_median_and_is_seeded():
    x = rng(2).normal(10.0, 2.0, 400)
    lo, hi = S.bootstrap_ci(x, rng=rng(7), n_resamples=2000)
    assert lo < 10.0 < hi and hi - lo < 1.0
    assert S.bootstrap_ci(x, rng=rng(7), n_resamples=2000) == (lo, hi)
    assert S.bootstrap_ci(x, rng=7, n_resamples=2000) == (lo, hi)  # int seed
    assert S.bootstrap_ci(x, rng=rng(8), n_resamples=2000) != (lo, hi)


def test_bootstrap_ci_degenerate_never_raises():
    assert all(math.isnan(v) for v in S.bootstrap_ci([], rng=0))
    assert all(math.isnan(v) for v in S.bootstrap_ci([4.0], rng=0))
    assert S.bootstrap_ci([4, 4, 4, 4], rng=0) == (4.0, 4.0)
    lo, hi = S.bootstrap_ci([1, 1, 1, 1, 2], rng=0, n_resamples=500)  # BCa undefined
    assert np.isfinite([lo, hi]).all() and 1 <= lo <= hi <= 2
    with pytest.raises(TypeError):
        S.bootstrap_ci([1, 2, 3], rng=None)


# --------------------------------------------------------------------------- keyed generators
def test_keyed_rng_is_deterministic_and_each_key_has_its_own_stream():
    draw = lambda *key: S.keyed_rng(2007, *key).random(4).tolist()
    assert draw("start_error") == draw("start_error")
    streams = [draw(), draw("start_error"), draw("jacobian_baseline"), draw("start_error", "ci"),
               draw("start_error", 0), draw("start_error", 1), draw("start_error", "0"),
               draw("ci", "start_error"), S.keyed_rng(2008, "start_error").random(4).tolist()]
    assert len({tuple(x) for x in streams}) == len(streams)  # a trailing 0, the order, str vs int count
    assert draw() == np.random.default_rng(2007).random(4).tolist()  # no key: the seed's own stream
    # strings enter through sha256 (stable across processes and PYTHONHASHSEED), ints as themselves
    import hashlib
    word = int.from_bytes(hashlib.sha256(b"table_7_1").digest()[:8], "little")
    want = np.random.default_rng(np.random.SeedSequence(20261212, spawn_key=(word, 3))).random(4)
    assert S.keyed_rng(20261212, "table_7_1", 3).random(4).tolist() == want.tolist()
    for bad in (True, -1, 1.5, None, 2**32):
        with pytest.raises(TypeError):
            S.keyed_rng(0, "a", bad)
    with pytest.raises(TypeError):
        S.keyed_rng("2007", "a")


def _tuning_results(first_cell_runs: int) -> dict:
    """Synthetic results of every Table 7.1 / 7.2 cell of ga_pso_robot_ball, each cell its own data."""
    import pandas as pd

    from replication.studies.ga_pso_robot_ball import analysis as an

    cells = [an.ga_cell(pc, pm, n) for pc, pm, *_ in an.GA_ROWS for n in an.GA_N]
    cells += [an.pso_cell(c1, c2, w) for c1, c2 in an.PSO_ROWS for w in an.PSO_W]
    return {c: (pd.DataFrame({"fitness": rng(100 + i).normal(3.0, 1.0, first_cell_runs if i == 0 else 12)}), None)
            for i, c in enumerate(cells)}


def test_a_claims_ci_does_not_depend_on_an_earlier_claims_sample_size():
    """More runs in the first cell of Table 7.1 (more bootstrap draws for it) must leave the CIs
    of every later cell, of both tables, unchanged: each cell has its own generator."""
    from replication.studies.ga_pso_robot_ball import analysis as an

    few, many = _tuning_results(12), _tuning_results(30)
    t1, t2 = an.table_7_1(few), an.table_7_2(few)
    u1, u2 = an.table_7_1(many), an.table_7_2(many)
    assert (t1.ci_95 != "").all() and (t2.ci_95 != "").all()
    assert t1.ci_95.iloc[0] != u1.ci_95.iloc[0]  # its own data changed
    assert t1.ci_95.iloc[1:].tolist() == u1.ci_95.iloc[1:].tolist()
    assert t2.ci_95.tolist() == u2.ci_95.tolist()
    assert an.table_7_1(few).ci_95.tolist() == t1.ci_95.tolist()  # no state carried between calls


# --------------------------------------------------------------------------- JT trend
def _jt_stat(groups):
    return sum(((gj[None, :] > gi[:, None]).sum() + 0.5 * (gj[None, :] == gi[:, None]).sum())
               for i, gi in enumerate(groups) for gj in groups[i + 1:])


def _all_permutation_stats(values, sizes):
    """J for every distinct assignment of ``values`` to groups of the given sizes."""
    values, out = np.asarray(values, float), []
    idx = set(range(len(values)))

    def rec(rest, sizes, acc):
        if not sizes:
            out.append(_jt_stat(acc))
            return
        for comb in itertools.combinations(sorted(rest), sizes[0]):
            rec(rest - set(comb), sizes[1:], acc + [values[list(comb)]])
    rec(idx, list(sizes), [])
    return np.array(out)


def test_jt_trivial_exact():
    j, z, p, method = S.jonckheere_terpstra([[1], [2], [3]])
    assert (j, method) == (3.0, "exact") and p == pytest.approx(1 / 6)
    assert S.jonckheere_terpstra([[1], [2], [3]], "decreasing")[2] == pytest.approx(1.0)


def test_jt_exact_matches_brute_force_permutation():
    groups = [[1.2, 3.4, 2.2], [2.5, 4.1, 3.9], [5.0, 3.0, 4.4]]
    j, _, p, method = S.jonckheere_terpstra(groups)
    perm = _all_permutation_stats(sum(groups, []), [3, 3, 3])
    assert method == "exact" and j == _jt_stat([np.array(g) for g in groups])
    assert p == pytest.approx((perm >= j).mean(), abs=1e-12)
    p_dec = S.jonckheere_terpstra(groups, "decreasing")[2]
    assert p_dec == pytest.approx((perm <= j).mean(), abs=1e-12)


def test_jt_tied_asymptotic_close_to_brute_force_and_variance_exact():
    groups = [[1, 2, 2, 3], [2, 3, 3, 4], [3, 3, 4, 5]]
    j, z, p, method = S.jonckheere_terpstra(groups)
    perm = _all_permutation_stats(sum(groups, []), [4, 4, 4])
    assert method == "asymptotic"
    assert p == pytest.approx((perm >= j - 1e-9).mean(), abs=0.02)
    # the tie-corrected variance is the exact permutation variance of J
    assert ((j - perm.mean()) / z) ** 2 == pytest.approx(perm.var(), rel=1e-9)


def test_jt_two_groups_is_mann_whitney():
    g = rng(3)
    a, b = g.normal(0, 1, 7), g.normal(0.8, 1, 6)
    p = S.jonckheere_terpstra([a, b], method="exact")[2]
    assert p == pytest.approx(st.mannwhitneyu(b, a, alternative="greater", method="exact").pvalue)
    a, b = g.integers(0, 5, 30), g.integers(1, 6, 25)  # ties: asymptotic, no continuity
    p = S.jonckheere_terpstra([a, b])[2]
    ref = st.mannwhitneyu(b, a, alternative="greater", use_continuity=False,
                          method="asymptotic").pvalue
    assert p == pytest.approx(ref, rel=1e-9)


def test_jt_exact_and_asymptotic_agree_for_moderate_n():
    groups = [rng(4).normal(0.3 * i, 1, 10) for i in range(3)]
    p_ex = S.jonckheere_terpstra(groups, method="exact")[2]
    p_as = S.jonckheere_terpstra(groups, method="asymptotic")[2]
    assert p_ex == pytest.approx(p_as, abs=0.01)


def test_trend_test_increasing_identical_and_shuffled():
    g = rng(5)
    inc = [g.normal(mu, 1.0, 10) for mu in (0, 1, 2, 3)]
    r = S.trend_test(inc, [1, 2, 3, 4])
    assert r.p < 0.01 and r.rho > 0.5 and r.tau > 0.4 and r.n == 40
    assert S.trend_test(inc, [1, 2, 3, 4], "decreasing").p > 0.99
    assert S.trend_test(inc[::-1], [4, 3, 2, 1]).p == pytest.approx(r.p)  # sorted by x
    same = [np.arange(10.0)] * 4
    assert S.trend_test(same, [1, 2, 3, 4]).p > 0.1
    pooled = g.permutation(np.concatenate(inc))
    assert S.trend_test(np.split(pooled, 4), [1, 2, 3, 4], "two-sided").p > 0.1


def test_trend_test_bad_input():
    with pytest.raises(ValueError, match="distinct"):
        S.trend_test([[1], [2]], [1, 1])
    with pytest.raises(ValueError, match="x values"):
        S.trend_test([[1], [2]], [1, 2, 3])
    with pytest.raises(ValueError, match="at least 2"):
        S.trend_test([[1, 2]], [1])
    with pytest.raises(ValueError, match="empty"):
        S.trend_test([[1, 2], []], [1, 2])


# --------------------------------------------------------------------------- TOST / HL
def test_tost_same_distribution_generous_margin_equivalent():
    g = rng(6)
    a, b = g.normal(50, 5, 40), g.normal(50, 5, 40)
    t = S.tost_equivalence(a, b, margin=5.0)
    assert t.equivalent and t.p < 0.05 and t.p == max(t.p_lower, t.p_upper)
    assert -5 < t.ci[0] <= t.shift <= t.ci[1] < 5
    assert S.tost_equivalence(a, b, rel_margin=0.1).margin == pytest.approx(0.1 * np.median(b))


def test_tost_far_apart_not_equivalent():
    g = rng(7)
    b = g.normal(50, 1, 30)
    a = g.normal(50, 1, 30) + 3 * 2.0  # 3x the margin
    t = S.tost_equivalence(a, b, margin=2.0)
    assert not t.equivalent and t.p > 0.5 and t.shift == pytest.approx(6, abs=0.7)


def test_tost_skewed_counts_and_errors():
    g = rng(8)
    a, b = g.geometric(0.02, 60), g.geometric(0.02, 60)  # generations-to-solve-like
    t = S.tost_equivalence(a, b, rel_margin=1.0)
    assert 0 <= t.p <= 1 and t.ci[0] <= t.ci[1]
    with pytest.raises(ValueError, match="exactly one"):
        S.tost_equivalence(a, b)
    with pytest.raises(ValueError, match="positive"):
        S.tost_equivalence(a, b, margin=0.0)
    with pytest.raises(ValueError, match="positive"):
        S.relative_margin([0, 0, 0], 0.1)


def test_hodges_lehmann():
    shift, ci = S.hodges_lehmann([4, 5, 6], [1, 2, 3])
    assert shift == 3.0 and ci == (-math.inf, math.inf)  # too small for 95%
    g = rng(9)
    shift, (lo, hi) = S.hodges_lehmann(g.normal(2, 1, 50), g.normal(0, 1, 50))
    assert lo < 2 < hi and lo < shift < hi


# --------------------------------------------------------------------------- censored
def test_censored_summary():
    s = S.censored_summary([10, 20, 30, 99, 99], [0, 0, 0, 1, 1], cap=100)
    assert s["n"] == 5 and s["n_censored"] == 2 and s["censored"]
    assert s["max"] == 100 and s["median"] == 30 and not s["median_is_lower_bound"]
    s = S.censored_summary([5, 100, 100], [False, True, True])
    assert s["median"] == 100 and s["median_is_lower_bound"]
    s = S.censored_summary([], [])
    assert s["n"] == 0 and math.isnan(s["median"])
    with pytest.raises(ValueError, match="censoring flags"):
        S.censored_summary([1, 2], [True])


def test_logrank_faster_solver():
    g = rng(10)
    cap = 200
    a, b = np.minimum(g.geometric(0.05, 40), cap), np.minimum(g.geometric(0.01, 40), cap)
    z, p = S.logrank(a, a >= cap, b, b >= cap, "greater")
    assert p < 0.01 and z > 0
    assert S.logrank(a, a >= cap, b, b >= cap, "less")[1] > 0.99
    # MWU with censored runs at the cap is the conservative alternative
    assert S.mann_whitney(a, b, "less").p < 0.01
    with pytest.raises(ValueError):
        S.logrank([], [], b, b >= cap)


# --------------------------------------------------------------------------- verdicts
def test_verdict_from_tests():
    v = S.verdict_from_tests("c1", [("a", 0.001, True), ("b", 0.01, True)])
    assert v.verdict == "replicated" and v.claim_id == "c1" and "p_holm=0.002" in v.detail
    assert S.verdict_from_tests("c", [("a", 0.001, True), ("b", 0.4, True)]).verdict == "partly"
    # a part without a p-value was not tested: left out, as in combine_verdicts (was "partly")
    v = S.verdict_from_tests("c", [("a", 0.001, True), ("b", np.nan, True)])
    assert v.verdict == "replicated" and "not tested, left out" in v.detail
    v = S.verdict_from_tests("c", [("a", 0.001, False), ("b", 0.3, True)])
    assert v.verdict == "not replicated" and "wrong direction" in v.detail
    # Holm matters: 0.03 and 0.04 are each < 0.05 but 0.03 * 2 is not; both point the claimed
    # way, so the claim is not contradicted: "partly" (the old rule said "not replicated")
    v = S.verdict_from_tests("c", [("a", 0.03, True), ("b", 0.04, True)])
    assert v.verdict == "partly" and "none significantly" in v.detail
    assert S.verdict_from_tests("c", [("a", 0.03, True), ("b", 0.04, False)]).verdict == "not replicated"
    assert S.verdict_from_tests("c", []).verdict == "not testable at this scale"
    assert S.verdict_from_tests("c", [("a", np.nan, True)]).verdict == "not testable at this scale"


def test_verdict_number():
    x = rng(11).normal(100, 10, 50)
    assert S.verdict_number("n", 101.0, x, rng(0)).verdict == "replicated"
    assert S.verdict_number("n", 140.0, x, rng(0)).verdict == "partly"
    v = S.verdict_number("n", 200.0, x, rng(0))
    # the deviation is relative to the source's value and signed: (100 - 200) / 200
    assert v.verdict == "not replicated" and v.effect == pytest.approx(-0.5, abs=0.05)
    assert v.effect_name == S.DEVIATION and "deviation from the source -51%" in v.detail
    assert S.verdict_number("n", 100.0, x, rng(0), statistic="mean").test.endswith("mean")
    assert S.verdict_number("n", 1.0, [], rng(0)).verdict == "not testable at this scale"
    assert S.verdict_number("n", 5.0, [5, 5, 5], rng(0)).verdict == "replicated"
    assert S.verdict_number("n", 0.0, [0, 0], rng(0)).verdict == "replicated"
    assert S.verdict_number("n", 1.0, [0, 0], rng(0)).verdict == "not replicated"
    with pytest.raises(ValueError, match="median"):
        S.verdict_number("n", 1.0, x, rng(0), statistic="mode")


def test_verdict_number_carries_the_ci_it_was_decided_on():
    """A row shows the verdict's own CI: the same bootstrap, drawn once, not recomputed."""
    x = rng(11).normal(100, 10, 50)
    v = S.verdict_number("n", 140.0, x, S.keyed_rng(1, "n"), statistic="mean")
    assert v.ci == S.bootstrap_ci(x, np.mean, rng=S.keyed_rng(1, "n"))
    assert v.ci != S.bootstrap_ci(x, np.mean, rng=S.keyed_rng(2, "n"))
    lo, hi = v.ci
    assert lo < v.statistic < hi and f"{lo:.4g}, {hi:.4g}" in v.detail
    assert S.verdict_number("n", 1.0, [], rng(0)).ci is None


def test_verdict_difference():
    g = rng(12)
    b = g.normal(0, 1, 30)
    v = S.verdict_difference("d", g.normal(2, 1, 30), b, "greater")
    assert v.verdict == "replicated" and v.effect > 0.8 and v.n == "n=30 vs 30"
    assert S.verdict_difference("d", b[:10] + 0.2, b[10:20], "greater").verdict == "partly"
    assert S.verdict_difference("d", g.normal(-2, 1, 30), b, "greater").verdict == "not replicated"
    assert S.verdict_difference("d", g.normal(-2, 1, 30), b, "less").verdict == "replicated"
    assert S.verdict_difference("d", g.normal(-2, 1, 30), b, "two-sided").verdict == "replicated"
    assert S.verdict_difference("d", [], b).verdict == "not testable at this scale"
    assert S.verdict_difference("d", [7, 7, 7], [7, 7]).verdict == "not testable at this scale"


def test_verdict_equivalence():
    g = rng(13)
    b = g.normal(50, 5, 40)
    assert S.verdict_equivalence("e", g.normal(50, 5, 40), b, margin=5.0).verdict == "replicated"
    assert S.verdict_equivalence("e", g.normal(50, 5, 8), b, margin=1.0).verdict == "partly"
    v = S.verdict_equivalence("e", g.normal(60, 5, 40), b, margin=2.0)
    assert v.verdict == "not replicated" and "significantly different" in v.detail
    v = S.verdict_equivalence("e", g.normal(50, 5, 40), b, rel_margin=0.1)
    assert v.verdict == "replicated"
    assert S.verdict_equivalence("e", [3, 3, 3], [3, 3, 3], margin=1.0).verdict == "replicated"
    assert S.verdict_equivalence("e", [], b, margin=1.0).verdict == "not testable at this scale"


def test_verdict_trend():
    g = rng(14)
    inc = [g.normal(mu, 1, 10) for mu in (0, 1, 2)]
    v = S.verdict_trend("t", inc, [1, 2, 3], "increasing")
    assert v.verdict == "replicated" and v.effect > 0 and v.n == "n=10/10/10"
    weak = [np.array([0.0, 2.1, 1.0]), np.array([0.5, 1.9, 1.4]), np.array([1.1, 0.2, 2.4])]
    assert S.verdict_trend("t", weak, [1, 2, 3]).verdict == "partly"
    assert S.verdict_trend("t", inc, [1, 2, 3], "decreasing").verdict == "not replicated"
    assert S.verdict_trend("t", [[1.0], [], []], [1, 2, 3]).verdict == "not testable at this scale"
    assert S.verdict_trend("t", [[2, 2], [2, 2]], [1, 2]).verdict == "not testable at this scale"
    assert S.verdict_trend("t", [inc[0], [], inc[2]], [1, 2, 3]).verdict == "replicated"


def test_verdict_fields():
    v = S.verdict_difference("x", [1, 2, 3, 4], [2, 3, 4, 5], "less")
    assert v.verdict in S.VERDICTS and isinstance(v.detail, str) and v.detail.endswith(".")
    assert isinstance(v.statistic, float) and isinstance(v.p, float)


def test_power_gate_makes_underpowered_failures_not_testable():
    fail = S.Verdict("c", "not replicated", "MWU", 1.0, 0.4, 0.5, "n=6 vs 6", "p=0.4")
    win = S.Verdict("c", "replicated", "MWU", 1.0, 0.01, 0.9, "n=6 vs 6", "p=0.01")
    few, ok, censored = {"a": (6, 0)}, {"a": (10, 2)}, {"a": (10, 3)}
    assert S.underpowered(ok) == ""
    assert "a n=10, 3 censored" in S.underpowered(censored)
    gated = S.power_gate(fail, few)
    assert gated.verdict == "not testable at this scale" and "p=0.4" in gated.detail
    assert S.power_gate(fail, censored).verdict == "not testable at this scale"
    assert S.power_gate(fail, ok).verdict == "not replicated"  # enough runs: the failure stands
    assert S.power_gate(win, few).verdict == "replicated"  # conservative test: significance stands
    assert S.power_gate(win, few, always=True).verdict == "not testable at this scale"


# --------------------------------------------------------------------------- the fixed rules
def test_number_rule_measures_the_deviation_against_the_source_with_its_sign():
    """The old rule divided by the replicated value: 15 vs 211.75 read as 1311%, and a verdict
    flipped with the denominator (-0.258 vs -0.33: 28% "partly" that way, 22% "replicated")."""
    verdict, dev = S.number_rule(211.75, 15.0)
    assert dev == pytest.approx((15 - 211.75) / 211.75) and verdict == "not replicated"
    verdict, dev = S.number_rule(-0.33, -0.2582)
    assert dev == pytest.approx(0.2176, abs=1e-3) and verdict == "replicated"
    assert S.number_rule(-0.33, -0.4)[1] < 0  # worse than the source: negative
    assert S.number_rule(0.0, 0.0) == ("replicated", 0.0)
    assert S.number_rule(0.0, 1.0)[1] == math.inf


def test_holm_runs_over_the_tested_parts_only():
    """A part its study gated out (testable False) is neither corrected for nor counted: with
    the old rule, 0.03 alone among two parts became 0.06 and the claim "not replicated"."""
    v = S.verdict_from_tests("c", [("a", 0.03, True), ("b", 0.5, True, False)])
    assert v.verdict == "replicated" and "p_holm=0.03)" in v.detail and "left out" in v.detail
    assert "1 tested of 2" in v.test
    v = S.verdict_from_tests("c", [("a", 0.03, True), ("b", 0.5, True)])  # both tested
    assert v.verdict == "partly" and "p_holm=0.06" in v.detail
    assert S.verdict_from_tests("c", [("a", 0.01, True, False)]).verdict == S.NOT_TESTABLE


def test_combine_verdicts_leaves_out_what_the_run_could_not_show():
    assert S.combine_verdicts(["replicated", S.DIFFERS]) == "replicated"
    assert S.combine_verdicts([S.DIFFERS, S.NOT_TESTABLE]) == S.DIFFERS
    assert S.combine_verdicts([S.NOT_TESTABLE]) == S.NOT_TESTABLE
    assert S.combine_verdicts(["not replicated", S.NOT_TESTABLE]) == "not replicated"


def test_each_verdict_names_its_effect_statistic():
    g = rng(3)
    a, b = g.normal(1, 1, 20), g.normal(0, 1, 20)
    assert S.verdict_difference("d", a, b).effect_name == "A12"
    assert S.verdict_equivalence("e", a, b, 0.5).effect_name == "A12"
    assert S.verdict_trend("t", [b, a], [0, 1]).effect_name == "Kendall tau"
    assert S.verdict_number("n", 1.0, a, rng(0)).effect_name == S.DEVIATION

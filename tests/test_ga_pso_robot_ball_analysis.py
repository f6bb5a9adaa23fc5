"""The ga_pso_robot_ball analysis on synthetic tables shaped like the runner's."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from replication.studies.ga_pso_robot_ball import analysis as an

CONFIG = Path(__file__).resolve().parents[1] / "experiments" / "ga_pso_robot_ball" / "config.yaml"


def _fake(conds, runs, gens, effect, rng):
    """(trials, logs) per condition; ``effect(name)`` shifts a condition's fitness."""
    out = {}
    for name in conds:
        seeds = np.arange(runs)
        logs = []
        for s in seeds:
            best = np.cumsum(rng.uniform(0, 0.2, gens)) + effect(name, "curve") * np.arange(gens) / gens
            logs.append(pd.DataFrame({"condition": name, "seed": s, "generation": np.arange(gens),
                                      "evaluations": 40 * (np.arange(gens) + 1), "steps": 1000,
                                      "best": best, "mean": best / 2, "std": 0.1}))
        logs = pd.concat(logs, ignore_index=True)
        fit = logs.groupby("seed").best.max().to_numpy() + effect(name, "final")
        solved = np.full(runs, name.startswith("xor"))
        out[name] = (pd.DataFrame({"study": an.STUDY, "condition": name, "seed": seeds, "scale": "quick",
                                   "solved": solved, "generations": gens, "fitness": fit,
                                   "connections": 45, "nodes": 7, "evaluations": 40 * gens,
                                   "failures": [{"nonfinite": 0}] * runs}), logs)
    return out


def _effect(name, kind):
    if kind == "curve":
        return 3.0 if name.startswith("cmp_ga_h10") or name.startswith("cmp_ga_h20") else 0.0
    bonus = {"pso_c05_c05_wdecay": 3.0, "cmp_pso_h2": 2.0, "cmp_pso_h5": 2.0}.get(name, 0.0)
    if name.startswith("pso") and name.endswith("wdecay"):
        bonus += 1.0
    if name.startswith("ga") and "_pm005_" in name:
        bonus += 1.5
    if name.startswith("ga") and name.endswith("_n2") and not name.startswith("ga_pc01"):
        bonus += 1.0
    if name.startswith("ga_pc01") and name.endswith("_n30"):
        bonus += 1.0
    return bonus


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    results = _fake(conds, 10, 12, _effect, np.random.default_rng(0))
    paper = tmp_path_factory.mktemp("paper")
    an.analyse(results, "quick", paper, None)
    return paper / an.STUDY, results


def test_every_claim_gets_a_verdict_and_files_exist(written):
    out, _ = written
    claims = pd.read_csv(out / "claims.csv")
    orig = pd.read_csv(CONFIG.parent / "original.csv")
    assert list(claims.claim_id) == list(orig.claim_id)
    assert claims.verdict.notna().all()
    for stem in ("tables/table7_1_ga_tuning", "tables/table7_2_pso_tuning", "tables/table7_3_settings"):
        assert (out / f"{stem}.csv").is_file() and (out / f"{stem}.md").is_file()
    assert (out / "figures" / "fig7_3_best_fitness.png").is_file() or list((out / "figures").glob("fig7_3*"))
    assert len(list((out / "figures").glob("fig7_4_*"))) >= 3
    assert "Non-finite worlds (scored 0): 0." in (out / "notes.md").read_text()


def test_planted_effects_are_found(written):
    out, _ = written
    v = pd.read_csv(out / "claims.csv").set_index("claim_id").verdict
    assert v["best_pso_setting"] == "replicated"
    assert v["best_ga_mutation"] == "replicated"
    assert v["pso_small_nets"] == "replicated"
    assert v["xor_check"] == "replicated"
    # below the paper scale the tables are tested for their order at 10 runs per cell; a failed
    # order at the quick budget (a small share of the thesis's world-steps) is gated by the
    # budget, and the row keeps what the test gave
    claims = pd.read_csv(out / "claims.csv", keep_default_na=False).set_index("claim_id")
    for cid in ("ga_tuning", "pso_tuning"):
        row = claims.loc[cid]
        assert row.reason == "budget" and float(row.budget_ratio) < 0.01
        assert row.verdict != "not testable at this scale" or "At this scale the test gave" in row.detail
        assert 0 <= float(row.power) <= 1  # the order rule's power at this run's runs per cell
    power = pd.read_csv(out / "tables" / "tuning_order_power.csv")
    assert list(power.table.unique()) == ["table7_1", "table7_2"] and power.p_replicated.between(0, 1).all()
    assert "Order of the tuning tables" in (out / "notes.md").read_text()
    t1 = pd.read_csv(out / "tables" / "table7_1_ga_tuning.csv")
    assert len(t1) == 24 and (t1.runs == 10).all() and t1.original.iloc[0] == 4.11


def test_no_effect_gives_no_difference_verdicts():
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    results = _fake(conds, 10, 12, lambda n, k: 0.0, np.random.default_rng(1))
    rows, _, _ = an.claims(results, "quick")
    v = {r["claim_id"]: r["verdict"] for r in rows}
    assert v["pso_small_nets"] in ("not replicated", "partly")
    assert v["best_pso_setting"] != "replicated"


def test_too_few_runs_are_not_testable():
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    results = _fake(conds, 3, 5, _effect, np.random.default_rng(2))
    rows, _, _ = an.claims(results, "quick")
    v = {r["claim_id"]: r for r in rows}
    for cid in ("best_pso_setting", "best_ga_mutation", "pso_small_nets", "ga_medium_nets", "large_nets",
                "ga_tuning", "pso_tuning"):
        assert v[cid]["verdict"] == "not testable at this scale" and "not testable at this scale" in v[cid]["detail"]


def test_paper_scale_compares_cells_to_the_originals():
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    # fitness near the thesis's numbers in every cell -> the table rows replicate
    orig = {an.ga_cell(pc, pm, n): o for pc, pm, *os in an.GA_ROWS for n, o in zip(an.GA_N, os)}
    results = _fake(conds, 10, 4, lambda n, k: 0.0, np.random.default_rng(3))
    for name, o in orig.items():
        t = results[name][0]
        t["fitness"] = o + np.random.default_rng(4).normal(0, 0.05, len(t))
    rows, _, _ = an.claims(results, "paper")
    row = {r["claim_id"]: r for r in rows}["ga_tuning"]
    assert row["verdict"] == "replicated" and "Order: replicated" in row["detail"]


# --------------------------------------------------------------------------- the tables' order
def _original(table: str) -> dict[str, float]:
    """Condition -> the thesis's value of every cell of Table 7.1 or 7.2."""
    if table == "ga":
        return {an.ga_cell(pc, pm, n): o for pc, pm, *os in an.GA_ROWS for n, o in zip(an.GA_N, os)}
    return {an.pso_cell(c1, c2, w): o for (c1, c2), os in an.PSO_ROWS.items() for w, o in zip(an.PSO_W, os)}


def _grid(value, runs: int = 10, noise: float = 0.05, seed: int = 5) -> dict:
    """Fake results whose grid cell c has fitness ``value(c, thesis's value)`` + N(0, noise)."""
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    results = _fake(conds, runs, 4, lambda n, k: 0.0, np.random.default_rng(seed))
    rng = np.random.default_rng(seed + 1)
    for table in ("ga", "pso"):
        for name, o in _original(table).items():
            t = results[name][0]
            t["fitness"] = value(name, o) + rng.normal(0, noise, len(t))
    return results


def _tuning_verdicts(results: dict, scale: str = "quick") -> dict[str, dict]:
    rows, _, _ = an.claims(results, scale)
    return {r["claim_id"]: r for r in rows if r["claim_id"] in ("ga_tuning", "pso_tuning")}


def test_concordant_tables_replicate():
    """Cell means a shrunk copy of the thesis's (as a short budget would give): replicated."""
    v = _tuning_verdicts(_grid(lambda name, o: 0.2 * o))
    for row in v.values():
        assert row["verdict"] == "replicated", row["detail"]
        assert row["effect"] > 0.9 and row["p"] < 0.01 and "within our top quarter" in row["detail"]


def test_reversed_tables_do_not_replicate():
    v = _tuning_verdicts(_grid(lambda name, o: -o))
    for row in v.values():
        assert row["verdict"] == "not replicated", row["detail"]
        assert row["effect"] < -0.9 and row["p"] > 0.5 and "outside our top quarter" in row["detail"]


def test_one_part_gives_partly():
    """Concordant but the thesis's best cell pushed to the bottom; reversed but the best cell on top."""
    best = {t: max(_original(t), key=_original(t).get) for t in ("ga", "pso")}
    v = _tuning_verdicts(_grid(lambda name, o: 0.0 if name in best.values() else o))
    assert all(row["verdict"] == "partly" and row["p"] < 0.05 for row in v.values())
    v = _tuning_verdicts(_grid(lambda name, o: 10.0 if name in best.values() else -o))
    assert all(row["verdict"] == "partly" and row["p"] > 0.05 and "within our top quarter" in row["detail"]
               for row in v.values())


def test_unrelated_tables_rarely_replicate():
    """No relation to the thesis's order (every cell the same true mean): rho is significant in
    about alpha of the tables; checked over 40 independent tables (binomial, generous bound)."""
    sig = 0
    for seed in range(40):
        x = [np.random.default_rng([seed, i]).normal(0, 1, 10) for i in range(24)]
        sig += an.rank_order(np.arange(24.0), x, np.random.default_rng(seed)).p < an.ALPHA
    assert sig <= 8  # P(Binomial(40, 0.05) > 8) < 0.001


def test_rank_rule():
    assert an.rank_rule(0.5, 0.01, 1, 6) == "replicated"
    assert an.rank_rule(0.5, 0.01, 7, 6) == "partly"
    assert an.rank_rule(0.5, 0.20, 6, 6) == "partly"
    assert an.rank_rule(-0.5, 0.01, 6, 6) == "partly"  # a "significant" p needs rho > 0
    assert an.rank_rule(0.5, 0.05, 7, 6) == "not replicated"  # p < alpha, strictly


def test_permutation_p_agrees_with_scipy_without_ties():
    from scipy import stats

    rng = np.random.default_rng(7)
    x, y = rng.normal(size=30), rng.normal(size=30)
    y += 0.4 * x
    rho, p = an.spearman_greater(x, y, np.random.default_rng(8))
    ref = stats.spearmanr(x, y, alternative="greater")
    assert rho == pytest.approx(ref.statistic) and p == pytest.approx(ref.pvalue, abs=0.01)


def test_rank_of_the_best_cell_and_its_interval():
    orig = np.array([1.0, 2.0, 3.0, 4.0])
    samples = [np.full(10, v) for v in (4.0, 3.0, 2.0, 1.0)]  # no noise: the interval is a point
    r = an.rank_order(orig, samples, np.random.default_rng(0))
    assert (r.best, r.rank, r.top, r.rank_ci, r.top_share) == (3, 4, 1, (4.0, 4.0), 0.0)


def test_power_follows_the_noise():
    """The power estimate is high when cells differ much more than their runs and grows with the
    runs per cell when they do not; cells without a true difference do not look different."""
    orig = np.array([c for _, _, *cs in an.GA_ROWS for c in cs])
    z = (orig - orig.mean()) / orig.std()
    rng = np.random.default_rng(9)
    clear = an.rank_power(orig, [o + rng.normal(0, 0.1, 10) for o in orig], np.random.default_rng(1))
    noisy = an.rank_power(orig, [0.15 * v + rng.normal(0, 1, 10) for v in z], np.random.default_rng(2))
    flat = an.rank_power(orig, [rng.normal(0, 1, 10) for _ in orig], np.random.default_rng(3))
    assert (clear.p_replicated > 0.9).all() and clear.attrs["kruskal_p"] < 1e-6
    assert np.all(np.diff(noisy.p_replicated) > -0.05)
    assert noisy.p_replicated.iloc[-1] > noisy.p_replicated.iloc[0] + 0.1
    # no spread measured: the simulated tables are null tables, rho significant in about alpha
    assert flat.attrs["kruskal_p"] > 0.01 and flat.attrs["sd_between"] == 0
    assert (flat.p_rho_significant < 0.1).all()

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("ga_pso_robot_ball_analysis")]

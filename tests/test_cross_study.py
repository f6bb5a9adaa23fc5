"""cross_study: normalisation, the budget cap, Holm against hand-computed references, the
method x task table builder, the rankings, the anchors' data, and the report's handling of a
study of findings (no claims, no summary row, its own section)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import EXPERIMENTS

from replication.analysis import report
from replication.analysis import stats as st
from replication.config import conditions
from replication.studies import STUDIES, get_study, registry
from replication.studies.cross_study import analysis as cx


# -- normalisation and the budget ---------------------------------------------------------------
def test_normalise_maps_the_anchors_to_0_and_1_linearly():
    out = cx.normalise(np.array([9.6, 500.0, 254.8, 0.0]), zero=9.6, best=500.0)
    np.testing.assert_allclose(out, [0.0, 1.0, 0.5, -9.6 / 490.4])
    assert cx.normalise(-0.4234935, zero=-0.846987, best=0.0) == pytest.approx(0.5)


@pytest.mark.parametrize("zero,best", [(1.0, 1.0), (2.0, 1.0), (np.nan, 1.0), (0.0, np.inf)])
def test_normalise_refuses_anchors_that_do_not_span_an_interval(zero, best):
    with pytest.raises(ValueError, match="anchors must satisfy zero < best"):
        cx.normalise(0.5, zero, best)


def test_best_within_budget_ignores_the_generation_that_overshoots():
    log = pd.DataFrame({"evaluations": [50, 100, 150], "best": [1.0, 3.0, 9.0]})
    assert cx.best_within_budget(log, 120) == (3.0, 100)
    assert cx.best_within_budget(log, 150) == (9.0, 150)
    best, spent = cx.best_within_budget(log, 40)
    assert np.isnan(best) and spent == 0


# -- Holm ---------------------------------------------------------------------------------------
def test_holm_matches_hand_computed_references():
    # sorted p times (m - i): 0.01*5, 0.02*4, 0.03*3, 0.04*2, 0.05*1 -> running max 0.05, 0.08,
    # 0.09, 0.09, 0.09
    np.testing.assert_allclose(st.holm([0.01, 0.02, 0.03, 0.04, 0.05]), [0.05, 0.08, 0.09, 0.09, 0.09])
    # unsorted input keeps its order; 0.2 * 3 = 0.6, 0.01 * 2 -> max(0.6, 0.02)... sorted: 0.001*4,
    # 0.01*3, 0.2*2, 0.5*1 -> 0.004, 0.03, 0.4, max(0.4, 0.5) = 0.5
    np.testing.assert_allclose(st.holm([0.2, 0.001, 0.5, 0.01]), [0.4, 0.004, 0.5, 0.03])
    # a large p clips at 1
    np.testing.assert_allclose(st.holm([0.4, 0.6]), [0.8, 0.8])


# -- the table builder and the rankings ----------------------------------------------------------
def _runs(values: dict[tuple[str, str], list[float]]) -> pd.DataFrame:
    rows = [{"condition": f"{m}_{t}", "method": m, "task": t, "seed": s, "budget": 100,
             "evaluations": 100, "evaluations_run": 100, "best": v, "normalised": v}
            for (m, t), vs in values.items() for s, v in enumerate(vs)]
    return pd.DataFrame(rows)


@pytest.fixture
def synthetic():
    rng = np.random.default_rng(7)
    values = {("cmaes", "xor"): list(0.9 + 0.01 * rng.standard_normal(10)),
              ("ga", "xor"): list(0.5 + 0.01 * rng.standard_normal(10)),
              ("pso", "xor"): list(0.5 + 0.01 * rng.standard_normal(10)),
              ("neat", "xor"): list(0.1 + 0.01 * rng.standard_normal(10))}
    runs = _runs(values)
    meta = runs[["condition", "method", "task", "budget"]].drop_duplicates().reset_index(drop=True)
    absent = pd.DataFrame({"method": ["sane"], "task": ["xor"], "reason": ["sigmoid outputs"]})
    return runs, meta, absent, values


def test_cell_table_has_every_method_with_medians_cis_and_absent_reasons(synthetic):
    runs, meta, absent, values = synthetic
    cells = cx.cell_table(runs, meta, absent)
    assert list(cells.method) == list(cx.METHODS)
    byname = cells.set_index("method")
    for (m, _), vs in values.items():
        assert byname.loc[m, "median_normalised"] == pytest.approx(np.median(vs))
        assert byname.loc[m, "ci_low"] <= byname.loc[m, "median_normalised"] <= byname.loc[m, "ci_high"]
        assert byname.loc[m, "n"] == 10 and byname.loc[m, "absent"] == ""
    assert byname.loc["sane", "absent"] == "sigmoid outputs" and byname.loc["sane", "n"] == 0
    assert byname.loc["eant2", "absent"] == "no condition"
    # same inputs, same bytes (the bootstrap is seeded)
    pd.testing.assert_frame_equal(cells, cx.cell_table(runs, meta, absent))
    wide = cx.wide_table(cells).set_index("method")
    assert wide.loc["SANE", "xor"] == "absent"
    assert wide.loc["CMA-ES", "xor"].startswith(f"{byname.loc['cmaes', 'median_normalised']:.3f} [")


def test_rankings_follow_the_medians_and_holm_corrected_tests(synthetic):
    runs, meta, absent, _ = synthetic
    cells = cx.cell_table(runs, meta, absent)
    pairs = cx.pairwise_table(runs, ["xor"])
    assert len(pairs) == 6  # 4 methods present: 4 choose 2
    np.testing.assert_allclose(pairs.p_holm, st.holm(pairs.p))
    ranks = cx.ranking_table(cells, pairs)
    assert list(ranks.method) == ["cmaes", "ga", "pso", "neat"] or list(ranks.method) == ["cmaes", "pso", "ga", "neat"]
    top = ranks.iloc[0]
    assert top.tied_with_top and set(top.beats.split()) == {"ga", "pso", "neat"}
    mid = ranks[ranks.method == "ga"].iloc[0]
    assert "pso" in mid.no_difference.split() and "neat" in mid.beats.split()
    assert not ranks[ranks.method == "neat"].iloc[0].tied_with_top


def test_identical_samples_are_never_significant():
    runs = _runs({("ga", "gathering"): [0.0] * 10, ("pso", "gathering"): [0.0] * 10})
    pairs = cx.pairwise_table(runs, ["gathering"])
    assert pairs.p.tolist() == [1.0] and not pairs.significant.any()


# -- the study's data ---------------------------------------------------------------------------
def test_every_cell_of_a_task_has_the_same_budget_and_absent_cells_are_really_absent():
    for scale in ("smoke", "quick", "paper"):
        conds = conditions("cross_study", scale)
        by_task: dict[str, set] = {}
        for c in conds:
            by_task.setdefault(c.task, set()).add((c.max_evaluations, c.episodes, c.max_steps,
                                                   tuple(sorted(c.task_params.items(), key=str))))
        assert all(len(v) == 1 for v in by_task.values()), by_task
    present = {(c.method, c.task) for c in conditions("cross_study", "quick")}
    absent = cx.absent_cells()
    assert not present & set(zip(absent.method, absent.task))
    assert len(present) + len(absent) == len(cx.METHODS) * len(by_task)
    assert all(c.runs >= 10 for c in conditions("cross_study", "quick"))


def test_best_known_values_are_the_tasks_bounds():
    from replication.tasks.classic_control.cartpole import MAX_STEPS
    from replication.tasks.gathering.env import TIME_BONUS

    known = pd.read_csv(EXPERIMENTS / "cross_study" / "best_known.csv").set_index("task")
    snaps = {c.task: c.task_params.get("snapshots") for c in conditions("cross_study", "quick")}
    assert known.loc["cartpole", "best"] == MAX_STEPS
    assert known.loc["xor", "best"] == 1.0
    assert known.loc["robot_ball", "best"] == snaps["robot_ball"]
    assert known.loc["gathering", "best"] == 100.0 + TIME_BONUS
    assert np.isnan(known.loc["servoing", "best"])  # computed by the settings rule


def test_zero_anchor_of_xor_is_an_all_zero_answer():
    from replication.studies.cross_study import settings

    conds = settings.task_conditions("smoke")
    assert settings.zero_fitness(conds["xor"]) == pytest.approx(0.75)  # MSE 1 -> 1 - 1/4


# -- the report -----------------------------------------------------------------------------------
def test_cross_study_is_a_registered_study_of_findings():
    assert "cross_study" in STUDIES and get_study("cross_study").findings
    assert report.original_values("cross_study").empty


#: the findings studies, as the entry points hand them to the report writer
FINDINGS = [s for s in STUDIES if get_study(s).findings]


def _paper(tmp_path, claims_rows: int = 0):
    paper = tmp_path / "paper"
    for study in ("neat_a1", "cross_study"):
        (paper / study).mkdir(parents=True)
    pd.DataFrame({"claim_id": ["a", "b"], "quantity": ["q", "q"], "original": ["", ""],
                  "verdict": ["replicated", "partly"]}).to_csv(paper / "neat_a1" / "claims.csv", index=False)
    pd.DataFrame(columns=report.CLAIM_COLUMNS).iloc[:0].to_csv(paper / "cross_study" / "claims.csv", index=False)
    (paper / "cross_study" / "notes.md").write_text("**Findings of this package.** table here\n")
    return paper


def test_summary_leaves_a_findings_study_out_and_says_so(tmp_path):
    paper = _paper(tmp_path)
    rows = report.summary_rows(["neat_a1", "cross_study"], "quick", paper, FINDINGS)
    assert list(rows.study) == ["`neat_a1`"]
    table = report.summary_table(["neat_a1", "cross_study"], "quick", paper, FINDINGS)
    assert "Not in this table: `cross_study`, findings of this package, not claims of a source" in table
    assert "cross_study" not in report.summary_table(["neat_a1"], "quick", paper, FINDINGS)


def test_report_gives_a_findings_study_its_own_section_and_counts_no_claims(tmp_path):
    import shutil

    from conftest import ROOT

    paper = _paper(tmp_path)
    shutil.rmtree(paper / "neat_a1")
    shutil.copytree(ROOT / "paper" / "neat_a1", paper / "neat_a1")
    n_a1 = len(pd.read_csv(paper / "neat_a1" / "claims.csv"))
    report.write_report(["neat_a1", "cross_study"], "quick", paper, tmp_path / "results", FINDINGS)
    text = (paper / "replication.md").read_text()
    assert "## cross_study: findings of this package, not claims of a source" in text
    assert "**Findings of this package.** table here" in text
    verdicts = text.split("Verdicts over all claims (configuration reviews included): ")[1].split(".\n")[0]
    assert sum(int(part.rsplit(": ", 1)[1]) for part in verdicts.split(", ")) == n_a1
    # a findings study whose claims.csv holds rows is refused
    pd.DataFrame({"claim_id": ["x"], "verdict": ["replicated"]}).to_csv(paper / "cross_study" / "claims.csv")
    with pytest.raises(ValueError, match="a findings study has no claims"):
        report.write_report(["neat_a1", "cross_study"], "quick", paper, tmp_path / "results", FINDINGS)


def test_publish_and_compare_accept_the_findings_study(tmp_path):
    import json

    from replication.analysis import compare

    new = tmp_path / "new"
    for study in STUDIES:
        (new / study).mkdir(parents=True)
        cols = report.CLAIM_COLUMNS
        rows = [] if get_study(study).findings else [dict.fromkeys(cols, "x")]
        pd.DataFrame(rows, columns=cols).to_csv(new / study / "claims.csv", index=False)
    (new / "replication.md").write_text("# Replication report\n")
    (new / "PROVENANCE.json").write_text(json.dumps({"scale": compare.default_scale(),
                                                     "studies": list(STUDIES)}))
    assert compare.publish_problem(new, registry()) is None
    (new / "cross_study" / "claims.csv").unlink()
    assert "no claims.csv for cross_study" in compare.publish_problem(new, registry())
    # the comparison treats an empty claims table like any file: identical when equal
    old = tmp_path / "old"
    (old / "cross_study").mkdir(parents=True)
    for d in (new, old):
        pd.DataFrame(columns=report.CLAIM_COLUMNS).to_csv(d / "cross_study" / "claims.csv", index=False)
        pd.DataFrame({"task": ["xor"], "median_normalised": [0.5]}).to_csv(d / "cross_study" / "cells.csv", index=False)
    res = compare.compare(new, old, registry())
    assert {"cross_study/claims.csv", "cross_study/cells.csv"} <= set(res["identical"])


def test_ranked_text_marks_equal_medians():
    assert cx.ranked_text(["cmaes", "ga", "pso"], [0.9, 0.5, 0.5]) == "CMA-ES (0.90) > GA (0.50) = PSO (0.50)"


def test_fmt_never_prints_a_negative_zero():
    assert cx.fmt(-6.9e-10, 2) == "0.00" and cx.fmt(-0.004, 3) == "-0.004" and cx.fmt(0.2083, 2) == "0.21"


# -- the anytime view: curves, the budget rule, P(best), CD, runs needed -------------------------
from replication.studies.cross_study import anytime  # noqa: E402


def test_best_so_far_is_the_running_best_of_generations_ended_within_each_budget():
    log = pd.DataFrame({"evaluations": [20, 40, 60], "best": [1.0, 0.5, 3.0]})
    out = anytime.best_so_far(log, np.array([10, 20, 39, 40, 59, 60, 1000]))
    np.testing.assert_array_equal(out, [np.nan, 1.0, 1.0, 1.0, 1.0, 3.0, 3.0])


def test_curve_band_holds_the_median_and_is_seeded():
    rng = np.random.default_rng(3)
    vals = rng.uniform(size=(10, 5))
    vals[2, 0] = np.nan  # one run has no value at the first point: no median there
    med, lo, hi = anytime.curve_band(vals, np.random.default_rng(1))
    assert np.isnan(med[0]) and np.isnan(lo[0])
    np.testing.assert_allclose(med[1:], np.median(vals[:, 1:], axis=0))
    assert (lo[1:] <= med[1:]).all() and (med[1:] <= hi[1:]).all()
    again = anytime.curve_band(vals, np.random.default_rng(1))
    np.testing.assert_array_equal(lo, again[1])


def test_task_grid_is_log_spaced_from_the_first_generation_to_the_budget():
    g = anytime.task_grid(16, 2000, points=10)
    assert g[0] == 16 and g[-1] == 2000 and (np.diff(np.log(g)) > 0).all()
    assert anytime.candidates(600, 3) == [600, 300, 150, 75]


def _cells(medians: dict[str, tuple[float, float, float]]) -> pd.DataFrame:
    return pd.DataFrame([{"method": m, "median_normalised": v, "ci_low": lo, "ci_high": hi}
                         for m, (v, lo, hi) in medians.items()])


def test_the_rule_prefers_fewest_cells_at_a_bound_then_the_larger_budget_and_never_a_tied_column():
    assert anytime.at_bound(1.0, 0.96, 1.0) == "ceiling"
    assert anytime.at_bound(0.0, 0.0, 0.2) == "floor"
    assert anytime.at_bound(0.5, 0.0, 1.0) == ""
    by_budget = {
        400: _cells({"ga": (1.0, 1.0, 1.0), "pso": (1.0, 0.9, 1.0)}),        # two at the ceiling
        200: _cells({"ga": (1.0, 0.95, 1.0), "pso": (0.6, 0.4, 0.8)}),       # one
        100: _cells({"ga": (0.7, 0.5, 0.9), "pso": (0.3, 0.1, 0.5)}),        # none
        50: _cells({"ga": (0.2, 0.1, 0.3), "pso": (0.1, 0.0, 0.3)}),         # none, smaller
        25: None,                                                            # a run without a value
    }
    rows = anytime.rule_rows("t", list(by_budget), by_budget.__getitem__, str.upper)
    chosen = [r for r in rows if r["chosen"]]
    assert [r["budget"] for r in chosen] == [100]
    assert rows[0]["at_bound"] == 2 and "GA (ceiling)" in rows[0]["cells_at_bound"]
    assert not rows[-1]["valid"]
    # a column where every method sits at one value with its CI touching it is tied, never chosen
    flat = _cells({"ga": (0.2083, 0.1042, 0.2083), "pso": (0.2083, 0.2083, 0.2083)})
    assert anytime.tied(flat)
    rows = anytime.rule_rows("t", [150, 75], {150: flat, 75: by_budget[200]}.__getitem__, str)
    assert [r["budget"] for r in rows if r["chosen"]] == [75]


def test_p_best_credits_a_clearly_better_method_and_sums_to_one():
    rng = np.random.default_rng(5)
    samples = {"a": 0.9 + 0.01 * rng.standard_normal(10), "b": 0.1 + 0.01 * rng.standard_normal(10),
               "c": np.full(10, 0.1)}
    p = anytime.p_best(samples, np.random.default_rng(0), n_resamples=500)
    assert p["a"] == 1.0 and sum(p.values()) == pytest.approx(1.0)
    tie = anytime.p_best({"x": np.ones(5), "y": np.ones(5)}, np.random.default_rng(0), 100)
    assert tie == {"x": 0.5, "y": 0.5}


def test_nemenyi_cd_matches_demsar_table_5_and_friedman_ranks():
    # Demsar (2006) Table 5(a): q_0.05 = 2.728 for k = 5; CD = q sqrt(k (k + 1) / (6 N))
    assert anytime.nemenyi_cd(5, 5) == pytest.approx(2.728 * np.sqrt(30 / 30), abs=1e-3)
    assert anytime.nemenyi_cd(3, 10) == pytest.approx(2.343 * np.sqrt(12 / 60), abs=1e-3)
    med = pd.DataFrame({"a": [0.9, 0.8, 0.7], "b": [0.5, 0.5, 0.9], "c": [0.1, 0.2, 0.3]})
    avg, summary = anytime.friedman_summary(med)
    assert avg.average_rank.tolist() == pytest.approx([4 / 3, 5 / 3, 3.0])
    assert summary["k"] == 3 and summary["n"] == 3 and 0 < summary["p"] < 1


def test_runs_needed_is_the_normal_theory_n_over_the_mann_whitney_efficiency():
    # sd 0.1, delta 0.1: 2 (1.95996 + 0.84162)^2 / (3 / pi) = 16.44 -> 17
    assert anytime.runs_needed(0.1) == 17
    assert anytime.runs_needed(0.2) == 66
    assert anytime.runs_needed(0.1, alpha=0.05 / 15) > anytime.runs_needed(0.1)

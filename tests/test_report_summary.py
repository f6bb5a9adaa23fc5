"""The report's summary table (README and replication.md), the scales that would test the
not-testable claims, the figures' captions data, and neat_a1's alpha calibration."""

import json

import pandas as pd
import pytest
from conftest import EXPERIMENTS, ROOT

from replication.analysis import report
from replication.studies import STUDIES, get_study
from replication.studies.neat_a1 import analysis as a1

PAPER = ROOT / "paper"


def test_readme_summary_block_is_what_the_committed_paper_gives():
    """`python -m replication summary --write` regenerates the README's block after a publish."""
    block = report.readme_summary_block(ROOT / "README.md")
    assert block is not None, "README.md has no generated summary block"
    assert block == report.summary_block(PAPER)


def test_summary_rows_count_every_claim_and_name_the_replicated_ones():
    prov = json.loads((PAPER / "PROVENANCE.json").read_text())
    findings = prov["findings"]
    rows = report.summary_rows(prov["studies"], prov["scale"], PAPER, findings)
    with_claims = [s for s in prov["studies"] if not get_study(s).findings]  # findings: no row
    assert sorted(findings) == sorted(s for s in prov["studies"] if get_study(s).findings)
    assert list(rows.study) == [f"`{s}`" for s in with_claims]
    for row, study in zip(rows.to_dict("records"), with_claims):
        claims = pd.read_csv(PAPER / study / "claims.csv")
        results = claims[claims.claim_id != report.SETUP_CLAIM]
        counts = [int((results.verdict == v).sum()) for v in report.SUMMARY_VERDICTS]
        assert [row[label] for label in report.SUMMARY_VERDICTS.values()] == counts
        assert sum(counts) == len(results) == len(claims) - (claims.claim_id == "setup").sum()
        head, _, tail = row["headline"].partition("; not replicated at a matched budget: ")
        assert all(f"`{c}`" in head for c in results.claim_id[results.verdict == "replicated"])
        assert all(f"`{c}`" in tail.split("; differs")[0]
                   for c in results.claim_id[results.verdict == "not replicated"])
        assert row["scale"] == prov["scale"]


def test_summary_counts_the_configuration_review_apart(tmp_path):
    (tmp_path / "neat_a1").mkdir()
    pd.DataFrame({"claim_id": ["a", "b", "setup"], "verdict": ["not replicated", report.DIFFERS, "partly"]}
                 ).to_csv(tmp_path / "neat_a1" / "claims.csv", index=False)
    row = report.summary_rows(["neat_a1"], "quick", tmp_path).iloc[0]
    assert row["not replicated (matched budget, power and setup)"] == 1
    assert row["differs by reconstruction"] == 1 and row["partly"] == 0
    assert row["configuration review"] == "partly"
    assert "differs by reconstruction: `b`" in row["headline"]


def test_summary_rejects_an_unknown_verdict(tmp_path):
    (tmp_path / "neat_a1").mkdir()
    pd.DataFrame({"claim_id": ["x"], "verdict": ["maybe"]}).to_csv(tmp_path / "neat_a1" / "claims.csv")
    with pytest.raises(ValueError, match="claims.csv: verdict 'maybe'"):
        report.summary_rows(["neat_a1"], "quick", tmp_path)


@pytest.mark.parametrize("study", [s for s in STUDIES if not get_study(s).findings])
def test_every_not_testable_claim_of_the_committed_paper_names_a_larger_scale(study):
    scale = json.loads((PAPER / "PROVENANCE.json").read_text())["scale"]
    claims = pd.read_csv(PAPER / study / "claims.csv", keep_default_na=False)
    needs = report.scale_needs(study)
    assert set(needs) - {"*"} <= set(report.original_values(study).claim_id), "unknown claims in scales.csv"
    for c, t in zip(claims.claim_id[claims.verdict == report.NOT_TESTABLE],
                    claims.testable_at[claims.verdict == report.NOT_TESTABLE]):
        text = t or report.needs_text(study, c, scale, needs)
        assert text.startswith(("paper scale, ", "no scale: ")), (c, text)
        if text.startswith("paper"):
            assert "core-hours" in text


def test_needs_text_refuses_a_scale_that_the_run_already_reached():
    with pytest.raises(ValueError, match="scales.csv: claim 'a1_outcome' is not testable at scale paper"):
        report.needs_text("neat_a1", "a1_outcome", "paper")
    hours = report.scale_needs("neat_a1")["*"]["core_hours"]  # the cost table's (tests/test_costs.py)
    assert report.needs_text("neat_a1", "cartpole_plain", "smoke").startswith(
        f"quick scale, ~{report._hours(hours)} core-hours (cost table")
    with pytest.raises(ValueError, match="scales.csv: claim 'cartpole_plain' is not testable at scale quick"):
        report.needs_text("neat_a1", "cartpole_plain", "quick")


@pytest.mark.parametrize("study", STUDIES)
def test_every_committed_figure_has_a_caption_row_with_its_claims_verdict(study):
    claims = pd.read_csv(PAPER / study / "claims.csv").set_index("claim_id")
    pngs = sorted(p.stem for p in (PAPER / study / "figures").glob("*.png"))
    assert pngs
    for name in pngs:
        label = report.figure_label(study, PAPER / study / "claims.csv", name)
        assert label["source figure"]
        if label["claim"] != "-":
            assert label["verdict"] == claims.loc[label["claim"], "verdict"]
    with pytest.raises(ValueError, match="figures.csv: no row for figure 'nope'"):
        report.figure_label(study, PAPER / study / "claims.csv", "nope")


def _claims_of(study: str, verdict_of) -> list[dict]:
    shown = {r["claim_id"] for r in report.figure_rows(study).values()
             if r["claim_id"] and not r["source_figure"].startswith("none")}
    return [{"claim_id": c, "verdict": verdict_of(c)} for c in sorted(shown)]


@pytest.mark.parametrize("study", ["eant2_servoing", "ga_pso_robot_ball", "neat_esn_scaling",
                                   "neat_sane_gathering"])
def test_the_figures_claim_combines_the_verdicts_of_the_claims_its_figures_show(study):
    """One rule for every study's ``figures`` row, from ``figures.csv``, not from code."""
    def row(verdict_of):
        return report.figures_claim(study, _claims_of(study, verdict_of), "o", "r", "a note")

    assert row(lambda c: "replicated")["verdict"] == "replicated"
    assert row(lambda c: "not replicated")["verdict"] == "not replicated"
    assert row(lambda c: "not testable at this scale")["verdict"] == "not testable at this scale"
    first = _claims_of(study, str)[0]["claim_id"]
    mixed = row(lambda c: "not replicated" if c == first else "replicated")
    assert mixed["verdict"] == "partly" and f"({first}): not replicated" in mixed["detail"]
    assert mixed["detail"].endswith("; a note")
    untested = row(lambda c: "not testable at this scale" if c == first else "replicated")
    assert untested["verdict"] == "replicated" and "could not show, left out" in untested["detail"]
    differs = row(lambda c: "differs by reconstruction" if c == first else "replicated")
    assert differs["verdict"] == "replicated" and "could not show, left out" in differs["detail"]
    with pytest.raises(ValueError, match="figures.csv: claims .* have no claim row"):
        report.figures_claim(study, _claims_of(study, str)[1:], "o", "r")


def _sweep(means, censored=(0, 0, 0), half=5.0):
    return pd.DataFrame({"alpha": [0.01, 0.1, 1.0], "generations_mean": means, "ci_95_low":
                         [m - half for m in means], "ci_95_high": [m + half for m in means],
                         "censored": list(censored), "runs": 30, "cap": 1000, "source_mean": 211.75})


def test_calibration_range_names_the_alphas_that_match_the_source():
    assert a1.calibration_range(_sweep([15, 210, 900])) == (
        "the source's mean lies inside the 95% CI of the mean at alpha = 0.1")
    assert a1.calibration_range(_sweep([15, 100, 900])).startswith("alpha between 0.1 and 1 ")
    assert a1.calibration_range(_sweep([300, 400, 900])).startswith("an alpha below 0.01")
    capped = a1.calibration_range(_sweep([15, 20, 30], censored=(0, 0, 30)))
    assert "from alpha = 1 on, runs hit the cap (30/30 censored at 1000)" in capped
    assert a1.calibration_range(_sweep([15, 20, 30])).startswith("an alpha above 1")


def test_calibration_source_mean_comes_from_original_csv():
    assert a1.source_discount_mean() == 211.75
    sweep = a1.calibration_conditions()
    assert sorted(sweep.values()) == [0.01, 0.03, 0.1, 0.3, 1.0]
    raw = a1.read_study("neat_a1")
    base = raw["conditions"]["cartpole_discount"]
    for name in sweep:  # the discount condition's method and task, alpha apart
        c = raw["conditions"][name]
        assert c["method"] == base["method"] and c["method_params"] == base["method_params"]
        assert c["task"] == base["task"] and set(c["task_params"]) == set(base["task_params"])
    assert raw["budgets"]["quick"][a1.CALIBRATION_BUDGET]["runs"] >= 30
    quick = [raw["budgets"]["quick"][raw["conditions"][n]["budget"]] for n in sweep]
    assert min(b["runs"] for b in quick) >= 10  # alpha 1.0's capped budget: 10 runs
    assert len({b["max_generations"] for b in quick}) == 1  # one cap for the whole sweep
    assert EXPERIMENTS.is_dir()

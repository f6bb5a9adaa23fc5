"""Why a verdict is what it is (replication.analysis.basis): budget, power, reconstruction."""
from __future__ import annotations

import math

import pandas as pd
import pytest
from conftest import ROOT

from replication.analysis import basis
from replication.analysis import stats as st
from replication.analysis.report import CLAIM_COLUMNS, original_values
from replication.studies import STUDIES, get_study

SOURCE_STUDIES = [s for s in STUDIES if not get_study(s).findings]
HOURS = {}  # run_hours: only read for testable_at


def _claims(study: str, **verdicts: str) -> pd.DataFrame:
    ids = list(original_values(study).claim_id)
    rows = [{"claim_id": c, "verdict": verdicts.get(c, "replicated"), "detail": "the test's words.",
             "effect": math.nan, "effect_stat": "", "power": math.nan} for c in ids]
    return pd.DataFrame(rows).reindex(columns=CLAIM_COLUMNS)


def _hours(study: str) -> dict[str, float]:
    from replication.config import conditions

    return {c.name: 1.0 for c in conditions(study, "paper")}


@pytest.mark.parametrize("study", SOURCE_STUDIES)
def test_every_claim_of_every_study_has_a_basis(study):
    ids = list(original_values(study).claim_id)
    table = basis.read_basis(study, ids)
    assert list(table.index) == ids or set(table.index) == set(ids)


def test_a_claim_short_of_budget_is_not_testable_not_failed():
    """12 gathering generations against 250: the old report read "not replicated"."""
    out = basis.explain("neat_sane_gathering", "quick",
                        _claims("neat_sane_gathering", neat_beats_sane="not replicated"),
                        [], _hours("neat_sane_gathering"))
    row = out.set_index("claim_id").loc["neat_beats_sane"]
    assert row.verdict == st.NOT_TESTABLE and row.reason == "budget"
    assert row.budget_ratio < 0.01 and "At this scale the test gave: not replicated" in row.detail
    assert row.testable_at.startswith("paper scale, neat_env1 x 20") and "core-hours" in row.testable_at
    # a significant result stands whatever the budget
    assert out.set_index("claim_id").loc["difficulty_order"].verdict == "replicated"


def test_a_claim_on_a_differing_reconstruction_says_so():
    study = "eant2_servoing"
    diags = basis.diagnostics(study, {"input_eigenvalues": ("2.02, 1.34, 0.018, 0.002", False),
                                      "task_difficulty": ("-0.15", False)})
    out = basis.explain(study, "quick", _claims(study, eant2_fitness_gen5="not replicated",
                                                neat_dense_size="not replicated"),
                        diags, _hours(study)).set_index("claim_id")
    row = out.loc["eant2_fitness_gen5"]
    assert row.verdict == st.DIFFERS and row.reason == "setup" and "input_eigenvalues" in row.detail
    # the eigenvalues agreeing, the same claim at the source's budget stays "not replicated"
    ok = basis.diagnostics(study, {"input_eigenvalues": ("1.70, 0.71, 0.13, 0.04", True),
                                   "task_difficulty": ("-0.3", True)})
    again = basis.explain(study, "quick", _claims(study, eant2_fitness_gen5="not replicated"),
                          ok, _hours(study)).set_index("claim_id")
    assert again.loc["eant2_fitness_gen5"].verdict == "not replicated"
    assert again.loc["eant2_fitness_gen5"].reason == "matched"
    assert again.loc["eant2_fitness_gen5"].budget_ratio == pytest.approx(1.0)


def test_low_power_gates_a_failed_claim_and_only_a_failed_one():
    study = "neat_a1"
    claims = _claims(study, cartpole_minimal="not replicated")
    claims.loc[claims.claim_id == "cartpole_minimal", "power"] = 0.3
    claims.loc[claims.claim_id == "cartpole_plain", "power"] = 0.3
    out = basis.explain(study, "quick", claims, basis.diagnostics(study, {}), _hours(study)).set_index("claim_id")
    assert out.loc["cartpole_minimal"].verdict == st.NOT_TESTABLE and out.loc["cartpole_minimal"].reason == "power"
    assert out.loc["cartpole_plain"].verdict == "replicated" and out.loc["cartpole_plain"].reason == "power"


def test_the_detail_says_when_the_replication_does_better_than_the_source():
    study = "eant2_servoing"
    claims = _claims(study)
    i = claims.index[claims.claim_id == "neat_fitness_better_runs"][0]
    claims.loc[i, ["effect", "effect_stat"]] = [0.4, st.DEVIATION]  # higher fitness than the source's
    diags = basis.diagnostics(study, {"input_eigenvalues": ("x", True), "task_difficulty": ("x", True)})
    out = basis.explain(study, "quick", claims, diags, _hours(study)).set_index("claim_id")
    assert "does better than the source (+40%" in out.loc["neat_fitness_better_runs"].detail


@pytest.mark.parametrize("bad, match", [
    ({"condition": "nowhere"}, "condition 'nowhere' is not a condition"),
    ({"unit": "max_gens"}, "unit key 'max_gens'"),
    ({"source_amount": "-7"}, "must be a positive number"),
    ({"setup": "no_such_check"}, "not a diagnostic"),
    ({"better": "more"}, "better 'more'"),
    ({"test_runs": "0"}, "test_runs '0'"),
])
def test_a_bad_basis_row_is_one_clear_error(tmp_path, bad, match):
    import shutil

    study = "neat_sane_gathering"
    shutil.copytree(ROOT / "experiments" / study, tmp_path / study)
    path = tmp_path / study / "claim_basis.csv"
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    for k, v in bad.items():
        df.loc[df.claim_id == "neat_beats_sane", k] = v
    df.to_csv(path, index=False)
    with pytest.raises(basis.BasisError, match=match) as err:
        basis.read_basis(study, list(df.claim_id), tmp_path)
    assert "claim_basis.csv" in str(err.value) and "neat_beats_sane" in str(err.value)


@pytest.mark.parametrize("study", SOURCE_STUDIES)
def test_no_committed_claim_is_not_replicated_unless_the_run_matched_the_source(study):
    claims = pd.read_csv(ROOT / "paper" / study / "claims.csv", keep_default_na=False)
    assert {"source_budget", "budget_ratio", "power", "reason"} <= set(claims.columns)
    assert set(claims.reason) <= set(basis.REASONS)
    assert set(claims.reason[claims.verdict == "not replicated"]) <= {"matched"}

"""Analysis of neat_sane_gathering on synthetic tables shaped like the runner's: every source row
gets a verdict, figures and tables are written, and the claim tests decide as designed on fixed
seeds (clear effects -> replicated, no effect -> not replicated, too few runs -> not testable)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from replication.analysis.report import original_values
from replication.studies.neat_sane_gathering import analysis as ana
from replication.studies.neat_sane_gathering import claims as cl


def _results(n_runs: int, gap: float, seed: int = 0, gens: int = 6) -> dict:
    """NEAT better than SANE by ``gap`` (score points); env difficulty lowers both."""
    rng = np.random.default_rng(seed)
    out = {}
    for method in ("neat", "sane"):
        for env in (1, 2, 3):
            base = {"neat": 60.0 + gap, "sane": 60.0}[method] - 15.0 * (env - 1) * (gap > 0)
            trials, logs = [], []
            for s in range(n_runs):
                curve = np.maximum.accumulate(base * (1 - np.exp(-np.arange(gens) / (1.0 if method == "neat" or gap == 0 else 4.0)))
                                              + rng.normal(0, 3, gens))
                logs.append(pd.DataFrame({"condition": f"{method}_env{env}", "seed": s, "generation": np.arange(gens),
                                          "evaluations": 100 * (np.arange(gens) + 1), "steps": 0, "best": curve,
                                          "mean": curve / 3, "std": 1.0, "best_nodes": 10, "best_connections": 72,
                                          "n_species": None}))
                trials.append({"study": "neat_sane_gathering", "condition": f"{method}_env{env}", "seed": s,
                               "scale": "smoke", "solved": False, "generations": gens, "censored": False,
                               "max_generations": gens, "fitness": float(curve.max()), "nodes": 10,
                               "connections": 72, "evaluations": 100 * gens, "steps": 0, "champion": {}})
            out[f"{method}_env{env}"] = (pd.DataFrame(trials), pd.concat(logs, ignore_index=True))
    return out


def test_analysis_writes_every_claim_figure_and_table(tmp_path):
    from replication.studies import write_settings

    write_settings("neat_sane_gathering", tmp_path / "settings")  # the rule `settings` does this
    ana.analyse(_results(10, gap=25.0), "smoke", tmp_path, tmp_path)
    out = tmp_path / "neat_sane_gathering"
    claims = pd.read_csv(out / "claims.csv")
    assert list(claims.claim_id) == list(original_values("neat_sane_gathering").claim_id)
    assert claims.verdict.notna().all()
    for name in ("fig10_convergence_env1", "fig11_best", "fig11_final_mean"):
        assert (out / "figures" / f"{name}.png").is_file()
    for name in ("table1_objects", "table2_sensors", "table3_neat", "table4_sane", "runs"):
        assert (out / "tables" / f"{name}.csv").is_file()
    assert (out / "notes.md").read_text().startswith("Scale smoke")
    by = claims.set_index("claim_id").verdict
    assert by["neat_beats_sane"] == "replicated"
    assert by["neat_converges_faster"] == "replicated"
    assert by["difficulty_order"] == "replicated"


def test_no_difference_is_not_replicated():
    runs = ana.runs_table(_results(12, gap=0.0, seed=1))
    rows = {r["claim_id"]: r for r in cl.relation_claims(runs)}
    assert rows["neat_beats_sane"]["verdict"] == "not replicated"
    assert rows["difficulty_order"]["verdict"] == "not replicated"


def test_too_few_runs_are_not_testable():
    runs = ana.runs_table(_results(4, gap=30.0, seed=2))
    rows = cl.relation_claims(runs) + cl.number_claims(runs)
    assert all(r["verdict"] == "not testable at this scale" for r in rows)
    assert all("not testable at this scale" in r["detail"] for r in rows)


# the deviation is relative to the source's 94: a best of 50 is -47% ("partly"; relative to
# the replicated 50 it was 88%, "not replicated"), a best of 40 -57%
@pytest.mark.parametrize("sample, verdict", [(np.full(10, 94.0), "replicated"), (np.linspace(10, 50, 10), "partly"),
                                             (np.linspace(10, 40, 10), "not replicated"),
                                             (np.linspace(50, 80, 10), "replicated"), (np.linspace(40, 70, 10), "partly")])
def test_best_of_runs_rule(sample, verdict):
    assert cl.best_of_runs("neat_env1", 94.0, sample).verdict == verdict


def test_convergence_fraction():
    log = pd.DataFrame({"generation": range(5), "best": [0.0, 5.0, 9.5, 10.0, 10.0]})
    assert ana.convergence_fraction(log) == pytest.approx(2 / 4)
    assert np.isnan(ana.convergence_fraction(log.assign(best=0.0)))


def test_end_of_run_values_need_the_source_run_length():
    """An efficiency after 6 generations is not the source's 250-generation value."""
    sample = np.full(10, 12.5)
    short = cl.best_of_runs("neat_env1", 94.0, sample, generations=6)
    assert short.verdict == "not testable at this scale" and "6 generations" in short.detail
    full = cl.best_of_runs("neat_env1", 94.0, sample, generations=250)
    assert full.verdict == "not replicated"
    assert cl.best_of_runs("neat_env1", 12.5, sample, generations=250).verdict == "replicated"

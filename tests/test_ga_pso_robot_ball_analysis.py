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
    # absolute table numbers are not comparable below the paper scale
    assert v["ga_tuning"] == "not testable at this scale" and v["pso_tuning"] == "not testable at this scale"
    t1 = pd.read_csv(out / "tables" / "table7_1_ga_tuning.csv")
    assert len(t1) == 24 and (t1.runs == 10).all() and t1.original.iloc[0] == 4.11


def test_no_effect_gives_no_difference_verdicts():
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    results = _fake(conds, 10, 12, lambda n, k: 0.0, np.random.default_rng(1))
    rows, _, _ = an.claims(results, "quick", np.random.default_rng(0))
    v = {r["claim_id"]: r["verdict"] for r in rows}
    assert v["pso_small_nets"] in ("not replicated", "partly")
    assert v["best_pso_setting"] != "replicated"


def test_too_few_runs_are_not_testable():
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    results = _fake(conds, 3, 5, _effect, np.random.default_rng(2))
    rows, _, _ = an.claims(results, "quick", np.random.default_rng(0))
    v = {r["claim_id"]: r for r in rows}
    for cid in ("best_pso_setting", "best_ga_mutation", "pso_small_nets", "ga_medium_nets", "large_nets"):
        assert v[cid]["verdict"] == "not testable at this scale" and "not testable at this scale" in v[cid]["detail"]


def test_paper_scale_compares_cells_to_the_originals():
    conds = list(yaml.safe_load(CONFIG.read_text())["conditions"])
    # fitness near the thesis's numbers in every cell -> the table rows replicate
    orig = {an.ga_cell(pc, pm, n): o for pc, pm, *os in an.GA_ROWS for n, o in zip(an.GA_N, os)}
    results = _fake(conds, 10, 4, lambda n, k: 0.0, np.random.default_rng(3))
    for name, o in orig.items():
        t = results[name][0]
        t["fitness"] = o + np.random.default_rng(4).normal(0, 0.05, len(t))
    rows, _, _ = an.claims(results, "paper", np.random.default_rng(0))
    assert {r["claim_id"]: r["verdict"] for r in rows}["ga_tuning"] == "replicated"

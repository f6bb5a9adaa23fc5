"""The eant2_servoing analysis on synthetic tables shaped like the runner's."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from replication.algorithms.eant2.mutation import minimal_genome
from replication.nets.linear_genome import size
from replication.studies.eant2_servoing import analysis as study
from replication.studies.eant2_servoing.baselines import write_test_scores

CONDS = {"eant2": -0.15, "eant2_long": -0.14, "neat_sparse_30": -0.30, "neat_sparse_150": -0.28,
         "neat_dense_150": -0.6, "cmaes_linear": -0.17}


@pytest.fixture(scope="module")
def settings(tmp_path_factory) -> Path:
    """The settings tables as the rule `settings` writes them (once: the baselines take ~15 s)."""
    from replication.studies import write_settings

    out = tmp_path_factory.mktemp("eant2_settings") / "settings"
    write_settings("eant2_servoing", out)
    return out


def _results(runs: int, tmp_path, settings: Path, long_only: bool = False, gen5: bool = False):
    """Synthetic results; ``long_only``: the ``eant2`` runs stay in generation 0 (the quick
    scale) and only the long run completes generations and has a populations file; ``gen5``:
    with ``eant2_gen5`` runs too (generations 0-6 started)."""
    shutil.copytree(settings, tmp_path / "settings")
    rng = np.random.default_rng(0)
    results = {}
    for cond, level in {**CONDS, **({"eant2_gen5": -0.145} if gen5 else {})}.items():
        trials, logs = [], []
        for seed in range(runs):
            n = 40
            best = level - 0.5 * np.exp(-np.arange(n) / 8) + rng.normal(0, 0.005, n)
            log = pd.DataFrame({"generation": np.arange(n), "evaluations": 100 * (np.arange(n) + 1),
                                "steps": 0, "best": best, "mean": best - 0.1, "std": 0.05,
                                "best_nodes": 3, "best_connections": 15 + np.arange(n) // 10,
                                "n_species": None if cond.startswith("eant2") else 2})
            if cond.startswith("eant2"):
                log["eant_generation"] = (0 if long_only and cond == "eant2" else
                                          np.arange(n) // (6 if cond == "eant2_gen5" else 5))
                log["active_runs"] = 4
            log.insert(0, "seed", seed)
            log.insert(0, "condition", cond)
            logs.append(log)
            trials.append({"condition": cond, "seed": seed, "fitness": float(best.max()), "nodes": 3,
                           "connections": 17, "evaluations": 4000, "generations": n})
        results[cond] = (pd.DataFrame(trials), pd.concat(logs, ignore_index=True))
    g = minimal_genome(10, 3, np.random.default_rng(1))
    pop = [[{"eant_generation": k, "fitness": -0.8 + 0.01 * k, "size": size(g), "genome": g.to_dict()}]
           for k in range(8)]
    for cond in ("eant2", "eant2_long", *(("eant2_gen5",) if gen5 else ())):
        (tmp_path / cond).mkdir()
        has = (cond != "eant2") if long_only else (cond == "eant2")
        (tmp_path / cond / "seed_0.networks.json").write_text(json.dumps(pop if has else []))
        write_test_scores(tmp_path / cond)
    return results


def test_analysis_writes_every_claim_and_figure(tmp_path, settings):
    paper = tmp_path / "paper"
    study.analyse(_results(5, tmp_path, settings), "quick", paper, tmp_path)
    out = paper / "eant2_servoing"
    claims = pd.read_csv(out / "claims.csv").set_index("claim_id")
    orig = pd.read_csv(study.Path(__file__).parents[1] / "experiments" / "eant2_servoing" / "original.csv")
    assert list(claims.index) == list(orig.claim_id)
    assert claims.loc["eant2_better_than_neat", "verdict"] == "replicated"
    assert claims.loc["both_beat_jacobian", "verdict"] == "replicated"
    assert claims.loc["eant2_fitness_gen5", "verdict"] != "not testable at this scale"
    assert claims.loc["eant2_fitness_gen15", "verdict"] == "not testable at this scale"
    assert claims.loc["start_error", "verdict"] == "replicated"
    assert claims.loc["size17_fitness_neat", "verdict"] in ("replicated", "partly", "not replicated")
    for fig in ("fig6_best_fitness", "fig7a_size", "fig7b_long_run", "fig8_train_test"):
        assert (out / "figures" / f"{fig}.png").is_file()
    fig8 = pd.read_csv(out / "tables" / "fig8_train_test.csv")
    assert len(fig8) == 8
    np.testing.assert_allclose(fig8.train_check, -0.847, atol=1e-3)  # zero-weight networks
    assert "Baselines" in (out / "notes.md").read_text()


def test_too_few_runs_are_not_testable(tmp_path, settings):
    paper = tmp_path / "paper"
    study.analyse(_results(2, tmp_path, settings), "smoke", paper, tmp_path)
    claims = pd.read_csv(paper / "eant2_servoing" / "claims.csv").set_index("claim_id")
    assert claims.loc["eant2_better_than_neat", "verdict"] == "not testable at this scale"
    assert claims.loc["both_beat_jacobian", "verdict"] == "not testable at this scale"


def test_on_grid_takes_the_last_row_before_each_point():
    prog = pd.DataFrame({"condition": "a", "seed": 0, "generation": [0, 1, 2],
                         "evaluations": [10, 20, 30], "best_so_far": [-1.0, -0.5, -0.2],
                         "size": [3, 4, 5]})
    grid = study.on_grid(prog, points=3)
    assert grid.best_so_far.tolist() == pytest.approx([-1.0, -0.5, -0.2])


def test_generation_claims_fall_back_to_the_long_run(tmp_path, settings):
    """No ``eant2`` run left generation 0 (quick scale): the generation-5 values and Fig 8 come
    from the long run, and say so; generation 15 stays not testable."""
    paper = tmp_path / "paper"
    study.analyse(_results(5, tmp_path, settings, long_only=True), "quick", paper, tmp_path)
    out = paper / "eant2_servoing"
    claims = pd.read_csv(out / "claims.csv").set_index("claim_id")
    for cid in ("eant2_fitness_gen5", "eant2_size_gen5", "long_run_size_gen7", "train_test_mean_dev"):
        assert claims.loc[cid, "verdict"] != "not testable at this scale", cid
    assert "eant2_long" in claims.loc["eant2_fitness_gen5", "detail"]
    assert claims.loc["eant2_fitness_gen15", "verdict"] == "not testable at this scale"
    assert "finished its structural generation 0" in claims.loc["eant2_better_than_neat", "detail"]
    fig8 = pd.read_csv(out / "tables" / "fig8_train_test.csv")
    assert len(fig8) == 8 and set(fig8.condition) == {"eant2_long"}
    assert (out / "figures" / "fig8_train_test.png").is_file()


def test_generation_5_claims_come_from_the_generation_5_runs(tmp_path, settings):
    """The quick layout: ``eant2`` in generation 0, ``eant2_gen5`` through generation 5, the
    long run beyond: generations 0 and 5 from the 5 ``eant2_gen5`` runs, 15 from the long run;
    the generation-5 runs stay out of the equal-budget figure."""
    paper = tmp_path / "paper"
    study.analyse(_results(5, tmp_path, settings, long_only=True, gen5=True), "quick", paper, tmp_path)
    out = paper / "eant2_servoing"
    claims = pd.read_csv(out / "claims.csv").set_index("claim_id")
    for cid in ("eant2_fitness_gen5", "size17_fitness_eant2"):
        assert "eant2_gen5" in claims.loc[cid, "detail"] and "n=5" in claims.loc[cid, "detail"], cid
    assert "eant2_gen5" in claims.loc["eant2_size_gen5", "detail"]
    assert claims.loc["eant2_fitness_gen15", "verdict"] == "not testable at this scale"
    gens = pd.read_csv(out / "tables" / "eant2_generations.csv")
    assert set(gens.condition) == {"eant2", "eant2_gen5", "eant2_long"}
    grid = pd.read_csv(out / "tables" / "progress_grid.csv")
    assert "eant2_gen5" not in set(grid.condition)


def test_last_generation_of_a_finished_run_is_complete():
    log = pd.DataFrame({"condition": "eant2", "seed": 0, "evaluations": [10, 20, 30],
                        "best": [-0.5, -0.4, -0.3], "best_connections": 12,
                        "eant_generation": [0, 1, 1]})
    assert study.eant_generations(log).complete.tolist() == [True, False]
    assert study.eant_generations(log, {("eant2", 0): 2}).complete.tolist() == [True, True]


# its module-scoped fixture runs once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("eant2_servoing_analysis")]

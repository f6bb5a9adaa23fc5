"""The eant2_servoing budgets: equal evaluations in the comparison, the long run is EANT2."""

from __future__ import annotations

from replication.config import SCALES, condition, load_study

STUDY = "eant2_servoing"
MAIN = ("eant2", "neat_sparse_30", "neat_sparse_150", "cmaes_linear")


def test_compared_conditions_get_equal_evaluations_at_every_scale():
    for scale in SCALES:
        conds = [condition(STUDY, c, scale) for c in MAIN]
        assert len({(c.max_evaluations, c.runs, c.episodes) for c in conds}) == 1, scale


def test_long_run_is_eant2_with_another_generation_cap():
    """Its generation-g values stand for EANT2's where no ``eant2`` run got that far."""
    raw = load_study(STUDY)["conditions"]
    main, long = dict(raw["eant2"]["method_params"]), dict(raw["eant2_long"]["method_params"])
    assert main.pop("max_eant_generations") < long.pop("max_eant_generations")
    assert main == long and raw["eant2"]["task_params"] == raw["eant2_long"]["task_params"]


def test_generation_5_runs_are_eant2_stopped_after_generation_5():
    """``eant2_gen5`` stands for the main runs at generation 5: the same settings, its cap 5, the
    main runs' count at paper scale, one fallback run at quick (where the main runs carry the
    generation-5 rows), and a budget beyond the long run's generation-5 boundary."""
    raw = load_study(STUDY)["conditions"]
    main, gen5 = dict(raw["eant2"]["method_params"]), dict(raw["eant2_gen5"]["method_params"])
    main.pop("max_eant_generations")
    assert gen5.pop("max_eant_generations") == 5
    assert main == gen5 and raw["eant2"]["task_params"] == raw["eant2_gen5"]["task_params"]
    assert condition(STUDY, "eant2_gen5", "paper").runs == condition(STUDY, "eant2", "paper").runs
    quick = condition(STUDY, "eant2_gen5", "quick")
    assert quick.runs == 1
    assert quick.max_evaluations >= 2 * 1_184_612  # seed 0 of the long run: generation 5 ends there


def test_quick_comparison_reaches_generation_5_and_the_sources_neat_budget():
    """At quick scale every main condition gets the same evaluations, past the long run's
    generation-5 boundary (README: measured generation boundaries) and past the source's NEAT
    budget of about 25 000 generations at population 30 (750 000 evaluations)."""
    caps = {c: condition(STUDY, c, "quick").max_evaluations
            for c in ("eant2", "neat_sparse_30", "neat_sparse_150", "cmaes_linear")}
    assert len(set(caps.values())) == 1
    assert caps["eant2"] >= 1_184_612 and caps["neat_sparse_30"] >= 25_000 * 30


def test_quick_long_run_gets_more_than_the_comparison():
    """The long run's budget is what carries EANT2 to generation 15 at quick."""
    main, long = condition(STUDY, "eant2", "quick"), condition(STUDY, "eant2_long", "quick")
    assert long.max_evaluations >= 5 * main.max_evaluations
    assert long.max_generations >= long.max_evaluations // 100

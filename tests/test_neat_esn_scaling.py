"""neat_esn_scaling: one exact regression of a smoke trial, and a statistical regression test
per claim of the study on fixed seeds (trials of the study's own conditions; only the budget is
cut: seeds, generation cap, episode length).

The expectations were measured once from the code (quick-scale runs, seeds 0-5): e.g. random
inputs at 50 needed 14-20 generations on seeds 1-4 where 4 inputs needed 5-8 on seeds 0-5 (no
overlap), so a one-sided Mann-Whitney test of 4 vs 6 runs gives p = 1/210. Each test fails if
the effect it pins goes away; the thresholds are the usual alpha = 0.05, not fitted margins.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pandas as pd
import pytest
from conftest import trial_digest

from replication.analysis import stats as st
from replication.config import condition
from replication.studies.neat_esn_scaling.cells import at_common_cap
from replication.studies.neat_esn_scaling.claims import _margin
from replication.trial import TrialPaths, run_trial

STUDY = "neat_esn_scaling"

# sha256 of seed_0.csv and seed_0.json (without its code fingerprint) of `python -m replication
# trial neat_esn_scaling random_50_unc --seed 0 --scale smoke`; changed (both) when random
# extras came to be drawn for live rows only (commit 7e15f81), and (both) by the task's counter
# only (a log column ``nonfinite`` of zeros, a ``failures: {nonfinite: 0}`` entry) when every
# task came to count non-finite outputs
DIGESTS = {
    "log": "9fea19dfd5afdca7ecb7e266efb50cc78c39d1088c55745824993324ad230e84",
    "champion": "c5c98c5d7bf64e5252b3293f6d89c19ffa21886df8233b2c6930f8719d29ad22",
}


@pytest.fixture(scope="module")
def trials(tmp_path_factory):
    """``trials(name, seeds, cap, **budget)``: the champion summaries of those seeds (cached)."""
    root = tmp_path_factory.mktemp("esn_trials")
    cache: dict = {}

    def run(name: str, seeds, cap: int, **budget) -> pd.DataFrame:
        key = (name, tuple(seeds), cap, tuple(sorted(budget.items())))
        if key not in cache:
            cond = dataclasses.replace(condition(STUDY, name, "smoke"), max_generations=cap,
                                       test_episodes=0, **budget)
            out = root / f"{name}_{cap}_{abs(hash(key))}"
            cache[key] = pd.DataFrame([run_trial(cond, s, out, log=lambda m: None) for s in seeds])
        return cache[key]

    return run


def _extra_used(df: pd.DataFrame) -> np.ndarray:
    return np.array([sum(i >= 4 for i in used) for used in df.inputs_used])


def test_smoke_trial_bytes_are_pinned(tmp_path):
    cond = condition(STUDY, "random_50_unc", "smoke")
    run_trial(cond, 0, tmp_path, log=lambda m: None)
    paths = TrialPaths(tmp_path, 0)
    assert {k: trial_digest(paths, k) for k in DIGESTS} == DIGESTS


def test_common_cap_truncates_every_sample_at_the_lowest_cap():
    a = pd.DataFrame({"generations": [3, 30, 12], "cap": 30})
    b = pd.DataFrame({"generations": [10, 4], "cap": 10})
    ga, gb = at_common_cap(a, b)
    assert ga.tolist() == [3, 10, 10] and gb.tolist() == [10, 4]
    assert _margin(np.array([2, 2, 3])) == 1.0 and _margin(np.array([6, 7, 8])) == 3.5


def test_random_inputs_slow_down(trials):
    """random_inputs_slow_down: 50 inputs (46 random) need more generations than 4 inputs.

    10 seeds each, cap 50 (quick-scale runs of these cells need at most 8 and 44 generations).
    """
    four = trials("plain_4_unc", range(10), 50)
    fifty = trials("random_50_unc", range(10), 50)
    r = st.mann_whitney(fifty.generations, four.generations, "greater")
    assert r.p < 0.01, (fifty.generations.tolist(), four.generations.tolist())


def test_unconnected_winners_use_fewer_random_inputs(trials):
    """unconnected_fewest_random: at 50 inputs, a partial 0.5 start keeps more random inputs.

    As in the study's analysis: the champion of every run (10 seeds each, cap 50).
    """
    unc = trials("random_50_unc", range(10), 50)
    part = trials("random_50_part", range(10), 50)
    r = st.mann_whitney(_extra_used(part), _extra_used(unc), "greater")
    assert r.p < 0.05, (_extra_used(part), _extra_used(unc))


def test_combined_inputs_comparable_to_four(trials):
    """esn_combined_recovers: 100 combined inputs (full start) vs 4 inputs, the README's TOST."""
    four = trials("plain_4_full", range(20), 20)
    comb = trials("combined_100_full", range(8), 20)
    t = st.tost_equivalence(comb.generations, four.generations, margin=_margin(four.generations))
    assert t.equivalent, t


def test_combined_unconnected_winners_are_small(trials):
    """esn_combined_unconnected_small: 500 combined inputs, winners' connections ~3 / ~250."""
    unc = trials("combined_500_unc", [0, 1, 4, 5], 20)
    part = trials("combined_500_part", [0, 1], 10)
    rng = np.random.default_rng(0)
    assert st.verdict_number("x", 3, unc[unc.solved].connections, rng, statistic="mean").verdict == "replicated"
    assert st.verdict_number("x", 250, part[part.solved].connections, rng, statistic="mean").verdict == "replicated"


def test_esn_only_small_reservoir_is_worse(trials):
    """esn_only_trend: reservoir 2 needs more generations than reservoir 10 (100 ESN inputs)."""
    r2 = trials("esnonly_r2_100_unc", range(5), 10)
    r10 = trials("esnonly_r10_100_unc", range(5), 10)
    r = st.mann_whitney(r2.generations, r10.generations, "greater")
    assert r.p < 0.05, (r2.generations.tolist(), r10.generations.tolist())


def test_esn_reduction_is_slower_than_four_inputs(trials):
    """esn_reduction_fails: 20 reduced signals are not solved within 10 generations, 4 inputs are."""
    four = trials("plain_4_unc", range(6), 20)
    red = trials("reduction_20_unc", range(3), 10)
    g_red, g_four = at_common_cap(red.assign(cap=10), four.assign(cap=20))
    r = st.mann_whitney(g_red, g_four, "greater")
    assert r.p < 0.05 and not red.solved.any(), (red.generations.tolist(), four.generations.tolist())


def _first_generation_fitness(name: str, seed: int, max_steps: int) -> np.ndarray:
    """Fitness of every genome of generation 0 of a trial, evaluated as ``run_trial`` does."""
    from replication.algorithms.neat.algorithm import Neat
    from replication.trial import (
        STREAM_EVAL,
        STREAM_METHOD,
        make_evaluator,
        make_setup,
        seed_sequence,
        stream,
    )

    cond = dataclasses.replace(condition(STUDY, name, "smoke"), max_steps=max_steps)
    root = seed_sequence(cond.study, cond.name, seed)
    algo = Neat.create(make_setup(cond), stream(root, STREAM_METHOD))
    return make_evaluator(cond, root)(algo.ask(), stream(root, STREAM_EVAL, 0), 1).fitness


def test_bipedal_random_inputs_make_worse_best_walkers():
    """bipedal_order (its first step, a short-budget proxy): with 76 random inputs the best of
    the 250 first-generation walkers does worse than with the 24 observations (20-step
    episodes; measured once: -1.40 / -1.41 / -1.28 / -1.35 vs -1.68 / -1.48 / -1.73 / -1.48)."""
    plain = [_first_generation_fitness("bipedal_plain_24", s, 20).max() for s in range(4)]
    rand = [_first_generation_fitness("bipedal_random_100", s, 20).max() for s in range(4)]
    r = st.mann_whitney(plain, rand, "greater")
    assert r.p < 0.05, (plain, rand)


def test_generation_cost_grows_with_inputs():
    """generation_times: one step of inputs + network costs more at 500 than at 4 inputs."""
    from replication.algorithms.neat.algorithm import NeatPopulation, load_config
    from replication.inputs import make_input_scheme
    from replication.nets.neat_compile import compile_population

    cond = condition(STUDY, "random_500_unc", "smoke")
    ini = cond.base_dir / cond.method_params["ini"]
    cost = {}
    for n in (4, 500):
        config = load_config(ini, {"DefaultGenome": {"num_inputs": n, "initial_connection": "unconnected"}})
        net = compile_population(NeatPopulation(config, 0).ask(), config.genome_config)
        rng = np.random.default_rng(0)
        scheme = make_input_scheme("random" if n > 4 else "plain", 4, n, rng)
        scheme.reset((net.n_individuals, 1), rng)
        obs = rng.uniform(-0.05, 0.05, (net.n_individuals, 1, 4))
        t0 = time.perf_counter()
        for _ in range(50):
            net.forward(scheme(obs))
        cost[n] = time.perf_counter() - t0
    assert cost[500] > 2 * cost[4], cost


def test_parts_from_leaves_out_only_underpowered_failures():
    from replication.analysis import stats as st
    from replication.studies.neat_esn_scaling.claims import _parts_from

    def part(p: float, cells: dict, ok: bool = True) -> tuple:
        return ("part", st.Verdict("c", "partly", "JT", 0.0, p, 0.3, "n", ""), ok, cells)

    powered, few = {"x": (20, 0)}, {"x": (4, 0)}
    assert _parts_from("c", [part(0.001, few), part(0.5, few)]).verdict == "replicated"
    assert _parts_from("c", [part(0.5, few)]).verdict == "not testable at this scale"
    assert _parts_from("c", [part(0.001, powered), part(0.5, powered)]).verdict == "partly"
    assert _parts_from("c", [part(0.5, powered, ok=False), part(0.5, few)]).verdict == "not replicated"
    # every part the claimed way, none significant: no evidence against (was "not replicated")
    assert _parts_from("c", [part(0.5, powered), part(0.5, few)]).verdict == "partly"
    # Holm over the parts that take part: the underpowered failure is left out before the
    # correction, so 0.03 stays 0.03 (the old rule corrected it to 0.06 and read "not replicated")
    v = _parts_from("c", [part(0.03, powered), part(0.5, few)])
    assert v.verdict == "replicated" and "p_holm=0.03)" in v.detail

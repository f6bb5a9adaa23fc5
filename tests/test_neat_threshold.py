"""Encog's compatibility-threshold adjustment (replication/algorithms/neat/threshold.py): the rule
against a hand-worked sequence, the fast speciation still exact with it, the species count kept in
the band, checkpoints, and the gathering study's NEAT running with it."""

import pickle

import neat
import numpy as np
import pytest
from conftest import EXPERIMENTS
from test_neat_fast import _genes, _run_both, _ties

from replication.algorithms.neat import fast_species as neat_fast_species
from replication.algorithms.neat.algorithm import Neat, NeatPopulation, load_config
from replication.algorithms.neat.threshold import AdjustingThreshold, ThresholdRule, adjusting, check_fits
from replication.config import StudyConfigError, condition, load_study
from replication.trial import TrialPaths, make_setup, run_trial

GATHERING_INI = EXPERIMENTS / "neat_sane_gathering" / "neat-gathering.ini"


def test_rule_against_a_hand_worked_sequence():
    """Encog: +0.01 above 40 species, -0.01 below 2, else unchanged (from 3.0, Table 3)."""
    rule, threshold = ThresholdRule(), 3.0
    counts = [0, 1, 1, 2, 17, 40, 41, 45, 40, 2, 1]
    by_hand = [2.99, 2.98, 2.97, 2.97, 2.97, 2.97, 2.98, 2.99, 2.99, 2.99, 2.98]
    got = []
    for n in counts:
        threshold = rule.adjust(threshold, n)
        got.append(threshold)
    assert got == pytest.approx(by_hand, abs=1e-12)
    assert ThresholdRule(3, 5, 0.5).adjust(1.0, 2) == 0.5
    assert ThresholdRule(3, 5, 0.5).adjust(1.0, 6) == 1.5


@pytest.mark.parametrize("kwargs,message", [
    ({"min_species": 0}, "min_species = 0: must be an integer >= 1"),
    ({"max_species": 1}, "max_species = 1: must be an integer >= min_species"),
    ({"step": 0.0}, "step = 0.0: must be a finite number > 0"),
    ({"step": float("nan")}, "step = nan"),
])
def test_bad_rule_values_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        ThresholdRule(**kwargs)


def test_the_band_must_fit_neat_pythons_species_minimum():
    check_fits(ThresholdRule(2, 32), 100, 3)
    with pytest.raises(ValueError, match="at most 33 species; max_species must be at most 32"):
        check_fits(ThresholdRule(2, 33), 100, 3)


def _pair(overrides, rule, seed):
    plain, fast = (load_config(GATHERING_INI, overrides, rule) for _ in range(2))
    plain.species_set_type = adjusting(neat.DefaultSpeciesSet, rule)
    return NeatPopulation(plain, seed), NeatPopulation(fast, seed)


@pytest.mark.parametrize("path", ["arrays", "small"])
def test_fast_speciation_with_the_rule_is_neat_pythons(path, monkeypatch):
    """The rule in front of neat-python's ``DefaultSpeciesSet`` and of the fast set: the same
    genomes, species, thresholds and checkpoint bytes every generation, while the count moves
    in and out of a narrow band (so the threshold goes up and down)."""
    monkeypatch.setattr(neat_fast_species, "_MIN_GENES", 0 if path == "arrays" else 10**9)
    rule = ThresholdRule(3, 6, 0.05)
    overrides = {"DefaultSpeciesSet": {"compatibility_threshold": 1.2},
                 "DefaultReproduction": {"elitism": 1, "min_species_size": 1},
                 "DefaultGenome": {"node_add_prob": 0.2, "conn_add_prob": 0.3}}
    plain, fast = _pair(overrides, rule, 7)
    thresholds, counts = [], []
    for gen in range(40):
        _run_both(plain, fast, 1, lambda _, genomes, gen=gen: _ties(gen, genomes))
        assert plain.species.threshold == fast.species.threshold, f"generation {gen + 1}"
        thresholds.append(fast.species.threshold)
        counts.append(len(fast.species.species))
    steps = np.diff(thresholds)
    assert (steps > 0).any() and (steps < 0).any(), thresholds
    assert min(counts) < 3 and max(counts) > 6, counts


def _weights_near_half(genomes):  # a small problem: connection weights towards 0.5
    return [-sum((c.weight - 0.5) ** 2 for c in g.connections.values()) for g in genomes]


@pytest.mark.parametrize("start,step", [(1.0, 0.01), (3.0, 0.05)])
def test_species_count_stays_in_the_band_after_a_burn_in(start, step):
    """From too many species (threshold 1.0: 41 at first) and from one (3.0), Encog's band
    [2, 40] holds after a burn-in of 50 generations. From 1.0 the rule raised the threshold
    (stagnation, which drops species after 15 generations, helps here); from 3.0 the count
    stays at 1 without the rule."""
    overrides = {"DefaultSpeciesSet": {"compatibility_threshold": start},
                 "DefaultReproduction": {"elitism": 1, "min_species_size": 1}}
    runs = {}
    for rule in (ThresholdRule(2, 40, step), None):
        algo = NeatPopulation(load_config(GATHERING_INI, overrides, rule), 4)
        counts = [len(algo.species.species)]
        for _ in range(80):
            algo.tell(_weights_near_half(algo.ask()))
            counts.append(len(algo.species.species))
        runs[rule is None] = counts, algo
    (with_rule, algo), (without, _) = runs[False], runs[True]
    assert all(2 <= n <= 40 for n in with_rule[50:]), with_rule
    if start < 2:
        assert max(with_rule[:15]) > 40 and algo.species.threshold > start
    else:
        assert set(without) == {1}, without


def _run_of(algo):
    """Genomes gene by gene, species, threshold and random state (not pickle bytes: unpickled
    elites hold equal but distinct strings, which pickle's memo writes differently)."""
    return ([(g.key, g.fitness, _genes(g.nodes), _genes(g.connections)) for g in algo.ask()],
            [(sid, list(s.members), s.representative.key, s.last_improved)
             for sid, s in algo.species.species.items()],
            algo.species.threshold, algo._rstate)


def test_checkpoint_resume_keeps_the_threshold():
    """Six generations, a pickled checkpoint, a driver rebuilt on a fresh config: the same run
    (genomes, species, threshold) as twelve generations straight, and the threshold moved."""
    rule = ThresholdRule(2, 40, 0.05)
    overrides = {"DefaultSpeciesSet": {"compatibility_threshold": 1.6},
                 "DefaultReproduction": {"elitism": 1, "min_species_size": 1}}

    def advance(algo, gens, seed):
        rng = np.random.default_rng(seed)
        for _ in range(gens):
            algo.tell(rng.uniform(0, 100, len(algo.ask())))

    whole = NeatPopulation(load_config(GATHERING_INI, overrides, rule), 11)
    advance(whole, 6, 0)
    advance(whole, 6, 1)
    first = NeatPopulation(load_config(GATHERING_INI, overrides, rule), 11)
    advance(first, 6, 0)
    blob = pickle.dumps(first.state_dict())
    resumed = NeatPopulation.from_state(load_config(GATHERING_INI, overrides, rule), pickle.loads(blob))
    assert resumed.species.threshold == first.species.threshold != 1.6
    advance(resumed, 6, 1)
    assert _run_of(resumed) == _run_of(whole)
    assert resumed.species.threshold == whole.species.threshold
    plain = NeatPopulation(load_config(GATHERING_INI, overrides), 11)
    with pytest.raises(ValueError, match="without the threshold rule"):
        NeatPopulation.from_state(load_config(GATHERING_INI, overrides, rule), plain.state_dict())


def test_gathering_neat_conditions_use_the_rule():
    for env in (1, 2, 3):
        cond = condition("neat_sane_gathering", f"neat_env{env}", "quick")
        assert Neat.threshold_rule(cond.method_params) == ThresholdRule(2, 32, 0.01)
        algo = Neat.create(make_setup(cond), np.random.default_rng(0))
        assert isinstance(algo.population.species, AdjustingThreshold)
        # the first speciation found no species (fewer than 2): one step down from Table 3's 3.0
        assert algo.population.species.threshold == 3.0 - 0.01
        assert algo.config.species_set_config.compatibility_threshold == 3.0  # the INI's, kept
    from replication.studies.neat_sane_gathering.settings import tables

    t3 = tables()["table3_neat"]
    assert t3[t3.section == "encog_threshold"].set_index("key").value.to_dict() == \
        {"min_species": "2", "max_species": "32", "step": "0.01"}  # Table 3 as run
    for other in ("neat_a1", "neat_esn_scaling", "eant2_servoing"):
        for name, cond in load_study(other)["conditions"].items():
            assert "encog_threshold" not in cond.get("method_params", {}), (other, name)


def test_bad_rule_in_the_study_config_is_named(tmp_path):
    import shutil

    exp = tmp_path / "experiments"
    shutil.copytree(EXPERIMENTS / "neat_sane_gathering", exp / "neat_sane_gathering")
    path = exp / "neat_sane_gathering" / "config.yaml"
    text = path.read_text()
    for old, new, message in [
        ("max_species: 32", "max_species: 40", "encog_threshold: max_species = 40: neat-python keeps"),
        ("step: 0.01", "step: -0.01", "method_params/encog_threshold/step"),
        ("max_species: 32", "max_species: 1", "encog_threshold: max_species = 1: must be"),
        ("min_species: 2", "min_spcies: 2", "Additional properties are not allowed ('min_spcies'"),
    ]:
        path.write_text(text.replace(old, new, 1))
        with pytest.raises(StudyConfigError) as exc:
            load_study("neat_sane_gathering", exp)
        assert message in str(exc.value) and str(path) in str(exc.value), str(exc.value)


def test_gathering_trial_killed_and_resumed_gives_the_same_bytes(tmp_path):
    """A smoke NEAT trial of the gathering study killed after its first generation resumes to
    the bytes of one never killed; its summary records the threshold the rule reached."""
    import json

    cond = condition("neat_sane_gathering", "neat_env1", "smoke")
    run_trial(cond, 0, tmp_path / "clean", log=lambda m: None)

    class Kill(Exception):
        pass

    def die(msg: str) -> None:
        raise Kill

    with pytest.raises(Kill):
        run_trial(cond, 0, tmp_path / "killed", log=die)
    assert TrialPaths(tmp_path / "killed", 0).checkpoint.exists()
    run_trial(cond, 0, tmp_path / "killed", log=lambda m: None)
    for key in ("log", "champion", "genome"):
        a = getattr(TrialPaths(tmp_path / "clean", 0), key).read_bytes()
        assert getattr(TrialPaths(tmp_path / "killed", 0), key).read_bytes() == a, key
    summary = json.loads(TrialPaths(tmp_path / "clean", 0).champion.read_bytes())
    found = [v for k, v in _walk(summary) if k == "compatibility_threshold"]
    # one species throughout: a step down at the first speciation and after each generation
    assert found == [pytest.approx(3.0 - 0.01 * (cond.max_generations + 1))], summary


def _walk(obj):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield k, v
            yield from _walk(v)
    elif isinstance(obj, list):
        for v in obj:
            yield from _walk(v)

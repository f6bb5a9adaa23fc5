"""The ask/tell NEAT driver: INI validation, neat-python's traps, checkpoints, its own RNG."""

import copy
import pickle
import random

import neat
import numpy as np
import pytest

from replication.algorithms.neat.algorithm import (
    ConfigError,
    NeatPopulation,
    SpawnFixReproduction,
    load_config,
    validate_ini,
)


def _write(tmp_path, text, name="bad.ini"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_misspelled_genome_key_is_rejected(tmp_path, cartpole_ini):
    bad = _write(tmp_path, cartpole_ini.read_text().replace("conn_add_prob", "conn_add_prb"))
    with pytest.raises(ConfigError, match="unknown key 'conn_add_prb'.*missing key 'conn_add_prob'"):
        validate_ini(bad)
    neat.Config(neat.DefaultGenome, neat.DefaultReproduction, neat.DefaultSpeciesSet,
                neat.DefaultStagnation, str(_write(tmp_path, cartpole_ini.read_text().replace(
                    "conn_add_prob                      = 0.05\n", "conn_add_prob = 0.05\nconn_add_prb = 9\n"),
                    "ok_for_neat.ini")))  # neat-python itself accepts an unknown [DefaultGenome] key


def test_inline_comment_missing_key_and_malformed_ini(tmp_path, cartpole_ini):
    text = cartpole_ini.read_text()
    with pytest.raises(ConfigError, match="inline comment"):
        validate_ini(_write(tmp_path, text.replace("pop_size               = 150", "pop_size = 150  # x")))
    with pytest.raises(ConfigError, match="missing key 'single_structural_mutation'"):
        validate_ini(_write(tmp_path, text.replace("single_structural_mutation         = False\n", "")))
    with pytest.raises(ConfigError, match="malformed INI"):
        validate_ini(_write(tmp_path, "this is not [an ini\n= 3"))
    with pytest.raises(ConfigError, match="not found"):
        validate_ini(tmp_path / "missing.ini")
    with pytest.raises(ConfigError, match="unknown key 'seed' .seeds come from the trial"):
        validate_ini(_write(tmp_path, text.replace("[NEAT]\n", "[NEAT]\nseed = 3\n")))


def test_spawn_fix_repairs_neat_pythons_single_pass():
    amounts, pop, minimum = [20, 5, 5], 25, 5
    with pytest.raises(RuntimeError, match="Internal error adjusting spawn counts"):
        neat.DefaultReproduction._adjust_spawn_exact(None, list(amounts), pop, minimum)
    repro = SpawnFixReproduction.__new__(SpawnFixReproduction)
    repro.spawn_fixes = 0
    assert repro._adjust_spawn_exact(list(amounts), pop, minimum) == [15, 5, 5]
    assert repro.spawn_fixes == 1
    # where neat-python succeeds, the fix gives the same answer and counts nothing
    assert repro._adjust_spawn_exact([10, 6, 6], 20, 5) == \
        neat.DefaultReproduction._adjust_spawn_exact(None, [10, 6, 6], 20, 5)
    assert repro.spawn_fixes == 1


def _advance(algo: NeatPopulation, gens: int, seed: int) -> list[float]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(gens):
        genomes = algo.ask()
        fit = rng.uniform(0, 100, len(genomes))
        out.append(algo.tell(fit).best)
    return out


def _signature(algo: NeatPopulation) -> bytes:
    return pickle.dumps([(g.key, sorted((k, n.bias) for k, n in g.nodes.items()),
                          sorted((k, c.weight, c.enabled) for k, c in g.connections.items()))
                         for g in algo.ask()])


def test_checkpoint_resume_equals_uninterrupted_run(cartpole_ini):
    cfg = load_config(cartpole_ini)
    cfg.genome_config.node_add_prob = 0.5  # new nodes each generation: the node indexer matters
    whole = NeatPopulation(cfg, seed=11)
    _advance(whole, 6, 0)
    _advance(whole, 6, 1)
    cfg2 = load_config(cartpole_ini)
    cfg2.genome_config.node_add_prob = 0.5
    first = NeatPopulation(cfg2, seed=11)
    _advance(first, 6, 0)
    blob = pickle.dumps(first.state_dict())
    cfg3 = load_config(cartpole_ini)
    cfg3.genome_config.node_add_prob = 0.5
    resumed = NeatPopulation.from_state(cfg3, pickle.loads(blob))
    _advance(resumed, 6, 1)
    assert _signature(resumed) == _signature(whole)


def test_pickling_neat_pythons_config_changes_the_run(cartpole_ini):
    """The trap the driver avoids: deepcopy/pickle of the config advances the node indexer."""
    cfg = load_config(cartpole_ini)
    cfg.genome_config.node_add_prob = 0.5
    algo = NeatPopulation(cfg, seed=3)
    _advance(algo, 4, 0)
    before = repr(cfg.genome_config.node_indexer)
    copy.deepcopy(cfg.genome_config)
    assert repr(cfg.genome_config.node_indexer) != before


def test_driver_owns_its_rng_and_is_deterministic(cartpole_ini):
    random.seed(99)
    outer = random.getstate()
    a, b = NeatPopulation(load_config(cartpole_ini), seed=5), NeatPopulation(load_config(cartpole_ini), seed=5)
    assert random.getstate() == outer
    _advance(a, 5, 2)
    random.random()  # other users of the global random do not disturb the driver
    _advance(b, 5, 2)
    assert _signature(a) == _signature(b)
    assert _signature(NeatPopulation(load_config(cartpole_ini), seed=6)) != _signature(NeatPopulation(load_config(cartpole_ini), seed=5))


def test_tell_rejects_bad_fitness(cartpole_ini):
    algo = NeatPopulation(load_config(cartpole_ini), seed=1)
    with pytest.raises(ValueError, match="finite fitness"):
        algo.tell(np.zeros(3))
    with pytest.raises(ValueError, match="finite fitness"):
        algo.tell(np.full(150, np.nan))

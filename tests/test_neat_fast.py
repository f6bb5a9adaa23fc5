"""The exact shortcuts (algorithms/neat/fast.py, fast_species.py) give neat-python's own populations, bit for bit.

Each test runs two drivers from one seed side by side: one with neat-python's classes
(``DefaultReproduction.reproduce`` with the spawn fix, i.e. ``SpawnFixReproduction``, and
``DefaultSpeciesSet``), one with the shortcuts ``load_config`` installs, and compares after
every generation every genome gene by gene (keys, attribute values and their order), the
species, the indexers, the innovation tracker and the random state.
"""

import pickle

import neat
import numpy as np
import pytest
from conftest import EXPERIMENTS, grown_genomes

from replication.algorithms.neat import fast_species as neat_fast_species
from replication.algorithms.neat.algorithm import NeatPopulation, load_config
from replication.algorithms.neat.fast import FastReproduction
from replication.algorithms.neat.fast_species import FastSpeciesSet
from replication.algorithms.neat.spawn_fix import SpawnFixReproduction

SCALING_INI = EXPERIMENTS / "neat_esn_scaling" / "neat-cartpole.ini"


def _pair(ini, overrides, seed):
    configs = [load_config(ini, overrides) for _ in range(2)]
    for c in configs:
        c.no_fitness_termination = True
    plain, fast = configs
    assert (fast.reproduction_type, fast.species_set_type) == (FastReproduction, FastSpeciesSet)
    plain.reproduction_type, plain.species_set_type = SpawnFixReproduction, neat.DefaultSpeciesSet
    return NeatPopulation(plain, seed), NeatPopulation(fast, seed)


def _genes(gene_dict):
    return [(k, type(g).__name__, list(vars(g).items())) for k, g in gene_dict.items()]


def _assert_same(a: NeatPopulation, b: NeatPopulation, where: str) -> None:
    assert list(a.population) == list(b.population), where
    for gid, ga in a.population.items():
        gb = b.population[gid]
        assert type(ga) is type(gb) is neat.DefaultGenome, where
        assert (ga.key, ga.fitness) == (gb.key, gb.fitness), f"{where}: genome {gid}"
        assert _genes(ga.nodes) == _genes(gb.nodes), f"{where}: nodes of genome {gid}"
        assert _genes(ga.connections) == _genes(gb.connections), f"{where}: connections of {gid}"
    assert list(a.species.species) == list(b.species.species), where
    for sid, sa in a.species.species.items():
        sb = b.species.species[sid]
        assert (sa.created, sa.last_improved, sa.representative.key, list(sa.members),
                sa.fitness, sa.adjusted_fitness, sa.fitness_history) == \
            (sb.created, sb.last_improved, sb.representative.key, list(sb.members),
             sb.fitness, sb.adjusted_fitness, sb.fitness_history), f"{where}: species {sid}"
    assert a.species.genome_to_species == b.species.genome_to_species, where
    assert a._rstate == b._rstate, f"{where}: random state"
    sa, sb = a.state_dict(), b.state_dict()
    assert pickle.dumps(sa) == pickle.dumps(sb), f"{where}: checkpoint bytes"


def _run_both(plain, fast, generations, fitness):
    _assert_same(plain, fast, "initial population")
    for gen in range(generations):
        for algo in (plain, fast):
            genomes = algo.ask()
            algo.tell(fitness(gen, genomes))
        _assert_same(plain, fast, f"generation {gen + 1}")
    return plain, fast


def _uniform(gen, genomes):
    return np.random.default_rng(gen).uniform(0.0, 500.0, len(genomes))


def _ties(gen, genomes):  # many equal fitness values: the key tie-breaks must agree too
    return np.floor(np.random.default_rng(1000 + gen).uniform(0.0, 8.0, len(genomes)))


@pytest.mark.exhaustive
def test_500_inputs_full_start_identical_to_neat_python():
    """The neat_esn_scaling INI at 500 inputs, full_direct start (population 50 to keep it short)."""
    plain, fast = _pair(SCALING_INI, {"NEAT": {"pop_size": 50},
                                      "DefaultGenome": {"num_inputs": 500,
                                                        "initial_connection": "full_direct"}}, 3)
    _run_both(plain, fast, 20, _uniform)
    assert max(len(g.nodes) for g in fast.ask()) > 1  # hidden nodes: the cycle check mattered


def test_500_inputs_many_species_and_hidden_nodes_identical():
    """Harder: a low threshold (several species, representatives moving), more structure."""
    plain, fast = _pair(SCALING_INI, {"NEAT": {"pop_size": 60},
                                      "DefaultReproduction": {"elitism": 2},
                                      "DefaultGenome": {"num_inputs": 500,
                                                        "initial_connection": "partial_direct 0.5",
                                                        "node_add_prob": 0.6, "conn_add_prob": 0.6},
                                      "DefaultSpeciesSet": {"compatibility_threshold": 1.9}}, 9)
    _run_both(plain, fast, 10, _ties)
    assert len(fast.species.species) > 1


@pytest.mark.parametrize("ini,generations", [
    (EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", 150),
    (SCALING_INI, 60),
    pytest.param(EXPERIMENTS / "neat_a1" / "neat-a1-radical.ini", 6, marks=pytest.mark.exhaustive),
])
@pytest.mark.parametrize("path", ["arrays", "small"])
def test_study_inis_identical_over_many_generations(ini, generations, path, monkeypatch):
    """The studies' INIs unchanged (4 inputs; the A1's 37, few generations: neat-python is slow).

    ``path``: speciation's distances over arrays (forced) or written out for small genomes
    (forced; CartPole's genomes take it anyway).
    """
    monkeypatch.setattr(neat_fast_species, "_MIN_GENES", 0 if path == "arrays" else 10**9)
    plain, fast = _pair(ini, None, 5)
    _run_both(plain, fast, generations, _ties)
    assert max(len(g.nodes) for g in fast.ask()) > fast.config.genome_config.num_outputs


def _changing(gen, genomes):  # fitness that improves in bursts: species stagnate, some die out
    rng = np.random.default_rng(2000 + gen)
    return rng.uniform(0.0, 10.0 + 40.0 * (gen // 25), len(genomes)) * (rng.random(len(genomes)) < 0.9)


_NODE_MUTATIONS = {
    "activation_options": "tanh sigmoid relu", "activation_mutate_rate": 0.2,
    "aggregation_options": "sum product max", "aggregation_mutate_rate": 0.15,
    "aggregation_default": "random",
    "bias_mutate_rate": 0.5, "bias_replace_rate": 0.1, "bias_mutate_power": 2.0,
    "bias_max_value": 1.5, "bias_min_value": -1.5,
    "response_mutate_rate": 0.3, "response_replace_rate": 0.1, "response_mutate_power": 0.5,
    "response_init_stdev": 0.5, "response_init_type": "uniform",
    "time_constant_mutate_rate": 0.2, "time_constant_replace_rate": 0.05,
    "time_constant_mutate_power": 0.4, "time_constant_init_stdev": 0.3,
    "weight_mutate_rate": 0.8, "weight_replace_rate": 0.1, "weight_mutate_power": 0.5,
    "enabled_mutate_rate": 0.05, "enabled_rate_to_true_add": 0.02,
    "node_add_prob": 0.3, "conn_add_prob": 0.5, "node_delete_prob": 0.1,
}


@pytest.mark.parametrize("ini,overrides,generations", [
    (EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", {}, 120),
    (SCALING_INI, {}, 120),
    (EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", {"DefaultGenome": _NODE_MUTATIONS}, 60),
    (EXPERIMENTS / "neat_a1" / "neat-cartpole.ini",
     {"DefaultGenome": {**_NODE_MUTATIONS, "single_structural_mutation": True},
      "DefaultSpeciesSet": {"compatibility_threshold": 1.7},
      "DefaultStagnation": {"max_stagnation": 8}}, 60),
])
def test_small_genomes_identical_with_changing_species(ini, overrides, generations):
    """CartPole-sized genomes (4 inputs) on their own paths (written-out node genes and distances),
    with species stagnating and being replaced, and every node attribute mutating."""
    plain, fast = _pair(ini, overrides, 11)
    assert sum(len(g.connections) for g in fast.ask()) < neat_fast_species._MIN_GENES * 150
    _run_both(plain, fast, generations, _changing)
    genomes = fast.ask()
    assert max(len(g.nodes) for g in genomes) > fast.config.genome_config.num_outputs
    if overrides:
        assert len({g.nodes[0].activation for g in genomes}) > 1
        assert len({n.aggregation for g in genomes for n in g.nodes.values()}) > 1


def _structured_genomes(ini, n_genomes, seed, overrides=None):
    return grown_genomes(ini, n_genomes, seed, overrides=overrides, node_add=0.6, conn_add=0.9,
                         conn_delete=0.3, max_mutations=40)


@pytest.mark.parametrize("ini,overrides", [
    (EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", None),
    (SCALING_INI, {"DefaultGenome": {"num_inputs": 60, "initial_connection": "partial_direct 0.3"}}),
])
def test_layers_equal_neat_pythons_feed_forward_layers(ini, overrides):
    from replication.nets.neat_plan import layers

    gc, genomes = _structured_genomes(ini, 60, 4, overrides)
    deep = 0
    for g in genomes:
        for conns in ([cg.key for cg in g.connections.values() if cg.enabled], list(g.connections)):
            ref = neat.graphs.feed_forward_layers(gc.input_keys, gc.output_keys, conns)
            assert layers(set(gc.input_keys), gc.output_keys, conns) == ref
            deep = max(deep, len(ref[0]))
    assert deep >= 3


def test_compile_cache_gives_the_same_arrays():
    from replication.nets.neat_compile import CompileCache, compile_population

    gc, genomes = _structured_genomes(EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", 30, 8)
    cache = CompileCache()
    compile_population(genomes[:20], gc, cache)
    cached, fresh = compile_population(genomes[10:], gc, cache), compile_population(genomes[10:], gc)
    assert set(cache.plans) == {id(g) for g in genomes[10:]}
    for name in ("w_in", "w_node", "bias", "response", "act", "depth", "out_slot", "n_hidden",
                 "n_connections", "input_used"):
        assert np.array_equal(getattr(cached, name), getattr(fresh, name)), name


@pytest.mark.parametrize("overrides", [None, {"DefaultGenome": _NODE_MUTATIONS}])
def test_small_genome_distance_is_neat_pythons_float(overrides):
    """``genome_distance`` returns neat-python's ``DefaultGenome.distance``, bit for bit, for
    every ordered pair (species decisions alone would miss a last-bit difference)."""
    from replication.algorithms.neat.fast_distance import genome_distance, genome_distances

    gc, genomes = _structured_genomes(EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", 50, 6,
                                      overrides)
    wc, dc = gc.compatibility_weight_coefficient, gc.compatibility_disjoint_coefficient
    for a in genomes:
        for b in genomes:
            expected = a.distance(b, gc)
            got = genome_distance(a, b, wc, dc)
            assert type(got) is float and got.hex() == expected.hex(), (a.key, b.key)
        batch = genome_distances(a, genomes, wc, dc)
        assert [d.hex() for d in batch] == [a.distance(b, gc).hex() for b in genomes], a.key
    if overrides:
        assert len({n.aggregation for g in genomes for n in g.nodes.values()}) > 1


def test_crossover_of_cyclic_parents_checks_cycles_as_neat_python():
    """Parents given a cycle by hand (neat-python never builds one feed-forward): the fast
    crossover then runs its cycle check and drops the genes neat-python drops."""
    import random

    from replication.algorithms.neat.fast import _acyclic, configure_crossover

    gc, genomes = _structured_genomes(EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", 40, 12)
    dropped = 0
    for n, (a, b) in enumerate(zip(genomes[::2], genomes[1::2])):
        assert _acyclic(a.connections)
        hidden = [k for k in a.nodes if k not in gc.output_keys]
        a.fitness, b.fitness = float(n % 3), float(n % 2)
        for g in (a, b):
            for k in hidden[:2]:  # a back edge output -> hidden closes a cycle when a path exists
                cg = gc.connection_gene_type((gc.output_keys[0], k), innovation=10**6 + k)
                cg.weight, cg.enabled = 0.5, True
                g.connections[cg.key] = cg
        best = a if a.fitness > b.fitness else b
        cyclic = not _acyclic(best.connections)
        children = []
        for fast in (False, True):
            random.seed(n)
            child = neat.DefaultGenome(1000 + n)
            if fast:
                configure_crossover(child, a, b, gc, {})
            else:
                child.configure_crossover(a, b, gc)
            children.append((_genes(child.connections), _genes(child.nodes), random.getstate()))
        assert children[0] == children[1]
        dropped += cyclic and len(children[1][0]) < len(best.connections)
    assert dropped > 0


class _Messages(neat.reporting.BaseReporter):
    def __init__(self) -> None:
        self.lines: list[str] = []

    def info(self, msg: str) -> None:
        self.lines.append(msg)

    def species_stagnant(self, sid, species) -> None:
        self.lines.append(f"stagnant {sid}")


@pytest.mark.parametrize("path", ["arrays", "small"])
def test_reported_messages_identical(path, monkeypatch):
    """With a reporter attached the shortcuts compute neat-python's messages too (mean genetic
    distance over the cache in its insertion order, average adjusted fitness, stagnation)."""
    monkeypatch.setattr(neat_fast_species, "_MIN_GENES", 0 if path == "arrays" else 10**9)
    plain, fast = _pair(EXPERIMENTS / "neat_a1" / "neat-cartpole.ini",
                        {"DefaultGenome": _NODE_MUTATIONS,
                         "DefaultSpeciesSet": {"compatibility_threshold": 1.7},
                         "DefaultStagnation": {"max_stagnation": 8}}, 11)
    logs = [_Messages(), _Messages()]
    for algo, log in zip((plain, fast), logs):
        algo.reporters.add(log)
    _run_both(plain, fast, 40, _changing)
    assert logs[0].lines == logs[1].lines
    assert any(line.startswith("stagnant") for line in logs[1].lines)
    assert sum(line.startswith("Mean genetic distance") for line in logs[1].lines) == 40

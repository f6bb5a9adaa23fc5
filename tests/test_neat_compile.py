"""The batched forward pass equals neat-python's own FeedForwardNetwork.activate."""

import random

import neat
import numpy as np
import pytest
from conftest import EXPERIMENTS

from replication.algorithms.neat.algorithm import load_config
from replication.nets.neat_compile import compile_population


def _mutated_population(ini, n_genomes: int, n_mutations: int, seed: int):
    config = load_config(ini)
    gc = config.genome_config
    gc.innovation_tracker = neat.innovation.InnovationTracker()
    random.seed(seed)
    genomes = []
    for key in range(n_genomes):
        g = neat.DefaultGenome(key)
        g.configure_new(gc)
        for _ in range(random.randint(0, n_mutations)):
            g.mutate(gc)
        genomes.append(g)
    return config, genomes


@pytest.mark.parametrize("ini,n_mut", [
    (EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", 60),
    (EXPERIMENTS / "neat_a1" / "neat-a1-radical.ini", 25),
])
def test_forward_matches_activate(ini, n_mut):
    config, genomes = _mutated_population(ini, 40, n_mut, seed=7)
    # push structural mutation hard so hidden layers, disabled links and dead ends appear
    config.genome_config.node_add_prob = 0.5
    config.genome_config.conn_add_prob = 0.8
    for g in genomes:
        for _ in range(10):
            g.mutate(config.genome_config)
    net = compile_population(genomes, config.genome_config)
    assert net.depth.max() >= 2, "the test population should have hidden layers"
    x = np.random.default_rng(0).normal(size=(len(genomes), 3, config.genome_config.num_inputs))
    out = net.forward(x)
    for p, g in enumerate(genomes):
        ref = neat.nn.FeedForwardNetwork.create(g, config)
        for e in range(3):
            np.testing.assert_allclose(out[p, e], ref.activate(x[p, e].tolist()), rtol=1e-12, atol=1e-12)
        assert net.n_connections[p] == g.size()[1]
        assert net.n_hidden[p] == g.size()[0] - config.genome_config.num_outputs


def test_forward_rejects_wrong_shape(cartpole_ini):
    config, genomes = _mutated_population(cartpole_ini, 3, 5, seed=1)
    net = compile_population(genomes, config.genome_config)
    with pytest.raises(ValueError, match="inputs must have shape"):
        net.forward(np.zeros((3, 1, 5)))


@pytest.mark.parametrize("start", ["full_direct", "partial_direct 0.5", "unconnected"])
def test_forward_matches_activate_with_500_inputs(start):
    """The neat_esn_scaling case: 500 inputs, batched for the whole population in one pass."""
    config = load_config(EXPERIMENTS / "neat_esn_scaling" / "neat-cartpole.ini",
                         {"DefaultGenome": {"num_inputs": 500, "initial_connection": start}})
    gc = config.genome_config
    gc.innovation_tracker = neat.innovation.InnovationTracker()
    random.seed(3)
    genomes = []
    for key in range(12):
        g = neat.DefaultGenome(key)
        g.configure_new(gc)
        for _ in range(8):
            g.mutate(gc)
        genomes.append(g)
    net = compile_population(genomes, gc)
    x = np.random.default_rng(1).uniform(-1, 1, size=(len(genomes), 2, 500))
    out = net.forward(x)
    for p, g in enumerate(genomes):
        ref = neat.nn.FeedForwardNetwork.create(g, config)
        for e in range(2):
            np.testing.assert_allclose(out[p, e], ref.activate(x[p, e].tolist()), rtol=1e-12, atol=1e-12)

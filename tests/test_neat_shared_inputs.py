"""The shared-input NEAT pass (every genome sees the same inputs, as in the servoing task) gives
the bits of the flat-graph pass (``CompiledPopulation.forward_flat``), the reference."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from conftest import EXPERIMENTS, grown_genomes

from replication.algorithms.base import Setup
from replication.algorithms.neat.algorithm import Neat
from replication.nets.neat_compile import ACTIVATIONS, compile_population
from replication.studies.eant2_servoing.bench import OtherPass
from replication.tasks.servoing import task as servoing


def _grown(ini: Path, n_genomes: int, seed: int):
    """Genomes pushed through many structural mutations: hidden layers, disabled links."""
    gc, genomes = grown_genomes(ini, n_genomes, seed, node_add=0.5, conn_add=0.8, max_mutations=25)
    return compile_population(genomes, gc)


def _same(net, x_one: np.ndarray) -> None:
    x = np.broadcast_to(x_one, (net.n_individuals, *x_one.shape))
    assert net.forward(x).tobytes() == net.forward_flat(x).tobytes()


@pytest.mark.parametrize("ini", [EXPERIMENTS / "neat_a1" / "neat-cartpole.ini",
                                 EXPERIMENTS / "neat_a1" / "neat-a1-radical.ini",
                                 EXPERIMENTS / "eant2_servoing" / "neat-servoing.ini"])
def test_shared_pass_matches_flat_pass_on_grown_genomes(ini):
    net = _grown(ini, 40, seed=11)
    assert net.depth.max() >= 2, "the test population should have hidden layers"
    x = np.random.default_rng(0).normal(scale=3.0, size=(257, net.n_inputs))
    _same(net, x)
    # other biases, responses and a mix of every activation (ordinary keys, unusual values)
    rng = np.random.default_rng(1)
    mixed = dataclasses.replace(net, bias=rng.normal(size=net.bias.shape),
                                response=rng.choice([1.0, -0.5, 2.0, 0.0], size=net.response.shape),
                                act=rng.integers(0, len(ACTIVATIONS), size=net.act.shape))
    _same(mixed, x)


def test_shared_pass_falls_back_on_non_finite_values():
    net = _grown(EXPERIMENTS / "eant2_servoing" / "neat-servoing.ini", 20, seed=3)
    x = np.random.default_rng(2).normal(size=(64, net.n_inputs))
    x[5, 0] = np.inf
    _same(net, x)
    identity = list(ACTIVATIONS).index("identity")
    x = np.random.default_rng(3).normal(scale=10.0, size=(64, net.n_inputs))
    with np.errstate(over="ignore", invalid="ignore"):  # weights up to inf: outputs overflow
        huge = dataclasses.replace(net, act=np.full_like(net.act, identity), w_in=net.w_in * 1e308)
        assert not np.isfinite(huge.forward_flat(np.broadcast_to(x, (20, *x.shape)))).all()
        _same(huge, x)


def test_servoing_neat_run_scores_the_same_bits():
    """A NEAT run on the servoing task: every generation's fitness equals the flat pass's."""
    params = {"ini": "neat-servoing.ini", "overrides": {"NEAT": {"pop_size": 30}}}
    algo = Neat.create(Setup(params, 10, 3, EXPERIMENTS / "eant2_servoing"), np.random.default_rng(0))
    for _ in range(15):
        net = algo.ask()
        fast = servoing.evaluate(net, None, 1, move_scale=300.0)
        ref = servoing.evaluate(OtherPass(net, net.forward_flat), None, 1, move_scale=300.0)
        assert fast.fitness.tobytes() == ref.fitness.tobytes()
        algo.tell(fast.fitness)



def test_compiled_pass_matches_the_numpy_pass_it_replaced():
    """The compiled shared-input pass gives the bits of the numpy one (``forward_shared_reference``)
    on grown genomes with every activation, and a changed weight changes its output."""
    from replication.nets.neat_compile import _ACT_NAMES
    from replication.nets.neat_forward import forward_shared, forward_shared_reference

    net = _grown(EXPERIMENTS / "eant2_servoing" / "neat-servoing.ini", 40, seed=5)
    rng = np.random.default_rng(4)
    mixed = dataclasses.replace(net, bias=rng.normal(size=net.bias.shape),
                                act=rng.integers(0, len(ACTIVATIONS), size=net.act.shape))
    x = rng.normal(scale=2.0, size=(300, net.n_inputs))
    for n in (net, mixed):
        new = forward_shared(n, x, ACTIVATIONS, _ACT_NAMES)
        assert new.tobytes() == forward_shared_reference(n, x, ACTIVATIONS, _ACT_NAMES).tobytes()
    p, m, i = (int(v[0]) for v in np.nonzero(net.w_in))
    w_in = net.w_in.copy()
    w_in[p, m, i] *= 1.5
    other = forward_shared(dataclasses.replace(net, w_in=w_in), x, ACTIVATIONS, _ACT_NAMES)
    assert other.tobytes() != forward_shared(net, x, ACTIVATIONS, _ACT_NAMES).tobytes()

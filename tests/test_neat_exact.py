"""The optimised NEAT compile, forward pass and CartPole rollout give the bits of the former
code (``tests/neat_reference.py``, a frozen copy), on evolved populations: CartPole's 4 inputs,
500 inputs from a full and a partial start, and stacks of populations of different widths."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import EXPERIMENTS
from neat_reference import FIELDS, compile_ref, concat_ref, forward_ref, simulate_ref

from replication.algorithms.neat.algorithm import NeatPopulation, load_config
from replication.nets.concat import concat_controllers
from replication.nets.neat_compile import compile_population
from replication.nets.neat_plan import CompileCache
from replication.tasks.classic_control import cartpole

SCALING_INI = EXPERIMENTS / "neat_esn_scaling" / "neat-cartpole.ini"


def _evolved(ini, overrides, seed: int, n_generations: int, cartpole_fitness: bool) -> list:
    """The genome lists of ``n_generations`` generations of one NEAT run."""
    config = load_config(ini, overrides)
    config.no_fitness_termination = True
    algo, rng, out = NeatPopulation(config, seed), np.random.default_rng(seed), []
    for _ in range(n_generations):
        genomes = algo.ask()
        out.append(genomes)
        if cartpole_fitness:
            fit = cartpole.evaluate(compile_population(genomes, config.genome_config), rng).fitness
        else:
            fit = rng.normal(size=len(genomes))
        algo.tell(fit)
    return config, out


def _assert_same_arrays(net, ref: dict) -> None:
    for name in FIELDS:
        got, want = getattr(net, name), ref[name]
        assert got.dtype == want.dtype and got.shape == want.shape, name
        assert np.array_equal(got, want), name


@pytest.fixture(scope="module")
def cartpole_runs():
    return [_evolved(EXPERIMENTS / "neat_a1" / "neat-cartpole.ini", None, s, 12, True) for s in (0, 1, 2)]


def test_cartpole_compile_and_forward_are_bit_identical(cartpole_runs):
    x_rng = np.random.default_rng(5)
    deepest = 0
    for config, gens in cartpole_runs:
        gc, cache = config.genome_config, CompileCache()
        for genomes in gens:
            ref = compile_ref(genomes, gc)
            for net in (compile_population(genomes, gc), compile_population(genomes, gc, cache)):
                _assert_same_arrays(net, ref)
            x = x_rng.normal(size=(len(genomes), 2, 4))
            out = net.forward(x)
            assert out.tobytes() == forward_ref(ref, x).tobytes()
            deepest = max(deepest, int(ref["depth"].max()))
    assert deepest >= 3, "the runs should evolve hidden layers"


def test_stacked_populations_of_different_widths_are_bit_identical(cartpole_runs):
    gens = [genomes for config, run in cartpole_runs for genomes in run[::3]]
    gc = cartpole_runs[0][0].genome_config
    pops = [compile_population(g, gc) for g in gens]
    assert len({p.bias.shape[1] for p in pops}) > 2, "the stack should mix slot widths"
    stacked = concat_controllers(pops)
    ref = concat_ref([compile_ref(g, gc) for g in gens])
    _assert_same_arrays(stacked.net, ref)
    x = np.random.default_rng(6).normal(size=(stacked.n_individuals, 1, 4)) * 3
    assert stacked(x).tobytes() == forward_ref(ref, x).tobytes()
    # the rollout (compacted, stacked) against the former loop (never compacted)
    sizes = [p.n_individuals for p in pops]
    for alpha in (0.0, 0.3):
        rngs = [np.random.default_rng(k) for k in range(len(pops))]
        evs = cartpole.evaluate_many(stacked, sizes, rngs, alpha=alpha)
        states = np.concatenate([cartpole.reset_states(np.random.default_rng(k), (n, 1))
                                 for k, n in enumerate(sizes)])
        balance, position = simulate_ref(ref, states, alpha)
        assert np.concatenate([ev.returns for ev in evs]).tobytes() == (balance + position).tobytes()
        assert sum(ev.steps for ev in evs) == int(balance.sum())


@pytest.mark.parametrize("start", ["full_direct", "partial_direct 0.5"])
def test_500_inputs_compile_and_forward_are_bit_identical(start):
    config, gens = _evolved(SCALING_INI, {"DefaultGenome": {"num_inputs": 500,
                                                            "initial_connection": start}},
                            3, 6, False)
    gc = config.genome_config
    x_rng = np.random.default_rng(7)
    for genomes in gens[::2]:
        ref = compile_ref(genomes, gc)
        net = compile_population(genomes, gc)
        _assert_same_arrays(net, ref)
        x = x_rng.uniform(-1, 1, size=(len(genomes), 2, 500))
        assert net.forward(x).tobytes() == forward_ref(ref, x).tobytes()
    pops = [compile_population(g, gc) for g in gens[::2]]
    stacked = concat_controllers(pops)
    ref = concat_ref([compile_ref(g, gc) for g in gens[::2]])
    _assert_same_arrays(stacked.net, ref)
    x = x_rng.uniform(-1, 1, size=(stacked.n_individuals, 1, 500))
    assert stacked(x).tobytes() == forward_ref(ref, x).tobytes()


def test_taken_rows_give_the_stacks_bits(cartpole_runs):
    """Rows taken from a stack (before or after it has run, taken twice) give the bits the
    stack gives them, for any number of episodes."""
    gc = cartpole_runs[0][0].genome_config
    stacked = concat_controllers([compile_population(run[-1], gc) for _, run in cartpole_runs])
    rng = np.random.default_rng(8)
    rows = np.flatnonzero(rng.random(stacked.n_individuals) < 0.6)
    sub = np.flatnonzero(rng.random(len(rows)) < 0.5)
    for n_ep in (1, 3):
        x = rng.normal(size=(stacked.n_individuals, n_ep, 4))
        fresh = concat_controllers([compile_population(run[-1], gc) for _, run in cartpole_runs])
        before = fresh.take(rows)  # no plan yet: built from the taken arrays
        want = stacked(x)
        after = stacked.take(rows)
        assert after(x[rows]).tobytes() == want[rows].tobytes()
        assert before(x[rows]).tobytes() == want[rows].tobytes()
        assert after.take(sub)(x[rows][sub]).tobytes() == want[rows][sub].tobytes()

# its module-scoped fixtures run once: every test of the file on one xdist worker
pytestmark = [pytest.mark.xdist_group("neat_exact")]

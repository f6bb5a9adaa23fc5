"""EANT2: the linear genome against a hand-built network, mutation validity over many seeds,
selection rules, improvement on the servoing task, checkpoints bit for bit, bad parameters."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest

from replication.algorithms.base import Setup
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.mutation import OPERATORS, minimal_genome, mutate
from replication.algorithms.eant2.selection import select
from replication.nets.linear_genome import (
    BIAS,
    INPUT,
    JF,
    JR,
    NEURON,
    Genome,
    GenomeBatch,
    compile_genome,
    evaluate_plain,
    neuron_key,
    size,
    structure_key,
    validate,
)
from replication.tasks.servoing import task as servoing

N_IN, N_OUT = 4, 2


def hand_genome() -> Genome:
    """out0 = 2 x0 + 0.7 h (forward jumper) + 0.2 out1(t-1) ; out1 = -x3 + 1.5 h ;
    h = tanh(0.5 x1 + 0.3)."""
    kind = [NEURON, INPUT, JF, JR, NEURON, INPUT, NEURON, INPUT, BIAS]
    ref = [0, 0, 2, 1, 1, 3, 2, 1, -1]
    arity = [3, 0, 0, 0, 2, 0, 2, 0, 0]
    weight = [1.0, 2.0, 0.7, 0.2, 1.0, -1.0, 1.5, 0.5, 0.3]
    return Genome(kind, ref, arity, weight, [0] * 9, next_id=3)


def _batch(g: Genome, weights=None) -> GenomeBatch:
    w = np.array([g.weight]) if weights is None else weights
    return GenomeBatch([(compile_genome(g, N_IN), w)])


def test_hand_built_network():
    g = hand_genome()
    validate(g, N_IN, N_OUT)
    x = np.array([0.3, -0.8, 0.1, 0.6])
    h = np.tanh(0.5 * x[1] + 0.3)
    o1 = -x[3] + 1.5 * h
    net = _batch(g)
    net.reset(1, None)
    first = net(x[None, None, :])[0, 0]
    np.testing.assert_allclose(first, [2 * x[0] + 0.7 * h, o1], rtol=1e-12)
    second = net(x[None, None, :])[0, 0]  # the recurrent jumper now reads out1 of the last call
    np.testing.assert_allclose(second, [2 * x[0] + 0.7 * h + 0.2 * o1, o1], rtol=1e-12)
    np.testing.assert_allclose(evaluate_plain(g, x), first, rtol=1e-12)
    assert size(g) == 7


@pytest.mark.parametrize("edit, match", [
    (lambda g: g.arity.__setitem__(0, 4), "inputs|sum"),
    (lambda g: g.ref.__setitem__(1, 9), "input index"),
    (lambda g: g.ref.__setitem__(2, 0), "forward jumper"),
    (lambda g: g.kind.__setitem__(8, 7), "unknown kind"),
    (lambda g: g.weight.pop(), "lengths"),
    (lambda g: g.ref.__setitem__(3, 5), "missing neuron"),
])
def test_malformed_genomes_rejected(edit, match):
    g = hand_genome()
    edit(g)
    with pytest.raises(ValueError, match=f"malformed genome.*({match})"):
        validate(g, N_IN, N_OUT)


def test_every_mutation_keeps_the_genome_valid():
    weights = {op: 1.0 for op in OPERATORS}
    applied = set()
    for seed in range(150):
        rng = np.random.default_rng(seed)
        g = minimal_genome(10, 3, rng)
        for _ in range(25):
            name = mutate(g, rng, 10, weights)
            applied.add(name)
            validate(g, 10, 3)
        w = rng.normal(size=(3, len(g)))
        x = rng.normal(size=10)
        net = GenomeBatch([(compile_genome(g, 10), w)])
        net.reset(1, None)
        out = net(np.broadcast_to(x, (3, 1, 10)))[:, 0]
        for k in range(3):
            gk = g.copy()
            gk.weight = list(w[k])
            np.testing.assert_allclose(out[k], evaluate_plain(gk, x), rtol=1e-10, atol=1e-12)
    assert {"add_input", "add_forward_jumper", "add_recurrent_jumper", "remove_connection",
            "add_neuron", "add_bias"} <= applied


def test_new_genes_do_not_change_the_function():
    rng = np.random.default_rng(5)
    g = minimal_genome(10, 3, rng)
    g.weight = [1.0 if k == NEURON else float(w) for k, w in zip(g.kind, rng.normal(size=len(g)))]
    x = rng.normal(size=10)
    before = evaluate_plain(g, x)
    for op in ("add_connection", "add_neuron", "add_bias"):
        mutate(g, rng, 10, {op: 1.0})
        np.testing.assert_allclose(evaluate_plain(g, x), before, rtol=1e-12)


def test_selection_drops_duplicates_and_prefers_smaller_within_tolerance():
    a, b = hand_genome(), hand_genome()
    c = hand_genome()
    del c.kind[8], c.ref[8], c.arity[8], c.weight[8], c.age[8]
    c.arity[6] = 1  # c = a without the bias: similar (same neurons), not a duplicate
    d = hand_genome()
    d.kind.insert(1, INPUT), d.ref.insert(1, 2), d.arity.insert(1, 0), d.weight.insert(1, 0.0)
    d.age.insert(1, 0)
    d.arity[0] = 4  # d = a plus one input: similar as well
    gs = [a, b, c, d]
    for g in gs:
        validate(g, N_IN, N_OUT)
    fit = [-0.10, -0.10, -0.1005, -0.05]
    keep = select(fit, [size(g) for g in gs], [structure_key(g) for g in gs],
                  [neuron_key(g) for g in gs], n_keep=4, tolerance=1e-3)
    assert keep == [3, 2]  # d best; within 1e-3 of -0.10, c (smaller) before a; a: 3rd similar
    keep = select(fit[:3], [size(g) for g in gs[:3]], [structure_key(g) for g in gs[:3]],
                  [neuron_key(g) for g in gs[:3]], n_keep=4, tolerance=0.0)
    assert keep == [0, 2]  # b is a duplicate of a


def _run(params: dict, rounds: int, seed: int = 0, algo=None):
    algo = algo or Eant2.create(Setup(params, 10, 3, Path(".")), np.random.default_rng(seed))
    log = []
    for _ in range(rounds):
        c = algo.ask()
        st = algo.tell(servoing.evaluate(c, None, 1).fitness)
        log.append((st.best, st.mean, st.std, st.extra["eant_generation"], c.n_individuals))
    return algo, log


SMALL = {"population": 3, "children": 2, "cma_max_iterations": 6, "popsize": 6}


def test_improves_on_servoing_and_keeps_numpy_global_state():
    before = np.random.get_state()[1].copy()
    algo, log = _run({**SMALL, "cma_max_iterations": 25}, 80)
    np.testing.assert_array_equal(np.random.get_state()[1], before)
    assert log[0][0] < -0.5 and algo.champion()["fitness"] > -0.4
    assert max(r[3] for r in log) >= 2  # structural generations advanced
    ctrl = algo.champion_controller()
    assert servoing.evaluate(ctrl, None, 1).fitness[0] == pytest.approx(algo.champion()["fitness"])


def test_checkpoint_round_trip_is_bit_for_bit():
    _, straight = _run(SMALL, 40, seed=7)
    algo, first = _run(SMALL, 20, seed=7)
    state = pickle.loads(pickle.dumps(algo.state_dict()))
    resumed = Eant2.from_state(Setup(SMALL, 10, 3, Path(".")), state)
    _, second = _run(SMALL, 20, algo=resumed)
    assert first + second == straight
    assert len({r[3] for r in straight}) >= 3


def test_max_eant_generations_finishes():
    algo, _ = _run({**SMALL, "max_eant_generations": 1}, 0)
    while not algo.finished:
        algo.tell(servoing.evaluate(algo.ask(), None, 1).fitness)
    assert algo.summary()["eant_generations"] == 2 and len(algo.artifacts()[".networks.json"]) > 10


@pytest.mark.parametrize("params, key", [({"population": 0}, "population"),
                                         ({"sigma0": -1.0}, "sigma0"),
                                         ({"bogus": 1}, "bogus"),
                                         ({"mutation_weights": {"add_jumper": 1.0}}, "add_jumper")])
def test_bad_params_name_the_key(params, key):
    with pytest.raises(ValueError, match=key):
        Eant2.create(Setup(params, 10, 3, Path(".")), np.random.default_rng(0))


def test_genome_round_trip_and_kinds():
    g = hand_genome()
    assert Genome.from_dict(g.to_dict()) == g
    assert {JF, JR, BIAS} <= set(g.kind)

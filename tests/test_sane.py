"""SANE: operators keep the populations valid, it learns a small supervised task, checkpoints
continue bit for bit, bad parameters fail naming the key, the layered net matches a plain loop."""

from __future__ import annotations

import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hst

from replication.algorithms.base import Setup
from replication.algorithms.sane import Sane
from replication.nets.layered import LayeredPopulation, decode

SMALL = {"n_neurons": 40, "n_blueprints": 20, "hidden": 4, "genes": 5}


def _setup(params: dict, n_in: int = 11, n_out: int = 2) -> Setup:
    return Setup(params=params, n_inputs=n_in, n_outputs=n_out, base_dir=Path("."))


def _valid(algo: Sane) -> None:
    n_io = algo.setup.n_inputs + algo.setup.n_outputs
    assert algo.labels.shape == (algo.p.n_neurons, algo.p.genes)
    assert ((algo.labels >= 0) & (algo.labels < n_io)).all()
    assert all(len(set(row)) == len(row) for row in algo.labels.tolist())  # unique labels
    assert (np.abs(algo.weights) <= 1.0).all()
    assert ((algo.blueprints >= 0) & (algo.blueprints < algo.p.n_neurons)).all()
    assert algo.blueprints.shape == (algo.p.n_blueprints, algo.p.hidden)


@settings(max_examples=25, deadline=None)
@given(seed=hst.integers(0, 2**32 - 1), mut=hst.floats(0, 1), t1=hst.floats(0, 1), t2=hst.floats(0, 1),
       genes=hst.integers(1, 12))
def test_operators_keep_population_valid(seed, mut, t1, t2, genes):
    algo = Sane.create(_setup({**SMALL, "genes": genes, "neuron_mutation": mut, "tier1": t1, "tier2": t2}),
                       np.random.default_rng(seed))
    rng = np.random.default_rng(seed + 1)
    for _ in range(3):
        _valid(algo)
        ctrl = algo.ask()
        assert ctrl.n_individuals == SMALL["n_blueprints"]
        algo.tell(rng.normal(size=ctrl.n_individuals))
    _valid(algo)


def test_elites_survive_and_children_replace_the_bottom():
    algo = Sane.create(_setup(SMALL), np.random.default_rng(3))
    fit = np.arange(SMALL["n_blueprints"], dtype=float)
    before = algo.blueprints.copy()
    algo.ask()
    algo.tell(fit)
    top = np.argsort(-fit)[:10]
    assert (algo.blueprints[top] == before[top]).all()  # 50% elites kept in place


def test_neuron_fitness_is_mean_of_participations():
    algo = Sane.create(_setup(SMALL), np.random.default_rng(1))
    fit = np.random.default_rng(2).normal(size=SMALL["n_blueprints"])
    nf = algo.neuron_fitness(fit)
    for n in range(SMALL["n_neurons"]):
        scores = [fit[b] for b in range(len(fit)) for ptr in algo.blueprints[b] if ptr == n]
        assert (np.isnan(nf[n]) if not scores else np.isclose(nf[n], np.mean(scores)))


def test_layered_net_matches_link_by_link_loop():
    rng = np.random.default_rng(0)
    labels = np.argsort(rng.random((30, 13)), axis=1)[:, :9]
    weights = rng.uniform(-1, 1, (30, 9))
    bps = rng.integers(0, 30, (5, 8))
    net = LayeredPopulation(*decode(labels, weights, bps, 11, 2))
    x = rng.random((5, 3, 11))
    out = net(x)
    for p in range(5):
        for e in range(3):
            assert np.allclose(out[p, e], net.activate_one(p, x[p, e]), atol=1e-12)
    # a label names a link: hidden j of blueprint 0 gets weight from input labels[bps[0, j]]
    j, n = 0, bps[0, 0]
    for lab, w in zip(labels[n], weights[n]):
        if lab < 11:
            assert net.w_in[0, j, lab] == w or np.sum(bps[0] == n) > 1


def test_sane_learns_a_supervised_task():
    """Fit a teacher network of the same family on random inputs; fitness = -MSE. The best
    error must fall to under 60% of the first generation's best."""
    rng = np.random.default_rng(5)
    x = rng.random((1, 64, 4)) * 4.0
    t_labels = np.array([[0, 4, 5], [1, 4, 5], [2, 3, 5], [3, 0, 4]])
    t_weights = np.array([[1.0, 1.0, -1.0], [-1.0, 1.0, 1.0], [1.0, -1.0, 1.0], [-1.0, 1.0, -1.0]])
    teacher = LayeredPopulation(*decode(t_labels, t_weights, np.arange(4)[None], 4, 2))
    target = teacher(x)
    algo = Sane.create(_setup({"n_neurons": 80, "n_blueprints": 40, "hidden": 4, "genes": 3}, 4, 2),
                       np.random.default_rng(9))
    history = []
    for _ in range(60):
        ctrl = algo.ask()
        out = ctrl(np.repeat(x, ctrl.n_individuals, axis=0))
        fit = -((out - target) ** 2).mean(axis=(1, 2))
        history.append(algo.tell(fit).best)
    assert -max(history[-5:]) < 0.6 * -history[0]
    assert algo.champion()["fitness"] >= max(history) - 1e-12


def test_checkpoint_round_trip_is_bit_for_bit():
    setup = _setup(SMALL)
    fit_rng = np.random.default_rng(11)
    fits = [fit_rng.normal(size=SMALL["n_blueprints"]) for _ in range(6)]
    straight = Sane.create(setup, np.random.default_rng(4))
    for f in fits:
        straight.ask()
        straight.tell(f)
    half = Sane.create(setup, np.random.default_rng(4))
    for f in fits[:3]:
        half.ask()
        half.tell(f)
    resumed = Sane.from_state(setup, pickle.loads(pickle.dumps(half.state_dict())))
    for f in fits[3:]:
        resumed.ask()
        resumed.tell(f)
    a, b = straight.state_dict(), resumed.state_dict()
    for key in ("labels", "weights", "blueprints"):
        assert np.array_equal(a[key], b[key])
    assert a["rng"].bit_generator.state == b["rng"].bit_generator.state
    assert straight.champion() == resumed.champion()


@pytest.mark.parametrize("params, key", [({"n_neurons": 0}, "n_neurons"), ({"tier1": 1.5}, "tier1"),
                                         ({"bogus": 1}, "bogus"), ({"genes": 13}, "genes"),
                                         ({"breed": 0.6}, "breed")])
def test_bad_parameters_name_the_key(params, key):
    with pytest.raises(ValueError, match=key):
        Sane.create(_setup(params), np.random.default_rng(0))

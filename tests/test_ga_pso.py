"""GA and PSO: bad parameters, operators keep validity, a toy problem, checkpoint round trips."""

import pickle
from pathlib import Path

import numpy as np
import pytest

from replication.algorithms.base import Setup
from replication.algorithms.ga import Ga
from replication.algorithms.pso import Pso

GA_P = {"hidden": 3, "pc": 0.7, "pm": 0.05, "pop_size": 20}
PSO_P = {"hidden": 3, "c1": 0.5, "c2": 0.5, "inertia": "decay", "w_generations": 40, "pop_size": 20}


def _setup(params):
    return Setup(params=params, n_inputs=2, n_outputs=2, base_dir=Path("."))


def _genomes(algo):
    return algo.population if isinstance(algo, Ga) else algo.x


def _sphere(algo):
    g = _genomes(algo)
    return -np.sum((g - 0.5 * (algo.lower + algo.upper) - 0.1) ** 2 / (algo.upper - algo.lower) ** 2, axis=1)


@pytest.mark.parametrize("cls,params", [(Ga, GA_P), (Pso, PSO_P)])
def test_improves_on_sphere_and_stays_in_bounds(cls, params):
    algo = cls.create(_setup(params), np.random.default_rng(0))
    first = None
    for _ in range(40):
        ctrl = algo.ask()
        assert ctrl.n_individuals == params["pop_size"]
        g = _genomes(algo)
        assert (g >= algo.lower).all() and (g <= algo.upper).all()
        stats = algo.tell(_sphere(algo))
        first = stats.best if first is None else first
    assert algo.champion()["fitness"] > first + 0.5 * abs(first)
    assert algo.champion()["connections"] == 3 * 3 + 4 * 3 and algo.champion()["nodes"] == 5
    assert algo.champion_controller().n_individuals == 1


@pytest.mark.parametrize("cls,params", [(Ga, GA_P), (Pso, PSO_P)])
def test_checkpoint_round_trip_bit_for_bit(cls, params):
    def run(algo, n):
        out = []
        for _ in range(n):
            algo.ask()
            out.append(algo.tell(_sphere(algo)).best)
        return out

    straight = cls.create(_setup(params), np.random.default_rng(7))
    a = run(straight, 10)
    half = cls.create(_setup(params), np.random.default_rng(7))
    b = run(half, 5)
    resumed = cls.from_state(_setup(params), pickle.loads(pickle.dumps(half.state_dict())))
    b += run(resumed, 5)
    assert a == b
    for key, val in straight.state_dict().items():
        other = resumed.state_dict()[key]
        if isinstance(val, np.ndarray):
            np.testing.assert_array_equal(val, other)
        else:
            assert val == other


def test_ga_operators_keep_validity():
    algo = Ga.create(_setup({**GA_P, "pm": 1.0, "mutation_sigma": 5.0}), np.random.default_rng(1))
    a, b = algo.population[0], algo.population[1]
    c1, c2 = algo.crossover(a, b)
    off = algo.layout.offsets()
    for blk in algo.layout.blocks:  # each gene comes from a parent, or a blend for tau and c
        sl = off[blk.name]
        if blk.blend:
            lo, hi = np.minimum(a[sl], b[sl]), np.maximum(a[sl], b[sl])
            assert (c1[sl] >= lo - 1e-15).all() and (c1[sl] <= hi + 1e-15).all()
        else:
            assert np.all((c1[sl] == a[sl]) | (c1[sl] == b[sl]))
            assert np.all((c2[sl] == a[sl]) | (c2[sl] == b[sl]))
    np.testing.assert_allclose(c1 + c2, a + b)
    m = algo.mutate(a)
    assert (m >= algo.lower).all() and (m <= algo.upper).all() and not np.array_equal(m, a)
    # roulette: selection frequency follows fitness
    picks = algo.select(np.array([1.0, 3.0] + [0.0] * 18), 4000)
    assert set(np.unique(picks)) == {0, 1} and 0.7 < np.mean(picks == 1) < 0.8


def test_ga_elitism_and_pm_rule():
    algo = Ga.create(_setup({**GA_P, "pm": "1/N^2"}), np.random.default_rng(2))
    assert algo.pm == pytest.approx(1 / 9)
    fit = np.arange(20.0)
    top = algo.population[[19, 18]].copy()
    algo.tell(fit)
    np.testing.assert_array_equal(algo.population[:2], top)


def test_pso_inertia_schedule():
    algo = Pso.create(_setup(PSO_P), np.random.default_rng(0))
    assert algo.w(0) == pytest.approx(1.4) and algo.w(39) == pytest.approx(0.4) and algo.w(100) == pytest.approx(0.4)
    const = Pso.create(_setup({**PSO_P, "inertia": 0.9}), np.random.default_rng(0))
    assert const.w(0) == const.w(50) == 0.9


@pytest.mark.parametrize("cls,key,value", [
    (Ga, "pc", 1.5), (Ga, "pm", -0.1), (Ga, "pm", "1/N"), (Ga, "hidden", 0), (Ga, "colour", 1),
    (Pso, "c1", -1.0), (Pso, "inertia", "fast"), (Pso, "v_max", 0.0), (Pso, "pop_size", 1),
    (Pso, "network", "lstm"), (Pso, "speed", 2)])
def test_bad_parameters_name_the_key(cls, key, value):
    with pytest.raises(ValueError, match=key):
        cls.check({key: value})
    with pytest.raises(ValueError, match=key):
        cls.create(_setup({key: value}), np.random.default_rng(0))


def test_nonfinite_fitness_is_rejected():
    algo = Ga.create(_setup(GA_P), np.random.default_rng(0))
    algo.ask()
    with pytest.raises(ValueError):
        algo.tell(np.full(20, np.nan))

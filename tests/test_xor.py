"""Both methods tune a 2-3-1 feed-forward network to solve XOR (thesis Sec. 6.3)."""

from pathlib import Path

import numpy as np
import pytest

from replication.algorithms.base import Setup
from replication.algorithms.ga import Ga
from replication.algorithms.pso import Pso
from replication.nets import ctrnn
from replication.tasks.supervised import xor


def test_xor_fitness_and_solved_flag():
    lay = ctrnn.layout("feedforward", 3, 2, 1)
    # a hand-made solution: h1 = OR, h2 = AND, out = h1 - h2 (gains via c = 10)
    g = np.zeros(lay.size)
    off = lay.offsets()
    g[off["W_ih"]] = [0.5, 0.5, 0.5, 0.5, 0.0, 0.0]
    g[off["b_h"]] = [0.5, -0.5, 0.0]
    g[off["W_ho"]] = [0.5, -0.5, 0.0]
    g[off["b_o"]] = [-0.1]
    g[off["c"]] = [10.0]
    ev = xor.evaluate(ctrnn.controller(g[None], lay), np.random.default_rng(0))
    assert ev.terms["solved"][0] == 1.0 and ev.fitness[0] > xor.SOLVED_FITNESS
    ev = xor.evaluate(ctrnn.controller(np.zeros((1, lay.size)), lay), np.random.default_rng(0))
    assert ev.terms["solved"][0] == 0.0 and ev.fitness[0] == pytest.approx(0.75)


@pytest.mark.parametrize("cls,params", [
    (Ga, {"network": "feedforward", "hidden": 3, "pc": 0.5, "pm": 0.1, "pop_size": 30}),
    (Pso, {"network": "feedforward", "hidden": 3, "c1": 1.5, "c2": 1.5, "inertia": "decay",
           "w_generations": 200, "pop_size": 30})])
def test_both_methods_solve_xor(cls, params):
    solved = 0
    for seed in range(5):
        algo = cls.create(Setup({**params, "target_fitness": xor.SOLVED_FITNESS}, 2, 1, Path(".")),
                          np.random.default_rng(seed))
        for _ in range(300):
            stats = algo.tell(xor.evaluate(algo.ask(), np.random.default_rng(0)).fitness)
            if stats.solved:
                break
        ev = xor.evaluate(algo.champion_controller(), np.random.default_rng(0))
        solved += int(ev.terms["solved"][0])
    assert solved >= 4

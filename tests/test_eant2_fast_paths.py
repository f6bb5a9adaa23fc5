"""EANT2's fast paths against their references: the matrix-product network pass against the
source-by-source pass (which keeps the einsum pass's bits) and the plain stack rule, the compiled
servoing fitness against its numpy reference, and the batched CMA-ES engine against pycma's."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from replication.algorithms.base import Setup
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.mutation import OPERATORS, MutationWeights, minimal_genome, mutate
from replication.algorithms.pycma_oracle import PycmaEant2
from replication.nets.linear_genome import GenomeBatch, Program, compile_genome, evaluate_plain
from replication.tasks.base import LinearController
from replication.tasks.servoing import task as servoing


def _einsum_pass(prog: Program, w: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """The earlier implementation: all slots in one array, one einsum per neuron (no recurrence)."""
    L, E = obs.shape[:2]
    v = np.zeros((prog.n_slots, L, E))
    v[:prog.n_inputs] = np.moveaxis(obs, -1, 0)
    v[prog.n_inputs] = 1.0
    for nslot, srcs, wpos, is_out in prog.steps:
        z = np.einsum("sle,ls->le", v[list(srcs)], w[:, list(wpos)])
        v[nslot] = z if is_out else np.tanh(z)
    return np.moveaxis(v[list(prog.outputs)], 0, -1)


def _grown(seed: int, n: int, weights: dict[str, float], max_mutations: int) -> list:
    """(genome, its program, weight rows) of ``n`` seeded grown genomes."""
    rng = np.random.default_rng(seed)
    grown = []
    for _ in range(n):
        g = minimal_genome(10, 3, rng)
        for _ in range(int(rng.integers(0, max_mutations))):
            mutate(g, rng, 10, weights)
        grown.append((g, compile_genome(g, 10), rng.normal(size=(int(rng.integers(1, 6)), len(g)))))
    return grown


def test_source_by_source_pass_matches_the_einsum_pass_bit_for_bit():
    rng = np.random.default_rng(3)
    groups = [(p, w) for _, p, w in _grown(3, 12, dataclasses.asdict(MutationWeights()), 10)]
    tasks = servoing.task_set("train")
    n = sum(len(w) for _, w in groups)
    for obs in (np.broadcast_to(tasks.obs, (n, len(tasks.obs), 10)),
                tasks.obs + rng.normal(scale=0.1, size=(n, len(tasks.obs), 10))):
        out = GenomeBatch(groups).forward_by_source(obs)
        ref, row = [], 0
        for prog, w in groups:
            ref.append(_einsum_pass(prog, w, obs[row:row + len(w)]))
            row += len(w)
        assert out.tobytes() == np.concatenate(ref).tobytes()


def test_matrix_product_pass_matches_the_reference_passes():
    """Grown genomes with every operator (hidden neurons, forward and recurrent jumpers, biases),
    three calls in a row (recurrent values carried), against the source-by-source pass; one
    network per structure also against the plain stack rule of Sec. 3.2."""
    grown = _grown(5, 40, {op: 1.0 for op in OPERATORS}, 25)
    groups = [(p, w) for _, p, w in grown]
    assert any(p.rec for p, _ in groups) and any(p.n_hidden for p, _ in groups)
    tasks = servoing.task_set("train")
    n = sum(len(w) for _, w in groups)
    obs = np.broadcast_to(tasks.obs, (n, len(tasks.obs), 10))
    fast, ref = GenomeBatch(groups), GenomeBatch(groups)
    for _ in range(3):
        out = fast(obs)
        np.testing.assert_allclose(out, ref.forward_by_source(obs), rtol=1e-12, atol=1e-12)
    x = tasks.obs[17]
    for g, prog, w in grown[:10]:
        net = GenomeBatch([(prog, w[:1])])
        net.reset(1, None)
        g = g.copy()
        g.weight = list(w[0])
        np.testing.assert_allclose(net(np.broadcast_to(x, (1, 1, 10)))[0, 0], evaluate_plain(g, x),
                                   rtol=1e-12, atol=1e-12)


def test_fitness_kernel_matches_the_numpy_reference():
    """Random linear controllers, with rows that overflow, touch the object, leave the sensor,
    or carry inf / nan outputs: fitness and terms to 1e-12, failures exactly."""
    rng = np.random.default_rng(6)
    W = rng.normal(scale=0.5, size=(3 * servoing.ROWS_PER_BLOCK + 5, 3, 10))
    W[3, 0, 0], W[40, 2, 5], W[41, 1, 1] = np.inf, np.nan, 1e300  # inf, nan, an overflow
    W[50, 2] *= -40  # moves towards the object (touches)
    W[51, :2] *= 30  # far sideways (markers off the sensor)
    tasks = servoing.task_set("train")
    ev = servoing.evaluate(LinearController(W), None)
    obs = np.broadcast_to(tasks.obs, (len(W), len(tasks.obs), 10))
    ctrl = LinearController(W)
    ctrl.reset(len(tasks.obs), None)
    ref = servoing.score_reference(ctrl(obs), tasks, servoing.PENALTY_MM, servoing.MOVE_SCALE_MM,
                                   servoing.SENSOR_MM)
    np.testing.assert_allclose(ev.fitness, ref[0], rtol=1e-12)
    np.testing.assert_allclose(ev.terms["rms"], ref[1], rtol=1e-12)
    np.testing.assert_allclose(ev.terms["badness"], ref[2], rtol=1e-12, atol=1e-15)
    assert np.array_equal(ev.terms["nonfinite"] > 0, ref[3])
    assert ref[3][[3, 40, 41]].all() and ref[3].sum() == 3
    moves = servoing.MOVE_SCALE_MM * ctrl(obs)[[50, 51]]
    _, off, touched = servoing.task_errors(tasks, moves)
    assert touched[0].any() and (off[1] > 0).any()  # both branches of b(y) are exercised


@pytest.mark.parametrize("method", [Eant2, PycmaEant2])
def test_batched_runs_and_the_pycma_oracle_optimise_the_initial_networks(method):
    """Generation 0 (CMA-ES on 30 minimal networks, 60 runs): the batched runs and the pycma
    oracle both improve the best network well beyond the zero-weight start (F = -0.85 mm) in
    30 rounds."""
    algo = method.create(Setup({}, 10, 3, Path(".")), np.random.default_rng(1))
    best = []
    for _ in range(30):
        best.append(algo.tell(servoing.evaluate(algo.ask(), None, 1).fitness).best)
    assert best[0] < -0.5 and max(best) > -0.2 and algo.s["eant_generation"] == 0


def test_blocked_fitness_equals_scoring_each_individual_alone():
    rng = np.random.default_rng(4)
    W = rng.normal(scale=0.5, size=(2 * servoing.ROWS_PER_BLOCK + 5, 3, 10))
    W[7, 0, 0] = np.inf  # a diverging network in one block
    ev = servoing.evaluate(LinearController(W), None)
    for i in (0, 7, servoing.ROWS_PER_BLOCK, len(W) - 1):
        one = servoing.evaluate(LinearController(W[i:i + 1]), None)
        assert ev.fitness[i] == one.fitness[0]
        assert ev.terms["rms"][i] == one.terms["rms"][0]
        assert ev.terms["badness"][i] == one.terms["badness"][0]


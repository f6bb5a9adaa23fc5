"""The batched EANT2 network pass and the blocked servoing fitness keep the plain formulas' bits."""

from __future__ import annotations

import numpy as np

from replication.algorithms.eant2.algorithm import DEFAULT_MUTATION_WEIGHTS
from replication.algorithms.eant2.mutation import minimal_genome, mutate
from replication.nets.linear_genome import GenomeBatch, Program, compile_genome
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


def test_genome_batch_matches_the_einsum_pass_bit_for_bit():
    rng = np.random.default_rng(3)
    groups = []
    for _ in range(12):
        g = minimal_genome(10, 3, rng)
        for _ in range(int(rng.integers(0, 10))):
            mutate(g, rng, 10, DEFAULT_MUTATION_WEIGHTS)
        groups.append((compile_genome(g, 10), rng.normal(size=(int(rng.integers(1, 6)), len(g)))))
    tasks = servoing.task_set("train")
    n = sum(len(w) for _, w in groups)
    for obs in (np.broadcast_to(tasks.obs, (n, len(tasks.obs), 10)),
                tasks.obs + rng.normal(scale=0.1, size=(n, len(tasks.obs), 10))):
        out = GenomeBatch(groups)(obs)
        ref, row = [], 0
        for prog, w in groups:
            ref.append(_einsum_pass(prog, w, obs[row:row + len(w)]))
            row += len(w)
        assert out.tobytes() == np.concatenate(ref).tobytes()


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

"""eant2_servoing benchmark (printed figures, never a timed test).

``network_1023_tasks_ms`` / ``plain_loop_1023_tasks_ms``: the 41-gene network below, batched /
plain loop; ``network_<n>genes_1023_tasks_ms``: one EANT2 network of the text's sizes (about 17, 41 and 59
genes, Sec. 5.3.2) scored on all 1023 tasks (network pass + fitness), median of repeats;
``..._plain_loop_ms``: the same network and fitness as a plain per-task Python loop (the stack
evaluation of Sec. 3.2 and the projection), in the same run; ``fitness_1023_tasks_us``: the
fitness hot path alone; ``cma_evaluations_per_s``: EANT2 (population 30, 2 CMA-ES runs each)
on the servoing task, network evaluations per wall second, everything included;
``eant2_pycma_share``: the share of an EANT2 round's CPU time spent inside pycma (ask, tell,
stop of every active run), and ``pycma_<n>d_us_per_iteration``: one run's ask + tell + stop at
dimension n with pycma's default population (the per-run cost that bounds EANT2's rate);
``neat_<pop>_evaluations_per_cpu_s`` / ``..._flat_pass_evaluations_per_cpu_s``: NEAT on the
servoing task (the same seeded generations twice, CPU seconds), scored by the shared-input
pass and by the flat-graph pass it replaced (same bits), and their ratio
``neat_<pop>_shared_inputs_speedup``.
"""

from __future__ import annotations

import time
from pathlib import Path
from unittest import mock

import cma
import numpy as np

from replication.algorithms.base import Setup
from replication.algorithms.cmaes import FLAT_STOPS_OFF, QUIET, GeneratorSampler
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.mutation import minimal_genome, mutate
from replication.algorithms.neat.algorithm import Neat
from replication.nets.linear_genome import Genome, GenomeBatch, compile_genome, evaluate_plain, size
from replication.nets.neat_compile import CompiledPopulation
from replication.paths import EXPERIMENTS
from replication.studies.eant2_servoing.baselines import pose_after
from replication.tasks.servoing import task as servoing
from replication.tasks.servoing.data import project


def genome_of_size(target: int, seed: int = 0) -> Genome:
    """A random network grown by EANT2's operators to about ``target`` weights."""
    rng = np.random.default_rng(seed)
    g = minimal_genome(10, 3, rng)
    weights = {"add_connection": 2.0, "add_neuron": 1.0, "add_bias": 0.5}
    while size(g) < target:
        mutate(g, rng, 10, weights)
    g.weight = list(rng.normal(scale=0.3, size=len(g)))
    return g


def _median_ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times) * 1e3)


def plain_fitness(g: Genome, tasks) -> float:
    """Reference pipeline: per task, evaluate the genome and project the moved camera."""
    total = 0.0
    for s, goal, x in zip(tasks.start, tasks.goal, tasks.obs):
        move = servoing.MOVE_SCALE_MM * evaluate_plain(g, x)
        y = project(pose_after(s, move))
        d2 = ((project(goal) - y).reshape(4, 2) ** 2).sum(axis=1)
        total += np.sqrt(d2.mean())
    return -total / len(tasks.start)


def run(quick: bool = False) -> dict[str, float]:
    tasks = servoing.task_set("train")
    out: dict[str, float] = {}
    reps = 20 if quick else 100
    for target in (17, 41, 59):
        g = genome_of_size(target)
        net = GenomeBatch([(compile_genome(g, 10), np.array([g.weight]))])
        out[f"network_{size(g)}genes_1023_tasks_ms"] = _median_ms(
            lambda: servoing.evaluate(net, None, 1), reps)  # noqa: B023  (called here)
        out[f"network_{size(g)}genes_plain_loop_ms"] = _median_ms(
            lambda: plain_fitness(g, tasks), 1 if quick else 3)  # noqa: B023  (called here)
    k41 = next(k for k in out if k.startswith("network_4") and k.endswith("_1023_tasks_ms"))
    out["network_1023_tasks_ms"] = out[k41]  # the text's generation-5 size (41 genes)
    out["plain_loop_1023_tasks_ms"] = out[k41.replace("_1023_tasks_ms", "_plain_loop_ms")]
    moves = np.random.default_rng(0).normal(scale=50, size=(1, 1023, 3))
    out["fitness_1023_tasks_us"] = _median_ms(lambda: servoing.task_fitness(tasks, moves), reps) * 1e3
    out.update(rates(quick))
    out["eant2_pycma_share"] = eant2_pycma_share(4 if quick else 20)
    for dim in (15, 30, 41):
        out[f"pycma_{dim}d_us_per_iteration"] = pycma_us_per_iteration(dim, 50 if quick else 200)
    for pop in (30, 150):
        gens = (20 if quick else 100) * 30 // pop
        fast = neat_evaluations_per_cpu_s(pop, gens, flat=False)
        flat = neat_evaluations_per_cpu_s(pop, gens, flat=True)
        out[f"neat_{pop}_evaluations_per_cpu_s"] = fast
        out[f"neat_{pop}_flat_pass_evaluations_per_cpu_s"] = flat
        out[f"neat_{pop}_shared_inputs_speedup"] = fast / flat
    return out


def cma_evaluations_per_s(quick: bool = False) -> float:
    """Network evaluations per second of the EANT2 loop (ask, evaluate on the 1023 training
    tasks, tell) from a fresh population."""
    algo = Eant2.create(Setup({}, 10, 3, Path(".")), np.random.default_rng(0))
    n, t = 0, time.perf_counter()
    for _ in range(10 if quick else 40):
        c = algo.ask()
        algo.tell(servoing.evaluate(c, None, 1).fitness)
        n += c.n_individuals
    return n / (time.perf_counter() - t)


def rates(quick: bool = False) -> dict[str, float]:
    """The rates of the study's work units (``costs.UNITS``): the EANT2 loop, and the first
    generations of a quick-scale ``neat_sparse_150`` trial."""
    from replication.costs import trial_rate

    return {"cma_evaluations_per_s": cma_evaluations_per_s(quick),
            "neat_evaluations_per_s":
            trial_rate("eant2_servoing", "neat_sparse_150", 2 if quick else 5)["evaluations_per_s"]}


def eant2_pycma_share(rounds: int) -> float:
    """CPU share of pycma's ask / tell / stop in ``rounds`` EANT2 rounds of generation 0 (after
    the first round, which also builds the 60 CMA-ES objects)."""
    algo = Eant2.create(Setup({}, 10, 3, Path(".")), np.random.default_rng(0))
    algo.tell(servoing.evaluate(algo.ask(), None, 1).fitness)
    inside = [0.0]

    def timed(fn):
        def call(*args, **kwargs):
            t = time.process_time()
            try:
                return fn(*args, **kwargs)
            finally:
                inside[0] += time.process_time() - t
        return call

    es = cma.CMAEvolutionStrategy
    with mock.patch.object(es, "ask", timed(es.ask)), mock.patch.object(es, "tell", timed(es.tell)), \
            mock.patch.object(es, "stop", timed(es.stop)):
        t = time.process_time()
        for _ in range(rounds):
            c = algo.ask()
            algo.tell(servoing.evaluate(c, None, 1).fitness)
        total = time.process_time() - t
    return inside[0] / total


def pycma_us_per_iteration(dim: int, iterations: int) -> float:
    """One pycma run's ask + tell + stop at ``dim`` (EANT2's options), CPU microseconds."""
    opts = {"seed": np.nan, "randn": GeneratorSampler(np.random.default_rng(0)),
            "maxiter": 10 * iterations, **FLAT_STOPS_OFF, **QUIET, "CMA_stds": [1.0] * dim}
    es = cma.CMAEvolutionStrategy([0.0] * dim, 0.5, opts)
    t = time.process_time()
    for _ in range(iterations):
        X = es.ask()
        es.tell(X, [float(np.dot(x, x)) for x in X])
        es.stop()
    return (time.process_time() - t) / iterations * 1e6


class FlatPass:
    """A compiled NEAT population scored by the flat-graph pass (the reference path)."""

    def __init__(self, net: CompiledPopulation) -> None:
        self.net, self.n_individuals = net, net.n_individuals

    def reset(self, n_episodes: int, rng: np.random.Generator | None) -> None:
        self.net.reset(n_episodes, rng)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.net.forward_flat(obs)


def neat_evaluations_per_cpu_s(pop: int, generations: int, flat: bool) -> float:
    """NEAT (the study's INI, population ``pop``) on servoing: evaluations per CPU second."""
    params = {"ini": "neat-servoing.ini", "overrides": {"NEAT": {"pop_size": pop}}}
    folder = EXPERIMENTS / "eant2_servoing"
    algo = Neat.create(Setup(params, servoing.N_OBS, servoing.N_OUT, folder), np.random.default_rng(0))
    n, t = 0, time.process_time()
    for _ in range(generations):
        net = algo.ask()
        ev = servoing.evaluate(FlatPass(net) if flat else net, None, 1, move_scale=300.0)
        algo.tell(ev.fitness)
        n += net.n_individuals
    return n / (time.process_time() - t)


if __name__ == "__main__":
    for k, v in run().items():
        print(f"{k}  {v:.4g}")

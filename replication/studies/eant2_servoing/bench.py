"""eant2_servoing benchmark (printed figures, never a timed test).

``network_1023_tasks_ms`` / ``plain_loop_1023_tasks_ms``: the 41-gene network below, batched /
plain loop; ``network_<n>genes_1023_tasks_ms``: one EANT2 network of the text's sizes (about 17, 41 and 59
genes, Sec. 5.3.2) scored on all 1023 tasks (network pass + fitness), median of repeats;
``..._plain_loop_ms``: the same network and fitness as a plain per-task Python loop (the stack
evaluation of Sec. 3.2 and the projection), in the same run; ``fitness_1023_tasks_us``: the
fitness hot path alone; ``cma_evaluations_per_s``: EANT2 (population 30, 2 CMA-ES runs each)
on the servoing task, network evaluations per wall second, everything included.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from replication.algorithms.base import Setup
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.mutation import minimal_genome, mutate
from replication.nets.linear_genome import Genome, GenomeBatch, compile_genome, evaluate_plain, size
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


if __name__ == "__main__":
    for k, v in run().items():
        print(f"{k}  {v:.4g}")

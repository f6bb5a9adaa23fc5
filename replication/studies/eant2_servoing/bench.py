"""eant2_servoing benchmark (printed figures, never a timed test).

``network_1023_tasks_ms`` / ``plain_loop_1023_tasks_ms``: the 41-gene network below, batched /
plain loop; ``network_<n>genes_1023_tasks_ms``: one EANT2 network of the text's sizes (about 17, 41 and 59
genes, Sec. 5.3.2) scored on all 1023 tasks (network pass + fitness), median of repeats;
``..._plain_loop_ms``: the same network and fitness as a plain per-task Python loop (the stack
evaluation of Sec. 3.2 and the projection), in the same run; ``fitness_1023_tasks_us``: the
fitness hot path alone; ``cma_evaluations_per_s``: EANT2 on the servoing task, network
evaluations per wall second, everything included, in rounds of 60 new individuals (120 CMA-ES
runs) each aged and mutated ``GROWN_GENERATIONS`` times: about 6 neurons and 35 weights, near
the new individuals of the long run's generation 9 (6.2 neurons, 30.5 weights; selection keeps
neurons, so plain mutation needs more rounds to grow them), where most of a long budget goes;
``cma_evaluations_generation0_per_s`` the same from the 30 minimal networks;
``batched_rounds_speedup``: EANT2 rounds of generation 0 (60 CMA-ES runs), evaluations per CPU
second of the default path (``BatchRuns``, the matrix-product network pass, the compiled fitness)
over the path it replaced, run in the same process just before (one pycma object per run, the
source-by-source pass, the numpy fitness ``score_reference``), both also printed
(``..._evaluations_per_cpu_s``), and ``batched_rounds_grown_speedup`` the same on the grown
networks of ``cma_evaluations_per_s``; ``eant2_pycma_share``: on that reference path, the share of a
round's CPU time spent inside pycma (ask, tell, stop of every active run), and
``pycma_<n>d_us_per_iteration``: one run's ask + tell + stop at dimension n with pycma's default
population; ``batch_cmaes_<n>d_us_per_run_iteration``: the same for one of 60 runs in a
``BatchCmaes``;
``neat_<pop>_evaluations_per_cpu_s`` / ``..._flat_pass_...`` / ``..._numpy_pass_...``: NEAT on
the servoing task (the same seeded generations three times, CPU seconds of the whole loop),
scored by the compiled shared-input pass, by the flat-graph pass and by the numpy shared-input
pass (all three the same bits, checked), their ratios ``neat_<pop>_shared_inputs_speedup``
(compiled over flat) and ``neat_<pop>_compiled_pass_speedup`` (compiled over numpy: this
change's gain), and ``neat_<pop>_tell_share``, the share of the loop in neat-python's
reproduction and speciation, the floor no pass can lower.
"""

from __future__ import annotations

import contextlib
import dataclasses
import time
from collections.abc import Callable
from pathlib import Path
from unittest import mock

import cma
import numpy as np

from replication.algorithms.base import Setup
from replication.algorithms.batch_cmaes import BatchCmaes
from replication.algorithms.cmaes import FLAT_STOPS_OFF, QUIET, GeneratorSampler
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.mutation import MutationWeights, minimal_genome, mutate
from replication.algorithms.neat.algorithm import Neat
from replication.algorithms.pycma_oracle import PycmaEant2
from replication.nets import neat_compile
from replication.nets.linear_genome import Genome, GenomeBatch, compile_genome, evaluate_plain, size
from replication.nets.neat_forward import forward_shared_reference
from replication.paths import EXPERIMENTS
from replication.protocols import BatchController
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
    ref = rounds_per_cpu_s(10 if quick else 40, reference=True)
    new = rounds_per_cpu_s(10 if quick else 40, reference=False)
    out["reference_rounds_evaluations_per_cpu_s"] = ref
    out["batched_rounds_evaluations_per_cpu_s"] = new
    out["batched_rounds_speedup"] = new / ref
    rounds = 5 if quick else 20
    out["batched_rounds_grown_speedup"] = (
        rounds_per_cpu_s(rounds, False, GROWN_GENERATIONS) / rounds_per_cpu_s(rounds, True, GROWN_GENERATIONS))
    out["eant2_pycma_share"] = eant2_pycma_share(4 if quick else 20)
    for dim in (15, 30, 41):
        out[f"pycma_{dim}d_us_per_iteration"] = pycma_us_per_iteration(dim, 50 if quick else 200)
        out[f"batch_cmaes_{dim}d_us_per_run_iteration"] = batch_cmaes_us_per_run_iteration(
            dim, 60, 20 if quick else 100)
    for pop in (30, 150):
        gens = (20 if quick else 100) * 30 // pop
        fast, tell_share, bits = neat_evaluations_per_cpu_s(pop, gens)
        flat, _, flat_bits = neat_evaluations_per_cpu_s(pop, gens, flat=True)
        before, _, before_bits = neat_evaluations_per_cpu_s(pop, gens, numpy_pass=True)
        if not bits == flat_bits == before_bits:
            raise AssertionError(f"NEAT {pop}: the passes scored different bits")
        out[f"neat_{pop}_evaluations_per_cpu_s"] = fast
        out[f"neat_{pop}_flat_pass_evaluations_per_cpu_s"] = flat
        out[f"neat_{pop}_numpy_pass_evaluations_per_cpu_s"] = before
        out[f"neat_{pop}_shared_inputs_speedup"] = fast / flat
        out[f"neat_{pop}_compiled_pass_speedup"] = fast / before
        out[f"neat_{pop}_tell_share"] = tell_share
    return out


GROWN_GENERATIONS = 15  # new individuals of about 6 neurons and 35 weights (see the docstring)


def grown_eant2(generations: int = GROWN_GENERATIONS, children: int = 60, seed: int = 0,
                method: type[Eant2] = Eant2) -> Eant2:
    """EANT2 (``method``: the batched runs, or the pycma oracle) whose pending individuals are ``children`` minimal networks each aged
    and mutated once per structural generation, ``generations`` times (EANT2's default
    operators); ``generations`` 0: the fresh population of 30 minimal networks."""
    rng = np.random.default_rng(seed)
    algo = method.create(Setup({}, 10, 3, Path(".")), rng)
    if generations == 0:
        return algo
    pending = []
    for _ in range(children):
        g = minimal_genome(10, 3, rng)
        for _ in range(generations):
            g.age = [a + 1 for a in g.age]
            mutate(g, rng, 10, dataclasses.asdict(MutationWeights()))
        pending.append(g.to_dict())
    algo.s["pending"], algo.s["pending_fit"] = pending, [None] * children
    return algo


def cma_evaluations_per_s(quick: bool = False, generations: int = GROWN_GENERATIONS) -> float:
    """Network evaluations per CPU second of the EANT2 loop (ask, evaluate on the 1023 training
    tasks, tell) on :func:`grown_eant2` (``generations`` 0: the fresh population); CPU time,
    as every rate of the cost table, so a busy machine does not read as a slow one."""
    algo = grown_eant2(generations)
    algo.tell(servoing.evaluate(algo.ask(), None, 1).fitness)  # builds the runs
    n, t = 0, time.process_time()
    for _ in range(10 if quick else 40):
        c = algo.ask()
        algo.tell(servoing.evaluate(c, None, 1).fitness)
        n += c.n_individuals
    return n / (time.process_time() - t)


def rates(quick: bool = False) -> dict[str, float]:
    """The rates of the study's work units (``experiments/<study>/units.csv``): the EANT2 loop, and the first
    generations of a quick-scale ``neat_sparse_30`` trial (the costlier NEAT population per
    evaluation: neat-python reproduces once per generation) and of a ``cmaes_linear`` one."""
    from replication.costs import trial_rate

    return {"cma_evaluations_per_s": cma_evaluations_per_s(quick),
            "cma_evaluations_generation0_per_s": cma_evaluations_per_s(quick, generations=0),
            "neat_evaluations_per_s":
            trial_rate("eant2_servoing", "neat_sparse_30", 300 if quick else 3000)["evaluations_per_s"],
            "cmaes_linear_evaluations_per_s":
            trial_rate("eant2_servoing", "cmaes_linear", 50 if quick else 500)["evaluations_per_s"]}


class OtherPass:
    """A batched controller scored by another pass of the same networks (a reference path)."""

    def __init__(self, net: BatchController, forward: Callable[[np.ndarray], np.ndarray]) -> None:
        self.net, self.forward, self.n_individuals = net, forward, net.n_individuals

    def reset(self, n_episodes: int, rng: np.random.Generator | None) -> None:
        self.net.reset(n_episodes, rng)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.forward(obs)


def reference_fitness(net: GenomeBatch) -> np.ndarray:
    """EANT2's networks scored as before the speed-up: the source-by-source pass, then the
    numpy fitness (``servoing.score_reference``)."""
    tasks = servoing.task_set("train")
    obs = np.broadcast_to(tasks.obs, (net.n_individuals, len(tasks.obs), servoing.N_OBS))
    net.reset(len(tasks.obs), None)
    return servoing.score_reference(net.forward_by_source(obs), tasks, servoing.PENALTY_MM,
                                    servoing.MOVE_SCALE_MM, servoing.SENSOR_MM)[0]


def rounds_per_cpu_s(rounds: int, reference: bool, generations: int = 0) -> float:
    """Evaluations per CPU second of EANT2 rounds after the first (of generation 0, or on
    :func:`grown_eant2` networks): the default path, or (``reference``) pycma per run with
    ``reference_fitness``."""
    algo = grown_eant2(generations, method=PycmaEant2 if reference else Eant2)
    algo.tell(servoing.evaluate(algo.ask(), None, 1).fitness)
    n, t = 0, time.process_time()
    for _ in range(rounds):
        net = algo.ask()
        algo.tell(reference_fitness(net) if reference
                  else servoing.evaluate(net, None, 1).fitness)
        n += net.n_individuals
    return n / (time.process_time() - t)


def batch_cmaes_us_per_run_iteration(dim: int, runs: int, iterations: int) -> float:
    """One of ``runs`` runs' share of a ``BatchCmaes`` ask + tell + stop at ``dim``, CPU us."""
    rng = np.random.default_rng(0)
    es = BatchCmaes(np.zeros((runs, dim)), 0.5, min_std=5e-5, max_iterations=10 * iterations)
    t = time.process_time()
    for _ in range(iterations):
        X = es.ask(rng)
        es.tell((X ** 2).sum(axis=2))
        es.stop()
    return (time.process_time() - t) / iterations / runs * 1e6


def eant2_pycma_share(rounds: int) -> float:
    """CPU share of pycma's ask / tell / stop in ``rounds`` EANT2 rounds of generation 0 on the
    reference path (after the first round, which also builds the 60 CMA-ES objects)."""
    algo = PycmaEant2.create(Setup({}, 10, 3, Path(".")), np.random.default_rng(0))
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
            algo.tell(reference_fitness(algo.ask()))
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


def neat_evaluations_per_cpu_s(pop: int, generations: int, flat: bool = False,
                               numpy_pass: bool = False) -> tuple[float, float, bytes]:
    """NEAT (the study's INI, population ``pop``) on servoing: evaluations per CPU second of the
    whole loop (ask, evaluate, tell), the share of it in ``tell`` (neat-python's reproduction
    and speciation) and the bytes of every generation's fitness. ``flat``: scored by the
    flat-graph pass; ``numpy_pass``: by the numpy shared-input pass the compiled one replaced
    (``neat_forward.forward_shared_reference``); both give the same bits."""
    params = {"ini": "neat-servoing.ini", "overrides": {"NEAT": {"pop_size": pop}}}
    folder = EXPERIMENTS / "eant2_servoing"
    algo = Neat.create(Setup(params, servoing.N_OBS, servoing.N_OUT, folder), np.random.default_rng(0))
    patch = (mock.patch.object(neat_compile, "forward_shared", forward_shared_reference)
             if numpy_pass else contextlib.nullcontext())
    n, told, fits, t = 0, 0.0, [], time.process_time()
    with patch:
        for _ in range(generations):
            net = algo.ask()
            ev = servoing.evaluate(OtherPass(net, net.forward_flat) if flat else net, None, 1,
                                  move_scale=300.0)
            t_tell = time.process_time()
            algo.tell(ev.fitness)
            told += time.process_time() - t_tell
            n += net.n_individuals
            fits.append(ev.fitness.tobytes())
    total = time.process_time() - t
    return n / total, told / total, b"".join(fits)


if __name__ == "__main__":
    for k, v in run().items():
        print(f"{k}  {v:.4g}")

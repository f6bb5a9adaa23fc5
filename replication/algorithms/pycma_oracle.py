"""EANT2's CMA-ES runs on pycma: the oracle its one engine, ``eant2/runs.BatchRuns``, is held to.

EANT2's runs are :mod:`replication.algorithms.batch_cmaes` (Hansen's reference update,
purecma's, over a run axis: hundreds of small runs in lockstep, which no library batches).
pycma (Hansen et al., ``cma`` 4) behind the same protocol, one object per run, is kept here as
what the tests and the benchmark compare it with: pycma's own update (its defaults: active CMA
with negative weights), its samples drawn from the trial's Generator through the ``cmaes``
method's :class:`~replication.algorithms.cmaes.GeneratorSampler`, so a run is seeded and
pickles as any other. No config selects it. (The ``cmaes`` method itself, one ES per trial,
is pycma: the library doing what it does.)
"""

from __future__ import annotations

import cma
import numpy as np

from replication.algorithms.cmaes import FLAT_STOPS_OFF, QUIET, GeneratorSampler
from replication.algorithms.eant2.algorithm import Eant2
from replication.algorithms.eant2.runs import RunStart


class MaxStdBelow:
    """pycma termination callback: the largest standard deviation is below ``threshold``."""

    def __init__(self, threshold: float) -> None:
        self.threshold = threshold

    def __call__(self, es: cma.CMAEvolutionStrategy) -> bool:
        return bool(np.max(es.stds) < self.threshold)


class PycmaRuns:
    """EANT2's runs as one pycma ``CMAEvolutionStrategy`` each (``eant2.runs.CmaRuns``): about
    1 ms of Python per run and iteration, the benchmark's reference path."""

    def __init__(self, starts: list[RunStart], sigma0: float, popsize: int | None,
                 min_std: float, max_iterations: int, rng: np.random.Generator) -> None:
        opts = {"seed": np.nan, "randn": GeneratorSampler(rng), "maxiter": max_iterations,
                "termination_callback": MaxStdBelow(min_std), **FLAT_STOPS_OFF, **QUIET}
        if popsize is not None:
            opts["popsize"] = popsize
        self.es: dict[int, cma.CMAEvolutionStrategy] = {
            r: cma.CMAEvolutionStrategy(s.x0.tolist(), sigma0, {**opts, "CMA_stds": s.stds.tolist()})
            for r, s in enumerate(starts)}
        self._asked: dict[int, np.ndarray] = {}

    def ask(self, rng: np.random.Generator) -> list[tuple[int, np.ndarray]]:
        self._asked = {r: np.array(es.ask()) for r, es in self.es.items()}  # draws via the sampler
        return list(self._asked.items())

    def tell(self, fitness: dict[int, np.ndarray]) -> list[int]:
        done = []
        for r, X in self._asked.items():
            es = self.es[r]
            es.tell(list(X), (-fitness[r]).tolist())
            if es.stop():
                done.append(r)
                del self.es[r]  # a finished run keeps nothing (lighter checkpoints)
        self._asked = {}
        return done


class PycmaEant2(Eant2):
    """EANT2 with :class:`PycmaRuns` (pycma's update, one object per run): the reference the
    tests and the benchmark hold the batched runs against; not in the method registry."""

    runs_engine = PycmaRuns

"""The CMA-ES runs of one EANT2 generation (structural exploitation), behind one protocol.

Each new individual gets ``cma_runs`` runs started at its weights with per-gene steps. Two
engines implement :class:`CmaRuns`:

* :class:`BatchRuns` (the default, ``cma_engine: batched``): the runs of one dimension are one
  :class:`~replication.algorithms.batch_cmaes.BatchCmaes`, i.e. Hansen's reference update
  (purecma's) over a run axis, its samples drawn from the EANT2 Generator;
* :class:`PycmaRuns` (``cma_engine: pycma``): one ``cma.CMAEvolutionStrategy`` per run
  (pycma 4's defaults, active CMA with negative weights), its samples drawn through the
  CMA-ES baseline's ``GeneratorSampler`` from the same Generator; about 1 ms of Python per run
  and iteration, kept for comparison (the benchmark's reference path).

Both stop a run at a largest standard deviation below ``min_std`` or after ``max_iterations``
iterations, with the flat-fitness stops off (module docstring of ``eant2.algorithm``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import cma
import numpy as np

from replication.algorithms.batch_cmaes import BatchCmaes
from replication.algorithms.cmaes import FLAT_STOPS_OFF, QUIET, GeneratorSampler


@dataclass(frozen=True)
class RunStart:
    """Where one run starts: the free weights ``x0`` and their initial steps ``stds``."""

    x0: np.ndarray
    stds: np.ndarray


class CmaRuns(Protocol):
    """The active runs of a generation: samples out, fitness (maximised) in."""

    def ask(self, rng: np.random.Generator) -> list[tuple[int, np.ndarray]]:
        """(run index, samples (lambda, N)) of every active run, in run order."""
        ...

    def tell(self, fitness: dict[int, np.ndarray]) -> list[int]:
        """Update every asked run from its samples' fitness; the runs that finished."""
        ...


class BatchRuns:
    """The runs grouped by dimension, each group one :class:`BatchCmaes` (module docstring)."""

    def __init__(self, starts: list[RunStart], sigma0: float, popsize: int | None,
                 min_std: float, max_iterations: int) -> None:
        by_dim: dict[int, list[int]] = {}
        for r, s in enumerate(starts):
            by_dim.setdefault(len(s.x0), []).append(r)
        self.groups: list[tuple[np.ndarray, BatchCmaes]] = [
            (np.array(rows), BatchCmaes(np.stack([starts[r].x0 for r in rows]), sigma0,
                                        scales=np.stack([starts[r].stds for r in rows]),
                                        popsize=popsize, min_std=min_std,
                                        max_iterations=max_iterations))
            for _, rows in sorted(by_dim.items())]

    def ask(self, rng: np.random.Generator) -> list[tuple[int, np.ndarray]]:
        asked = [(int(r), x) for rows, es in self.groups for r, x in zip(rows, es.ask(rng))]
        return sorted(asked, key=lambda item: item[0])

    def tell(self, fitness: dict[int, np.ndarray]) -> list[int]:
        done, groups = [], []
        for rows, es in self.groups:
            es.tell(-np.stack([fitness[int(r)] for r in rows]))  # CMA-ES minimises
            stop = es.stop()
            done += rows[stop].tolist()
            if not stop.all():
                groups.append((rows[~stop], es.take(~stop) if stop.any() else es))
        self.groups = groups
        return done


class MaxStdBelow:
    """pycma termination callback: the largest standard deviation is below ``threshold``."""

    def __init__(self, threshold: float) -> None:
        self.threshold = threshold

    def __call__(self, es: cma.CMAEvolutionStrategy) -> bool:
        return bool(np.max(es.stds) < self.threshold)


class PycmaRuns:
    """One pycma ``CMAEvolutionStrategy`` per run (module docstring)."""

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

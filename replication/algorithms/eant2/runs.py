"""The CMA-ES runs of one EANT2 generation (structural exploitation), behind one protocol.

Each new individual gets ``cma_runs`` runs started at its weights with per-gene steps.
:class:`BatchRuns` is the one engine trials run: the runs of one dimension are one
:class:`~replication.algorithms.batch_cmaes.BatchCmaes`, i.e. Hansen's reference update
(purecma's) over a run axis, its samples drawn from the EANT2 Generator. The same protocol on
pycma, one ``cma.CMAEvolutionStrategy`` per run (``algorithms/pycma_oracle.PycmaRuns``), is the
oracle the tests and the benchmark compare it with; no config selects it.

A run stops at a largest standard deviation below ``min_std`` or after ``max_iterations``
iterations, with the flat-fitness stops off (module docstring of ``eant2.algorithm``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from replication.algorithms.batch_cmaes import BatchCmaes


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


class CmaRunsFactory(Protocol):
    """How EANT2 starts a generation's runs (``Eant2.runs_engine``): the starts, the CMA-ES
    settings and the EANT2 Generator (an engine that samples through it may keep it)."""

    def __call__(self, starts: list[RunStart], sigma0: float, popsize: int | None,
                 min_std: float, max_iterations: int, rng: np.random.Generator) -> CmaRuns:
        ...


class BatchRuns:
    """The runs grouped by dimension, each group one :class:`BatchCmaes` (module docstring)."""

    def __init__(self, starts: list[RunStart], sigma0: float, popsize: int | None,
                 min_std: float, max_iterations: int, rng: np.random.Generator | None = None) -> None:
        """``rng`` is not kept: each ``ask`` is handed the EANT2 Generator."""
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

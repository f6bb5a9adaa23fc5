"""CMA-ES (Hansen & Ostermeier 2001, Evol. Comput. 9(2); Hansen 2016, "The CMA Evolution
Strategy: A Tutorial", arXiv:1604.00772) on the weights of a fixed network.

A baseline beyond the sources: the weights of a linear map or of a one-hidden-layer tanh
network (``replication/nets/fixed.py``) are one real vector, tuned by ask/tell. The update is
the package's one CMA-ES path, :class:`~replication.algorithms.batch_cmaes.BatchCmaes` with one
run (Hansen's reference update, purecma's, checked against purecma in
``tests/test_batch_cmaes.py``), the one EANT2's runs use; pycma is the tests' oracle
(``algorithms/pycma_oracle.py``). One generation is one CMA-ES iteration (``popsize``
networks, by default purecma's and pycma's ``4 + int(3 ln N)``). CMA-ES minimises, so it is
told ``-fitness``.

Randomness: every sample is drawn from the trial's Generator, held in the state with the ES's
arrays, so a checkpoint resumes bit for bit. There is no stop for flat or stagnating fitness:
an episodic fitness such as CartPole's is flat at the start, and the trial's budget decides when
to stop; only an ill-conditioned covariance (condition number above 1e14, or not positive
definite) or a collapsed step size (every standard deviation below ``MIN_STD``) end a run early
(``finished``).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from replication.algorithms.base import GenerationStats, Setup, check_fitness
from replication.algorithms.batch_cmaes import BatchCmaes, Parameters
from replication.algorithms.params import DeclaredParams, param
from replication.nets.fixed import OUTPUT_ACTIVATIONS, FixedNetworks, n_connections, n_params

MIN_STD = 1e-12  # a collapsed step size: no coordinate moves any more


@dataclass(frozen=True)
class CmaEsParams:
    """CMA-ES's parameters: type, default and bounds, declared once."""

    hidden: int = param(0, 0, 10000)
    sigma0: float = param(0.5, 0.0, open_lo=True)
    popsize: int | None = param(None, 2, 100000)  # None: 4 + int(3 ln N)
    init: str = param("zeros", choices=("zeros", "normal"))
    output_activation: str = param("identity", choices=tuple(OUTPUT_ACTIVATIONS))
    fitness_threshold: float | None = param(None)  # solved once the best reaches it


class CmaEs(DeclaredParams):
    """CMA-ES on a fixed network's weights (see the module docstring)."""

    name = "cmaes"
    Params = CmaEsParams

    def __init__(self, setup: Setup, state: dict) -> None:
        self.setup = setup
        self.p = self.resolved(setup.params)
        self.s = state  # es (BatchCmaes, one run), rng, generation, best (fitness, weights)
        self.rng: np.random.Generator = state["rng"]
        self._asked: np.ndarray | None = None

    def _networks(self, x: np.ndarray) -> FixedNetworks:
        return FixedNetworks(x, self.setup.n_inputs, self.p.hidden, self.setup.n_outputs,
                             self.p.output_activation)

    @classmethod
    def _dimension(cls, setup: Setup) -> int:
        return n_params(setup.n_inputs, cls.resolved(setup.params).hidden, setup.n_outputs)

    @classmethod
    def individuals(cls, setup: Setup) -> int:
        """``popsize``, else the default ``4 + int(3 ln N)`` for N weights."""
        return Parameters.of(cls._dimension(setup), cls.resolved(setup.params).popsize).lam

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> CmaEs:
        """x0 = zeros (or N(0, 1) weights from ``rng``), step size ``sigma0``."""
        p = cls.resolved(setup.params)
        dim = cls._dimension(setup)
        x0 = np.zeros(dim) if p.init == "zeros" else rng.standard_normal(dim)
        es = BatchCmaes(x0[None, :], p.sigma0, popsize=p.popsize, min_std=MIN_STD)
        return cls(setup, {"es": es, "rng": rng, "generation": 0, "best": None})

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> CmaEs:
        """The ES's arrays and the Generator continue bit for bit."""
        return cls(setup, copy.deepcopy(state))

    def state_dict(self) -> dict:
        return self.s

    @property
    def generation(self) -> int:  # type: ignore[override]
        return self.s["generation"]

    def ask(self) -> FixedNetworks:
        """``popsize`` weight vectors sampled from the ES, as one batch of networks."""
        self._asked = self.s["es"].ask(self.rng)[0]
        return self._networks(self._asked)

    def tell(self, fitness: np.ndarray) -> GenerationStats:
        """The CMA-ES update with ``-fitness``; the best network ever seen is kept."""
        if self._asked is None:
            raise RuntimeError("tell() without ask()")
        fit = check_fitness(fitness, len(self._asked))
        self.s["es"].tell(-fit[None, :])
        b = int(np.argmax(fit))
        if self.s["best"] is None or fit[b] > self.s["best"][0]:
            self.s["best"] = (float(fit[b]), self._asked[b].copy())
        self._asked = None
        self.s["generation"] += 1
        thr = self.p.fitness_threshold
        size = self._size()
        return GenerationStats(best=float(fit[b]), mean=float(fit.mean()), std=float(fit.std()),
                               best_nodes=size[0], best_connections=size[1],
                               solved=thr is not None and fit[b] >= thr)

    def _size(self) -> tuple[int, int]:
        n_in, h, n_out = self.setup.n_inputs, self.p.hidden, self.setup.n_outputs
        return h + n_out, n_connections(n_in, h, n_out)

    @property
    def finished(self) -> bool:
        """An ill-conditioned covariance or a collapsed step size (module docstring)."""
        return bool(self.s["es"].stop()[0])

    def champion_controller(self) -> FixedNetworks:
        """The best weight vector seen so far."""
        return self._networks(self.s["best"][1][None, :])

    def champion(self) -> dict:
        """Fitness, size and the weight vector."""
        nodes, conns = self._size()
        best = self.s["best"]
        return {"fitness": best[0], "nodes": nodes, "connections": conns,
                "weights": [float(w) for w in best[1]], "hidden": self.p.hidden,
                "output_activation": self.p.output_activation}

    def summary(self) -> dict:
        """Whether the ES stopped early (``finished``) and its final step size."""
        es = self.s["es"]
        return {"stopped_early": self.finished, "sigma": float(es.sigma[0]),
                "covariance_condition": float(es.eigenvalues[0].max() / es.eigenvalues[0].min())}

"""CMA-ES (Hansen & Ostermeier 2001, Evol. Comput. 9(2); Hansen 2016, "The CMA Evolution
Strategy: A Tutorial", arXiv:1604.00772) on the weights of a fixed network, through pycma.

A baseline beyond the sources: the weights of a linear map or of a one-hidden-layer tanh
network (``replication/nets/fixed.py``) are one real vector, and pycma's ask/tell tunes it.
One generation is one CMA-ES iteration (``popsize`` networks). pycma minimises, so it is told
``-fitness``.

Randomness: pycma draws from numpy's global RNG unless given a sampler. Here ``'seed': nan``
(pycma seeds nothing) and ``'randn'`` is a :class:`GeneratorSampler` holding the trial's
Generator, a class (not a lambda) so the whole ES pickles into a checkpoint and resumes bit for
bit. pycma's stopping rules for flat or stagnating fitness (``tolfun``, ``tolflatfitness``, ...)
are switched off: an episodic fitness such as CartPole's is flat at the start, and the trial's
budget decides when to stop; only the conditioning of the covariance (pycma's
``tolconditioncov``) or a collapsed step size end a run early (``finished``).
"""

from __future__ import annotations

import math
import pickle
from dataclasses import dataclass

import cma
import numpy as np

from replication.algorithms.base import GenerationStats, Setup, check_fitness
from replication.algorithms.params import DeclaredParams, param
from replication.nets.fixed import OUTPUT_ACTIVATIONS, FixedNetworks, n_connections, n_params

FLAT_STOPS_OFF = {"tolfun": 0, "tolfunhist": 0, "tolx": 0, "tolflatfitness": math.inf,
                  "tolstagnation": math.inf, "tolfunrel": 0}
QUIET = {"verbose": -9, "verb_log": 0, "verb_disp": 0}


@dataclass(frozen=True)
class CmaEsParams:
    """CMA-ES's parameters: type, default and bounds, declared once."""

    hidden: int = param(0, 0, 10000)
    sigma0: float = param(0.5, 0.0, open_lo=True)
    popsize: int | None = param(None, 2, 100000)  # None: pycma's 4 + int(3 ln N)
    init: str = param("zeros", choices=("zeros", "normal"))
    output_activation: str = param("identity", choices=tuple(OUTPUT_ACTIVATIONS))
    fitness_threshold: float | None = param(None)  # solved once the best reaches it


class GeneratorSampler:
    """pycma's ``randn(lam, N)`` drawn from a numpy Generator (picklable)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CmaEs(DeclaredParams):
    """pycma's CMA-ES on a fixed network's weights (see the module docstring)."""

    name = "cmaes"
    Params = CmaEsParams

    def __init__(self, setup: Setup, es: cma.CMAEvolutionStrategy, generation: int = 0,
                 best: tuple[float, np.ndarray] | None = None) -> None:
        self.setup = setup
        self.p = self.resolved(setup.params)
        self.es, self.generation, self.best = es, generation, best
        self._asked: list[np.ndarray] | None = None

    def _networks(self, x: np.ndarray) -> FixedNetworks:
        return FixedNetworks(x, self.setup.n_inputs, self.p.hidden, self.setup.n_outputs,
                             self.p.output_activation)

    @classmethod
    def individuals(cls, setup: Setup) -> int:
        """``popsize``, else pycma's default ``4 + int(3 ln N)`` for N weights."""
        p = cls.resolved(setup.params)
        if p.popsize is not None:
            return int(p.popsize)
        return 4 + int(3 * math.log(n_params(setup.n_inputs, p.hidden, setup.n_outputs)))

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> CmaEs:
        """x0 = zeros (or N(0, 1) weights from ``rng``), step size ``sigma0``."""
        p = cls.resolved(setup.params)
        dim = n_params(setup.n_inputs, p.hidden, setup.n_outputs)
        x0 = np.zeros(dim) if p.init == "zeros" else rng.standard_normal(dim)
        opts = {**FLAT_STOPS_OFF, **QUIET, "seed": math.nan, "randn": GeneratorSampler(rng),
                "maxiter": math.inf}
        if p.popsize is not None:
            opts["popsize"] = p.popsize
        return cls(setup, cma.CMAEvolutionStrategy(x0, p.sigma0, opts))

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> CmaEs:
        """The pickled ES (its sampler's Generator included) continues bit for bit."""
        return cls(setup, pickle.loads(state["es"]), state["generation"], state["best"])

    def state_dict(self) -> dict:
        return {"es": pickle.dumps(self.es, protocol=5), "generation": self.generation,
                "best": self.best}

    def ask(self) -> FixedNetworks:
        """``popsize`` weight vectors sampled by pycma, as one batch of networks."""
        self._asked = self.es.ask()
        return self._networks(np.asarray(self._asked))

    def tell(self, fitness: np.ndarray) -> GenerationStats:
        """pycma's update with ``-fitness``; the best network ever seen is kept."""
        if self._asked is None:
            raise RuntimeError("tell() without ask()")
        fit = check_fitness(fitness, len(self._asked))
        self.es.tell(self._asked, list(-fit))
        b = int(np.argmax(fit))
        if self.best is None or fit[b] > self.best[0]:
            self.best = (float(fit[b]), np.array(self._asked[b]))
        self._asked = None
        self.generation += 1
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
        """pycma's remaining stopping rules (ill-conditioned covariance, collapsed step size)."""
        return bool(self.es.stop())

    def champion_controller(self) -> FixedNetworks:
        """The best weight vector seen so far."""
        return self._networks(self.best[1][None, :])

    def champion(self) -> dict:
        """Fitness, size and the weight vector."""
        nodes, conns = self._size()
        return {"fitness": self.best[0], "nodes": nodes, "connections": conns,
                "weights": [float(w) for w in self.best[1]], "hidden": self.p.hidden,
                "output_activation": self.p.output_activation}

    def summary(self) -> dict:
        """Why pycma stopped, if it did, and its final step size."""
        return {"stop": {k: str(v) for k, v in self.es.stop().items()},
                "sigma": float(self.es.sigma)}

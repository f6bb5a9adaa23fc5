"""What GA and PSO share: a population of ``nets.ctrnn`` genomes under one network layout.

Both tune the same genome (thesis Ch. 6: the network's weights, biases, time constants and
gains within their bounds), take the same network and population parameters
(:class:`~replication.algorithms.params.NetParams`) and keep their RNG the same way; each
adds only its own parameters and operators.
"""

from __future__ import annotations

from typing import Any, ClassVar, Self

import numpy as np

from replication.algorithms.base import Setup
from replication.algorithms.params import DeclaredParams
from replication.nets import ctrnn


class GenomeSearch(DeclaredParams):
    """A method over ``nets.ctrnn`` genomes; ``Params`` extends ``NetParams``."""

    population_param: ClassVar[str] = "pop_size"

    def _configure(self, setup: Setup) -> Any:
        """The shared settings (layout, bounds, population size, target); returns the resolved
        parameters for the method's own."""
        self.check(setup.params)
        p = self.resolved(setup.params)
        self.layout = ctrnn.layout(p.network, p.hidden, setup.n_inputs, setup.n_outputs)
        self.pop_size = p.pop_size
        self.lower, self.upper = self.layout.lower, self.layout.upper
        self.target = p.target_fitness
        return p

    @classmethod
    def _start(cls, setup: Setup, rng: np.random.Generator) -> Self:
        """A configured instance drawing from ``rng``, before its population is set."""
        self = cls.__new__(cls)
        self._configure(setup)
        self.rng = rng
        return self

"""Generational real-valued GA tuning a network's genome (thesis Algorithm 2, Sec. 6.2, Table 7.3).

Source: MSc thesis (Complex Adaptive Systems) "Particle swarm optimization of artificial neural
networks for autonomous robots", Ch. 3 and Sec. 6.2; Holland's GA as described there.
One generation = one ask/tell round: ``ask`` returns the population as a batched network;
``tell`` takes its fitness and breeds the next population:

- elitism: the ``elitism`` best are copied unchanged (Table 7.3: 2; assumption 12: the top 2);
- roulette wheel: p_i = f_i / sum f (Sec. 3.2); fitness is shifted by its minimum if negative
  (never the case for robot-ball, F > 0), uniform if all equal zero;
- crossover with probability ``pc``: one-point inside each weight/bias block, the cut a column
  index (Fig. 6.2; a block with one column is swapped whole with probability 1/2); tau and c
  blended, tau' = p tau_1 + (1 - p) tau_2 with p ~ U(0, 1) (the thesis says "normal random
  numbers": U(0, 1) keeps them in range, assumption 10);
- mutation: each gene with probability ``pm`` gets Gaussian creep of sd ``mutation_sigma`` x its
  range, then is clamped to its bounds (assumption 11); ``pm: "1/N^2"`` means 1 / hidden^2
  (Sec. 7.1, Table 7.1's last row, N read as the hidden count).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from replication.algorithms.base import GenerationStats, Setup, check_fitness
from replication.algorithms.genome_search import GenomeSearch
from replication.algorithms.params import NetParams, param
from replication.nets import ctrnn


@dataclass(frozen=True)
class GaParams(NetParams):
    """The GA's parameters: type, default (Table 7.3) and bounds, declared once."""

    pc: float = param(0.2, 0.0, 1.0)
    pm: float | str = param(0.05, 0.0, 1.0, also=("1/N^2",))
    elitism: int = param(2, 0)
    mutation_sigma: float = param(0.1, 0.0, 10.0, open_lo=True)  # x the gene's range


class Ga(GenomeSearch):
    """The thesis's GA over a CTRNN (or feed-forward) genome; see the module docstring."""

    name = "ga"
    Params = GaParams
    extra_columns = ("pm",)

    @classmethod
    def check(cls, params: Mapping[str, Any], base_dir: Path | None = None) -> None:
        """The declared bounds, and no more elites than the population."""
        p = cls.resolved(params)
        if p.elitism > p.pop_size:
            raise ValueError(f"elitism: need an integer in [0, {p.pop_size}] (pop_size), got {p.elitism!r}")

    def _configure(self, setup: Setup) -> GaParams:
        p = super()._configure(setup)
        self.pc = p.pc
        self.pm = 1.0 / self.layout.hidden**2 if p.pm == "1/N^2" else p.pm
        self.elitism = p.elitism
        self.sigma = p.mutation_sigma * (self.layout.upper - self.layout.lower)
        return p

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Ga:
        self = cls._start(setup, rng)
        self.population = ctrnn.random_genomes(self.layout, self.pop_size, rng)
        self.generation = 0
        self.best_genome, self.best_fitness = self.population[0].copy(), -np.inf
        return self

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> Ga:
        self = cls._start(setup, ctrnn.generator_from(state["rng"]))
        self.population = np.array(state["population"], dtype=np.float64)
        self.generation = int(state["generation"])
        self.best_genome = np.array(state["best_genome"], dtype=np.float64)
        self.best_fitness = float(state["best_fitness"])
        return self

    def state_dict(self) -> dict:
        return {"rng": ctrnn.generator_state(self.rng), "population": self.population.copy(),
                "generation": self.generation, "best_genome": self.best_genome.copy(),
                "best_fitness": self.best_fitness}

    def ask(self):
        return ctrnn.controller(self.population, self.layout)

    # --- variation operators -------------------------------------------------------------
    def crossover(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Block-wise one-point crossover; tau and c blended (Sec. 6.2, Fig. 6.2)."""
        c1, c2 = a.copy(), b.copy()
        for blk, sl in zip(self.layout.blocks, self.layout.offsets().values()):
            if blk.blend:
                p = self.rng.random()
                c1[sl] = p * a[sl] + (1.0 - p) * b[sl]
                c2[sl] = (1.0 - p) * a[sl] + p * b[sl]
                continue
            m1, m2 = c1[sl].reshape(blk.rows, blk.cols), c2[sl].reshape(blk.rows, blk.cols)
            if blk.cols >= 2:
                cut = int(self.rng.integers(1, blk.cols))
            else:
                cut = 0 if self.rng.random() < 0.5 else 1
            tail1 = m1[:, cut:].copy()
            m1[:, cut:], m2[:, cut:] = m2[:, cut:], tail1
        return c1, c2

    def mutate(self, g: np.ndarray) -> np.ndarray:
        """Per-gene Gaussian creep with probability pm, clamped to the bounds."""
        hit = self.rng.random(g.size) < self.pm
        g = g + hit * self.rng.normal(0.0, 1.0, g.size) * self.sigma
        return np.clip(g, self.lower, self.upper)

    def select(self, fit: np.ndarray, k: int) -> np.ndarray:
        """Roulette-wheel indices (Sec. 3.2)."""
        f = fit - min(0.0, float(fit.min()))
        total = f.sum()
        p = f / total if total > 0 else np.full(f.size, 1.0 / f.size)
        return self.rng.choice(f.size, size=k, p=p)

    def tell(self, fitness) -> GenerationStats:
        fit = check_fitness(fitness, self.pop_size)
        order = np.argsort(-fit, kind="stable")
        if fit[order[0]] > self.best_fitness:
            self.best_fitness, self.best_genome = float(fit[order[0]]), self.population[order[0]].copy()
        stats = GenerationStats(
            best=float(fit[order[0]]), mean=float(fit.mean()), std=float(fit.std()),
            best_nodes=self.layout.nodes, best_connections=self.layout.connections,
            solved=self.target is not None and self.best_fitness >= self.target,
            extra={"pm": self.pm})
        new = [self.population[i].copy() for i in order[: self.elitism]]
        while len(new) < self.pop_size:
            i, j = self.select(fit, 2)
            a, b = self.population[i], self.population[j]
            if self.rng.random() < self.pc:
                a, b = self.crossover(a, b)
            new += [self.mutate(a), self.mutate(b)]
        self.population = np.array(new[: self.pop_size])
        self.generation += 1
        return stats

    def champion(self) -> dict:
        return ctrnn.champion_dict(self.layout, self.best_genome, self.best_fitness)

    def champion_controller(self):
        return ctrnn.controller(self.best_genome[None], self.layout)

    def summary(self) -> dict:
        return {"pm_effective": self.pm, "genome_size": self.layout.size}

"""Global-best particle swarm tuning a network's genome (thesis Eqs. 4.1-4.2, Algorithm 3).

Source: MSc thesis (Complex Adaptive Systems) "Particle swarm optimization of artificial neural
networks for autonomous robots", Ch. 4, Sec. 6.2, Table 7.3; Kennedy & Eberhart (1995); the
inertia weight of Shi & Eberhart (1998). One generation = one ask/tell round (one swarm
iteration): ``ask`` returns the particles' positions as a batched network; ``tell`` updates the
personal and global bests, then moves the swarm:

    v <- w v + c1 r1 (P_i - x) + c2 r2 (P_g - x)       # Eq. (4.1), r1, r2 ~ U(0,1) per dimension
    v <- clip(v, -v_max, v_max),  v_max = ``v_max`` x (x_max - x_min)   (Ch. 4's usual choice)
    x <- clip(x + v, x_min, x_max)                       # Eq. (4.2), positions kept in the bounds

``inertia``: a number (constant w) or "decay": w falls linearly from ``w_start`` (1.4) to
``w_end`` (0.4) over ``w_generations`` generations, then stays (Table 7.3; linear in
generations is assumption 13). Without ``w_generations`` the decay spans the trial's generation
budget (``Setup.max_generations``): w reaches 0.4 in the last generation, as over the thesis's
runs. Initial positions uniform in the bounds, velocities zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from replication.algorithms.base import GenerationStats, Setup, check_fitness
from replication.algorithms.genome_search import GenomeSearch
from replication.algorithms.params import NetParams, param
from replication.nets import ctrnn


@dataclass(frozen=True)
class PsoParams(NetParams):
    """PSO's parameters: type, default (Table 7.3) and bounds, declared once."""

    c1: float = param(0.5, 0.0, 10.0)
    c2: float = param(0.5, 0.0, 10.0)
    inertia: float | str = param("decay", 0.0, 10.0, also=("decay",))
    w_start: float = param(1.4, 0.0, 10.0)
    w_end: float = param(0.4, 0.0, 10.0)
    w_generations: int | None = param(None, 1, 10**9)  # None: the trial's generation budget
    v_max: float = param(1.0, 0.0, 100.0, open_lo=True)  # x the gene's range


class Pso(GenomeSearch):
    """gbest PSO over a CTRNN (or feed-forward) genome; see the module docstring."""

    name = "pso"
    Params = PsoParams
    extra_columns = ("inertia",)

    def _configure(self, setup: Setup) -> PsoParams:
        p = super()._configure(setup)
        self.c1, self.c2 = p.c1, p.c2
        self.inertia = p.inertia
        self.w_start, self.w_end = p.w_start, p.w_end
        self.w_generations = int(p.w_generations or setup.max_generations or 300)
        self.v_max = p.v_max * (self.upper - self.lower)
        return p

    def w(self, generation: int) -> float:
        """The inertia weight of ``generation`` (0-based)."""
        if self.inertia != "decay":
            return float(self.inertia)
        frac = min(generation / max(self.w_generations - 1, 1), 1.0)
        return self.w_start - (self.w_start - self.w_end) * frac

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Pso:
        self = cls._start(setup, rng)
        self.x = ctrnn.random_genomes(self.layout, self.pop_size, rng)
        self.v = np.zeros_like(self.x)
        self.p_best, self.p_fit = self.x.copy(), np.full(self.pop_size, -np.inf)
        self.generation = 0
        return self

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> Pso:
        self = cls._start(setup, ctrnn.generator_from(state["rng"]))
        for key in ("x", "v", "p_best", "p_fit"):
            setattr(self, key, np.array(state[key], dtype=np.float64))
        self.generation = int(state["generation"])
        return self

    def state_dict(self) -> dict:
        return {"rng": ctrnn.generator_state(self.rng), "x": self.x.copy(), "v": self.v.copy(),
                "p_best": self.p_best.copy(), "p_fit": self.p_fit.copy(), "generation": self.generation}

    def ask(self):
        return ctrnn.controller(self.x, self.layout)

    def tell(self, fitness) -> GenerationStats:
        fit = check_fitness(fitness, self.pop_size)
        better = fit > self.p_fit
        self.p_best[better], self.p_fit[better] = self.x[better], fit[better]
        g = self.p_best[int(np.argmax(self.p_fit))]
        w = self.w(self.generation)
        stats = GenerationStats(
            best=float(fit.max()), mean=float(fit.mean()), std=float(fit.std()),
            best_nodes=self.layout.nodes, best_connections=self.layout.connections,
            solved=self.target is not None and float(self.p_fit.max()) >= self.target,
            extra={"inertia": w})
        r1 = self.rng.random(self.x.shape)
        r2 = self.rng.random(self.x.shape)
        self.v = w * self.v + self.c1 * r1 * (self.p_best - self.x) + self.c2 * r2 * (g - self.x)  # Eq. (4.1)
        self.v = np.clip(self.v, -self.v_max, self.v_max)
        self.x = np.clip(self.x + self.v, self.lower, self.upper)  # Eq. (4.2)
        self.generation += 1
        return stats

    def champion(self) -> dict:
        i = int(np.argmax(self.p_fit))
        return ctrnn.champion_dict(self.layout, self.p_best[i], self.p_fit[i])

    def champion_controller(self):
        return ctrnn.controller(self.p_best[int(np.argmax(self.p_fit))][None], self.layout)

    def summary(self) -> dict:
        return {"genome_size": self.layout.size, "final_inertia": self.w(max(self.generation - 1, 0))}

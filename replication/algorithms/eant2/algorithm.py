"""EANT2: Evolutionary Acquisition of Neural Topologies, version 2, as an ask/tell method.

Kassahun, Y. & Sommer, G. (2005), "Efficient reinforcement learning through evolutionary
acquisition of neural topologies", ESANN 2005 (EANT, the linear genome). Siebel, N. T. &
Sommer, G. (2007), "Evolutionary reinforcement learning of artificial neural networks", Int. J.
Hybrid Intelligent Systems 4(3) (EANT2: CMA-ES for the parameters). CMA-ES: Hansen &
Ostermeier (2001), Evol. Comput. 9(2); the runs of one dimension are updated together as arrays
(``batch_cmaes``: Hansen's reference update, purecma's; see ``eant2/runs.py``; pycma per run is
the tests' and the benchmark's oracle, ``algorithms/pycma_oracle.py``).

The nested loops of Fig. 3: start from minimal networks (``eant2/mutation.minimal_genome``);
structural exploitation = ``cma_runs`` (2) CMA-ES runs per new individual, started at its
current weights with per-gene initial steps ``sigma0 / (1 + age^2)`` (newer genes search wider,
Sec. 3.3.2; the age rule is the Rust reference implementation's, ``pengowen123/eant2``), each
stopped when the largest standard deviation falls below ``cma_min_std`` (5e-5) or after
``cma_max_iterations`` (500) iterations, or at a condition number of C above 1e14, the
flat-fitness stops switched off on purpose (the budget decides); the best point of an
individual's runs becomes its weights. Then selection (``eant2/selection.py``) keeps up
to ``population`` (30) individuals, and structural exploration gives each ``children`` (2)
mutated copies (``eant2/mutation.py``), which are optimised in the next generation; parents keep
their weights (they were optimised already).

One runner "generation" (ask/tell round) = one CMA-ES iteration of every active run of the
current EANT2 generation: ``ask`` stacks the lambda samples of all runs into one batched
controller, ``tell`` splits the fitness back per run. EANT2's own (structural) generation is the
log column ``eant_generation`` (0 = the initial networks being optimised); ``active_runs`` is
the number of CMA-ES runs still going. Every random number comes from the ``Generator`` of
``create`` (the batched engine draws from it directly), so checkpoints resume bit for bit.
"""

from __future__ import annotations

import copy
import dataclasses
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from replication.algorithms.base import GenerationStats, Setup, check_fitness
from replication.algorithms.eant2.mutation import MutationWeights, minimal_genome, mutate
from replication.algorithms.eant2.runs import BatchRuns, CmaRunsFactory, RunStart
from replication.algorithms.eant2.selection import select
from replication.algorithms.params import DeclaredParams, param
from replication.nets.linear_genome import (
    Genome,
    GenomeBatch,
    compile_genome,
    free_mask,
    n_neurons,
    neuron_key,
    size,
    structure_key,
    validate,
)


@dataclass(frozen=True)
class Eant2Params:
    """EANT2's parameters (Siebel & Sommer 2007, Sec. 5.2): type, default and bounds, declared once."""

    population: int = param(30, 1, 100000)  # individuals kept by selection
    children: int = param(2, 1, 100000)  # mutated copies per individual and generation
    cma_runs: int = param(2, 1, 100000)  # CMA-ES runs per new individual
    sigma0: float = param(0.5, 0.0, open_lo=True)
    cma_max_iterations: int = param(500, 1, 1e12)
    cma_min_std: float = param(5e-5, 0.0, open_lo=True)
    popsize: int | None = param(None, 2, 100000)  # None: purecma's 4 + int(3 ln N)
    fitness_tolerance: float = param(1e-3, 0.0)  # fitness ties in selection (eant2/selection.py)
    max_eant_generations: int | None = param(None, 0, 1e12)
    mutation_weights: MutationWeights = param(MutationWeights())


class Eant2(DeclaredParams):
    """EANT2 (see the module docstring); generation = one CMA-ES iteration of all active runs."""

    name: ClassVar[str] = "eant2"
    extra_columns: ClassVar[tuple[str, ...]] = ("eant_generation", "active_runs")
    Params = Eant2Params
    #: the engine of a generation's CMA-ES runs (the tests' pycma oracle is a subclass's)
    runs_engine: ClassVar[CmaRunsFactory] = BatchRuns

    @classmethod
    def check(cls, params: Mapping[str, Any], base_dir: Path | None = None) -> None:
        """The declared bounds, and at least one structural operator with a weight above 0."""
        super().check(params, base_dir)
        if not any(w > 0 for w in dataclasses.astuple(cls.resolved(params).mutation_weights)):
            raise ValueError("mutation_weights: all 0 (no structural operator could apply)")

    # -- construction -----------------------------------------------------------------------
    def __init__(self, setup: Setup, state: dict) -> None:
        self.setup = setup
        self.p: Eant2Params = self.resolved(setup.params)
        self._mutation_weights = dataclasses.asdict(self.p.mutation_weights)
        self.s = state
        self.rng: np.random.Generator = state["rng"]
        self._programs: dict[int, Any] = {}
        self._asked: list | None = None

    @classmethod
    def individuals(cls, setup: Setup) -> None:
        """Varies: a generation evaluates the CMA-ES samples of every structure's runs, whose
        sizes follow the (random) structures."""
        return None

    @classmethod
    def create(cls, setup: Setup, rng: np.random.Generator) -> Eant2:
        cls.check(setup.params)
        n = cls.resolved(setup.params).population
        pending = [minimal_genome(setup.n_inputs, setup.n_outputs, rng).to_dict() for _ in range(n)]
        state = {"rng": rng, "population": [], "pending": pending, "pending_fit": [None] * n,
                 "runs": [], "engine": None, "eant_generation": 0, "generation": 0, "history": [],
                 "champion": None, "finished": False}
        return cls(setup, state)

    @classmethod
    def from_state(cls, setup: Setup, state: dict) -> Eant2:
        return cls(setup, copy.deepcopy(state))

    def state_dict(self) -> dict:
        return self.s

    @property
    def generation(self) -> int:  # type: ignore[override]
        return self.s["generation"]

    @property
    def finished(self) -> bool:
        return self.s["finished"]

    # -- the CMA-ES runs of one generation ---------------------------------------------------
    def _program(self, i: int):
        if i not in self._programs:
            g = Genome.from_dict(self.s["pending"][i])
            validate(g, self.setup.n_inputs, self.setup.n_outputs)
            self._programs[i] = (compile_genome(g, self.setup.n_inputs), np.array(g.weight),
                                 free_mask(g))
        return self._programs[i]

    def _start_runs(self) -> None:
        """``cma_runs`` runs per pending individual from its weights, steps 1 / (1 + age^2)."""
        runs, starts = [], []
        for i, gd in enumerate(self.s["pending"]):
            _, w, free = self._program(i)
            ages = np.array(gd["age"])[free]
            for _ in range(self.p.cma_runs):
                starts.append(RunStart(w[free], 1.0 / (1.0 + ages ** 2)))
                runs.append({"owner": i, "best_x": None, "best_f": -np.inf, "done": False})
        engine = self.runs_engine(starts, self.p.sigma0, self.p.popsize, self.p.cma_min_std,
                                  self.p.cma_max_iterations, self.rng)
        self.s["runs"], self.s["engine"] = runs, engine

    def ask(self) -> GenomeBatch:
        while not self.s["runs"]:
            if self.s["finished"]:
                raise RuntimeError("eant2: ask() after the run finished")
            if self.s["pending"]:
                self._start_runs()
            else:
                self._end_generation()
        groups, asked = [], []
        for r, X in self.s["engine"].ask(self.rng):
            prog, w, free = self._program(self.s["runs"][r]["owner"])
            W = np.tile(w, (len(X), 1))
            W[:, free] = X
            if groups and groups[-1][0] is prog:  # the runs of one individual: one group
                groups[-1] = (prog, np.concatenate([groups[-1][1], W]))
            else:
                groups.append((prog, W))
            asked.append((r, X))
        self._asked = asked
        return GenomeBatch(groups)

    def tell(self, fitness: np.ndarray) -> GenerationStats:
        if self._asked is None:
            raise RuntimeError("eant2: tell() without ask()")
        fit = check_fitness(fitness, sum(len(X) for _, X in self._asked))
        row, best_i, best_w, per_run = 0, None, None, {}
        for r, X in self._asked:
            run = self.s["runs"][r]
            f = per_run[r] = fit[row:row + len(X)]
            row += len(X)
            k = int(np.argmax(f))
            if f[k] > run["best_f"]:
                run["best_f"], run["best_x"] = float(f[k]), X[k].copy()
            if best_i is None or f[k] > best_f:  # noqa: F821  (bound with best_i)
                best_i, best_f, best_w = run["owner"], float(f[k]), X[k]
        for r in self.s["engine"].tell(per_run):  # a finished run keeps its best point only
            self.s["runs"][r]["done"] = True
        self._update_champion(best_i, best_f, best_w)
        g = Genome.from_dict(self.s["pending"][best_i])
        stats = GenerationStats(
            best=best_f, mean=float(fit.mean()), std=float(fit.std()),
            best_nodes=n_neurons(g), best_connections=size(g),
            extra={"eant_generation": self.s["eant_generation"],
                   "active_runs": sum(not r["done"] for r in self.s["runs"])})
        self._asked = None
        self.s["generation"] += 1
        if all(r["done"] for r in self.s["runs"]):
            self._end_generation()
        return stats

    def _with_weights(self, i: int, x: np.ndarray) -> dict:
        gd = copy.deepcopy(self.s["pending"][i])
        _, w, free = self._program(i)
        w = w.copy()
        w[free] = x
        gd["weight"] = w.tolist()
        return gd

    def _update_champion(self, i: int, f: float, x: np.ndarray) -> None:
        ch = self.s["champion"]
        if ch is None or f > ch["fitness"]:
            self.s["champion"] = {"fitness": f, "genome": self._with_weights(i, x),
                                  "eant_generation": self.s["eant_generation"]}

    # -- selection and structural exploration ------------------------------------------------
    def _end_generation(self) -> None:
        cands = list(self.s["population"])
        for i in range(len(self.s["pending"])):
            runs = [r for r in self.s["runs"] if r["owner"] == i and r["best_x"] is not None]
            if runs:
                best = max(runs, key=lambda r: r["best_f"])
                cands.append({"genome": self._with_weights(i, best["best_x"]),
                              "fitness": best["best_f"]})
        genomes = [Genome.from_dict(c["genome"]) for c in cands]
        keep = select([c["fitness"] for c in cands], [size(g) for g in genomes],
                      [structure_key(g) for g in genomes], [neuron_key(g) for g in genomes],
                      self.p.population, self.p.fitness_tolerance)
        self.s["population"] = [cands[k] for k in keep]
        self.s["history"].append([{"eant_generation": self.s["eant_generation"],
                                   "fitness": c["fitness"], "size": size(Genome.from_dict(c["genome"])),
                                   "genome": c["genome"]} for c in self.s["population"]])
        self.s["eant_generation"] += 1
        self.s["runs"], self.s["engine"], self._programs = [], None, {}
        mx = self.p.max_eant_generations
        if mx is not None and self.s["eant_generation"] > mx:
            self.s["finished"], self.s["pending"] = True, []
            return
        pending = []
        for c in self.s["population"]:
            for _ in range(self.p.children):
                child = Genome.from_dict(c["genome"])
                child.age = [a + 1 for a in child.age]
                if mutate(child, self.rng, self.setup.n_inputs, self._mutation_weights):
                    pending.append(child.to_dict())
        self.s["pending"] = pending

    # -- reporting -----------------------------------------------------------------------------
    def champion(self) -> dict:
        ch = self.s["champion"]
        if ch is None:
            return {"fitness": None, "nodes": None, "connections": None}
        g = Genome.from_dict(ch["genome"])
        return {"fitness": ch["fitness"], "nodes": n_neurons(g), "connections": size(g),
                "eant_generation": ch["eant_generation"], "genome": ch["genome"]}

    def champion_controller(self) -> GenomeBatch:
        g = Genome.from_dict(self.s["champion"]["genome"])
        return GenomeBatch([(compile_genome(g, self.setup.n_inputs), np.array([g.weight]))])

    def summary(self) -> dict:
        pop = self.s["population"]
        return {"eant_generations": self.s["eant_generation"],
                "population_size": len(pop),
                "population_mean_size": float(np.mean([size(Genome.from_dict(c["genome"]))
                                                       for c in pop])) if pop else None}

    def artifacts(self) -> dict[str, bytes]:
        """``.networks.json``: every selected individual of every EANT2 generation (Fig 8)."""
        return {".networks.json": json.dumps(self.s["history"], sort_keys=True).encode()}
